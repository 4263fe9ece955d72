#!/usr/bin/env python3
"""A markdown table of RL runs' final evaluations, one row per variant, one column per seed.

Usage: bench/rl_variants_table.py SEEDS LABEL=PATTERN [LABEL=PATTERN ...]
  SEEDS    comma-separated seeds (2016,2017,2018)
  PATTERN  a run directory with {seed} in it (/work/runs/study/hc/es-{seed}); a run counts once it is
           finished (the queue of bench/rl_study.sh marks it with a file named done)

A run's result is its final evaluation: the mean return of the evaluation episodes after its last
iteration, as in docs/rl_results.md. The median is over the finished seeds; the last column is the
median of the paired differences to the first row's variant, over the seeds both finished.
"""
import csv
import os
import statistics
import sys


def final_eval(directory):
    """Returns the final evaluation of a finished run, or None."""
    if not os.path.exists(os.path.join(directory, "done")):
        return None
    with open(os.path.join(directory, "progress.csv")) as f:
        evals = [r["eval_return_mean"] for r in csv.DictReader(f) if r["eval_return_mean"]]
    return float(evals[-1]) if evals else None


def main():
    seeds = [int(s) for s in sys.argv[1].split(",")]
    variants = [arg.split("=", 1) for arg in sys.argv[2:]]
    results = {label: {s: final_eval(pattern.format(seed=s)) for s in seeds} for label, pattern in variants}
    base = results[variants[0][0]]
    print("| variant | " + " | ".join(str(s) for s in seeds) + " | median | paired difference to "
          + variants[0][0] + " |")
    print("|---" * (len(seeds) + 3) + "|")
    for label, _ in variants:
        r = results[label]
        done = [v for v in r.values() if v is not None]
        diffs = [r[s] - base[s] for s in seeds if r[s] is not None and base[s] is not None]
        cells = ["%.0f" % r[s] if r[s] is not None else "-" for s in seeds]
        median = "%.0f" % statistics.median(done) if done else "-"
        diff = "%+.0f (%d of %d above)" % (statistics.median(diffs), sum(d > 0 for d in diffs), len(diffs)) \
            if diffs and label != variants[0][0] else ""
        print("| %s | %s | %s | %s |" % (label, " | ".join(cells), median, diff))


if __name__ == "__main__":
    main()
