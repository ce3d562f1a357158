//! What a run finds in its output folder before it computes anything: whose files are there,
//! which chunks are complete and verified, which must be computed again, and the leftovers of
//! a killed run that may be removed.

use super::folder::{
    first_mismatch, is_part_file, is_temp_of, owner, parts_mark_text, refuse_unless_ours,
    spec_hash, Layout, Owner, TABLES,
};
use super::plan::Job;
use crate::error::{Error, Result};
use crate::math::hash::fnv1a64;
use crate::output::layout::{history_job, HistoryKind};
use crate::output::{read_table, ColumnData, TEMP_SUFFIX};
use std::collections::BTreeSet;
use std::path::Path;

/// The sweep a run works for: its spec, and the jobs of its chunks.
#[derive(Debug)]
pub(super) struct Target<'a> {
    /// Canonical spec JSON.
    pub spec: String,
    /// Jobs per chunk.
    pub chunk: usize,
    /// The jobs of this output: the plan's, or a shard's.
    pub jobs: &'a [Job],
    /// The chunks of this output, counted from its first job.
    pub chunks: std::ops::Range<usize>,
    /// Hash of the four tables' column names, types and nullability ([`schema_hash`]): parts
    /// written by a build with other columns are not this run's.
    pub schema: String,
}

/// Hash of the column names, types and nullability of `tables`.
pub(super) fn schema_hash(tables: &[crate::output::Table]) -> String {
    let sig: Vec<String> = tables
        .iter()
        .flat_map(|t| {
            t.columns
                .iter()
                .map(|c| format!("{}:{}:{}", c.name, c.data.type_name(), c.valid.is_some()))
        })
        .collect();
    format!("{:016x}", fnv1a64(sig.join(",").as_bytes()))
}

impl Target<'_> {
    /// The jobs of chunk `c`.
    pub fn chunk_jobs(&self, c: usize) -> &[Job] {
        let lo = c * self.chunk;
        &self.jobs[lo.min(self.jobs.len())..((c + 1) * self.chunk).min(self.jobs.len())]
    }

    /// The jobs of this output.
    pub fn output_jobs(&self) -> impl Iterator<Item = &Job> {
        self.chunks.clone().flat_map(|c| self.chunk_jobs(c))
    }

    /// Hash of a chunk's job ids, in the chunk record.
    pub fn ids_hash(&self, c: usize) -> String {
        let ids: Vec<&str> = self.chunk_jobs(c).iter().map(|j| j.id.as_str()).collect();
        format!("{:016x}", fnv1a64(ids.join(",").as_bytes()))
    }
}

/// Job numbers that have history files (`job-NNNNNN*.parquet`, or their temporaries) in `dir`.
fn history_jobs(dir: &Path) -> BTreeSet<usize> {
    let mut set = BTreeSet::new();
    if let Ok(rd) = std::fs::read_dir(dir) {
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if let Some(i) = history_job(&name) {
                set.insert(i);
            }
        }
    }
    set
}

/// The history files of job `index` that exist.
pub(super) fn history_files(layout: &Layout, index: usize) -> Vec<String> {
    history_files_names(index)
        .into_iter()
        .filter(|n| layout.histories().join(n).exists())
        .collect()
}

