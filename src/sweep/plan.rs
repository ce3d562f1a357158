//! Expansion of a sweep into jobs: deterministic order (first axis outermost), stable job ids
//! (FNV-1a 64 of the canonical JSON of the resolved scenario, so an id does not change when
//! other axes are added), and grouping of the jobs by distinct bridge, each prepared once.

use super::spec::{SweepSpec, S_B_KEY};
use crate::error::{Error, Result};
use crate::scenario::{self, limits, Doc, Scenario};
use crate::simulation;
use crate::solver::PreparedBridge;
use std::collections::HashMap;
use std::sync::Arc;

/// One job of a plan.
#[derive(Debug, Clone)]
pub struct Job {
    /// Position in the plan (0-based).
    pub index: usize,
    /// Stable id (16 hex digits); for a job that cannot be resolved, a hash of its values.
    pub id: String,
    /// Axis values, one per key of [`Plan::keys`].
    pub values: Vec<toml::Value>,
    /// Bridge group, `None` when the job could not be resolved.
    pub group: Option<usize>,
    /// Why the job cannot run (invalid combination), if so.
    pub error: Option<String>,
    /// Estimated work ([`super::cost::job_cost`]): shards are balanced on it.
    pub cost: f64,
}

/// A prepared bridge shared by a group of jobs (or the reason it could not be prepared).
#[derive(Debug)]
pub struct BridgeGroup {
    /// Canonical bridge key.
    pub key: String,
    /// The prepared bridge.
    pub prepared: std::result::Result<Arc<PreparedBridge>, String>,
}

/// An expanded sweep.
#[derive(Debug)]
pub struct Plan {
    /// The sweep.
    pub spec: SweepSpec,
    /// All axis keys, flattened (zipped keys in order).
    pub keys: Vec<String>,
    /// Jobs in order.
    pub jobs: Vec<Job>,
    /// Distinct bridges.
    pub groups: Vec<BridgeGroup>,
    /// The column type of each key's values in the tables (see [`ValueKind`]).
    pub kinds: Vec<ValueKind>,
    /// The refinement round of the jobs, in a refined sweep (a `refinement_round` column).
    pub refinement_round: Option<u32>,
}

/// The column type of an axis key's values: integers, numbers, booleans or text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ValueKind {
    /// All integers.
    Integer,
    /// Numbers, at least one of them a float.
    Float,
    /// All booleans.
    Bool,
    /// Anything else, written as text.
    Text,
}

impl ValueKind {
    /// The kind of a list of values.
    pub fn of(values: &[toml::Value]) -> Self {
        if values.iter().all(|v| v.is_integer()) {
            ValueKind::Integer
        } else if values.iter().all(|v| v.is_integer() || v.is_float()) {
            ValueKind::Float
        } else if values.iter().all(|v| v.is_bool()) {
            ValueKind::Bool
        } else {
            ValueKind::Text
        }
    }
}

use crate::math::hash::fnv1a64;

impl Plan {
    /// Expand a sweep. Fails if a single axis value is invalid on its own (a malformed sweep
    /// file) or the plan exceeds the limit without `force`; invalid combinations of valid
    /// values become jobs that fail with a message.
    pub fn build(spec: SweepSpec, force: bool) -> Result<Self> {
        Self::build_reusing(spec, force, &[])
    }

