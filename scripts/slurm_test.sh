#!/usr/bin/env bash
# The job-array workflow on a real Slurm (one node on 127.0.0.1, scripts/slurm_local.sh): a
# shipped sweep as a 4-task array written by `vbisweep slurm`, one task requeued while it
# runs, the dependent merge job, and the merged tables compared byte for byte with an
# unsharded run. Needs root (it installs slurm-wlm and munge from Debian's packages and starts
# the daemons by hand); .ci/run calls it, `cargo test` does not.
#
#   bash scripts/slurm_test.sh [path/to/vbisweep]     (default: target/debug/vbisweep)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
bin=$(realpath "${1:-target/debug/vbisweep}")
[[ -x $bin ]] || { echo "slurm test: no vbisweep binary at $bin (build it first)" >&2; exit 2; }
# A shipped sweep, at a finer step so that each task runs for a few seconds.
sweep=$root/sweeps/sec41_speed_radius.toml
set_args=(--set solver.dt_s=0.0002)
work=$(mktemp -d /tmp/vbisweep-slurm-test.XXXXXX)
out=$work/sharded
# Four one-CPU tasks at once on this node, whatever its core count.
export VBISWEEP_SLURM_CPUS=4
# shellcheck source=scripts/slurm_local.sh
source "$root/scripts/slurm_local.sh"
trap 'slurm_local_down >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

fail() { echo "slurm test: FAIL: $*" >&2; squeue 2>/dev/null || true; exit 1; }
# Wait until `squeue` lists nothing for job $1 (an array: all its tasks), at most $2 s.
wait_gone() {
    local deadline=$((SECONDS + $2))
    while [[ -n $(squeue -h -j "$1" -o %i 2>/dev/null) ]]; do
        ((SECONDS < deadline)) || fail "job $1 still queued after $2 s"
        sleep 0.5
    done
}
# The last state jobcomp recorded for array task $1_$2.
task_state() {
    grep -E "ArrayJobId=$1 ArrayTaskId=$2 " "$VBISWEEP_SLURM_JOBCOMP" | tail -n 1 |
        grep -o 'JobState=[A-Z]*' | cut -d= -f2
}

t0=$SECONDS
slurm_local_up
echo "slurm test: cluster up in $((SECONDS - t0)) s"

echo "slurm test: reference (unsharded) run"
"$bin" run "$sweep" --out "$work/reference" --chunk 16 --quiet "${set_args[@]}"

"$bin" slurm "$sweep" --out "$out" --tasks 4 --cpus 1 --chunk 16 "${set_args[@]}"
t1=$SECONDS
jid=$(sbatch --parsable "$out/slurm/array.sbatch") || fail "sbatch of the array"
mid=$(sbatch --parsable --dependency=afterok:"$jid" "$out/slurm/merge.sbatch") ||
    fail "sbatch of the merge"
echo "slurm test: array job $jid, merge job $mid"

# Requeue task 2 once it has finished a chunk and is still running: it is stopped (SIGTERM) and
# starts again, resuming from its parts.
deadline=$((SECONDS + 120))
until compgen -G "$out/parts.shard-2-of-4/chunk-*.json" >/dev/null; do
    ((SECONDS < deadline)) || fail "task 2 wrote no chunk in 120 s"
    sleep 0.1
done
[[ $(squeue -h -j "${jid}_2" -o %T) == RUNNING ]] || fail "task 2 ended before it could be requeued"
done_before=$(compgen -G "$out/parts.shard-2-of-4/chunk-*.json" | wc -l)
scontrol requeue "${jid}_2"
echo "slurm test: requeued task ${jid}_2 after $done_before chunk(s)"

wait_gone "$jid" 600
wait_gone "$mid" 300
echo "slurm test: array and merge done in $((SECONDS - t1)) s"

for k in 1 2 3 4; do
    state=$(task_state "$jid" "$k")
    [[ $state == COMPLETED ]] || fail "task $k ended $state"
    jobs=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['jobs_in_this_output'])" \
        "$out/manifest.shard-$k-of-4.json")
    echo "slurm test: task $k COMPLETED, $jobs jobs"
done
grep -q 'resumed' "$out/slurm/task-2.log" || fail "no summary in task 2's log"
runs=$(grep -c ' jobs (' "$out/slurm/task-2.log" || true)
resumed=$(grep -o '[0-9]* resumed' "$out/slurm/task-2.log" | tail -n 1)
echo "slurm test: task 2 log: $runs completed run(s), last one with $resumed"
[[ ${resumed%% *} -gt 0 ]] || fail "the requeued task resumed nothing"
grep -qE "^JobId=$mid .*JobState=COMPLETED" "$VBISWEEP_SLURM_JOBCOMP" ||
    fail "the merge job did not complete: $(cat "$out/slurm/merge.log" 2>/dev/null)"
for t in jobs bridge vehicles; do
    cmp "$work/reference/$t.parquet" "$out/$t.parquet" || fail "$t.parquet differs from the unsharded run"
done
echo "slurm test: merged jobs, bridge and vehicles tables are byte-identical to the unsharded run"

# One index resubmitted alone runs the same slice (3 of 4, not a one-task array): here a
# finished shard, so it verifies its tables and computes nothing.
rid=$(sbatch --parsable --array=3 "$out/slurm/array.sbatch") || fail "sbatch --array=3"
wait_gone "$rid" 120
line=$(grep ' jobs (' "$out/slurm/task-3.log" | tail -n 1)
jobs3=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['jobs_in_this_output'])" \
    "$out/manifest.shard-3-of-4.json")
[[ $line == "$jobs3 jobs (0 computed, $jobs3 resumed)"* ]] || fail "resubmitted task 3: $line"
echo "slurm test: task 3 resubmitted alone: $line"

# A refined sweep: the array computes the coarse grid, the follow-up job merges it and runs
# the refinement rounds; its tables equal those of one unsharded refined run.
refine_args=(--refine "train.speed_kmh=impact_factor_vertical,impact_factor_radial:0.25")
"$bin" run "$sweep" --out "$work/refined-reference" --chunk 16 --quiet "${refine_args[@]}"
rout=$work/refined
"$bin" slurm "$sweep" --out "$rout" --tasks 2 --cpus 1 --chunk 16 "${refine_args[@]}"
grep -q -- '--refine' "$rout/slurm/merge.sbatch" || fail "the follow-up job does not refine"
rjid=$(sbatch --parsable "$rout/slurm/array.sbatch") || fail "sbatch of the refined array"
rmid=$(sbatch --parsable --dependency=afterok:"$rjid" "$rout/slurm/merge.sbatch") ||
    fail "sbatch of the refinement job"
wait_gone "$rjid" 600
wait_gone "$rmid" 600
grep -qE "^JobId=$rmid .*JobState=COMPLETED" "$VBISWEEP_SLURM_JOBCOMP" ||
    fail "the refinement job did not complete: $(cat "$rout/slurm/merge.log" 2>/dev/null)"
for t in jobs bridge vehicles; do
    cmp "$work/refined-reference/$t.parquet" "$rout/$t.parquet" ||
        fail "refined $t.parquet differs from the unsharded refined run"
done
rjobs=$(python3 -c "import json,sys; m=json.load(open(sys.argv[1])); print(m['jobs_per_round'])" \
    "$rout/manifest.json")
echo "slurm test: refined sweep on 2 tasks and a follow-up job, jobs per round $rjobs, tables byte-identical"
trap - EXIT
slurm_local_down
rm -rf "$work"
echo "slurm test: passed in $((SECONDS - t0)) s"
echo "slurm: 1 passed, 0 failed"
