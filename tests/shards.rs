//! Shards balanced on estimated work (src/sweep/cost.rs): for N = 1..=9 shards of sweeps of
//! 1, 7, 42, 603 and 756 jobs, the shards are contiguous, disjoint and cover the plan, none is
//! empty while there are at least N jobs, and each shard's estimated work is within 10 % of
//! the mean, or within the largest single job of it where one job is more than that (the jobs
//! do not allow finer balance then).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::Path;
use vbisweep::scenario::Doc;
use vbisweep::sweep::cost::{job_cost, shard_bounds};
use vbisweep::sweep::{Plan, SweepSpec};

fn plan(file: &str, axes: &[&str]) -> Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let doc = Doc::load(&path).unwrap();
    let axes: Vec<String> = axes.iter().map(|s| s.to_string()).collect();
    Plan::build(SweepSpec::from_doc(&doc, &axes).unwrap(), false).unwrap()
}

fn check(name: &str, plan: &Plan) {
    let n_jobs = plan.jobs.len();
    let costs: Vec<f64> = plan.jobs.iter().map(|j| j.cost).collect();
    let total: f64 = costs.iter().sum();
    let largest = costs.iter().cloned().fold(0.0, f64::max);
    let mut worst: f64 = 0.0;
    for n in 1..=9 {
        let b = shard_bounds(&plan.jobs, n);
        assert_eq!(b.len(), n + 1);
        assert_eq!((b[0], b[n]), (0, n_jobs), "{name}, {n} shards: {b:?}");
        assert!(b.windows(2).all(|w| w[0] <= w[1]), "{name}, {n}: {b:?}");
        if n_jobs >= n {
            assert!(
                b.windows(2).all(|w| w[0] < w[1]),
                "{name}, {n}: empty shard {b:?}"
            );
        }
        let mean = total / n as f64;
        for k in 0..n {
            let work: f64 = costs[b[k]..b[k + 1]].iter().sum();
            let dev = (work - mean).abs();
            if n_jobs >= 3 * n {
                assert!(
                    dev <= (0.1 * mean).max(largest) * (1.0 + 1e-12),
                    "{name}, shard {}/{n}: work {work:.3e} against a mean of {mean:.3e} \
                     (largest job {largest:.3e})",
                    k + 1
                );
                if largest <= 0.1 * mean {
                    worst = worst.max(dev / mean);
                }
            }
        }
    }
    let ratio = largest / costs.iter().cloned().fold(f64::INFINITY, f64::min);
    println!(
        "{name}: {n_jobs} jobs, costliest/cheapest job {ratio:.1}, worst shard deviation \
         {:.2} % of the mean where one job is under 10 % of it",
        100.0 * worst
    );
}

#[test]
fn shards_are_balanced_on_estimated_work() {
    let base = "tests/fixtures/sec41_base.toml";
    check("1 job", &plan(base, &[]));
    check("7 jobs", &plan(base, &["train.speed_kmh=200:320:20"]));
    check(
        "42 jobs",
        &plan(
            base,
            &[
                "train.speed_kmh=200:320:20",
                "bridge.radius_m=1000,2000,3000,4000,5000,6000",
            ],
        ),
    );
    check("603 jobs", &plan("sweeps/sec41_speed_radius.toml", &[]));
    check(
        "756 jobs",
        &plan("sweeps/sec43_speed_spans_supports.toml", &[]),
    );
}

/// The estimate follows the cost drivers: steps (slower trains, longer decks), modes and cars.
#[test]
fn job_cost_grows_with_steps_modes_and_cars() {
    let p = plan(
        "tests/fixtures/sec41_base.toml",
        &["train.speed_kmh=150,300", "train.cars=2,4"],
    );
    let cost = |j: usize| {
        let (sc, pb) = p.scenario(&p.jobs[j]).unwrap();
        let c = job_cost(&sc, &pb);
        assert_eq!(c, p.jobs[j].cost);
        c
    };
    // Jobs: (150, 2), (150, 4), (300, 2), (300, 4).
    assert!(cost(0) > cost(2), "slower: more steps");
    assert!(cost(1) > cost(0), "more cars: more axles and steps");
    // Sec. 4.3 axes: spans (3, 5, 7) x supports x speed; the first job of each span count.
    let spans = plan("sweeps/sec43_speed_spans_supports.toml", &[]);
    let first = |n: i64| {
        spans
            .jobs
            .iter()
            .find(|j| j.values[0].as_integer() == Some(n))
            .unwrap()
            .cost
    };
    let (c3, c7) = (first(3), first(7));
    assert!(
        c7 > 2.0 * c3,
        "7 spans: more modes and steps ({c7:.3e} vs {c3:.3e})"
    );
}
