#!/usr/bin/env bash
# End-to-end tests of `sges` under mpirun; ctest runs one case per invocation.
# Usage: cli_mpi_test.sh CASE SGES_BINARY MPIRUN [MPIRUN_FLAGS...]
#   run-same    sges run: 1 process and 2 ranks (1 and 2 threads) write the same CSV (seconds aside)
#   train-same  sges train Swimmer-v2: same progress.csv (timing columns aside) and policy.json bytes
#   throws      an objective throwing on rank 1: exit status 1, message naming rank 1 and the iteration,
#               the last checkpointed CSV left intact
#   dies        rank 1 killed with SIGKILL: non-zero exit, the launcher names rank 1, rank 0 names the
#               iteration, the files written before are intact
#   stop-resume SIGTERM to mpirun during sges train, then --resume on 2 ranks: the same result as one
#               uninterrupted process
#   usage       a bad flag, or a config file's bad value, on every rank: exit status 2, the message printed
#               once (naming the file), no abort
#   unwritable  an --out that rank 0 cannot create, or a checkpoint it cannot replace mid-run: exit status
#               1 on every rank, the message printed once, no abort
#   stop-one-rank SIGINT to rank 1 alone during sges run: every rank stops, exit status 130 naming signal
#               2, and --resume on 3 ranks ends as one uninterrupted process
set -uo pipefail

case_name=$1
sges=$2
shift 2
mpirun=("$@")
work=$(mktemp -d "${TMPDIR:-/tmp}/sges_mpi_cli.XXXXXX")
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1

fail() {
  echo "FAIL ($case_name): $*" >&2
  exit 1
}

# Prints the pid of the given rank among the processes whose command line matches the pattern.
rank_pid() {
  local pid
  for pid in $(pgrep -f -- "$2"); do
    if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -Eqx "(OMPI_COMM_WORLD_RANK|PMI_RANK|PMIX_RANK)=$1"; then
      echo "$pid"
    fi
  done
}

# Prints a CSV without the given (1-based, comma-separated) columns.
drop_columns() {
  awk -F, -v drop="$2" 'BEGIN { n = split(drop, d, ","); for (i = 1; i <= n; ++i) skip[d[i]] = 1 }
    { out = ""; for (i = 1; i <= NF; ++i) if (!(i in skip)) out = out (out == "" ? "" : ",") $i; print out }' "$1"
}

run_flags=(run --func rastrigin --dim 300 --budget 30000 --seed 11 --k 5)

