#!/usr/bin/env bash
# What checkpoints cost a run: a 10,000-iteration `sges run` (SGES, Sphere, n = 100, P = 10) without
# checkpoints and with one every 100, 10 and 1 iterations, the median of REPEATS runs each, side by side.
# A checkpoint holds the state and counters, not the history, so its cost is the same at every iteration:
# the total grows linearly with the number of checkpoints, and the last column is that cost per checkpoint.
# Usage: bench/checkpoint_overhead.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
sges=${1:-build}/apps/sges/sges
repeats=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seconds() {  # wall seconds of one run with --checkpoint-every $1
  local start end
  start=$(date +%s.%N)
  "$sges" run --algo sges --func sphere --dim 100 --pop 10 --k 5 --budget 2e5 --seed 1 --out "$work/run" \
    --force --checkpoint-every "$1" > /dev/null
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" 'BEGIN { print b - a }'
}
median() { sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
declare -A t
for every in 0 100 10 1; do
  t[$every]=$(for ((r = 0; r < repeats; ++r)); do seconds "$every"; done | median)
done
printf '%-18s %10s %8s %16s\n' "checkpoint-every" "seconds" "ratio" "ms/checkpoint"
for every in 0 100 10 1; do
  n=$((every > 0 ? 10000 / every : 0))
  awk -v e="$every" -v t="${t[$every]}" -v t0="${t[0]}" -v n="$n" \
    'BEGIN { printf "%-18s %10.3f %8.2f %16.3f\n", e, t, t / t0, (n > 0 ? (t - t0) * 1000 / n : 0) }'
done
