"""Minimise your own numpy function with SGES (the README's Python example)."""

import numpy as np

import sges


def ellipsoid(x):
    """A 100-D ill-conditioned quadratic: sum_i 10^(3 i / (n-1)) x_i^2."""
    return float(np.dot(np.logspace(0, 3, x.size), x * x))


x0 = np.ones(100)
result = sges.minimize(ellipsoid, x0, algo="sges", budget=20_000, seed=7, lr=1e-4)
print("f(x0) = %.1f -> f = %.3f after %d evaluations (%s)" % (
    ellipsoid(x0), result.final_loss, result.evaluations, result.termination))
assert result.final_loss < 0.5 * ellipsoid(x0)