case "$case_name" in
  run-same)
    "$sges" "${run_flags[@]}" --out one.csv > one.log 2>&1 || fail "1 process: $(cat one.log)"
    for threads in 1 2; do
      "${mpirun[@]}" -np 2 "$sges" "${run_flags[@]}" --threads "$threads" --out "two_t$threads.csv" \
        > "two_t$threads.log" 2>&1 || fail "2 ranks x $threads threads: $(cat "two_t$threads.log")"
      # seconds is the last column (8)
      diff <(drop_columns one.csv 8) <(drop_columns "two_t$threads.csv" 8) > /dev/null ||
        fail "2 ranks x $threads threads: history differs from 1 process"
      [[ $(grep -c '^sges run:' "two_t$threads.log") == 1 ]] || fail "the summary is not printed exactly once"
    done
    [[ $(wc -l < one.csv) -gt 50 ]] || fail "suspiciously short history"
    ;;
  train-same)
    train_flags=(train --env Swimmer-v2 --seed 5 --timesteps 20000 --eval-every 5 --eval-episodes 2 --quiet)
    "$sges" "${train_flags[@]}" --out one > one.log 2>&1 || fail "1 process: $(cat one.log)"
    "${mpirun[@]}" -np 2 "$sges" "${train_flags[@]}" --threads 2 --out two > two.log 2>&1 ||
      fail "2 ranks: $(cat two.log)"
    # steps_per_second (11) and seconds (12) are timings
    diff <(drop_columns one/progress.csv 11,12) <(drop_columns two/progress.csv 11,12) ||
      fail "progress.csv differs"
    cmp one/policy.json two/policy.json || fail "policy.json differs"
    ;;
  throws)
    SGES_MPI_FAULT=1:6 "${mpirun[@]}" -np 2 "$sges" "${run_flags[@]}" --out f.csv --checkpoint-every 2 > f.log 2>&1
    status=$?
    [[ $status != 0 ]] || fail "exit status 0"
    grep -q "objective threw at iteration 6" f.log || fail "no iteration in: $(cat f.log)"
    grep -q "rank 1, iteration 6: injected fault" f.log || fail "no rank 1 in: $(cat f.log)"
    [[ $(grep -c "injected fault" f.log) == 1 ]] || fail "the message is not printed exactly once: $(cat f.log)"
    # Batch 6 makes row 7; the checkpoint of row 6 (every 2) is the last one written.
    [[ $(tail -n 1 f.csv | cut -d, -f1) == 6 ]] || fail "f.csv does not end at the checkpoint of row 6"
    ;;
  dies)
    "${mpirun[@]}" -np 2 "$sges" run --func sphere --dim 3000 --budget 100000000 --seed 3 --out d.csv \
      --checkpoint-every 5 > d.log 2>&1 &
    launcher=$!
    for _ in $(seq 1 200); do [[ -s d.csv ]] && break; sleep 0.05; done
    [[ -s d.csv ]] || fail "no checkpoint written: $(cat d.log)"
    sleep 0.3
    victim=""
    for pid in $(pgrep -P "$launcher") $(pgrep -f -- "--out d.csv"); do
      if tr '\0' '\n' < "/proc/$pid/environ" 2>/dev/null | grep -Eqx 'OMPI_COMM_WORLD_RANK=1|PMI_RANK=1|PMIX_RANK=1'; then victim=$pid; fi
    done
    [[ -n $victim ]] || { kill "$launcher"; fail "rank 1 not found"; }
    kill -9 "$victim"
    wait "$launcher"
    status=$?
    [[ $status != 0 ]] || fail "exit status 0"
    grep -q "rank 1" d.log || fail "rank 1 not named: $(cat d.log)"
    grep -Eq "iteration [0-9]+" d.log || fail "no iteration named: $(cat d.log)"
    awk -F, 'NR > 1 && NF != 8 { bad = 1 } END { exit bad }' d.csv || fail "d.csv has a broken row"
    [[ -s d.ckpt ]] || fail "the checkpoint is gone"
    cat d.log
    ;;
  stop-resume)
    # SIGTERM to mpirun mid-run: every rank stops after the same iteration, rank 0 checkpoints, and
    # resuming on 2 ranks ends exactly where an uninterrupted 1-process run ends. 100 iterations (about 5 s):
    # on a loaded machine the ranks stopped about 1 s (18 iterations) after the signal (mpirun forwards it),
    # and a run of 20 iterations (40000 timesteps) had ended uninterrupted in 3 of 4 tries.
    train_flags=(train --env Swimmer-v2 --seed 9 --timesteps 200000 --eval-every 5 --eval-episodes 2 --quiet
                 --checkpoint-every 3)
    "$sges" "${train_flags[@]}" --out one > one.log 2>&1 || fail "1 process: $(cat one.log)"
    "${mpirun[@]}" -np 2 "$sges" "${train_flags[@]}" --out two > two.log 2>&1 &
    launcher=$!
    for _ in $(seq 1 400); do [[ -s two/checkpoint.ckpt ]] && break; sleep 0.02; done
    kill -TERM "$launcher"
    wait "$launcher"
    grep -q "interrupted by signal 15; checkpoint written" two.log || fail "not interrupted: $(cat two.log)"
    "${mpirun[@]}" -np 2 "$sges" train --resume two > resume.log 2>&1 || fail "resume: $(cat resume.log)"
    diff <(drop_columns one/progress.csv 11,12) <(drop_columns two/progress.csv 11,12) ||
      fail "progress.csv differs"
    cmp one/policy.json two/policy.json || fail "policy.json differs"
    ;;
  usage)
    "${mpirun[@]}" -np 2 "$sges" run --budget 1.5 > u.log 2>&1
    status=$?
    [[ $status == 2 ]] || fail "exit status $status, expected 2: $(cat u.log)"
    [[ $(grep -c -- "--budget: 1.5" u.log) == 1 ]] || fail "the message is not printed exactly once: $(cat u.log)"
    if grep -q MPI_ABORT u.log; then fail "aborted instead of a clean exit: $(cat u.log)"; fi
    # A config file's value that the library refuses: the message names the file, as in one process (it
    # named none under mpirun, the ranks' messages being formed without main's tracing).
    echo '{"command": "run", "options": {"seed": 1, "budget": 100, "pop": 0}}' > bad.json
    "${mpirun[@]}" -np 2 "$sges" run --config bad.json > c.log 2>&1
    status=$?
    [[ $status == 2 ]] || fail "config: exit status $status, expected 2: $(cat c.log)"
    expected="sges: --config: 'bad.json': --pop: GradientEsOptions: num_directions = 0 must be >= 1"
    [[ $(grep -cF -- "$expected" c.log) == 1 ]] || fail "config: not printed exactly once: $(cat c.log)"
    if grep -q "^sges: rank" c.log; then fail "config: the ranks' messages differ: $(cat c.log)"; fi
    ;;
  unwritable)
    touch file
    "${mpirun[@]}" -np 2 "$sges" "${run_flags[@]}" --out file/r.csv > w.log 2>&1
    status=$?
    [[ $status == 1 ]] || fail "--out under a file: exit status $status, expected 1: $(cat w.log)"
    [[ $(grep -c "cannot write 'file/r.config.json'" w.log) == 1 ]] ||
      fail "--out under a file: the message is not printed exactly once: $(cat w.log)"
    if grep -Eq "MPI_ABORT|aborting the job" w.log; then fail "--out under a file: aborted: $(cat w.log)"; fi
    # A directory where the checkpoint goes: the config is written, the first checkpoint cannot be.
    mkdir -p c.ckpt/keep
    "${mpirun[@]}" -np 2 "$sges" "${run_flags[@]}" --out c.csv --checkpoint-every 2 > c.log 2>&1
    status=$?
    [[ $status == 1 ]] || fail "checkpoint: exit status $status, expected 1: $(cat c.log)"
    [[ $(grep -c "cannot rename onto 'c.ckpt'" c.log) == 1 ]] ||
      fail "checkpoint: the message is not printed exactly once: $(cat c.log)"
    if grep -Eq "MPI_ABORT|aborting the job" c.log; then fail "checkpoint: aborted: $(cat c.log)"; fi
    ;;
  stop-one-rank)
    stop_flags=(run --func sphere --dim 300 --budget 1e8 --max-iterations 6000 --seed 3 --k 5)
    "$sges" "${stop_flags[@]}" --out one.csv > one.log 2>&1 || fail "1 process: $(cat one.log)"
    "${mpirun[@]}" -np 2 "$sges" "${stop_flags[@]}" --checkpoint-every 50 --out s.csv > s.log 2>&1 &
    launcher=$!
    for _ in $(seq 1 400); do [[ -s s.csv ]] && break; sleep 0.02; done
    victim=$(rank_pid 1 "--out s.csv")
    [[ -n $victim ]] || { kill "$launcher"; fail "rank 1 not found"; }
    kill -INT "$victim"
    wait "$launcher"
    status=$?
    [[ $status == 130 ]] || fail "exit status $status, expected 130: $(cat s.log)"
    grep -q "interrupted by signal 2; checkpoint written" s.log || fail "not interrupted: $(cat s.log)"
    [[ $(tail -n 1 s.csv | cut -d, -f1) -lt 6000 ]] || fail "the run ended before the signal"
    "${mpirun[@]}" -np 3 "$sges" run --resume s.csv > resume.log 2>&1 || fail "resume: $(cat resume.log)"
    diff <(drop_columns one.csv 8) <(drop_columns s.csv 8) > /dev/null || fail "history differs from 1 process"
    ;;
  *)
    fail "unknown case"
    ;;
esac
echo "PASS ($case_name)"
