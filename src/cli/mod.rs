//! The `vbisweep` command line: thin wrappers over the library. Printing and progress bars
//! live here only.

use crate::bridge::modal::ModeSelection;
use crate::error::Result;
use crate::modes::ModesSummary;
use crate::named::Named;
use crate::scenario::{self, limits, Doc};
use crate::simulation;
use crate::solver::{ObsHistory, VehicleHistory};
use crate::sweep::{Plan, Progress, RunOptions, SweepSpec};
use clap::{Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

mod check;
mod peaks;
mod plot;
mod report_progress;
pub mod slurm;
mod stats;
mod track;

/// Set once standard output has been found closed (a reader that went away).
static STDOUT_CLOSED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Standard output for the commands: like `print!`/`println!`, but a closed pipe (`vbisweep …
/// | head`) is not a panic: further output is dropped and the command ends with its own exit
/// status (failed jobs or checks still say so). Another write error is reported once with
/// status 2.
pub(crate) fn write_stdout(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if STDOUT_CLOSED.load(Ordering::Relaxed) {
        return;
    }
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            STDOUT_CLOSED.store(true, Ordering::Relaxed);
            return;
        }
        eprintln!("error: cannot write to standard output: {e}");
        std::process::exit(2);
    }
}

macro_rules! out {
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!($($t)*)) };
}

