//! The sweep runner: jobs in fixed chunks, each chunk run on the rayon pool with an indexed
//! collect (so results are bit-identical for any thread count) and written as atomic part
//! files; the final tables are streamed from the parts in chunk order (one row group per
//! chunk). A killed run leaves only complete part files; `--resume` skips them.

use super::plan::{Job, Plan};
use crate::error::{Error, Result};
use crate::output::{read_table, write_json_atomic, write_table, ColumnData, Table, TableWriter};
use crate::simulation::{self, JobOutcome};
use crate::solver::{ObsHistory, PreparedBridge, VehicleHistory};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Progress reporting (implemented by the command line with a progress bar).
pub trait Progress: Sync {
    /// The run starts: `total` jobs in this run, `done` already on disk.
    fn start(&self, total: u64, done: u64);
    /// `n` more jobs finished.
    fn inc(&self, n: u64);
    /// The run ended.
    fn finish(&self);
}

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Worker threads (0 = all cores).
    pub threads: usize,
    /// Skip the chunks already on disk.
    pub resume: bool,
    /// Run only slice K of N (1-based K).
    pub shard: Option<(usize, usize)>,
    /// Jobs per chunk (part file and final row group).
    pub chunk: usize,
}

/// What a run did.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// Jobs in this run (or shard).
    pub jobs: usize,
    /// Jobs computed now.
    pub computed: usize,
    /// Jobs found on disk.
    pub resumed: usize,
    /// Failed jobs.
    pub failed: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// Tables written.
    pub tables: Vec<PathBuf>,
}

/// The tables of a run, in the order the jobs table (the completeness marker) comes first.
pub const TABLES: [&str; 4] = ["jobs", "bridge", "vehicles", "timings"];

/// Default jobs per chunk.
pub const DEFAULT_CHUNK: usize = 256;

struct JobResult {
    outcome: std::result::Result<JobOutcome, String>,
    wall_s: f64,
}

/// The time histories of a job's observation points as a table (one row per step and point).
pub fn history_table(h: &ObsHistory, pb: &PreparedBridge) -> Table {
    let span: Vec<i64> = h
        .point
        .iter()
        .map(|&o| pb.obs.get(o).map_or(0, |p| p.span as i64 + 1))
        .collect();
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.t.clone()));
    t.push(
        "point",
        ColumnData::I64(h.point.iter().map(|&p| p as i64).collect()),
    );
    t.push("span", ColumnData::I64(span));
    t.push("vertical_disp_m", ColumnData::F64(h.vertical_disp.clone()));
    t.push("radial_disp_m", ColumnData::F64(h.radial_disp.clone()));
    t.push(
        "vertical_accel_m_s2",
        ColumnData::F64(h.vertical_accel.clone()),
    );
    t.push(
        "static_vertical_disp_m",
        ColumnData::F64(h.static_vertical.clone()),
    );
    t.push(
        "pseudo_static_radial_disp_m",
        ColumnData::F64(h.pseudo_static_radial.clone()),
    );
    t
}

/// The car-body acceleration histories of a job's cars as a table (one row per step and car).
pub fn car_history_table(h: &VehicleHistory) -> Table {
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.t.clone()));
    t.push(
        "car",
        ColumnData::I64(h.car.iter().map(|&c| c as i64).collect()),
    );
    let names = [
        "car_accel_lateral_m_s2",
        "car_accel_vertical_m_s2",
        "car_accel_yaw_rad_s2",
        "car_accel_roll_rad_s2",
        "car_accel_pitch_rad_s2",
    ];
    for (name, a) in names.iter().zip(&h.car_accel) {
        t.push(*name, ColumnData::F64(a.clone()));
    }
    t
}

