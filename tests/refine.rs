//! Adaptive axes (src/sweep/refine): refined spectra against a dense reference, determinism
//! over thread counts, resume after a kill mid-refinement, shards of the coarse grid, and
//! the errors of the `refine` settings.

#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod common;

use common::{bin, f64s, fixture, i64s, run_bin, strs, text, u64s, Quiet, SEC41_BASE};
use std::collections::BTreeMap;
use std::fs;
use std::path::Path;
use std::process::Stdio;
use std::time::{Duration, Instant};
use vbisweep::output::read_table;
use vbisweep::scenario::Doc;
use vbisweep::sweep::peaks::spectrum_peaks;
use vbisweep::sweep::{run, Plan, RunOptions, RunSummary, SweepSpec};

fn plan_of(text: &str) -> Plan {
    let doc = Doc::parse("refined.toml", text).unwrap();
    Plan::build(SweepSpec::from_doc(&doc, &[]).unwrap(), false).unwrap()
}

fn run_into(plan: &Plan, out: &Path, threads: usize) -> RunSummary {
    let opts = RunOptions {
        out: out.to_path_buf(),
        threads,
        resume: false,
        shard: None,
        chunk: 16,
    };
    run(plan, &opts, &Quiet).unwrap()
}

/// The Sec. 4.1 sweep of the seed (sweeps/sec41_speed_radius.toml: 16 elements, ten cars,
/// dt = 1 ms) on the 1000 m curve, without its axes.
fn sec41_text() -> String {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/sec41_speed_radius.toml");
    let full = fs::read_to_string(file).unwrap();
    let base = &full[..full.find("[[sweep.axis]]").unwrap()];
    base.replace("radius_m = 5000.0", "radius_m = 1000.0")
}

fn speed_axis(from: f64, to: f64, step: f64, refine: &str) -> String {
    format!(
        "\n[[sweep.axis]]\nkey = \"train.speed_kmh\"\nfrom = {from:?}\nto = {to:?}\nstep = {step:?}\n{refine}\n"
    )
}

const REFINE_BOTH: &str =
    "refine = { on = [\"impact_factor_vertical\", \"impact_factor_radial\"], \
                           tolerance = 0.25 }";

/// (speed, value) of `column` in the sweep in `dir`, sorted by speed (one observation point).
fn spectrum(dir: &Path, column: &str) -> Vec<(f64, f64)> {
    let (jobs, _) = read_table(&dir.join("jobs.parquet")).unwrap();
    let (bridge, _) = read_table(&dir.join("bridge.parquet")).unwrap();
    let speed: BTreeMap<u64, f64> = u64s(&jobs, "job_index")
        .into_iter()
        .zip(f64s(&jobs, "train.speed_kmh"))
        .collect();
    assert!(strs(&jobs, "status").iter().all(|s| s == "ok"));
    assert!(i64s(&bridge, "point").iter().all(|&p| p == 0));
    let mut s: Vec<(f64, f64)> = u64s(&bridge, "job_index")
        .iter()
        .map(|j| speed[j])
        .zip(f64s(&bridge, column))
        .collect();
    s.sort_by(|a, b| a.0.total_cmp(&b.0));
    s
}

/// The prominent peaks of a spectrum, as in `vbisweep peaks`.
fn peaks(s: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let indexed: Vec<(f64, f64, usize)> =
        s.iter().enumerate().map(|(i, p)| (p.0, p.1, i)).collect();
    spectrum_peaks(&indexed, None)
        .into_iter()
        .map(|(i, _)| s[i])
        .collect()
}

/// The vertex of the least-squares parabola through the points of `s` within `half_width` of
/// `x`.
fn fitted_vertex(s: &[(f64, f64)], x: f64, half_width: f64) -> f64 {
    let mut normal = nalgebra::Matrix3::<f64>::zeros();
    let mut rhs = nalgebra::Vector3::<f64>::zeros();
    for &(xi, yi) in s.iter().filter(|p| (p.0 - x).abs() <= half_width) {
        let u = xi - x;
        let row = nalgebra::Vector3::new(1.0, u, u * u);
        normal += row * row.transpose();
        rhs += row * yi;
    }
    let c = normal.lu().solve(&rhs).unwrap();
    x - c[1] / (2.0 * c[2])
}

