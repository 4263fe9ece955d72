#!/usr/bin/env bash
# The main job of `make demo`: the paper's black-box study (IJCAI-20, section 5.1) in one command.
#
# `sges compare` on Sphere, Rosenbrock, Rastrigin and Lunacek at the paper's n = 1000 and full budget of 1e5
# evaluations per run, with Vanilla ES, Guided ES, SGES, ASEBO and CMA-ES (those this build registers), on
# seeds 2016..2018 (the paper uses 2016..2020: docs/blackbox.md has that grid). The learning rate of every
# ES-family algorithm is chosen per function from eta_ref in {0.5, 0.1, 0.01, 0.001} (eta = eta_ref / n) on
# seed 2016. 126 runs, about 3 min 30 s of CPU: measured 1 min 18 s on 2 idle cores (2026-12-16) and 4 min
# 21 s on 2 cores shared with other jobs (load average 5, 2026-12-15). Most of it is the 12 CMA-ES runs (9-28 s each).
# SGES_DEMO_BUDGET, SGES_DEMO_DIM and SGES_DEMO_SEEDS shrink it for a quicker look.
set -euo pipefail
build=${1:-build}
sges="$build/apps/sges/sges"
out=${SGES_DEMO_OUT:-out/demo}
budget=${SGES_DEMO_BUDGET:-1e5}
dim=${SGES_DEMO_DIM:-1000}
seeds=${SGES_DEMO_SEEDS:-2016..2018}

registered=$("$sges" list | awk '/^algorithms/ { on = 1; next } /^[^ ]/ { on = 0 } on { print $1 }')
algos=""
for algo in es ges sges asebo cmaes; do
  if grep -qx "$algo" <<<"$registered"; then
    algos="${algos:+$algos,}$algo"
  else
    echo "demo: '$algo' is not in this build's registry; comparing without it" >&2
  fi
done

args=(--funcs sphere,rosenbrock,rastrigin,lunacek --algos "$algos" --seeds "$seeds" --budget "$budget"
  --dim "$dim" --threads "$(nproc)")
# An interrupted demo (Ctrl-C, or killed) goes on from its saved runs if its settings are the same.
fresh=1
if [ -f "$out/compare.json" ] && grep -Eq '"status": "(running|interrupted)"' "$out/compare.json"; then
  echo "demo: continuing the interrupted comparison in $out" >&2
  status=0
  "$sges" compare "${args[@]}" --resume "$out" || status=$?
  if [ "$status" -eq 2 ]; then
    echo "demo: it was started with other settings: starting over" >&2
  elif [ "$status" -ne 0 ]; then
    exit "$status"
  else
    fresh=0
  fi
fi
if [ "$fresh" -eq 1 ]; then
  "$sges" compare "${args[@]}" --out "$out" --force
fi
echo "demo: report in $out/report.md (figures in $out/figures/, tables $out/summary.csv and $out/lr_selection.csv)"
