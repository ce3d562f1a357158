//! The `refine` table of a numeric range axis and the `--refine` option: which outputs'
//! peaks are refined, to what tolerance, in how many rounds.
//!
//! ```toml
//! [[sweep.axis]]
//! key = "train.speed_kmh"
//! from = 100.0
//! to = 500.0
//! step = 10.0
//! refine = { on = ["impact_factor_vertical"], tolerance = 0.25, max_rounds = 8 }
//! ```

use crate::design::JobChecks;
use crate::error::{Error, Result};
use crate::output::RecordColumn;
use crate::simulation::JobOutcome;
use crate::solver::ObsResult;

/// How the peaks of a refined axis's spectra are refined.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// Outputs whose peaks are refined: numeric columns of jobs.parquet or bridge.parquet.
    pub on: Vec<String>,
    /// The distance, in the axis's unit, to which a peak's location is wanted: it is known
    /// when the parabola through its best job and the neighbours (within 4 tolerances) has
    /// its vertex within half a tolerance of the best job.
    pub tolerance: f64,
    /// Its value is known when the parabola through it and its neighbours rises at most this
    /// fraction above it.
    pub value_tolerance: f64,
    /// Most refinement rounds after the coarse grid.
    pub max_rounds: usize,
    /// Smallest prominence of a refined peak, as a fraction of its spectrum's largest |value|.
    pub prominence: f64,
}

/// Default [`Refinement::value_tolerance`]: 0.2 %.
pub const DEFAULT_VALUE_TOLERANCE: f64 = 0.002;
/// Default [`Refinement::max_rounds`].
pub const DEFAULT_MAX_ROUNDS: usize = 8;
/// Default [`Refinement::prominence`], as in `vbisweep peaks`.
pub const DEFAULT_PROMINENCE: f64 = 0.1;
/// Largest [`Refinement::max_rounds`].
pub const MAX_ROUNDS: usize = 20;
/// Most peaks refined per round and combination of the other axes (the most prominent of
/// all its spectra), which bounds the jobs a round can add.
pub const MAX_PEAKS: usize = 16;

const KEYS: [&str; 5] = [
    "on",
    "tolerance",
    "value_tolerance",
    "max_rounds",
    "prominence",
];

impl Refinement {
    /// The settings as JSON (part of the sweep's specification, so a refined sweep's folder
    /// is not taken for its coarse grid's).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "on": self.on,
            "tolerance": self.tolerance,
            "value_tolerance": self.value_tolerance,
            "max_rounds": self.max_rounds,
            "prominence": self.prominence,
        })
    }

    /// The most jobs the refinement rounds can add to a coarse grid of `coarse` jobs whose
    /// refined axis has `axis_len` points: every round, at most three per refined peak and
    /// [`MAX_PEAKS`] peaks per combination of the other axes.
    pub fn most_added_jobs(&self, coarse: usize, axis_len: usize) -> usize {
        let groups = coarse / axis_len.max(1);
        groups
            .saturating_mul(MAX_PEAKS)
            .saturating_mul(3 * self.max_rounds)
    }
}

