"""Shared fixtures: the command line to compare against, and small helpers."""

import os
import pathlib
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


def _cli():
    given = os.environ.get("SGES_CLI")
    if given:
        return pathlib.Path(given)
    return ROOT / "build" / "apps" / "sges" / "sges"


@pytest.fixture(scope="session")
def cli():
    """The sges command line (SGES_CLI, or build/apps/sges/sges); skips the test if it is not built."""
    path = _cli()
    if not path.exists():
        pytest.skip("the sges command line is not built (%s)" % path)
    return str(path)


def same_bits(a, b):
    """True if two float arrays are equal bit for bit (NaN equal to NaN)."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    b = np.ascontiguousarray(b, dtype=np.float64)
    return a.shape == b.shape and np.array_equal(a.view(np.uint64), b.view(np.uint64))


# A small noise table (2^20 doubles, 8 MiB), the default up to n = 1024, set where n does not fix it.
SMALL_TABLE = 1 << 20


def interrupted_output(script, *args, wait=0.5, timeout=60):
    """Runs script (a file) with args in a new Python, sends it SIGINT `wait` seconds after it prints
    "started", and returns the words it prints after that; fails the test if it does not exit with 0."""
    env = dict(os.environ)
    env.setdefault("SGES_MODEL_DIR", str(ROOT / "models"))
    proc = subprocess.Popen([sys.executable, str(script), *map(str, args)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    try:
        assert proc.stdout.readline().strip() == "started"
        time.sleep(wait)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=timeout)
    finally:
        proc.kill()
    assert proc.returncode == 0, err
    return out.split()
