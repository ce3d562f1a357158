//! Malformed sweeps: each gives one error naming the file (or `--axis` / `--shard` / `--out`),
//! the key and the offending value (error.rs `Error::Input`), nothing panics, and the binary
//! exits with code 2. The base scenario is tests/fixtures/sec41_base.toml; each case appends
//! `[sweep]` / `[[sweep.axis]]` tables.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::Quiet;
use common::{assert_input, run_bin as vbisweep, text, SEC41_BASE as BASE};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::process::Output;
use vbisweep::scenario::Doc;
use vbisweep::sweep::{run, Plan, RunOptions, SweepSpec};
use vbisweep::Error;

const FILE: &str = "sweeps/bad_case.toml";

/// The base scenario followed by `tail`.
fn sweep(tail: &str) -> String {
    format!("{BASE}\n{tail}\n")
}

/// The base scenario with one `[[sweep.axis]]` table.
fn axis(body: &str) -> String {
    sweep(&format!("[[sweep.axis]]\n{body}"))
}

/// Parse, read the sweep and build the plan; the error (a panic fails the test).
fn plan_error(text: &str, cli_axes: &[&str], force: bool) -> Error {
    let axes: Vec<String> = cli_axes.iter().map(|s| s.to_string()).collect();
    let r = catch_unwind(AssertUnwindSafe(|| {
        let doc = Doc::parse(FILE, text)?;
        let spec = SweepSpec::from_doc(&doc, &axes)?;
        Plan::build(spec, force).map(|p| p.jobs.len())
    }));
    match r {
        Err(_) => panic!("panicked on:\n{text}"),
        Ok(Ok(n)) => panic!("accepted ({n} jobs):\n{text}"),
        Ok(Err(e)) => e,
    }
}

/// Exit code 2 and exactly one line `error: ...` on stderr containing every phrase.
fn assert_exit_2(o: &Output, wants: &[&str]) {
    let err = text(&o.stderr);
    assert_eq!(
        o.status.code(),
        Some(2),
        "status {:?}\nstdout: {}\nstderr: {err}",
        o.status,
        text(&o.stdout)
    );
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 1, "one error line: {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    for w in wants {
        assert!(err.contains(w), "{err:?} lacks {w:?}");
    }
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const SPEED_RANGE: &str = "key = \"train.speed_kmh\"\nfrom = 100.0\nto = 200.0\n";

// --- ranges -------------------------------------------------------------------------------

#[test]
fn step_of_the_wrong_type() {
    let e = plan_error(&axis(&format!("{SPEED_RANGE}step = \"two\"")), &[], false);
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].step",
        "\"two\"",
        &["a finite number"],
    );
}

#[test]
fn empty_range_from_above_to() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nfrom = 300.0\nto = 200.0\nstep = 2.0"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].to",
        "200",
        &["from = 300", "the range is empty"],
    );
}

#[test]
fn zero_and_negative_steps() {
    for (step, shown) in [("0.0", "0"), ("-5.0", "-5"), ("0", "0")] {
        let e = plan_error(&axis(&format!("{SPEED_RANGE}step = {step}")), &[], false);
        assert_input(&e, FILE, "sweep.axis[0].step", shown, &["a positive step"]);
    }
}

#[test]
fn both_step_and_count() {
    let e = plan_error(
        &axis(&format!("{SPEED_RANGE}step = 10.0\ncount = 5")),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].step",
        "10 (given with count = 5)",
        &["either step or count, not both"],
    );
}

#[test]
fn neither_step_nor_count_and_bad_counts() {
    let e = plan_error(&axis(SPEED_RANGE), &[], false);
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].step",
        "<missing>",
        &["a step (or count)"],
    );
    for (count, shown) in [("0", "0"), ("2.5", "2.5"), ("-3", "-3")] {
        let e = plan_error(&axis(&format!("{SPEED_RANGE}count = {count}")), &[], false);
        assert_input(&e, FILE, "sweep.axis[0].count", shown, &["a whole number"]);
    }
}

#[test]
fn non_finite_and_missing_range_ends() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nfrom = nan\nto = 200.0\nstep = 1.0"),
        &[],
        false,
    );
    assert_input(&e, FILE, "sweep.axis[0].from", "nan", &["a finite number"]);
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nfrom = 100.0\nstep = 1.0"),
        &[],
        false,
    );
    assert_input(&e, FILE, "sweep.axis[0].to", "<missing>", &["an end value"]);
}

