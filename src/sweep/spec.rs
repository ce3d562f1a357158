//! The `[sweep]` table.
//!
//! ```toml
//! [sweep]
//! max_jobs = 1000000          # optional plan limit (default 1,000,000; `--force` overrides)
//!
//! [[sweep.axis]]
//! key = "train.speed_kmh"     # any scalar scenario key (dotted path)
//! from = 150.0                # range: from / to with step or count (inclusive ends)
//! to = 500.0
//! step = 2.0
//!
//! [[sweep.axis]]
//! key = "bridge.radius_m"
//! values = [1000.0, 3000.0, 5000.0]   # or an explicit list (numbers, strings, booleans)
//!
//! [[sweep.axis]]                       # several keys zipped together (equal lengths)
//! zip = [ { key = "bridge.span_length_m", values = [20.0, 30.0] },
//!         { key = "train.car_length_m", values = [25.0, 25.0] } ]
//! ```
//!
//! The special key `train.s_b` gives the speed as S^B = v/(f L) on the first vertical bridge
//! mode of each job's bridge (Eq. 21 in [seed]). Axes combine as a Cartesian product, the first
//! axis outermost. `--axis key=from:to:step` and `--axis key=a,b,c` add axes on the command line.

use super::en_speeds::{critical_speeds, EnSpeeds};
use super::refine::settings::{self as refine_settings, Refinement};
use crate::error::{Error, Result};
use crate::scenario::ranges::short;
use crate::scenario::reader::parse_value;
use crate::scenario::{limits, Doc, TABLES};

/// Key that sets the speed through S^B on the first vertical mode.
pub const S_B_KEY: &str = "train.s_b";

/// One axis: one or more keys (zipped) and their values.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// Dotted scenario keys (more than one for a zipped axis).
    pub keys: Vec<String>,
    /// `values[k][i]`: value of key k at position i.
    pub values: Vec<Vec<toml::Value>>,
    /// Where the axis was declared (for messages), e.g. `sweep.axis[2]` or `--axis`.
    pub origin: String,
    /// How its spectra's peaks are refined (a numeric range axis only; see [`super::refine`]).
    pub refine: Option<Refinement>,
}

impl Axis {
    /// Number of positions.
    pub fn len(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }

    /// Whether the axis is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A sweep: the base scenario document and the axes.
#[derive(Debug, Clone)]
pub struct SweepSpec {
    /// Base scenario (the file without its `[sweep]` table, with `--set` applied).
    pub base: Doc,
    /// Axes, outermost first.
    pub axes: Vec<Axis>,
    /// Plan limit.
    pub max_jobs: usize,
}

/// Default plan limit.
pub const DEFAULT_MAX_JOBS: usize = 1_000_000;
/// Largest number of points a single axis may have.
const MAX_RANGE_POINTS: usize = limits::MAX_AXIS_POINTS;

fn num(v: &toml::Value) -> Option<f64> {
    match v {
        toml::Value::Float(f) => Some(*f),
        toml::Value::Integer(i) => Some(*i as f64),
        _ => None,
    }
}

impl SweepSpec {
    /// Build from a document (its `[sweep]` table, if any) and command-line axes.
    pub fn from_doc(doc: &Doc, cli_axes: &[String]) -> Result<Self> {
        let file = doc.file().to_string();
        let mut base = doc.clone();
        let sweep = base.remove_table("sweep");
        let mut axes = Vec::new();
        let mut max_jobs = DEFAULT_MAX_JOBS;
        let mut en = None;
        if let Some(v) = sweep {
            let toml::Value::Table(t) = v else {
                return Err(Error::input(&file, "sweep", v, "a table"));
            };
            for (k, v) in &t {
                match k.as_str() {
                    "max_jobs" => match v {
                        toml::Value::Integer(i)
                            if *i > 0 && *i as u64 <= limits::MAX_PLAN_JOBS as u64 =>
                        {
                            max_jobs = *i as usize
                        }
                        _ => {
                            return Err(Error::input(
                                &file,
                                "sweep.max_jobs",
                                v,
                                format!(
                                    "a whole number of jobs from 1 to {}",
                                    limits::MAX_PLAN_JOBS
                                ),
                            ))
                        }
                    },
                    "axis" => {
                        let toml::Value::Array(list) = v else {
                            return Err(Error::input(
                                &file,
                                "sweep.axis",
                                v,
                                "an array of tables ([[sweep.axis]])",
                            ));
                        };
                        for (i, a) in list.iter().enumerate() {
                            let origin = format!("sweep.axis[{i}]");
                            match a.as_table().filter(|t| t.contains_key("en_line_speed_kmh")) {
                                Some(t) => {
                                    en = Some((axes.len(), EnSpeeds::parse(&file, &origin, t)?));
                                    axes.push(Axis {
                                        keys: vec!["train.speed_kmh".to_string()],
                                        values: vec![Vec::new()],
                                        origin,
                                        refine: None,
                                    });
                                }
                                None => axes.push(parse_axis(&file, &origin, a)?),
                            }
                        }
                    }
                    _ => {
                        return Err(Error::input(
                            &file,
                            format!("sweep.{k}"),
                            v,
                            "a known key of [sweep] (unknown key; known: axis, max_jobs)",
                        ))
                    }
                }
            }
        }
        for a in cli_axes {
            axes.push(parse_cli_axis(a)?);
        }
        let mut spec = SweepSpec {
            base,
            axes,
            max_jobs,
        };
        spec.check_keys()?;
        spec.check_refined(&file)?;
        if let Some((k, en)) = en {
            spec.expand_en_speeds(k, &en)?;
        }
        Ok(spec)
    }