/// Parse `refine = {…}` of the axis `origin` in `file`.
pub fn parse(file: &str, origin: &str, v: &toml::Value) -> Result<Refinement> {
    let at = |k: &str| format!("{origin}.refine.{k}");
    let toml::Value::Table(t) = v else {
        return Err(Error::input(
            file,
            format!("{origin}.refine"),
            v,
            "a table such as { on = [\"impact_factor_vertical\"], tolerance = 0.25 }",
        ));
    };
    if let Some(k) = t.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(Error::input(
            file,
            at(k),
            &t[k],
            format!("one of {} (unknown key)", KEYS.join(", ")),
        ));
    }
    let on = match t.get("on") {
        Some(toml::Value::String(s)) => vec![s.clone()],
        Some(toml::Value::Array(a)) if !a.is_empty() && a.iter().all(|x| x.is_str()) => a
            .iter()
            .filter_map(|x| x.as_str().map(str::to_string))
            .collect(),
        other => {
            return Err(Error::input(
                file,
                at("on"),
                other.map_or("<missing>".to_string(), |o| o.to_string()),
                "a non-empty list of output columns, e.g. [\"impact_factor_vertical\"]",
            ))
        }
    };
    let number = |k: &str| -> Result<Option<f64>> {
        match t.get(k) {
            None => Ok(None),
            Some(toml::Value::Float(f)) => Ok(Some(*f)),
            Some(toml::Value::Integer(i)) => Ok(Some(*i as f64)),
            Some(x) => Err(Error::input(file, at(k), x, "a number")),
        }
    };
    let tolerance = number("tolerance")?.ok_or_else(|| {
        Error::input(
            file,
            at("tolerance"),
            "<missing>",
            "the distance, in the axis's unit, to which a peak's location is wanted (e.g. 0.25 \
             km/h)",
        )
    })?;
    let max_rounds = match t.get("max_rounds") {
        None => DEFAULT_MAX_ROUNDS,
        Some(toml::Value::Integer(n)) if (1..=MAX_ROUNDS as i64).contains(n) => *n as usize,
        Some(x) => {
            return Err(Error::input(
                file,
                at("max_rounds"),
                x,
                format!("a whole number of rounds from 1 to {MAX_ROUNDS}"),
            ))
        }
    };
    let r = Refinement {
        on,
        tolerance,
        value_tolerance: number("value_tolerance")?.unwrap_or(DEFAULT_VALUE_TOLERANCE),
        max_rounds,
        prominence: number("prominence")?.unwrap_or(DEFAULT_PROMINENCE),
    };
    check(&r, file, &at(""))?;
    Ok(r)
}

/// Parse `--refine KEY=COL[,COL…][:TOLERANCE[:ROUNDS]]`: the axis key and its refinement.
pub fn parse_cli(text: &str) -> Result<(String, Refinement)> {
    let form = "KEY=COL[,COL…]:TOLERANCE[:ROUNDS], e.g. \
                train.speed_kmh=impact_factor_vertical:0.25";
    let bad = |value: &str, expected: String| Error::input("--refine", text, value, expected);
    let Some((key, rhs)) = text.split_once('=') else {
        return Err(bad("(no `=`)", form.to_string()));
    };
    let parts: Vec<&str> = rhs.split(':').map(str::trim).collect();
    let on: Vec<String> = parts[0]
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(str::to_string)
        .collect();
    if on.is_empty() || parts.len() < 2 || parts.len() > 3 {
        return Err(bad(rhs, form.to_string()));
    }
    let tolerance: f64 = parts[1]
        .parse()
        .map_err(|_| bad(parts[1], format!("a tolerance number in {form}")))?;
    let max_rounds = match parts.get(2) {
        None => DEFAULT_MAX_ROUNDS,
        Some(p) => match p.parse::<usize>() {
            Ok(n) if (1..=MAX_ROUNDS).contains(&n) => n,
            _ => {
                return Err(bad(
                    p,
                    format!("a whole number of rounds from 1 to {MAX_ROUNDS}"),
                ))
            }
        },
    };
    let r = Refinement {
        on,
        tolerance,
        value_tolerance: DEFAULT_VALUE_TOLERANCE,
        max_rounds,
        prominence: DEFAULT_PROMINENCE,
    };
    check(&r, "--refine", "")?;
    Ok((key.trim().to_string(), r))
}

/// The settings' ranges and that every output is a numeric result column.
fn check(r: &Refinement, file: &str, prefix: &str) -> Result<()> {
    let key = |k: &str| format!("{prefix}{k}");
    if !(r.tolerance.is_finite() && r.tolerance > 0.0) {
        return Err(Error::input(
            file,
            key("tolerance"),
            r.tolerance,
            "a positive distance in the axis's unit",
        ));
    }
    if !(r.value_tolerance.is_finite() && r.value_tolerance > 0.0 && r.value_tolerance < 1.0) {
        return Err(Error::input(
            file,
            key("value_tolerance"),
            r.value_tolerance,
            "a fraction above 0 and below 1 (e.g. 0.002 for 0.2 %)",
        ));
    }
    if !(r.prominence.is_finite() && (0.0..1.0).contains(&r.prominence)) {
        return Err(Error::input(
            file,
            key("prominence"),
            r.prominence,
            "a fraction of the spectrum's largest value, from 0 to below 1",
        ));
    }
    let known = numeric_columns();
    for c in &r.on {
        if !known.contains(&c.as_str()) {
            return Err(Error::input(
                file,
                key("on"),
                c,
                "a numeric result column of jobs.parquet or bridge.parquet (e.g. \
                 impact_factor_vertical, impact_factor_radial, peak_deck_accel_m_s2)",
            ));
        }
    }
    Ok(())
}

