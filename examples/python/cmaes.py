"""CMA-ES on Rosenbrock, through minimize and through ask/tell, with the same seed and the same result."""

import numpy as np

import sges

n = 20
f = sges.functions.Rosenbrock(n)      # evaluated in C++, without the GIL
x0 = np.zeros(n)
r = sges.minimize(f, x0, algo="cmaes", budget=30_000, seed=3, sigma=0.5, max_iterations=300)
print("minimize: f = %.3g after %d iterations (%s)" % (r.final_loss, r.iterations, r.termination))

es = sges.CMAES(x0, seed=3, sigma=0.5)  # lambda = 2 * pop = 100 as sges run takes it
for _ in range(r.iterations):
    X = es.ask()
    es.tell(X, f(X))
assert np.array_equal(es.mean, r.mean)  # the same iterates, bit for bit
print("ask/tell: the same mean after %d iterations; f(mean) = %.3g" % (es.iteration, f(es.mean)))
assert f(es.mean) < f(x0)
