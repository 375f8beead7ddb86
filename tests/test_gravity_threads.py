"""Gravity other than 9.81 and the thread count, against the Newton-Euler oracle.

The docs promise results that repeat bit for bit whatever the thread count; the
kernels go parallel for populations of 50 designs or more, so the populations
here are larger than that.
"""

import numba
import numpy as np
import pytest

import fourbar
from tests.helpers import amplitude_error, random_designs
from tests.reference import newton_euler

GRAVITIES = [0.0, 1.62, 24.79]  # none, the Moon's, Jupiter's (m/s^2)


@pytest.fixture(scope="module")
def designs():
    X = random_designs(np.random.default_rng(2024), 64, "b1")
    return np.vstack([fourbar.benchmark.ORIGINAL, X])


@pytest.mark.parametrize("g", GRAVITIES)
def test_responses_follow_the_oracle_at_other_gravities(g):
    x = fourbar.benchmark.ORIGINAL
    r = fourbar.responses(x, g=g)
    ref = newton_euler.responses(x, g=g)
    for name in fourbar.RESPONSES:
        assert amplitude_error(r[name], ref[name]) < 1e-9, name


def test_gravity_enters_the_reactions_but_not_the_shaking_loads():
    # The shaking force and moment are inertial (gravity excluded) by definition; the
    # reactions change with g, and linearly: f(g) = f(0) + g * df/dg.
    x = fourbar.benchmark.ORIGINAL
    r0, r1, r2 = (fourbar.responses(x, g=g) for g in (0.0, 9.81, 19.62))
    for name in ("F_shx", "F_shy", "M_sh"):
        np.testing.assert_array_equal(r0[name], r1[name])
    for name in ("Y_O1", "Y_O4", "M1"):
        assert np.max(np.abs(r1[name] - r0[name])) > 1e-3, name
        np.testing.assert_allclose(r2[name] - r1[name], r1[name] - r0[name], rtol=1e-9, atol=1e-9)


@pytest.mark.parametrize("g", [0.0, 3.71])
def test_objectives_of_a_population_follow_the_oracle_at_other_gravities(designs, g):
    F = fourbar.objectives(designs[:12], g=g)
    for x, f in zip(designs[:12], F):
        np.testing.assert_allclose(f, newton_euler.objectives(x, g=g), rtol=1e-9)


def test_one_and_two_threads_give_the_same_bits_and_the_oracle(designs):
    assert len(designs) >= 50  # the parallel path of the kernel
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba was started with one thread (NUMBA_NUM_THREADS=1)")
    saved = numba.get_num_threads()
    try:
        out = {}
        for threads in (1, 2):
            numba.set_num_threads(threads)
            out[threads] = (fourbar.objectives(designs), fourbar.objectives(designs, g=1.62))
    finally:
        numba.set_num_threads(saved)
    (a, ag), (b, bg) = out[1], out[2]
    np.testing.assert_array_equal(a, b)
    np.testing.assert_array_equal(ag, bg)
    for i in (0, 17, 63):
        np.testing.assert_allclose(a[i], newton_euler.objectives(designs[i]), rtol=1e-9)
        np.testing.assert_allclose(ag[i], newton_euler.objectives(designs[i], g=1.62), rtol=1e-9)
