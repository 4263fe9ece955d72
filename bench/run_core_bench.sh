#!/usr/bin/env bash
# The performance targets of the black-box setting, measured in several processes (the machine's memory
# bandwidth varies from process to process): prints each benchmark's ratio to the floor per process and
# their median. Usage: bench/run_core_bench.sh [BUILD_DIR] [PROCESSES]
set -euo pipefail
build=${1:-build}; procs=${2:-3}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
for i in $(seq "$procs"); do
  "$build/bench/sges_core_bench" --benchmark_filter='BM_(Floor|VanillaEs|Sges)/' --benchmark_repetitions=5 \
    --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$out/core-$i.json"
  "$build/bench/sges_baselines_bench" --benchmark_filter='BM_(GuidedEs|Asebo)/' --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=json 2>/dev/null >"$out/base-$i.json"
done
python3 - "$out" <<'PY'
import glob, json, statistics, sys
ratios, times, order = {}, {}, []
for path in sorted(glob.glob(sys.argv[1] + "/core-*.json")) + sorted(glob.glob(sys.argv[1] + "/base-*.json")):
    for b in json.load(open(path))["benchmarks"]:
        if b.get("aggregate_name") != "median":
            continue
        name = b["run_name"].replace("/manual_time", "")
        if name not in ratios:
            order.append(name)
        ratios.setdefault(name, []).append(b["ratio_to_floor"])
        times.setdefault(name, []).append(b["real_time"])
print(f"{'benchmark':<16} {'ratio to floor, per process':<30} {'median ratio':>12} {'median ms':>10}")
for name in order:
    per = " ".join(f"{r:.2f}" for r in ratios[name])
    print(f"{name:<16} {per:<30} {statistics.median(ratios[name]):>12.2f} {statistics.median(times[name]):>10.1f}")
PY
