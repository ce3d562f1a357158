//! System tests of the sweep engine (src/sweep): determinism over thread counts, kill and
//! resume, shards and merge, stable job ids and job order, failed jobs as rows, `plan`, S^B
//! speeds and `--axis`. Sweeps are the Sec. 4.1 bridge of the seed made small
//! (tests/fixtures/sec41_*.toml: 8 elements, 2-3 cars, dt = 2 ms or 0.5 ms).

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{f64s, i64s, strs, u64s};

use common::Quiet;
use common::{bin, fixture, run_bin, text};
use std::fs;
use std::path::Path;
use std::process::{Output, Stdio};
use std::time::{Duration, Instant};
use vbisweep::output::{read_table, ColumnData, Table};
use vbisweep::scenario::Doc;
use vbisweep::sweep::{
    clear_sweep_outputs, holds_other_sweep, run, Plan, RunOptions, RunSummary, SweepSpec,
};

fn fixture_text(name: &str) -> String {
    fs::read_to_string(fixture(name)).unwrap()
}

fn plan_of_text(name: &str, text: &str, cli_axes: &[&str]) -> Plan {
    let doc = Doc::parse(name, text).unwrap();
    let axes: Vec<String> = cli_axes.iter().map(|s| s.to_string()).collect();
    Plan::build(SweepSpec::from_doc(&doc, &axes).unwrap(), false).unwrap()
}

fn plan_of(name: &str) -> Plan {
    plan_of_text(name, &fixture_text(name), &[])
}

fn run_lib(plan: &Plan, out: &Path, threads: usize, chunk: usize) -> RunSummary {
    let opts = RunOptions {
        out: out.to_path_buf(),
        threads,
        resume: false,
        shard: None,
        chunk,
    };
    run(plan, &opts, &Quiet).unwrap()
}

fn expect_code(o: &Output, code: i32) {
    assert_eq!(
        o.status.code(),
        Some(code),
        "exit status {:?}\nstdout:\n{}\nstderr:\n{}",
        o.status,
        text(&o.stdout),
        text(&o.stderr)
    );
}