/// The contact-force histories of a job's cars (one row per step, car and wheelset).
pub fn contact_history_table(h: &VehicleHistory) -> Table {
    let mut t = Table::new();
    t.push("t_s", ColumnData::F64(h.contact_t.clone()));
    let ints = |v: &[usize]| ColumnData::I64(v.iter().map(|&c| c as i64).collect());
    t.push("car", ints(&h.contact_car));
    t.push("wheelset", ints(&h.wheelset));
    t.push(
        "left_wheel_load_n",
        ColumnData::F64(h.left_wheel_load.clone()),
    );
    t.push(
        "right_wheel_load_n",
        ColumnData::F64(h.right_wheel_load.clone()),
    );
    t.push("lateral_force_n", ColumnData::F64(h.lateral_force.clone()));
    t
}

/// Write a job's histories: `STEM.parquet` (observation points) and, for jobs with cars,
/// `STEM-cars.parquet` and `STEM-contact.parquet`, each atomically.
pub fn write_histories(
    stem: &Path,
    obs: &ObsHistory,
    vehicles: &VehicleHistory,
    pb: &PreparedBridge,
    metadata: &[(String, String)],
) -> Result<Vec<PathBuf>> {
    let with = |suffix: &str| {
        let mut name = stem.file_name().unwrap_or_default().to_os_string();
        name.push(suffix);
        stem.with_file_name(name)
    };
    let mut written = Vec::new();
    let p = with(".parquet");
    write_table(&p, &history_table(obs, pb), metadata)?;
    written.push(p);
    if !vehicles.t.is_empty() {
        let p = with("-cars.parquet");
        write_table(&p, &car_history_table(vehicles), metadata)?;
        written.push(p);
        let p = with("-contact.parquet");
        write_table(&p, &contact_history_table(vehicles), metadata)?;
        written.push(p);
    }
    Ok(written)
}

fn run_job(plan: &Plan, job: &Job, out: &Path) -> JobResult {
    let t0 = Instant::now();
    let outcome = plan
        .scenario(job)
        .and_then(|(sc, pb)| {
            if sc.history {
                let mut h = ObsHistory::default();
                let mut vh = VehicleHistory::default();
                let o = simulation::simulate_recorded(&sc, &pb, Some(&mut h), Some(&mut vh))?;
                let dir = out.join("histories");
                std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
                write_histories(
                    &dir.join(format!("job-{:06}", job.index)),
                    &h,
                    &vh,
                    &pb,
                    &[("vbisweep.job_id".to_string(), job.id.clone())],
                )?;
                Ok(o)
            } else {
                simulation::simulate(&sc, &pb, None)
            }
        })
        .map_err(|e| e.to_string());
    JobResult {
        outcome,
        wall_s: t0.elapsed().as_secs_f64(),
    }
}

fn shard_suffix(shard: Option<(usize, usize)>) -> String {
    match shard {
        None => String::new(),
        Some((k, n)) => format!(".shard-{k}-of-{n}"),
    }
}

/// Chunk range of a shard.
fn shard_chunks(n_chunks: usize, shard: Option<(usize, usize)>) -> std::ops::Range<usize> {
    match shard {
        None => 0..n_chunks,
        Some((k, n)) => ((k - 1) * n_chunks / n)..(k * n_chunks / n),
    }
}

