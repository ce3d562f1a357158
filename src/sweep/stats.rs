//! Statistics over one axis of a finished sweep (`vbisweep stats DIR --over KEY`): a Monte
//! Carlo sweep over `track.irregularity_seed` is an ordinary sweep, and this reduces it to the
//! count, mean, standard deviation, 95 % fractile and maximum of every numeric output of the
//! bridge and vehicles tables, for every combination of the other axes and every observation
//! point or car.
//!
//! Statistics are taken over the `ok` jobs only (failed ones are counted and reported) and over
//! the values a column has (nulls and NaN are left out). The standard deviation is the sample
//! one (n − 1); the fractile interpolates linearly between order statistics (p = 0.95 at
//! position p (n − 1) of the sorted values, the usual definition of numpy and R's type 7).
//! Groups follow the order of their first job; rows within a group, the point or car number.

use crate::error::{Error, Result};
use crate::output::{read_table, write_table, ColumnData, Table};
use crate::sweep::folder::{refuse_unless_ours, FolderLock, Layout};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// The statistics of each column, in column order: `{column}_{suffix}` (`count`: the values
/// the others are taken over, the non-null ones).
pub const STATISTICS: [&str; 5] = ["count", "mean", "std", "p95", "max"];

/// Columns that say where a row's observation point is (its span and arc position): carried
/// into the stats table as they are, not described.
const DESCRIPTORS: [&str; 2] = ["span", "s_m"];

/// What `write_stats` wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct StatsSummary {
    /// The file written.
    pub path: PathBuf,
    /// Combinations of the other axes.
    pub groups: usize,
    /// Rows written (groups × points, and groups × cars).
    pub rows: usize,
    /// `ok` jobs the statistics are taken over.
    pub jobs: usize,
    /// Jobs left out because they failed.
    pub failed: usize,
    /// The other axes, the columns that identify a group.
    pub group_axes: Vec<String>,
}

/// The sweep's spec as stored in its jobs table (`vbisweep.spec`).
pub(crate) fn sweep_spec<'m>(path: &Path, metadata: &'m [(String, String)]) -> Result<&'m str> {
    metadata
        .iter()
        .find(|(k, _)| k == "vbisweep.spec")
        .map(|(_, v)| v.as_str())
        .ok_or_else(|| Error::output(path, "no vbisweep.spec metadata: not a sweep's jobs table"))
}

/// The axes of a sweep, each as its keys (several for a zipped axis), from its spec.
pub(crate) fn axes_of(path: &Path, spec: &str) -> Result<Vec<Vec<String>>> {
    let v: serde_json::Value = serde_json::from_str(spec)
        .map_err(|e| Error::output(path, format!("vbisweep.spec is not JSON: {e}")))?;
    let axes = v["axes"]
        .as_array()
        .map(|axes| {
            axes.iter()
                .map(|a| {
                    a["keys"]
                        .as_array()
                        .map(|k| {
                            k.iter()
                                .filter_map(|k| k.as_str().map(str::to_string))
                                .collect()
                        })
                        .unwrap_or_default()
                })
                .collect()
        })
        .unwrap_or_default();
    Ok(axes)
}

/// The value of row `i` of a column as a group-key part (floats by their bits, so that equal
/// values, and only those, fall in one group).
fn key_part(data: &ColumnData, i: usize) -> String {
    match data {
        ColumnData::F64(v) => format!("{:016x}", v[i].to_bits()),
        ColumnData::I64(v) => v[i].to_string(),
        ColumnData::U64(v) => v[i].to_string(),
        ColumnData::Str(v) => format!("{:?}", v[i]),
        ColumnData::Bool(v) => v[i].to_string(),
    }
}

/// Row `i` of a numeric column as a float (booleans as 0 or 1), `None` for text.
fn numeric(data: &ColumnData, i: usize) -> Option<f64> {
    match data {
        ColumnData::F64(v) => Some(v[i]),
        ColumnData::I64(v) => Some(v[i] as f64),
        ColumnData::U64(v) => Some(v[i] as f64),
        ColumnData::Bool(v) => Some(if v[i] { 1.0 } else { 0.0 }),
        ColumnData::Str(_) => None,
    }
}

