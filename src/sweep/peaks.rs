//! The peaks of a finished sweep's spectra (`vbisweep peaks DIR --y COL`): for every spectrum
//! — one per combination of the sweep's other axes, per observation point for a bridge-table
//! column, and per value of `--series` — its resonance peaks along the x axis (the speed by
//! default), each with its value, its prominence and the nearest closed-form critical speed
//! v_i = f d / i (EN 1991-2 §6.4.6.2; the seed's Eqs. 17–19), in `DIR/peaks.parquet`.
//!
//! A peak is a strict local maximum of the spectrum, not at its ends, whose topographic
//! prominence is at least `--min-prominence` (default a tenth of the spectrum's largest
//! |value|). The critical speed nearest to a peak is read from the job's own S^B and L/d:
//! v_i = f d / i is S^B_i = 1 / (i L/d), so i is the whole number nearest 1 / (S^B L/d) and
//! v_i = v S^B_i / S^B. The S^B is the lateral one (`s_b_lateral`) for a column whose name
//! says `radial` or `lateral`, the vertical one otherwise.

use crate::error::{Error, Result};
use crate::output::{read_table, write_table, ColumnData, Table};
use crate::sweep::folder::{refuse_unless_ours, FolderLock, Layout};
use crate::sweep::stats::{finished_jobs, show};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// What `vbisweep peaks` is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakRequest {
    /// The spectrum's values: a numeric column of jobs.parquet or bridge.parquet.
    pub y: String,
    /// The spectrum's abscissa: a numeric column of jobs.parquet (`train.speed_kmh` when
    /// it is an axis, else `speed_kmh`).
    pub x: Option<String>,
    /// A further column of the y table that separates spectra (any type).
    pub series: Option<String>,
    /// Smallest prominence of a peak (in the unit of y); default a tenth of each spectrum's
    /// largest |value|.
    pub min_prominence: Option<f64>,
}

/// One peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    /// The spectrum: `key=value, …` of the other axes, the point and the series.
    pub spectrum: String,
    /// The job at the peak.
    pub job_index: u64,
    /// The x value there.
    pub x: f64,
    /// The job's speed, km/h.
    pub speed_kmh: f64,
    /// The job's S^B (vertical or lateral, see the module docs).
    pub s_b: f64,
    /// The peak's value.
    pub value: f64,
    /// Its prominence.
    pub prominence: f64,
    /// The order i of the nearest critical speed (0 when the job has no L/d).
    pub order: u64,
    /// The nearest critical speed f d / i, km/h (NaN without L/d).
    pub critical_speed_kmh: f64,
}

/// What `write_peaks` found and wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct PeaksSummary {
    /// `DIR/peaks.parquet`.
    pub path: PathBuf,
    /// The x column used.
    pub x: String,
    /// The peaks, spectrum by spectrum in the order they first appear, each in increasing x.
    pub peaks: Vec<Peak>,
    /// Spectra searched.
    pub spectra: usize,
}

/// One row of a spectrum: its x, y and the jobs-table row it came from.
type Sample = (f64, f64, usize);