/// Refuse to start when the folder holds files this run would overwrite and may not: files of
/// another sweep or of a user always; without `--resume`, those of an interrupted run of this
/// sweep. The finished tables of this very sweep are not refused: running the same command
/// twice finds them done (the run verifies and reuses them, as `--resume` would).
pub(super) fn check_folder(layout: &Layout, target: &Target<'_>, resume: bool) -> Result<()> {
    for path in layout.finals() {
        refuse_unless_ours(&path, &target.spec, "overwrite")?;
    }
    // The run verifies finished tables before it reuses them (`verify_finished`), with or
    // without --resume.
    let finished = layout.table("jobs").exists() && layout.manifest().exists();
    let resume = resume || finished;
    if !resume && layout.finals().iter().any(|p| p.exists()) {
        return Err(Error::input(
            "--out",
            "out",
            layout.dir.display(),
            "an empty or new output directory (it holds tables of an interrupted run of this \
             sweep; pass --resume to complete it)",
        ));
    }
    let parts = layout.parts();
    if parts.exists() && !unmarked_new_parts(layout) {
        let mark = std::fs::read_to_string(layout.parts_mark()).unwrap_or_default();
        let want = parts_mark_text(&target.spec, target.chunk);
        if mark.split_whitespace().next() != want.split_whitespace().next() {
            return Err(Error::output(
                &parts,
                "is not a parts folder of this sweep (its mark .vbisweep is missing or names \
                 another sweep); move it away or use a new --out",
            ));
        }
        if mark.trim() != want.trim() {
            return Err(Error::input(
                "--chunk",
                "chunk",
                target.chunk,
                format!(
                    "the chunk size of the interrupted run ({}) to resume it",
                    mark.trim().rsplit('=').next().unwrap_or("?")
                ),
            ));
        }
        if !resume {
            return Err(Error::input(
                "--out",
                "out",
                layout.dir.display(),
                "an empty or new output directory (it holds part files of an interrupted run \
                 of this sweep; pass --resume to complete it)",
            ));
        }
    }
    let existing = history_jobs(&layout.histories());
    if existing.is_empty() {
        return Ok(());
    }
    for job in target.output_jobs() {
        if !existing.contains(&job.index) {
            continue;
        }
        let files = history_files(layout, job.index);
        if !resume {
            if let Some(name) = files.first() {
                return Err(Error::output(
                    layout.histories().join(name),
                    "exists, and this run would write it; pass --resume to reuse the run that \
                     wrote it, or use a new --out",
                ));
            }
        }
    }
    Ok(())
}

/// Whether the parts folder holds nothing but, at most, a temporary file of its mark: what a
/// kill between the folder's creation and its mark leaves. It holds nothing to keep; the
/// temporary file is removed, and the run marks the folder as its own.
fn unmarked_new_parts(layout: &Layout) -> bool {
    let mark = layout.parts_mark();
    let mark_name = mark.file_name().map(|n| n.to_string_lossy().to_string());
    let Ok(entries) = std::fs::read_dir(layout.parts()) else {
        return false;
    };
    let entries: Vec<std::path::PathBuf> = entries.flatten().map(|e| e.path()).collect();
    let only_temps = entries.iter().all(|p| {
        let name = p.file_name().map(|n| n.to_string_lossy().to_string());
        matches!((name, &mark_name), (Some(n), Some(m)) if super::folder::is_temp_of(&n, m))
    });
    if only_temps {
        for p in &entries {
            let _ = std::fs::remove_file(p);
        }
    }
    only_temps
}

/// Check that the finished tables of `layout` are this sweep's, complete and unchanged since
/// the run that wrote them (sizes and checksums in the manifest).
pub(super) fn verify_finished(layout: &Layout, target: &Target<'_>) -> Result<usize> {
    let jobs_path = layout.table("jobs");
    let (t, _) = read_table(&jobs_path)?;
    let n = target.output_jobs().count();
    let ids_match = match t.column("job_id") {
        Some(ColumnData::Str(ids)) => {
            ids.len() == n
                && ids
                    .iter()
                    .zip(target.output_jobs())
                    .all(|(a, j)| *a == j.id)
        }
        _ => false,
    };
    if !ids_match {
        return Err(Error::output(
            &jobs_path,
            format!(
                "holds the finished tables of a different sweep ({} jobs; this one has {n}); use \
                 a new --out",
                t.num_rows()
            ),
        ));
    }
    let manifest_path = layout.manifest();
    let text = std::fs::read_to_string(&manifest_path).map_err(|e| Error::io(&manifest_path, e))?;
    let manifest: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::output(&manifest_path, format!("is not valid JSON: {e}")))?;
    let listed = manifest["files"].as_array().cloned().unwrap_or_default();
    for t in TABLES {
        let name = layout
            .table(t)
            .file_name()
            .map(|f| f.to_string_lossy().to_string());
        if !listed.iter().any(|e| e["name"].as_str() == name.as_deref()) {
            return Err(Error::output(
                &manifest_path,
                format!(
                    "does not list the checksum of {}, so the finished tables cannot be \
                     verified; move the folder's tables and manifest away and run again",
                    name.unwrap_or_default()
                ),
            ));
        }
    }
    for (key, dir) in [
        ("files", layout.dir.clone()),
        ("histories", layout.histories()),
    ] {
        if let Some(entries) = manifest[key].as_array() {
            if let Some((path, why)) = first_mismatch(&dir, entries) {
                return Err(Error::output(
                    &path,
                    format!(
                        "{why}: the finished output changed after its run; move the folder's \
                         tables and manifest away and run again"
                    ),
                ));
            }
        }
    }
    Ok(n)
}

