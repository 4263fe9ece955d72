"""Exceptions raised by f keep their type and the history so far; Ctrl-C returns the partial result."""

import textwrap

import numpy as np
import pytest

import sges
from conftest import SMALL_TABLE, interrupted_output


class Boom(Exception):
    pass


def test_exception_in_f_keeps_its_type_iteration_and_history():
    calls = [0]

    def f(x):
        calls[0] += 1
        if calls[0] == 1 + 2 * 21 + 5:  # 3rd iteration: row 0's loss, then 20 evaluations + 1 loss each
            raise Boom("no value here")
        return float(x @ x)

    with pytest.raises(Boom, match="no value here") as info:
        sges.minimize(f, np.ones(5), seed=1, pop=10, k=2, noise_table=SMALL_TABLE)
    e = info.value
    assert e.iteration == 3
    assert any("iteration 3" in note for note in getattr(e, "__notes__", [str(e)]))
    assert e.result.iterations == 2 and len(e.result.history["loss"]) == 3


def test_exception_in_vectorized_f_and_in_callback():
    def f(X):
        raise KeyError("vectorized")

    with pytest.raises(KeyError) as info:
        sges.minimize(f, np.ones(5), seed=1, vectorized=True, k=2, noise_table=SMALL_TABLE)
    assert info.value.result.iterations == 0

    def callback(row):
        if row["iteration"] == 4:
            raise ZeroDivisionError("from the callback")

    with pytest.raises(ZeroDivisionError) as info:
        sges.minimize(sges.functions.Sphere(5), np.ones(5), seed=1, callback=callback,
                      k=2, noise_table=SMALL_TABLE)
    assert info.value.result.iterations == 4


def test_wrong_return_of_f_is_a_clear_error():
    with pytest.raises(ValueError, match="one per row"):
        sges.minimize(lambda X: X.sum(), np.ones(5), seed=1, vectorized=True, k=2, noise_table=SMALL_TABLE)
    with pytest.raises(TypeError, match="real number"):
        sges.minimize(lambda x: "x", np.ones(5), seed=1, k=2, noise_table=SMALL_TABLE)


def test_callback_can_stop_the_run():
    r = sges.minimize(sges.functions.Sphere(5), np.ones(5), seed=1, k=2, noise_table=SMALL_TABLE,
                      callback=lambda row: row["iteration"] < 7)
    assert r.iterations == 7 and r.termination == "user_stopped"


SCRIPT = textwrap.dedent("""
    import sys, time
    import numpy as np
    import sges
    n = 200
    if sys.argv[1] == "builtin":
        f = sges.functions.Sphere(n)
    else:
        g = sges.functions.Sphere(n)
        def f(x):
            time.sleep(1e-4)
            return g(x)
    x0 = sges.initial_point(1, n)
    print("started", flush=True)  # no callback: the loop itself must notice the signal
    r = sges.minimize(f, x0, seed=1, budget=10**12, noise_table=1 << 20)
    print("done", r.termination, r.iterations, len(r.history["loss"]), flush=True)
""")


@pytest.mark.parametrize("kind", ["builtin", "python"])
def test_sigint_returns_the_partial_result(tmp_path, kind):
    script = tmp_path / "run.py"
    script.write_text(SCRIPT)
    words = interrupted_output(script, kind)
    assert words[0] == "done" and words[1] == "user_stopped", out
    iterations, rows = int(words[2]), int(words[3])
    assert iterations >= 1 and rows == iterations + 1