macro_rules! outln {
    () => { $crate::cli::write_stdout(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

/// vbisweep: vehicle-bridge interaction sweeps for high-speed trains on curved bridges.
#[derive(Debug, Parser)]
#[command(name = "vbisweep", version, about)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Options shared by every subcommand that reads a scenario.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// Scenario or sweep file (TOML).
    pub file: PathBuf,
    /// Override a key: `--set table.key=value` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl ScenarioArgs {
    /// Load the file and apply the overrides.
    pub fn load(&self) -> Result<Doc> {
        let mut doc = Doc::load(&self.file)?;
        for s in &self.set {
            doc.apply_set(s)?;
        }
        scenario::check_tables(&doc)?;
        // A sweep file given to `modes` or `simulate` runs its base scenario; its [sweep]
        // table is still checked, so a typo there is not silently ignored.
        if doc.get("sweep").is_some() {
            SweepSpec::from_doc(&doc, &[])?;
        }
        Ok(doc)
    }
}

/// Options of the sweep subcommands.
#[derive(Debug, Args, Clone)]
pub struct SweepArgs {
    /// Sweep (or scenario) file.
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Add an axis: `--axis key=from:to:step` or `--axis key=a,b,c` (repeatable).
    #[arg(long = "axis", value_name = "KEY=RANGE")]
    pub axis: Vec<String>,
    /// Refine an axis around the peaks of outputs:
    /// `--refine KEY=COL[,COL…]:TOLERANCE[:ROUNDS]`, e.g.
    /// `--refine train.speed_kmh=impact_factor_vertical:0.25`.
    #[arg(long = "refine", value_name = "KEY=COLS:TOL")]
    pub refine: Vec<String>,
    /// Accept a plan over the job limit.
    #[arg(long)]
    pub force: bool,
}

impl SweepArgs {
    fn plan(&self) -> Result<Plan> {
        let doc = self.scenario.load()?;
        let mut spec = SweepSpec::from_doc(&doc, &self.axis)?;
        spec.apply_cli_refine(&self.refine)?;
        Plan::build(spec, self.force)
    }
}

/// The subcommands of `vbisweep`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a sweep into Parquet tables.
    Run {
        /// The sweep file and its overrides.
        #[command(flatten)]
        sweep: SweepArgs,
        /// Output directory.
        #[arg(long, default_value = "out")]
        out: PathBuf,
        /// Worker threads (default: all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
        /// Complete an interrupted run in the same directory.
        #[arg(long)]
        resume: bool,
        /// Run slice K of N (`K/N`; defaults from SLURM_ARRAY_TASK_ID / SLURM_ARRAY_TASK_COUNT).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Jobs per chunk (part file and row group).
        #[arg(long, default_value_t = crate::sweep::runner::DEFAULT_CHUNK)]
        chunk: usize,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Print the size of a sweep and a time estimate.
    Plan {
        /// The sweep file and its overrides.
        #[command(flatten)]
        sweep: SweepArgs,
        /// Sample jobs to time for the estimate.
        #[arg(long, default_value_t = 3)]
        samples: usize,
    },
    /// Write a ready Slurm job array for a sweep (one shard per task, the shard count written
    /// into the script) and a merge job to run after it, sized from the plan; print the two
    /// commands that submit them.
    Slurm {
        /// The sweep file and its overrides.
        #[command(flatten)]
        sweep: SweepArgs,
        /// Output directory of the sweep (the scripts go to DIR/slurm/).
        #[arg(long)]
        out: PathBuf,
        /// Array tasks (shards).
        #[arg(long)]
        tasks: usize,
        /// CPUs per task (worker threads of each shard).
        #[arg(long, default_value_t = 1)]
        cpus: usize,
        /// Memory per task (Slurm syntax, e.g. 4G; default 512 MB + 512 MB per CPU).
        #[arg(long)]
        mem: Option<String>,
        /// Time limit per task (Slurm syntax; default: twice the estimate from sampled jobs,
        /// plus 10 minutes).
        #[arg(long)]
        time: Option<String>,
        /// Slurm partition.
        #[arg(long)]
        partition: Option<String>,
        /// Jobs per chunk.
        #[arg(long, default_value_t = crate::sweep::runner::DEFAULT_CHUNK)]
        chunk: usize,
    },
    /// Merge shard outputs into one set of tables.
    Merge {
        /// Directories holding shard tables.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory (default: the first directory).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace the tables of another sweep in the output directory.
        #[arg(long)]
        force: bool,
    },
    /// Print the bridge modes (and the critical speeds when the scenario has a car length).
    Modes {
        /// The scenario file and its overrides.
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Number of bridge modes.
        #[arg(long, default_value_t = 10)]
        count: usize,
        /// All modes up to this frequency (Hz) instead of a count.
        #[arg(long)]
        cutoff_hz: Option<f64>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Run one job and print the reduced results.
    Simulate {
        /// The scenario file and its overrides.
        #[command(flatten)]
        scenario: ScenarioArgs,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
        /// Write the time histories of the observation points to this Parquet file (and, for
        /// vehicles with cars, the car-body accelerations and contact forces to
        /// PATH-cars.parquet and PATH-contact.parquet beside it).
        #[arg(long, value_name = "PATH.parquet")]
        history: Option<PathBuf>,
    },
    /// Plot columns of a sweep output folder to an SVG or PNG file.
    Plot(plot::PlotArgs),
    /// Write the sampled track irregularities of a scenario's [track] (and the rail positions
    /// they give) to a Parquet file.
    Track(track::TrackArgs),
    /// Statistics over one axis of a finished sweep (a Monte Carlo sweep over
    /// track.irregularity_seed): count, mean, standard deviation, 95 % fractile and maximum of
    /// every bridge and vehicle output, per combination of the other axes, in DIR/stats.parquet.
    Stats(stats::StatsArgs),
    /// The peaks of a finished sweep's spectra: for each combination of the other axes (and
    /// point), the resonance peaks of --y along the speed, with their prominence and the
    /// nearest critical speed f d / i, printed and written to DIR/peaks.parquet.
    Peaks(peaks::PeaksArgs),
    /// The design checks of a finished sweep (EN 1990 A2, EN 1991-2): for each, the limit,
    /// the worst value, the governing job and the margin, printed and written to
    /// DIR/checks.parquet; exit status 4 when a check fails, 3 when jobs failed.
    Check(check::CheckArgs),
    /// Reproduce the paper: run the sweeps of sweeps/paper, draw the figures, check the
    /// engine's numbers against the seed's and write the reproduction report.
    Report {
        /// Repository root (the folder holding sweeps/paper).
        #[arg(long, default_value = ".")]
        root: PathBuf,
        /// Folder for the sweep outputs; a rerun resumes from it (default out/report, or
        /// out/report-quick with --quick).
        #[arg(long)]
        work: Option<PathBuf>,
        /// Reduced sweeps: speed windows around the critical speeds (a few minutes); checks
        /// that need whole spectra are reported as not run.
        #[arg(long)]
        quick: bool,
        /// Exit with status 4 when a check fails (CI).
        #[arg(long)]
        check: bool,
        /// Report file (default REPRODUCTION.md under the root; none with --quick).
        #[arg(long)]
        report: Option<PathBuf>,
        /// Figures folder (default docs/figures under the root; none with --quick).
        #[arg(long)]
        figures: Option<PathBuf>,
        /// Worker threads (0 = all cores).
        #[arg(long, default_value_t = 0)]
        threads: usize,
    },
}

/// Run the command line; returns the process exit code.
pub fn run(cli: Cli) -> Result<i32> {
    match cli.command {
        Command::Modes {
            scenario,
            count,
            cutoff_hz,
            json,
        } => cmd_modes(&scenario, count, cutoff_hz, json),
        Command::Simulate {
            scenario,
            json,
            history,
        } => cmd_simulate(&scenario, json, history.as_deref()),
        Command::Run {
            sweep,
            out,
            threads,
            resume,
            shard,
            chunk,
            quiet,
        } => cmd_run(&sweep, out, threads, resume, shard, chunk, quiet),
        Command::Plan { sweep, samples } => cmd_plan(&sweep, samples),
        Command::Slurm {
            sweep,
            out,
            tasks,
            cpus,
            mem,
            time,
            partition,
            chunk,
        } => {
            let req = slurm::SlurmRequest {
                tasks,
                cpus,
                mem,
                time,
                partition,
                chunk,
            };
            cmd_slurm(&sweep, &out, &req)
        }
        Command::Plot(args) => plot::run(&args),
        Command::Track(args) => track::run(&args),
        Command::Stats(args) => stats::run(&args),
        Command::Peaks(args) => peaks::run(&args),
        Command::Check(args) => check::run(&args),
        Command::Report {
            root,
            work,
            quick,
            check,
            report,
            figures,
            threads,
        } => cmd_report(root, work, quick, check, report, figures, threads),
        Command::Merge { dirs, out, force } => {
            let out = out.unwrap_or_else(|| dirs[0].clone());
            let written = crate::sweep::merge(&dirs, &out, force)?;
            for w in written {
                outln!("wrote {}", w.display());
            }
            Ok(0)
        }
    }
}

/// The `modes` selection: `--count N` or `--cutoff-hz F`, each within its limit.
fn mode_selection(count: usize, cutoff_hz: Option<f64>) -> Result<ModeSelection> {
    if let Some(c) = cutoff_hz {
        let range = scenario::ranges::range_of("solver.modal_cutoff_hz")
            .ok_or_else(|| crate::Error::Invalid("no range for the cut-off".into()))?;
        if !range.contains(c) {
            return Err(crate::Error::input(
                "--cutoff-hz",
                "cutoff_hz",
                c,
                range.expected(),
            ));
        }
        return Ok(ModeSelection::UpTo {
            cutoff_hz: c,
            min: 1,
        });
    }
    if !(1..=limits::MAX_MODE_COUNT).contains(&count) {
        return Err(crate::Error::input(
            "--count",
            "count",
            count,
            format!("a number of modes from 1 to {}", limits::MAX_MODE_COUNT),
        ));
    }
    Ok(ModeSelection::Count(count))
}

fn cmd_modes(sa: &ScenarioArgs, count: usize, cutoff_hz: Option<f64>, json: bool) -> Result<i32> {
    let selection = mode_selection(count, cutoff_hz)?;
    let doc = sa.load()?;
    let summary = ModesSummary::of(&doc, selection)?;
    if json {
        let out = modes_json(doc.file(), &summary);
        outln!("{}", serde_json::to_string_pretty(&out).unwrap_or_default());
    } else {
        print_bridge_modes(doc.file(), &summary);
        print_curving(&summary);
        print_dynamic_analysis(&summary);
        print_vehicle_modes(&summary);
    }
    Ok(0)
}

/// `vbisweep modes --json`.
fn modes_json(file: &str, summary: &ModesSummary) -> serde_json::Value {
    let bridge_rows: Vec<serde_json::Value> = summary
        .bridge_modes
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let m = &row.mode;
            let mut o = serde_json::json!({
                "index": i + 1,
                "frequency_hz": m.frequency_hz,
                "kind": m.kind.name(),
                "energy_shares": {
                    "vertical": m.shares[0], "lateral": m.shares[1],
                    "torsional": m.shares[2], "longitudinal": m.shares[3],
                },
            });
            if let Some(s) = &row.speeds {
                o["resonance_speeds_kmh"] = s.resonance_kmh.clone().into();
                o["cancellation_speeds_kmh"] = s.cancellation_kmh.clone().into();
            }
            o
        })
        .collect();
    let vehicle_rows: Vec<serde_json::Value> = summary
        .vehicle_modes
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let m = &row.mode;
            serde_json::json!({
                "index": i + 1,
                "frequency_hz": m.frequency_hz,
                "kind": m.kind.as_str(),
                "dominant_dof": m.dominant_dof,
                "damping_ratio": m.damping_ratio,
                "resonance_speeds_kmh": row.resonance_kmh,
            })
        })
        .collect();
    serde_json::json!({
        "file": file,
        "bridge": scenario::keys::bridge_keys(&summary.bridge),
        "dofs": summary.dofs,
        "bridge_modes": bridge_rows,
        "vehicle_modes": vehicle_rows,
        "precheck": precheck_json(&summary.dynamic_analysis),
        "curve": summary.curving.as_ref().map(|c| serde_json::json!({
            "radius_m": c.radius_m,
            "cant_m": c.cant_m,
            "balance_speed_kmh": c.balance_speed_kmh,
            "train_speed_kmh": c.at_train_speed.map(|x| x.0),
            "cant_deficiency_m": c.at_train_speed.map(|x| x.1),
        })),
    })
}