fn table(path: &Path) -> Table {
    read_table(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .0
}

/// Two tables equal value for value, floats compared by their bits (NaN included).
fn assert_tables_bitwise(a: &Table, b: &Table, what: &str) {
    assert_eq!(a.column_names(), b.column_names(), "{what}: columns");
    assert_eq!(a.num_rows(), b.num_rows(), "{what}: rows");
    for (ca, cb) in a.columns.iter().zip(&b.columns) {
        match (&ca.data, &cb.data) {
            (ColumnData::F64(x), ColumnData::F64(y)) => {
                for (i, (p, q)) in x.iter().zip(y).enumerate() {
                    assert_eq!(
                        p.to_bits(),
                        q.to_bits(),
                        "{what}: column {} row {i}: {p:e} vs {q:e}",
                        ca.name
                    );
                }
            }
            (x, y) => assert_eq!(x, y, "{what}: column {}", ca.name),
        }
    }
}

/// jobs.parquet and bridge.parquet of two output directories: equal as tables (bitwise) and
/// byte for byte.
fn assert_same_outputs(a: &Path, b: &Path) {
    for name in ["jobs.parquet", "bridge.parquet", "vehicles.parquet"] {
        let (pa, pb) = (a.join(name), b.join(name));
        let (ta, ma) = read_table(&pa).unwrap();
        let (tb, mb) = read_table(&pb).unwrap();
        assert_eq!(ma, mb, "{name}: footer metadata");
        assert_tables_bitwise(&ta, &tb, name);
        let (ba, bb) = (fs::read(&pa).unwrap(), fs::read(&pb).unwrap());
        assert!(
            ba == bb,
            "{name}: {} ({} bytes) and {} ({} bytes) differ",
            pa.display(),
            ba.len(),
            pb.display(),
            bb.len()
        );
    }
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .map(|rd| {
            rd.flatten()
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

// ------------------------------------------------------------------------------------------

/// One sweep (22 jobs, 5 chunks) on 1, 2 and 7 threads: jobs.parquet and bridge.parquet are
/// byte-identical; a different chunk size changes only row groups and `vbisweep.chunk_jobs`.
#[test]
fn tables_are_identical_for_1_2_and_7_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of("sec41_small.toml");
    assert_eq!(plan.jobs.len(), 22);
    let mut dirs = Vec::new();
    for threads in [1, 2, 7] {
        let out = tmp.path().join(format!("t{threads}"));
        let s = run_lib(&plan, &out, threads, 5);
        assert_eq!((s.jobs, s.computed, s.resumed, s.failed), (22, 22, 0, 0));
        dirs.push(out);
    }
    let jobs = table(&dirs[0].join("jobs.parquet"));
    assert_eq!(jobs.num_rows(), 22);
    assert!(strs(&jobs, "status").iter().all(|s| s == "ok"));
    // The ids in the table are the plan's, in plan order.
    let ids: Vec<String> = plan.jobs.iter().map(|j| j.id.clone()).collect();
    assert_eq!(strs(&jobs, "job_id"), ids);
    assert_eq!(u64s(&jobs, "job_index"), (0..22).collect::<Vec<u64>>());
    let bridge = table(&dirs[0].join("bridge.parquet"));
    assert_eq!(bridge.num_rows(), 22, "one midspan point per job");
    assert!(f64s(&bridge, "peak_vertical_disp_m")
        .iter()
        .all(|&w| w.is_finite() && w > 0.0));
    for d in &dirs[1..] {
        assert_same_outputs(&dirs[0], d);
    }
    // Timings carry the wall times (they differ between runs, on purpose kept out of jobs).
    let timings = table(&dirs[0].join("timings.parquet"));
    assert_eq!(timings.num_rows(), 22);
    assert!(f64s(&timings, "wall_time_s").iter().all(|&t| t > 0.0));

    // Chunk size: same values, different row groups and chunk metadata.
    let other = tmp.path().join("chunk256");
    run_lib(&plan, &other, 2, 256);
    for name in ["jobs.parquet", "bridge.parquet", "vehicles.parquet"] {
        let (ta, ma) = read_table(&dirs[0].join(name)).unwrap();
        let (tb, mb) = read_table(&other.join(name)).unwrap();
        assert_tables_bitwise(&ta, &tb, name);
        let diff: Vec<&str> = ma
            .iter()
            .zip(&mb)
            .filter(|(a, b)| a != b)
            .map(|(a, _)| a.0.as_str())
            .collect();
        assert_eq!(diff, ["vbisweep.chunk_jobs"], "{name}");
    }
}

/// The coupled multibody jobs (rigid contact, dense coupled steps) are bit-identical on 1 and 2
/// threads as well: the same fixture with `multibody-3d` cars, 2 radii x 3 speeds.
#[test]
fn multibody_tables_are_identical_for_1_and_2_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let text = fixture_text("sec41_small.toml")
        .replace("model = \"moving-force\"", "model = \"multibody-3d\"")
        .replace("step = 20.0", "step = 100.0");
    let plan = plan_of_text("sec41_small_multibody.toml", &text, &[]);
    assert_eq!(plan.jobs.len(), 6);
    let mut dirs = Vec::new();
    for threads in [1, 2] {
        let out = tmp.path().join(format!("t{threads}"));
        let s = run_lib(&plan, &out, threads, 2);
        assert_eq!((s.jobs, s.computed, s.resumed, s.failed), (6, 6, 0, 0));
        dirs.push(out);
    }
    let vehicles = table(&dirs[0].join("vehicles.parquet"));
    assert_eq!(vehicles.num_rows(), 12, "one row per job and car");
    assert!(f64s(&vehicles, "peak_car_accel_vertical_m_s2")
        .iter()
        .all(|&a| a.is_finite() && a > 0.0));
    assert_same_outputs(&dirs[0], &dirs[1]);
}

/// A plan that gains a constant axis keeps its job ids, but its tables gain a column: resuming
/// the old outputs with it is refused (the stored sweep specification differs; part files of an
/// interrupted run are checked the same way), and `holds_other_sweep` says so.
#[test]
fn resume_refuses_outputs_of_a_different_specification() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of("sec41_small.toml");
    let out = tmp.path().join("out");
    run_lib(&plan, &out, 2, 5);
    let more = plan_of_text(
        "sec41_small.toml",
        &fixture_text("sec41_small.toml"),
        &["bridge.damping_ratio=0.02"],
    );
    let ids = |p: &Plan| p.jobs.iter().map(|j| j.id.clone()).collect::<Vec<_>>();
    assert_eq!(ids(&more), ids(&plan), "same jobs, one more column");
    assert!(!holds_other_sweep(&plan, &out));
    assert!(holds_other_sweep(&more, &out));
    let opts = RunOptions {
        out: out.clone(),
        threads: 1,
        resume: true,
        shard: None,
        chunk: 5,
    };
    let err = run(&more, &opts, &Quiet).unwrap_err().to_string();
    assert!(err.contains("holds the outputs of another sweep"), "{err}");
    // The same sweep resumes as a no-op.
    let s = run(&plan, &opts, &Quiet).unwrap();
    assert_eq!((s.computed, s.resumed), (0, 22));
    // Clearing removes the sweep's own outputs only; then the other sweep runs there.
    fs::write(out.join("notes.txt"), "kept").unwrap();
    clear_sweep_outputs(&out).unwrap();
    let left: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .collect();
    assert_eq!(left, ["notes.txt"]);
    let s = run(&more, &opts, &Quiet).unwrap();
    assert_eq!((s.computed, s.resumed), (22, 0));
    assert!(!holds_other_sweep(&more, &out));
}

/// A kill between the creation of the parts folder and its mark leaves an empty folder (or
/// one with the mark's temporary file): the next run takes it over instead of refusing it.
#[test]
fn an_unmarked_empty_parts_folder_is_taken_over() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of("sec41_small.toml");
    let reference = tmp.path().join("reference");
    run_lib(&plan, &reference, 1, 4);
    for leftover in [None, Some(".vbisweep.4242.0.tmp")] {
        let out = tmp.path().join(format!("killed-{}", leftover.is_some()));
        fs::create_dir_all(out.join("parts")).unwrap();
        if let Some(name) = leftover {
            fs::write(out.join("parts").join(name), "half a mark").unwrap();
        }
        run_lib(&plan, &out, 1, 4);
        for t in ["jobs", "bridge", "vehicles"] {
            let name = format!("{t}.parquet");
            assert_eq!(
                fs::read(out.join(&name)).unwrap(),
                fs::read(reference.join(&name)).unwrap()
            );
        }
        assert!(!out.join("parts").exists());
    }
    // A parts folder with anything else in it is still refused.
    let out = tmp.path().join("foreign");
    fs::create_dir_all(out.join("parts")).unwrap();
    fs::write(out.join("parts/notes.txt"), "mine").unwrap();
    let opts = RunOptions {
        out: out.clone(),
        threads: 1,
        resume: true,
        shard: None,
        chunk: 4,
    };
    assert!(run(&plan, &opts, &Quiet).is_err());
    assert_eq!(
        fs::read_to_string(out.join("parts/notes.txt")).unwrap(),
        "mine"
    );
}

