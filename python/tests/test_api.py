"""Shapes, dtypes, keyword arguments and the errors for wrong ones."""

import numpy as np
import pytest

import sges
from conftest import SMALL_TABLE


def test_ask_returns_new_c_contiguous_float64_batch():
    es = sges.SGES(np.zeros(7), seed=3, pop=5, k=2, noise_table=SMALL_TABLE)
    X = es.ask()
    assert X.shape == (10, 7) and X.dtype == np.float64 and X.flags.c_contiguous and X.flags.writeable
    Y = es.ask()  # asking again before tell gives the same candidates in a new array
    assert Y is not X and np.array_equal(X, Y)
    F = (X ** 2).sum(axis=1)
    es.tell(X, F)
    assert es.iteration == 1 and es.result.evaluations == 10


def test_tell_values_of_any_real_dtype_and_layout():
    es = sges.VanillaES(np.ones(4), seed=1, pop=3, noise_table=SMALL_TABLE)
    X = es.ask()
    F = np.asfortranarray((X ** 2).sum(axis=1).astype(np.float32))
    es.tell(F)  # converted, not refused
    assert es.iteration == 1


def test_wrong_shapes_and_types_are_refused_clearly():
    es = sges.SGES(np.zeros(5), seed=2, pop=4, k=2, noise_table=SMALL_TABLE)
    with pytest.raises(ValueError, match="no candidates asked"):
        es.tell(np.zeros(8))
    X = es.ask()
    with pytest.raises(ValueError, match=r"shape \(8,\)"):
        es.tell(np.zeros(7))
    with pytest.raises(ValueError, match=r"shape \(8,\)"):
        es.tell(np.zeros((8, 1)))
    with pytest.raises(ValueError, match=r"X must have shape \(8, 5\)"):
        es.tell(X[:, :4], np.zeros(8))
    Z = X.copy()
    Z[3, 2] += 1.0
    with pytest.raises(ValueError, match="row 3, column 2"):
        es.tell(Z, np.zeros(8))
    with pytest.raises(TypeError, match="array of numbers"):
        es.tell(X, ["a"] * 8)
    with pytest.raises(ValueError, match="x0 must be 1-D"):
        sges.SGES(np.zeros((2, 2)))
    es.tell(X.copy(), (X ** 2).sum(axis=1))  # an equal copy of X is accepted


def test_keywords_come_from_the_options_description():
    keywords = {f["keyword"] for f in sges.options("sges")}
    assert {"sigma", "lr", "pop", "k", "warmup", "alpha_max", "fixed_alpha", "seed"} <= keywords
    es = sges.SGES(np.zeros(10), seed=5, k=3, alpha_max=0.7, fixed_alpha=False, step="adam", lr=0.1,
                   noise_table=SMALL_TABLE)
    o = es.options
    assert o["alpha_max"] == 0.7 and o["step"] == "adam" and o["lr"] == 0.1
    # the command line's defaults for n when not given
    d = sges.SGES(np.zeros(100), seed=5, k=7, noise_table=SMALL_TABLE).options
    assert d["sigma"] == 0.01 / np.sqrt(100) and d["lr"] == 0.5 / 100 and d["warmup"] == 7
    c = sges.CMAES(np.zeros(100), seed=5, pop=8).options
    assert c["lambda_"] == 16 and c["sigma"] == 0.01 / np.sqrt(100)
    # a reserved word takes PEP 8's trailing underscore; a renamed option's earlier keyword still works
    assert sges.CMAES(np.zeros(10), seed=5, lambda_=12).options["lambda_"] == 12
    assert sges.CMAES(np.zeros(10), seed=5, cmaes_pop=14).options["lambda_"] == 14


def test_refused_value_raises_value_error_naming_keyword_and_value():
    with pytest.raises(ValueError, match=r"alpha_max=1\.5"):
        sges.SGES(np.zeros(3), alpha_max=1.5)
    with pytest.raises(ValueError, match=r"step=sgdd .*sgd, momentum or adam"):
        sges.SGES(np.zeros(3), step="sgdd")
    with pytest.raises(ValueError, match=r"pop=0"):
        sges.CMAES(np.zeros(3), pop=0)
    with pytest.raises(ValueError, match=r"warmup=1 .*subspace_dim = 5"):
        sges.SGES(np.zeros(30), k=5, warmup=1, noise_table=SMALL_TABLE)


def test_unknown_keyword_raises_type_error():
    with pytest.raises(TypeError, match="unexpected keyword argument 'alpha_maximum'"):
        sges.SGES(np.zeros(3), alpha_maximum=0.5)
    with pytest.raises(TypeError, match="unexpected keyword argument 'k'"):
        sges.VanillaES(np.zeros(3), k=5)
    with pytest.raises(TypeError):
        sges.SGES(np.zeros(3), sigma=[1.0])


def test_stop_result_mean_and_history():
    es = sges.CMAES(np.full(6, 0.5), seed=9, pop=5)
    assert es.stop() == [] and not es.stop()
    for _ in range(3):
        X = es.ask()
        es.tell(X, (X ** 2).sum(axis=1))
    r = es.result
    assert r.iterations == 3 and r.evaluations == 30 and r.xbest.shape == (6,)
    assert r.fbest == pytest.approx(float((r.xbest ** 2).sum()), rel=1e-12)
    m = es.mean
    assert m.shape == (6,) and not m.flags.writeable
    with pytest.raises(ValueError):
        m[0] = 1.0
    h = es.history
    assert list(h)[:8] == ["iteration", "evaluations", "loss", "alpha", "subspace_fraction", "cosine",
                           "variance", "seconds"]
    assert h["iteration"].tolist() == [0, 1, 2, 3] and h["evaluations"].tolist() == [0, 10, 20, 30]
    assert h["fmin"][1:].min() == r.fbest


def test_functions_take_points_and_batches():
    f = sges.functions.Sphere(3)
    assert f(np.array([1.0, 2.0, 3.0])) == 14.0
    assert f(np.ones((4, 3))).tolist() == [3.0] * 4
    assert f.gradient([1.0, 0.0, 0.0]).tolist() == [2.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"shape \(3,\) or \(m, 3\)"):
        f(np.ones(4))
    assert sges.functions.make("rastrigin", 5).name == "rastrigin"
    assert sges.initial_point(7, 4).shape == (4,)
    assert np.array_equal(sges.initial_point(7, 4), sges.initial_point(7, 4))
