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


def test_resultant_magnitudes_by_hand_and_by_pythagoras():
    # |F| of components (3 cos, 4 sin) over one revolution: peak 4 (at theta1 = 90 deg, a
    # sample); mean of |F|^2 = (9 + 16) / 2, so RMS = sqrt(12.5) = sqrt(RMS_x^2 + RMS_y^2),
    # and F_j of |F| is sqrt(F_jx^2 + F_jy^2) (eq. 51 sums squares)
    from fourbar.measures import resultant_measures

    t = np.linspace(0.0, 0.2, 201)
    th = 10 * np.pi * t
    s = {"t": t, "X_O1": 3 * np.cos(th), "Y_O1": 4 * np.sin(th)}
    m = resultant_measures(s, {"F_O1": ("X_O1", "Y_O1")})["F_O1"]
    parts = response_measures(s, names=["X_O1", "Y_O1"])
    assert m["peak"] == pytest.approx(4.0, rel=1e-14)
    assert m["rms"] == pytest.approx(np.sqrt(12.5), rel=1e-13)
    assert m["rms"] == pytest.approx(np.hypot(parts["X_O1"]["rms"], parts["Y_O1"]["rms"]), rel=1e-13)
    assert m["F_j"] == pytest.approx(np.hypot(parts["X_O1"]["F_j"], parts["Y_O1"]["F_j"]), rel=1e-13)
    assert m["unit"] == "N"


def test_a_run_reports_every_resultant_of_its_linkage(capsys, tmp_path):
    # B1's F_O1 peak from the series by hand; the summary flags what got worse
    from tests.helpers import run_cli

    code, out, err = run_cli(capsys, "optimize", "--case", "1", "--algorithm", "cs", "--evaluations", 60,
                             "--quiet", "--out", tmp_path)  # fmt: skip
    assert code == 0, err
    import json

    r = json.loads((tmp_path / "result.json").read_text())
    assert set(r["resultants"]) == set(r["original_resultants"]) == {"F_O1", "F_O2", "F_O3", "F_O4", "F_sh"}
    s = fourbar.responses(ORIGINAL)
    assert r["original_resultants"]["F_sh"]["peak"] == pytest.approx(
        np.max(np.hypot(s["F_shx"], s["F_shy"])), rel=1e-12
    )
    worse = [n for n in fourbar.RESPONSES if r["reduction_percent"][n] < 0]
    line = next(l for l in out.splitlines() if l.startswith("worse than the original:"))
    assert all(f"{n} F_j" in line for n in worse) and (worse or "nothing" in line)
    assert any(l.startswith("buildable by adding counterweights to the original links: ") for l in out.splitlines())
