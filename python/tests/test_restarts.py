"""CMA-ES with restarts from Python: the keywords, the runs' records, pickling after a restart, `sges run`."""

import csv
import pickle
import subprocess

import numpy as np
import pytest

import sges
from conftest import same_bits


def rastrigin(X):
    return 10 * X.shape[1] + (X ** 2 - 10 * np.cos(2 * np.pi * X)).sum(axis=1)


def test_ipop_ask_tell_doubles_the_population_and_records_its_runs():
    es = sges.CMAES(np.zeros(4), seed=3, sigma=2.0, lambda_=8, restarts="ipop")
    assert es.options["restarts"] == "ipop" and es.options["restart_factor"] == 2.0
    while len(es.restarts) < 4:
        es.tell(rastrigin(es.ask()))
    runs = es.restarts
    assert [r["population"] for r in runs] == [8, 16, 32, 64]
    assert [r["regime"] for r in runs] == ["first", "large", "large", "large"]
    assert all(r["stop"] for r in runs[:-1]) and runs[-1]["stop"] == ""
    assert sum(r["evaluations"] for r in runs) == es.result.evaluations
    assert es.ask().shape == (64, 4)
    assert es.result.restarts == runs
    assert sges.CMAES(np.zeros(4), seed=3).restarts == []


def test_pickled_after_a_restart_continues_identically():
    es = sges.CMAES(np.zeros(5), seed=4, sigma=2.0, lambda_=8, restarts="bipop")
    while len(es.restarts) < 3:
        es.tell(rastrigin(es.ask()))
    copy = pickle.loads(pickle.dumps(es))
    while len(es.restarts) < 5:
        X, Y = es.ask(), copy.ask()
        assert np.array_equal(X, Y)
        es.tell(rastrigin(X))
        copy.tell(rastrigin(Y))
    assert copy.restarts == es.restarts and copy.iteration == es.iteration


def test_refused_restart_options_name_their_keyword():
    with pytest.raises(ValueError, match=r"restart_factor=1"):
        sges.CMAES(np.zeros(3), restarts="ipop", restart_factor=1.0)
    with pytest.raises(ValueError, match=r"restarts=sometimes"):
        sges.CMAES(np.zeros(3), restarts="sometimes")
    with pytest.raises(ValueError, match=r"max_restarts=2 is refused: has no effect with restarts = none"):
        sges.SepCMAES(np.zeros(3), max_restarts=2)


def test_minimize_with_restarts_equals_sges_run(cli, tmp_path):
    n, budget, seed = 5, 20000, 7
    subprocess.run([cli, "run", "--algo", "cmaes", "--func", "rastrigin", "--dim", str(n), "--budget",
                    str(budget), "--seed", str(seed), "--lambda", "8", "--sigma", "2", "--restarts", "bipop",
                    "--out", str(tmp_path / "run")], check=True, capture_output=True)
    with open(tmp_path / "run" / "history.csv") as f:
        want = [float(r["loss"]) for r in csv.DictReader(f)]
    with open(tmp_path / "run" / "restarts.csv") as f:
        runs = list(csv.DictReader(f))
    r = sges.minimize(sges.functions.Rastrigin(n), sges.initial_point(seed, n), algo="cmaes", budget=budget,
                      seed=seed, lambda_=8, sigma=2.0, restarts="bipop")
    assert same_bits(r.history["loss"], np.array(want))
    assert [x["population"] for x in r.restarts] == [int(x["population"]) for x in runs]
    assert [x["regime"] for x in r.restarts] == [x["regime"] for x in runs]
    assert len(runs) >= 3