/// Why the record of chunk `c` does not prove the chunk complete, if it does not.
fn chunk_problem(layout: &Layout, target: &Target<'_>, c: usize) -> Option<String> {
    let record_path = layout.chunk_record(c);
    let show = |p: &Path| p.display().to_string();
    let text = match std::fs::read_to_string(&record_path) {
        Ok(t) => t,
        Err(_) => return Some(format!("{} is missing or unreadable", show(&record_path))),
    };
    let Ok(rec) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Some(format!("{} is not valid JSON", show(&record_path)));
    };
    let jobs = target.chunk_jobs(c);
    let fields_match = rec["chunk"].as_u64() == Some(c as u64)
        && rec["spec_fnv1a64"].as_str() == Some(spec_hash(&target.spec).as_str())
        && rec["first_job"].as_u64() == jobs.first().map(|j| j.index as u64)
        && rec["jobs"].as_u64() == Some(jobs.len() as u64)
        && rec["job_ids_fnv1a64"].as_str() == Some(target.ids_hash(c).as_str())
        && rec["vbisweep_version"].as_str() == Some(env!("CARGO_PKG_VERSION"))
        && rec["schema_fnv1a64"].as_str() == Some(target.schema.as_str());
    if !fields_match {
        return Some(format!(
            "{} describes other jobs than chunk {c} of this sweep (or comes from another \
             build of vbisweep)",
            show(&record_path)
        ));
    }
    let entries = |k: &str| rec[k].as_array().cloned().unwrap_or_default();
    let files = entries("files");
    if files.len() != TABLES.len() {
        return Some(format!(
            "{} lists {} parts, not 4",
            show(&record_path),
            files.len()
        ));
    }
    for (dir, list) in [
        (layout.parts(), files),
        (layout.histories(), entries("histories")),
    ] {
        if let Some((path, why)) = first_mismatch(&dir, &list) {
            return Some(format!("{} {why}", show(&path)));
        }
    }
    None
}

/// The chunks of this output still to compute; a chunk whose record exists but does not
/// verify gets a warning naming the file. Returns the chunks and the jobs found complete.
pub(super) fn pending_chunks(
    layout: &Layout,
    target: &Target<'_>,
    warnings: &mut Vec<String>,
) -> Result<(Vec<usize>, usize)> {
    let mut todo = Vec::new();
    let mut done = 0;
    for c in target.chunks.clone() {
        let recorded = layout.chunk_record(c).exists();
        match chunk_problem(layout, target, c) {
            None => done += target.chunk_jobs(c).len(),
            Some(why) => {
                if recorded {
                    warnings.push(format!("recomputing chunk {c}: {why}"));
                }
                refuse_foreign_histories(layout, target, c)?;
                todo.push(c);
            }
        }
    }
    Ok((todo, done))
}

