//! Reading the sweep tables of a report run: spectra (sorted x–y pairs), peaks and time
//! windows. Everything here is plain arithmetic on the tables `vbisweep run` writes.

use crate::error::{Error, Result};
use crate::output::Table;
use crate::plot::data::numeric;
use crate::plot::{load_rows, Filter, TableKind};
use crate::sweep::peaks::spectrum_peaks;
use std::path::Path;

/// A numeric column of a joined table.
pub fn column(t: &Table, name: &str) -> Result<Vec<f64>> {
    t.column(name).and_then(numeric).ok_or_else(|| {
        Error::Invalid(format!(
            "report: numeric column `{name}` missing; available: {}",
            t.column_names().join(", ")
        ))
    })
}

/// Rows of `kind` in `dir` joined with the jobs, filtered by `wheres` (`COLUMN OP VALUE`).
pub fn rows(dir: &Path, kind: TableKind, wheres: &[&str]) -> Result<Table> {
    let filters = wheres
        .iter()
        .map(|w| Filter::parse(w))
        .collect::<Result<Vec<_>>>()?;
    Ok(load_rows(dir, kind, &filters)?.table)
}

/// A spectrum: `(x, y)` pairs sorted by x (a response against speed, say).
pub type Spectrum = Vec<(f64, f64)>;

/// `(x, y)` pairs of the rows of `kind` in `dir` that satisfy `wheres`, sorted by x, with
/// non-finite pairs dropped.
pub fn spectrum(
    dir: &Path,
    kind: TableKind,
    wheres: &[&str],
    x: &str,
    y: &str,
) -> Result<Spectrum> {
    let t = rows(dir, kind, wheres)?;
    let (xs, ys) = (column(&t, x)?, column(&t, y)?);
    let mut v: Vec<(f64, f64)> = xs
        .into_iter()
        .zip(ys)
        .filter(|(a, b)| a.is_finite() && b.is_finite())
        .collect();
    v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    Ok(v)
}

/// The largest y with x in `[lo, hi]`.
pub fn argmax(sp: &[(f64, f64)], lo: f64, hi: f64) -> Option<(f64, f64)> {
    sp.iter()
        .filter(|p| p.0 >= lo && p.0 <= hi)
        .copied()
        .fold(None, |m: Option<(f64, f64)>, p| match m {
            Some(q) if q.1 >= p.1 => Some(q),
            _ => Some(p),
        })
}

/// The smallest y with x in `[lo, hi]`.
pub fn argmin(sp: &[(f64, f64)], lo: f64, hi: f64) -> Option<(f64, f64)> {
    sp.iter()
        .filter(|p| p.0 >= lo && p.0 <= hi)
        .copied()
        .fold(None, |m: Option<(f64, f64)>, p| match m {
            Some(q) if q.1 <= p.1 => Some(q),
            _ => Some(p),
        })
}

/// Half-width of the window in which a resonance peak is looked for around its predicted
/// speed: the larger of this, km/h, and [`PEAK_NEAR_REL`] of the speed.
pub const PEAK_NEAR_KMH: f64 = 6.0;
/// Relative half-width of the peak window (the cars' mass lowers the loaded bridge
/// frequencies by a few per cent, and S values are compared within ±0.02 of ~0.45-0.78).
pub const PEAK_NEAR_REL: f64 = 0.04;
/// Half-width of the window whose minima on either side a peak must rise above, km/h.
pub const PEAK_SIDE_KMH: f64 = 20.0;
/// How much a peak must rise above the minimum on each side (3 %).
pub const PEAK_RISE: f64 = 0.03;

/// Whether the spectrum has a resonance peak near `x0`: the largest value within
/// ±max([`PEAK_NEAR_KMH`], [`PEAK_NEAR_REL`] x0) of `x0` is a strict local maximum of the
/// spectrum (not at the edge of the sampled range) and rises by [`PEAK_RISE`] above the minimum
/// of the spectrum on each side within ±[`PEAK_SIDE_KMH`]. Returns the peak.
pub fn peak_near(sp: &[(f64, f64)], x0: f64) -> Option<(f64, f64)> {
    let near = PEAK_NEAR_KMH.max(PEAK_NEAR_REL * x0.abs());
    let (xp, yp) = argmax(sp, x0 - near, x0 + near)?;
    let i = sp.iter().position(|p| p.0 == xp)?;
    if i == 0 || i + 1 >= sp.len() || sp[i - 1].1 >= yp || sp[i + 1].1 >= yp {
        return None;
    }
    let left = argmin(sp, xp - PEAK_SIDE_KMH, xp)?.1;
    let right = argmin(sp, xp, xp + PEAK_SIDE_KMH)?.1;
    (yp >= (1.0 + PEAK_RISE) * left && yp >= (1.0 + PEAK_RISE) * right).then_some((xp, yp))
}

