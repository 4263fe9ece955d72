"""A pickled strategy continues bit-identically."""

import pickle

import pytest

import sges
from conftest import SMALL_TABLE, same_bits


@pytest.mark.parametrize("cls,opts", [
    (sges.SGES, {"pop": 6, "k": 3, "noise_table": SMALL_TABLE, "step": "adam"}),
    (sges.GuidedES, {"pop": 6, "k": 3, "noise_table": SMALL_TABLE}),
    (sges.ASEBO, {"pop": 6, "k": 3, "noise_table": SMALL_TABLE}),
    (sges.CMAES, {"pop": 4}),
])
def test_pickle_round_trip_continues_identically(cls, opts):
    f = sges.functions.Rosenbrock(12)
    es = cls(sges.initial_point(3, 12), seed=3, **opts)
    for _ in range(6):
        X = es.ask()
        es.tell(X, f(X))
    copy = pickle.loads(pickle.dumps(es))
    assert type(copy) is cls and copy.iteration == es.iteration
    assert copy.options == es.options
    for _ in range(6):
        X, Y = es.ask(), copy.ask()
        assert same_bits(X, Y)
        es.tell(X, f(X))
        copy.tell(Y, f(Y))
    assert same_bits(es.mean, copy.mean)
    assert same_bits(es.history["alpha"], copy.history["alpha"])
    assert es.result.fbest == copy.result.fbest


def test_pickled_between_ask_and_tell_asks_the_same_candidates():
    es = sges.SGES(sges.initial_point(5, 10), seed=5, pop=4, k=2, noise_table=SMALL_TABLE)
    for _ in range(3):
        X = es.ask()
        es.tell(X, (X ** 2).sum(axis=1))
    X = es.ask()
    copy = pickle.loads(pickle.dumps(es))
    assert same_bits(copy.ask(), X)