/// Run (part of) a plan into `opts.out`.
pub fn run(plan: &Plan, opts: &RunOptions, progress: &dyn Progress) -> Result<RunSummary> {
    let t0 = Instant::now();
    if let Some((k, n)) = opts.shard {
        if n == 0 || k == 0 || k > n {
            return Err(Error::input(
                "--shard",
                "shard",
                format!("{k}/{n}"),
                "K/N with 1 <= K <= N",
            ));
        }
    }
    let chunk = opts.chunk.max(1);
    let n_jobs = plan.jobs.len();
    let n_chunks = n_jobs.div_ceil(chunk);
    let chunks = shard_chunks(n_chunks, opts.shard);
    let suffix = shard_suffix(opts.shard);
    let out = &opts.out;
    std::fs::create_dir_all(out).map_err(|e| out_dir_error(out, &e))?;
    let parts = out.join(format!("parts{suffix}"));
    let final_jobs = out.join(format!("jobs{suffix}.parquet"));
    if final_jobs.exists() && !opts.resume {
        return Err(Error::input(
            "--out",
            "out",
            out.display(),
            "an empty or new output directory (it holds the tables of a finished run; pass \
             --resume to reuse them)",
        ));
    }
    if parts.exists() && !opts.resume {
        return Err(Error::input(
            "--out",
            "out",
            out.display(),
            "an empty or new output directory (it holds part files of an interrupted run; \
             pass --resume to complete it)",
        ));
    }
    std::fs::create_dir_all(&parts).map_err(|e| out_dir_error(&parts, &e))?;
    // Leftover temp files of a killed run: any in the parts directory, and those of this run's
    // final tables and manifest in the output directory (a kill while the final tables were
    // being streamed leaves e.g. `bridge.parquet.<pid>.<n>.tmp`).
    let own_prefixes: Vec<String> = TABLES
        .iter()
        .map(|n| format!("{n}{suffix}.parquet."))
        .chain(std::iter::once(format!("manifest{suffix}.json.")))
        .collect();
    for (dir, all) in [(&parts, true), (out, false)] {
        if let Ok(rd) = std::fs::read_dir(dir) {
            for e in rd.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                if name.ends_with(crate::output::TEMP_SUFFIX)
                    && (all || own_prefixes.iter().any(|p| name.starts_with(p.as_str())))
                {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
    }
    let md = metadata(plan, chunk, opts.shard);
    let shard_jobs: usize = chunks
        .clone()
        .map(|c| ((c + 1) * chunk).min(n_jobs) - c * chunk)
        .sum();

    let mut todo = Vec::new();
    let mut resumed = 0;
    if !final_jobs.exists() {
        for c in chunks.clone() {
            let jobs = &plan.jobs[c * chunk..((c + 1) * chunk).min(n_jobs)];
            let jp = parts.join(format!("jobs-{c:06}.parquet"));
            if opts.resume && jp.exists() {
                let (t, pmd) = read_table(&jp)?;
                let ids_match = match t.column("job_id") {
                    Some(ColumnData::Str(ids)) => {
                        ids.len() == jobs.len() && ids.iter().zip(jobs).all(|(a, j)| *a == j.id)
                    }
                    _ => false,
                };
                if !ids_match {
                    return Err(Error::output(
                        &jp,
                        "holds jobs of a different sweep; use a new --out",
                    ));
                }
                check_same_spec(&jp, &pmd, plan)?;
                resumed += jobs.len();
            } else {
                todo.push(c);
            }
        }
    } else {
        // A finished run: resuming is a no-op, but only for this very sweep (or shard).
        let (t, fmd) = read_table(&final_jobs)?;
        let expected = chunks
            .clone()
            .flat_map(|c| &plan.jobs[c * chunk..((c + 1) * chunk).min(n_jobs)]);
        let ids_match = match t.column("job_id") {
            Some(ColumnData::Str(ids)) => {
                ids.len() == shard_jobs && ids.iter().zip(expected).all(|(a, j)| *a == j.id)
            }
            _ => false,
        };
        if !ids_match {
            return Err(Error::output(
                &final_jobs,
                format!(
                    "holds the finished tables of a different sweep ({} jobs; this one has {}); \
                     use a new --out",
                    t.num_rows(),
                    shard_jobs
                ),
            ));
        }
        check_same_spec(&final_jobs, &fmd, plan)?;
        resumed = shard_jobs;
    }

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| Error::Invalid(format!("cannot start the thread pool: {e}")))?;
    progress.start(shard_jobs as u64, resumed as u64);
    let mut computed = 0;
    // Part files are written by one writer thread, in chunk order, while the pool computes the
    // next chunk (the fsyncs of the atomic writes then cost no compute time).
    let (tx, rx) = std::sync::mpsc::sync_channel::<(usize, [Table; 4])>(2);
    let writer = {
        let parts = parts.clone();
        let md = md.clone();
        std::thread::spawn(move || -> Result<()> {
            for (c, tabs) in rx {
                // The jobs part is written last: its presence marks the chunk complete.
                for k in [1, 2, 3, 0] {
                    write_table(
                        &parts.join(format!("{}-{c:06}.parquet", TABLES[k])),
                        &tabs[k],
                        &md,
                    )?;
                }
            }
            Ok(())
        })
    };
    let mut send_failed = false;
    for c in &todo {
        let jobs = &plan.jobs[c * chunk..((c + 1) * chunk).min(n_jobs)];
        let results: Vec<JobResult> = pool.install(|| {
            jobs.par_iter()
                .map(|j| {
                    let r = run_job(plan, j, out);
                    progress.inc(1);
                    r
                })
                .collect()
        });
        computed += jobs.len();
        if tx.send((*c, chunk_tables(plan, jobs, &results))).is_err() {
            send_failed = true;
            break;
        }
    }
    drop(tx);
    match writer.join() {
        Ok(r) => r?,
        Err(_) => {
            return Err(Error::output(
                &parts,
                "the part-file writer thread panicked",
            ))
        }
    }
    if send_failed {
        return Err(Error::output(&parts, "the part-file writer stopped early"));
    }
    progress.finish();

    // Final tables, streamed from the parts; jobs last, so its presence means all are complete.
    let mut tables = Vec::new();
    for name in [TABLES[1], TABLES[2], TABLES[3], TABLES[0]] {
        let path = out.join(format!("{name}{suffix}.parquet"));
        if !final_jobs.exists() {
            let mut w = TableWriter::create(&path, &md)?;
            for c in chunks.clone() {
                let (t, _) = read_table(&parts.join(format!("{name}-{c:06}.parquet")))?;
                w.write(&t)?;
            }
            if chunks.is_empty() {
                w.write(&empty_table(plan, name))?;
            }
            w.finish()?;
        }
        tables.push(path);
    }
    tables.rotate_right(1);
    let _ = std::fs::remove_dir_all(&parts);

    let (jt, _) = read_table(&final_jobs)?;
    let failures: Vec<serde_json::Value> = match (
        jt.column("status"),
        jt.column("message"),
        jt.column("job_index"),
    ) {
        (Some(ColumnData::Str(s)), Some(ColumnData::Str(m)), Some(ColumnData::U64(ix))) => s
            .iter()
            .zip(m)
            .zip(ix)
            .filter(|((s, _), _)| s.as_str() != "ok")
            .map(|((_, m), i)| serde_json::json!({"job_index": i, "message": m}))
            .collect(),
        _ => Vec::new(),
    };
    let wall_s = t0.elapsed().as_secs_f64();
    let manifest = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(&plan.spec_json()).unwrap_or_default(),
        "jobs_total": n_jobs,
        "jobs_in_this_output": shard_jobs,
        "shard": opts.shard.map(|(k, n)| format!("{k}/{n}")),
        "distinct_bridges": plan.groups.len(),
        "computed_now": computed,
        "resumed": resumed,
        "failed": failures.len(),
        "failures": failures.iter().take(1000).collect::<Vec<_>>(),
        "threads": pool.current_num_threads(),
        "chunk_jobs": chunk,
        "wall_time_s": wall_s,
        "tables": tables.iter().map(|p| p.file_name().map(|f| f.to_string_lossy().to_string())).collect::<Vec<_>>(),
    });
    write_json_atomic(&out.join(format!("manifest{suffix}.json")), &manifest)?;
    Ok(RunSummary {
        jobs: shard_jobs,
        computed,
        resumed,
        failed: failures.len(),
        wall_s,
        tables,
    })
}

