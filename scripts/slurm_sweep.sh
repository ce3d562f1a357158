#!/usr/bin/env bash
# A hand-written Slurm job array for a vbisweep sweep, one shard per task. `vbisweep slurm`
# writes a ready one sized from the plan (and the merge job); this is the minimal form:
#   sbatch --array=1-N scripts/slurm_sweep.sh SWEEP.toml OUTDIR N
# Task K runs shard K/N, with N given here rather than taken from SLURM_ARRAY_TASK_COUNT, so
# one index resubmitted alone (sbatch --array=3 scripts/slurm_sweep.sh SWEEP.toml OUTDIR N)
# runs the same slice. A failed or killed task: `scontrol requeue JOBID_K` (not scancel first:
# a cancelled task fails an afterok dependency for good); with --resume it continues from the
# chunks it finished. When every task has finished: vbisweep merge OUTDIR
# One CPU and 2 GB by default, which any node offers; ask for more on the command line
# (sbatch --cpus-per-task=8 --mem=8G ...): the task uses as many worker threads as CPUs.
#SBATCH --job-name=vbisweep
#SBATCH --cpus-per-task=1
#SBATCH --mem=2G
#SBATCH --time=02:00:00
#SBATCH --open-mode=append
#SBATCH --requeue
set -euo pipefail
usage="usage: sbatch --array=1-N slurm_sweep.sh SWEEP.toml OUTDIR N"
sweep=${1:?$usage}
out=${2:?$usage}
n=${3:?$usage}
exec vbisweep run "$sweep" --out "$out" --shard "${SLURM_ARRAY_TASK_ID:?not in a job array}/$n" \
    --threads "${SLURM_CPUS_PER_TASK:-1}" --resume --quiet
