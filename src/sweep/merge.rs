//! Merging the shards of a sweep into the tables of an unsharded run.

use super::folder::{first_mismatch, owner, FolderLock, Layout, Owner, TABLES};
use super::runner::{failures, table_entries, DEFAULT_CHUNK};
use crate::error::{Error, Result};
use crate::output::{
    read_metadata, write_json_atomic, ColumnData, Table, TableReader, TableWriter,
};
use std::path::{Path, PathBuf};

/// Merge shard outputs (`jobs.shard-K-of-N.parquet` etc. in `dirs`) into `out`, checking that
/// every shard is finished and unchanged (sizes and checksums in its manifest) and that every
/// job appears exactly once. The merged tables equal those of an unsharded run, and
/// `out/manifest.json` is written as by one. Tables of another sweep in `out` are replaced only
/// with `force`; files vbisweep did not write never are.
///
/// The tables are streamed: shards are contiguous runs of jobs, so they are read in job order,
/// one record batch at a time, and written one row group per chunk of the unsharded run;
/// memory holds one chunk's rows, not the sweep.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<Vec<PathBuf>> {
    let shards = find_shards(dirs)?;
    // A shard still running holds its lock: refuse to merge a half-written sweep.
    let _shard_locks: Vec<FolderLock> = shards
        .iter()
        .map(FolderLock::acquire)
        .collect::<Result<_>>()?;
    let merged_from: Vec<(PathBuf, serde_json::Value)> = shards
        .iter()
        .map(|l| verify_shard(l).map(|m| (l.dir.clone(), m)))
        .collect::<Result<_>>()?;
    let md = common_metadata(&shards)?;
    let get = |k: &str| md.iter().find(|(a, _)| a == k).map(|(_, v)| v.clone());
    let total: usize = get("vbisweep.total_jobs")
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let chunk: usize = get("vbisweep.chunk_jobs")
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CHUNK)
        .max(1);
    let ordered = in_job_order(&shards, total, dirs)?;
    let md_out = unsharded_metadata(&md);

    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let target = Layout::new(out, None);
    let _lock = FolderLock::acquire(&target)?;
    let spec = get("vbisweep.spec").unwrap_or_default();
    check_merge_target(&target, &spec, force)?;
    super::folder::claim_folder(&target, &spec, None, force)?;
    let mut written = Vec::new();
    for name in TABLES {
        let path = target.table(name);
        stream_table(name, &ordered, chunk, &path, &md_out)?;
        written.push(path);
    }
    write_merged_manifest(&target, &spec, total, chunk, &merged_from)?;
    written.push(target.manifest());
    Ok(written)
}

/// The shards in `dirs` (each folder's `jobs.shard-K-of-N.parquet`), one per file even when a
/// folder is named twice.
fn find_shards(dirs: &[PathBuf]) -> Result<Vec<Layout>> {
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
    let mut seen = std::collections::BTreeSet::new();
    found.retain(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())));
    if found.is_empty() {
        return Err(Error::Invalid(format!(
            "no shard tables (jobs.shard-K-of-N.parquet) found in {}",
            folder_list(dirs)
        )));
    }
    Ok(found.iter().map(|jp| shard_layout(jp)).collect())
}

fn folder_list(dirs: &[PathBuf]) -> String {
    dirs.iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}

/// The footer metadata every table of every shard shares (all but `vbisweep.shard`); a table
/// of another sweep is refused naming it.
fn common_metadata(shards: &[Layout]) -> Result<Vec<(String, String)>> {
    let mut reference: Option<Vec<(String, String)>> = None;
    for layout in shards {
        for t in TABLES {
            let p = layout.table(t);
            let md: Vec<(String, String)> = read_metadata(&p)?
                .into_iter()
                .filter(|(k, _)| k != "vbisweep.shard")
                .collect();
            match &reference {
                None => reference = Some(md),
                Some(r) if *r != md => {
                    return Err(Error::output(
                        &p,
                        "belongs to a different sweep than the other shards",
                    ))
                }
                _ => {}
            }
        }
    }
    Ok(reference.unwrap_or_default())
}

