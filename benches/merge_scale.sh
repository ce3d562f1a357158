#!/usr/bin/env bash
# Scale-out figures: plan time and memory of a 1,000,000-job sweep, the sweep run as 4 shards
# (two at a time), and the merge's wall time and peak memory (max RSS); the merged tables are
# compared with nothing (an unsharded run of 10^6 jobs is the same work again), but their row
# counts are checked. Usage: bash benches/merge_scale.sh [path/to/vbisweep]
# (default: a release build). Needs about 1 GB of disk in $TMPDIR.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${1:-}" ]; then bin=$(realpath "$1"); else cargo build --release --quiet; bin=target/release/vbisweep; fi
sweep=benches/sweeps/scale_1m.toml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
timed() { # label, command...: prints "label: wall s, max RSS MB"
  local label=$1; shift
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log"; return 1; }
  read -r wall rss < <(tail -n 1 "$tmp/time")
  echo "$label: ${wall} s wall, max RSS $((rss / 1024)) MB"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
timed "plan, 1,000,000 jobs (with 1 sample job)" "$bin" plan "$sweep" --samples 1
for pair in "1 2" "3 4"; do
  for k in $pair; do
    /usr/bin/time -f "%e %M" -o "$tmp/time-$k" "$bin" run "$sweep" --out "$tmp/out" \
      --shard "$k/4" --threads 1 --chunk 4096 --quiet >"$tmp/run-$k" 2>&1 &
  done
  wait
done
for k in 1 2 3 4; do
  # A failed command makes time(1) write a first line "Command exited with ...".
  read -r wall rss < <(tail -n 1 "$tmp/time-$k")
  echo "shard $k/4: ${wall} s wall, max RSS $((rss / 1024)) MB; $(cat "$tmp/run-$k")"
done
echo "files in the folder: $(find "$tmp/out" -type f | wc -l), $(du -sh "$tmp/out" | cut -f1)"
timed "merge, 4 shards, 1,000,000 jobs" "$bin" merge "$tmp/out"
python3 - "$tmp/out" <<'PY'
import sys, pyarrow.parquet as pq
for t in ["jobs", "bridge"]:
    f = pq.ParquetFile(f"{sys.argv[1]}/{t}.parquet")
    print(f"{t}.parquet: {f.metadata.num_rows} rows in {f.metadata.num_row_groups} row groups")
PY
