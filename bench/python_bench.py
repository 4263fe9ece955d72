#!/usr/bin/python3
"""Python against the command line and against python3-cmaes, side by side in one run (not a test).

1. The paper's Sphere setting (n = 1000, P = 50, 1e5 evaluations, seed 2016) with SGES: `sges run`, a
   Python ask/tell loop with a vectorised numpy objective (and f at the mean every iteration, as sges run
   records it) and with sges.functions.Sphere evaluating the batch in C++ (what the route itself costs), and
   sges.minimize on sges.functions.Sphere. Targets: ask/tell <= 1.5x, minimize <= 1.05x
   the command line's run.
2. CMA-ES from Python (sges.minimize on the C++ Sphere, and ask/tell with numpy) against python3-cmaes
   (CyberAgent's cmaes) on the same problem and start: in full at n = 100 (lambda = 100, 1e5
   evaluations), and at n = 1000 python3-cmaes for a few generations, extrapolated to 1e5 evaluations.

Usage: PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py [--cli build/apps/sges/sges]
       [--repeats 5] [--cmaes-repeats 3] [--cmaes-generations 3] [--out docs/results/python.md]
"""

import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

import numpy as np

import sges

HERE = os.path.dirname(os.path.abspath(__file__))


def median(xs):
    return statistics.median(xs)


