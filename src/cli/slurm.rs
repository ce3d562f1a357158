//! `vbisweep slurm`: a ready Slurm job array for a sweep, sized from its plan, and the merge
//! job that depends on it.
//!
//! The array runs tasks 1..N, and task K runs `--shard K/N` with N written into the script:
//! a task resubmitted alone (`sbatch --array=3 array.sbatch`) or requeued
//! (`scontrol requeue JOBID_3`) runs the same slice, and with `--resume` it continues from
//! the chunks it had finished. Slurm's own `SLURM_ARRAY_TASK_COUNT` would say 1 for a task
//! resubmitted alone, which is why the count is not taken from it.

use super::SweepArgs;
use crate::error::{Error, Result};
use crate::scenario::limits;
use crate::simulation;
use crate::sweep::cost::shard_bounds;
use crate::sweep::Plan;
use std::path::{Path, PathBuf};

/// First line of every script this command writes: the mark that lets it replace them.
const MARK: &str = "# Written by `vbisweep slurm`";

/// What the scripts ask of Slurm.
#[derive(Debug, Clone)]
pub struct SlurmRequest {
    /// Array tasks (shards).
    pub tasks: usize,
    /// CPUs per task (worker threads of each shard).
    pub cpus: usize,
    /// Memory per task, e.g. `2G` (default from the plan).
    pub mem: Option<String>,
    /// Time limit per task, e.g. `02:00:00` (default from sampled jobs).
    pub time: Option<String>,
    /// Partition (`--partition`), if any.
    pub partition: Option<String>,
    /// Jobs per chunk.
    pub chunk: usize,
}

/// A command-line argument quoted for bash.
fn quote(arg: &str) -> String {
    format!("'{}'", arg.replace('\'', "'\\''"))
}

/// An absolute form of `p` (the scripts run in another working directory).
fn absolute(p: &Path) -> Result<PathBuf> {
    if p.is_absolute() {
        return Ok(p.to_path_buf());
    }
    let cwd = std::env::current_dir().map_err(|e| Error::io(".", e))?;
    Ok(cwd.join(p))
}

/// Seconds per unit of estimated work, from a few sample jobs timed here (None when no job
/// could run).
fn seconds_per_unit(plan: &Plan, samples: usize) -> Option<f64> {
    let step = (plan.jobs.len() / samples.max(1)).max(1);
    let (mut secs, mut work) = (0.0, 0.0);
    for j in plan.jobs.iter().step_by(step).take(samples) {
        let Ok((sc, pb)) = plan.scenario(j) else {
            continue;
        };
        let t0 = std::time::Instant::now();
        if simulation::simulate(&sc, &pb, None).is_ok() {
            secs += t0.elapsed().as_secs_f64();
            work += j.cost;
        }
    }
    (work > 0.0).then(|| secs / work)
}

/// `HH:MM:SS` (or `D-HH:MM:SS`) for Slurm's `--time`.
fn slurm_time(seconds: f64) -> String {
    let s = seconds.ceil() as u64;
    let (d, h, m, sec) = (s / 86400, s / 3600 % 24, s / 60 % 60, s % 60);
    if d > 0 {
        format!("{d}-{h:02}:{m:02}:{sec:02}")
    } else {
        format!("{h:02}:{m:02}:{sec:02}")
    }
}

/// Check the request against the limits, naming the flag.
fn check_request(req: &SlurmRequest, jobs: usize) -> Result<()> {
    if !(1..=limits::MAX_SHARDS).contains(&req.tasks) {
        return Err(Error::input(
            "--tasks",
            "tasks",
            req.tasks,
            format!("a number of array tasks from 1 to {}", limits::MAX_SHARDS),
        ));
    }
    if req.tasks > jobs.max(1) {
        return Err(Error::input(
            "--tasks",
            "tasks",
            req.tasks,
            format!("at most one task per job (the plan has {jobs} jobs)"),
        ));
    }
    if !(1..=1024).contains(&req.cpus) {
        return Err(Error::input(
            "--cpus",
            "cpus",
            req.cpus,
            "CPUs per task from 1 to 1024",
        ));
    }
    for (flag, v) in [
        ("--mem", &req.mem),
        ("--time", &req.time),
        ("--partition", &req.partition),
    ] {
        if let Some(v) = v {
            let ok = !v.is_empty()
                && v.len() <= 64
                && v.chars()
                    .all(|c| c.is_ascii_alphanumeric() || "-:_.,".contains(c));
            if !ok {
                return Err(Error::input(
                    flag,
                    flag.trim_start_matches('-'),
                    v,
                    "a Slurm value of letters, digits and - : _ . , (e.g. 4G, 02:00:00)",
                ));
            }
        }
    }
    Ok(())
}