/// `vbisweep run` killed with SIGKILL mid-sweep leaves only complete Parquet files (or *.tmp
/// leftovers); `--resume` completes it to tables byte-identical to an uninterrupted run's.
#[test]
fn killed_run_resumes_to_identical_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = fixture("sec41_kill.toml");
    let chunk = "4";
    let n_jobs = 603usize;
    let n_chunks = n_jobs.div_ceil(4);

    let reference = tmp.path().join("reference");
    let t0 = Instant::now();
    let o = run_bin(&[
        &"run", &sweep, &"--out", &reference, &"--chunk", &chunk, &"--quiet",
    ]);
    expect_code(&o, 0);
    let ref_wall = t0.elapsed().as_secs_f64();
    eprintln!("uninterrupted run of {n_jobs} jobs in {n_chunks} chunks: {ref_wall:.2} s");

    let out = tmp.path().join("killed");
    let parts = out.join("parts");
    let jobs_parts = |dir: &Path| {
        names_in(dir)
            .into_iter()
            .filter(|n| n.starts_with("chunk-") && n.ends_with(".json"))
            .count()
    };
    let t0 = Instant::now();
    let mut child = bin()
        .arg("run")
        .arg(&sweep)
        .arg("--out")
        .arg(&out)
        .args(["--chunk", chunk, "--quiet"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill once a quarter of the chunks are on disk (at least one): mid-sweep, with parts to
    // resume from and most of the work still to do.
    let kill_after = (n_chunks / 4).max(1);
    loop {
        if jobs_parts(&parts) >= kill_after {
            break;
        }
        if let Some(status) = child.try_wait().unwrap() {
            panic!(
                "the run ended ({status}) after {:.2} s before any part file appeared: the \
                 sweep is too small to interrupt",
                t0.elapsed().as_secs_f64()
            );
        }
        assert!(
            t0.elapsed() < Duration::from_secs(300),
            "no part file after 300 s"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    child.kill().unwrap(); // SIGKILL on unix
    let status = child.wait().unwrap();
    let killed_at = t0.elapsed().as_secs_f64();
    assert!(!status.success(), "{status}");
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        assert_eq!(status.signal(), Some(9), "{status}");
    }

    // The interrupted state: no final tables, only complete parts (or temp files).
    assert!(
        !out.join("jobs.parquet").exists(),
        "the run finished before it was killed ({killed_at:.2} s)"
    );
    let mut complete = 0;
    let mut done_rows = 0;
    let mut leftovers = 0;
    for dir in [&out, &parts] {
        for name in names_in(dir) {
            let p = dir.join(&name);
            if p.is_dir() {
                assert_eq!(name, "parts", "unexpected directory {}", p.display());
                continue;
            }
            // The folder's lock, the parts folder's mark, and the chunk records (the marker
            // that a chunk's parts are complete, written after them).
            if name == ".vbisweep.lock" || name == ".vbisweep" || name == ".vbisweep.json" {
                continue;
            }
            if let Some(c) = name
                .strip_prefix("chunk-")
                .and_then(|r| r.strip_suffix(".json"))
            {
                for t in ["jobs", "bridge", "vehicles", "timings"] {
                    let q = parts.join(format!("{t}-{c}.parquet"));
                    read_table(&q).unwrap_or_else(|e| panic!("{}: {e}", q.display()));
                }
                let (t, _) = read_table(&parts.join(format!("jobs-{c}.parquet"))).unwrap();
                let c: usize = c.parse().unwrap();
                assert_eq!(
                    t.num_rows(),
                    4.min(n_jobs - 4 * c),
                    "{name}: rows of chunk {c}"
                );
                complete += 1;
                done_rows += t.num_rows();
                continue;
            }
            if name.ends_with(".parquet") {
                let (t, md) = read_table(&p).unwrap_or_else(|e| {
                    panic!("{} is not readable after SIGKILL: {e}", p.display())
                });
                assert!(
                    md.contains(&("vbisweep.total_jobs".to_string(), n_jobs.to_string())),
                    "{name}: {md:?}"
                );
                let _ = t;
            } else {
                assert!(
                    name.ends_with(".tmp"),
                    "{}: neither a Parquet file nor a *.tmp leftover",
                    p.display()
                );
                leftovers += 1;
            }
        }
    }
    eprintln!(
        "killed after {killed_at:.2} s with {complete} of {n_chunks} chunks complete, \
         {leftovers} temp file(s)"
    );
    assert!(
        complete >= kill_after && complete < n_chunks,
        "{complete} chunks"
    );

    // Leftovers of a kill while the final tables were being written; resume removes them.
    let planted = [
        out.join("bridge.parquet.4242.0.tmp"),
        parts.join("jobs-000099.parquet.4242.1.tmp"),
    ];
    for p in &planted {
        fs::write(p, b"half a file").unwrap();
    }

    // Without --resume the directory is refused.
    let o = run_bin(&[
        &"run", &sweep, &"--out", &out, &"--chunk", &chunk, &"--quiet",
    ]);
    expect_code(&o, 2);
    assert!(text(&o.stderr).contains("--resume"), "{}", text(&o.stderr));

    let o = run_bin(&[
        &"run",
        &sweep,
        &"--out",
        &out,
        &"--chunk",
        &chunk,
        &"--quiet",
        &"--resume",
    ]);
    expect_code(&o, 0);
    let stdout = text(&o.stdout);
    let expected = format!(
        "{n_jobs} jobs ({} computed, {done_rows} resumed), 0 failed",
        n_jobs - done_rows
    );
    assert!(stdout.contains(&expected), "{stdout:?} lacks {expected:?}");
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["resumed"], done_rows);
    assert_eq!(manifest["computed_now"], n_jobs - done_rows);
    assert_eq!(manifest["failed"], 0);

    assert_same_outputs(&reference, &out);
    assert!(!parts.exists(), "parts/ is removed at the end");
    let left: Vec<String> = names_in(&out)
        .into_iter()
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(left.is_empty(), "temp files left after resume: {left:?}");
    assert_eq!(
        names_in(&out),
        [
            ".vbisweep.json",
            "bridge.parquet",
            "jobs.parquet",
            "manifest.json",
            "timings.parquet",
            "vehicles.parquet"
        ]
    );
}

/// Shards 1/3, 2/3, 3/3 merged equal the unsharded run byte for byte, from three directories
/// or from one; a missing shard and a duplicated shard make `merge` fail.
#[test]
fn merged_shards_equal_the_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let d = |n: &str| tmp.path().join(n);
    let sweep = fixture("sec41_small.toml");
    // 22 jobs in chunks of 4: 6 chunks; shard k of 3 holds chunks 2(k-1)..2k.
    let o = run_bin(&[
        &"run",
        &sweep,
        &"--out",
        &d("ref"),
        &"--chunk",
        &"4",
        &"--quiet",
    ]);
    expect_code(&o, 0);
    let mut rows = Vec::new();
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let o = run_bin(&[
            &"run",
            &sweep,
            &"--out",
            &d(&format!("s{k}")),
            &"--chunk",
            &"4",
            &"--quiet",
            &"--shard",
            &shard,
        ]);
        expect_code(&o, 0);
        let t = table(&d(&format!("s{k}")).join(format!("jobs.shard-{k}-of-3.parquet")));
        rows.push(u64s(&t, "job_index"));
        // Shards into one directory too (in another order).
        let j = [2, 3, 1][k - 1];
        let o = run_bin(&[
            &"run",
            &sweep,
            &"--out",
            &d("one"),
            &"--chunk",
            &"4",
            &"--quiet",
            &"--shard",
            &format!("{j}/3"),
        ]);
        expect_code(&o, 0);
    }
    // Shards are contiguous runs of jobs that together cover the plan once.
    let all: Vec<u64> = rows.concat();
    assert_eq!(all, (0..22).collect::<Vec<u64>>(), "{rows:?}");
    assert!(rows.iter().all(|r| !r.is_empty()), "{rows:?}");

    let o = run_bin(&[&"merge", &d("s1"), &d("s2"), &d("s3"), &"--out", &d("m")]);
    expect_code(&o, 0);
    assert_same_outputs(&d("ref"), &d("m"));
    let o = run_bin(&[&"merge", &d("one")]);
    expect_code(&o, 0);
    assert_same_outputs(&d("ref"), &d("one"));

    // A missing shard: the error counts and names the missing jobs; nothing is written.
    let o = run_bin(&[&"merge", &d("s1"), &d("s3"), &"--out", &d("missing")]);
    expect_code(&o, 2);
    let err = text(&o.stderr);
    let gap: Vec<String> = rows[1].iter().map(|j| j.to_string()).collect();
    assert!(
        err.contains(&format!("{} job(s) missing", rows[1].len()))
            && err.contains(&format!("[{}]", gap.join(", "))),
        "{err}"
    );
    assert!(!d("missing").join("jobs.parquet").exists());

    // A duplicated shard (a copy of shard 1 in another directory).
    fs::create_dir_all(d("s1copy")).unwrap();
    for t in ["jobs", "bridge", "vehicles", "timings"] {
        let f = format!("{t}.shard-1-of-3.parquet");
        fs::copy(d("s1").join(&f), d("s1copy").join(&f)).unwrap();
    }
    let f = "manifest.shard-1-of-3.json";
    fs::copy(d("s1").join(f), d("s1copy").join(f)).unwrap();
    let o = run_bin(&[
        &"merge",
        &d("s1"),
        &d("s2"),
        &d("s3"),
        &d("s1copy"),
        &"--out",
        &d("dup"),
    ]);
    expect_code(&o, 2);
    let err = text(&o.stderr);
    assert!(
        err.contains("job 0 appears in more than one shard"),
        "{err}"
    );
    assert!(!d("dup").join("jobs.parquet").exists());

    // The Slurm array variables select the shard when --shard is absent (0-based ids).
    let o = bin()
        .arg("run")
        .arg(&sweep)
        .arg("--out")
        .arg(d("slurm"))
        .args(["--chunk", "4", "--quiet"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "3")
        .output()
        .unwrap();
    expect_code(&o, 0);
    let name = "jobs.shard-2-of-3.parquet";
    assert_eq!(
        fs::read(d("slurm").join(name)).unwrap(),
        fs::read(d("s2").join(name)).unwrap()
    );
}

