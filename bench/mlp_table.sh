#!/usr/bin/env bash
# The MLP-against-linear table of docs/results/mlp.md from the runs' progress.csv: the final evaluation
# return (eval_return_mean of the last row that has one) per seed, and the median over the seeds.
#
# Usage: bench/mlp_table.sh [BEYOND] [STUDY]
#   BEYOND  the queue's directory of the MLP runs and the Hopper-v2 linear runs (default /work/runs/beyond):
#           hc/mlp-SEED, hopper/mlp-SEED, hopper/linear-SEED
#   STUDY   the directory of the HalfCheetah-v2 linear Vanilla ES runs hc/es-SEED (default /work/runs/study)
# A run that has not finished (no RUNS/NAME/done) is shown with its timesteps so far and left out of the
# median. A second table gives the median over the seeds of the last evaluation at or before 2.5e6, 5e6 and
# 7.5e6 timesteps and of the final one (runs that have reached that point).
set -euo pipefail
beyond=${1:-/work/runs/beyond}
study=${2:-/work/runs/study}
seeds=(2016 2017 2018)

# Prints "RETURN TIMESTEPS DONE" of the run in $1 ("- 0 no" if it has no evaluation yet).
final() {
  local dir=$1 done=no
  [[ -e $dir/done ]] && done=yes
  if [[ ! -f $dir/progress.csv ]]; then
    echo "- 0 $done"
    return
  fi
  awk -F, -v done="$done" 'NR > 1 && $5 != "" { r = $5; t = $2 } END { if (r == "") print "- 0", done;
    else printf "%.1f %d %s\n", r, t, done }' "$dir/progress.csv"
}

# Prints the median of its arguments (nothing if none).
median() {
  [[ $# -eq 0 ]] && return
  printf '%s\n' "$@" | sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) printf "%.1f", v[(NR + 1) / 2];
    else printf "%.1f", (v[NR / 2] + v[NR / 2 + 1]) / 2 }'
}

row() {
  local task=$1 policy=$2 base=$3 cells="" finished=()
  local s r t d
  for s in "${seeds[@]}"; do
    read -r r t d < <(final "$base-$s")
    if [[ $d == yes ]]; then
      cells+=" $r |"
      finished+=("$r")
    elif [[ $r == - ]]; then
      cells+=" (not started) |"
    else
      cells+=" ($r at $t steps, running) |"
    fi
  done
  local m
  m=$(median "${finished[@]+"${finished[@]}"}")
  echo "| $task | $policy |$cells ${m:--} (${#finished[@]} of ${#seeds[@]}) |"
}

echo "| task | policy | seed 2016 | seed 2017 | seed 2018 | median (finished runs) |"
echo "|---|---|---|---|---|---|"
row HalfCheetah-v2 "linear" "$study/hc/es"
row HalfCheetah-v2 "MLP 64, 64" "$beyond/hc/mlp"
row Hopper-v2 "linear" "$beyond/hopper/linear"
row Hopper-v2 "MLP 64, 64" "$beyond/hopper/mlp"

# Prints the eval_return_mean of the last evaluation at or before $2 timesteps in run $1 (nothing if none).
at_or_before() {
  [[ -f $1/progress.csv ]] || return 0
  awk -F, -v limit="$2" 'NR > 1 && $5 != "" && $2 <= limit { r = $5 } NR > 1 && $2 > limit { past = 1 }
    END { if (r != "" && past) printf "%.1f\n", r }' "$1/progress.csv"
}

curve_row() {
  local task=$1 policy=$2 base=$3 cells="" point s v
  for point in 2500000 5000000 7500000; do
    local values=()
    for s in "${seeds[@]}"; do
      v=$(at_or_before "$base-$s" "$point")
      [[ -n $v ]] && values+=("$v")
    done
    local m
    m=$(median "${values[@]+"${values[@]}"}")
    cells+=" ${m:--} (${#values[@]}) |"
  done
  local finals=() r t d
  for s in "${seeds[@]}"; do
    read -r r t d < <(final "$base-$s")
    [[ $d == yes ]] && finals+=("$r")
  done
  local m
  m=$(median "${finals[@]+"${finals[@]}"}")
  echo "| $task | $policy |$cells ${m:--} (${#finals[@]}) |"
}

echo
echo "| task | policy | 2.5e6 steps | 5e6 | 7.5e6 | final (1e7) |"
echo "|---|---|---|---|---|---|"
curve_row HalfCheetah-v2 "linear" "$study/hc/es"
curve_row HalfCheetah-v2 "MLP 64, 64" "$beyond/hc/mlp"
curve_row Hopper-v2 "linear" "$beyond/hopper/linear"
curve_row Hopper-v2 "MLP 64, 64" "$beyond/hopper/mlp"