/// The output directory (given with `--out`) cannot be created.
fn out_dir_error(dir: &Path, e: &std::io::Error) -> Error {
    Error::input(
        "--out",
        "out",
        dir.display(),
        format!("a directory that can be created and written ({e})"),
    )
}

/// A resumed table must come from the same sweep specification (base scenario and axes, as
/// stored in `vbisweep.spec`), not only the same job ids: a plan that gains a constant axis, say,
/// keeps its job ids but its tables gain a column.
fn check_same_spec(path: &Path, md: &[(String, String)], plan: &Plan) -> Result<()> {
    if !same_spec(md, &plan.spec_json()) {
        return Err(Error::output(
            path,
            "holds jobs of a different sweep specification (its base scenario or axes differ \
             from this sweep's, as stored in vbisweep.spec); use a new --out",
        ));
    }
    Ok(())
}

/// Whether a table's footer metadata carries this sweep specification.
fn same_spec(md: &[(String, String)], spec: &str) -> bool {
    md.iter().any(|(k, v)| k == "vbisweep.spec" && v == spec)
}

/// Whether `out` holds tables or part files of a sweep other than `plan` (a different
/// specification), which [`run`] with `resume` would refuse.
pub fn holds_other_sweep(plan: &Plan, out: &Path) -> bool {
    let spec = plan.spec_json();
    let differs = |p: &Path| read_table(p).is_ok_and(|(_, md)| !same_spec(&md, &spec));
    let mut files = vec![out.join("jobs.parquet")];
    if let Ok(rd) = std::fs::read_dir(out.join("parts")) {
        files.extend(rd.flatten().map(|e| e.path()).filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("jobs-") && n.ends_with(".parquet"))
        }));
    }
    files.iter().filter(|p| p.exists()).any(|p| differs(p))
}