/// More shards than jobs: one job per shard, the last shards empty (they write empty
/// tables), and the merge still equals the unsharded run.
#[test]
fn empty_shards_merge_to_the_unsharded_run() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of("sec41_small.toml");
    let reference = tmp.path().join("ref");
    run_lib(&plan, &reference, 2, 256);
    let mut dirs = Vec::new();
    for k in 1..=25 {
        let out = tmp.path().join(format!("s{k}"));
        let opts = RunOptions {
            out: out.clone(),
            threads: 2,
            resume: false,
            shard: Some((k, 25)),
            chunk: 256,
        };
        let s = run(&plan, &opts, &Quiet).unwrap();
        assert_eq!(s.jobs, usize::from(k <= 22), "shard {k}");
        dirs.push(out);
    }
    let merged = tmp.path().join("merged");
    vbisweep::sweep::merge(&dirs, &merged, false).unwrap();
    assert_same_outputs(&reference, &merged);
}

/// Job ids are the hash of the resolved scenario: an added axis with the base value leaves
/// them unchanged, and a one-job plan of the same scenario has the same id. Jobs follow the
/// axes in declared order, the first outermost.
#[test]
fn job_ids_are_stable_and_jobs_follow_the_axes() {
    let grid = plan_of("sec41_small.toml");
    let radii = [1000.0, 3000.0];
    let speeds: Vec<f64> = (0..11).map(|i| 200.0 + 20.0 * i as f64).collect();
    assert_eq!(grid.keys, ["bridge.radius_m", "train.speed_kmh"]);
    assert_eq!(grid.jobs.len(), 22);
    assert_eq!(grid.groups.len(), 2, "one prepared bridge per radius");
    for (i, j) in grid.jobs.iter().enumerate() {
        assert_eq!(j.index, i);
        let want = [
            toml::Value::Float(radii[i / 11]),
            toml::Value::Float(speeds[i % 11]),
        ];
        assert_eq!(j.values, want, "job {i}");
        assert_eq!(j.group, Some(i / 11), "job {i}");
        assert!(j.error.is_none());
        assert_eq!(j.id.len(), 16);
        assert!(j.id.chars().all(|c| c.is_ascii_hexdigit()));
    }
    let ids: Vec<&str> = grid.jobs.iter().map(|j| j.id.as_str()).collect();
    let mut distinct = ids.clone();
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 22, "ids are distinct");

    // An axis with the base value in the middle, and more on the command line (an integer for
    // a float key; the same float as the base).
    let base = fixture_text("sec41_small.toml");
    let with_cars = base.replace(
        "[[sweep.axis]]\nkey = \"train.speed_kmh\"",
        "[[sweep.axis]]\nkey = \"train.cars\"\nvalues = [2]\n\n[[sweep.axis]]\nkey = \"train.speed_kmh\"",
    );
    assert_ne!(with_cars, base);
    let more = plan_of_text(
        "with_cars.toml",
        &with_cars,
        &["bridge.span_length_m=32", "solver.dt_s=0.002"],
    );
    assert_eq!(
        more.keys,
        [
            "bridge.radius_m",
            "train.cars",
            "train.speed_kmh",
            "bridge.span_length_m",
            "solver.dt_s"
        ]
    );
    let more_ids: Vec<&str> = more.jobs.iter().map(|j| j.id.as_str()).collect();
    assert_eq!(more_ids, ids);

    // The same scenario as a one-job plan (no axes).
    let mut doc = Doc::parse("single.toml", &fixture_text("sec41_base.toml")).unwrap();
    doc.set_value("bridge.radius_m", toml::Value::Float(3000.0))
        .unwrap();
    doc.set_value("train.speed_kmh", toml::Value::Float(260.0))
        .unwrap();
    let single = Plan::build(SweepSpec::from_doc(&doc, &[]).unwrap(), false).unwrap();
    assert_eq!(single.jobs.len(), 1);
    assert_eq!(single.jobs[0].id, grid.jobs[11 + 3].id);

    // Axes swapped: the same ids, transposed.
    let swapped_text = {
        let (head, axes) = base.split_once("[[sweep.axis]]").unwrap();
        let mut blocks: Vec<&str> = axes.split("[[sweep.axis]]").collect();
        blocks.reverse();
        let mut t = head.to_string();
        for b in blocks {
            t.push_str("[[sweep.axis]]");
            t.push_str(b.trim_end());
            t.push_str("\n\n");
        }
        t
    };
    let swapped = plan_of_text("swapped.toml", &swapped_text, &[]);
    assert_eq!(swapped.keys, ["train.speed_kmh", "bridge.radius_m"]);
    for s in 0..11 {
        for r in 0..2 {
            assert_eq!(
                swapped.jobs[s * 2 + r].id,
                grid.jobs[r * 11 + s].id,
                "speed {s}, radius {r}"
            );
        }
    }
}