/// The highest point of `s` within `half_width` of `x`.
fn best_near(s: &[(f64, f64)], x: f64, half_width: f64) -> (f64, f64) {
    s.iter()
        .copied()
        .filter(|p| (p.0 - x).abs() <= half_width)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap()
}

/// Every peak of the Sec. 4.1 moving-force spectra (vertical and radial impact factors) is
/// found by the refined sweep within 0.25 km/h and 0.2 % of a dense reference — the peaks of a
/// 1 km/h grid, each resolved on 0.05 km/h steps — with at most a fifth of the 1 km/h grid's
/// jobs.
#[test]
fn refined_peaks_match_a_dense_reference_with_a_fifth_of_the_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let base = sec41_text();
    let refined_dir = tmp.path().join("refined");
    let refined = plan_of(&format!(
        "{base}{}",
        speed_axis(100.0, 500.0, 10.0, REFINE_BOTH)
    ));
    let summary = run_into(&refined, &refined_dir, 0);
    let grid_jobs = 401;
    assert!(summary.jobs * 5 <= grid_jobs, "{} jobs", summary.jobs);

    let dense_dir = tmp.path().join("dense");
    run_into(
        &plan_of(&format!("{base}{}", speed_axis(100.0, 500.0, 1.0, ""))),
        &dense_dir,
        0,
    );
    let mut checked = 0;
    for column in ["impact_factor_vertical", "impact_factor_radial"] {
        checked += check_against_dense(&base, &refined_dir, &dense_dir, column, tmp.path());
    }
    assert!(checked >= 2);
    eprintln!(
        "{} refined jobs against {grid_jobs} on the 1 km/h grid",
        summary.jobs
    );
}

/// The Sec. 4.3 multibody spectrum (sweeps/paper/fig14_sec43_3span_spectra.toml: three
/// continuous 56 m spans, 3D multibody ICE cars on the 5000 m curve) at the middle span, made
/// cheaper for a test: five cars and 0.5 s of free vibration.
fn sec43_text() -> String {
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/paper/fig14_sec43_3span_spectra.toml");
    let full = fs::read_to_string(file).unwrap();
    let base = &full[..full.find("[[sweep.axis]]").unwrap()];
    let base = base
        .replace("cars = 15", "cars = 5")
        .replace("free_vibration_s = 1.0", "free_vibration_s = 0.5");
    let (before, after) = base.split_at(base.find("observe_m").unwrap());
    format!(
        "{before}observe_m = [84.0]\n{}",
        &after[after.find('\n').unwrap() + 1..]
    )
}

/// The refined peaks of a spectrum `column` against the dense reference: the peaks of the
/// 1 km/h grid in `dense`, each resolved on 0.05 km/h steps over ±1 km/h. The reference value
/// is the highest point there; the reference location is the vertex of the least-squares
/// parabola over those 41 points, because the peak over the time steps carries a ripple of
/// relative size about (ω Δt)²/8 (2e-5 for a 2 Hz mode and Δt = 1 ms), which on a flat top
/// decides which 0.05 km/h point is highest. Returns the peaks checked.
fn check_against_dense(
    base: &str,
    refined: &Path,
    dense: &Path,
    column: &str,
    tmp: &Path,
) -> usize {
    let coarse_peaks = peaks(&spectrum(dense, column));
    assert!(!coarse_peaks.is_empty(), "{column}");
    let mine = spectrum(refined, column);
    for (k, &(x, _)) in coarse_peaks.iter().enumerate() {
        let fine_dir = tmp.join(format!("fine-{column}-{k}"));
        let fine = plan_of(&format!("{base}{}", speed_axis(x - 1.0, x + 1.0, 0.05, "")));
        run_into(&fine, &fine_dir, 0);
        let fine = spectrum(&fine_dir, column);
        let highest = best_near(&fine, x, 1.0);
        let location = fitted_vertex(&fine, x, 1.0);
        let found = best_near(&mine, location, 2.0);
        eprintln!(
            "{column}: reference peak {location:.3} km/h (highest point {:.2} km/h) {:.7}; \
             refined {:.3} km/h ({:+.3} km/h) {:.7} ({:+.4} %)",
            highest.0,
            highest.1,
            found.0,
            found.0 - location,
            found.1,
            100.0 * (found.1 / highest.1 - 1.0)
        );
        assert!(
            (found.0 - location).abs() <= 0.25,
            "{column}: {found:?} against {location}"
        );
        assert!(
            ((found.1 - highest.1) / highest.1).abs() <= 0.002,
            "{column}: {found:?} against {highest:?}"
        );
    }
    coarse_peaks.len()
}

