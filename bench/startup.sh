#!/usr/bin/env bash
# What a run costs before it optimises: the wall time and peak memory of a one-iteration `sges run` (SGES,
# Sphere, P = 50) at n = 100, 200 and 1000, with the default noise table (sized to n) and with the 2^24-entry
# table that was the default before, the median of REPEATS runs each, interleaved; then the library's own
# time to the first iteration (bench/startup_bench.cc), which leaves out process start and output files.
# Usage: bench/startup.sh [BUILD_DIR] [REPEATS]
set -euo pipefail
build=${1:-build}
repeats=${2:-5}
sges=$build/apps/sges/sges
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
median() { tr ' ' '\n' | grep . | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }'; }
printf '%-6s %-10s %12s %14s\n' "n" "table" "wall (ms)" "peak RSS (MiB)"
for n in 100 200 1000; do
  declare -A wall=() rss=()
  for ((r = 0; r < repeats; ++r)); do
    for table in default 16777216; do
      extra=()
      [[ $table != default ]] && extra=(--noise-table "$table")
      /usr/bin/time -f '%e %M' -o "$work/time" "$sges" run --algo sges --func sphere --dim "$n" --pop 50 \
        --k 20 --max-iterations 1 --seed 2016 --out "$work/run" --force "${extra[@]}" > /dev/null
      read -r seconds kib < "$work/time"
      wall[$table]+="$(awk -v s="$seconds" 'BEGIN { printf "%.0f", 1000 * s }') "
      rss[$table]+="$(awk -v k="$kib" 'BEGIN { printf "%.1f", k / 1024 }') "
    done
  done
  for table in default 16777216; do
    printf '%-6s %-10s %12s %14s\n' "$n" "$table" "$(echo "${wall[$table]}" | median)" \
      "$(echo "${rss[$table]}" | median)"
  done
done
echo
echo "library: MakeSges + one iteration (table_entries 0: sized to n)"
"$build/bench/sges_startup_bench" --benchmark_repetitions="$repeats" --benchmark_report_aggregates_only=true \
  2> /dev/null | grep -E '^(Benchmark|-|BM_.*_median)'
