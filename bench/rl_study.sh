#!/usr/bin/env bash
# The RL study of docs/rl_results.md as a resumable queue of `sges train` runs, two at a time.
#
# Usage:
#   bench/rl_study.sh plan [GROUP...] > RUNS/jobs.txt   write the study's runs, one line each
#   bench/rl_study.sh run RUNS [WORKERS]                run RUNS/jobs.txt, WORKERS at a time (default 2)
#   bench/rl_study.sh status RUNS                       say which runs are done, running or waiting
#
# Groups: table (HalfCheetah-v2, five algorithms x five seeds), ablation (the authors' code's choices one at
# a time), fig4 (fixed alpha against adaptive alpha), ant (Ant-v2 under the authors' broken command and the
# missing Vanilla ES seed), swimmer (the authors' Swimmer sampler). No group: all of them.
#
# A line of jobs.txt is `NAME sges train ARGS...`; the first word after NAME is the binary ($SGES at plan
# time, default build/apps/sges/sges). `run` gives each run --out RUNS/NAME, one thread and a checkpoint
# every 5 iterations; a run with a checkpoint is continued with --resume (a killed queue loses at most 5
# iterations per run), and a finished one is marked RUNS/NAME/done and skipped. jobs.txt is re-read whenever
# a worker takes its next run, so lines appended while the queue runs are picked up. Runs are started at
# nice 10, so that they take only what the machine's other work leaves.
set -euo pipefail

seeds=(2016 2017 2018 2019 2020)

plan_group() {
  local sges=${SGES:-build/apps/sges/sges} s
  case $1 in
    table)
      for s in "${seeds[@]}"; do
        echo "hc/sges-$s $sges train --env HalfCheetah-v2 --algo sges --preset paper --seed $s"
        echo "hc/es-$s $sges train --env HalfCheetah-v2 --algo es --preset paper --seed $s"
        echo "hc/ges-$s $sges train --env HalfCheetah-v2 --algo ges --preset paper --seed $s"
        echo "hc/ars-$s $sges train --env HalfCheetah-v2 --algo ars --preset paper --seed $s"
        echo "hc/authors-$s $sges train --env HalfCheetah-v2 --algo sges --preset authors-code --seed $s"
      done ;;
    ablation)
      for s in "${seeds[@]}"; do
        echo "hc/lag-$s $sges train --env HalfCheetah-v2 --algo sges --preset paper --feedback-lag --seed $s"
        echo "hc/skip-$s $sges train --env HalfCheetah-v2 --algo sges --preset paper --empty-group skip --seed $s"
        echo "hc/resets-$s $sges train --env HalfCheetah-v2 --algo sges --preset paper --pair-resets independent --seed $s"
      done ;;
    fig4)
      for s in "${seeds[@]}"; do
        local a
        for a in 0.2 0.5 0.8; do
          echo "hc/fixed$a-$s $sges train --env HalfCheetah-v2 --algo sges --preset paper --fixed-alpha --alpha0 $a --seed $s"
        done
      done ;;
    ant)
      # The authors' Ant command as it ran: HalfCheetah's settings and seed 2016, to 2e7 timesteps.
      local f="--lr 0.003 --sigma 0.05 --pop 16 --elite 12 --k 12 --warmup 24 --iterations 0"
      echo "ant/f-sges-2016 $sges train --env Ant-v2 --algo sges --preset paper $f --seed 2016"
      echo "ant/f-es-2016 $sges train --env Ant-v2 --algo es --preset paper $f --seed 2016"
      echo "ant/es-2020 $sges train --env Ant-v2 --algo es --preset paper --seed 2020" ;;
    swimmer)
      for s in "${seeds[@]}"; do
        echo "sw/authors-$s $sges train --env Swimmer-v2 --algo sges --preset authors-code --seed $s"
      done ;;
    *) echo "rl_study.sh: unknown group '$1' (table, ablation, fig4, ant, swimmer)" >&2; exit 2 ;;
  esac
}

# Prints the first line of jobs.txt that no worker has claimed, and claims it; nothing when none is left.
claim_next() {
  local runs=$1 name rest
  while read -r name rest; do
    [[ -z $name || $name == \#* ]] && continue
    [[ -e $runs/$name/done ]] && continue
    mkdir -p "$runs/.claims/$(dirname "$name")"
    if mkdir "$runs/.claims/$name" 2>/dev/null; then
      echo "$name $rest"
      return 0
    fi
  done < "$runs/jobs.txt"
  return 1
}

run_one() {
  local runs=$1 name=$2; shift 2
  local bin=$1; shift  # the binary; "$1" is now "train"
  local dir=$runs/$name log=$runs/$name.log
  mkdir -p "$(dirname "$dir")"
  local status=0
  if [[ -e $dir/checkpoint.ckpt ]]; then
    echo "$(date -u +%FT%TZ) resume $name" >> "$runs/queue.log"
    nice -n 10 "$bin" train --resume "$dir" --quiet >> "$log" 2>&1 || status=$?
  else
    echo "$(date -u +%FT%TZ) start $name" >> "$runs/queue.log"
    nice -n 10 "$bin" "$@" --threads 1 --checkpoint-every 5 --out "$dir" --force --quiet >> "$log" 2>&1 ||
      status=$?
  fi
  if [[ $status -eq 0 ]]; then
    touch "$dir/done"
    echo "$(date -u +%FT%TZ) done $name" >> "$runs/queue.log"
  else
    echo "$(date -u +%FT%TZ) failed $name (exit $status; see $log)" >> "$runs/queue.log"
  fi
}

worker() {
  local runs=$1 job
  while job=$(claim_next "$runs"); do
    # shellcheck disable=SC2086  # the job line is split into words on purpose
    run_one "$runs" $job
  done
}

case ${1:-} in
  plan)
    shift
    groups=("$@")
    [[ ${#groups[@]} -eq 0 ]] && groups=(table ablation fig4 ant swimmer)
    for g in "${groups[@]}"; do plan_group "$g"; done ;;
  run)
    runs=${2:?usage: rl_study.sh run RUNS [WORKERS]}; workers=${3:-2}
    [[ -f $runs/jobs.txt ]] || { echo "rl_study.sh: no $runs/jobs.txt (write one with 'plan')" >&2; exit 2; }
    exec 9> "$runs/.queue.lock"
    flock -n 9 || { echo "rl_study.sh: a queue already runs in $runs" >&2; exit 1; }
    rm -rf "$runs/.claims"  # claims of a queue that was killed; this one holds the lock
    for ((w = 0; w < workers; ++w)); do worker "$runs" & done
    wait ;;
  status)
    runs=${2:?usage: rl_study.sh status RUNS}
    while read -r name _; do
      [[ -z $name || $name == \#* ]] && continue
      if [[ -e $runs/$name/done ]]; then state=done
      elif [[ -e $runs/.claims/$name ]]; then state=running
      else state=waiting; fi
      rows=0
      [[ -f $runs/$name/progress.csv ]] && rows=$(($(wc -l < "$runs/$name/progress.csv") - 1))
      printf '%-22s %-8s %5d iterations\n' "$name" "$state" "$rows"
    done < "$runs/jobs.txt" ;;
  *) sed -n '2,18p' "$0"; exit 2 ;;
esac