/// The same on the multibody Sec. 4.3 spectrum (vertical impact factor at the middle span).
#[test]
fn refined_multibody_peaks_match_a_dense_reference_with_a_fifth_of_the_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let base = sec43_text();
    let refine = "refine = { on = [\"impact_factor_vertical\"], tolerance = 0.25 }";
    let refined_dir = tmp.path().join("refined");
    let refined = plan_of(&format!("{base}{}", speed_axis(150.0, 400.0, 10.0, refine)));
    let summary = run_into(&refined, &refined_dir, 0);
    let grid_jobs = 251;
    assert!(summary.jobs * 5 <= grid_jobs, "{} jobs", summary.jobs);
    let dense_dir = tmp.path().join("dense");
    run_into(
        &plan_of(&format!("{base}{}", speed_axis(150.0, 400.0, 1.0, ""))),
        &dense_dir,
        0,
    );
    let checked = check_against_dense(
        &base,
        &refined_dir,
        &dense_dir,
        "impact_factor_vertical",
        tmp.path(),
    );
    assert!(checked >= 1);
    eprintln!(
        "{} refined jobs against {grid_jobs} on the 1 km/h grid",
        summary.jobs
    );
}

/// The small Sec. 4.1 fixture (8 elements, 2 cars) with a radius axis and a refined speed axis.
fn small_refined(radii: usize) -> String {
    let radii: Vec<String> = (0..radii)
        .map(|i| format!("{}.0", 1000 + 500 * i))
        .collect();
    format!(
        "{SEC41_BASE}\n[[sweep.axis]]\nkey = \"bridge.radius_m\"\nvalues = [{}]\n{}",
        radii.join(", "),
        speed_axis(100.0, 500.0, 10.0, REFINE_BOTH)
    )
}

