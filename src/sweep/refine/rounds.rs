//! The rounds of a refined sweep: the spectra computed so far, read from the finished
//! tables of the earlier rounds, and the plan of the next round's jobs.

use super::decide::{most_prominent, peak_points};
use super::settings::{is_bridge_column, Refinement};
use crate::error::Result;
use crate::output::{ColumnData, Table, TableReader};
use crate::sweep::plan::{Job, Plan};
use crate::sweep::spec::{Axis, SweepSpec};
use std::collections::{BTreeMap, HashMap};
use std::path::Path;

/// The jobs of a sweep that share the values of every axis but the refined one: one
/// spectrum per refined output (and observation point, for a bridge output).
struct Group<'a> {
    /// A job of the group, whose values the new jobs copy.
    template: &'a Job,
    /// The refined axis's values computed so far (any status).
    xs: Vec<f64>,
    /// Spectrum (output and point) → its (x, y) points of jobs that ran.
    spectra: BTreeMap<(String, i64), Vec<(f64, f64)>>,
}

/// The refined axis's value of a job, as a number.
fn x_of(job: &Job, k: usize) -> f64 {
    match &job.values[k] {
        toml::Value::Float(f) => *f,
        toml::Value::Integer(i) => *i as f64,
        _ => f64::NAN,
    }
}

/// The spectra of the jobs of `plans`, whose finished tables are in `dirs` (one per plan).
fn groups<'a>(
    plans: &[&'a Plan],
    dirs: &[&Path],
    k: usize,
    r: &Refinement,
) -> Result<Vec<Group<'a>>> {
    let mut group_of: HashMap<String, usize> = HashMap::new();
    let mut groups: Vec<Group<'a>> = Vec::new();
    let mut job_of: HashMap<u64, (&'a Job, usize)> = HashMap::new();
    for job in plans.iter().flat_map(|p| p.jobs.iter()) {
        let mut others = job.values.clone();
        others.remove(k);
        let key = format!("{others:?}");
        let g = *group_of.entry(key).or_insert_with(|| {
            groups.push(Group {
                template: job,
                xs: Vec::new(),
                spectra: BTreeMap::new(),
            });
            groups.len() - 1
        });
        groups[g].xs.push(x_of(job, k));
        job_of.insert(job.index as u64, (job, g));
    }
    let (bridge_cols, job_cols): (Vec<&String>, Vec<&String>) =
        r.on.iter().partition(|c| is_bridge_column(c));
    for dir in dirs {
        let mut ok: HashMap<u64, bool> = HashMap::new();
        let mut add = |t: &Table, cols: &[&String], rows_ok: &dyn Fn(u64) -> bool| {
            let (Some(ColumnData::U64(ix)), points) = (t.column("job_index"), t.column("point"))
            else {
                return;
            };
            for c in cols {
                let Some(ys) = crate::sweep::peaks::floats(t, c) else {
                    continue;
                };
                for (row, (&j, &y)) in ix.iter().zip(&ys).enumerate() {
                    let Some(&(job, g)) = job_of.get(&j) else {
                        continue;
                    };
                    let point = match points {
                        Some(ColumnData::I64(p)) => p[row],
                        _ => -1,
                    };
                    if rows_ok(j) && y.is_finite() {
                        groups[g]
                            .spectra
                            .entry((c.to_string(), point))
                            .or_default()
                            .push((x_of(job, k), y));
                    }
                }
            }
        };
        let mut jobs = TableReader::open(&dir.join("jobs.parquet"))?;
        while let Some(t) = jobs.next_batch()? {
            if let (Some(ColumnData::U64(ix)), Some(ColumnData::Str(st))) =
                (t.column("job_index"), t.column("status"))
            {
                ok.extend(ix.iter().zip(st).map(|(&j, s)| (j, s == "ok")));
            }
            add(&t, &job_cols, &|j| ok_of(&ok, j));
        }
        if !bridge_cols.is_empty() {
            let mut bridge = TableReader::open(&dir.join("bridge.parquet"))?;
            while let Some(t) = bridge.next_batch()? {
                add(&t, &bridge_cols, &|j| ok_of(&ok, j));
            }
        }
    }
    Ok(groups)
}

fn ok_of(ok: &HashMap<u64, bool>, j: u64) -> bool {
    ok.get(&j).copied().unwrap_or(false)
}

/// The value lists of the next round's jobs: for every group (in the order of its first
/// job), the new values of the refined axis in increasing order, none computed already.
pub fn next_jobs(
    plans: &[&Plan],
    dirs: &[&Path],
    k: usize,
    r: &Refinement,
) -> Result<Vec<Vec<toml::Value>>> {
    let mut out = Vec::new();
    for mut g in groups(plans, dirs, k, r)? {
        let mut peaks = Vec::new();
        for s in g.spectra.values_mut() {
            s.sort_by(|a, b| a.0.total_cmp(&b.0));
            peaks.extend(peak_points(s, r));
        }
        let mut new: Vec<f64> = most_prominent(peaks)
            .into_iter()
            .flat_map(|p| p.points)
            .collect();
        g.xs.sort_by(f64::total_cmp);
        new.sort_by(f64::total_cmp);
        new.dedup();
        new.retain(|x| g.xs.binary_search_by(|y| y.total_cmp(x)).is_err());
        for x in new {
            let mut values = g.template.values.clone();
            values[k] = toml::Value::Float(x);
            out.push(values);
        }
    }
    Ok(out)
}

/// The plan of refinement round `round`: the jobs `values`, numbered from `first_index`,
/// with the coarse plan's column types and bridges.
pub fn round_plan(
    coarse: &Plan,
    earlier: &[&Plan],
    values: &[Vec<toml::Value>],
    round: u32,
    first_index: usize,
) -> Result<Plan> {
    let per_key: Vec<Vec<toml::Value>> = (0..coarse.keys.len())
        .map(|key| values.iter().map(|v| v[key].clone()).collect())
        .collect();
    let spec = SweepSpec {
        base: coarse.spec.base.clone(),
        axes: vec![Axis {
            keys: coarse.keys.clone(),
            values: per_key,
            origin: format!("refinement round {round}"),
            refine: None,
        }],
        max_jobs: usize::MAX,
    };
    let mut plan = Plan::build_reusing(spec, true, earlier)?;
    plan.kinds = coarse.kinds.clone();
    plan.refinement_round = Some(round);
    for job in &mut plan.jobs {
        job.index += first_index;
    }
    Ok(plan)
}
