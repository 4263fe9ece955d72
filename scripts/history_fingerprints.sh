#!/usr/bin/env bash
# Prints an md5 per fixed-seed run of `sges run` and `sges train`, over every history column but the timing
# ones, so that two builds can be compared: a change that keeps behaviour prints the same lines.
# Usage: scripts/history_fingerprints.sh [SGES_BINARY] [WORK_DIR]   (default build/apps/sges/sges, a temp dir)
set -euo pipefail
sges=${1:-build/apps/sges/sges}
work=${2:-$(mktemp -d)}
mkdir -p "$work"

# Drops the named columns (by header name) from a CSV and prints the md5 of what is left.
fingerprint() {
  local file=$1; shift
  awk -F, -v drop="$*" 'BEGIN { n = split(drop, d, " "); for (i = 1; i <= n; ++i) skip[d[i]] = 1 }
    NR == 1 { for (i = 1; i <= NF; ++i) keep[i] = !(($i) in skip) }
    { line = ""; for (i = 1; i <= NF; ++i) if (keep[i]) line = line (line == "" ? "" : ",") $i; print line }' \
    "$file" | md5sum | cut -c1-12
}

for algo in sges es ges asebo cmaes sep-cmaes; do
  for func in sphere rastrigin; do
    dir=$work/run-$algo-$func
    "$sges" run --algo "$algo" --func "$func" --seed 2016 --budget 20000 --out "$dir" --force > /dev/null
    echo "run $algo $func $(fingerprint "$dir/history.csv" seconds)"
  done
done
if "$sges" train --help > /dev/null 2>&1; then
  for algo in sges es ges; do
    dir=$work/train-$algo-swimmer
    "$sges" train --env Swimmer-v2 --algo "$algo" --preset paper --seed 2016 --iterations 30 --out "$dir" \
      --force --quiet > /dev/null
    echo "train $algo Swimmer-v2 $(fingerprint "$dir/progress.csv" seconds steps_per_second)"
  done
  for algo in sges es; do
    dir=$work/train-$algo-cheetah
    "$sges" train --env HalfCheetah-v2 --algo "$algo" --preset paper --seed 2016 --iterations 30 \
      --eval-every 10 --eval-episodes 3 --out "$dir" --force --quiet > /dev/null
    echo "train $algo HalfCheetah-v2 $(fingerprint "$dir/progress.csv" seconds steps_per_second)"
  done
fi
