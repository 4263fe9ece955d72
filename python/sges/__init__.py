"""sges: gradient-estimating evolution strategies with a C++ core.

Self-Guided ES (Liu, Li & Qian, IJCAI-20), Vanilla ES, Guided ES, ASEBO, CMA-ES and sep-CMA-ES, driven by
ask/tell or by :func:`minimize`, and linear policies trained by :mod:`sges.rl`.

>>> import numpy as np, sges
>>> es = sges.SGES(np.ones(10), seed=1)
>>> X = es.ask()                      # (m, n) float64
>>> es.tell(X, (X ** 2).sum(axis=1))  # one value per row

The keyword arguments of every strategy come from the C++ options descriptions (the flags of ``sges run``
with ``_`` for ``-``): see :func:`options` and docs/python.md.
"""

import os as _os

# An installed package carries the MuJoCo models (setup.py copies them): the library finds them through
# SGES_MODEL_DIR, which is left alone when it is set.
_models = _os.path.join(_os.path.dirname(__file__), "models")
if not _os.environ.get("SGES_MODEL_DIR") and _os.path.isdir(_models):
    _os.environ["SGES_MODEL_DIR"] = _models

from . import _sges  # noqa: E402
from ._sges import Result, initial_point, functions  # noqa: E402

__all__ = [
    "SGES", "VanillaES", "GuidedES", "ASEBO", "CMAES", "SepCMAES", "Strategy", "Result",
    "minimize", "initial_point", "functions", "options", "algorithms", "rl",
]
__version__ = _sges.__version__
HAS_MUJOCO = _sges.HAS_MUJOCO

_ALGORITHMS = {a["name"]: a for a in _sges._algorithms}


def algorithms():
    """Return the names of the algorithms ``minimize`` takes as ``algo``."""
    return list(_ALGORITHMS)


def options(algo="sges"):
    """Return the keyword arguments of an algorithm as a list of dicts.

    Each dict has ``keyword``, ``key`` (the ``sges run`` flag), ``doc``, ``kind``, ``default`` and
    ``accepted`` (what the check accepts, in words).  ``sigma``, ``lr`` and ``warmup`` default to
    0.01/sqrt(n), 0.5/n and k, and CMA-ES's population to 2 * pop, as for ``sges run``.
    """
    return [dict(f) for f in _ALGORITHMS[_canonical(algo)]["fields"]]


def _canonical(algo):
    for name, a in _ALGORITHMS.items():
        if algo in (name, name.replace("-", "_"), a["class_name"]) or algo.lower() == a["class_name"].lower():
            return name
    raise ValueError("algo=%r is not one of %s" % (algo, ", ".join(_ALGORITHMS)))


class Strategy(_sges.Strategy):
    """An ask/tell strategy. Use a subclass: SGES, VanillaES, GuidedES, ASEBO, CMAES or SepCMAES."""

    _algo = None

    def __init__(self, x0, **options):
        if self._algo is None:
            raise TypeError("sges.Strategy is abstract: use SGES, VanillaES, GuidedES, ASEBO, CMAES "
                            "or SepCMAES")
        super().__init__(self._algo, x0, options)
        self._built = True

    def __setstate__(self, state):
        super().__setstate__(state)
        self._built = True

    def __repr__(self):
        if not self.__dict__.get("_built"):
            return "<sges.%s, not built>" % type(self).__name__
        return "sges.%s(n=%d, seed=%d, iteration=%d)" % (
            type(self).__name__, self.n, self.seed, self.iteration)


def _strategy_class(name):
    a = _ALGORITHMS[name]
    lines = [
        a["description"] + ".",
        "",
        "sges.%s(x0, **options): x0 is the start (1-D); the options are keyword arguments:" % a["class_name"],
        "",
    ]
    for f in a["fields"]:
        lines.append("    %s (default %r): %s; %s" % (f["keyword"], f["default"], f["doc"], f["accepted"]))
    lines += [
        "",
        "Without sigma, lr or warmup: 0.01/sqrt(n), 0.5/n and k, as `sges run` takes them.",
        "Without a seed, one is drawn (the seed attribute tells it).",
    ]
    return type(a["class_name"], (Strategy,), {"_algo": name, "__doc__": "\n".join(lines),
                                               "__module__": __name__})


SGES = _strategy_class("sges")
VanillaES = _strategy_class("es")
GuidedES = _strategy_class("ges")
ASEBO = _strategy_class("asebo")
CMAES = _strategy_class("cmaes")
SepCMAES = _strategy_class("sep-cmaes")


def minimize(f, x0, algo="sges", budget=100_000, seed=None, vectorized=False, target=None,
             max_seconds=None, callback=None, threads=1, max_iterations=None, **options):
    """Minimise f from x0 with one strategy; return a :class:`Result`.

    f is a built-in function (``sges.functions.Sphere(n)``, ...: the whole run is C++, the GIL released,
    on ``threads`` threads), or a Python callable taking one point (a 1-D array) and returning a float, or
    with ``vectorized=True`` taking an (m, n) batch and returning m values (called once per iteration).
    A Python f runs on the calling thread whatever ``threads`` says.

    The run stops at the ``budget`` of evaluations, at ``max_iterations``, once the loss is at or below
    ``target``, after ``max_seconds``, when the strategy stops itself, or when ``callback(row)`` (a dict of
    the history row and the mean, after every iteration) returns False or raises StopIteration.  Ctrl-C
    ends it after the current iteration and returns the result so far (``termination == 'user_stopped'``).
    An exception raised by f propagates with its own type, a note naming the iteration, and the result so
    far as its ``result`` attribute.

    The remaining keyword arguments are the algorithm's options (see :func:`options`).  With
    ``x0 = sges.initial_point(seed, n)`` and a built-in function the history equals ``sges run``'s with
    the same seed, bit for bit.
    """
    return _sges._minimize(f, x0, _canonical(algo), float(budget), seed, bool(vectorized), target,
                           max_seconds, callback, int(threads), max_iterations, options)


from . import rl  # noqa: E402  (rl needs the names above)
