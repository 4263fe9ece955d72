"""Drive a strategy by hand: ask for a batch, evaluate it vectorised with numpy, tell the values."""

import numpy as np

import sges


def rastrigin(X):
    """Rastrigin on every row of X (an (m, n) batch): m values."""
    return 10 * X.shape[1] + (X * X - 10 * np.cos(2 * np.pi * X)).sum(axis=1)


n = 200
es = sges.SGES(sges.initial_point(1, n), seed=1, lr=0.01 / n)
start = rastrigin(es.mean[None, :])[0]
while es.result.evaluations < 20_000 and not es.stop():
    X = es.ask()          # a new (m, n) float64 array of candidates
    es.tell(X, rastrigin(X))
end = rastrigin(es.mean[None, :])[0]
h = es.history            # the columns of sges run's history.csv (plus fmin, the batch's least value)
print("iterations %d, f(mean) %.1f -> %.1f, alpha now %.3f" % (es.iteration, start, end, h["alpha"][-1]))
assert end < start