/// Remove the outputs of an unsharded sweep from `out`, and nothing else: the tables, the
/// manifest, `parts/` and `histories/` (other files a user keeps there stay).
pub fn clear_sweep_outputs(out: &Path) -> Result<()> {
    let rm_file = |p: PathBuf| match std::fs::remove_file(&p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&p, e)),
        _ => Ok(()),
    };
    let rm_dir = |p: PathBuf| match std::fs::remove_dir_all(&p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&p, e)),
        _ => Ok(()),
    };
    for t in TABLES {
        rm_file(out.join(format!("{t}.parquet")))?;
    }
    rm_file(out.join("manifest.json"))?;
    rm_dir(out.join("parts"))?;
    rm_dir(out.join("histories"))
}

fn metadata(plan: &Plan, chunk: usize, shard: Option<(usize, usize)>) -> Vec<(String, String)> {
    vec![
        (
            "vbisweep.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("vbisweep.spec".to_string(), plan.spec_json()),
        (
            "vbisweep.total_jobs".to_string(),
            plan.jobs.len().to_string(),
        ),
        ("vbisweep.chunk_jobs".to_string(), chunk.to_string()),
        (
            "vbisweep.shard".to_string(),
            shard.map_or("all".to_string(), |(k, n)| format!("{k}/{n}")),
        ),
    ]
}

fn empty_table(plan: &Plan, name: &str) -> Table {
    let [j, b, v, t] = chunk_tables(plan, &[], &[]);
    match name {
        "jobs" => j,
        "bridge" => b,
        "vehicles" => v,
        _ => t,
    }
}

/// Column type of an axis key from its values.
fn axis_column(plan: &Plan, k: usize, jobs: &[Job]) -> ColumnData {
    let all = plan.spec.axes.iter().flat_map(|a| a.values.iter()).nth(k);
    let kind = all.map_or(0, |vals| {
        if vals.iter().all(|v| v.is_integer()) {
            0
        } else if vals.iter().all(|v| v.is_integer() || v.is_float()) {
            1
        } else if vals.iter().all(|v| v.is_bool()) {
            2
        } else {
            3
        }
    });
    fn val(j: &Job, k: usize) -> &toml::Value {
        &j.values[k]
    }
    let get = |j| val(j, k);
    match kind {
        0 => ColumnData::I64(
            jobs.iter()
                .map(|j| get(j).as_integer().unwrap_or(0))
                .collect(),
        ),
        1 => ColumnData::F64(
            jobs.iter()
                .map(|j| {
                    let v = get(j);
                    v.as_float()
                        .or_else(|| v.as_integer().map(|i| i as f64))
                        .unwrap_or(f64::NAN)
                })
                .collect(),
        ),
        2 => ColumnData::Bool(
            jobs.iter()
                .map(|j| get(j).as_bool().unwrap_or(false))
                .collect(),
        ),
        _ => ColumnData::Str(
            jobs.iter()
                .map(|j| match get(j) {
                    toml::Value::String(s) => s.clone(),
                    v => v.to_string(),
                })
                .collect(),
        ),
    }
}

fn chunk_tables(plan: &Plan, jobs: &[Job], results: &[JobResult]) -> [Table; 4] {
    let mut jt = Table::new();
    jt.push(
        "job_index",
        ColumnData::U64(jobs.iter().map(|j| j.index as u64).collect()),
    );
    jt.push(
        "job_id",
        ColumnData::Str(jobs.iter().map(|j| j.id.clone()).collect()),
    );
    jt.push(
        "status",
        ColumnData::Str(
            results
                .iter()
                .map(|r| if r.outcome.is_ok() { "ok" } else { "failed" }.to_string())
                .collect(),
        ),
    );
    jt.push(
        "message",
        ColumnData::Str(
            results
                .iter()
                .map(|r| r.outcome.as_ref().err().cloned().unwrap_or_default())
                .collect(),
        ),
    );
    for (k, key) in plan.keys.iter().enumerate() {
        jt.push(key.clone(), axis_column(plan, k, jobs));
    }
    let f = |g: &dyn Fn(&JobOutcome) -> f64| {
        ColumnData::F64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(f64::NAN, g))
                .collect(),
        )
    };
    jt.push("speed_kmh", f(&|o| o.speed_kmh));
    jt.push("f_vertical_hz", f(&|o| o.f_vertical_hz));
    jt.push("f_lateral_hz", f(&|o| o.f_lateral_hz));
    jt.push("s_b_vertical", f(&|o| o.s_b_vertical));
    jt.push("s_b_lateral", f(&|o| o.s_b_lateral));
    jt.push("peak_deck_accel_m_s2", f(&|o| o.peak_deck_accel_m_s2));
    jt.push("deck_accel_limit_m_s2", f(&|o| o.deck_accel_limit_m_s2));
    jt.push(
        "deck_accel_exceeded",
        ColumnData::Bool(
            results
                .iter()
                .map(|r| r.outcome.as_ref().is_ok_and(|o| o.deck_accel_exceeded))
                .collect(),
        ),
    );
    jt.push(
        "bridge_modes_used",
        ColumnData::I64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(0, |o| o.bridge_modes_used as i64))
                .collect(),
        ),
    );
    jt.push(
        "steps",
        ColumnData::I64(
            results
                .iter()
                .map(|r| r.outcome.as_ref().map_or(0, |o| o.steps as i64))
                .collect(),
        ),
    );
    for k in 0..5 {
        jt.push(
            format!("f_vehicle_{}_hz", k + 1),
            f(&|o| o.vehicle_frequencies_hz.get(k).copied().unwrap_or(f64::NAN)),
        );
    }
    for k in 0..5 {
        jt.push(
            format!("s_v_{}", k + 1),
            f(&|o| o.s_v.get(k).copied().unwrap_or(f64::NAN)),
        );
    }
    jt.push("constraint_drift_m", f(&|o| o.constraint_drift_m));

    // Bridge rows: one per job and observation point.
    let mut ix = Vec::new();
    let mut ids = Vec::new();
    let mut point = Vec::new();
    let mut span = Vec::new();
    let mut cols: Vec<Vec<f64>> = vec![Vec::new(); 10];
    for (j, r) in jobs.iter().zip(results) {
        if let Ok(o) = &r.outcome {
            for (p, x) in o.points.iter().enumerate() {
                ix.push(j.index as u64);
                ids.push(j.id.clone());
                point.push(p as i64);
                span.push(x.span as i64);
                let vals = [
                    x.s_m,
                    x.peak_vertical_disp_m,
                    x.peak_radial_disp_m,
                    x.static_vertical_disp_m,
                    x.pseudo_static_radial_disp_m,
                    x.impact_factor_vertical,
                    x.impact_factor_radial,
                    x.peak_vertical_accel_m_s2,
                    x.residual_vertical_amplitude_m,
                    x.residual_radial_amplitude_m,
                ];
                for (c, v) in cols.iter_mut().zip(vals) {
                    c.push(v);
                }
            }
        }
    }
    let mut bt = Table::new();
    bt.push("job_index", ColumnData::U64(ix));
    bt.push("job_id", ColumnData::Str(ids));
    bt.push("point", ColumnData::I64(point));
    bt.push("span", ColumnData::I64(span));
    let names = [
        "s_m",
        "peak_vertical_disp_m",
        "peak_radial_disp_m",
        "static_vertical_disp_m",
        "pseudo_static_radial_disp_m",
        "impact_factor_vertical",
        "impact_factor_radial",
        "peak_vertical_accel_m_s2",
        "residual_vertical_amplitude_m",
        "residual_radial_amplitude_m",
    ];
    for (n, c) in names.iter().zip(cols) {
        bt.push(*n, ColumnData::F64(c));
    }

    // Vehicle rows: one per job and car (sprung-mass and multibody vehicles).
    let mut vix = Vec::new();
    let mut vids = Vec::new();
    let mut vcar = Vec::new();
    let vnames = [
        "peak_car_accel_lateral_m_s2",
        "peak_car_accel_vertical_m_s2",
        "peak_car_accel_roll_rad_s2",
        "peak_car_accel_yaw_rad_s2",
        "peak_car_accel_pitch_rad_s2",
        "max_wheel_load_n",
        "min_wheel_load_n",
        "static_wheel_load_n",
        "derailment_coefficient",
        "wheel_unloading_rate",
        "peak_lateral_wheelset_force_n",
        "sperling_vertical",
        "sperling_lateral",
    ];
    let mut vcols: Vec<Vec<f64>> = vec![Vec::new(); vnames.len()];
    for (j, r) in jobs.iter().zip(results) {
        if let Ok(o) = &r.outcome {
            for c in &o.cars {
                vix.push(j.index as u64);
                vids.push(j.id.clone());
                vcar.push(c.car as i64);
                let vals = [
                    c.peak_car_accel_lateral_m_s2,
                    c.peak_car_accel_vertical_m_s2,
                    c.peak_car_accel_roll_rad_s2,
                    c.peak_car_accel_yaw_rad_s2,
                    c.peak_car_accel_pitch_rad_s2,
                    c.max_wheel_load_n,
                    c.min_wheel_load_n,
                    c.static_wheel_load_n,
                    c.derailment_coefficient,
                    c.wheel_unloading_rate,
                    c.peak_lateral_wheelset_force_n,
                    c.sperling_vertical,
                    c.sperling_lateral,
                ];
                for (col, v) in vcols.iter_mut().zip(vals) {
                    col.push(v);
                }
            }
        }
    }
    let mut vt = Table::new();
    vt.push("job_index", ColumnData::U64(vix));
    vt.push("job_id", ColumnData::Str(vids));
    vt.push("car", ColumnData::I64(vcar));
    for (n, c) in vnames.iter().zip(vcols) {
        vt.push(*n, ColumnData::F64(c));
    }

    let mut tt = Table::new();
    tt.push(
        "job_index",
        ColumnData::U64(jobs.iter().map(|j| j.index as u64).collect()),
    );
    tt.push(
        "job_id",
        ColumnData::Str(jobs.iter().map(|j| j.id.clone()).collect()),
    );
    tt.push(
        "wall_time_s",
        ColumnData::F64(results.iter().map(|r| r.wall_s).collect()),
    );
    [jt, bt, vt, tt]
}