/// An invalid combination of valid values (layout = "simple" with 3 spans) is a failed row
/// with a message; the other jobs run; exit code 3 and a closing line counting the failure.
#[test]
fn an_invalid_combination_is_a_failed_row() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let sweep = fixture("layout_spans.toml");
    let o = run_bin(&[&"run", &sweep, &"--out", &out, &"--quiet"]);
    expect_code(&o, 3);
    let stdout = text(&o.stdout);
    let last = stdout.lines().last().unwrap_or_default();
    assert!(
        last.starts_with("6 jobs (6 computed, 0 resumed), 1 failed"),
        "{stdout}"
    );

    let jobs = table(&out.join("jobs.parquet"));
    assert_eq!(jobs.num_rows(), 6);
    let status = strs(&jobs, "status");
    let message = strs(&jobs, "message");
    let layout = strs(&jobs, "bridge.layout");
    let spans = i64s(&jobs, "bridge.spans");
    assert_eq!(layout[1], "simple");
    assert_eq!(spans[1], 3);
    assert_eq!(status[1], "failed");
    let m = &message[1];
    for want in [
        "sweep.axis[1]",
        "bridge.spans",
        "= 3",
        "layout = \"simple\"",
    ] {
        assert!(m.contains(want), "message {m:?} lacks {want:?}");
    }
    let f = f64s(&jobs, "f_vertical_hz");
    let w = f64s(&jobs, "peak_deck_accel_m_s2");
    for i in [0, 2, 3, 4, 5] {
        assert_eq!(status[i], "ok", "job {i}: {}", message[i]);
        assert_eq!(message[i], "");
        assert!(
            f[i].is_finite() && f[i] > 0.0 && w[i].is_finite(),
            "job {i}"
        );
    }
    assert!(f[1].is_nan());

    // Bridge rows: one per observation point (midspans) of the jobs that ran.
    let bridge = table(&out.join("bridge.parquet"));
    let ix = u64s(&bridge, "job_index");
    assert_eq!(ix, [0, 2, 3, 3, 3, 4, 5, 5, 5]);
    assert_eq!(
        i64s(&bridge, "span"),
        [1, 1, 1, 2, 3, 1, 1, 2, 3],
        "spans count from 1"
    );

    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["failed"], 1);
    assert_eq!(manifest["failures"][0]["job_index"], 1);
    assert_eq!(
        manifest["failures"][0]["message"].as_str(),
        Some(m.as_str())
    );
}

