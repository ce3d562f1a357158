//! `vbisweep run`, `plan` and `slurm`: a sweep run with its progress bar and shard, its size
//! and time estimate, and its Slurm scripts.

use super::{count, slurm, SweepArgs};
use crate::error::Result;
use crate::scenario::limits;
use crate::sweep::{Progress, RunOptions};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::path::PathBuf;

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

pub(super) fn cmd_run(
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

pub(super) fn cmd_slurm(
    sa: &SweepArgs,
    out: &std::path::Path,
    req: &slurm::SlurmRequest,
) -> Result<i32> {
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

pub(super) fn cmd_plan(sa: &SweepArgs, samples: usize) -> Result<i32> {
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