/// The metadata of an unsharded run's tables, in its order.
fn unsharded_metadata(md: &[(String, String)]) -> Vec<(String, String)> {
    let mut out = md.to_vec();
    out.push(("vbisweep.shard".to_string(), "all".to_string()));
    let order = [
        "vbisweep.version",
        "vbisweep.spec",
        "vbisweep.total_jobs",
        "vbisweep.chunk_jobs",
        "vbisweep.shard",
    ];
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out.sort_by_key(|(k, _)| order.iter().position(|o| o == k).unwrap_or(usize::MAX));
    out
}

/// The first job and the number of jobs of a shard, from its jobs table (which must list
/// consecutive jobs).
fn job_span(layout: &Layout) -> Result<(u64, u64)> {
    let path = layout.table("jobs");
    let mut r = TableReader::open(&path)?;
    let (mut first, mut next) = (None, 0u64);
    while let Some(t) = r.next_batch()? {
        let Some(ColumnData::U64(idx)) = t.column("job_index") else {
            return Err(Error::output(&path, "has no job_index column"));
        };
        for &j in idx {
            if first.is_some() && j != next {
                return Err(Error::output(
                    &path,
                    format!(
                        "lists job {j} after job {}: a shard's jobs are consecutive",
                        next - 1
                    ),
                ));
            }
            first.get_or_insert(j);
            next = j + 1;
        }
    }
    Ok(first.map_or((0, 0), |f| (f, next - f)))
}

/// The shards sorted by their first job, checked to tile the plan: no job twice, none missing.
fn in_job_order(shards: &[Layout], total: usize, dirs: &[PathBuf]) -> Result<Vec<Layout>> {
    let mut spans: Vec<(u64, u64, &Layout)> = Vec::new();
    for l in shards {
        let (first, count) = job_span(l)?;
        if count > 0 {
            spans.push((first, count, l));
        }
    }
    spans.sort_by_key(|(first, ..)| *first);
    let mut missing: Vec<u64> = Vec::new();
    let mut next = 0u64;
    for (first, count, _) in &spans {
        if *first < next {
            return Err(Error::Invalid(format!(
                "job {first} appears in more than one shard"
            )));
        }
        missing.extend(next..*first);
        next = first + count;
    }
    if next > total as u64 {
        return Err(Error::Invalid(format!(
            "job index {} is beyond the plan of {total} jobs",
            next - 1
        )));
    }
    missing.extend(next..total as u64);
    if !missing.is_empty() {
        return Err(Error::Invalid(format!(
            "{} job(s) missing from the shards in {} (first: {:?}): run the missing shards, or \
             name every folder that holds shards",
            missing.len(),
            folder_list(dirs),
            &missing[..missing.len().min(10)]
        )));
    }
    Ok(spans.into_iter().map(|(.., l)| l.clone()).collect())
}

/// Write table `name` of the shards (in job order) to `path`, one row group per chunk of
/// `chunk` jobs of the plan, as an unsharded run writes it.
fn stream_table(
    name: &str,
    ordered: &[Layout],
    chunk: usize,
    path: &Path,
    md: &[(String, String)],
) -> Result<()> {
    let mut w = TableWriter::create(path, md)?;
    let mut open: Option<(u64, Vec<Table>)> = None;
    let mut template: Option<Table> = None;
    for layout in ordered {
        let part = layout.table(name);
        let mut r = TableReader::open(&part)?;
        template.get_or_insert_with(|| r.empty());
        while let Some(t) = r.next_batch()? {
            let Some(ColumnData::U64(idx)) = t.column("job_index") else {
                return Err(Error::output(&part, "has no job_index column"));
            };
            let idx = idx.clone();
            let mut start = 0;
            while start < idx.len() {
                let c = idx[start] / chunk as u64;
                let mut end = start;
                while end < idx.len() && idx[end] / chunk as u64 == c {
                    end += 1;
                }
                if open.as_ref().is_some_and(|(oc, _)| *oc != c) {
                    if let Some((_, rows)) = open.take() {
                        w.write(&Table::concat(&rows)?)?;
                    }
                }
                let rows: Vec<usize> = (start..end).collect();
                open.get_or_insert_with(|| (c, Vec::new()))
                    .1
                    .push(t.take_rows(&rows));
                start = end;
            }
        }
    }
    match open {
        Some((_, rows)) => w.write(&Table::concat(&rows)?)?,
        // No rows at all (a moving-force vehicles table): the schema alone.
        None => w.write(&template.unwrap_or_default())?,
    }
    w.finish()
}

