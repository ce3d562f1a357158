//! Running a refined sweep: the coarse grid and each refinement round as an ordinary run in
//! `OUT/refinement/round-R/` (so each resumes after a kill as any run does), the next round
//! decided from the finished tables of the earlier ones, and at the end the rounds' tables
//! streamed, in round order, into the tables of `OUT`.
//!
//! Shards: `--shard K/N` runs shard K of the coarse grid (round 0) only. The unsharded run
//! that follows (`vbisweep run FILE --out OUT`, the follow-up job of `vbisweep slurm`) merges
//! those shards and runs the refinement rounds: they are small, and each depends on the last.

use super::rounds::{next_jobs, round_plan};
use crate::error::{Error, Result};
use crate::output::{write_json_atomic, TableReader, TableWriter};
use crate::sweep::folder::{
    claim_folder, first_mismatch, owner, refuse_unless_ours, FolderLock, Layout, Owner, TABLES,
};
use crate::sweep::runner::{failures, table_entries, RunOptions, RunSummary};
use crate::sweep::{Plan, Progress};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The folder of all rounds, under the output folder.
pub const ROUNDS_DIR: &str = "refinement";

/// The folder of round `r`.
pub fn round_dir(out: &Path, r: usize) -> PathBuf {
    out.join(ROUNDS_DIR).join(format!("round-{r}"))
}

/// Run the refined sweep `plan` (whose spec has a refined axis) into `opts.out`.
pub fn run_refined(plan: &Plan, opts: &RunOptions, progress: &dyn Progress) -> Result<RunSummary> {
    let Some((axis, refinement)) = plan.spec.refined() else {
        return Err(Error::Invalid(
            "run_refined: the sweep has no refined axis".into(),
        ));
    };
    let t0 = Instant::now();
    let round_opts = |r: usize| RunOptions {
        out: round_dir(&opts.out, r),
        ..opts.clone()
    };
    if opts.shard.is_some() {
        return crate::sweep::runner::run_plain(plan, &round_opts(0), progress);
    }
    let spec = plan.spec_json();
    let layout = Layout::new(&opts.out, None);
    std::fs::create_dir_all(&layout.dir).map_err(|e| Error::io(&layout.dir, e))?;
    let _lock = FolderLock::acquire(&layout)?;
    claim_folder(&layout, &spec, Some(0), false)?;
    if let Some(jobs) = finished(&layout.dir, &spec)? {
        remove_rounds(&opts.out);
        return Ok(summary(jobs, 0, jobs, true, &layout, t0));
    }
    let rounds_dir = opts.out.join(ROUNDS_DIR);
    if rounds_dir.exists() && !opts.resume {
        return Err(Error::output(
            &rounds_dir,
            "holds the rounds of an interrupted refined run; pass --resume to complete it",
        ));
    }
    // The key index of the refined axis among the flattened keys.
    let k: usize = plan.spec.axes[..axis].iter().map(|a| a.keys.len()).sum();
    let mut rounds: Vec<Plan> = Vec::new();
    let (mut computed, mut resumed) = (0, 0);
    for r in 0..=refinement.max_rounds {
        let refined = if r == 0 {
            merge_coarse_shards(&round_dir(&opts.out, 0))?;
            None
        } else {
            let all: Vec<&Plan> = std::iter::once(plan).chain(&rounds).collect();
            let dirs: Vec<PathBuf> = (0..r).map(|i| round_dir(&opts.out, i)).collect();
            let dir_refs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
            let values = next_jobs(&all, &dir_refs, k, refinement)?;
            if values.is_empty() {
                break;
            }
            let first = all.iter().map(|p| p.jobs.len()).sum();
            Some(round_plan(plan, &all, &values, r as u32, first)?)
        };
        let this = refined.as_ref().unwrap_or(plan);
        match finished(&round_dir(&opts.out, r), &this.spec_json())? {
            Some(n) => resumed += n,
            None => {
                let s = crate::sweep::runner::run_plain(this, &round_opts(r), progress)?;
                computed += s.computed;
                resumed += s.resumed;
            }
        }
        rounds.extend(refined);
    }
    let dirs: Vec<PathBuf> = (0..=rounds.len())
        .map(|r| round_dir(&opts.out, r))
        .collect();
    let total: usize = plan.jobs.len() + rounds.iter().map(|p| p.jobs.len()).sum::<usize>();
    write_tables(&layout, &spec, &dirs, total, opts.chunk)?;
    let per_round: Vec<usize> = std::iter::once(plan)
        .chain(&rounds)
        .map(|p| p.jobs.len())
        .collect();
    write_manifest(&layout, &spec, plan, &per_round, computed, resumed, t0)?;
    remove_rounds(&opts.out);
    Ok(summary(total, computed, resumed, false, &layout, t0))
}

