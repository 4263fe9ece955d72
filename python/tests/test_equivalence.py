"""A Python ask/tell loop equals the C++ Minimize; the thread count does not change results."""

import pytest

import sges
from conftest import SMALL_TABLE, same_bits


@pytest.mark.parametrize("algo", ["sges", "asebo", "sep-cmaes"])
def test_ask_tell_loop_equals_minimize(algo):
    n, seed, iters = 30, 4, 25
    f = sges.functions.Rastrigin(n)
    x0 = sges.initial_point(seed, n)
    opts = {"pop": 10} if "cmaes" in algo else {"pop": 10, "k": 4, "noise_table": SMALL_TABLE, "lr": 1e-3}
    r = sges.minimize(f, x0, algo=algo, seed=seed, budget=10**9, max_iterations=iters, **opts)
    cls = {"sges": sges.SGES, "asebo": sges.ASEBO, "sep-cmaes": sges.SepCMAES}[algo]
    es = cls(x0, seed=seed, **opts)
    for _ in range(iters):
        X = es.ask()
        es.tell(X, f(X))
    assert r.iterations == es.result.iterations == iters
    assert same_bits(es.mean, r.mean)
    assert same_bits(es.history["alpha"], r.history["alpha"])
    assert es.result.evaluations == r.evaluations


def test_vectorized_python_objective_equals_builtin():
    n, seed = 30, 8
    f = sges.functions.Sphere(n)
    x0 = sges.initial_point(seed, n)
    calls = []

    def batch(X):
        calls.append(X.shape)
        return f(X)  # the C++ values, so that the runs must agree bit for bit

    a = sges.minimize(f, x0, seed=seed, budget=2000, noise_table=SMALL_TABLE)
    b = sges.minimize(batch, x0, seed=seed, budget=2000, vectorized=True, noise_table=SMALL_TABLE)
    c = sges.minimize(lambda x: f(x), x0, seed=seed, budget=2000, noise_table=SMALL_TABLE)
    for key in ("loss", "alpha", "evaluations"):
        assert same_bits(a.history[key], b.history[key]) and same_bits(a.history[key], c.history[key])
    # one call per iteration for the batch, plus one (1, n) call per row for the loss at the iterate
    assert calls.count((100, n)) == a.iterations and calls.count((1, n)) == a.iterations + 1


@pytest.mark.parametrize("algo", ["sges", "cmaes"])
def test_thread_count_does_not_change_results(algo):
    n, seed = 200, 5
    f = sges.functions.Lunacek(n)
    x0 = sges.initial_point(seed, n)
    runs = [sges.minimize(f, x0, algo=algo, seed=seed, budget=4000, threads=t, noise_table=SMALL_TABLE)
            if algo != "cmaes" else
            sges.minimize(f, x0, algo=algo, seed=seed, budget=4000, threads=t, cmaes_threads=t)
            for t in (1, 2, 3)]
    for r in runs[1:]:
        assert same_bits(r.mean, runs[0].mean)
        for key in ("loss", "alpha", "cosine"):
            assert same_bits(r.history[key], runs[0].history[key])