/// Find the peaks of the spectra of the sweep in `dir` and write `DIR/peaks.parquet`.
pub fn write_peaks(dir: &Path, req: &PeakRequest) -> Result<PeaksSummary> {
    let (jobs_path, jobs, spec, axes) = finished_jobs(dir)?;
    let x = match &req.x {
        Some(x) => x.clone(),
        None if axes.iter().any(|a| a == "train.speed_kmh") => "train.speed_kmh".to_string(),
        None => "speed_kmh".to_string(),
    };
    let xs = floats(&jobs, &x)
        .ok_or_else(|| flag_error("--x", &x, "a numeric column of jobs.parquet"))?;
    let (y_table, y_path) = if jobs.column(&req.y).is_some() {
        (None, jobs_path.clone())
    } else {
        let path = dir.join("bridge.parquet");
        (Some(read_table(&path)?.0), path)
    };
    let y_rows = y_table.as_ref().unwrap_or(&jobs);
    let ys = floats(y_rows, &req.y).ok_or_else(|| {
        flag_error(
            "--y",
            &req.y,
            "a numeric column of jobs.parquet or bridge.parquet (e.g. impact_factor_vertical, \
             peak_deck_accel_m_s2)",
        )
    })?;
    let series =
        match &req.series {
            Some(s) => Some(y_rows.column(s).ok_or_else(|| {
                flag_error("--series", s, "a column of the table that holds --y")
            })?),
            None => None,
        };
    if let Some(p) = req.min_prominence {
        if !(p.is_finite() && p >= 0.0) {
            return Err(flag_error(
                "--min-prominence",
                &p.to_string(),
                "a prominence of 0 or more, in the unit of --y",
            ));
        }
    }
    let job_row = job_rows(&jobs, y_table.as_ref(), &y_path)?;
    let ok = ok_rows(&jobs);
    let other: Vec<(&String, &ColumnData)> = axes
        .iter()
        .filter(|a| **a != x)
        .filter_map(|a| jobs.column(a).map(|c| (a, c)))
        .collect();
    let points = y_table.as_ref().and_then(|t| match t.column("point") {
        Some(ColumnData::I64(p)) => Some(p.clone()),
        _ => None,
    });

    // The spectra, in the order their first row appears.
    let mut order: Vec<String> = Vec::new();
    let mut spectra: BTreeMap<String, Vec<Sample>> = BTreeMap::new();
    for (r, &j) in job_row.iter().enumerate() {
        if !ok[j] || !ys[r].is_finite() || !xs[j].is_finite() {
            continue;
        }
        let mut parts: Vec<String> = other
            .iter()
            .map(|(name, c)| format!("{name}={}", show(c, j)))
            .collect();
        if let Some(p) = &points {
            parts.push(format!("point={}", p[r]));
        }
        if let (Some(name), Some(c)) = (&req.series, series) {
            parts.push(format!("{name}={}", show(c, r)));
        }
        let key = parts.join(", ");
        let entry = spectra.entry(key.clone()).or_insert_with(|| {
            order.push(key);
            Vec::new()
        });
        entry.push((xs[j], ys[r], j));
    }
    let s_b_name = if req.y.contains("radial") || req.y.contains("lateral") {
        "s_b_lateral"
    } else {
        "s_b_vertical"
    };
    let critical = Critical {
        speed: floats(&jobs, "speed_kmh"),
        s_b: floats(&jobs, s_b_name),
        l_over_d: floats(&jobs, "l_over_d"),
        index: match jobs.column("job_index") {
            Some(ColumnData::U64(v)) => v.clone(),
            _ => (0..jobs.num_rows() as u64).collect(),
        },
    };
    let mut peaks = Vec::new();
    for key in &order {
        let mut samples = spectra.remove(key).unwrap_or_default();
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (i, prom) in spectrum_peaks(&samples, req.min_prominence) {
            peaks.push(critical.peak(key, samples[i], prom));
        }
    }
    let path = dir.join("peaks.parquet");
    let _lock = FolderLock::acquire(&Layout::new(dir, None))?;
    refuse_unless_ours(&path, &spec, "overwrite")?;
    let note = serde_json::json!({ "y": req.y, "x": x, "series": req.series,
        "min_prominence": req.min_prominence });
    write_table(
        &path,
        &peaks_table(&peaks),
        &[
            ("vbisweep.peaks".to_string(), note.to_string()),
            ("vbisweep.spec".to_string(), spec),
        ],
    )?;
    Ok(PeaksSummary {
        path,
        x,
        spectra: order.len(),
        peaks,
    })
}

/// The jobs-table columns the critical speed is read from.
struct Critical {
    speed: Option<Vec<f64>>,
    s_b: Option<Vec<f64>>,
    l_over_d: Option<Vec<f64>>,
    index: Vec<u64>,
}

impl Critical {
    /// The peak of spectrum `key` at `(x, y, job row)` with prominence `prominence`.
    fn peak(&self, key: &str, (x, value, j): Sample, prominence: f64) -> Peak {
        let at = |c: &Option<Vec<f64>>| c.as_ref().map_or(f64::NAN, |v| v[j]);
        let (speed_kmh, s_b, l_over_d) = (at(&self.speed), at(&self.s_b), at(&self.l_over_d));
        let (order, critical_speed_kmh) = nearest_critical(speed_kmh, s_b, l_over_d);
        Peak {
            spectrum: key.to_string(),
            job_index: self.index[j],
            x,
            speed_kmh,
            s_b,
            value,
            prominence,
            order,
            critical_speed_kmh,
        }
    }
}

