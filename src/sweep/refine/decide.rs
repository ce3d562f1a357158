//! Where a spectrum needs more jobs: around each of its prominent peaks, until the peak's
//! location and value are known to the refinement's tolerances.
//!
//! A peak is a strict local maximum at x_m, not at an end of the range (as in `vbisweep
//! peaks`), with computed neighbours x_a < x_m < x_b. The parabola through the three points
//! models the peak: its vertex x_v is the estimated location, and its rise above y_m the
//! value still unknown. The peak is done when the neighbours lie within 4 tolerances of x_m
//! (so the parabola is a local model), the vertex within half a tolerance of x_m, and the
//! rise within `value_tolerance · |y_m|`. Until then a round adds x_v and x_v ± 2 tolerances
//! (the next round's bracket) while a neighbour is farther, x_v alone once both are near, and
//! x_m ± tolerance/2 once the location is known but not the value (a sharp peak). A point nearer than a sixteenth of the tolerance to a computed one is
//! not added. The decisions depend on the computed values only, so they are the same for any
//! thread count.

use super::settings::{Refinement, MAX_PEAKS};

/// Closest new point to a computed one, as a fraction of the tolerance.
const FINEST_GAP: f64 = 1.0 / 16.0;
/// Widest bracket, in tolerances, in which the parabola is taken as the peak's local model.
const MODEL_WIDTH: f64 = 4.0;

/// The new axis values one spectrum needs, sorted and distinct; `samples` are its (x, y)
/// points sorted by x with distinct x.
pub fn new_points(samples: &[(f64, f64)], r: &Refinement) -> Vec<f64> {
    let mut out: Vec<f64> = peak_points(samples, r)
        .into_iter()
        .flat_map(|p| p.points)
        .collect();
    out.sort_by(f64::total_cmp);
    out.dedup();
    out
}

/// The points one peak needs.
#[derive(Debug, Clone, PartialEq)]
pub struct PeakPoints {
    /// The peak's prominence as a fraction of its spectrum's largest |value|.
    pub prominence: f64,
    /// Where the peak is now.
    pub x: f64,
    /// The points to add (none when the peak is known).
    pub points: Vec<f64>,
}

/// The peaks of a spectrum that are not known yet, with the points each needs; `samples`
/// are its (x, y) points sorted by x with distinct x. A peak counts when it rises at least
/// `prominence` of the largest |value| above the deeper of the two valleys beside it (down
/// to the next maximum or the end on each side). Unlike the topographic prominence of
/// `vbisweep peaks`, this keeps the lower of two close peaks of similar height, which a
/// coarse grid may well have the wrong way round.
pub fn peak_points(samples: &[(f64, f64)], r: &Refinement) -> Vec<PeakPoints> {
    let y: Vec<f64> = samples.iter().map(|s| s.1).collect();
    let top = y.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let maxima: Vec<usize> = (1..y.len().saturating_sub(1))
        .filter(|&i| y[i - 1] < y[i] && y[i + 1] < y[i])
        .collect();
    let valley =
        |from: usize, to: usize| y[from..=to].iter().copied().fold(f64::INFINITY, f64::min);
    maxima
        .iter()
        .enumerate()
        .filter_map(|(k, &i)| {
            let left = valley(if k == 0 { 0 } else { maxima[k - 1] }, i);
            let right = valley(i, maxima.get(k + 1).copied().unwrap_or(y.len() - 1));
            let rise = y[i] - left.min(right);
            (rise >= r.prominence * top && rise > 0.0).then(|| PeakPoints {
                prominence: rise / top,
                x: samples[i].0,
                points: around(samples, i, r),
            })
        })
        .filter(|p| !p.points.is_empty())
        .collect()
}

