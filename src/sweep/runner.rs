//! The sweep runner: jobs in fixed chunks, each chunk run on the rayon pool with an indexed
//! collect (so results are bit-identical for any thread count) and written as atomic part
//! files with a record of their sizes and checksums; the final tables are streamed from the
//! verified parts in chunk order (one row group per chunk). A killed run leaves only complete
//! part files; `--resume` verifies them and computes the rest. The folder's names, marks and
//! lock are in [`super::folder`]; what a run finds there is in [`super::resume`].

use super::folder::{file_entry, first_mismatch, parts_mark_text, spec_hash, FolderLock, Layout};
use super::plan::{Job, Plan};
use super::resume::{self, Target};
use super::tables::{chunk_tables, empty_table, write_histories};
use crate::error::{Error, Result};
use crate::output::layout::history_job;
use crate::output::{
    read_table, write_json_atomic, write_table, ColumnData, Table, TableReader, TableWriter,
};
use crate::scenario::limits;
use crate::simulation::{self, JobOutcome};
use crate::solver::{ObsHistory, VehicleHistory};
use rayon::prelude::*;
use std::path::{Path, PathBuf};
use std::time::Instant;

pub use super::folder::TABLES;

/// Progress reporting (implemented by the command line with a progress bar).
pub trait Progress: Sync {
    /// The run starts: `total` jobs in this run, `done` already on disk.
    fn start(&self, total: u64, done: u64);
    /// `n` more jobs finished.
    fn inc(&self, n: u64);
    /// The run ended.
    fn finish(&self);
    /// Something the user should know that does not stop the run (a damaged part computed
    /// again, a folder left in place). The same lines are in [`RunSummary::warnings`].
    fn warn(&self, message: &str) {
        let _ = message;
    }
}

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Worker threads (0 = all cores; at most [`limits::THREADS_PER_CORE`] per core).
    pub threads: usize,
    /// Skip the chunks already on disk.
    pub resume: bool,
    /// Run only slice K of N (1-based K).
    pub shard: Option<(usize, usize)>,
    /// Jobs per chunk (part file and final row group), 1 to [`limits::MAX_CHUNK`].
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
    /// The folder already held this sweep's finished, verified tables; nothing was written.
    pub already_finished: bool,
    /// Failed jobs.
    pub failed: usize,
    /// Wall time, s.
    pub wall_s: f64,
    /// Tables written.
    pub tables: Vec<PathBuf>,
    /// Warnings (also given to [`Progress::warn`]).
    pub warnings: Vec<String>,
}

/// Default jobs per chunk.
pub const DEFAULT_CHUNK: usize = 256;

/// The outcome of one job, its wall time, and the records of the history files it wrote.
#[derive(Debug)]
pub(super) struct JobResult {
    /// Reduced results, or why the job failed.
    pub outcome: std::result::Result<JobOutcome, String>,
    /// Wall time, s.
    pub wall_s: f64,
    /// `{name, bytes, fnv1a64}` of each history file written.
    pub histories: Vec<serde_json::Value>,
}

/// Run one job; with `output.history` its histories go to `DIR/histories/`, marked with the
/// sweep's spec hash.
fn run_job(plan: &Plan, job: &Job, layout: &Layout, mark: &str) -> JobResult {
    let t0 = Instant::now();
    let mut histories = Vec::new();
    let outcome = plan
        .scenario(job)
        .and_then(|(sc, pb)| {
            if !sc.history {
                return simulation::simulate(&sc, &pb, None);
            }
            let mut h = ObsHistory::default();
            let mut vh = VehicleHistory::default();
            let o = simulation::simulate_recorded(&sc, &pb, Some(&mut h), Some(&mut vh))?;
            let dir = layout.histories();
            std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
            let metadata = [
                ("vbisweep.job_id".to_string(), job.id.clone()),
                ("vbisweep.spec_fnv1a64".to_string(), mark.to_string()),
            ];
            let stem = dir.join(crate::output::layout::history_stem(job.index));
            for p in write_histories(&stem, &h, &vh, &pb, &metadata)? {
                let name = p.file_name().map(|f| f.to_string_lossy().to_string());
                histories.push(file_entry(&dir, &name.unwrap_or_default())?);
            }
            Ok(o)
        })
        .map_err(|e| e.to_string());
    JobResult {
        outcome,
        wall_s: t0.elapsed().as_secs_f64(),
        histories,
    }
}