/// The pre-check of `vbisweep modes --json`.
fn precheck_json(d: &crate::modes::DynamicAnalysisCheck) -> serde_json::Value {
    let (x, v) = (&d.input, &d.verdict);
    let num = |f: f64| {
        if f.is_nan() {
            serde_json::Value::Null
        } else {
            f.into()
        }
    };
    serde_json::json!({
        "clause": "EN 1991-2 6.4.4, Fig. 6.9, Fig. 6.10",
        "span_m": x.span_m,
        "n0_hz": num(x.n0_hz),
        "nt_hz": num(x.nt_hz),
        "line_speed_kmh": x.line_speed_kmh,
        "band_lower_hz": v.band_hz.map(|b| b.0),
        "band_upper_hz": v.band_hz.map(|b| b.1),
        "n0_in_band": v.n0_in_band,
        "nt_above_1_2_n0": v.torsion_clear,
        "required": v.required,
        "reason": v.reason,
    })
}

/// Whether EN 1991-2 asks for a dynamic analysis, for `vbisweep modes`.
fn print_dynamic_analysis(summary: &ModesSummary) {
    let (x, v) = (
        &summary.dynamic_analysis.input,
        &summary.dynamic_analysis.verdict,
    );
    let band = v
        .band_hz
        .map_or("outside the figure's 4 to 100 m".to_string(), |(lo, up)| {
            format!("{lo:.2} to {up:.2} Hz")
        });
    let speed = x
        .line_speed_kmh
        .map_or("no line speed".to_string(), |s| format!("V = {s} km/h"));
    outln!(
        "dynamic analysis (EN 1991-2 6.4.4, Fig. 6.9): {}: {}",
        if v.required {
            "required"
        } else {
            "not required by the frequency limits"
        },
        v.reason
    );
    outln!(
        "  L = {} m, n0 = {:.3} Hz in Fig. 6.10's band {band}: {}; n_T = {:.3} Hz (1.2 n0 = {:.3} Hz); {speed}",
        x.span_m,
        x.n0_hz,
        if v.n0_in_band { "inside" } else { "outside" },
        x.nt_hz,
        1.2 * x.n0_hz,
    );
}