/// The peaks refined in a round, of all the spectra of one group of jobs: the
/// [`MAX_PEAKS`] most prominent (ties by location), which bounds the jobs a round adds.
pub fn most_prominent(mut peaks: Vec<PeakPoints>) -> Vec<PeakPoints> {
    peaks.sort_by(|a, b| {
        b.prominence
            .total_cmp(&a.prominence)
            .then(a.x.total_cmp(&b.x))
    });
    peaks.truncate(MAX_PEAKS);
    peaks
}

/// The points to add around the peak at sample `i`.
fn around(s: &[(f64, f64)], i: usize, r: &Refinement) -> Vec<f64> {
    let (a, m, b) = (s[i - 1], s[i], s[i + 1]);
    let (vertex, rise) = parabola_vertex(a, m, b);
    let bracketed =
        m.0 - a.0 <= MODEL_WIDTH * r.tolerance && b.0 - m.0 <= MODEL_WIDTH * r.tolerance;
    let located = bracketed && (vertex - m.0).abs() <= 0.5 * r.tolerance;
    let settled = rise <= r.value_tolerance * m.1.abs();
    if located && settled {
        return Vec::new();
    }
    let candidates = if located {
        vec![m.0 - 0.5 * r.tolerance, m.0 + 0.5 * r.tolerance]
    } else if bracketed {
        vec![vertex]
    } else {
        let w = 2.0 * r.tolerance;
        vec![vertex - w, vertex, vertex + w]
    };
    let apart = r.tolerance * FINEST_GAP;
    candidates
        .into_iter()
        .filter(|&x| x > a.0 && x < b.0)
        .filter(|&x| [a.0, m.0, b.0].iter().all(|&p| (x - p).abs() > apart))
        .collect()
}