/// Refuse options outside their limits, naming the flag.
fn check_options(opts: &RunOptions) -> Result<()> {
    if let Some((k, n)) = opts.shard {
        if n == 0 || k == 0 || k > n || n > limits::MAX_SHARDS {
            return Err(Error::input(
                "--shard",
                "shard",
                format!("{k}/{n}"),
                format!("K/N with 1 <= K <= N <= {}", limits::MAX_SHARDS),
            ));
        }
    }
    if opts.threads > limits::max_threads() {
        return Err(Error::input(
            "--threads",
            "threads",
            opts.threads,
            format!(
                "0 (all cores) to {} ({} per core on this machine's {} cores)",
                limits::max_threads(),
                limits::THREADS_PER_CORE,
                limits::cores()
            ),
        ));
    }
    limits::check_chunk(opts.chunk)
}

/// Create the parts folder with its mark (the spec hash), or check an existing mark.
fn prepare_parts(layout: &Layout, mark: &str) -> Result<()> {
    let parts = layout.parts();
    std::fs::create_dir_all(&parts).map_err(|e| out_dir_error(&parts, &e))?;
    if !layout.parts_mark().exists() {
        crate::output::write_bytes_atomic(&layout.parts_mark(), mark.as_bytes())?;
    }
    Ok(())
}

/// Write the four parts of chunk `c`, then its record (sizes and checksums of the parts and
/// of the chunk's histories). The record is written last: it marks the chunk complete.
fn write_chunk(
    layout: &Layout,
    target: &Target<'_>,
    c: usize,
    tables: &[Table; 4],
    histories: Vec<serde_json::Value>,
    md: &[(String, String)],
) -> Result<()> {
    let mut files = Vec::new();
    for k in [1, 2, 3, 0] {
        let name = super::folder::part_name(TABLES[k], c);
        write_table(&layout.parts().join(&name), &tables[k], md)?;
        files.push(file_entry(&layout.parts(), &name)?);
    }
    let jobs = target.chunk_jobs(c);
    let record = serde_json::json!({
        "chunk": c,
        "spec_fnv1a64": spec_hash(&target.spec),
        "first_job": jobs.first().map(|j| j.index),
        "jobs": jobs.len(),
        "job_ids_fnv1a64": target.ids_hash(c),
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "schema_fnv1a64": target.schema,
        "files": files,
        "histories": histories,
    });
    write_json_atomic(&layout.chunk_record(c), &record)
}

/// Compute the chunks `todo` on the pool; a writer thread writes each chunk's parts while the
/// pool computes the next (the fsyncs of the atomic writes then cost no compute time).
fn compute_chunks(
    plan: &Plan,
    layout: &Layout,
    target: &Target<'_>,
    todo: &[usize],
    pool: &rayon::ThreadPool,
    md: &[(String, String)],
    progress: &dyn Progress,
) -> Result<usize> {
    let mark = spec_hash(&target.spec);
    let mut computed = 0;
    let (tx, rx) = std::sync::mpsc::sync_channel::<(usize, [Table; 4], Vec<serde_json::Value>)>(2);
    let writer_result = std::thread::scope(|scope| {
        let writer = scope.spawn(|| -> Result<()> {
            for (c, tabs, histories) in rx {
                write_chunk(layout, target, c, &tabs, histories, md)?;
            }
            Ok(())
        });
        let mut send_failed = false;
        for &c in todo {
            let jobs = target.chunk_jobs(c);
            let mut results: Vec<JobResult> = pool.install(|| {
                jobs.par_iter()
                    .map(|j| {
                        let r = run_job(plan, j, layout, &mark);
                        progress.inc(1);
                        r
                    })
                    .collect()
            });
            computed += jobs.len();
            let histories = results
                .iter_mut()
                .flat_map(|r| std::mem::take(&mut r.histories))
                .collect();
            if tx
                .send((c, chunk_tables(plan, jobs, &results), histories))
                .is_err()
            {
                send_failed = true;
                break;
            }
        }
        drop(tx);
        let joined = writer.join().unwrap_or_else(|_| {
            Err(Error::output(
                layout.parts(),
                "the part-file writer panicked",
            ))
        });
        joined.and_then(|()| {
            if send_failed {
                Err(Error::output(
                    layout.parts(),
                    "the part-file writer stopped early",
                ))
            } else {
                Ok(())
            }
        })
    });
    writer_result.map(|()| computed)
}

/// The record of chunk `c`, as written by [`write_chunk`].
fn chunk_record(layout: &Layout, c: usize) -> Result<serde_json::Value> {
    let path = layout.chunk_record(c);
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    serde_json::from_str(&text).map_err(|e| Error::output(&path, format!("invalid record: {e}")))
}

