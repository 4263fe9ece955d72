"""Box bounds: every strategy on spheres whose optimum lies outside [-1, 1]^n (docs/results/bounds.md).

f(x) = |x - c|^2 with c = 2 in every coordinate ("corner": the solution is the corner (1, ..., 1)) or c = 2
in the even coordinates and 0.5 in the odd ones ("face": the solution is (1, 0.5, 1, 0.5, ...), on a face
and inside). The constrained solution x* is the projection of c onto the box. Each run starts at the
projection of sges.initial_point(seed, n) onto the box, with `sges run`'s defaults for n (k = 5 at n = 10),
and spends 2000 n evaluations. The table gives the median over the seeds of |x - x*| for the final iterate
and the best point; the same for the run without bounds on |x - x*|^2 (the same solution, no box), from the
same start; and the largest distance of any point f was given, or of the final iterate, to the box (0: none
was outside).

Usage: PYTHONPATH=build/python python3 bench/bounds_bench.py [--seeds 5] [--dims 10,100] [--algos es,...]
       [--problems corner,face] [--evals-per-n 2000] [--lr ETA]
"""

import argparse

import numpy as np

import sges

ALGOS = ["es", "sges", "ges", "asebo", "cmaes", "sep-cmaes"]


def problem(kind, n):
    c = np.full(n, 2.0)
    if kind == "face":
        c[1::2] = 0.5
    return c, np.clip(c, -1.0, 1.0)


def run(algo, kind, n, seed, budget, bounded=True, lr=None):
    c, solution = problem(kind, n)
    if not bounded:
        c = solution  # the same solution without a box: what the strategy reaches on its own
    outside = [0.0]

    def f(xs):
        outside[0] = max(outside[0], float(np.max(np.abs(xs) - 1.0, initial=0.0)))
        return ((xs - c) ** 2).sum(axis=1)

    extra = {"k": 5} if n <= 10 and algo in ("sges", "ges", "asebo") else {}
    if bounded:
        extra.update(lower=-1, upper=1)
    if lr is not None and "cmaes" not in algo:
        extra["lr"] = lr
    x0 = np.clip(sges.initial_point(seed, n), -1, 1)
    r = sges.minimize(f, x0, algo=algo, budget=budget, seed=seed, vectorized=True, **extra)
    worst = max(outside[0], float(np.max(np.abs(r.mean) - 1.0, initial=0.0))) if bounded else 0.0
    return np.linalg.norm(r.mean - solution), np.linalg.norm(r.xbest - solution), worst


def simulate(clip, seed, iterations, n=10, pairs=50):
    """Vanilla ES with a projected iterate in numpy on the face problem, the pairs clipped or not."""
    rng = np.random.default_rng(seed)
    c, solution = problem("face", n)
    sigma, eta = 0.01 / np.sqrt(n), 0.5 / n
    x = np.clip(rng.standard_normal(n), -1, 1)
    for _ in range(iterations):
        eps = rng.standard_normal((pairs, n))
        plus, minus = x + sigma * eps, x - sigma * eps
        if clip:
            plus, minus = np.clip(plus, -1, 1), np.clip(minus, -1, 1)
        diff = ((plus - c) ** 2).sum(axis=1) - ((minus - c) ** 2).sum(axis=1)
        x = np.clip(x - eta * (diff[:, None] * eps).sum(axis=0) / (2 * sigma * pairs), -1, 1)
    return np.linalg.norm(x - solution)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--dims", default="10,100")
    parser.add_argument("--algos", default=",".join(ALGOS))
    parser.add_argument("--problems", default="corner,face")
    parser.add_argument("--evals-per-n", type=int, default=2000, help="the budget is this times n")
    parser.add_argument("--lr", type=float, default=None, help="the ES family's eta (default 0.5 / n)")
    parser.add_argument("--simulate", action="store_true",
                        help="only the numpy loop with and without clipping the pairs (10 seeds)")
    args = parser.parse_args()
    if args.simulate:
        for clip in (True, False):
            print("pairs %s: final |x - x*| after 200 / 2000 iterations, median of 10 seeds: %.3g / %.3g" % (
                "clipped" if clip else "not clipped", np.median([simulate(clip, s, 200) for s in range(1, 11)]),
                np.median([simulate(clip, s, 2000) for s in range(1, 11)])))
        return
    print("| problem | n | algorithm | final |x - x*| | best |x - x*| | unbounded, optimum at x*: final |x - x*| "
          "| worst outside |")
    print("|---|---|---|---|---|---|---|")
    for kind in args.problems.split(","):
        for n in [int(d) for d in args.dims.split(",")]:
            for algo in args.algos.split(","):
                seeds = range(1, args.seeds + 1)
                budget = args.evals_per_n * n
                rows = [run(algo, kind, n, seed, budget, lr=args.lr) for seed in seeds]
                free = [run(algo, kind, n, seed, budget, bounded=False, lr=args.lr) for seed in seeds]
                print("| %s | %d | %s | %.3g | %.3g | %.3g | %g |" % (
                    kind, n, algo, np.median([r[0] for r in rows]), np.median([r[1] for r in rows]),
                    np.median([r[0] for r in free]), max(r[2] for r in rows)), flush=True)

if __name__ == "__main__":
    main()