/// The curve's balance speed and the train's cant deficiency, for `vbisweep modes`.
fn print_curving(summary: &ModesSummary) {
    let Some(c) = &summary.curving else {
        return;
    };
    out!(
        "curve R = {} m, cant {:.0} mm: balance speed {:.1} km/h",
        c.radius_m,
        1000.0 * c.cant_m,
        c.balance_speed_kmh
    );
    if let Some((v, ud)) = c.at_train_speed {
        out!(
            "; at {v:.1} km/h the cant deficiency is {:.0} mm",
            1000.0 * ud
        );
    }
    outln!();
}

/// Speeds with one decimal, separated by spaces.
fn speeds_text(speeds: &[f64]) -> String {
    let texts: Vec<String> = speeds.iter().map(|v| format!("{v:.1}")).collect();
    texts.join(" ")
}

/// The bridge-mode table of `vbisweep modes`.
fn print_bridge_modes(file: &str, summary: &ModesSummary) {
    let spec = &summary.bridge;
    outln!(
        "{}: {:?} bridge, {} span(s) of {} m, {} DOFs",
        file,
        spec.layout,
        spec.spans,
        spec.span_length,
        summary.dofs
    );
    let with_train = summary.bridge_modes.iter().any(|r| r.speeds.is_some());
    out!("{:>4} {:>10}  {:<12}", "mode", "f (Hz)", "kind");
    if with_train {
        out!(
            "  {:>24}  {:>24}",
            "v_res i=1,2,3 (km/h)",
            "v_can i=2,3,4 (km/h)"
        );
    }
    outln!();
    for (i, row) in summary.bridge_modes.iter().enumerate() {
        let m = &row.mode;
        out!(
            "{:>4} {:>10.4}  {:<12}",
            i + 1,
            m.frequency_hz,
            m.kind.name()
        );
        if let Some(s) = &row.speeds {
            out!(
                "  {:>24}  {:>24}",
                speeds_text(&s.resonance_kmh),
                speeds_text(&s.cancellation_kmh)
            );
        }
        outln!();
    }
}