/// Stream the final tables from the parts, each part verified against its chunk's record
/// first; the jobs table is written last, so its presence means all are complete. Returns
/// the histories' records of the output's chunks.
fn write_finals(
    plan: &Plan,
    layout: &Layout,
    target: &Target<'_>,
    md: &[(String, String)],
) -> Result<Vec<serde_json::Value>> {
    let records: Vec<serde_json::Value> = target
        .chunks
        .clone()
        .map(|c| chunk_record(layout, c))
        .collect::<Result<_>>()?;
    for k in [1, 2, 3, 0] {
        let name = TABLES[k];
        let mut w = TableWriter::create(&layout.table(name), md)?;
        for (c, rec) in target.chunks.clone().zip(&records) {
            let part = super::folder::part_name(name, c);
            let entry: Vec<serde_json::Value> = rec["files"]
                .as_array()
                .into_iter()
                .flatten()
                .filter(|e| e["name"].as_str() == Some(part.as_str()))
                .cloned()
                .collect();
            if entry.is_empty() {
                return Err(Error::output(
                    layout.chunk_record(c),
                    format!("does not list {part}"),
                ));
            }
            if let Some((path, why)) = first_mismatch(&layout.parts(), &entry) {
                return Err(Error::output(
                    path,
                    format!("{why}; run again with --resume"),
                ));
            }
            let (t, _) = read_table(&layout.parts().join(&part))?;
            w.write(&t)?;
        }
        if target.chunks.is_empty() {
            w.write(&empty_table(plan, name))?;
        }
        w.finish()?;
    }
    Ok(records
        .iter()
        .flat_map(|r| r["histories"].as_array().cloned().unwrap_or_default())
        .collect())
}

/// Run (part of) a plan into `opts.out`; a sweep with a refined axis runs its refinement
/// rounds ([`super::refine`]).
pub fn run(plan: &Plan, opts: &RunOptions, progress: &dyn Progress) -> Result<RunSummary> {
    if plan.spec.refined().is_some() {
        return super::refine::run_refined(plan, opts, progress);
    }
    run_plain(plan, opts, progress)
}

/// Run (part of) a plan's jobs, as they are, into `opts.out`.
pub(super) fn run_plain(
    plan: &Plan,
    opts: &RunOptions,
    progress: &dyn Progress,
) -> Result<RunSummary> {
    let t0 = Instant::now();
    check_options(opts)?;
    let chunk = opts.chunk;
    // A shard is a contiguous run of jobs of about 1/N of the estimated work; its chunks
    // (part files and, unsharded, row groups) are counted from its first job.
    let jobs = match opts.shard {
        None => &plan.jobs[..],
        Some((k, n)) => &plan.jobs[super::cost::shard_range(&plan.jobs, k, n)],
    };
    let target = Target {
        spec: plan.spec_json(),
        chunk,
        jobs,
        chunks: 0..jobs.len().div_ceil(chunk),
        schema: resume::schema_hash(&super::tables::chunk_tables(plan, &[], &[])),
    };
    let layout = Layout::new(&opts.out, opts.shard);
    std::fs::create_dir_all(&layout.dir).map_err(|e| out_dir_error(&layout.dir, &e))?;
    let _lock = FolderLock::acquire(&layout)?;
    super::folder::claim_folder(&layout, &target.spec, Some(layout.shards), false)?;
    resume::check_folder(&layout, &target, opts.resume)?;
    resume::remove_leftover_temps(&layout, &target);
    let md = metadata(plan, chunk, opts.shard);
    let shard_jobs = target.output_jobs().count();
    let mut warnings = Vec::new();

    // The manifest is written after the final tables: both present means a finished run.
    let finished = layout.table("jobs").exists() && layout.manifest().exists();
    let (todo, resumed) = if finished {
        (Vec::new(), resume::verify_finished(&layout, &target)?)
    } else {
        prepare_parts(&layout, &parts_mark_text(&target.spec, chunk))?;
        resume::pending_chunks(&layout, &target, &mut warnings)?
    };
    for w in &warnings {
        progress.warn(w);
    }

    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(opts.threads)
        .build()
        .map_err(|e| Error::Invalid(format!("cannot start the thread pool: {e}")))?;
    progress.start(shard_jobs as u64, resumed as u64);
    let computed = compute_chunks(plan, &layout, &target, &todo, &pool, &md, progress)?;
    progress.finish();

    let tables: Vec<PathBuf> = TABLES.iter().map(|t| layout.table(t)).collect();
    if finished {
        // Verified and complete: its manifest stays as the run that wrote it left it (a kill
        // after the manifest may have left the parts behind).
        let (failed, _) = failures(&layout.table("jobs"))?;
        if let Some(w) = resume::remove_parts(&layout) {
            progress.warn(&w);
            warnings.push(w);
        }
        return Ok(RunSummary {
            jobs: shard_jobs,
            computed,
            resumed,
            already_finished: true,
            failed,
            wall_s: t0.elapsed().as_secs_f64(),
            tables,
            warnings,
        });
    }
    let histories = write_finals(plan, &layout, &target, &md)?;

    let (failed, failures) = failures(&layout.table("jobs"))?;
    let wall_s = t0.elapsed().as_secs_f64();
    let manifest = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(&target.spec).unwrap_or_default(),
        "jobs_total": plan.jobs.len(),
        "jobs_in_this_output": shard_jobs,
        "shard": opts.shard.map(|(k, n)| format!("{k}/{n}")),
        "distinct_bridges": plan.groups.len(),
        "computed_now": computed,
        "resumed": resumed,
        "failed": failed,
        "failures": failures,
        "threads": pool.current_num_threads(),
        "chunk_jobs": chunk,
        "wall_time_s": wall_s,
        "tables": tables.iter().map(|p| p.file_name().map(|f| f.to_string_lossy().to_string())).collect::<Vec<_>>(),
        "files": table_entries(&layout)?,
        "histories": histories,
    });
    write_json_atomic(&layout.manifest(), &manifest)?;
    // Only now are the parts redundant: a kill before this point resumes from them.
    if let Some(w) = resume::remove_parts(&layout) {
        progress.warn(&w);
        warnings.push(w);
    }
    Ok(RunSummary {
        jobs: shard_jobs,
        computed,
        resumed,
        already_finished: false,
        failed,
        wall_s,
        tables,
        warnings,
    })
}

