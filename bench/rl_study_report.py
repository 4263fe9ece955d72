#!/usr/bin/env python3
"""Tables and figures of the RL study (bench/rl_study.sh) from its run directories.

Usage: bench/rl_study_report.py RUNS OUT_DIR
  RUNS     the queue's directory (RUNS/hc/sges-2016/progress.csv, ...); unfinished runs are left out
  OUT_DIR  where the histories (one CSV per run), the figures and tables.md are written

Each run's result is its final evaluation: the mean return of the evaluation episodes after its last
iteration (filter frozen). Medians are over the seeds a variant has finished; a table says how many.
"""
import csv
import os
import shutil
import statistics
import subprocess
import sys

SEEDS = [2016, 2017, 2018, 2019, 2020]
# Table 2 of the paper (median of five seeds).
PAPER = {("hc", "sges"): 5038, ("hc", "es"): 4729, ("hc", "ges"): 4032,
         ("ant", "sges"): 3927, ("ant", "es"): 3260, ("sw", "sges"): 355, ("sw", "es"): 236}
NAMES = {
    "sges": "SGES (paper)", "es": "Vanilla ES (ours)", "ges": "Guided ES", "ars": "ARS V2-t",
    "authors": "SGES (authors' code)", "lag": "SGES + feedback lag (a)", "skip": "SGES + empty-group skip (b)",
    "resets": "SGES + independent resets (c)", "fixed0.2": "SGES, alpha fixed at 0.2",
    "fixed0.5": "SGES, alpha fixed at 0.5", "fixed0.8": "SGES, alpha fixed at 0.8",
    "f-sges": "SGES, the authors' Ant command (f)", "f-es": "Vanilla ES, the authors' Ant command (f)",
}


def read_run(path):
    """Returns the rows of a finished run's progress.csv, or None if the run is not finished."""
    directory = os.path.dirname(path)
    if not os.path.exists(os.path.join(directory, "done")):
        return None
    with open(path) as f:
        return list(csv.DictReader(f))


def final_eval(rows):
    evals = [r for r in rows if r["eval_return_mean"]]
    return float(evals[-1]["eval_return_mean"]) if evals else float("nan")


def load(runs):
    """Returns {(task, variant, seed): rows} for every finished run."""
    found = {}
    for task in ("hc", "ant", "sw"):
        root = os.path.join(runs, task)
        if not os.path.isdir(root):
            continue
        for name in sorted(os.listdir(root)):
            path = os.path.join(root, name, "progress.csv")
            if not os.path.exists(path):
                continue
            variant, seed = name.rsplit("-", 1)
            rows = read_run(path)
            if rows is not None:
                found[(task, variant, int(seed))] = rows
    return found


def fmt(v):
    return "-" if v is None or v != v else "%.0f" % v


def table(found, task, variants, paper=True, against=None):
    """A markdown table: one row per variant, its final evaluation per seed, the median, the paper's."""
    head = "| variant | " + " | ".join(str(s) for s in SEEDS) + " | median (seeds) |"
    if against:
        head += " median of (variant - %s) | seeds above %s |" % (NAMES[against[0]], NAMES[against[1]])
    if paper:
        head += " paper |"
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for v in variants:
        finals = {s: final_eval(found[(task, v, s)]) for s in SEEDS if (task, v, s) in found}
        if not finals:
            continue
        med = statistics.median(finals.values())
        row = "| %s | " % NAMES.get(v, v) + " | ".join(fmt(finals.get(s)) for s in SEEDS)
        row += " | **%s** (%d) |" % (fmt(med), len(finals))
        if against:
            base, rival = against
            diffs = [finals[s] - final_eval(found[(task, base, s)]) for s in finals if (task, base, s) in found]
            above = [finals[s] > final_eval(found[(task, rival, s)]) for s in finals if (task, rival, s) in found]
            row += " %s | %d of %d |" % ("%+.0f" % statistics.median(diffs) if diffs and v != base else "-",
                                        sum(above), len(above))
        if paper:
            row += " %s |" % fmt(PAPER.get((task, v)))
        lines.append(row)
    return "\n".join(lines) if len(lines) > 2 else "No run of this table has finished yet."


