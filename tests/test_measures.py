"""Peak, RMS and F_j of the responses (fourbar.measures) against closed forms."""

import numpy as np
import pytest

import fourbar
from fourbar.linkages.fourbar.benchmark import ORIGINAL
from fourbar.measures import column, response_measures


def test_sinusoid_closed_forms():
    # f = A sin(theta1) over the default grid (one revolution, 201 samples):
    # peak A (theta1 = 90 deg is a sample), RMS A / sqrt(2),
    # F_j = A sqrt(sum_{i=0..200} sin^2(2 pi i / 200)) / 200 = A sqrt(100) / 200 = A / 20
    A = 3.0
    t = np.linspace(0.0, 0.2, 201)
    m = response_measures({"t": t, "F_shx": A * np.sin(10 * np.pi * t)}, names=["F_shx"])["F_shx"]
    assert m["peak"] == pytest.approx(A, rel=1e-14)
    assert m["rms"] == pytest.approx(A / np.sqrt(2), rel=1e-13)
    assert m["F_j"] == pytest.approx(A / 20, rel=1e-13)
    assert m["unit"] == "N"


def test_F_j_is_the_objective_and_rms_the_period_mean():
    s = fourbar.responses(ORIGINAL)
    m = response_measures(s)
    F = fourbar.objectives(ORIGINAL)
    for j, n in enumerate(fourbar.RESPONSES):
        assert m[n]["F_j"] == pytest.approx(F[j], rel=1e-12)
        f = s[n][:-1]  # one period: the last sample repeats the first
        assert m[n]["rms"] == pytest.approx(np.sqrt(np.mean(f * f)), rel=1e-9)
        assert m[n]["peak"] == np.max(np.abs(s[n]))
    assert m["M1"]["unit"] == "N m" and column("M1", "peak") == "M1 peak [N m]"