    /// Fill the EN speed axis `k` (see [`super::en_speeds`]) and state its line speed in the
    /// base scenario.
    fn expand_en_speeds(&mut self, k: usize, en: &EnSpeeds) -> Result<()> {
        let origin = self.axes[k].origin.clone();
        let file = self.base.file().to_string();
        match self.base.get("train.line_speed_kmh") {
            None => self.base.set_value_from(
                "train.line_speed_kmh",
                toml::Value::Float(en.line_speed_kmh),
                &file,
            )?,
            Some(v) if num(v) == Some(en.line_speed_kmh) => {}
            Some(v) => {
                return Err(Error::input(
                    file,
                    format!("{origin}.en_line_speed_kmh"),
                    en.line_speed_kmh,
                    format!(
                        "the line speed of train.line_speed_kmh = {v} (given twice, differently)"
                    ),
                ))
            }
        }
        let others: Vec<(Vec<String>, Vec<Vec<toml::Value>>)> = self
            .axes
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, a)| (a.keys.clone(), a.values.clone()))
            .collect();
        let critical = critical_speeds(&self.base, &others, en)
            .map_err(|e| e.with_keys(&format!("{origin} (the EN speed axis's critical speeds)")))?;
        let speeds = en.speeds(&critical)?;
        self.axes[k].values = vec![speeds.into_iter().map(toml::Value::Float).collect()];
        Ok(())
    }

    fn check_keys(&self) -> Result<()> {
        let mut seen: Vec<&str> = Vec::new();
        for a in &self.axes {
            for k in &a.keys {
                let file = if a.origin == "--axis" {
                    "--axis".to_string()
                } else {
                    self.base.file().to_string()
                };
                let table = k.split('.').next().unwrap_or("");
                if !k.contains('.') || !TABLES.contains(&table) || table == "sweep" {
                    return Err(Error::input(
                        file,
                        format!("{}.key", a.origin),
                        k,
                        "a dotted scenario key such as train.speed_kmh or bridge.radius_m",
                    ));
                }
                if seen.contains(&k.as_str()) {
                    return Err(Error::input(
                        file,
                        format!("{}.key", a.origin),
                        k,
                        "each key on one axis only (duplicate axis)",
                    ));
                }
                // train.s_b sets the speed: together with a train.speed_kmh axis one of the
                // two would be silently ignored (and the jobs would repeat with equal ids).
                let conflict = match k.as_str() {
                    S_B_KEY => Some("train.speed_kmh"),
                    "train.speed_kmh" => Some(S_B_KEY),
                    _ => None,
                };
                if let Some(other) = conflict.filter(|o| seen.contains(o)) {
                    return Err(Error::input(
                        file,
                        format!("{}.key", a.origin),
                        k,
                        format!(
                            "no axis on both train.s_b and train.speed_kmh (both set the speed; \
                             {other} is already an axis)"
                        ),
                    ));
                }
                seen.push(k);
            }
        }
        Ok(())
    }

    /// The refined axis (its position) and its refinement, if the sweep has one.
    pub fn refined(&self) -> Option<(usize, &Refinement)> {
        self.axes
            .iter()
            .enumerate()
            .find_map(|(i, a)| a.refine.as_ref().map(|r| (i, r)))
    }

    /// Apply `--refine KEY=COL[,COL…]:TOLERANCE[:ROUNDS]` options: each refines the range
    /// axis on KEY.
    pub fn apply_cli_refine(&mut self, options: &[String]) -> Result<()> {
        for text in options {
            let (key, r) = refine_settings::parse_cli(text)?;
            let Some(axis) = self.axes.iter_mut().find(|a| a.keys == [key.clone()]) else {
                return Err(Error::input(
                    "--refine",
                    text,
                    key,
                    "the key of one of the sweep's axes (its own axis, not a zipped key)",
                ));
            };
            axis.values = axis
                .values
                .iter()
                .map(|v| v.iter().map(as_float).collect())
                .collect();
            axis.refine = Some(r);
        }
        if options.is_empty() {
            return Ok(());
        }
        self.check_refined("--refine")
    }

    /// At most one refined axis, numeric, and no time histories with it (their files would
    /// be scattered over the refinement rounds).
    /// `source` names where the refinement was asked for (the file or `--refine`).
    fn check_refined(&self, source: &str) -> Result<()> {
        let refined: Vec<&Axis> = self.axes.iter().filter(|a| a.refine.is_some()).collect();
        let Some(first) = refined.first() else {
            return Ok(());
        };
        let file = source.to_string();
        if refined.len() > 1 {
            return Err(Error::input(
                file,
                format!("{}.refine", refined[1].origin),
                &refined[1].keys[0],
                format!(
                    "one refined axis per sweep ({} is refined already)",
                    first.keys[0]
                ),
            ));
        }
        if let Some(v) = first.values[0].iter().find(|v| num(v).is_none()) {
            return Err(Error::input(
                file,
                format!("{}.refine", first.origin),
                v,
                "a numeric axis to refine",
            ));
        }
        let history = self.base.get("output.history").and_then(|v| v.as_bool()) == Some(true)
            || self
                .axes
                .iter()
                .any(|a| a.keys.iter().any(|k| k == "output.history"));
        if history {
            return Err(Error::input(
                file,
                "output.history",
                true,
                "no time histories in a refined sweep: run it, then `vbisweep simulate \
                 --history` the jobs of its peaks",
            ));
        }
        Ok(())
    }

    /// Total number of jobs (product of the axis lengths; 1 without axes).
    pub fn job_count(&self) -> usize {
        self.axes
            .iter()
            .fold(1usize, |n, a| n.saturating_mul(a.len()))
    }
}