fn same_tables(a: &Path, b: &Path) {
    for t in ["jobs", "bridge", "vehicles"] {
        let name = format!("{t}.parquet");
        assert!(
            fs::read(a.join(&name)).unwrap() == fs::read(b.join(&name)).unwrap(),
            "{name} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

#[test]
fn refined_sweeps_are_bit_identical_for_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of(&small_refined(3));
    let one = run_into(&plan, &tmp.path().join("one"), 1);
    let two = run_into(&plan, &tmp.path().join("two"), 2);
    assert_eq!((one.jobs, two.jobs), (two.jobs, one.jobs));
    assert!(one.jobs > plan.jobs.len(), "no job was refined");
    same_tables(&tmp.path().join("one"), &tmp.path().join("two"));
    // The rounds' folders are gone; the jobs table says which round added each job.
    assert!(!tmp.path().join("one/refinement").exists());
    let (jobs, _) = read_table(&tmp.path().join("one/jobs.parquet")).unwrap();
    let rounds = i64s(&jobs, "refinement_round");
    assert_eq!(rounds.iter().filter(|&&r| r == 0).count(), plan.jobs.len());
    assert!(rounds.windows(2).all(|w| w[0] <= w[1]));
    let ix = u64s(&jobs, "job_index");
    assert!(ix.iter().enumerate().all(|(i, &j)| j == i as u64));
}

/// A refined job has the id a grid job at its values has.
#[test]
fn refined_jobs_keep_the_ids_of_grid_jobs() {
    let tmp = tempfile::tempdir().unwrap();
    let plan = plan_of(&small_refined(1));
    run_into(&plan, &tmp.path().join("r"), 0);
    let (jobs, _) = read_table(&tmp.path().join("r/jobs.parquet")).unwrap();
    let speeds = f64s(&jobs, "train.speed_kmh");
    let ids = strs(&jobs, "job_id");
    let rounds = i64s(&jobs, "refinement_round");
    let k = rounds.iter().position(|&r| r == 2).unwrap();
    let one = format!(
        "{SEC41_BASE}\n[[sweep.axis]]\nkey = \"bridge.radius_m\"\nvalues = [1000.0]\n\
         [[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [{:?}]\n",
        speeds[k]
    );
    assert_eq!(plan_of(&one).jobs[0].id, ids[k]);
}

fn write_sweep(dir: &Path, text: &str) -> std::path::PathBuf {
    let p = dir.join("refined.toml");
    fs::write(&p, text).unwrap();
    p
}

/// `vbisweep run` killed with SIGKILL during a refinement round resumes (`--resume`) to the
/// tables of an uninterrupted run; without `--resume` the interrupted folder is refused.
#[test]
fn a_run_killed_mid_refinement_resumes_to_identical_tables() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write_sweep(tmp.path(), &small_refined(24));
    let whole = tmp.path().join("whole");
    let o = run_bin(&[
        &"run", &sweep, &"--out", &whole, &"--quiet", &"--chunk", &"4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let killed = tmp.path().join("killed");
    let mut landed = false;
    for _ in 0..10 {
        let _ = fs::remove_dir_all(&killed);
        let mut child = bin()
            .args([
                "run",
                sweep.to_str().unwrap(),
                "--quiet",
                "--chunk",
                "4",
                "--threads",
                "1",
            ])
            .arg("--out")
            .arg(&killed)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let round2 = killed.join("refinement/round-2/parts");
        let t0 = Instant::now();
        while !round2.exists() && t0.elapsed() < Duration::from_secs(120) {
            if child.try_wait().unwrap().is_some() {
                break;
            }
            std::thread::sleep(Duration::from_millis(2));
        }
        child.kill().unwrap();
        child.wait().unwrap();
        if !killed.join("jobs.parquet").exists() && round2.exists() {
            landed = true;
            break;
        }
    }
    assert!(landed, "no kill landed during round 2 in 10 trials");
    let o = run_bin(&[&"run", &sweep, &"--out", &killed, &"--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("--resume"), "{}", text(&o.stderr));
    let o = run_bin(&[
        &"run",
        &sweep,
        &"--out",
        &killed,
        &"--quiet",
        &"--resume",
        &"--chunk",
        &"4",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(text(&o.stdout).contains("resumed"), "{}", text(&o.stdout));
    same_tables(&whole, &killed);
    assert!(!killed.join("refinement").exists());
    // Run again: the finished folder is checked and left as it is.
    let before = fs::read(killed.join("manifest.json")).unwrap();
    let o = run_bin(&[&"run", &sweep, &"--out", &killed, &"--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("nothing to compute"),
        "{}",
        text(&o.stdout)
    );
    assert_eq!(fs::read(killed.join("manifest.json")).unwrap(), before);
}

/// Shards compute the coarse grid; the unsharded run that follows merges them and refines,
/// to the tables of a run without shards.
#[test]
fn shards_compute_the_grid_and_the_follow_up_run_refines() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write_sweep(tmp.path(), &small_refined(3));
    let whole = tmp.path().join("whole");
    let o = run_bin(&[&"run", &sweep, &"--out", &whole, &"--quiet"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let sharded = tmp.path().join("sharded");
    for k in ["1/3", "2/3", "3/3"] {
        let o = run_bin(&[
            &"run", &sweep, &"--out", &sharded, &"--quiet", &"--shard", &k,
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    }
    assert!(!sharded.join("jobs.parquet").exists());
    // A shard run again finds its grid done; then a merge killed before its manifest.
    let o = run_bin(&[
        &"run", &sweep, &"--out", &sharded, &"--quiet", &"--shard", &"2/3",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("0 computed"),
        "{}",
        text(&o.stdout)
    );
    let grid = sharded.join("refinement/round-0");
    let o = run_bin(&[&"merge", &grid]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    fs::remove_file(grid.join("manifest.json")).unwrap();
    // A user's file in a round's folder stays, and so does its folder.
    fs::write(grid.join("notes.txt"), "mine").unwrap();
    let o = run_bin(&[&"run", &sweep, &"--out", &sharded, &"--quiet", &"--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    same_tables(&whole, &sharded);
    assert!(
        text(&o.stderr).contains("left in place"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(fs::read_to_string(grid.join("notes.txt")).unwrap(), "mine");
    let left: Vec<String> = fs::read_dir(&grid)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .collect();
    assert_eq!(left, ["notes.txt"], "the grid's own files are removed");
    assert!(!sharded.join("refinement/round-1").exists());
    // Anything but rounds under refinement/ is refused, before any job runs.
    let other = tmp.path().join("other");
    fs::create_dir_all(other.join("refinement/mine")).unwrap();
    let o = run_bin(&[&"run", &sweep, &"--out", &other, &"--quiet"]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("refinement/mine"),
        "{}",
        text(&o.stderr)
    );
    assert!(!other.join("jobs.parquet").exists());
}

/// The clean-up leaves no trace of the rounds, a temporary file of their record included
/// (what a kill during its write leaves).
#[test]
fn the_rounds_leave_no_trace() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = write_sweep(tmp.path(), &small_refined(1));
    let out = tmp.path().join("out");
    let o = run_bin(&[
        &"run", &sweep, &"--out", &out, &"--quiet", &"--shard", &"1/1",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(out.join("refinement/rounds.json").exists());
    fs::write(out.join("refinement/rounds.json.4242.0.tmp"), "half").unwrap();
    let o = run_bin(&[&"run", &sweep, &"--out", &out, &"--quiet", &"--resume"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(!out.join("refinement").exists());
    let names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| !n.starts_with('.'))
        .collect();
    assert_eq!(names.len(), 5, "{names:?}");
}

/// A refinement cut short by max_rounds says so, in the summary and the manifest.
#[test]
fn a_refinement_stopped_by_max_rounds_warns() {
    let tmp = tempfile::tempdir().unwrap();
    let text = small_refined(1).replace("tolerance = 0.25 }", "tolerance = 0.25, max_rounds = 1 }");
    let plan = plan_of(&text);
    let s = run_into(&plan, &tmp.path().join("short"), 0);
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(s.warnings[0].contains("max_rounds = 1"), "{:?}", s.warnings);
    let manifest: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("short/manifest.json")).unwrap())
            .unwrap();
    assert_eq!(manifest["warnings"].as_array().unwrap().len(), 1);
    assert_eq!(manifest["jobs_per_round"].as_array().unwrap().len(), 2);
}

fn sweep_error(text: &str) -> String {
    let doc = Doc::parse("refined.toml", text).unwrap();
    match SweepSpec::from_doc(&doc, &[]).and_then(|s| Plan::build(s, false)) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_refinements_are_refused_before_any_job_runs() {
    let on = "on = [\"impact_factor_vertical\"]";
    let axis = |refine: &str| format!("{SEC41_BASE}{}", speed_axis(100.0, 500.0, 10.0, refine));
    let e = sweep_error(&axis(&format!("refine = {{ {on}, tolerance = 0.0 }}")));
    assert!(
        e.contains("refined.toml") && e.contains("refine.tolerance") && e.contains('0'),
        "{e}"
    );
    let e = sweep_error(&axis("refine = { on = [\"train.cars\"], tolerance = 0.5 }"));
    assert!(e.contains("refine.on") && e.contains("train.cars"), "{e}");
    // A list of numbers is a grid like a range; a list of names is not.
    let listed = |values: &str| {
        format!(
            "{SEC41_BASE}\n[[sweep.axis]]\nkey = \"vehicle.model\"\nvalues = [{values}]\n\
             refine = {{ {on}, tolerance = 0.5 }}\n"
        )
    };
    let e = sweep_error(&listed("\"moving-force\", \"sprung-mass\""));
    assert!(
        e.contains("sweep.axis[0].refine") && e.contains("numeric axis"),
        "{e}"
    );
    let doc = Doc::parse(
        "refined.toml",
        &format!(
            "{SEC41_BASE}\n[[sweep.axis]]\nkey = \"train.speed_kmh\"\nvalues = [200, 250, 300]\n\
             refine = {{ {on}, tolerance = 0.5 }}\n"
        ),
    )
    .unwrap();
    let spec = SweepSpec::from_doc(&doc, &[]).unwrap();
    assert!(spec.refined().is_some());
    assert!(spec.axes[0].values[0].iter().all(|v| v.is_float()));
    let two = format!(
        "{}\n[[sweep.axis]]\nkey = \"bridge.radius_m\"\nfrom = 1000.0\nto = 2000.0\nstep = 500.0\n\
         refine = {{ {on}, tolerance = 1.0 }}\n",
        axis(&format!("refine = {{ {on}, tolerance = 0.5 }}"))
    );
    let e = sweep_error(&two);
    assert!(e.contains("one refined axis"), "{e}");
    let history = axis(&format!("refine = {{ {on}, tolerance = 0.5 }}"))
        .replace("[solver]", "[output]\nhistory = true\n\n[solver]");
    let e = sweep_error(&history);
    assert!(e.contains("output.history"), "{e}");
    // The refined jobs count against sweep.max_jobs.
    let capped = axis(&format!("refine = {{ {on}, tolerance = 0.5 }}")).replace(
        "\n[[sweep.axis]]",
        "\n[sweep]\nmax_jobs = 100\n\n[[sweep.axis]]",
    );
    let e = sweep_error(&capped);
    assert!(
        e.contains("41 jobs and up to") && e.contains("max_jobs"),
        "{e}"
    );
}

#[test]
fn the_command_line_refines_an_axis_and_plan_says_so() {
    let tmp = tempfile::tempdir().unwrap();
    let sweep = fixture("sec41_base.toml");
    let args = ["--axis", "train.speed_kmh=100:500:10", "--refine"];
    let o = run_bin(&[
        &"plan",
        &sweep,
        &args[0],
        &args[1],
        &args[2],
        &"train.speed_kmh=impact_factor_vertical:0.25:6",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("refined around the peaks of impact_factor_vertical"),
        "{}",
        text(&o.stdout)
    );
    let out = tmp.path().join("cli");
    let o = run_bin(&[
        &"run",
        &sweep,
        &args[0],
        &args[1],
        &args[2],
        &"train.speed_kmh=impact_factor_vertical:0.25:6",
        &"--out",
        &out,
        &"--quiet",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let (jobs, _) = read_table(&out.join("jobs.parquet")).unwrap();
    assert!(jobs.num_rows() > 41);
    assert!(i64s(&jobs, "refinement_round")
        .iter()
        .all(|&r| (0..=6).contains(&r)));
    let o = run_bin(&[&"peaks", &out, &"--y", &"impact_factor_vertical"]);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let o = run_bin(&[
        &"plan",
        &sweep,
        &args[0],
        &args[1],
        &args[2],
        &"bridge.radius_m=impact_factor_vertical:0.25",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("--refine"), "{}", text(&o.stderr));
}