/// The order i ≥ 1 and speed (km/h) of the critical speed v_i = f d / i nearest a job at
/// `speed_kmh` with `s_b` and `l_over_d`; (0, NaN) when they do not give one.
pub fn nearest_critical(speed_kmh: f64, s_b: f64, l_over_d: f64) -> (u64, f64) {
    if !(s_b > 0.0 && l_over_d > 0.0 && speed_kmh.is_finite()) {
        return (0, f64::NAN);
    }
    // S^B_i = 1 / (i L/d) falls with i: the nearest in speed is one of the two orders
    // around 1 / (S^B L/d).
    let ratio = 1.0 / (s_b * l_over_d);
    let speed_of = |i: f64| speed_kmh * (1.0 / (i * l_over_d)) / s_b;
    let lo = ratio.floor().max(1.0);
    let best = [lo, lo + 1.0]
        .into_iter()
        .min_by(|a, b| {
            (speed_of(*a) - speed_kmh)
                .abs()
                .total_cmp(&(speed_of(*b) - speed_kmh).abs())
        })
        .unwrap_or(lo);
    (best as u64, speed_of(best))
}

/// The peaks of one spectrum sorted by x: (sample index, prominence) of every strict local
/// maximum not at an end whose prominence reaches `min_prominence` (default a tenth of the
/// largest |value|).
pub fn spectrum_peaks(samples: &[Sample], min_prominence: Option<f64>) -> Vec<(usize, f64)> {
    let sp: Vec<(f64, f64)> = samples.iter().map(|s| (s.0, s.1)).collect();
    let top = sp.iter().map(|p| p.1.abs()).fold(0.0, f64::max);
    let floor = min_prominence.unwrap_or(0.1 * top);
    (1..sp.len().saturating_sub(1))
        .filter(|&i| sp[i - 1].1 < sp[i].1 && sp[i + 1].1 < sp[i].1)
        .map(|i| (i, prominence(&sp, i)))
        .filter(|&(_, p)| p >= floor)
        .collect()
}

/// Topographic prominence of the sample at `i`: its height above the higher of the two lowest
/// values between it and the nearest strictly higher sample on each side (or the end of the
/// spectrum on a side with none), as `scipy.signal.peak_prominences` defines it.
pub fn prominence(sp: &[(f64, f64)], i: usize) -> f64 {
    let y = sp[i].1;
    let base = |side: &mut dyn Iterator<Item = &(f64, f64)>| {
        side.take_while(|p| p.1 <= y).fold(y, |m, p| m.min(p.1))
    };
    let left = base(&mut sp[..i].iter().rev());
    let right = base(&mut sp[i + 1..].iter());
    y - left.max(right)
}

/// An error naming a command-line flag, its value and what was expected.
fn flag_error(flag: &str, value: &str, expected: &str) -> Error {
    Error::Invalid(format!(
        "vbisweep peaks {flag} {value}: not accepted; expected {expected}"
    ))
}

/// A numeric column as floats (integers converted), or `None` when absent or not numeric.
pub(crate) fn floats(t: &Table, name: &str) -> Option<Vec<f64>> {
    let valid = t.column_valid(name);
    let ok = |i: usize| valid.as_ref().is_none_or(|v| v[i]);
    let v: Vec<f64> = match t.column(name)? {
        ColumnData::F64(v) => v.clone(),
        ColumnData::I64(v) => v.iter().map(|&x| x as f64).collect(),
        ColumnData::U64(v) => v.iter().map(|&x| x as f64).collect(),
        _ => return None,
    };
    Some(
        v.into_iter()
            .enumerate()
            .map(|(i, x)| if ok(i) { x } else { f64::NAN })
            .collect(),
    )
}

