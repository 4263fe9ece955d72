"""The same seed gives the same history as `sges run`, bit for bit (every column but seconds)."""

import csv
import subprocess

import numpy as np
import pytest

import sges
from conftest import same_bits

COLUMNS = ["iteration", "evaluations", "loss", "alpha", "subspace_fraction", "cosine", "variance"]


def read_history(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    out = {}
    for c in COLUMNS:
        values = [float(r[c]) if r[c] != "" else np.nan for r in rows]
        out[c] = np.array(values)
    return out


@pytest.mark.parametrize("algo,func,extra", [
    ("sges", "sphere", {}),
    ("es", "rastrigin", {"lr": 1e-4}),
    ("cmaes", "rosenbrock", {"pop": 6}),
])
def test_minimize_equals_sges_run(cli, tmp_path, algo, func, extra):
    n, budget, seed = 40, 3000, 11
    flags = []
    for k, v in extra.items():
        flags += ["--" + k.replace("_", "-"), str(v)]
    subprocess.run([cli, "run", "--algo", algo, "--func", func, "--dim", str(n), "--budget", str(budget),
                    "--seed", str(seed), "--out", str(tmp_path / "run")] + flags,
                   check=True, capture_output=True)
    want = read_history(tmp_path / "run" / "history.csv")
    f = sges.functions.make(func, n)
    r = sges.minimize(f, sges.initial_point(seed, n), algo=algo, budget=budget, seed=seed, **extra)
    assert len(r.history["iteration"]) == len(want["iteration"]) > 5
    for c in COLUMNS:
        assert same_bits(r.history[c], want[c]), c
