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
    claim_folder, first_mismatch, is_temp_of, owner, refuse_unless_ours, spec_hash, FolderLock,
    Layout, Owner, TABLES,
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
    let spec = plan.spec_json();
    let layout = Layout::new(&opts.out, None);
    check_rounds_folder(&opts.out, &spec)?;
    if opts.shard.is_some() {
        // A shard of the grid; nothing to do once the whole sweep is finished.
        if let Some(jobs) = finished(&layout.dir, &spec)? {
            return Ok(summary(jobs, 0, jobs, true, &layout, t0));
        }
        record_rounds(&opts.out, &spec, std::slice::from_ref(&spec))?;
        return crate::sweep::runner::run_plain(plan, &round_opts(0), progress);
    }
    std::fs::create_dir_all(&layout.dir).map_err(|e| Error::io(&layout.dir, e))?;
    let _lock = FolderLock::acquire(&layout)?;
    claim_folder(&layout, &spec, Some(0), false)?;
    if let Some(jobs) = finished(&layout.dir, &spec)? {
        let warnings = remove_rounds(&opts.out, &spec);
        warnings.iter().for_each(|w| progress.warn(w));
        let mut s = summary(jobs, 0, jobs, true, &layout, t0);
        s.warnings = warnings;
        return Ok(s);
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
    let mut specs: Vec<String> = Vec::new();
    let (mut computed, mut resumed) = (0, 0);
    let mut converged = false;
    for r in 0..=refinement.max_rounds {
        let refined = if r == 0 {
            merge_coarse_shards(&round_dir(&opts.out, 0), &spec)?;
            None
        } else {
            let values = next_round(plan, &rounds, &opts.out, k, refinement)?;
            if values.is_empty() {
                converged = true;
                break;
            }
            let all: Vec<&Plan> = std::iter::once(plan).chain(&rounds).collect();
            let first = all.iter().map(|p| p.jobs.len()).sum();
            Some(round_plan(plan, &all, &values, r as u32, first)?)
        };
        let this = refined.as_ref().unwrap_or(plan);
        specs.push(this.spec_json());
        record_rounds(&opts.out, &spec, &specs)?;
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
    let mut warnings = Vec::new();
    if !converged {
        let asked = next_round(plan, &rounds, &opts.out, k, refinement)?.len();
        if asked > 0 {
            warnings.push(format!(
                "the refinement stopped after max_rounds = {} rounds with {asked} more jobs \
                 asked for: some peaks are located or valued less well than the tolerances; \
                 raise max_rounds or the tolerances",
                refinement.max_rounds
            ));
        }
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
    let counts = Counts {
        per_round: &per_round,
        computed,
        resumed,
    };
    write_manifest(&layout, &spec, plan, &counts, &warnings, t0)?;
    warnings.extend(remove_rounds(&opts.out, &spec));
    warnings.iter().for_each(|w| progress.warn(w));
    let mut s = summary(total, computed, resumed, false, &layout, t0);
    s.warnings = warnings;
    Ok(s)
}

/// The value lists of the jobs the round after `rounds` asks for.
fn next_round(
    plan: &Plan,
    rounds: &[Plan],
    out: &Path,
    k: usize,
    refinement: &super::Refinement,
) -> Result<Vec<Vec<toml::Value>>> {
    let all: Vec<&Plan> = std::iter::once(plan).chain(rounds).collect();
    let dirs: Vec<PathBuf> = (0..all.len()).map(|i| round_dir(out, i)).collect();
    let dir_refs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
    next_jobs(&all, &dir_refs, k, refinement)
}

/// The record of the rounds' specifications, `OUT/refinement/rounds.json`: what the clean-up
/// may remove, round by round.
fn rounds_record(out: &Path) -> PathBuf {
    out.join(ROUNDS_DIR).join("rounds.json")
}

/// Write the record of the rounds `specs` of the sweep `spec`.
fn record_rounds(out: &Path, spec: &str, specs: &[String]) -> Result<()> {
    let dir = out.join(ROUNDS_DIR);
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let record = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(spec).unwrap_or_default(),
        "rounds": specs,
    });
    write_json_atomic(&rounds_record(out), &record)
}

/// `OUT/refinement/` may hold only this sweep's rounds: `round-R` folders and the record.
fn check_rounds_folder(out: &Path, spec: &str) -> Result<()> {
    let dir = out.join(ROUNDS_DIR);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        return Ok(());
    };
    let record = rounds_record(out);
    if record.exists() && owner(&record, spec) != Owner::ThisSweep {
        return Err(Error::output(
            &dir,
            "holds the rounds of another sweep (its rounds.json says so); use another --out, or \
             move the folder away",
        ));
    }
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let round = name
            .strip_prefix("round-")
            .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
        let ours = round || name == "rounds.json" || is_temp_of(&name, "rounds.json");
        if !ours {
            return Err(Error::output(
                e.path(),
                "is not a round of a refined run, and vbisweep keeps OUT/refinement/ for \
                 those; move it away",
            ));
        }
    }
    Ok(())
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