/// For every row of the y table, its row in the jobs table (the jobs table itself: the
/// identity; the bridge table: by job_index).
fn job_rows(jobs: &Table, y_table: Option<&Table>, y_path: &Path) -> Result<Vec<usize>> {
    let Some(t) = y_table else {
        return Ok((0..jobs.num_rows()).collect());
    };
    let (Some(ColumnData::U64(job_ids)), Some(ColumnData::U64(row_ids))) =
        (jobs.column("job_index"), t.column("job_index"))
    else {
        return Err(Error::output(y_path, "no integer job_index column"));
    };
    let row_of: BTreeMap<u64, usize> = job_ids.iter().enumerate().map(|(r, &j)| (j, r)).collect();
    row_ids
        .iter()
        .map(|j| {
            row_of.get(j).copied().ok_or_else(|| {
                Error::output(y_path, format!("job_index {j} is not in jobs.parquet"))
            })
        })
        .collect()
}

/// Whether each job ran (`status` = ok).
fn ok_rows(jobs: &Table) -> Vec<bool> {
    match jobs.column("status") {
        Some(ColumnData::Str(s)) => s.iter().map(|x| x == "ok").collect(),
        _ => vec![true; jobs.num_rows()],
    }
}

/// `peaks.parquet`: one row per peak.
fn peaks_table(peaks: &[Peak]) -> Table {
    let f = |g: fn(&Peak) -> f64| ColumnData::F64(peaks.iter().map(g).collect());
    let mut t = Table::new();
    t.push(
        "spectrum",
        ColumnData::Str(peaks.iter().map(|p| p.spectrum.clone()).collect()),
    );
    t.push(
        "job_index",
        ColumnData::U64(peaks.iter().map(|p| p.job_index).collect()),
    );
    t.push("x", f(|p| p.x));
    t.push("speed_kmh", f(|p| p.speed_kmh));
    t.push("s_b", f(|p| p.s_b));
    t.push("value", f(|p| p.value));
    t.push("prominence", f(|p| p.prominence));
    t.push(
        "critical_order",
        ColumnData::U64(peaks.iter().map(|p| p.order).collect()),
    );
    t.push_f64_or_null(
        "critical_speed_kmh",
        peaks.iter().map(|p| p.critical_speed_kmh).collect(),
    );
    t.push_f64_or_null(
        "speed_minus_critical_kmh",
        peaks
            .iter()
            .map(|p| p.speed_kmh - p.critical_speed_kmh)
            .collect(),
    );
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_nearest_critical_speed_is_f_d_over_i() {
        // L/d = 32/25; at S^B = 1/(i L/d) the job is at its critical speed of order i.
        let ld = 32.0 / 25.0;
        for i in 1..5 {
            let s_b = 1.0 / (i as f64 * ld);
            let (order, v) = nearest_critical(300.0, s_b, ld);
            assert_eq!(order, i);
            assert!((v - 300.0).abs() < 1e-9, "{v}");
        }
        // Between orders 1 and 2 (S^B from 0.39 to 0.78): the nearer in speed.
        let (order, v) = nearest_critical(300.0, 0.7, ld);
        assert_eq!(order, 1);
        assert!((v - 300.0 * (1.0 / ld) / 0.7).abs() < 1e-9);
        assert_eq!(nearest_critical(300.0, 0.7, f64::NAN).0, 0);
    }

    #[test]
    fn peaks_are_the_prominent_strict_maxima_inside_the_range() {
        let ys = [0.0, 1.0, 0.5, 0.52, 0.4, 2.0, 1.0, 3.0];
        let samples: Vec<Sample> = ys
            .iter()
            .enumerate()
            .map(|(i, &y)| (i as f64, y, i))
            .collect();
        // 1.0 (prominence 0.6) and 2.0 (1.0) stand out by a tenth of 3.0; the ripple at 0.52
        // (0.02) does not; 3.0 is at the end.
        let found = spectrum_peaks(&samples, None);
        assert_eq!(found.iter().map(|p| p.0).collect::<Vec<_>>(), vec![1, 5]);
        assert!((found[0].1 - 0.6).abs() < 1e-12, "{found:?}");
        assert!((found[1].1 - 1.0).abs() < 1e-12, "{found:?}");
        assert_eq!(spectrum_peaks(&samples, Some(0.0)).len(), 3);
    }
}
