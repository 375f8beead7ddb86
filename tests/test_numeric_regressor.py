"""The numerical regressor of tests/reference against the Newton-Euler oracle, and
``fourbar.regressor`` (issue 10, item 1) against it once that exists."""

import numpy as np
import pytest

import fourbar
from tests.helpers import random_designs
from tests.reference import newton_euler as ne
from tests.reference import numeric_regressor as nr


def _series(x):
    r = ne.responses(x)
    return np.array([r[n] for n in ne.RESPONSES])


def test_numeric_regressor_times_phi_is_the_oracles_responses():
    for x in random_designs(np.random.default_rng(3), 3):
        f = _series(x)
        Yphi = nr.regressor(x[:4]) @ nr.inertial_parameters(x)
        amp = np.max(np.abs(f), axis=1, keepdims=True)
        assert np.max(np.abs(Yphi - f) / amp) < 1e-12


def test_inertial_parameters_and_design_of_are_inverse():
    x = random_designs(np.random.default_rng(4), 1)[0]
    np.testing.assert_allclose(nr.design_of(x[:4], nr.inertial_parameters(x)), x, rtol=1e-12, atol=1e-15)


@pytest.mark.skipif(not hasattr(fourbar, "regressor"), reason="fourbar.regressor not built yet")
def test_library_regressor_and_its_length_derivatives_match_the_numerical_one():
    L = fourbar.benchmark.ORIGINAL[:4] * np.array([1.05, 0.97, 1.02, 0.99])
    Y, dY = fourbar.regressor(L, derivatives=True)
    Yn, dYn = nr.regressor(L, derivatives=True)
    assert np.max(np.abs(Y - Yn)) < 1e-12 * np.max(np.abs(Yn))
    assert np.max(np.abs(dY - dYn)) < 1e-6 * np.max(np.abs(dYn))