/// Before chunk `c` is computed again, its jobs' history files will be overwritten: refuse
/// those that are not this sweep's (a damaged one that its record listed is).
fn refuse_foreign_histories(layout: &Layout, target: &Target<'_>, c: usize) -> Result<()> {
    let listed: BTreeSet<String> = std::fs::read_to_string(layout.chunk_record(c))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|rec| rec["histories"].as_array().cloned())
        .unwrap_or_default()
        .iter()
        .filter_map(|e| e["name"].as_str().map(str::to_string))
        .collect();
    for job in target.chunk_jobs(c) {
        for name in history_files(layout, job.index) {
            if !listed.contains(&name) {
                refuse_unless_ours(&layout.histories().join(&name), &target.spec, "overwrite")?;
            }
        }
    }
    Ok(())
}

/// A test on a file name.
type NameFilter<'a> = &'a dyn Fn(&str) -> bool;

/// The name an atomic-write temporary stands for (`NAME.<pid>.<n>.tmp` → `NAME`).
fn temp_target(name: &str) -> Option<&str> {
    let stem = name.strip_suffix(TEMP_SUFFIX)?;
    let mut it = stem.rsplitn(3, '.');
    let (_n, _pid, target) = (it.next()?, it.next()?, it.next()?);
    is_temp_of(name, target).then_some(target)
}

/// Remove the temporaries a killed run of this output left: of its final tables and manifest,
/// of its parts, and of its jobs' histories. Nothing else.
pub(super) fn remove_leftover_temps(layout: &Layout, target: &Target<'_>) {
    let finals: Vec<String> = layout
        .finals()
        .iter()
        .filter_map(|p| p.file_name().map(|f| f.to_string_lossy().to_string()))
        .collect();
    let jobs: BTreeSet<usize> = history_jobs(&layout.histories());
    let (first, end) = (
        target.jobs.first().map_or(0, |j| j.index),
        target.jobs.last().map_or(0, |j| j.index + 1),
    );
    let ours_history = |t: &str| {
        history_job(t).is_some_and(|i| {
            jobs.contains(&i)
                && (first..end).contains(&i)
                && history_files_names(i).iter().any(|n| n == t)
        })
    };
    let dirs: [(&Path, NameFilter<'_>); 3] = [
        (&layout.dir, &|t: &str| finals.iter().any(|f| f == t)),
        (&layout.parts(), &|t: &str| is_part_file(t)),
        (&layout.histories(), &ours_history),
    ];
    for (dir, ours) in dirs {
        let Ok(rd) = std::fs::read_dir(dir) else {
            continue;
        };
        for e in rd.flatten() {
            let name = e.file_name().to_string_lossy().to_string();
            if temp_target(&name).is_some_and(ours) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// The names the histories of job `index` may have.
fn history_files_names(index: usize) -> Vec<String> {
    HistoryKind::ALL.map(|k| k.file_name(index)).to_vec()
}

/// Remove this output's parts (its part files, chunk records and mark) and then the folder if
/// nothing else is in it; returns a warning when something else is.
pub(super) fn remove_parts(layout: &Layout) -> Option<String> {
    let parts = layout.parts();
    let rd = std::fs::read_dir(&parts).ok()?;
    let mut others = Vec::new();
    for e in rd.flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        let temp_of_part = temp_target(&name).is_some_and(is_part_file);
        if is_part_file(&name) || temp_of_part {
            let _ = std::fs::remove_file(e.path());
        } else if e.path() != layout.parts_mark() {
            others.push(name);
        }
    }
    if !others.is_empty() {
        // The mark stays: the folder is still this output's parts folder.
        return Some(format!(
            "left {} in place: it holds files vbisweep did not write ({})",
            parts.display(),
            others.join(", ")
        ));
    }
    let _ = std::fs::remove_file(layout.parts_mark());
    let _ = std::fs::remove_dir(&parts);
    None
}

/// Whether a file at one of vbisweep's names was written by vbisweep (for any sweep).
pub(super) fn is_vbisweep_file(path: &Path) -> bool {
    owner(path, "") != Owner::Foreign
}