/// `vbisweep plan` prints the number of jobs, of distinct bridges, of invalid combinations
/// and a time estimate, and writes nothing.
#[test]
fn plan_prints_jobs_bridges_and_an_estimate() {
    let tmp = tempfile::tempdir().unwrap();
    let o = bin()
        .current_dir(tmp.path())
        .arg("plan")
        .arg(fixture("layout_spans.toml"))
        .output()
        .unwrap();
    expect_code(&o, 0);
    let out = text(&o.stdout);
    assert!(
        out.contains("6 jobs, 5 distinct bridges, 1 invalid combination\n"),
        "{out}"
    );
    assert!(out.contains("axis 1: bridge.layout (3 values)"), "{out}");
    assert!(out.contains("axis 2: bridge.spans (2 values)"), "{out}");
    let est = out
        .lines()
        .find(|l| l.starts_with("estimate: "))
        .unwrap_or_else(|| panic!("no estimate line in {out}"));
    let ms: f64 = est
        .trim_start_matches("estimate: ")
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!(ms > 0.0 && est.contains("ms per job"), "{est}");
    assert!(names_in(tmp.path()).is_empty(), "plan wrote files");

    let o = run_bin(&[&"plan", &fixture("sec41_kill.toml")]);
    expect_code(&o, 0);
    let out = text(&o.stdout);
    assert!(
        out.contains("603 jobs, 3 distinct bridges, 0 invalid combinations"),
        "{out}"
    );
    assert!(out.contains("estimate: "), "{out}");
}