    /// [`Plan::build`], taking the prepared bridges of `earlier` plans where they are the
    /// same (the rounds of a refined sweep prepare each bridge once).
    pub fn build_reusing(spec: SweepSpec, force: bool, earlier: &[&Plan]) -> Result<Self> {
        let n = spec.job_count();
        if n > limits::MAX_PLAN_JOBS {
            return Err(Error::input(
                spec.base.file(),
                "sweep.axis",
                format!("{n} jobs (the product of the axis lengths)"),
                format!(
                    "at most {} jobs in one plan, even with --force: split the sweep into \
                     several files",
                    limits::MAX_PLAN_JOBS
                ),
            ));
        }
        let most = n.saturating_add(
            spec.refined()
                .map_or(0, |(i, r)| r.most_added_jobs(n, spec.axes[i].len())),
        );
        let refine_key = spec.refined().map_or(String::new(), |(i, _)| {
            format!("{}.refine", spec.axes[i].origin)
        });
        if most > limits::MAX_PLAN_JOBS {
            return Err(Error::input(
                spec.base.file(),
                refine_key,
                format!("{n} jobs and up to {} refined ones", most - n),
                format!(
                    "at most {} jobs in one plan, even with --force: fewer refined outputs or \
                     rounds, or split the sweep",
                    limits::MAX_PLAN_JOBS
                ),
            ));
        }
        if most > spec.max_jobs && !force {
            let refined = if most > n {
                format!(" and up to {} refined ones", most - n)
            } else {
                String::new()
            };
            return Err(Error::input(
                spec.base.file(),
                "sweep",
                format!("{n} jobs{refined}"),
                format!(
                    "at most {} jobs (sweep.max_jobs); pass --force to run it anyway",
                    spec.max_jobs
                ),
            ));
        }
        let keys: Vec<String> = spec.axes.iter().flat_map(|a| a.keys.clone()).collect();
        let sources = key_sources(&spec);
        // Without axes the only job is the base scenario: an invalid base is a malformed file
        // (exit 2), not a failed job, just as with axes (where every probe below would fail).
        if spec.axes.is_empty() {
            scenario::resolve(&spec.base)?;
        }
        // Each value must be valid on its own.
        let mut offset = 0;
        for a in &spec.axes {
            for i in 0..a.len() {
                let vals: Vec<toml::Value> = a.values.iter().map(|v| v[i].clone()).collect();
                let mut doc = spec.base.clone();
                let mut probe_keys = Vec::new();
                for (k, key) in a.keys.iter().enumerate() {
                    probe_keys.push((key.clone(), vals[k].clone(), sources[offset + k].clone()));
                }
                let res = apply(&mut doc, &probe_keys).and_then(|s_b| {
                    let sc = scenario::resolve(&doc)?;
                    if let Some(x) = s_b {
                        if !(x > 0.0) {
                            return Err(Error::input(
                                sources[offset].clone(),
                                S_B_KEY,
                                x,
                                "a positive S^B",
                            ));
                        }
                    }
                    Ok(sc)
                });
                if let Err(e) = res {
                    return Err(match e {
                        Error::Input { .. } => e,
                        other => Error::input(
                            sources[offset].clone(),
                            a.keys.join(", "),
                            format!("{:?}", vals),
                            format!("values that give a valid scenario ({other})"),
                        ),
                    });
                }
            }
            offset += a.keys.len();
        }

        let kinds = spec
            .axes
            .iter()
            .flat_map(|a| a.values.iter().map(|v| ValueKind::of(v)))
            .collect();
        let refinement_round = spec.refined().map(|_| 0);
        let mut plan = Plan {
            spec,
            keys,
            jobs: Vec::with_capacity(n),
            groups: Vec::new(),
            kinds,
            refinement_round,
        };
        let mut group_of: HashMap<String, usize> = HashMap::new();
        let known: HashMap<&str, &std::result::Result<Arc<PreparedBridge>, String>> = earlier
            .iter()
            .flat_map(|p| p.groups.iter().map(|g| (g.key.as_str(), &g.prepared)))
            .collect();
        let lens: Vec<usize> = plan.spec.axes.iter().map(|a| a.len()).collect();
        for index in 0..n {
            // Mixed radix, first axis most significant.
            let mut rem = index;
            let mut pos = vec![0usize; lens.len()];
            for (d, len) in lens.iter().enumerate().rev() {
                pos[d] = rem % len;
                rem /= len;
            }
            let values: Vec<toml::Value> = plan
                .spec
                .axes
                .iter()
                .zip(&pos)
                .flat_map(|(a, &p)| a.values.iter().map(move |v| v[p].clone()))
                .collect();
            let mut job = Job {
                index,
                id: String::new(),
                values,
                group: None,
                error: None,
                cost: super::cost::JOB_OVERHEAD,
            };
            match plan.resolve_with_groups(&job, &mut group_of, &known) {
                Ok((sc, g)) => {
                    job.group = Some(g);
                    job.id = scenario_id(&sc);
                    if let Ok(pb) = &plan.groups[g].prepared {
                        job.cost = super::cost::job_cost(&sc, pb);
                    }
                }
                Err(e) => {
                    job.error = Some(portable_message(e, plan.spec.base.file()));
                    job.id = format!(
                        "{:016x}",
                        fnv1a64(format!("invalid:{:?}", job.values).as_bytes())
                    );
                }
            }
            plan.jobs.push(job);
        }
        Ok(plan)
    }

