#!/usr/bin/env bash
# Whole-sweep figures: wall time of 10,000 Sec. 4.1 moving-force jobs on 1 and 2 threads
# (speed-up), and the peak memory (max RSS) of a 100,000-job run.
# Usage: bash benches/sweep_wall.sh [--skip-100k]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/vbisweep
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
measure() { # threads sweep label
  /usr/bin/time -f "%e %M" -o "$tmp/time" "$bin" run "$2" --out "$tmp/$3" --threads "$1" --quiet >/dev/null
  read -r wall rss <"$tmp/time"
  echo "$wall $rss"
}
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
read -r w1 m1 < <(measure 1 benches/sweeps/sec41_10k.toml t1)
read -r w2 m2 < <(measure 2 benches/sweeps/sec41_10k.toml t2)
cmp "$tmp/t1/jobs.parquet" "$tmp/t2/jobs.parquet" && cmp "$tmp/t1/bridge.parquet" "$tmp/t2/bridge.parquet"
echo "10,000 jobs, 1 thread : ${w1} s wall, max RSS $((m1 / 1024)) MB"
echo "10,000 jobs, 2 threads: ${w2} s wall, max RSS $((m2 / 1024)) MB"
python3 -c "print(f'speed-up 1 -> 2 threads: {$w1/$w2:.2f}')"
if [ "${1:-}" != "--skip-100k" ]; then
  read -r w3 m3 < <(measure 2 benches/sweeps/sec41_100k.toml t3)
  echo "100,000 jobs, 2 threads: ${w3} s wall, max RSS $((m3 / 1024)) MB"
fi
