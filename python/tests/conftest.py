"""Shared fixtures: the command line to compare against, and small helpers."""

import os
import pathlib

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


# A small noise table (2^20 doubles, 8 MiB) keeps tests that do not compare with sges run fast.
SMALL_TABLE = 1 << 20