    fn doc_for(&self, job: &Job) -> Result<(Doc, Option<f64>)> {
        let mut doc = self.spec.base.clone();
        let assignments: Vec<(String, toml::Value, String)> = self
            .keys
            .iter()
            .zip(&job.values)
            .zip(key_origins(&self.spec))
            .map(|((k, v), src)| (k.clone(), v.clone(), src))
            .collect();
        let s_b = apply(&mut doc, &assignments)?;
        Ok((doc, s_b))
    }

    fn resolve_with_groups(
        &mut self,
        job: &Job,
        group_of: &mut HashMap<String, usize>,
        known: &HashMap<&str, &std::result::Result<Arc<PreparedBridge>, String>>,
    ) -> Result<(Scenario, usize)> {
        let (doc, s_b) = self.doc_for(job)?;
        let mut sc = scenario::resolve(&doc)?;
        let key = simulation::bridge_key(&sc);
        let g = match group_of.get(&key) {
            Some(&g) => g,
            None => {
                let prepared = match known.get(key.as_str()) {
                    Some(&p) => p.clone(),
                    None => simulation::prepare(&sc)
                        .map(Arc::new)
                        .map_err(|e| e.to_string()),
                };
                self.groups.push(BridgeGroup {
                    key: key.clone(),
                    prepared,
                });
                group_of.insert(key, self.groups.len() - 1);
                self.groups.len() - 1
            }
        };
        if let Some(x) = s_b {
            set_speed_from_s_b(&mut sc, x, &self.groups[g])?;
        }
        Ok((sc, g))
    }

    /// The resolved scenario of a job and its prepared bridge.
    pub fn scenario(&self, job: &Job) -> Result<(Scenario, Arc<PreparedBridge>)> {
        if let Some(e) = &job.error {
            return Err(Error::Invalid(e.clone()));
        }
        let g = job
            .group
            .ok_or_else(|| Error::Invalid("job has no bridge".into()))?;
        let group = &self.groups[g];
        let pb = group
            .prepared
            .as_ref()
            .map_err(|e| Error::numerical("bridge preparation", e.clone()))?;
        let (doc, s_b) = self.doc_for(job)?;
        let mut sc = scenario::resolve(&doc)?;
        if let Some(x) = s_b {
            set_speed_from_s_b(&mut sc, x, group)?;
        }
        Ok((sc, Arc::clone(pb)))
    }

    /// Canonical JSON of the sweep (base scenario and axes), stored in every table's metadata.
    pub fn spec_json(&self) -> String {
        let axes: Vec<serde_json::Value> = self
            .spec
            .axes
            .iter()
            .map(|a| {
                let mut axis = serde_json::json!({
                    "keys": a.keys,
                    "values": a.values.iter().map(|v| v.iter().map(toml_to_json).collect::<Vec<_>>()).collect::<Vec<_>>(),
                });
                if let Some(r) = &a.refine {
                    axis["refine"] = r.to_json();
                }
                axis
            })
            .collect();
        serde_json::json!({
            "base": toml_to_json(&toml::Value::Table(self.spec.base.table().clone())),
            "axes": axes,
        })
        .to_string()
    }
}

/// Where each flattened axis key was declared, for messages: `file (sweep.axis[i])` or
/// `--axis`.
fn key_sources(spec: &SweepSpec) -> Vec<String> {
    spec.axes
        .iter()
        .flat_map(|a| {
            let src = if a.origin == "--axis" {
                "--axis".to_string()
            } else {
                format!("{} ({})", spec.base.file(), a.origin)
            };
            a.keys.iter().map(move |_| src.clone())
        })
        .collect()
}