/// The vehicle-mode table of `vbisweep modes` (multibody vehicles).
fn print_vehicle_modes(summary: &ModesSummary) {
    if summary.vehicle_modes.is_empty() {
        return;
    }
    outln!(
        "vehicle modes on rigid track ({}), Eq. (19) speeds for L = {} m:",
        summary.vehicle.as_deref().unwrap_or(""),
        summary.bridge.span_length
    );
    outln!(
        "{:>4} {:>10}  {:<16} {:<14} {:>6}  {:>24}",
        "mode",
        "f (Hz)",
        "kind",
        "dominant DOF",
        "zeta",
        "v_res i=1,2,3 (km/h)"
    );
    for (i, row) in summary.vehicle_modes.iter().enumerate() {
        let m = &row.mode;
        outln!(
            "{:>4} {:>10.4}  {:<16} {:<14} {:>6.3}  {:>24}",
            i + 1,
            m.frequency_hz,
            m.kind.as_str(),
            m.dominant_dof,
            m.damping_ratio,
            speeds_text(&row.resonance_kmh)
        );
    }
}

fn cmd_simulate(sa: &ScenarioArgs, json: bool, history: Option<&std::path::Path>) -> Result<i32> {
    if let Some(path) = history {
        check_history_path(path)?;
    }
    let doc = sa.load()?;
    let sc = scenario::resolve(&doc)?;
    let in_file = |e: crate::Error| e.in_source(doc.file());
    let prepared = simulation::prepare(&sc).map_err(in_file)?;
    let mut hist = history.map(|_| (ObsHistory::default(), VehicleHistory::default()));
    let out = match hist.as_mut() {
        Some((h, vh)) => simulation::simulate_recorded(&sc, &prepared, Some(h), Some(vh)),
        None => simulation::simulate(&sc, &prepared, None),
    }
    .map_err(in_file)?;
    if let (Some(path), Some((h, vh))) = (history, hist) {
        let spec = serde_json::to_string(&sc).unwrap_or_default();
        let stem = path.with_extension("");
        for p in crate::sweep::tables::write_histories(
            &stem,
            &h,
            &vh,
            &prepared,
            &[("vbisweep.scenario".to_string(), spec)],
        )? {
            eprintln!("wrote {}", p.display());
        }
    }
    if json {
        let v = serde_json::json!({ "file": doc.file(), "scenario": sc, "result": out });
        outln!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        outln!(
            "{}: {:.1} km/h, S^B vertical {:.4} (f = {:.4} Hz), lateral {:.4} (f = {:.4} Hz), {} steps",
            doc.file(),
            out.speed_kmh,
            out.s_b_vertical,
            out.f_vertical_hz,
            out.s_b_lateral,
            out.f_lateral_hz,
            out.steps
        );
        outln!("{}", model_line(&sc, &out));
        outln!(
            "{:>4} {:>8} {:>12} {:>12} {:>8} {:>12} {:>12} {:>8} {:>10} {:>12} {:>12}",
            "span",
            "s (m)",
            "w_dyn (m)",
            "w_st (m)",
            "I_vert",
            "v_dyn (m)",
            "v_pst (m)",
            "I_rad",
            "a (m/s2)",
            "w_res (m)",
            "v_res (m)"
        );
        for p in &out.points {
            outln!(
                "{:>4} {:>8.2} {:>12.4e} {:>12.4e} {:>8.4} {:>12.4e} {:>12.4e} {:>8.4} {:>10.4} {:>12.4e} {:>12.4e}",
                p.span,
                p.s_m,
                p.peak_vertical_disp_m,
                p.static_vertical_disp_m,
                p.impact_factor_vertical,
                p.peak_radial_disp_m,
                p.pseudo_static_radial_disp_m,
                p.impact_factor_radial,
                p.peak_vertical_accel_m_s2,
                p.residual_vertical_amplitude_m,
                p.residual_radial_amplitude_m
            );
        }
        if !out.cars.is_empty() {
            outln!(
                "{:>4} {:>10} {:>10} {:>10} {:>10} {:>10} {:>8} {:>8} {:>8} {:>7} {:>7}",
                "car",
                "a_y m/s2",
                "a_z m/s2",
                "roll r/s2",
                "yaw r/s2",
                "pitch r/s2",
                "P_max kN",
                "P_min kN",
                "Q/P",
                "W_z",
                "W_y"
            );
            for c in &out.cars {
                outln!(
                    "{:>4} {:>10.4} {:>10.4} {:>10.5} {:>10.5} {:>10.5} {:>8.1} {:>8.1} {:>8.4} {:>7.3} {:>7.3}",
                    c.car,
                    c.peak_car_accel_lateral_m_s2,
                    c.peak_car_accel_vertical_m_s2,
                    c.peak_car_accel_roll_rad_s2,
                    c.peak_car_accel_yaw_rad_s2,
                    c.peak_car_accel_pitch_rad_s2,
                    c.max_wheel_load_n / 1e3,
                    c.min_wheel_load_n / 1e3,
                    c.derailment_coefficient,
                    c.sperling_vertical,
                    c.sperling_lateral
                );
            }
        }
        outln!(
            "peak deck acceleration {:.3} m/s2 against the EN 1990 limit {} m/s2: {}",
            out.peak_deck_accel_m_s2,
            out.deck_accel_limit_m_s2,
            if out.deck_accel_exceeded {
                "EXCEEDED"
            } else {
                "ok"
            }
        );
        print_job_checks(&out.checks);
    }
    Ok(0)
}

