"""Shared test helpers: random designs in the brief's boxes, and the oracles."""
import numpy as np
import pytest

from fourbar import benchmark


def random_designs(rng, n, box="b1"):
    """``n`` designs drawn uniformly in one of the brief's boxes, shape (n, 16)."""
    b = benchmark.BOUNDS[box]
    return b[:, 0] + rng.random((n, 16)) * (b[:, 1] - b[:, 0])


def amplitude_error(a, b):
    """max_i |a_i - b_i| / max_i |b_i| along the last axis (relative to the amplitude,
    since pointwise relative errors are meaningless at zero crossings)."""
    a, b = np.asarray(a), np.asarray(b)
    amp = np.max(np.abs(b), axis=-1)
    return np.max(np.abs(a - b), axis=-1) / np.where(amp > 0, amp, 1.0)


@pytest.fixture(scope="session")
def derivation():
    from derive.kane import derive
    return derive()