/// Merge shard outputs (`jobs.shard-K-of-N.parquet` etc. in `dirs`) into `out`, checking that
/// every job appears exactly once. The merged tables equal those of an unsharded run.
pub fn merge(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>> {
    let mut found: Vec<PathBuf> = Vec::new();
    for d in dirs {
        let rd = std::fs::read_dir(d).map_err(|e| Error::io(d, e))?;
        let mut names: Vec<PathBuf> = rd
            .flatten()
            .map(|e| e.path())
            .filter(|p| {
                p.file_name().is_some_and(|f| {
                    let f = f.to_string_lossy();
                    f.starts_with("jobs.shard-") && f.ends_with(".parquet")
                })
            })
            .collect();
        names.sort();
        found.extend(names);
    }
    if found.is_empty() {
        return Err(Error::Invalid(format!(
            "no shard tables (jobs.shard-K-of-N.parquet) found in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let mut md_ref: Option<Vec<(String, String)>> = None;
    let mut parts: [Vec<Table>; 4] = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    for jp in &found {
        let name = jp
            .file_name()
            .map(|f| f.to_string_lossy().to_string())
            .unwrap_or_default();
        let suffix = name
            .trim_start_matches("jobs")
            .trim_end_matches(".parquet")
            .to_string();
        let dir = jp.parent().unwrap_or(Path::new("."));
        for (i, t) in TABLES.iter().enumerate() {
            let p = dir.join(format!("{t}{suffix}.parquet"));
            let (tab, md) = read_table(&p)?;
            let md: Vec<(String, String)> = md
                .into_iter()
                .filter(|(k, _)| k != "vbisweep.shard")
                .collect();
            match &md_ref {
                None => md_ref = Some(md),
                Some(r) if *r != md => {
                    return Err(Error::output(
                        &p,
                        "belongs to a different sweep than the other shards",
                    ))
                }
                _ => {}
            }
            parts[i].push(tab);
        }
    }
    let md = md_ref.unwrap_or_default();
    let get = |k: &str| md.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
    let total: usize = get("vbisweep.total_jobs")
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let chunk: usize = get("vbisweep.chunk_jobs")
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CHUNK);
    let mut md_out = md.clone();
    md_out.push(("vbisweep.shard".to_string(), "all".to_string()));
    md_out.sort_by(|a, b| a.0.cmp(&b.0));
    // Reproduce the metadata order of an unsharded run.
    let order = [
        "vbisweep.version",
        "vbisweep.spec",
        "vbisweep.total_jobs",
        "vbisweep.chunk_jobs",
        "vbisweep.shard",
    ];
    md_out.sort_by_key(|(k, _)| order.iter().position(|o| o == k).unwrap_or(usize::MAX));

    std::fs::create_dir_all(out).map_err(|e| out_dir_error(out, &e))?;
    let mut written = Vec::new();
    for (i, name) in TABLES.iter().enumerate() {
        let all = Table::concat(&parts[i])?;
        let idx = match all.column("job_index") {
            Some(ColumnData::U64(v)) => v.clone(),
            _ => return Err(Error::Invalid(format!("{name} tables lack job_index"))),
        };
        if i == 0 {
            let mut seen = vec![0u8; total];
            for &j in &idx {
                let j = j as usize;
                if j >= total {
                    return Err(Error::Invalid(format!(
                        "job index {j} is beyond the plan of {total} jobs"
                    )));
                }
                seen[j] = seen[j].saturating_add(1);
            }
            if let Some(d) = seen.iter().position(|&c| c > 1) {
                return Err(Error::Invalid(format!(
                    "job {d} appears in more than one shard"
                )));
            }
            let missing: Vec<usize> = seen
                .iter()
                .enumerate()
                .filter(|(_, &c)| c == 0)
                .map(|(j, _)| j)
                .collect();
            if !missing.is_empty() {
                return Err(Error::Invalid(format!(
                    "{} job(s) missing from the shards (first: {:?})",
                    missing.len(),
                    &missing[..missing.len().min(10)]
                )));
            }
        }
        let mut order_idx: Vec<usize> = (0..idx.len()).collect();
        order_idx.sort_by_key(|&r| idx[r]);
        let sorted = all.take_rows(&order_idx);
        let sidx: Vec<u64> = order_idx.iter().map(|&r| idx[r]).collect();
        let path = out.join(format!("{name}.parquet"));
        let mut w = TableWriter::create(&path, &md_out)?;
        let n_chunks = total.div_ceil(chunk.max(1));
        let mut start = 0;
        for c in 0..n_chunks {
            let hi = ((c + 1) * chunk) as u64;
            let mut end = start;
            while end < sidx.len() && sidx[end] < hi {
                end += 1;
            }
            let rows: Vec<usize> = (start..end).collect();
            w.write(&sorted.take_rows(&rows))?;
            start = end;
        }
        w.finish()?;
        written.push(path);
    }
    Ok(written)
}