#[test]
fn range_with_too_many_points() {
    let e = plan_error(&axis(&format!("{SPEED_RANGE}step = 1e-9")), &[], false);
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].step",
        "0.000000001",
        &["at most 1000000 points"],
    );
}

// --- value lists --------------------------------------------------------------------------

#[test]
fn values_not_a_list() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = 100.0"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].values",
        "100.0",
        &["an array of values"],
    );
}

#[test]
fn empty_values_list() {
    let e = plan_error(&axis("key = \"train.speed_kmh\"\nvalues = []"), &[], false);
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].values",
        "[]",
        &["a non-empty list"],
    );
}

#[test]
fn nested_values_and_values_with_a_range() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [[100.0, 200.0]]"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].values",
        "[100.0, 200.0]",
        &["scalar values"],
    );
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [100.0]\nfrom = 1.0"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].values",
        "[100.0]",
        &["either values or from/to"],
    );
}

#[test]
fn negative_speed_in_values() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [100.0, -200.0]"),
        &[],
        false,
    );
    assert_input(
        &e,
        &format!("{FILE} (sweep.axis[0])"),
        "train.speed_kmh",
        "-200.0",
        &["a number from 1 to 1000 km/h"],
    );
}

#[test]
fn invalid_values_of_other_keys() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [100.0, \"fast\"]"),
        &[],
        false,
    );
    assert_input(
        &e,
        &format!("{FILE} (sweep.axis[0])"),
        "train.speed_kmh",
        "\"fast\"",
        &["a number from 1 to 1000 km/h"],
    );
    let e = plan_error(
        &axis("key = \"bridge.layout\"\nvalues = [\"simple\", \"curved\"]"),
        &[],
        false,
    );
    assert_input(
        &e,
        &format!("{FILE} (sweep.axis[0])"),
        "bridge.layout",
        "curved",
        &["one of simple, continuous, multi-unit"],
    );
    let e = plan_error(
        &axis("key = \"train.s_b\"\nvalues = [0.5, -0.2]"),
        &[],
        false,
    );
    assert_input(
        &e,
        &format!("{FILE} (sweep.axis[0])"),
        "train.s_b",
        "-0.2",
        &["S^B = v/(f L): a number from 1e-3 to 10"],
    );
}

// --- keys ---------------------------------------------------------------------------------

#[test]
fn unknown_axis_key() {
    let e = plan_error(
        &axis("key = \"train.speeed_kmh\"\nvalues = [100.0, 200.0]"),
        &[],
        false,
    );
    assert_input(
        &e,
        &format!("{FILE} (sweep.axis[0])"),
        "train.speeed_kmh",
        "100.0",
        &["unknown key", "speed_kmh"],
    );
}

#[test]
fn key_without_a_table() {
    for key in ["speed_kmh", "trian.speed_kmh", "sweep.max_jobs"] {
        let e = plan_error(
            &axis(&format!("key = \"{key}\"\nvalues = [100.0]")),
            &[],
            false,
        );
        assert_input(
            &e,
            FILE,
            "sweep.axis[0].key",
            key,
            &["a dotted scenario key"],
        );
    }
    let e = plan_error(&axis("values = [100.0]"), &[], false);
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].key",
        "<missing>",
        &["a dotted key"],
    );
    let e = plan_error(&axis("key = 5\nvalues = [100.0]"), &[], false);
    assert_input(&e, FILE, "sweep.axis[0].key", "5", &["a dotted key string"]);
}

#[test]
fn duplicate_axis() {
    let e = plan_error(
        &sweep(
            "[[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [100.0, 200.0]\n\
             [[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [300.0]",
        ),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[1].key",
        "train.speed_kmh",
        &["duplicate axis"],
    );
    // The same key in a zipped axis, and a file axis repeated on the command line.
    let e = plan_error(
        &sweep(
            "[[sweep.axis]]\nkey = \"bridge.radius_m\"\nvalues = [1000.0]\n\
             [[sweep.axis]]\nzip = [ { key = \"train.speed_kmh\", values = [1.0, 2.0] },\n\
             { key = \"bridge.radius_m\", values = [3.0, 4.0] } ]",
        ),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[1].key",
        "bridge.radius_m",
        &["duplicate axis"],
    );
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [100.0]"),
        &["train.speed_kmh=200,300"],
        false,
    );
    assert_input(
        &e,
        "--axis",
        "--axis.key",
        "train.speed_kmh",
        &["duplicate axis"],
    );
}