def cli_run(cli, algo, n, budget, seed, extra=()):
    """Runs sges run; returns (wall seconds of the process, the run's own seconds, final loss)."""
    t = time.perf_counter()
    out = subprocess.run([cli, "run", "--algo", algo, "--func", "sphere", "--dim", str(n), "--budget",
                          str(budget), "--seed", str(seed)] + list(extra),
                         check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - t
    seconds = float(re.search(r"seconds=([0-9.eE+-]+)", out).group(1))
    loss = float(re.search(r"final_loss=([0-9.eE+-]+|inf|nan)", out).group(1))
    return wall, seconds, loss


def sphere_rows(X):
    return np.einsum("ij,ij->i", X, X)


def ask_tell_sges(n, budget, seed, objective=None):
    """The Python loop: ask, numpy values (or objective(X)), tell, and f at the mean (as sges run records
    the loss)."""
    objective = objective or sphere_rows
    t0 = time.perf_counter()
    es = sges.SGES(sges.initial_point(seed, n), seed=seed)
    t1 = time.perf_counter()
    evaluations, loss = 0, float(es.mean @ es.mean)
    while True:
        X = es.ask()
        if evaluations + X.shape[0] > budget:
            break
        es.tell(X, objective(X))
        evaluations += X.shape[0]
        m = es.mean
        loss = float(m @ m)
    t2 = time.perf_counter()
    return t2 - t1, t2 - t0, loss


def minimize_sges(n, budget, seed):
    t0 = time.perf_counter()
    r = sges.minimize(sges.functions.Sphere(n), sges.initial_point(seed, n), seed=seed, budget=budget)
    return r.seconds, time.perf_counter() - t0, r.final_loss


def cmaes_package(n, generations, seed, lam):
    """python3-cmaes on the numpy Sphere from sges's start and sigma0.

    Returns (seconds, generations run, final loss, the seconds of each generation)."""
    import cmaes
    x0 = sges.initial_point(seed, n)
    t = time.perf_counter()
    opt = cmaes.CMA(mean=x0.copy(), sigma=0.01 / np.sqrt(n), population_size=lam, seed=seed)
    each = []
    for _ in range(generations):
        g = time.perf_counter()
        solutions = []
        for _ in range(opt.population_size):
            x = opt.ask()
            solutions.append((x, float(x @ x)))
        opt.tell(solutions)
        each.append(time.perf_counter() - g)
    seconds = time.perf_counter() - t
    m = opt._mean
    return seconds, generations, float(m @ m), each


def cmaes_sges_ask_tell(n, generations, seed, pop):
    x0 = sges.initial_point(seed, n)
    t = time.perf_counter()
    es = sges.CMAES(x0, seed=seed, pop=pop)
    for _ in range(generations):
        X = es.ask()
        es.tell(X, sphere_rows(X))
    seconds = time.perf_counter() - t
    return seconds, float(es.mean @ es.mean)


def cmaes_sges_minimize(n, budget, seed, pop):
    t = time.perf_counter()
    r = sges.minimize(sges.functions.Sphere(n), sges.initial_point(seed, n), algo="cmaes", seed=seed,
                      budget=budget, pop=pop)
    return time.perf_counter() - t, r.final_loss, r.iterations


def blas():
    """The BLAS and LAPACK libraries this process has loaded (Debian's numpy takes the libblas.so.3 and
    liblapack.so.3 alternatives: the reference BLAS unless OpenBLAS or another is installed as one)."""
    found = set()
    with open("/proc/self/maps") as maps:
        for line in maps:
            path = line.split()[-1]
            name = os.path.basename(path)
            if path.startswith("/") and name.startswith("lib") and ("blas" in name or "lapack" in name):
                found.add(os.path.realpath(path))
    return ", ".join(sorted(found)) or "none found"


def child(args):
    """Runs only the python3-cmaes part (in a process whose environment the parent chose); prints JSON."""
    import cmaes  # noqa: F401  (loads numpy and its BLAS before threadpoolctl looks)
    np.linalg.eigh(np.eye(4))
    out = {"blas": blas(), "n100": [], "n1000": []}
    for _ in range(args.cmaes_repeats):
        out["n100"].append(cmaes_package(100, 1000, args.seed, 100))
    out["n1000"].append(cmaes_package(1000, args.cmaes_generations, args.seed, 100))
    print(json.dumps(out))


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--cli", default=os.path.join(HERE, "..", "build", "apps", "sges", "sges"))
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--cmaes-repeats", type=int, default=3)
    p.add_argument("--cmaes-generations", type=int, default=3)
    p.add_argument("--unset-repeats", type=int, default=0,
                   help="python3-cmaes runs at n = 100 with OPENBLAS_CORETYPE/L2_SIZE unset (0: none)")
    p.add_argument("--unset-generations", type=int, default=2)
    p.add_argument("--seed", type=int, default=2016)
    p.add_argument("--out", default="")
    p.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.child:
        return child(args)

    n, budget, seed = 1000, 100_000, args.seed
    rows = {"cli": [], "ask_tell": [], "ask_tell_cpp": [], "minimize": []}
    cpp_sphere = sges.functions.Sphere(n)
    for _ in range(args.repeats):  # interleaved, so that a change in the machine's load hits all three
        rows["cli"].append(cli_run(args.cli, "sges", n, budget, seed))
        rows["ask_tell"].append(ask_tell_sges(n, budget, seed))
        rows["ask_tell_cpp"].append(ask_tell_sges(n, budget, seed, cpp_sphere))
        rows["minimize"].append(minimize_sges(n, budget, seed))
    cli_run_s = median([r[1] for r in rows["cli"]])
    cli_wall = median([r[0] for r in rows["cli"]])
    at_loop, at_total = median([r[0] for r in rows["ask_tell"]]), median([r[1] for r in rows["ask_tell"]])
    atc_loop = median([r[0] for r in rows["ask_tell_cpp"]])
    atc_total = median([r[1] for r in rows["ask_tell_cpp"]])
    mn_run, mn_total = median([r[0] for r in rows["minimize"]]), median([r[1] for r in rows["minimize"]])

    # CMA-ES: sges from this process; python3-cmaes in child processes, with the machine's OpenBLAS
    # settings and with OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE unset.
    sg100 = [cmaes_sges_minimize(100, budget, seed, 50) for _ in range(args.cmaes_repeats)]
    sg100_at = [cmaes_sges_ask_tell(100, 1000, seed, 50) for _ in range(args.cmaes_repeats)]
    sg1000 = [cmaes_sges_minimize(1000, budget, seed, 50) for _ in range(args.cmaes_repeats)]
    children = {}
    settings = [("as set here", False, args.cmaes_repeats, args.cmaes_generations)]
    if args.unset_repeats > 0:
        settings.append(("OPENBLAS_CORETYPE and OPENBLAS_L2_SIZE unset", True, args.unset_repeats,
                         args.unset_generations))
    for label, unset, repeats, generations in settings:
        env = dict(os.environ)
        if unset:
            env.pop("OPENBLAS_CORETYPE", None)
            env.pop("OPENBLAS_L2_SIZE", None)
        out = subprocess.run([sys.executable, os.path.abspath(__file__), "--child", "--seed", str(seed),
                              "--cmaes-repeats", str(repeats), "--cmaes-generations",
                              str(generations)], env=env, check=True, capture_output=True,
                             text=True).stdout
        children[label] = json.loads(out)

    load = os.getloadavg()
    lines = ["# Python against the command line and python3-cmaes", "",
             "Measured by `PYTHONPATH=build/python /usr/bin/python3 bench/python_bench.py %s` (a Release build "
             "with `-DSGES_NATIVE=ON`, as `make` builds), all in one run." % " ".join(sys.argv[1:]), ""]
    lines.append("Load average at the end: %.1f %.1f %.1f on %d cores (background jobs at nice 10)." % (
        load[0], load[1], load[2], os.cpu_count()))
    lines.append("")
    lines.append("### SGES on the 1000-D Sphere, P = 50, 1e5 evaluations, seed %d (median of %d)" % (
        seed, args.repeats))
    lines.append("")
    lines.append("| run | loop seconds | with set-up | ratio to `sges run` | final loss |")
    lines.append("|---|---|---|---|---|")
    lines.append("| `sges run` (the command line) | %.4f | %.4f (whole process) | 1 | %.6g |" % (
        cli_run_s, cli_wall, rows["cli"][0][2]))
    lines.append("| Python ask/tell, numpy objective | %.4f | %.4f | %.2fx | %.6g |" % (
        at_loop, at_total, at_loop / cli_run_s, rows["ask_tell"][0][2]))
    lines.append("| Python ask/tell, `sges.functions.Sphere(1000)` on the batch | %.4f | %.4f | %.2fx | %.6g |" % (
        atc_loop, atc_total, atc_loop / cli_run_s, rows["ask_tell_cpp"][0][2]))
    lines.append("| `sges.minimize(sges.functions.Sphere(1000), ...)` | %.4f | %.4f | %.2fx | %.6g |" % (
        mn_run, mn_total, mn_run / cli_run_s, rows["minimize"][0][2]))
    lines.append("")
    lines.append("Loop seconds: `sges run`'s own `seconds=` and the result's `seconds` (the loop from row 0 "
                 "to "
                 "the end), and for ask/tell the loop after the constructor; with set-up adds the "
                 "strategy's construction (its noise table) and, for `sges run`, the process.")
    lines.append("")
    lines.append("### CMA-ES on the Sphere, lambda = 100, 1e5 evaluations, seed %d (median of %d)" % (
        seed, args.cmaes_repeats))
    lines.append("")
    lines.append("| n | run | seconds | final loss |")
    lines.append("|---|---|---|---|")
    lines.append("| 100 | `sges.minimize(..., algo='cmaes')` | %.3f | %.6g |" % (
        median([r[0] for r in sg100]), sg100[0][1]))
    lines.append("| 100 | `sges.CMAES` ask/tell, numpy objective | %.3f | %.6g |" % (
        median([r[0] for r in sg100_at]), sg100_at[0][1]))
    for label, c in children.items():
        lines.append("| 100 | python3-cmaes 0.9.1, OpenBLAS %s (median of %d) | %.3f | %.6g |" % (
            label, len(c["n100"]), median([r[0] for r in c["n100"]]), c["n100"][0][2]))
    lines.append("| 1000 | `sges.minimize(..., algo='cmaes')` | %.3f | %.6g |" % (
        median([r[0] for r in sg1000]), sg1000[0][1]))
    for label, c in children.items():
        each = c["n1000"][0][3]
        per = median(each)
        lines.append("| 1000 | python3-cmaes, OpenBLAS %s: median of %d generations, %.1f s each, x 1000 | "
                     "%.0f (extrapolated) | not run |" % (label, len(each), per, per * 1000))
    lines.append("")
    for label, c in children.items():
        lines.append("- the BLAS of python3-cmaes's numpy (OpenBLAS variables %s): %s" % (label, c["blas"]))
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        with open(args.out, "w") as out:
            out.write(text)


if __name__ == "__main__":
    main()