/// The vertex x of the parabola through three points, the middle one highest, and how far
/// the parabola rises there above the middle one. The vertex lies between the midpoints of
/// the two gaps; a parabola that does not curve down gives the middle point and 0.
pub fn parabola_vertex(a: (f64, f64), m: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    // p(u) = y_m + B u + A u², u = x − x_m: through (d0, e0) and (d2, e2).
    let (d0, e0) = (a.0 - m.0, a.1 - m.1);
    let (d2, e2) = (b.0 - m.0, b.1 - m.1);
    let curvature = (e0 / d0 - e2 / d2) / (d0 - d2);
    let slope = e0 / d0 - curvature * d0;
    if curvature < 0.0 {
        (
            m.0 - slope / (2.0 * curvature),
            slope * slope / (-4.0 * curvature),
        )
    } else {
        (m.0, 0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(tolerance: f64) -> Refinement {
        Refinement {
            on: vec!["impact_factor_vertical".into()],
            tolerance,
            value_tolerance: 0.002,
            max_rounds: 8,
            prominence: 0.1,
        }
    }

    fn sample(f: &impl Fn(f64) -> f64, xs: &[f64]) -> Vec<(f64, f64)> {
        xs.iter().map(|&x| (x, f(x))).collect()
    }

    #[test]
    fn the_vertex_of_a_parabola_is_exact() {
        // y = 5 − 2 (x − 1.3)²: the vertex is (1.3, 5), and 5 − y(1) above the middle point.
        let f = |x: f64| 5.0 - 2.0 * (x - 1.3) * (x - 1.3);
        let (x, rise) = parabola_vertex((0.0, f(0.0)), (1.0, f(1.0)), (3.0, f(3.0)));
        assert!((x - 1.3).abs() < 1e-12, "{x}");
        assert!((rise - (5.0 - f(1.0))).abs() < 1e-12, "{rise}");
        assert_eq!(
            parabola_vertex((0.0, 1.0), (1.0, 2.0), (2.0, 3.0)),
            (1.0, 0.0)
        );
    }

    /// Rounds until no new point: the points and the number of rounds.
    fn refine(
        f: impl Fn(f64) -> f64,
        mut xs: Vec<f64>,
        r: &Refinement,
    ) -> (Vec<(f64, f64)>, usize) {
        let mut rounds = 0;
        loop {
            let new = new_points(&sample(&f, &xs), r);
            if new.is_empty() {
                return (sample(&f, &xs), rounds);
            }
            assert!(new.len() <= 3, "{new:?}");
            xs.extend(new);
            xs.sort_by(f64::total_cmp);
            rounds += 1;
            assert!(rounds <= 12);
        }
    }

    #[test]
    fn a_resonance_peak_is_located_in_a_few_rounds() {
        // A damped resonance curve peaking at 313.7 on a 10-step grid.
        let f = |x: f64| 1.0 / (((x - 313.7) / 6.0).powi(2) + 0.05);
        let grid: Vec<f64> = (0..41).map(|i| 100.0 + 10.0 * i as f64).collect();
        let (s, rounds) = refine(f, grid, &settings(0.25));
        let best = s
            .iter()
            .copied()
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        assert!((best.0 - 313.7).abs() <= 0.25, "{best:?}");
        assert!((f(313.7) - best.1) / f(313.7) <= 0.002);
        assert!(s.len() <= 41 + 10, "{} points in {rounds} rounds", s.len());
    }

    #[test]
    fn ends_and_small_ripples_are_not_refined() {
        let r = settings(0.25);
        // Rising to the end of the range: no interior maximum.
        assert!(new_points(&sample(&|x| x, &[1.0, 2.0, 3.0, 4.0]), &r).is_empty());
        assert!(
            most_prominent(vec![
                PeakPoints {
                    prominence: 0.5,
                    x: 1.0,
                    points: vec![1.0]
                };
                20
            ])
            .len()
                == MAX_PEAKS
        );
        // A ripple of 1 % of the largest value between two peaks stands out from neither
        // valley beside it: only the peaks at 1 and 5 get points, each the parabola's vertex
        // and the points two tolerances beside it (the neighbours are farther than four).
        let s = [
            (0.0, 0.0),
            (1.0, 1.0),
            (2.0, 0.5),
            (3.0, 0.51),
            (4.0, 0.5),
            (5.0, 1.2),
            (6.0, 0.0),
        ];
        let new = new_points(&s, &settings(0.2));
        assert_eq!(new.len(), 6, "{new:?}");
        assert!(new.iter().all(|x| !(2.0..=4.0).contains(x)), "{new:?}");
        let vertex = 1.0 + 0.25 / 1.5;
        let want = [vertex - 0.4, vertex, vertex + 0.4];
        assert!(
            new.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-12),
            "{new:?}"
        );
        // Neighbours within four tolerances: the vertex alone.
        let r = settings(0.25);
        assert_eq!(new_points(&s[..4], &r), vec![vertex]);
    }

    #[test]
    fn the_lower_of_twin_peaks_is_refined_too() {
        // The grid sees 0.0947 at 170 and 0.0956 at 190 with a dip of 0.0876 between (the
        // Sec. 4.3 multibody spectrum at the middle span): both rise far above the valley
        // on their outer side.
        let s = [
            (150.0, 0.02),
            (160.0, 0.0475),
            (170.0, 0.0947),
            (180.0, 0.0876),
            (190.0, 0.0956),
            (200.0, 0.0383),
            (210.0, 0.02),
        ];
        let found = peak_points(&s, &settings(0.25));
        assert_eq!(
            found.iter().map(|p| p.x).collect::<Vec<_>>(),
            vec![170.0, 190.0]
        );
    }

    #[test]
    fn a_sharp_located_peak_gets_points_half_a_tolerance_beside_it() {
        let r = settings(1.0);
        // Neighbours within 4 tolerances, the vertex near the middle, but a kink: the
        // parabola rises well above the middle point.
        let s = [(0.0, 0.0), (2.0, 10.0), (3.0, 0.0)];
        assert_eq!(new_points(&s, &r), vec![1.5, 2.5]);
        // Points nearer than a sixteenth of the tolerance to a computed one are left out.
        let fine = [(1.0, 0.0), (2.0, 10.0), (2.52, 0.0)];
        assert_eq!(new_points(&fine, &r), vec![1.5]);
    }
}
