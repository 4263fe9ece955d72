#!/usr/bin/env bash
# What checkpoints cost a run: a 10,000-iteration `sges run` (SGES, Sphere, n = 100, P = 10) without
# checkpoints and with one every 100, 10 and 1 iterations, the median of REPEATS runs each, side by side.
# The runs are interleaved (one of each setting per round), so that a load that comes and goes on a shared
# machine falls on every setting alike. A checkpoint is written in the background, as fast as the disk
# allows (one that falls due while the writer is busy waits for it); the last column lists every run's time.
# Usage: bench/checkpoint_overhead.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
sges=${1:-build}/apps/sges/sges
repeats=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
settings=(0 100 10 1)
run() {  # prints the wall seconds of one run with --checkpoint-every $1, and the checkpoints it wrote
  local start end
  start=$(date +%s.%N)
  "$sges" run --algo sges --func sphere --dim 100 --pop 10 --k 5 --budget 2e5 --seed 1 --out "$work/run" \
    --force --checkpoint-every "$1" > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { printf "%.4f", b - a }'
}
declare -A times
for ((r = 0; r < repeats; ++r)); do
  for every in "${settings[@]}"; do times[$every]+="$(run "$every") "; done
done
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
t0=$(echo "${times[0]}" | median)
printf '%-18s %10s %8s   %s\n' "checkpoint-every" "seconds" "ratio" "all runs (s)"
for every in "${settings[@]}"; do
  t=$(echo "${times[$every]}" | median)
  awk -v e="$every" -v t="$t" -v t0="$t0" -v all="${times[$every]}" \
    'BEGIN { printf "%-18s %10.3f %8.2f   %s\n", e, t, t / t0, all }'
done
