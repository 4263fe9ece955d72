#!/usr/bin/env bash
# Success rate of CMA-ES without restarts, IPOP-CMA-ES and BIPOP-CMA-ES on Rastrigin: over SEEDS seeds at
# n = 10 and n = 20, the share of runs whose best value is below 1e-8 within 1e5 n evaluations
# (docs/results/restarts.md). Every run is `sges run --algo cmaes --func rastrigin` from sges's start
# theta0 ~ N(0, I_n) with sigma0 = 2 and CMA-ES's default lambda = 4 + floor(3 ln n), stopped early once
# the iterate's loss is at or below 1e-9 (a success either way). "ipop-spread4" restarts from
# x0 + U[-4, 4]^n instead of x0.
# Usage: bench/restarts_success.sh [SGES_BINARY] [OUT_DIR] [SEEDS]
#   prints one CSV line per run (n,variant,seed,best,evaluations,runs,final_population) to OUT_DIR/runs.csv
#   and a Markdown table of the success rates.
set -euo pipefail
sges=${1:-build/apps/sges/sges}
out=${2:-$(mktemp -d)}
seeds=${3:-20}
mkdir -p "$out"
csv=$out/runs.csv
echo "n,variant,seed,best,evaluations,runs,final_population" > "$csv"

for n in 10 20; do
  lambda=$(awk -v n="$n" 'BEGIN { printf "%d", 4 + int(3 * log(n)) }')
  budget=$((100000 * n))
  for variant in none ipop bipop ipop-spread4; do
    case $variant in
      none) flags=() ;;
      ipop) flags=(--restarts ipop) ;;
      bipop) flags=(--restarts bipop) ;;
      ipop-spread4) flags=(--restarts ipop --restart-spread 4) ;;
    esac
    for seed in $(seq 1 "$seeds"); do
      line=$("$sges" run --algo cmaes --func rastrigin --dim "$n" --lambda "$lambda" --sigma 2 \
        --budget "$budget" --seed "$seed" --target 1e-9 "${flags[@]}" --out "$out/$variant-$n-$seed" --force)
      best=$(sed -n 's/.* best=\([^ ]*\) .*/\1/p' <<< "$line" | head -1)
      evals=$(sed -n 's/.* evaluations=\([0-9]*\) .*/\1/p' <<< "$line" | head -1)
      runs=$(sed -n 's/.*: \([0-9]*\) runs, populations \(.*\)/\1/p' <<< "$line")
      pops=$(sed -n 's/.* runs, populations \(.*\)/\1/p' <<< "$line")
      echo "$n,$variant,$seed,$best,$evals,${runs:-1},${pops##*,}" >> "$csv"
    done
  done
done

echo "| n | lambda_def | budget | variant | successes (best < 1e-8) | median evaluations of the successes |" \
  "median runs | largest final lambda of a success |"
echo "|---|---|---|---|---|---|---|---|"
awk -F, 'NR > 1 {
    key = $1 "," $2
    if (!(key in total)) name[++k] = key
    total[key]++; runs[key, total[key]] = ($6 == "" ? 1 : $6)
    if ($4 + 0 < 1e-8) { ok[key]++; ev[key, ok[key]] = $5; if ($7 + 0 > pop[key]) pop[key] = $7 + 0 }
  }
  function median(a, key, m,   i, j, t, v) {
    for (i = 1; i <= m; ++i) v[i] = a[key, i] + 0
    for (i = 2; i <= m; ++i) for (j = i; j > 1 && v[j - 1] > v[j]; --j) { t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
    return m == 0 ? "-" : (m % 2 ? v[(m + 1) / 2] : (v[m / 2] + v[m / 2 + 1]) / 2)
  }
  END {
    for (i = 1; i <= k; ++i) {
      key = name[i]; split(key, p, ",")
      lam = 4 + int(3 * log(p[1]))
      printf "| %d | %d | %d | %s | %d / %d | %s | %s | %s |\n", p[1], lam, 100000 * p[1], p[2], ok[key] + 0,
             total[key], median(ev, key, ok[key] + 0), median(runs, key, total[key]), pop[key] ? pop[key] : "-"
    }
  }' "$csv"
