//! The `vbisweep` command line: thin wrappers over the library. Printing and progress bars
//! live here only.

use crate::error::Result;
use crate::scenario::{self, Doc};
use crate::sweep::{Plan, SweepSpec};
use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

macro_rules! out {
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!($($t)*)) };
}

macro_rules! outln {
    () => { $crate::cli::write_stdout(format_args!("\n")) };
    ($($t:tt)*) => { $crate::cli::write_stdout(format_args!("{}\n", format_args!($($t)*))) };
}

mod check;
mod modes;
mod peaks;
mod plot;
mod report_progress;
mod run;
mod simulate;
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
    pub(super) fn plan(&self) -> Result<Plan> {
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
        } => modes::cmd_modes(&scenario, count, cutoff_hz, json),
        Command::Simulate {
            scenario,
            json,
            history,
        } => simulate::cmd_simulate(&scenario, json, history.as_deref()),
        Command::Run {
            sweep,
            out,
            threads,
            resume,
            shard,
            chunk,
            quiet,
        } => run::cmd_run(&sweep, out, threads, resume, shard, chunk, quiet),
        Command::Plan { sweep, samples } => run::cmd_plan(&sweep, samples),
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
            run::cmd_slurm(&sweep, &out, &req)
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

/// `n` with the word for one or for many: "3 jobs", "1 job".
fn count(n: usize, one: &str, many: &str) -> String {
    format!("{n} {}", if n == 1 { one } else { many })
}