/// Refuse to replace a file at `path` that this command did not write.
fn refuse_foreign_script(path: &Path) -> Result<()> {
    match std::fs::read_to_string(path) {
        Err(_) => Ok(()),
        Ok(text) if text.starts_with("#!/usr/bin/env bash\n") && text.contains(MARK) => Ok(()),
        Ok(_) => Err(Error::output(
            path,
            "was not written by vbisweep slurm; move it away or use another --out",
        )),
    }
}

/// The scripts and what to tell the user.
#[derive(Debug)]
pub struct SlurmScripts {
    /// The job-array script.
    pub array: PathBuf,
    /// The merge script.
    pub merge: PathBuf,
    /// Jobs of each task.
    pub jobs_per_task: Vec<usize>,
    /// Share of the estimated work of each task.
    pub work_share: Vec<f64>,
    /// The time limit asked per task.
    pub time: String,
    /// The memory asked per task.
    pub mem: String,
}

/// Write `OUT/slurm/array.sbatch` and `OUT/slurm/merge.sbatch` for the sweep.
pub fn write_scripts(
    args: &SweepArgs,
    plan: &Plan,
    out: &Path,
    req: &SlurmRequest,
) -> Result<SlurmScripts> {
    check_request(req, plan.jobs.len())?;
    let bounds = shard_bounds(&plan.jobs, req.tasks);
    let total: f64 = plan
        .jobs
        .iter()
        .map(|j| j.cost)
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let work: Vec<f64> = bounds
        .windows(2)
        .map(|w| plan.jobs[w[0]..w[1]].iter().map(|j| j.cost).sum::<f64>())
        .collect();
    // The longest task, with the sampled speed on this machine, times 2 for a slower or busier
    // node, plus 10 minutes.
    // Sampled once, and only when no time is given.
    let per_unit = match req.time {
        None => seconds_per_unit(plan, 3).unwrap_or(1e-6),
        Some(_) => 1e-6,
    };
    let time = match &req.time {
        Some(t) => t.clone(),
        None => {
            let longest = work.iter().cloned().fold(0.0, f64::max);
            slurm_time(2.0 * longest * per_unit / req.cpus as f64 + 600.0)
        }
    };
    // The refinement rounds of a refined sweep run one after another in the follow-up job:
    // as much time as the whole grid on its CPUs (refinement adds a fraction of the grid's
    // jobs to each spectrum), twice over, plus 10 minutes.
    let follow_up_time = match &req.time {
        Some(t) => t.clone(),
        None => slurm_time(2.0 * total * per_unit / req.cpus as f64 + 600.0),
    };
    let mem = req
        .mem
        .clone()
        .unwrap_or_else(|| format!("{}M", 512 + 512 * req.cpus));
    let exe = std::env::current_exe().map_err(|e| Error::io("vbisweep", e))?;
    let sweep = absolute(&args.scenario.file)?;
    let out = absolute(out)?;
    let dir = out.join("slurm");
    std::fs::create_dir_all(&dir).map_err(|e| Error::io(&dir, e))?;
    let mut extra = String::new();
    for s in &args.scenario.set {
        extra.push_str(&format!(" --set {}", quote(s)));
    }
    for a in &args.axis {
        extra.push_str(&format!(" --axis {}", quote(a)));
    }
    for r in &args.refine {
        extra.push_str(&format!(" --refine {}", quote(r)));
    }
    if args.force {
        extra.push_str(" --force");
    }
    let partition = req
        .partition
        .as_ref()
        .map_or(String::new(), |p| format!("#SBATCH --partition={p}\n"));
    let n = req.tasks;
    let array_text = format!(
        "#!/usr/bin/env bash\n{MARK} for {sweep} ({jobs} jobs, {n} shards).\n\
         # Task K runs shard K/{n}; N is written here, so one task resubmitted alone\n\
         # (sbatch --array=K {array}) runs the same slice. A failed or killed task:\n\
         #   scontrol requeue JOBID_K     (it resumes from the chunks it finished)\n\
         # (not scancel first: a cancelled task fails the merge's afterok for good).\n\
         # Logs append (--open-mode=append), so a requeued task keeps its first log.\n\
         #SBATCH --job-name=vbisweep\n\
         #SBATCH --array=1-{n}\n\
         #SBATCH --cpus-per-task={cpus}\n\
         #SBATCH --mem={mem}\n\
         #SBATCH --time={time}\n\
         {partition}\
         #SBATCH --output={log}/task-%a.log\n\
         #SBATCH --open-mode=append\n\
         #SBATCH --requeue\n\
         set -euo pipefail\n\
         exec {exe} run {q_sweep} --out {q_out} --shard \"${{SLURM_ARRAY_TASK_ID}}/{n}\" \
         --threads {cpus} --chunk {chunk} --resume --quiet{extra}\n",
        sweep = sweep.display(),
        jobs = plan.jobs.len(),
        array = dir.join("array.sbatch").display(),
        cpus = req.cpus,
        log = dir.display(),
        exe = quote(&exe.display().to_string()),
        q_sweep = quote(&sweep.display().to_string()),
        q_out = quote(&out.display().to_string()),
        chunk = req.chunk,
    );
    let merge_text = if plan.spec.refined().is_some() {
        // A refined sweep: the follow-up job merges the shards of the coarse grid and runs
        // the refinement rounds, which compute jobs, so it gets a task's resources.
        format!(
            "#!/usr/bin/env bash\n{MARK}: merges the shards of the coarse grid of {out} once\n\
             # every array task has succeeded (submit it with --dependency=afterok:ARRAY_JOBID),\n\
             # then runs the refinement rounds around the peaks. Killed, it resumes when\n\
             # submitted again.\n\
             #SBATCH --job-name=vbisweep-refine\n\
             #SBATCH --cpus-per-task={cpus}\n\
             #SBATCH --mem={mem}\n\
             #SBATCH --time={follow_up_time}\n\
             {partition}\
             #SBATCH --output={log}/merge.log\n\
             #SBATCH --open-mode=append\n\
             set -euo pipefail\n\
             exec {exe} run {q_sweep} --out {q_out} --threads {cpus} --chunk {chunk} --resume \
             --quiet{extra}\n",
            out = out.display(),
            cpus = req.cpus,
            log = dir.display(),
            exe = quote(&exe.display().to_string()),
            q_sweep = quote(&sweep.display().to_string()),
            q_out = quote(&out.display().to_string()),
            chunk = req.chunk,
        )
    } else {
        format!(
            "#!/usr/bin/env bash\n{MARK}: merges the shards of {out} once every array task has\n\
             # succeeded (submit it with --dependency=afterok:ARRAY_JOBID).\n\
             #SBATCH --job-name=vbisweep-merge\n\
             #SBATCH --cpus-per-task=1\n\
             #SBATCH --mem=1G\n\
             #SBATCH --time=01:00:00\n\
             {partition}\
             #SBATCH --output={log}/merge.log\n\
             #SBATCH --open-mode=append\n\
             set -euo pipefail\n\
             exec {exe} merge {q_out}\n",
            out = out.display(),
            log = dir.display(),
            exe = quote(&exe.display().to_string()),
            q_out = quote(&out.display().to_string()),
        )
    };
    let array = dir.join("array.sbatch");
    let merge = dir.join("merge.sbatch");
    for (path, text) in [(&array, &array_text), (&merge, &merge_text)] {
        refuse_foreign_script(path)?;
        crate::output::write_bytes_atomic(path, text.as_bytes())?;
    }
    Ok(SlurmScripts {
        array,
        merge,
        jobs_per_task: bounds.windows(2).map(|w| w[1] - w[0]).collect(),
        work_share: work.iter().map(|w| w / total).collect(),
        time,
        mem,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_and_times() {
        assert_eq!(quote("a b"), "'a b'");
        assert_eq!(quote("it's"), "'it'\\''s'");
        assert_eq!(slurm_time(59.2), "00:01:00");
        assert_eq!(slurm_time(90061.0), "1-01:01:01");
    }
}