/// Merge the shards of the coarse grid, if there are shards and their merge is not finished
/// (a merge killed half-way is done again: it replaces only this sweep's files).
fn merge_coarse_shards(dir: &Path, spec: &str) -> Result<()> {
    let has_shards = std::fs::read_dir(dir).is_ok_and(|rd| {
        rd.flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("jobs.shard-"))
    });
    if has_shards && finished(dir, spec)?.is_none() {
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

/// The jobs of each round, and how many were computed now and found on disk.
struct Counts<'a> {
    per_round: &'a [usize],
    computed: usize,
    resumed: usize,
}

/// `OUT/manifest.json` of a refined run: as an unsharded run's, with the jobs of each round.
fn write_manifest(
    layout: &Layout,
    spec: &str,
    plan: &Plan,
    counts: &Counts<'_>,
    warnings: &[String],
    t0: Instant,
) -> Result<()> {
    let Counts {
        per_round,
        computed,
        resumed,
    } = *counts;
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
        "warnings": warnings,
        "wall_time_s": t0.elapsed().as_secs_f64(),
        "tables": TABLES.iter().map(|t| format!("{t}.parquet")).collect::<Vec<_>>(),
        "files": table_entries(layout)?,
        "histories": [],
    });
    write_json_atomic(&layout.manifest(), &manifest)
}

/// Remove the rounds' folders, now redundant: in each round recorded in `rounds.json`, the
/// files that carry that round's specification (tables, manifests, parts, the folder's mark),
/// each output's lock taken first, so a shard still at work there is left alone. A file
/// vbisweep did not write keeps its folder. Returns what could not be removed.
fn remove_rounds(out: &Path, spec: &str) -> Vec<String> {
    let top = out.join(ROUNDS_DIR);
    let record = rounds_record(out);
    if !top.exists() {
        return Vec::new();
    }
    let specs: Vec<String> = std::fs::read_to_string(&record)
        .ok()
        .filter(|_| owner(&record, spec) == Owner::ThisSweep)
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|v| v["rounds"].as_array().cloned())
        .map(|a| {
            a.iter()
                .filter_map(|s| s.as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let mut warnings = Vec::new();
    for (r, round_spec) in specs.iter().enumerate() {
        let dir = round_dir(out, r);
        if dir.exists() && !remove_round(&dir, round_spec) {
            warnings.push(format!(
                "{} was left in place: it holds files vbisweep did not write there, or a run \
                 at work",
                dir.display()
            ));
        }
    }
    if warnings.is_empty() {
        let _ = std::fs::remove_file(&record);
        // A kill during a write of the record leaves its temporary file.
        for e in std::fs::read_dir(&top).into_iter().flatten().flatten() {
            if is_temp_of(&e.file_name().to_string_lossy(), "rounds.json") {
                let _ = std::fs::remove_file(e.path());
            }
        }
        let _ = std::fs::remove_dir(&top);
    }
    warnings
}

/// Remove one round's outputs (unsharded and every shard of its mark's layout); whether the
/// folder is gone.
fn remove_round(dir: &Path, spec: &str) -> bool {
    let mark = Layout::new(dir, None).folder_mark();
    let mark_value = std::fs::read_to_string(&mark)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok());
    let ours = mark_value
        .as_ref()
        .is_some_and(|m| m["spec_fnv1a64"].as_str() == Some(spec_hash(spec).as_str()));
    let shards = mark_value
        .as_ref()
        .and_then(|m| m["shards"].as_u64())
        .unwrap_or(0) as usize;
    let mut layouts = vec![Layout::new(dir, None)];
    layouts.extend((1..=shards).map(|k| Layout::new(dir, Some((k, shards)))));
    for layout in &layouts {
        let Ok(_lock) = FolderLock::acquire(layout) else {
            return false;
        };
        for p in layout.finals() {
            if owner(&p, spec) == Owner::ThisSweep {
                let _ = std::fs::remove_file(&p);
            }
        }
        if layout.parts_mark().exists() {
            let _ = crate::sweep::resume::remove_parts(layout);
        }
    }
    if ours {
        let _ = std::fs::remove_file(&mark);
    }
    std::fs::remove_dir(dir).is_ok()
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