/// Mean, sample standard deviation, 95 % fractile and maximum of `x` (NaN where undefined:
/// no values, or one value for the standard deviation).
pub fn describe(x: &mut [f64]) -> [f64; 4] {
    let n = x.len();
    if n == 0 {
        return [f64::NAN; 4];
    }
    x.sort_by(f64::total_cmp);
    let mean = x.iter().sum::<f64>() / n as f64;
    let std = if n > 1 {
        (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    let pos = 0.95 * (n - 1) as f64;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(n - 1);
    let p95 = x[lo] + (pos - lo as f64) * (x[hi] - x[lo]);
    [mean, std, p95, x[n - 1]]
}

/// The jobs of a sweep grouped by the other axes.
struct Groups {
    /// Group of each `ok` job, by job index.
    of_job: HashMap<u64, usize>,
    /// A representative row of `jobs` for each group (its first job).
    first_row: Vec<usize>,
    /// Number of `ok` jobs in each group.
    size: Vec<usize>,
    failed: usize,
}

/// Group the `ok` jobs of `jobs` by the values of `axes`.
fn group_jobs(path: &Path, jobs: &Table, axes: &[String]) -> Result<Groups> {
    let n = jobs.num_rows();
    let index = match jobs.column("job_index") {
        Some(ColumnData::U64(v)) => v.clone(),
        _ => return Err(Error::output(path, "no job_index column")),
    };
    let ok: Vec<bool> = match jobs.column("status") {
        Some(ColumnData::Str(s)) => s.iter().map(|x| x == "ok").collect(),
        _ => return Err(Error::output(path, "no status column")),
    };
    let cols: Vec<&ColumnData> = axes
        .iter()
        .map(|a| {
            jobs.column(a)
                .ok_or_else(|| Error::output(path, format!("no column for the axis `{a}`")))
        })
        .collect::<Result<_>>()?;
    let mut by_key: HashMap<String, usize> = HashMap::new();
    let mut g = Groups {
        of_job: HashMap::new(),
        first_row: Vec::new(),
        size: Vec::new(),
        failed: 0,
    };
    for i in 0..n {
        if !ok[i] {
            g.failed += 1;
            continue;
        }
        let key: Vec<String> = cols.iter().map(|c| key_part(c, i)).collect();
        let next = g.first_row.len();
        let id = *by_key.entry(key.join("\u{1f}")).or_insert(next);
        if id == next {
            g.first_row.push(i);
            g.size.push(0);
        }
        g.size[id] += 1;
        g.of_job.insert(index[i], id);
    }
    Ok(g)
}

/// The numeric columns of a per-job table other than its keys.
fn value_columns<'t>(t: &'t Table, entity: &str) -> Vec<(&'t str, &'t ColumnData, Vec<bool>)> {
    t.columns
        .iter()
        .filter(|c| c.name != "job_index" && c.name != entity)
        .filter(|c| !matches!(c.data, ColumnData::Str(_)))
        .map(|c| {
            let valid = c.valid.clone().unwrap_or_else(|| vec![true; c.data.len()]);
            (c.name.as_str(), &c.data, valid)
        })
        .collect()
}

/// The values of one table's columns, bucketed by (group, entity): `buckets[(g, e)][c]`.
type Buckets = std::collections::BTreeMap<(usize, i64), Vec<Vec<f64>>>;

/// Bucket the rows of a per-job table (`bridge`: by point, `vehicles`: by car).
fn bucket(path: &Path, t: &Table, entity: &str, groups: &Groups) -> Result<(Vec<String>, Buckets)> {
    let jobs = match t.column("job_index") {
        Some(ColumnData::U64(v)) => v,
        _ => return Err(Error::output(path, "no job_index column")),
    };
    let ent = match t.column(entity) {
        Some(ColumnData::I64(v)) => v,
        _ => return Err(Error::output(path, format!("no integer column `{entity}`"))),
    };
    let cols = value_columns(t, entity);
    let mut out = Buckets::new();
    for r in 0..t.num_rows() {
        let Some(&g) = groups.of_job.get(&jobs[r]) else {
            continue;
        };
        let slot = out
            .entry((g, ent[r]))
            .or_insert_with(|| vec![Vec::new(); cols.len()]);
        for (c, (_, data, valid)) in cols.iter().enumerate() {
            if let Some(x) = numeric(data, r).filter(|x| valid[r] && !x.is_nan()) {
                slot[c].push(x);
            }
        }
    }
    Ok((cols.iter().map(|c| c.0.to_string()).collect(), out))
}

/// One source table's share of the stats table.
struct Part {
    table: &'static str,
    entity: &'static str,
    columns: Vec<String>,
    buckets: Buckets,
}

/// The jobs table of a finished sweep in `dir`, its metadata's spec, and its axes' keys.
pub(crate) fn finished_jobs(dir: &Path) -> Result<(PathBuf, Table, String, Vec<String>)> {
    let (path, jobs, spec, axes) = finished_sweep(dir)?;
    Ok((path, jobs, spec, axes.concat()))
}

/// The jobs table of a finished sweep in `dir`, its metadata's spec, and the keys of each of
/// its axes (several for a zipped axis).
fn finished_sweep(dir: &Path) -> Result<(PathBuf, Table, String, Vec<Vec<String>>)> {
    let path = dir.join("jobs.parquet");
    if !path.is_file() {
        return Err(Error::output(
            &path,
            "not found: expected the folder of a finished sweep (`vbisweep run`, or \
             `vbisweep merge` of its shards)",
        ));
    }
    let (jobs, meta) = read_table(&path)?;
    let spec = sweep_spec(&path, &meta)?.to_string();
    let axes = axes_of(&path, &spec)?;
    Ok((path, jobs, spec, axes))
}

/// A table value as a case or spectrum description writes it.
pub(crate) fn show(data: &ColumnData, i: usize) -> String {
    match data {
        ColumnData::F64(v) => format!("{}", v[i]),
        ColumnData::I64(v) => v[i].to_string(),
        ColumnData::U64(v) => v[i].to_string(),
        ColumnData::Str(v) => v[i].clone(),
        ColumnData::Bool(v) => v[i].to_string(),
    }
}

/// Write `DIR/stats.parquet`: statistics over the axis `over` of the finished sweep in `dir`.
pub fn write_stats(dir: &Path, over: &str) -> Result<StatsSummary> {
    let (jobs_path, jobs, spec, axes) = finished_sweep(dir)?;
    if !axes.iter().flatten().any(|a| a == over) {
        return Err(Error::input(
            "--over",
            "over",
            over,
            format!("one of the sweep's axes: {}", axes.concat().join(", ")),
        ));
    }
    // Every key of the axis `over` belongs to (a zipped axis moves them together) goes.
    let others: Vec<String> = axes
        .iter()
        .filter(|keys| !keys.iter().any(|k| k == over))
        .flatten()
        .cloned()
        .collect();
    let groups = group_jobs(&jobs_path, &jobs, &others)?;
    if groups.of_job.is_empty() {
        return Err(Error::output(
            &jobs_path,
            format!(
                "no ok jobs ({} failed): nothing to take statistics over",
                groups.failed
            ),
        ));
    }
    let mut parts = Vec::new();
    for (table, entity) in [("bridge", "point"), ("vehicles", "car")] {
        let path = dir.join(format!("{table}.parquet"));
        let (t, _) = read_table(&path)?;
        let (columns, buckets) = bucket(&path, &t, entity, &groups)?;
        parts.push(Part {
            table,
            entity,
            columns,
            buckets,
        });
    }
    let out = stats_table(&jobs, &others, &groups, &parts);
    let path = dir.join("stats.parquet");
    // The sweep's own file: marked with its spec (so that a reader can tell it from a stale
    // one, and a later `stats` may replace it), written under the folder's lock.
    let _lock = FolderLock::acquire(&Layout::new(dir, None))?;
    refuse_unless_ours(&path, &spec, "overwrite")?;
    let note = serde_json::json!({
        "over": over,
        "group_axes": others,
        "statistics": "count of ok jobs per group; per column: count, mean, sample std (n - 1), p95 (linear between order statistics), max over the non-null values",
    });
    write_table(
        &path,
        &out,
        &[
            ("vbisweep.stats".to_string(), note.to_string()),
            ("vbisweep.spec".to_string(), spec.clone()),
        ],
    )?;
    Ok(StatsSummary {
        path,
        groups: groups.first_row.len(),
        rows: out.num_rows(),
        jobs: groups.of_job.len(),
        failed: groups.failed,
        group_axes: others,
    })
}

/// The stats table: the other axes, `table`, `point`, `car`, `count`, then the statistics of
/// every bridge column and every vehicles column (null in the rows of the other table).
fn stats_table(jobs: &Table, others: &[String], groups: &Groups, parts: &[Part]) -> Table {
    let keys: Vec<(usize, usize, i64)> = parts
        .iter()
        .enumerate()
        .flat_map(|(p, part)| part.buckets.keys().map(move |&(g, e)| (p, g, e)))
        .collect();
    let mut out = Table::new();
    let rows: Vec<usize> = keys.iter().map(|&(_, g, _)| groups.first_row[g]).collect();
    let picked = jobs.take_rows(&rows);
    for a in others {
        if let Some(c) = picked.columns.iter().find(|c| &c.name == a) {
            out.columns.push(c.clone());
        }
    }
    out.push(
        "table",
        ColumnData::Str(
            keys.iter()
                .map(|&(p, _, _)| parts[p].table.to_string())
                .collect(),
        ),
    );
    for (p, part) in parts.iter().enumerate() {
        let valid: Vec<bool> = keys.iter().map(|k| k.0 == p).collect();
        let ids = keys.iter().map(|&(_, _, e)| e).collect();
        out.push_nullable(part.entity, ColumnData::I64(ids), valid);
    }
    let count = keys
        .iter()
        .map(|&(_, g, _)| groups.size[g] as i64)
        .collect();
    out.push("count", ColumnData::I64(count));
    for (p, part) in parts.iter().enumerate() {
        for (c, name) in part.columns.iter().enumerate() {
            if DESCRIPTORS.contains(&name.as_str()) {
                // Where the point is: the same in every job, so one column, not statistics.
                let values = keys
                    .iter()
                    .map(|&(kp, g, e)| {
                        let v = (kp == p).then(|| part.buckets[&(g, e)][c].first().copied());
                        v.flatten().unwrap_or(f64::NAN)
                    })
                    .collect();
                out.push_f64_or_null(name.clone(), values);
                continue;
            }
            let mut counts = Vec::with_capacity(keys.len());
            let mut stats: [Vec<f64>; 4] = Default::default();
            for &(kp, g, e) in &keys {
                let (n, d) = if kp == p {
                    let values = &part.buckets[&(g, e)][c];
                    (values.len() as i64, describe(&mut values.clone()))
                } else {
                    (0, [f64::NAN; 4])
                };
                counts.push(n);
                for (s, v) in stats.iter_mut().zip(d) {
                    s.push(v);
                }
            }
            let valid = keys.iter().map(|k| k.0 == p).collect();
            out.push_nullable(format!("{name}_count"), ColumnData::I64(counts), valid);
            for (suffix, values) in STATISTICS[1..].iter().zip(stats) {
                out.push_f64_or_null(format!("{name}_{suffix}"), values);
            }
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
mod tests {
    use super::*;

    /// Mean, sample standard deviation, fractile and maximum by hand.
    #[test]
    fn describe_by_hand() {
        let mut x = [4.0, 1.0, 3.0, 2.0, 5.0];
        let [mean, std, p95, max] = describe(&mut x);
        assert_eq!(mean, 3.0);
        assert!((std - 2.5_f64.sqrt()).abs() < 1e-15);
        // Position 0.95 · 4 = 3.8 between 4 and 5.
        assert!((p95 - 4.8).abs() < 1e-12);
        assert_eq!(max, 5.0);
        let one = describe(&mut [7.0]);
        assert_eq!(one[0], 7.0);
        assert!(one[1].is_nan());
        assert_eq!(one[2], 7.0);
        assert!(describe(&mut []).iter().all(|v| v.is_nan()));
    }
}
