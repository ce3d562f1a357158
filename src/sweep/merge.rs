//! Merging the shards of a sweep into the tables of an unsharded run.

use super::folder::{first_mismatch, owner, FolderLock, Layout, Owner, TABLES};
use super::runner::{failures, table_entries, DEFAULT_CHUNK};
use crate::error::{Error, Result};
use crate::output::{read_table, write_json_atomic, ColumnData, Table, TableWriter};
use std::path::{Path, PathBuf};

/// Merge shard outputs (`jobs.shard-K-of-N.parquet` etc. in `dirs`) into `out`, checking that
/// every shard is finished and unchanged (sizes and checksums in its manifest) and that every
/// job appears exactly once. The merged tables equal those of an unsharded run, and
/// `out/manifest.json` is written as by one. Tables of another sweep in `out` are replaced only
/// with `force`; files vbisweep did not write never are.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<Vec<PathBuf>> {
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
    // The same folder named twice (or by two spellings) is one set of shards.
    let mut seen = std::collections::BTreeSet::new();
    found.retain(|p| seen.insert(std::fs::canonicalize(p).unwrap_or_else(|_| p.clone())));
    if found.is_empty() {
        return Err(Error::Invalid(format!(
            "no shard tables (jobs.shard-K-of-N.parquet) found in {}",
            dirs.iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        )));
    }
    let shards: Vec<Layout> = found.iter().map(|jp| shard_layout(jp)).collect();
    // A shard still running holds its lock: refuse to merge a half-written sweep.
    let _shard_locks: Vec<FolderLock> = shards
        .iter()
        .map(FolderLock::acquire)
        .collect::<Result<_>>()?;
    let mut md_ref: Option<Vec<(String, String)>> = None;
    let mut parts: [Vec<Table>; 4] = [Vec::new(), Vec::new(), Vec::new(), Vec::new()];
    let mut merged_from = Vec::new();
    for layout in &shards {
        let (suffix, dir) = (&layout.suffix, &layout.dir);
        merged_from.push(verify_shard(layout)?);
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

    std::fs::create_dir_all(out).map_err(|e| Error::io(out, e))?;
    let target = Layout::new(out, None);
    let _lock = FolderLock::acquire(&target)?;
    let spec = get("vbisweep.spec").unwrap_or_default();
    check_merge_target(&target, &spec, force)?;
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
                    "{} job(s) missing from the shards in {} (first: {:?}): run the missing \
                     shards, or name every folder that holds shards",
                    missing.len(),
                    dirs.iter()
                        .map(|d| d.display().to_string())
                        .collect::<Vec<_>>()
                        .join(", "),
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
    write_merged_manifest(&target, &spec, total, chunk, &merged_from)?;
    written.push(target.manifest());
    Ok(written)
}

/// The layout of the shard whose jobs table is `jobs_path` (`DIR/jobs.shard-K-of-N.parquet`).
fn shard_layout(jobs_path: &Path) -> Layout {
    let name = jobs_path
        .file_name()
        .map(|f| f.to_string_lossy().to_string())
        .unwrap_or_default();
    Layout {
        dir: jobs_path.parent().unwrap_or(Path::new(".")).to_path_buf(),
        suffix: name
            .trim_start_matches("jobs")
            .trim_end_matches(".parquet")
            .to_string(),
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
    shards: &[serde_json::Value],
) -> Result<()> {
    let sum = |k: &str| shards.iter().filter_map(|m| m[k].as_u64()).sum::<u64>();
    let failures = failures(&target.table("jobs"))?;
    let manifest = serde_json::json!({
        "vbisweep_version": env!("CARGO_PKG_VERSION"),
        "spec": serde_json::from_str::<serde_json::Value>(spec).unwrap_or_default(),
        "jobs_total": total,
        "jobs_in_this_output": total,
        "shard": serde_json::Value::Null,
        "merged_shards": shards.iter().map(|m| m["shard"].clone()).collect::<Vec<_>>(),
        "computed_now": sum("computed_now"),
        "resumed": sum("resumed"),
        "failed": failures.len(),
        "failures": failures.iter().take(1000).collect::<Vec<_>>(),
        "chunk_jobs": chunk,
        "wall_time_s": shards.iter().filter_map(|m| m["wall_time_s"].as_f64()).sum::<f64>(),
        "tables": TABLES.iter().map(|t| format!("{t}.parquet")).collect::<Vec<_>>(),
        "files": table_entries(target)?,
        "histories": shards
            .iter()
            .flat_map(|m| m["histories"].as_array().cloned().unwrap_or_default())
            .collect::<Vec<_>>(),
    });
    write_json_atomic(&target.manifest(), &manifest)
}