/// Sizes and checksums of the four final tables of `layout`, for its manifest.
pub(super) fn table_entries(layout: &Layout) -> Result<Vec<serde_json::Value>> {
    TABLES
        .iter()
        .map(|t| {
            let path = layout.table(t);
            let name = path.file_name().map(|f| f.to_string_lossy().to_string());
            file_entry(&layout.dir, &name.unwrap_or_default())
        })
        .collect()
}

/// Most failed jobs a manifest lists.
const LISTED_FAILURES: usize = 1000;

/// The number of failed jobs in a jobs table and the first [`LISTED_FAILURES`] of them as
/// `{job_index, message}` (read batch by batch).
pub(super) fn failures(jobs_table: &Path) -> Result<(usize, Vec<serde_json::Value>)> {
    let mut r = TableReader::open(jobs_table)?;
    let mut count = 0;
    let mut out = Vec::new();
    while let Some(jt) = r.next_batch()? {
        if let (Some(ColumnData::Str(s)), Some(ColumnData::Str(m)), Some(ColumnData::U64(ix))) = (
            jt.column("status"),
            jt.column("message"),
            jt.column("job_index"),
        ) {
            for ((s, m), i) in s.iter().zip(m).zip(ix) {
                if s.as_str() != "ok" {
                    count += 1;
                    if out.len() < LISTED_FAILURES {
                        out.push(serde_json::json!({"job_index": i, "message": m}));
                    }
                }
            }
        }
    }
    Ok((count, out))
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

/// Whether `out` holds tables or part files of a sweep other than `plan` (a different
/// specification), which [`run`] with `resume` would refuse.
pub fn holds_other_sweep(plan: &Plan, out: &Path) -> bool {
    let spec = plan.spec_json();
    let layout = Layout::new(out, None);
    let other_table = layout
        .finals()
        .iter()
        .any(|p| p.exists() && super::folder::owner(p, &spec) == super::folder::Owner::OtherSweep);
    let hash = spec_hash(&spec);
    let other_parts = std::fs::read_to_string(layout.parts_mark())
        .is_ok_and(|m| m.split_whitespace().next() != Some(hash.as_str()));
    let other_mark = std::fs::read_to_string(layout.folder_mark())
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|m| m["spec_fnv1a64"].as_str() != Some(hash.as_str()));
    other_table || other_parts || other_mark
}

/// Remove the outputs vbisweep wrote for an unsharded sweep in `out`, and nothing else: its
/// tables and manifest, its parts folder, and (when the folder serves an unsharded sweep) its
/// history files and the folder's mark. A user's files stay, and so do files vbisweep cannot
/// recognise as its own. Takes the folder's lock: a run at work there is not disturbed.
pub fn clear_sweep_outputs(out: &Path) -> Result<()> {
    let layout = Layout::new(out, None);
    let _lock = FolderLock::acquire(&layout)?;
    let rm = |p: &Path| match std::fs::remove_file(p) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(p, e)),
        _ => Ok(()),
    };
    for p in layout.finals() {
        if p.exists() && resume::is_vbisweep_file(&p) {
            rm(&p)?;
        }
    }
    if layout.parts_mark().exists() {
        let _ = resume::remove_parts(&layout);
    }
    let unsharded_folder = std::fs::read_to_string(layout.folder_mark())
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_none_or(|m| m["shards"].as_u64() == Some(0));
    if !unsharded_folder {
        return Ok(());
    }
    if let Ok(rd) = std::fs::read_dir(layout.histories()) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if history_job(&name).is_some()
                && name.ends_with(".parquet")
                && resume::is_vbisweep_file(&e.path())
            {
                rm(&e.path())?;
            }
        }
    }
    let _ = std::fs::remove_dir(layout.histories());
    rm(&layout.folder_mark())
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