/// The other design checks of one job, for `vbisweep simulate`.
fn print_job_checks(c: &crate::design::JobChecks) {
    let verdict = |p: Option<bool>| match p {
        Some(true) => "ok",
        Some(false) => "FAILS",
        None => "does not apply",
    };
    outln!(
        "design checks at V = {} km/h (docs/design-checks.md): deflection L/{:.0} (limit L/600): {}; \
         transverse radius {:.0} m (at least {} m): {}",
        c.line_speed_kmh,
        1.0 / c.deflection_over_span,
        verdict(Some(c.deflection_pass)),
        c.transverse_radius_m,
        c.transverse_radius_limit_m,
        verdict(c.transverse_radius_pass),
    );
    if c.comfort_pass.is_some() {
        outln!(
            "  car-body acceleration {:.3} m/s2, comfort {} (asked: at most {} m/s2): {}; Q/P {:.3} \
             (at most {}): {}; wheel unloading {:.3} (at most {}): {}",
            c.peak_car_body_accel_m_s2,
            c.comfort_level.unwrap_or("-"),
            c.car_body_accel_limit_m_s2,
            verdict(c.comfort_pass),
            c.max_derailment_coefficient,
            c.derailment_coefficient_limit,
            verdict(c.derailment_pass),
            c.max_wheel_unloading_rate,
            c.wheel_unloading_limit,
            verdict(c.wheel_unloading_pass),
        );
    }
}

/// "3 jobs", "1 job".
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}

/// What `simulate` used: the bridge form and its size, and the vehicle model and cars.
fn model_line(sc: &scenario::Scenario, out: &simulation::JobOutcome) -> String {
    let bridge = match sc.solver.form {
        crate::solver::BridgeForm::Modal => format!(
            "modal form with {} up to {}{}",
            count(out.bridge_modes_used, "mode", "modes"),
            if sc.solver.modal_cutoff_auto {
                format!(
                    "max({} Hz, 1.5 n0, n3) (auto, EN 1990 A2.4.4.2.1)",
                    sc.solver.modal_cutoff_hz
                )
            } else {
                format!("{} Hz", sc.solver.modal_cutoff_hz)
            },
            if sc.solver.static_correction {
                " and static correction"
            } else {
                ""
            }
        ),
        crate::solver::BridgeForm::Fe => format!(
            "direct FE form with {}",
            count(out.bridge_modes_used, "DOF", "DOFs")
        ),
    };
    format!(
        "bridge: {bridge}; vehicle: {}, {}",
        sc.vehicle.model.name(),
        count(sc.train.cars, "car", "cars")
    )
}