/// The jobs of the finished, unchanged output of `spec` in `dir` (its tables match its
/// manifest), or `None` when it is not finished.
fn finished(dir: &Path, spec: &str) -> Result<Option<usize>> {
    let layout = Layout::new(dir, None);
    let manifest = layout.manifest();
    if !(layout.table("jobs").exists() && manifest.exists()) {
        return Ok(None);
    }
    if owner(&manifest, spec) != Owner::ThisSweep {
        return Ok(None);
    }
    let text = std::fs::read_to_string(&manifest).map_err(|e| Error::io(&manifest, e))?;
    let m: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::output(&manifest, format!("invalid manifest: {e}")))?;
    let files = m["files"].as_array().cloned().unwrap_or_default();
    if let Some((path, why)) = first_mismatch(dir, &files) {
        return Err(Error::output(
            path,
            format!("{why} (a finished table changed after its run); remove the folder's tables and run again"),
        ));
    }
    Ok(Some(
        m["jobs_in_this_output"]
            .as_u64()
            .or(m["jobs_total"].as_u64())
            .unwrap_or(0) as usize,
    ))
}

/// Merge the shards of the coarse grid, if they are all there and not merged yet.
fn merge_coarse_shards(dir: &Path) -> Result<()> {
    let has_shards = std::fs::read_dir(dir).is_ok_and(|rd| {
        rd.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("jobs.shard-"))
    });
    if has_shards && !Layout::new(dir, None).table("jobs").exists() {
        crate::sweep::merge(&[dir.to_path_buf()], dir, false)?;
    }
    Ok(())
}

/// Stream the rounds' tables, in round order, into the tables of `layout`.
fn write_tables(
    layout: &Layout,
    spec: &str,
    dirs: &[PathBuf],
    total: usize,
    chunk: usize,
) -> Result<()> {
    let md = vec![
        (
            "vbisweep.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        ("vbisweep.spec".to_string(), spec.to_string()),
        ("vbisweep.total_jobs".to_string(), total.to_string()),
        ("vbisweep.chunk_jobs".to_string(), chunk.to_string()),
        ("vbisweep.shard".to_string(), "all".to_string()),
    ];
    for p in layout.finals() {
        refuse_unless_ours(&p, spec, "overwrite")?;
    }
    // The jobs table last: its presence with the manifest means the rest is complete.
    for name in [TABLES[1], TABLES[2], TABLES[3], TABLES[0]] {
        let mut w = TableWriter::create(&layout.table(name), &md)?;
        for dir in dirs {
            let mut r = TableReader::open(&Layout::new(dir, None).table(name))?;
            let mut any = false;
            while let Some(t) = r.next_batch()? {
                w.write(&t)?;
                any = true;
            }
            if !any && dir == &dirs[0] {
                w.write(&r.empty())?;
            }
        }
        w.finish()?;
    }
    Ok(())
}

/// `OUT/manifest.json` of a refined run: as an unsharded run's, with the jobs of each round.
fn write_manifest(
    layout: &Layout,
    spec: &str,
    plan: &Plan,
    per_round: &[usize],
    computed: usize,
    resumed: usize,
    t0: Instant,
) -> Result<()> {
    let total: usize = per_round.iter().sum();
    let (failed, listed) = failures(&layout.table("jobs"))?;
    let manifest = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(spec).unwrap_or_default(),
        "jobs_total": total,
        "jobs_in_this_output": total,
        "refinement_rounds": per_round.len() - 1,
        "jobs_per_round": per_round,
        "shard": serde_json::Value::Null,
        "distinct_bridges": plan.groups.len(),
        "computed_now": computed,
        "resumed": resumed,
        "failed": failed,
        "failures": listed,
        "wall_time_s": t0.elapsed().as_secs_f64(),
        "tables": TABLES.iter().map(|t| format!("{t}.parquet")).collect::<Vec<_>>(),
        "files": table_entries(layout)?,
        "histories": [],
    });
    write_json_atomic(&layout.manifest(), &manifest)
}

/// Remove the rounds' folders, now redundant, with the files vbisweep wrote there (the
/// tables, manifests, marks and locks of each round and of the coarse grid's shards); a
/// file it did not write keeps its folder.
fn remove_rounds(out: &Path) {
    let top = out.join(ROUNDS_DIR);
    let Ok(rd) = std::fs::read_dir(&top) else {
        return;
    };
    for round in rd.flatten().map(|e| e.path()) {
        let Ok(files) = std::fs::read_dir(&round) else {
            continue;
        };
        for f in files.flatten().map(|e| e.path()) {
            let name = f
                .file_name()
                .map(|n| n.to_string_lossy().to_string())
                .unwrap_or_default();
            let ours = name == ".vbisweep.json"
                || (name.starts_with(".vbisweep") && name.ends_with(".lock"))
                || ((name.ends_with(".parquet") || name.ends_with(".json"))
                    && owner(&f, "") != Owner::Foreign);
            if ours {
                let _ = std::fs::remove_file(&f);
            }
        }
        let _ = std::fs::remove_dir(&round);
    }
    let _ = std::fs::remove_dir(&top);
}

fn summary(
    jobs: usize,
    computed: usize,
    resumed: usize,
    already_finished: bool,
    layout: &Layout,
    t0: Instant,
) -> RunSummary {
    let failed = failures(&layout.table("jobs")).map_or(0, |(n, _)| n);
    RunSummary {
        jobs,
        computed,
        resumed,
        already_finished,
        failed,
        wall_s: t0.elapsed().as_secs_f64(),
        tables: TABLES.iter().map(|t| layout.table(t)).collect(),
        warnings: Vec::new(),
    }
}