/// `train.s_b` sets v = S^B f L on the first vertical mode of each job's bridge.
#[test]
fn s_b_axis_gives_speeds_from_the_first_vertical_mode() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of("s_b.toml");
    assert_eq!(plan.jobs.len(), 8);
    let out = tmp.path().join("out");
    run_lib(&plan, &out, 2, 256);
    let jobs = table(&out.join("jobs.parquet"));
    let s_b_axis = f64s(&jobs, "train.s_b");
    let s_b = f64s(&jobs, "s_b_vertical");
    let f = f64s(&jobs, "f_vertical_hz");
    let v = f64s(&jobs, "speed_kmh");
    let axis = [0.3, 0.5, 0.78, 1.0];
    let mut worst = 0.0f64;
    for i in 0..8 {
        assert_eq!(s_b_axis[i], axis[i % 4]);
        let err = (s_b[i] - axis[i % 4]).abs();
        worst = worst.max(err);
        assert!(err <= 1e-12, "job {i}: S^B {} vs {}", s_b[i], axis[i % 4]);
        let want = 3.6 * axis[i % 4] * f[i] * 32.0;
        assert!(
            (v[i] - want).abs() <= 1e-9 * want,
            "job {i}: {} km/h vs S^B f L = {want} km/h",
            v[i]
        );
        // Ids differ by speed.
        assert!(plan.jobs[..i].iter().all(|j| j.id != plan.jobs[i].id));
    }
    eprintln!("largest |S^B - axis value| = {worst:e}");
    // S^B = d/L = 0.78 on the 32 m span with f = 3.49 Hz: about 314 km/h (Sec. 4.1).
    assert!((v[2] - 314.0).abs() < 2.0, "{}", v[2]);
}

/// `--axis key=from:to:step` and `--axis key=a,b,c`, appended after the file's axes; the same
/// axes on the command line and in the file give byte-identical tables.
#[test]
fn command_line_axes() {
    let tmp = tempfile::tempdir().unwrap();
    let base = fixture("sec41_base.toml");
    let out = tmp.path().join("cli");
    let o = run_bin(&[
        &"run",
        &base,
        &"--out",
        &out,
        &"--quiet",
        &"--axis",
        &"train.speed_kmh=200:300:50",
        &"--axis",
        &"bridge.radius_m=1000.0,3000.0",
    ]);
    expect_code(&o, 0);
    let jobs = table(&out.join("jobs.parquet"));
    assert_eq!(
        i64s(&jobs, "train.speed_kmh"),
        [200, 200, 250, 250, 300, 300]
    );
    assert_eq!(
        f64s(&jobs, "bridge.radius_m"),
        [1000.0, 3000.0, 1000.0, 3000.0, 1000.0, 3000.0]
    );
    let v = f64s(&jobs, "speed_kmh");
    for (a, b) in v.iter().zip([200.0, 200.0, 250.0, 250.0, 300.0, 300.0]) {
        assert!((a - b).abs() < 1e-9, "{a} vs {b}");
    }

    // File axes plus a command-line axis.
    let plan = plan_of_text(
        "sec41_small.toml",
        &fixture_text("sec41_small.toml"),
        &["train.cars=1,2,3"],
    );
    assert_eq!(plan.jobs.len(), 66);
    assert_eq!(plan.keys[2], "train.cars");
    assert_eq!(plan.jobs[0].values[2], toml::Value::Integer(1));
    assert_eq!(plan.jobs[1].values[2], toml::Value::Integer(2));
    assert_eq!(plan.jobs[3].values[1], toml::Value::Float(220.0));

    // sec41_small.toml's axes on the command line over the same base.
    let a = tmp.path().join("file_axes");
    let b = tmp.path().join("cli_axes");
    let o = run_bin(&[
        &"run",
        &fixture("sec41_small.toml"),
        &"--out",
        &a,
        &"--quiet",
    ]);
    expect_code(&o, 0);
    let o = run_bin(&[
        &"run",
        &base,
        &"--out",
        &b,
        &"--quiet",
        &"--axis",
        &"bridge.radius_m=1000.0,3000.0",
        &"--axis",
        &"train.speed_kmh=200.0:400.0:20.0",
    ]);
    expect_code(&o, 0);
    assert_same_outputs(&a, &b);
}

