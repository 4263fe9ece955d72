"""Box bounds from Python: lower= and upper= (a number, a list or a 1-D array) for every strategy."""

import csv
import pickle
import subprocess
import warnings

import numpy as np
import pytest

import sges
from conftest import SMALL_TABLE, same_bits

CLASSES = [sges.SGES, sges.VanillaES, sges.GuidedES, sges.ASEBO, sges.CMAES, sges.SepCMAES]
N = 6
LOWER = np.array([-1.0, -1.0, 0.0, 0.5, -3.0, -0.2])
UPPER = np.array([1.0, 0.0, 3.0, 0.75, 3.0, 0.2])
CENTER = np.array([2.0, 0.5, 1.0, 0.0, -10.0, 0.1])  # optimum outside the box in five coordinates


def options(cls):
    extra = {} if cls in (sges.CMAES, sges.SepCMAES) else {"noise_table": SMALL_TABLE, "pop": 5}
    if cls in (sges.SGES, sges.GuidedES, sges.ASEBO):
        extra["k"] = 2
    if cls is sges.ASEBO:
        extra["asebo_min_components"] = 1
    return extra


def inside(X):
    return bool(np.all(X >= LOWER) and np.all(X <= UPPER))


@pytest.mark.parametrize("cls", CLASSES)
def test_every_candidate_the_mean_and_the_best_point_are_inside(cls):
    for seed in range(1, 4):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # x0 ~ N(0, I) is outside in some coordinates
            es = cls(sges.initial_point(seed, N), lower=LOWER, upper=list(UPPER), seed=seed, sigma=0.3,
                     **options(cls))
        for _ in range(40):
            X = es.ask()
            assert inside(X)
            es.tell(X, ((X - CENTER) ** 2).sum(axis=1))
            assert inside(es.mean)
        assert inside(es.result.xbest)


@pytest.mark.parametrize("algo", ["es", "sges", "cmaes", "sep-cmaes"])
def test_minimize_hands_f_only_points_inside_and_ends_inside(algo):
    seen = []

    def f(x):
        seen.append(np.array(x))
        return float(((x - CENTER) ** 2).sum())

    extra = options({"es": sges.VanillaES, "sges": sges.SGES, "cmaes": sges.CMAES,
                     "sep-cmaes": sges.SepCMAES}[algo])
    r = sges.minimize(f, np.clip(np.zeros(N), LOWER, UPPER), algo=algo, budget=1500, seed=4, lower=LOWER,
                      upper=UPPER, **extra)
    assert len(seen) == r.evaluations + len(r.history["loss"])  # the loss column's iterates too
    assert all(inside(x) for x in seen)
    assert inside(r.mean) and inside(r.xbest)


def read_history(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {c: np.array([float(r[c]) if r[c] != "" else np.nan for r in rows])
            for c in ["iteration", "evaluations", "loss", "alpha", "subspace_fraction"]}


@pytest.mark.parametrize("algo", ["sges", "cmaes"])
def test_bounded_minimize_equals_sges_run(cli, tmp_path, algo):
    n, budget, seed = 6, 2000, 3
    lower, upper = "-0.5,-1,-1,0,-1,-0.25", "0.5"
    extra = {"k": 2} if algo == "sges" else {}
    flags = ["--k", "2"] if extra else []
    subprocess.run([cli, "run", "--algo", algo, "--func", "rosenbrock", "--dim", str(n), "--budget",
                    str(budget), "--seed", str(seed), "--lower", lower, "--upper", upper, "--out",
                    str(tmp_path / "run")] + flags, check=True, capture_output=True)
    want = read_history(tmp_path / "run" / "history.csv")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        r = sges.minimize(sges.functions.make("rosenbrock", n), sges.initial_point(seed, n), algo=algo,
                          budget=budget, seed=seed, lower=[float(v) for v in lower.split(",")],
                          upper=float(upper), **extra)
    for c, column in want.items():
        assert same_bits(r.history[c], column), c


def test_x0_outside_the_box_warns_as_pycma_does_and_starts_from_its_projection():
    with pytest.warns(UserWarning, match=r"x0\[1\] = 5 is above upper = 1 \(1 of 3 coordinates outside\)"):
        es = sges.VanillaES(np.array([0.0, 5.0, 0.5]), lower=-1, upper=1, seed=1, noise_table=SMALL_TABLE)
    assert list(es.mean) == [0.0, 1.0, 0.5]
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        sges.CMAES(np.zeros(3), lower=-1, upper=1, seed=1)  # inside: no warning


@pytest.mark.parametrize("kwargs,message", [
    ({"lower": 1, "upper": 1}, r"lower=1 is refused: must be < upper = 1"),
    ({"lower": [0, 2, 0], "upper": [1, 1, 1]}, r"lower=2 is refused: must be < upper\[1\] = 1 \(coordinate 1\)"),
    ({"lower": [0, 0]}, r"lower=0,0 is refused: must have 1 entry or n = 3, not 2"),
    ({"upper": np.nan}, r"upper=nan is refused: must be a finite number"),
    ({"upper": [1, np.inf, 2]}, r"upper=1,inf,2 is refused: has entry 1 = inf"),
])
def test_refusals_name_the_keyword_and_the_value(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sges.CMAES(np.zeros(3), seed=1, **kwargs)
    with pytest.raises(TypeError, match="keyword lower takes numbers"):
        sges.CMAES(np.zeros(3), seed=1, lower=["a", "b", "c"])
    with pytest.raises(ValueError, match="must be a number or 1-D"):
        sges.CMAES(np.zeros(3), seed=1, lower=np.zeros((3, 1)))


@pytest.mark.parametrize("cls", [sges.SGES, sges.CMAES])
def test_a_pickled_bounded_strategy_continues_bit_identically(cls):
    def run(es, iterations):
        for _ in range(iterations):
            X = es.ask()
            es.tell(X, ((X - CENTER) ** 2).sum(axis=1))

    es = cls(np.clip(np.zeros(N), LOWER, UPPER), lower=LOWER, upper=UPPER, seed=7, sigma=0.2, **options(cls))
    run(es, 10)
    copy = pickle.loads(pickle.dumps(es))
    run(es, 10)
    run(copy, 10)
    assert same_bits(es.mean, copy.mean)
    assert same_bits(es.ask(), copy.ask())


def test_options_describe_the_bounds_as_lists_of_numbers_empty_by_default():
    for algo in sges.algorithms():
        fields = {f["keyword"]: f for f in sges.options(algo)}
        for keyword in ("lower", "upper"):
            assert fields[keyword]["kind"] == "numbers"
            assert fields[keyword]["default"] == []