def curves(found, task, variants, column, out, per="timesteps"):
    """Writes out/<variant>.dat: per row index, x (median over seeds), median, min and max of column."""
    written = []
    for v in variants:
        if column == "alpha" and v.startswith("fixed"):
            continue
        runs = [found[(task, v, s)] for s in SEEDS if (task, v, s) in found]
        if not runs:
            continue
        if column == "eval_return_mean":
            runs = [[r for r in rows if r[column]] for rows in runs]
        n = min(len(r) for r in runs)
        path = os.path.join(out, "%s-%s-%s.dat" % (task, v, column))
        with open(path, "w") as f:
            for i in range(n):
                xs = [float(r[i][per]) for r in runs]
                ys = [float(r[i][column]) for r in runs if r[i][column]]
                if ys:
                    f.write("%g %g %g %g\n" % (statistics.median(xs), statistics.median(ys), min(ys), max(ys)))
        written.append((v, path, len(runs)))
    return written


def plot(series, png, xlabel, ylabel, title, key="bottom right"):
    if not series:
        return
    colours = ["#009e73", "#9400d3", "#e69f00", "#0072b2", "#d55e00", "#56b4e9", "#000000"]
    parts = []
    for i, (v, path, seeds) in enumerate(series):
        c = colours[i % len(colours)]
        parts.append('"%s" using 1:3:4 with filledcurves fs transparent solid 0.12 lc rgb "%s" notitle' % (path, c))
        parts.append('"%s" using 1:2 with lines lw 2 lc rgb "%s" title "%s (%d seeds)"' % (path, c, NAMES.get(v, v), seeds))
    script = """set terminal pngcairo size 900,500 font ",11"
set output "%s"
set xlabel "%s"
set ylabel "%s"
set title "%s"
set key %s
set grid
plot %s
""" % (png, xlabel, ylabel, title, key, ", \\\n     ".join(parts))
    subprocess.run(["gnuplot"], input=script.encode(), check=True)


def main():
    runs, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    found = load(runs)
    for (task, variant, seed) in found:
        shutil.copyfile(os.path.join(runs, task, "%s-%d" % (variant, seed), "progress.csv"),
                        os.path.join(out, "%s_%s_%d.csv" % (task, variant, seed)))
    tmp = os.path.join(out, ".plot")
    os.makedirs(tmp, exist_ok=True)
    md = []
    md.append("## HalfCheetah-v2 at 1e7 timesteps\n\n" +
              table(found, "hc", ["sges", "authors", "es", "ars", "ges"], against=("sges", "es")))
    md.append("## The ablation on HalfCheetah-v2: each of the authors' choices alone\n\n" +
              table(found, "hc", ["sges", "lag", "skip", "resets", "authors", "es"], paper=False,
                    against=("sges", "es")))
    md.append("## Fig. 4a: fixed against adaptive alpha on HalfCheetah-v2\n\n" +
              table(found, "hc", ["sges", "fixed0.2", "fixed0.5", "fixed0.8"], paper=False,
                    against=("sges", "es")))
    md.append("## Ant-v2 at 2e7 timesteps\n\n" + table(found, "ant", ["f-sges", "f-es", "sges", "es"]))
    md.append("## Swimmer-v2 at 5e5 timesteps\n\n" + table(found, "sw", ["authors"], paper=False))
    with open(os.path.join(out, "tables.md"), "w") as f:
        f.write("\n\n".join(md) + "\n")
    plot(curves(found, "hc", ["sges", "authors", "es", "ars", "ges"], "eval_return_mean", tmp),
         os.path.join(out, "halfcheetah.png"), "timesteps", "evaluation return",
         "HalfCheetah-v2: median over seeds, band = min..max")
    plot(curves(found, "hc", ["sges", "lag", "skip", "resets", "es"], "eval_return_mean", tmp),
         os.path.join(out, "ablation.png"), "timesteps", "evaluation return",
         "HalfCheetah-v2, the authors' choices one at a time: median, band = min..max")
    plot(curves(found, "hc", ["sges", "fixed0.2", "fixed0.5", "fixed0.8"], "eval_return_mean", tmp),
         os.path.join(out, "fig4a.png"), "timesteps", "evaluation return",
         "Fig. 4a, HalfCheetah-v2: fixed and adaptive alpha")
    plot(curves(found, "hc", ["sges", "lag", "skip", "resets", "authors"], "alpha", tmp, per="iteration"),
         os.path.join(out, "fig4b.png"), "iteration", "alpha",
         "Fig. 4b, HalfCheetah-v2: alpha over the iterations (median, band = min..max)", key="top right")
    shutil.rmtree(tmp)
    print(open(os.path.join(out, "tables.md")).read())


if __name__ == "__main__":
    main()