/// Share of a spectrum's largest value by which a peak must stand out (its prominence) to
/// count as a resonance peak. Tied to the spectrum's own scale because the spectra compared
/// differ in height (the middle-span impact factor of Fig. 15 falls from about 0.9 with 3
/// spans to about 0.35 with 7 under moving forces): a fixed floor low enough for the lowest
/// spectrum counts the ripple of the highest, whose ripple is larger in absolute terms. On
/// the Fig. 15 spectra (2 km/h grid) the ripple between resonances stands out by less than a
/// tenth of the maximum, the resonances, of the first and of the second order, by more.
pub const PEAK_PROMINENCE_SHARE: f64 = 0.1;

/// The resonance peaks of a spectrum: strict local maxima (not at its ends) whose
/// topographic prominence is at least [`PEAK_PROMINENCE_SHARE`] of the spectrum's largest
/// value, as `vbisweep peaks` finds them ([`crate::sweep::peaks::spectrum_peaks`]).
pub fn prominent_peaks(sp: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let Some(top) = argmax(sp, f64::NEG_INFINITY, f64::INFINITY) else {
        return Vec::new();
    };
    let samples: Vec<(f64, f64, usize)> =
        sp.iter().enumerate().map(|(i, p)| (p.0, p.1, i)).collect();
    spectrum_peaks(&samples, Some(PEAK_PROMINENCE_SHARE * top.1))
        .into_iter()
        .map(|(i, _)| sp[i])
        .collect()
}

/// The value of the spectrum at x (the nearest sample within `tol`).
pub fn at(sp: &[(f64, f64)], x: f64, tol: f64) -> Option<f64> {
    sp.iter()
        .filter(|p| (p.0 - x).abs() <= tol)
        .min_by(|a, b| (a.0 - x).abs().total_cmp(&(b.0 - x).abs()))
        .map(|p| p.1)
}

/// Largest |y| of a time history with t in `[t0, t1)`.
pub fn peak_abs_in(h: &[(f64, f64)], t0: f64, t1: f64) -> f64 {
    h.iter()
        .filter(|p| p.0 >= t0 && p.0 < t1)
        .fold(0.0, |m, p| m.max(p.1.abs()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::peaks::prominence;

    #[test]
    fn prominence_is_measured_to_the_higher_of_the_two_bases() {
        let sp: Vec<(f64, f64)> = [0.0, 2.0, 1.0, 5.0, 0.5, 3.0, 2.5, 2.8, 0.0]
            .iter()
            .enumerate()
            .map(|(i, &y)| (i as f64, y))
            .collect();
        // 2.0: a higher sample (5.0) on the right, the lowest value before it is 1.0; on the
        // left the edge, lowest 0.0: 2.0 - max(0.0, 1.0).
        assert_eq!(prominence(&sp, 1), 1.0);
        // The highest sample: its bases are the lowest values on each side.
        assert_eq!(prominence(&sp, 3), 5.0);
        // 3.0: left base 0.5 (before 5.0), right base 0.0 (the end): 3.0 - 0.5.
        assert_eq!(prominence(&sp, 5), 2.5);
        // 2.8: left base 2.5 (before 3.0).
        assert!((prominence(&sp, 7) - 0.3).abs() < 1e-12);
        // A tenth of 5.0 is 0.5: the ripple at 2.8 does not count.
        let peaks: Vec<f64> = prominent_peaks(&sp).iter().map(|p| p.0).collect();
        assert_eq!(peaks, [1.0, 3.0, 5.0]);
        assert!(prominent_peaks(&[]).is_empty());
    }

    #[test]
    fn peaks_are_found_and_counted() {
        // Two bumps on a slope, one shoulder that does not rise enough.
        let sp: Vec<(f64, f64)> = (0..200)
            .map(|i| {
                let x = i as f64;
                let bump = |c: f64, w: f64, a: f64| a * (-((x - c) / w).powi(2)).exp();
                (
                    x,
                    1.0 + 0.002 * x
                        + bump(50.0, 4.0, 2.0)
                        + bump(120.0, 4.0, 1.0)
                        + bump(170.0, 30.0, 0.01),
                )
            })
            .collect();
        assert_eq!(peak_near(&sp, 52.0).map(|p| p.0), Some(50.0));
        assert_eq!(peak_near(&sp, 118.0).map(|p| p.0), Some(120.0));
        assert!(peak_near(&sp, 85.0).is_none());
        assert!(peak_near(&sp, 170.0).is_none());
        // The wide shoulder at 170 is no local maximum (the slope outgrows it), and the
        // largest value at the end of the range is none either.
        let peaks: Vec<f64> = prominent_peaks(&sp).iter().map(|p| p.0).collect();
        assert_eq!(peaks, [50.0, 120.0]);
        assert_eq!(argmin(&sp, 60.0, 100.0).map(|p| p.0 > 60.0), Some(true));
        assert_eq!(at(&sp, 50.2, 0.5), Some(sp[50].1));
        assert_eq!(at(&sp, 50.2, 0.1), None);
    }
}