/// `output.history = true` on selected jobs (here by an axis) writes their observation-point
/// time histories: one row per time step and point, steps matching the jobs table, and the
/// peak of the history equal to the reduced peak.
#[test]
fn selected_jobs_write_time_histories() {
    let text = fixture_text("sec41_base.toml");
    let plan = plan_of_text(
        "sec41_base.toml",
        &text,
        &["train.speed_kmh=250,314", "output.history=true,false"],
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    run_lib(&plan, &out, 2, 256);
    let jobs = table(&out.join("jobs.parquet"));
    let steps = i64s(&jobs, "steps");
    let bridge = table(&out.join("bridge.parquet"));
    let peaks = f64s(&bridge, "peak_vertical_disp_m");
    // job order: speed outermost, history inner: jobs 0 and 2 have histories
    for (job, has) in [(0usize, true), (1, false), (2, true), (3, false)] {
        let p = out.join("histories").join(format!("job-{job:06}.parquet"));
        assert_eq!(p.exists(), has, "{}", p.display());
        if has {
            let h = table(&p);
            let t = f64s(&h, "t_s");
            assert_eq!(t.len() as i64, steps[job] + 1, "rows of job {job}");
            let w = f64s(&h, "vertical_disp_m");
            let peak = w.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
            assert_eq!(peak.to_bits(), peaks[job].to_bits(), "peak of job {job}");
        }
    }
}

/// Output into a closed pipe (`vbisweep … | head -1` where head has gone): no panic message,
/// and the command ends with its own status: 0 for `modes`, 3 for a sweep with a failed job
/// (whose tables are still written).
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let modes = [
        "modes".into(),
        "--json".into(),
        fixture("sec41_base.toml").into_os_string(),
    ];
    let run = [
        "run".into(),
        fixture("layout_spans.toml").into_os_string(),
        "--out".into(),
        out.clone().into_os_string(),
        "--quiet".into(),
    ];
    for (args, code) in [(&modes[..], 0), (&run[..], 3)] {
        let mut child = bin()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Close the reading end before the command writes anything.
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!err.contains("panicked"), "{err}");
        assert_eq!(o.status.code(), Some(code), "{args:?}: {err}");
    }
    assert_eq!(table(&out.join("jobs.parquet")).num_rows(), 6);
}

/// The README's main command, run twice into a fresh folder (the first thing a newcomer does):
/// both runs exit 0, the second says the sweep is already done, and every file of the folder is
/// byte-identical after it (the manifest included: the second run writes nothing).
#[test]
fn the_readme_main_command_can_be_run_twice() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/sec41_speed_radius.toml");
    let readme =
        fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    assert!(
        readme
            .contains("cargo run --release -- run sweeps/sec41_speed_radius.toml --out out/sec41"),
        "the README's main command is the one this test runs"
    );
    let args: [&dyn AsRef<std::ffi::OsStr>; 5] =
        [&"run", &sweep, &"--out", &"out/sec41", &"--quiet"];
    let twice = |_| {
        let o = bin()
            .args(args.iter().map(|a| a.as_ref()))
            .current_dir(tmp.path())
            .output()
            .unwrap();
        expect_code(&o, 0);
        let out = tmp.path().join("out/sec41");
        let mut files: Vec<(String, Vec<u8>)> = fs::read_dir(&out)
            .unwrap()
            .flatten()
            .map(|e| {
                (
                    e.file_name().to_string_lossy().to_string(),
                    fs::read(e.path()).unwrap(),
                )
            })
            .collect();
        files.sort();
        (text(&o.stdout), files)
    };
    let (first_out, first) = twice(0);
    let (second_out, second) = twice(1);
    assert!(
        first_out.contains("603 jobs (603 computed, 0 resumed)"),
        "{first_out}"
    );
    assert!(
        second_out.contains("already holds the finished tables of this sweep")
            && second_out.contains("603 jobs (0 computed, 603 resumed)"),
        "{second_out}"
    );
    let names: Vec<&str> = first.iter().map(|(n, _)| n.as_str()).collect();
    assert!(
        names.contains(&"jobs.parquet") && names.contains(&"manifest.json"),
        "{names:?}"
    );
    assert_eq!(first, second, "the second run changed the folder");
}