/// One `[[sweep.axis]]` table (or one item of a `zip` list): a zipped group of keys, an
/// explicit list of values, or a range.
fn parse_axis(file: &str, origin: &str, v: &toml::Value) -> Result<Axis> {
    let toml::Value::Table(t) = v else {
        return Err(Error::input(
            file,
            origin,
            v,
            "a table with key and values/from/to",
        ));
    };
    if let Some(z) = t.get("zip") {
        return parse_zip(file, origin, v, t, z);
    }
    let key = axis_key(file, origin, t)?;
    check_axis_keys(file, origin, t)?;
    let refine = match t.get("refine") {
        Some(r) => Some(refine_settings::parse(file, origin, r)?),
        None => None,
    };
    let mut values = match t.get("values") {
        Some(vals) => list_values(file, origin, t, vals)?,
        None => range_of(file, origin, t)?,
    };
    if refine.is_some() {
        // Refined values lie between the grid's: the column is a float column in every round.
        values = values.iter().map(as_float).collect();
    }
    Ok(Axis {
        keys: vec![key],
        values: vec![values],
        origin: origin.to_string(),
        refine,
    })
}

/// A numeric value as a float (others unchanged).
fn as_float(v: &toml::Value) -> toml::Value {
    match v {
        toml::Value::Integer(i) => toml::Value::Float(*i as f64),
        other => other.clone(),
    }
}

