#!/usr/bin/env bash
# Slurm job array for a vbisweep sweep: each array task runs one shard.
#   sbatch --array=0-7 scripts/slurm_sweep.sh SWEEP.toml OUTDIR
# vbisweep reads SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT and runs
# shard (ID - MIN + 1) of COUNT into OUTDIR/jobs.shard-K-of-N.parquet. When every task has
# finished: vbisweep merge OUTDIR
#SBATCH --job-name=vbisweep
#SBATCH --cpus-per-task=8
#SBATCH --mem=4G
#SBATCH --time=02:00:00
set -euo pipefail
sweep=${1:?usage: slurm_sweep.sh SWEEP.toml OUTDIR}
out=${2:?usage: slurm_sweep.sh SWEEP.toml OUTDIR}
# --resume makes a requeued task continue where it stopped.
exec vbisweep run "$sweep" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-0}" --resume --quiet