#[test]
fn s_b_and_speed_axes_together() {
    // Both set the speed: one would be ignored silently (and jobs repeat with equal ids).
    let e = plan_error(
        &sweep(
            "[[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [100.0, 200.0]\n\
             [[sweep.axis]]\nkey = \"train.s_b\"\nvalues = [0.5]",
        ),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[1].key",
        "train.s_b",
        &["train.s_b and train.speed_kmh"],
    );
}

#[test]
fn zipped_axes_of_unequal_length() {
    let e = plan_error(
        &axis(
            "zip = [ { key = \"train.speed_kmh\", values = [100.0, 200.0] },\n\
             { key = \"bridge.radius_m\", values = [1000.0, 2000.0, 3000.0] } ]",
        ),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].zip[1]",
        "3 values",
        &["(2)", "equal lengths"],
    );
    let e = plan_error(
        &axis("zip = [ { key = \"train.speed_kmh\", values = [100.0] } ]"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].zip",
        "[{ key = \"train.speed_kmh\", values = [100.0] }]",
        &["at least two zipped keys"],
    );
}

#[test]
fn unknown_key_in_an_axis() {
    let e = plan_error(
        &axis("key = \"train.speed_kmh\"\nvalues = [100.0]\nstride = 2"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.axis[0].stride",
        "2",
        &["one of key, values, from, to, step, count", "unknown key"],
    );
}

#[test]
fn unknown_key_and_bad_values_in_sweep() {
    let e = plan_error(
        &sweep("[sweep]\nmax_job = 10\n[[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [1.0]"),
        &[],
        false,
    );
    assert_input(
        &e,
        FILE,
        "sweep.max_job",
        "10",
        &["unknown key", "axis, max_jobs"],
    );
    for (v, shown) in [("0", "0"), ("\"ten\"", "\"ten\""), ("-1", "-1")] {
        let e = plan_error(&sweep(&format!("[sweep]\nmax_jobs = {v}")), &[], false);
        assert_input(
            &e,
            FILE,
            "sweep.max_jobs",
            shown,
            &["a whole number of jobs from 1 to 10000000"],
        );
    }
    let e = plan_error(&sweep("[sweep]\naxis = 5"), &[], false);
    assert_input(&e, FILE, "sweep.axis", "5", &["an array of tables"]);
    let e = plan_error(&format!("sweep = 5\n{BASE}"), &[], false);
    assert_input(&e, FILE, "sweep", "5", &["a table"]);
}

#[test]
fn plan_over_the_limit_unless_forced() {
    let text = sweep(&format!(
        "[sweep]\nmax_jobs = 10\n[[sweep.axis]]\n{SPEED_RANGE}step = 5.0"
    ));
    let e = plan_error(&text, &[], false);
    assert_input(
        &e,
        FILE,
        "sweep",
        "21 jobs",
        &["at most 10 jobs (sweep.max_jobs)", "--force"],
    );
    let doc = Doc::parse(FILE, &text).unwrap();
    let plan = Plan::build(SweepSpec::from_doc(&doc, &[]).unwrap(), true).unwrap();
    assert_eq!(plan.jobs.len(), 21);
}

#[test]
fn invalid_base_without_axes_is_an_error_not_a_failed_job() {
    let text = BASE.replace("damping_ratio = 0.02", "damping_ratio = 1.5");
    assert_ne!(text, BASE);
    let e = plan_error(&text, &[], false);
    assert_input(
        &e,
        FILE,
        "bridge.damping_ratio",
        "1.5",
        &["a number from 0 to 0.2"],
    );
}

// --- command line -------------------------------------------------------------------------

#[test]
fn malformed_axis_options() {
    let cases: [(&str, &str, &str, &str); 7] = [
        (
            "train.speed_kmh",
            "train.speed_kmh",
            "(no `=`)",
            "key=from:to:step",
        ),
        (
            "train.speed_kmh=1:2",
            "train.speed_kmh",
            "1:2",
            "three finite numbers",
        ),
        (
            "train.speed_kmh=100:abc:5",
            "train.speed_kmh",
            "100:abc:5",
            "three finite numbers",
        ),
        (
            "train.speed_kmh=",
            "train.speed_kmh",
            "",
            "a non-empty list",
        ),
        (
            "train.speed_kmh=,",
            "train.speed_kmh",
            ",",
            "a non-empty list",
        ),
        (
            "train.speed_kmh=100:200:0",
            "train.speed_kmh.step",
            "0",
            "a positive step",
        ),
        (
            "train.speed_kmh=300:200:5",
            "train.speed_kmh.to",
            "200",
            "the range is empty",
        ),
    ];
    for (arg, key, value, expected) in cases {
        let e = plan_error(BASE, &[arg], false);
        assert_input(&e, "--axis", key, value, &[expected]);
    }
    // A value invalid for its key names --axis as the source.
    let e = plan_error(BASE, &["train.speed_kmh=100,-5"], false);
    assert_input(
        &e,
        "--axis",
        "train.speed_kmh",
        "-5",
        &["from 1 to 1000 km/h"],
    );
    let e = plan_error(BASE, &["speed=100,200"], false);
    assert_input(
        &e,
        "--axis",
        "--axis.key",
        "speed",
        &["a dotted scenario key"],
    );
}

#[test]
fn shard_out_of_range_in_the_library() {
    let tmp = tempfile::tempdir().unwrap();
    let doc = Doc::parse(FILE, BASE).unwrap();
    let plan = Plan::build(SweepSpec::from_doc(&doc, &[]).unwrap(), false).unwrap();
    for (k, n) in [(0, 3), (4, 3), (1, 0)] {
        let opts = RunOptions {
            out: tmp.path().join("out"),
            threads: 1,
            resume: false,
            shard: Some((k, n)),
            chunk: 4,
        };
        let e = run(&plan, &opts, &Quiet).unwrap_err();
        assert_input(
            &e,
            "--shard",
            "shard",
            &format!("{k}/{n}"),
            &["1 <= K <= N"],
        );
    }
    assert!(!tmp.path().join("out").exists(), "nothing written");
}

#[test]
fn unwritable_output_directory_in_the_library() {
    let tmp = tempfile::tempdir().unwrap();
    let file = write(tmp.path(), "a_file", "not a directory");
    let doc = Doc::parse(FILE, BASE).unwrap();
    let plan = Plan::build(SweepSpec::from_doc(&doc, &[]).unwrap(), false).unwrap();
    let out = file.join("out");
    let opts = RunOptions {
        out: out.clone(),
        threads: 1,
        resume: false,
        shard: None,
        chunk: 4,
    };
    let e = run(&plan, &opts, &Quiet).unwrap_err();
    assert_input(
        &e,
        "--out",
        "out",
        &out.display().to_string(),
        &["a directory that can be created and written"],
    );
}

// --- the binary: exit code 2 and one line on stderr ---------------------------------------

#[test]
fn binary_exits_with_2_on_malformed_sweeps() {
    let tmp = tempfile::tempdir().unwrap();
    let bad_step = write(
        tmp.path(),
        "bad_step.toml",
        &axis(&format!("{SPEED_RANGE}step = \"two\"")),
    );
    let shown = bad_step.display().to_string();
    let o1 = tmp.path().join("o1");
    for args in [
        vec![&"plan" as &dyn AsRef<std::ffi::OsStr>, &bad_step],
        vec![&"run", &bad_step, &"--out", &o1],
    ] {
        let o = vbisweep(&args);
        assert_exit_2(
            &o,
            &[
                &format!("{shown}: key `sweep.axis[0].step` = \"two\""),
                "expected a finite number",
            ],
        );
    }
    assert!(!tmp.path().join("o1").exists(), "nothing written");

    let typo = write(
        tmp.path(),
        "typo.toml",
        &axis("key = \"train.speeed_kmh\"\nvalues = [100.0, 200.0]"),
    );
    let o = vbisweep(&[&"plan", &typo]);
    assert_exit_2(
        &o,
        &[
            &format!(
                "{} (sweep.axis[0]): key `train.speeed_kmh` = 100.0",
                typo.display()
            ),
            "unknown key",
        ],
    );

    let big = write(
        tmp.path(),
        "big.toml",
        &sweep(
            "[sweep]\nmax_jobs = 10\n[[sweep.axis]]\nkey = \"train.speed_kmh\"\n\
             from = 100.0\nto = 290.0\nstep = 10.0",
        ),
    );
    let o = vbisweep(&[&"plan", &big]);
    assert_exit_2(
        &o,
        &[
            &format!("{}: key `sweep` = 20 jobs", big.display()),
            "--force",
        ],
    );
    let o = vbisweep(&[&"plan", &big, &"--force", &"--samples", &"1"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("20 jobs"), "{}", text(&o.stdout));
}

#[test]
fn binary_exits_with_2_on_bad_options() {
    let tmp = tempfile::tempdir().unwrap();
    let base = write(tmp.path(), "base.toml", BASE);
    let out = tmp.path().join("out");
    let o = vbisweep(&[
        &"run",
        &base,
        &"--out",
        &out,
        &"--axis",
        &"train.speed_kmh=1:2",
    ]);
    assert_exit_2(
        &o,
        &["--axis: key `train.speed_kmh` = 1:2: expected from:to:step"],
    );
    let o = vbisweep(&[&"plan", &base, &"--axis", &"train.speed_kmh"]);
    assert_exit_2(&o, &["--axis: key `train.speed_kmh` = (no `=`)"]);
    for shard in ["0/3", "4/3", "3", "a/b"] {
        let o = vbisweep(&[&"run", &base, &"--out", &out, &"--shard", &shard]);
        assert_exit_2(
            &o,
            &[&format!(
                "--shard: key `shard` = {shard}: expected K/N with whole numbers 1 <= K <= N"
            )],
        );
    }
    assert!(!out.exists(), "nothing written");

    // --out under an existing regular file.
    let file = write(tmp.path(), "a_file", "not a directory");
    let under = file.join("out");
    let o = vbisweep(&[&"run", &base, &"--out", &under, &"--quiet"]);
    assert_exit_2(
        &o,
        &[
            &format!("--out: key `out` = {}", under.display()),
            "a directory that can be created and written",
        ],
    );

    // A directory holding the finished run of this sweep, without --resume: found done.
    let o = vbisweep(&[&"run", &base, &"--out", &out, &"--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let before = std::fs::read(out.join("jobs.parquet")).unwrap();
    let o = vbisweep(&[&"run", &base, &"--out", &out, &"--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("already holds the finished tables of this sweep"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(std::fs::read(out.join("jobs.parquet")).unwrap(), before);
    // The same folder with a table changed since its run is refused, naming the file.
    let manifest = std::fs::read(out.join("manifest.json")).unwrap();
    let bridge = out.join("bridge.parquet");
    let original = std::fs::read(&bridge).unwrap();
    let mut flipped = original.clone();
    let mid = flipped.len() / 2;
    flipped[mid] ^= 0x55;
    std::fs::write(&bridge, &flipped).unwrap();
    let o = vbisweep(&[&"run", &base, &"--out", &out, &"--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains(&bridge.display().to_string()),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(std::fs::read(&bridge).unwrap(), flipped, "kept as it was");
    std::fs::write(&bridge, &original).unwrap();
    assert_eq!(std::fs::read(out.join("manifest.json")).unwrap(), manifest);
    // With --resume it is a no-op that succeeds.
    let o = vbisweep(&[&"run", &base, &"--out", &out, &"--quiet", &"--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("1 jobs (0 computed, 1 resumed), 0 failed"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(std::fs::read(out.join("jobs.parquet")).unwrap(), before);

    // --resume on the finished tables of another sweep (here two jobs over the same base).
    let o = vbisweep(&[
        &"run",
        &base,
        &"--out",
        &out,
        &"--quiet",
        &"--resume",
        &"--axis",
        &"train.speed_kmh=200,300",
    ]);
    let jobs = out.join("jobs.parquet");
    assert_exit_2(
        &o,
        &[
            &format!("{}: holds the outputs of another sweep", out.display()),
            "use another --out",
        ],
    );
    assert_eq!(std::fs::read(&jobs).unwrap(), before);

    // --resume on the part files of another sweep: a jobs part of this one-job sweep planted
    // as chunk 0 of a two-job sweep, in a parts folder without this sweep's mark.
    let other = tmp.path().join("other");
    std::fs::create_dir_all(other.join("parts")).unwrap();
    std::fs::copy(&jobs, other.join("parts/jobs-000000.parquet")).unwrap();
    let o = vbisweep(&[
        &"run",
        &base,
        &"--out",
        &other,
        &"--quiet",
        &"--resume",
        &"--axis",
        &"train.speed_kmh=200,300",
    ]);
    assert_exit_2(
        &o,
        &[&format!(
            "{}: is not a parts folder of this sweep (its mark .vbisweep is missing",
            other.join("parts").display()
        )],
    );
    assert!(!other.join("jobs.parquet").exists());
}