/// `zip = [{key, values}, …]`: keys that move together, with equal numbers of values.
fn parse_zip(
    file: &str,
    origin: &str,
    v: &toml::Value,
    t: &toml::Table,
    z: &toml::Value,
) -> Result<Axis> {
    if t.len() != 1 {
        return Err(Error::input(
            file,
            origin,
            v,
            "a zipped axis with only the `zip` list",
        ));
    }
    let toml::Value::Array(items) = z else {
        return Err(Error::input(
            file,
            format!("{origin}.zip"),
            z,
            "an array of {key, values} tables",
        ));
    };
    if items.len() < 2 {
        return Err(Error::input(
            file,
            format!("{origin}.zip"),
            z,
            "at least two zipped keys",
        ));
    }
    let mut keys = Vec::new();
    let mut values = Vec::new();
    for (j, it) in items.iter().enumerate() {
        let sub = parse_axis(file, &format!("{origin}.zip[{j}]"), it)?;
        if let Some(r) = it.get("refine") {
            return Err(Error::input(
                file,
                format!("{origin}.zip[{j}].refine"),
                r,
                "refinement on an axis of its own, not on a zipped key",
            ));
        }
        keys.extend(sub.keys);
        values.extend(sub.values);
    }
    let n = values[0].len();
    for (j, vals) in values.iter().enumerate() {
        if vals.len() != n {
            return Err(Error::input(
                file,
                format!("{origin}.zip[{j}]"),
                format!("{} values", vals.len()),
                format!("as many values as the first zipped key ({n}): zipped axes must have equal lengths"),
            ));
        }
    }
    Ok(Axis {
        keys,
        values,
        origin: origin.to_string(),
        refine: None,
    })
}

/// The axis's `key`, a dotted key string.
fn axis_key(file: &str, origin: &str, t: &toml::Table) -> Result<String> {
    match t.get("key") {
        Some(toml::Value::String(s)) => Ok(s.clone()),
        Some(other) => Err(Error::input(
            file,
            format!("{origin}.key"),
            other,
            "a dotted key string",
        )),
        None => Err(Error::input(
            file,
            format!("{origin}.key"),
            "<missing>",
            "a dotted key string such as train.speed_kmh",
        )),
    }
}

/// Only the keys an axis table may hold.
fn check_axis_keys(file: &str, origin: &str, t: &toml::Table) -> Result<()> {
    for k in t.keys() {
        if !["key", "values", "from", "to", "step", "count", "refine"].contains(&k.as_str()) {
            return Err(Error::input(
                file,
                format!("{origin}.{k}"),
                &t[k],
                "one of key, values, from, to, step, count, refine (unknown key)",
            ));
        }
    }
    Ok(())
}

/// `values = [...]`: a non-empty list of scalars, not combined with a range.
fn list_values(
    file: &str,
    origin: &str,
    t: &toml::Table,
    vals: &toml::Value,
) -> Result<Vec<toml::Value>> {
    if t.contains_key("from") || t.contains_key("to") {
        return Err(Error::input(
            file,
            format!("{origin}.values"),
            vals,
            "either values or from/to, not both",
        ));
    }
    let toml::Value::Array(list) = vals else {
        return Err(Error::input(
            file,
            format!("{origin}.values"),
            vals,
            "an array of values",
        ));
    };
    if list.is_empty() {
        return Err(Error::input(
            file,
            format!("{origin}.values"),
            vals,
            "a non-empty list",
        ));
    }
    if list.len() > MAX_RANGE_POINTS {
        return Err(Error::input(
            file,
            format!("{origin}.values"),
            format!("[{} values]", list.len()),
            format!("at most {MAX_RANGE_POINTS} values on one axis"),
        ));
    }
    for x in list {
        if x.is_table() || x.is_array() {
            return Err(Error::input(
                file,
                format!("{origin}.values"),
                x,
                "scalar values (numbers, strings, booleans)",
            ));
        }
    }
    Ok(list.clone())
}

/// `from`, `to` and `step` or `count`: the values of a range; integers when all three are.
fn range_of(file: &str, origin: &str, t: &toml::Table) -> Result<Vec<toml::Value>> {
    let get = |k: &str| -> Result<Option<f64>> {
        match t.get(k) {
            None => Ok(None),
            Some(x) => match num(x) {
                Some(f) if f.is_finite() => Ok(Some(f)),
                _ => Err(Error::input(
                    file,
                    format!("{origin}.{k}"),
                    x,
                    "a finite number",
                )),
            },
        }
    };
    let from = get("from")?.ok_or_else(|| {
        Error::input(
            file,
            format!("{origin}.from"),
            "<missing>",
            "a start value (or use values = [...])",
        )
    })?;
    let to = get("to")?
        .ok_or_else(|| Error::input(file, format!("{origin}.to"), "<missing>", "an end value"))?;
    let step = get("step")?;
    let count = match t.get("count") {
        None => None,
        Some(toml::Value::Integer(c)) if *c >= 1 && *c as u64 <= MAX_RANGE_POINTS as u64 => {
            Some(*c as usize)
        }
        Some(x) => {
            return Err(Error::input(
                file,
                format!("{origin}.count"),
                x,
                format!("a whole number of points from 1 to {MAX_RANGE_POINTS}"),
            ))
        }
    };
    let integer = matches!(t.get("from"), Some(toml::Value::Integer(_)))
        && matches!(t.get("to"), Some(toml::Value::Integer(_)))
        && matches!(t.get("step"), None | Some(toml::Value::Integer(_)));
    range_values(file, origin, from, to, step, count, integer)
}