/// The numeric result columns of the jobs and bridge tables.
pub fn numeric_columns() -> Vec<&'static str> {
    fn numeric<R>(cols: &[RecordColumn<R>]) -> impl Iterator<Item = &'static str> + '_ {
        cols.iter().filter_map(|c| match c {
            RecordColumn::F64(n, _) | RecordColumn::I64(n, _) => Some(*n),
            _ => None,
        })
    }
    numeric(&JobOutcome::COLUMNS)
        .chain(numeric(&JobChecks::COLUMNS))
        .chain(numeric(&ObsResult::COLUMNS))
        .collect()
}

/// Whether `column` is one of the bridge table's (per observation point).
pub fn is_bridge_column(column: &str) -> bool {
    ObsResult::COLUMNS.iter().any(|c| c.name() == column)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Value {
        toml::Value::Table(toml::from_str(&format!("r = {text}")).unwrap())["r"].clone()
    }

    #[test]
    fn settings_are_read_with_their_defaults() {
        let r = parse(
            "f.toml",
            "sweep.axis[0]",
            &table(
                "{ on = [\"impact_factor_vertical\", \"peak_deck_accel_m_s2\"], tolerance = 0.25 }",
            ),
        )
        .unwrap();
        assert_eq!(r.on.len(), 2);
        assert_eq!(r.max_rounds, DEFAULT_MAX_ROUNDS);
        assert_eq!(r.value_tolerance, DEFAULT_VALUE_TOLERANCE);
        let (key, c) = parse_cli("train.speed_kmh=impact_factor_vertical:0.5:4").unwrap();
        assert_eq!(key, "train.speed_kmh");
        assert_eq!((c.tolerance, c.max_rounds), (0.5, 4));
    }

    #[test]
    fn bad_settings_name_the_key_and_the_value() {
        let cases = [
            ("{ on = [\"impact_factor_vertical\"] }", "refine.tolerance"),
            ("{ on = [\"no_such\"], tolerance = 1.0 }", "no_such"),
            (
                "{ on = [\"impact_factor_vertical\"], tolerance = -1.0 }",
                "-1",
            ),
            (
                "{ on = [\"impact_factor_vertical\"], tolerance = 1.0, max_rounds = 99 }",
                "99",
            ),
            (
                "{ on = [\"impact_factor_vertical\"], tolerance = 1.0, steps = 2 }",
                "steps",
            ),
            ("{ on = [], tolerance = 1.0 }", "refine.on"),
        ];
        for (text, named) in cases {
            let e = parse("f.toml", "sweep.axis[0]", &table(text))
                .unwrap_err()
                .to_string();
            assert!(e.contains("f.toml") && e.contains(named), "{text}: {e}");
        }
        for text in [
            "train.speed_kmh",
            "k=impact_factor_vertical",
            "k=x:0.2",
            "k=impact_factor_vertical:0.2:0",
        ] {
            let e = parse_cli(text).unwrap_err().to_string();
            assert!(e.contains("--refine"), "{text}: {e}");
        }
    }

    #[test]
    fn a_round_adds_at_most_three_jobs_per_refined_peak() {
        let (_, r) = parse_cli("k=impact_factor_vertical,impact_factor_radial:0.25:8").unwrap();
        // 5 groups of 41 points, 16 peaks each, 8 rounds of 3 jobs.
        assert_eq!(r.most_added_jobs(205, 41), 5 * 16 * 24);
    }
}