/// The layout of the shard whose jobs table is `jobs_path` (`DIR/jobs.shard-K-of-N.parquet`).
fn shard_layout(jobs_path: &Path) -> Layout {
    let name = jobs_path
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    let suffix = name
        .trim_start_matches("jobs")
        .trim_end_matches(".parquet")
        .to_string();
    // `.shard-K-of-N`: N is the last number.
    let shards = suffix
        .rsplit("-of-")
        .next()
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    Layout {
        dir: jobs_path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        suffix,
        shards,
    }
}

/// A shard is merged only when its manifest exists (it finished) and lists every table with
/// the size and checksum it has now. Returns the manifest.
fn verify_shard(layout: &Layout) -> Result<serde_json::Value> {
    let path = layout.manifest();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Error::output(
            &path,
            format!(
                "cannot be read ({e}): the shard has not finished, so it cannot be verified; \
                 run it to the end (vbisweep run ... --resume) before merging"
            ),
        )
    })?;
    let manifest: serde_json::Value = serde_json::from_str(&text)
        .map_err(|e| Error::output(&path, format!("is not valid JSON: {e}")))?;
    let entries = manifest["files"].as_array().cloned().unwrap_or_default();
    let names: Vec<String> = TABLES
        .iter()
        .filter_map(|t| {
            layout
                .table(t)
                .file_name()
                .map(|f| f.to_string_lossy().to_string())
        })
        .collect();
    let listed = names.iter().all(|n| {
        entries
            .iter()
            .any(|e| e["name"].as_str() == Some(n.as_str()))
    });
    if !listed {
        return Err(Error::output(
            &path,
            "does not list the checksums of the shard's four tables, so they cannot be verified",
        ));
    }
    if let Some((file, why)) = first_mismatch(&layout.dir, &entries) {
        return Err(Error::output(
            file,
            format!(
                "{why}: this shard's output changed after its run; remove its tables and \
                 manifest and run the shard again"
            ),
        ));
    }
    Ok(manifest)
}

/// `out` may receive the merged tables: files under their names must be vbisweep's, and of this
/// sweep unless `force`.
fn check_merge_target(target: &Layout, spec: &str, force: bool) -> Result<()> {
    for path in target.finals() {
        if !path.exists() {
            continue;
        }
        match owner(&path, spec) {
            Owner::ThisSweep => {}
            Owner::OtherSweep if force => {}
            Owner::OtherSweep => {
                return Err(Error::output(
                    &path,
                    "holds the output of another sweep; pass --force to replace it, or merge \
                     into another --out",
                ))
            }
            Owner::Foreign => {
                return Err(Error::output(
                    &path,
                    "was not written by vbisweep, and merging would overwrite it; move it away \
                     or merge into another --out",
                ))
            }
        }
    }
    Ok(())
}

/// The manifest of a merged output, as an unsharded run writes it (with the shards' counts).
fn write_merged_manifest(
    target: &Layout,
    spec: &str,
    total: usize,
    chunk: usize,
    shards: &[(PathBuf, serde_json::Value)],
) -> Result<()> {
    let sum = |k: &str| {
        shards
            .iter()
            .filter_map(|(_, m)| m[k].as_u64())
            .sum::<u64>()
    };
    let (failed, failures) = failures(&target.table("jobs"))?;
    // The shards' histories are in their own folders; only those in `out` belong to it.
    let here = std::fs::canonicalize(&target.dir).ok();
    let histories: Vec<serde_json::Value> = shards
        .iter()
        .filter(|(dir, _)| std::fs::canonicalize(dir).ok() == here)
        .flat_map(|(_, m)| m["histories"].as_array().cloned().unwrap_or_default())
        .collect();
    let manifest = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(spec).unwrap_or_default(),
        "jobs_total": total,
        "jobs_in_this_output": total,
        "shard": serde_json::Value::Null,
        "merged_shards": shards.iter().map(|(_, m)| m["shard"].clone()).collect::<Vec<_>>(),
        "computed_now": sum("computed_now"),
        "resumed": sum("resumed"),
        "failed": failed,
        "failures": failures,
        "chunk_jobs": chunk,
        "wall_time_s": shards.iter().filter_map(|(_, m)| m["wall_time_s"].as_f64()).sum::<f64>(),
        "tables": TABLES.iter().map(|t| format!("{t}.parquet")).collect::<Vec<_>>(),
        "files": table_entries(target)?,
        "histories": histories,
    });
    write_json_atomic(&target.manifest(), &manifest)
}