/// The declaring axis of each flattened key (`sweep.axis[i]` or `--axis`), naming the source
/// in the messages of failed jobs. Unlike [`key_sources`] it leaves out the file path, so the
/// jobs table does not depend on where the sweep file was read from.
fn key_origins(spec: &SweepSpec) -> Vec<String> {
    spec.axes
        .iter()
        .flat_map(|a| a.keys.iter().map(move |_| a.origin.clone()))
        .collect()
}

fn set_speed_from_s_b(sc: &mut Scenario, s_b: f64, group: &BridgeGroup) -> Result<()> {
    let pb = group
        .prepared
        .as_ref()
        .map_err(|e| Error::numerical("bridge preparation", e.clone()))?;
    if !pb.f_vertical_hz.is_finite() {
        return Err(Error::Invalid(
            "train.s_b needs a vertical bridge mode, and none was found".into(),
        ));
    }
    sc.train.speed = s_b * pb.f_vertical_hz * sc.bridge.span_length;
    let kmh = crate::units::ms_to_kmh(sc.train.speed);
    if let Some(range) = scenario::ranges::range_of("train.speed_kmh") {
        if !range.contains(kmh) {
            return Err(Error::Invalid(format!(
                "train.s_b = {s_b} gives {kmh:.1} km/h on this bridge (f = {:.4} Hz, L = {} m): \
                 expected a speed from {} to {} km/h",
                pb.f_vertical_hz, sc.bridge.span_length, range.min, range.max
            )));
        }
    }
    limits::check_job_size(sc, S_B_KEY, S_B_KEY)
}

/// Apply assignments to a document; returns the S^B value if the special key is among them.
fn apply(doc: &mut Doc, assignments: &[(String, toml::Value, String)]) -> Result<Option<f64>> {
    let mut s_b = None;
    for (k, v, src) in assignments {
        if k == S_B_KEY {
            let x = match v {
                toml::Value::Float(f) => *f,
                toml::Value::Integer(i) => *i as f64,
                _ => f64::NAN,
            };
            let range = scenario::ranges::range_of(S_B_KEY);
            if !range.is_some_and(|r| r.contains(x)) {
                let expected = range.map_or(String::new(), |r| r.expected());
                return Err(Error::input(
                    src.clone(),
                    k,
                    v,
                    format!("S^B = v/(f L): {expected}"),
                ));
            }
            s_b = Some(x);
            if doc.get("train.speed_kmh").is_none() {
                doc.set_value_from("train.speed_kmh", toml::Value::Float(100.0), src)?;
            }
        } else {
            doc.set_value_from(k, v.clone(), src)?;
        }
    }
    Ok(s_b)
}

/// A failed job's message, without the directory of the sweep file: the jobs table must not
/// depend on the path the file was given by (`sweeps/x.toml`, `./sweeps/x.toml`, another
/// working directory).
fn portable_message(e: Error, base_file: &str) -> String {
    match e {
        Error::Input {
            file,
            key,
            value,
            expected,
        } if file == base_file => {
            let name = std::path::Path::new(&file)
                .file_name()
                .map_or(file.clone(), |n| n.to_string_lossy().to_string());
            Error::Input {
                file: name,
                key,
                value,
                expected,
            }
            .to_string()
        }
        other => other.to_string(),
    }
}

/// Stable id of a resolved scenario.
pub fn scenario_id(sc: &Scenario) -> String {
    let json = serde_json::to_string(sc).unwrap_or_default();
    format!("{:016x}", fnv1a64(json.as_bytes()))
}

/// TOML value as JSON (for metadata and manifests).
pub fn toml_to_json(v: &toml::Value) -> serde_json::Value {
    match v {
        toml::Value::String(s) => serde_json::Value::String(s.clone()),
        toml::Value::Integer(i) => serde_json::Value::from(*i),
        toml::Value::Float(f) => serde_json::Value::from(*f),
        toml::Value::Boolean(b) => serde_json::Value::Bool(*b),
        toml::Value::Datetime(d) => serde_json::Value::String(d.to_string()),
        toml::Value::Array(a) => serde_json::Value::Array(a.iter().map(toml_to_json).collect()),
        toml::Value::Table(t) => serde_json::Value::Object(
            t.iter()
                .map(|(k, v)| (k.clone(), toml_to_json(v)))
                .collect(),
        ),
    }
}