fn range_values(
    file: &str,
    origin: &str,
    from: f64,
    to: f64,
    step: Option<f64>,
    count: Option<usize>,
    integer: bool,
) -> Result<Vec<toml::Value>> {
    let xs: Vec<f64> = match (step, count) {
        (Some(h), Some(c)) => {
            return Err(Error::input(
                file,
                format!("{origin}.step"),
                format!("{h} (given with count = {c})"),
                "either step or count, not both",
            ))
        }
        (None, None) => {
            return Err(Error::input(
                file,
                format!("{origin}.step"),
                "<missing>",
                "a step (or count) for the range",
            ))
        }
        (Some(h), None) => {
            if !(h > 0.0) {
                return Err(Error::input(
                    file,
                    format!("{origin}.step"),
                    h,
                    "a positive step",
                ));
            }
            if to < from {
                return Err(Error::input(
                    file,
                    format!("{origin}.to"),
                    to,
                    format!("an end value >= from = {from} (the range is empty)"),
                ));
            }
            let n = ((to - from) / h + 1e-9).floor() + 1.0;
            if !(n <= MAX_RANGE_POINTS as f64) {
                return Err(Error::input(
                    file,
                    format!("{origin}.step"),
                    h,
                    format!(
                        "a step giving at most {MAX_RANGE_POINTS} points ({} to {} by {} gives \
                         {})",
                        short(from),
                        short(to),
                        short(h),
                        short(n)
                    ),
                ));
            }
            (0..n as usize).map(|i| from + i as f64 * h).collect()
        }
        (None, Some(c)) => {
            if c == 1 {
                vec![from]
            } else {
                (0..c)
                    .map(|i| from + (to - from) * i as f64 / (c - 1) as f64)
                    .collect()
            }
        }
    };
    Ok(xs
        .into_iter()
        .map(|x| {
            if integer {
                toml::Value::Integer(x.round() as i64)
            } else {
                toml::Value::Float(x)
            }
        })
        .collect())
}

/// Parse `--axis key=from:to:step` or `--axis key=a,b,c`.
pub fn parse_cli_axis(text: &str) -> Result<Axis> {
    let Some((key, rhs)) = text.split_once('=') else {
        return Err(Error::input(
            "--axis",
            text,
            "(no `=`)",
            "key=from:to:step or key=a,b,c",
        ));
    };
    let key = key.trim().to_string();
    let rhs = rhs.trim();
    let values = if rhs.contains(':') {
        let parts: Vec<&str> = rhs.split(':').collect();
        let nums: Vec<Option<f64>> = parts.iter().map(|p| p.trim().parse::<f64>().ok()).collect();
        match (parts.len(), nums.as_slice()) {
            (3, [Some(a), Some(b), Some(h)]) if a.is_finite() && b.is_finite() && h.is_finite() => {
                let integer = parts.iter().all(|p| p.trim().parse::<i64>().is_ok());
                range_values("--axis", &key, *a, *b, Some(*h), None, integer)?
            }
            _ => {
                return Err(Error::input(
                    "--axis",
                    &key,
                    rhs,
                    "from:to:step with three finite numbers",
                ))
            }
        }
    } else {
        let vals: Vec<toml::Value> = rhs
            .split(',')
            .filter(|s| !s.trim().is_empty())
            .map(|s| parse_value(s.trim()))
            .collect();
        if vals.is_empty() {
            return Err(Error::input("--axis", &key, rhs, "a non-empty list a,b,c"));
        }
        if vals.len() > MAX_RANGE_POINTS {
            return Err(Error::input(
                "--axis",
                &key,
                format!("[{} values]", vals.len()),
                format!("at most {MAX_RANGE_POINTS} values on one axis"),
            ));
        }
        vals
    };
    Ok(Axis {
        keys: vec![key],
        values: vec![values],
        origin: "--axis".to_string(),
        refine: None,
    })
}
