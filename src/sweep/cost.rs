//! The estimated work of a job, and shards of equal estimated work.
//!
//! Jobs of one sweep differ in cost by 10x and more (a 7-span multibody job against a 3-span
//! one), so shards of equal job counts are not equal work. The estimate is the number of time
//! steps times the work of one step, in rough floating-point operations:
//!
//! | model and form | work per step |
//! |---|---|
//! | moving forces, modal | n (a + 7 p): n modes, a axles, p observation points |
//! | moving forces, FE | 2 N b²: N free DOFs, half-bandwidth b = 11 (banded solve) |
//! | cars, modal | c (864 n + 72 n²) + n³/3 + 7 n p: per car the coupling Bᵀ(S₀B + S₁B′ + S₂B″) with 12 × n contact rows, the dense solve, the points |
//! | cars, FE | 2 N b² + c · 31² · 12 (the banded solve and each car's condensation) |
//!
//! with c cars (at most those on the deck, taken as all). The factor 7 on the points (each
//! reads displacements, accelerations and static references) was fitted to the Sec. 4.3
//! moving-force sweep, whose time per step grows 1 : 1.96 : 3.13 from 3 to 5 to 7 spans
//! (n = 20/34/48 modes, p = 3/5/7 midspans, 60 axles) where n (a + 7 p) gives 1 : 1.97 : 3.13.
//! Plus [`STEP_OVERHEAD`] per step (the
//! Newmark update and the observation) and [`JOB_OVERHEAD`] per job (resolving the scenario,
//! building the train, reducing and writing the rows): measured here, a job of ten steps costs
//! about as much as one of a hundred, so without the constant a shard of many short jobs ran
//! three times longer than one of few long jobs. A job that cannot run costs the overhead. Only the ratios matter: they decide where the shard boundaries fall. The
//! estimate depends on the plan alone, so every array task computes the same shards.

use super::plan::Job;
use crate::scenario::limits::estimated_steps;
use crate::scenario::{Scenario, VehicleModel};
use crate::solver::{BridgeForm, PreparedBridge};

/// Half-bandwidth of the banded bridge matrices (node-by-node numbering).
const HALF_BANDWIDTH: f64 = 11.0;
/// Work of one step besides the model terms, in the same units.
pub const STEP_OVERHEAD: f64 = 50.0;
/// Work of one job besides its steps: about 15 µs of a release build here, where one unit is
/// about 1.5 ns (a Sec. 4.1 moving-force job: 9e5 units, 1.6 ms).
pub const JOB_OVERHEAD: f64 = 1e4;

/// Estimated work of one job (see the module docs).
pub fn job_cost(sc: &Scenario, pb: &PreparedBridge) -> f64 {
    let steps = estimated_steps(sc);
    let n = pb.modes.len() as f64;
    let dofs = pb.model.n_free as f64;
    let points = sc.observe.len() as f64;
    let cars = sc.train.cars as f64;
    let banded = 2.0 * dofs * HALF_BANDWIDTH * HALF_BANDWIDTH;
    let per_step = match (sc.vehicle.model, sc.solver.form) {
        (VehicleModel::MovingForce, BridgeForm::Modal) => n * (4.0 * cars + 7.0 * points),
        (VehicleModel::MovingForce, BridgeForm::Fe) => banded,
        (_, BridgeForm::Modal) => {
            cars * (864.0 * n + 72.0 * n * n) + n * n * n / 3.0 + 7.0 * n * points
        }
        (_, BridgeForm::Fe) => banded + cars * 31.0 * 31.0 * 12.0,
    };
    steps * (per_step + STEP_OVERHEAD) + JOB_OVERHEAD
}

/// The jobs of shard `k` of `n` (1-based): a contiguous range whose estimated work is as
/// close to 1/n of the total as the jobs allow. Every shard gets at least one job while there
/// are at least `n` jobs; the shards are disjoint and cover the plan.
pub fn shard_range(jobs: &[Job], k: usize, n: usize) -> std::ops::Range<usize> {
    let bounds = shard_bounds(jobs, n);
    bounds[k - 1]..bounds[k]
}

/// The n + 1 boundaries of the shards: boundary i is where the running work is nearest to
/// i/n of the total, kept strictly increasing while jobs last.
pub fn shard_bounds(jobs: &[Job], n: usize) -> Vec<usize> {
    let total_jobs = jobs.len();
    let mut prefix = Vec::with_capacity(total_jobs + 1);
    let mut sum = 0.0;
    prefix.push(0.0);
    for j in jobs {
        sum += j.cost;
        prefix.push(sum);
    }
    let mut bounds = vec![0usize; n + 1];
    bounds[n] = total_jobs;
    let mut at = 0usize;
    for i in 1..n {
        let target = sum * i as f64 / n as f64;
        // Advance while the next boundary is at least as near to the target.
        while at < total_jobs && (prefix[at + 1] - target).abs() <= (prefix[at] - target).abs() {
            at += 1;
        }
        bounds[i] = if total_jobs >= n {
            // Every earlier shard keeps a job, and each later one can still have one.
            at.clamp(bounds[i - 1] + 1, total_jobs - (n - i))
        } else {
            i.min(total_jobs)
        };
        at = bounds[i];
    }
    bounds
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn jobs(costs: &[f64]) -> Vec<Job> {
        costs
            .iter()
            .enumerate()
            .map(|(index, &cost)| Job {
                index,
                id: String::new(),
                values: Vec::new(),
                group: None,
                error: None,
                cost,
            })
            .collect()
    }

    #[test]
    fn equal_costs_split_evenly() {
        let j = jobs(&[1.0; 10]);
        assert_eq!(shard_bounds(&j, 5), vec![0, 2, 4, 6, 8, 10]);
        assert_eq!(shard_bounds(&j, 1), vec![0, 10]);
    }

    #[test]
    fn fewer_jobs_than_shards_leave_the_last_shards_empty() {
        let j = jobs(&[1.0; 3]);
        assert_eq!(shard_bounds(&j, 5), vec![0, 1, 2, 3, 3, 3]);
    }

    #[test]
    fn one_costly_job_gets_a_shard_of_its_own() {
        let j = jobs(&[1.0, 1.0, 100.0, 1.0, 1.0, 1.0]);
        let b = shard_bounds(&j, 3);
        assert_eq!(b.first(), Some(&0));
        assert_eq!(b.last(), Some(&6));
        assert!(b.windows(2).all(|w| w[0] < w[1]), "{b:?}");
        let has_big = |k: usize| (b[k]..b[k + 1]).contains(&2);
        assert!((0..3).any(|k| has_big(k) && b[k + 1] - b[k] == 1), "{b:?}");
    }
}
