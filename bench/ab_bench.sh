#!/usr/bin/env bash
# Compares two builds on the paper's black-box benchmarks by running them in turn (A B, B A, A B, ...),
# ROUNDS times, so that both see the same states of a machine whose speed drifts over minutes (one run of
# each build, minutes apart, can differ by 10-20% with no code change). Prints each round's ratio to the
# floor for A and B, the median of each side, the median of the per-round B / A and how many rounds B was
# the faster.
#
#   bench/ab_bench.sh BUILD_A BUILD_B [ROUNDS] [FILTER]
#
# FILTER is a benchmark regex (default 'BM_GuidedEs/'); benchmarks of sges_core_bench (BM_Floor,
# BM_VanillaEs, BM_Sges, ...) and of sges_baselines_bench (BM_GuidedEs, BM_Asebo, ...) are both searched.
# Example: bench/ab_bench.sh /tmp/old/build build 6 'BM_Sges/1'
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
a=$1; b=$2; rounds=${3:-6}; filter=${4:-BM_GuidedEs/}
for build in "$a" "$b"; do
  for prog in sges_core_bench sges_baselines_bench; do
    if [[ ! -x "$build/bench/$prog" ]]; then
      echo "ab_bench.sh: $build/bench/$prog is missing (build the bench targets first)" >&2
      exit 1
    fi
  done
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$rounds"); do
  order="A B"
  (( i % 2 == 0 )) && order="B A"  # which side goes first alternates, so that neither always follows the other
  for side in $order; do
    build=$a; [[ $side == B ]] && build=$b
    for prog in sges_core_bench sges_baselines_bench; do
      "$build/bench/$prog" --benchmark_filter="$filter" --benchmark_repetitions=3 \
        --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$out/$side-$i-$prog.json"
    done
  done
done
python3 - "$out" "$rounds" "$a" "$b" <<'PY'
import json, statistics, sys
out, rounds, a, b = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
def ratios(side, i):
    r = {}
    for prog in ("sges_core_bench", "sges_baselines_bench"):
        try:
            data = json.load(open(f"{out}/{side}-{i}-{prog}.json"))
        except (OSError, ValueError):
            continue
        for bm in data.get("benchmarks", []):
            if bm.get("aggregate_name") == "median" and "ratio_to_floor" in bm:
                r[bm["run_name"].replace("/manual_time", "")] = bm["ratio_to_floor"]
    return r
per = [(ratios("A", i), ratios("B", i)) for i in range(1, rounds + 1)]
names = sorted(set().union(*[set(x) & set(y) for x, y in per]))
if not names:
    sys.exit("ab_bench.sh: no benchmark with a ratio to the floor matched the filter in both builds")
print(f"A = {a}\nB = {b}")
for name in names:
    pairs = [(x[name], y[name]) for x, y in per if name in x and name in y]
    print(f"\n{name}: ratio to the floor, round by round (A / B)")
    for k, (x, y) in enumerate(pairs, 1):
        print(f"  {k:2d}  {x:6.2f} / {y:6.2f}")
    ma, mb = statistics.median(p[0] for p in pairs), statistics.median(p[1] for p in pairs)
    rel = statistics.median(y / x for x, y in pairs)
    faster = sum(y < x for x, y in pairs)
    print(f"  median A {ma:.2f}, median B {mb:.2f}; median of B / A {rel:.3f}; B faster in {faster} of {len(pairs)}")
PY