/// `simulate --history PATH`: a `.parquet` path in an existing directory (the car and contact
/// histories go beside it), checked before the job runs.
fn check_history_path(path: &std::path::Path) -> Result<()> {
    let bad = |expected: &str| {
        crate::Error::input("--history", "history", path.display(), expected.to_string())
    };
    if path.extension().is_none_or(|e| e != "parquet") {
        return Err(bad("a file name ending in .parquet"));
    }
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    if !dir.is_dir() {
        return Err(bad("a file in an existing directory"));
    }
    Ok(())
}

struct Bar(ProgressBar);

impl Progress for Bar {
    fn start(&self, total: u64, done: u64) {
        self.0.set_length(total);
        self.0.set_position(done);
        self.0.reset_eta();
    }
    fn inc(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
    fn warn(&self, message: &str) {
        self.0.suspend(|| eprintln!("warning: {message}"));
    }
}

/// The shard: `--shard K/N`, else the Slurm array variables, else none.
fn parse_shard(arg: Option<String>) -> Result<Option<(usize, usize)>> {
    match arg {
        Some(text) => parse_shard_text(&text).map(Some),
        None => shard_from_slurm(),
    }
}

fn shard_expected() -> String {
    format!(
        "K/N with whole numbers 1 <= K <= N <= {}",
        limits::MAX_SHARDS
    )
}

fn parse_shard_text(text: &str) -> Result<(usize, usize)> {
    let bad = || crate::Error::input("--shard", "shard", text, shard_expected());
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k == 0 || n == 0 || k > n || n > limits::MAX_SHARDS {
        return Err(bad());
    }
    Ok((k, n))
}

/// The shard of a Slurm array task: K = SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN + 1 of
/// N = SLURM_ARRAY_TASK_COUNT. Errors name the variables, not `--shard`.
fn shard_from_slurm() -> Result<Option<(usize, usize)>> {
    let (Ok(id), Ok(count)) = (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) else {
        return Ok(None);
    };
    let min = std::env::var("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|_| "0".to_string());
    let step = std::env::var("SLURM_ARRAY_TASK_STEP").unwrap_or_else(|_| "1".to_string());
    let whole = |name: &str, v: &str| {
        v.trim().parse::<usize>().map_err(|_| {
            crate::Error::input(name, "shard", v, "a whole number (from a Slurm job array)")
        })
    };
    let (id_n, count_n, min_n, step_n) = (
        whole("SLURM_ARRAY_TASK_ID", &id)?,
        whole("SLURM_ARRAY_TASK_COUNT", &count)?,
        whole("SLURM_ARRAY_TASK_MIN", &min)?,
        whole("SLURM_ARRAY_TASK_STEP", &step)?.max(1),
    );
    if !(1..=limits::MAX_SHARDS).contains(&count_n) {
        return Err(crate::Error::input(
            "SLURM_ARRAY_TASK_COUNT",
            "shard",
            &count,
            format!("an array of 1 to {} tasks", limits::MAX_SHARDS),
        ));
    }
    // Task ids MIN, MIN + STEP, ... (an array `--array=0-14:2`) are shards 1, 2, ...
    let k = id_n
        .checked_sub(min_n)
        .filter(|d| d % step_n == 0)
        .map(|d| d / step_n + 1);
    match k {
        Some(k) if k <= count_n && (1..=limits::MAX_SHARDS).contains(&count_n) => {
            Ok(Some((k, count_n)))
        }
        _ => Err(crate::Error::input(
            "SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN, SLURM_ARRAY_TASK_COUNT",
            "shard",
            format!("task {id} of an array from {min} with {count} tasks"),
            format!(
                "a task id from MIN to MIN + COUNT - 1 (shard {}; pass --shard K/N to set it \
                 explicitly)",
                shard_expected()
            ),
        )),
    }
}

fn cmd_run(
    sa: &SweepArgs,
    out: PathBuf,
    threads: usize,
    resume: bool,
    shard: Option<String>,
    chunk: usize,
    quiet: bool,
) -> Result<i32> {
    let shard = parse_shard(shard)?;
    let plan = sa.plan()?;
    let bar = if quiet || !std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(None, ProgressDrawTarget::hidden())
    } else {
        let b = ProgressBar::new(0);
        if let Ok(style) = ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} jobs  {per_sec}  ETA {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b
    };
    let opts = RunOptions {
        out: out.clone(),
        threads,
        resume,
        shard,
        chunk,
    };
    let summary = crate::sweep::run(&plan, &opts, &Bar(bar))?;
    if summary.already_finished {
        outln!(
            "{} already holds the finished tables of this sweep (checked against their \
             manifest); nothing to compute",
            out.display()
        );
    }
    outln!(
        "{} jobs ({} computed, {} resumed), {} failed, {:.2} s; tables in {}",
        summary.jobs,
        summary.computed,
        summary.resumed,
        summary.failed,
        summary.wall_s,
        out.display()
    );
    Ok(if summary.failed > 0 { 3 } else { 0 })
}

fn cmd_slurm(sa: &SweepArgs, out: &std::path::Path, req: &slurm::SlurmRequest) -> Result<i32> {
    limits::check_chunk(req.chunk)?;
    let plan = sa.plan()?;
    let s = slurm::write_scripts(sa, &plan, out, req)?;
    outln!(
        "{}: {} jobs in {} array tasks of {} CPU(s), {} and {} each",
        sa.scenario.file.display(),
        plan.jobs.len(),
        req.tasks,
        req.cpus,
        s.mem,
        s.time
    );
    outln!("{:>6} {:>8} {:>12}", "task", "jobs", "work share");
    for (k, (jobs, share)) in s.jobs_per_task.iter().zip(&s.work_share).enumerate() {
        outln!("{:>6} {:>8} {:>11.1}%", k + 1, jobs, 100.0 * share);
    }
    outln!("wrote {} and {}", s.array.display(), s.merge.display());
    outln!("submit:");
    outln!("  jid=$(sbatch --parsable {})", s.array.display());
    outln!("  sbatch --dependency=afterok:$jid {}", s.merge.display());
    Ok(0)
}

fn cmd_plan(sa: &SweepArgs, samples: usize) -> Result<i32> {
    if samples > limits::MAX_PLAN_SAMPLES {
        return Err(crate::Error::input(
            "--samples",
            "samples",
            samples,
            format!(
                "a number of sample jobs from 0 to {}",
                limits::MAX_PLAN_SAMPLES
            ),
        ));
    }
    let plan = sa.plan()?;
    let n = plan.jobs.len();
    let invalid = plan.jobs.iter().filter(|j| j.error.is_some()).count();
    outln!(
        "{}: {}, {}, {}",
        sa.scenario.file.display(),
        count(n, "job", "jobs"),
        count(plan.groups.len(), "distinct bridge", "distinct bridges"),
        count(invalid, "invalid combination", "invalid combinations")
    );
    for (a, axis) in plan.spec.axes.iter().enumerate() {
        outln!(
            "  axis {}: {} ({} values)",
            a + 1,
            axis.keys.join(" + "),
            axis.len()
        );
        if let Some(r) = &axis.refine {
            outln!(
                "    refined around the peaks of {} to {} (value to {} %), in at most {} \
                 round(s) adding at most {} jobs",
                r.on.join(", "),
                r.tolerance,
                100.0 * r.value_tolerance,
                r.max_rounds,
                r.most_added_jobs(n, axis.len())
            );
        }
    }
    if let Some(e) = plan.time_estimate(samples) {
        outln!(
            "estimate: {:.2} ms per job from {} sample(s); {:.1} s on {} thread(s)",
            e.per_job_s * 1e3,
            e.samples,
            e.total_s,
            e.threads
        );
    }
    Ok(0)
}

fn cmd_report(
    root: PathBuf,
    work: Option<PathBuf>,
    quick: bool,
    check: bool,
    report: Option<PathBuf>,
    figures: Option<PathBuf>,
    threads: usize,
) -> Result<i32> {
    let work = work.unwrap_or_else(|| {
        PathBuf::from(if quick {
            "out/report-quick"
        } else {
            "out/report"
        })
    });
    let bar = report_progress::ReportBar::new();
    let opts = crate::report::ReportOptions {
        report: report.or_else(|| (!quick).then(|| root.join("REPRODUCTION.md"))),
        figures: figures.or_else(|| (!quick).then(|| root.join("docs").join("figures"))),
        root,
        work,
        quick,
        threads,
        progress: Some(&bar),
    };
    let r = crate::report::run(&opts);
    bar.finish();
    let r = r?;
    let table = r.text_table();
    match report_progress::stdout_width() {
        Some(w) => out!("{}", report_progress::fit_lines(&table, w)),
        None => out!("{table}"),
    }
    let failed = r.failures();
    outln!(
        "{} checks, {} failed; {:.1} s{}",
        r.checks.len(),
        failed.len(),
        r.wall_s,
        opts.report
            .as_ref()
            .map_or(String::new(), |p| format!("; report in {}", p.display()))
    );
    Ok(if check && !failed.is_empty() { 4 } else { 0 })
}
