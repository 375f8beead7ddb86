"""The closed-form whole-revolution condition and kinematic facts (fourbar.linkages.fourbar.assembly)
against dense sampling by the generated kernels, and their use by the evaluator.

Expected values come from elsewhere than fourbar.linkages.fourbar.assembly: the generated kernels'
own per-sample assembly test and loop closure (derived by derive/), the law of
cosines by hand, and the geometric fact that a dyad of reach L2 + L3 cannot span
a distance L1 + L4 > L2 + L3.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import fourbar
from fourbar.generated import kernels
from fourbar.grid import G
from fourbar.linkages.fourbar import assembly
from fourbar.linkages.fourbar.benchmark import ORIGINAL

length = st.floats(0.02, 1.0)
lengths = st.tuples(length, length, length, length)
unit = st.floats(0.0, 1.0)


@st.composite
def turning(draw, double_crank=st.booleans(), gap=1e-3):  # noqa: B008 (a strategy, drawn below)
    """Lengths (m) whose crank turns: |L2 - L3| and L2 + L3 at least ``gap`` inside."""
    short = 0.02 + 0.2 * draw(unit)
    ground = short + 0.05 + 0.9 * draw(unit)
    span = ground - short - 2 * gap
    diff = (2 * draw(unit) - 1) * span
    total = short + ground + gap + 1.5 * draw(unit)
    L1, L4 = (ground, short) if draw(double_crank) else (short, ground)
    return (L1, (total + diff) / 2, (total - diff) / 2, L4)


def design(L):
    x = ORIGINAL.copy()
    x[:4] = L
    return x


def margin(L):
    """Distance (m) of the lengths from the boundary of the closed-form condition."""
    L1, L2, L3, L4 = L
    return min(abs(L2 + L3 - L1 - L4), abs(abs(L4 - L1) - abs(L2 - L3)))


N_DENSE = 20000


def grid_resolves(L, n=N_DENSE):
    """True when the samples of kernel_turns nearest to 0 and 180 deg already decide as
    the extremes do (|O2O4| at pi/n from them, by the law of cosines), 1e-9 m clear."""
    L1, L2, L3, L4 = L
    r = lambda t: math.sqrt(L1**2 + L4**2 - 2 * L1 * L4 * math.cos(t))  # noqa: E731
    near0, nearpi = r(math.pi / n), r(math.pi - math.pi / n)
    return (
        margin(L) > 1e-9
        and min(abs(near0 - abs(L2 - L3)), abs(nearpi - L2 - L3)) > 1e-9
        and (abs(L2 - L3) < near0) == (abs(L2 - L3) < abs(L4 - L1))
        and (nearpi < L2 + L3) == (L1 + L4 < L2 + L3)
    )


def kernel_turns(x, n=N_DENSE):
    """The generated kernel's own test, at n crank angles that miss 0 and 180 deg."""
    th = 2 * np.pi * (np.arange(n) + 0.5) / n
    out = np.empty((1, 12))
    kernels.objectives(x[None, :], np.cos(th), np.sin(th), 10 * np.pi, G, out)
    return bool(np.all(np.isfinite(out)))


@settings(max_examples=200, deadline=None)
@given(lengths)
def test_closed_form_matches_dense_sampling(L):
    # where the grid cannot resolve the boundary, test_grid_no_longer_decides_feasibility
    assume(grid_resolves(L))
    x = design(L)
    assert bool(assembly.full_rotation(x)) == kernel_turns(x)


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[st.integers(1, 8)] * 4))
def test_full_rotation_is_strict_grashof_with_crank_or_ground_shortest(L):
    # integer lengths hit the equalities (change points, equal shortest links) often
    x = design(np.array(L, dtype=float))
    kind = assembly.grashof_type(x)
    assert bool(assembly.full_rotation(x)) == (kind in ("crank-rocker", "double-crank"))
    assert (kind == "crank-rocker") == (bool(assembly.full_rotation(x)) and L[0] < L[3])


@settings(max_examples=300, deadline=None)
@given(st.tuples(*[st.integers(1, 8)] * 4))
def test_compiled_mask_is_strict_grashof_with_crank_or_ground_shortest(L):
    # the evaluator's compiled copy of the condition, against Grashof's classification
    x = design(np.array(L, dtype=float))
    out = np.ones((1, 3))
    assembly.inf_unless_full_rotation(x[None, :], out)
    turns = assembly.grashof_type(x) in ("crank-rocker", "double-crank")
    assert np.array_equal(out, np.ones((1, 3)) if turns else np.full((1, 3), np.inf))


def test_compiled_mask_by_hand():
    # rows: turns (1 + 4 < 3 + 3, |3 - 3| < 3); L1 + L4 = L2 + L3 (flat at 180 deg);
    # |L2 - L3| = |L4 - L1| (flat at 0 deg); a NaN length; only the masked rows change
    X = np.zeros((4, 16))
    X[:, :4] = [[1, 3, 3, 4], [1, 2, 3, 4], [1, 2, 4, 3], [np.nan, 3, 3, 4]]
    out = np.arange(8.0).reshape(4, 2)
    assembly.inf_unless_full_rotation(X, out)
    assert np.array_equal(out, [[0, 1], [np.inf, np.inf], [np.inf, np.inf], [np.inf, np.inf]])


def test_grid_no_longer_decides_feasibility():
    # L2 + L3 one micrometre short of L1 + L4: the dyad cannot span O2O4 at 180 deg
    short = ORIGINAL.copy()
    short[1] = ORIGINAL[0] + ORIGINAL[3] - ORIGINAL[2] - 1e-6
    long_ = short.copy()
    long_[1] += 2e-6
    for grid in ({"rpm": 310.0}, {"samples": 200}, {}):
        assert np.all(np.isinf(fourbar.objectives(short, **grid))), grid
        assert np.all(np.isfinite(fourbar.objectives(long_, **grid))), grid
        with pytest.raises(fourbar.InfeasibleDesign, match="cannot be assembled over a whole revolution.*L1 \\+ L4"):
            fourbar.responses(short, **grid)
    # the other inequality: |L2 - L3| not below |L4 - L1| (theta1 = 0 too short)
    folded = ORIGINAL.copy()
    folded[2] = ORIGINAL[1] - (ORIGINAL[3] - ORIGINAL[0]) - 1e-6
    assert np.all(np.isinf(fourbar.objectives(folded, rpm=310.0)))
    with pytest.raises(fourbar.InfeasibleDesign, match="\\|L2 - L3\\| < \\|L4 - L1\\|"):
        fourbar.responses(folded, rpm=310.0)


def test_population_rows_are_masked_individually():
    X = np.array([ORIGINAL, design([0.1, 0.2, 0.2, 0.35]), ORIGINAL])  # middle: L1+L4 > L2+L3
    F = fourbar.objectives(X, rpm=310.0)
    assert np.all(np.isinf(F[1])) and np.all(np.isfinite(F[[0, 2]]))
    assert np.array_equal(F[0], fourbar.objectives(ORIGINAL, rpm=310.0))


@settings(max_examples=60, deadline=None)
@given(turning())
def test_branch_and_transmission_angle_over_a_dense_revolution(L):
    x = design(L)
    assert assembly.full_rotation(x)
    s = fourbar.responses(x, samples=20001)  # theta1 = 0, ..., 360 deg: 0 and 180 are samples
    mu = np.mod(s["theta3"] - s["theta2"], 2 * np.pi)
    assert np.all((mu > 0) & (mu < np.pi))  # O3 on the left of O2 -> O4 throughout
    # one revolution brings coupler and rocker back (the branch closes on itself)
    for k in ("theta2", "theta3"):
        turns = (s[k][-1] - s[k][0]) / (2 * np.pi)
        assert abs(turns - round(turns)) < 1e-9
    lo, hi = assembly.transmission_angle_range(x)
    # the exact extremes bound the sampled angles, to rounding: 1e-12 was too tight for hypothesis's
    # L = (0.02, 0.0215, 0.94138, 0.94188) (links 47:1), where theta3 - theta2 exceeds hi by 1.17e-12
    assert mu.min() >= lo - 1e-10 and mu.max() <= hi + 1e-10
    assert mu.min() == pytest.approx(lo, abs=1e-9) and mu.max() == pytest.approx(hi, abs=1e-9)


@settings(max_examples=30, deadline=None)
@given(turning(double_crank=st.just(False)))
def test_rocker_swing_against_dense_revolution(L):
    x = design(L)
    f = assembly.kinematic_facts(x)
    assert f["grashof"] == "crank-rocker"
    s = fourbar.responses(x, samples=100001)
    th3 = np.degrees(s["theta3"])
    # quadratic near the extremes: the grid's error is < (dtheta1)^2 * max|theta3''|
    assert f["rocker_min_deg"] <= th3.min() + 1e-9 and th3.min() <= f["rocker_min_deg"] + 1e-4
    assert f["rocker_max_deg"] >= th3.max() - 1e-9 and th3.max() >= f["rocker_max_deg"] - 1e-4
    assert f["rocker_swing_deg"] == pytest.approx(th3.max() - th3.min(), abs=2e-4)
    # the crank angle at each extreme: where the dense rocker angle is nearest to it
    th1 = np.degrees(s["theta1"])
    for key, ref in (("crank_at_rocker_min_deg", np.argmin(th3)), ("crank_at_rocker_max_deg", np.argmax(th3))):
        assert math.remainder(f[key] - th1[ref], 360.0) == pytest.approx(0.0, abs=0.05)


def test_b1_facts_by_hand():
    f = assembly.kinematic_facts(ORIGINAL)
    assert f["grashof"] == "crank-rocker" and f["full_rotation"]
    # law of cosines at theta1 = 0 (|O2O4| = 0.25 m) and 180 deg (0.45 m)
    lo = math.degrees(math.acos((0.4**2 + 0.3**2 - 0.25**2) / (2 * 0.4 * 0.3)))
    hi = math.degrees(math.acos((0.4**2 + 0.3**2 - 0.45**2) / (2 * 0.4 * 0.3)))
    assert f["transmission_angle_min_deg"] == pytest.approx(lo, rel=1e-12)
    assert f["transmission_angle_max_deg"] == pytest.approx(hi, rel=1e-12)
    assert f["worst_transmission_angle_deg"] == pytest.approx(min(lo, 180 - hi), rel=1e-12)
    # rocker extremes: |O1O3| = L2 + L1 = 0.5 m or L2 - L1 = 0.3 m, |O4O3| = 0.3 m
    stretched = math.degrees(math.pi - math.acos((0.3**2 + 0.35**2 - 0.5**2) / (2 * 0.3 * 0.35)))
    folded = math.degrees(math.pi - math.acos((0.3**2 + 0.35**2 - 0.3**2) / (2 * 0.3 * 0.35)))
    assert f["rocker_min_deg"] == pytest.approx(stretched, rel=1e-12)
    assert f["rocker_max_deg"] == pytest.approx(folded, rel=1e-12)


def test_double_crank_has_no_rocker_extremes():
    x = design([0.35, 0.30, 0.40, 0.10])  # ground shortest
    f = assembly.kinematic_facts(x)
    assert f["grashof"] == "double-crank" and f["full_rotation"]
    assert f["rocker_swing_deg"] is None and f["time_ratio"] is None
    s = fourbar.responses(x, samples=2001)
    assert abs(s["theta3"][-1] - s["theta3"][0]) == pytest.approx(2 * np.pi, rel=1e-9)


def test_infeasible_facts():
    f = assembly.kinematic_facts(design([0.3, 0.4, 0.1, 0.35]))  # rocker shortest
    assert f["grashof"] == "rocker-crank" and not f["full_rotation"]
    assert f["transmission_angle_min_deg"] is None and f["rocker_swing_deg"] is None


@settings(max_examples=40, deadline=None)
@given(turning(), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi))
def test_positions_agree_with_kernel_kinematics(L, a1, a2, a3):
    x = design(L)
    x[4:7] = a1, a2, a3
    s = fourbar.responses(x, samples=61)
    p = assembly.positions(x, s["theta1"])
    L1, L2, L3, L4 = L
    e = lambda a: np.stack([np.cos(a), np.sin(a)], axis=-1)  # noqa: E731
    O2 = L1 * e(s["theta1"])
    np.testing.assert_allclose(p["O2"], O2, atol=1e-12)
    np.testing.assert_allclose(p["O3"], O2 + L2 * e(s["theta2"]), atol=1e-9)
    np.testing.assert_allclose(p["O3"], [L4, 0.0] + L3 * e(s["theta3"]), atol=1e-9)
    np.testing.assert_allclose(p["C3"], [L4, 0.0] + x[15] * e(s["theta3"] + a3), atol=1e-9)


def test_min_transmission_angle_constraint():
    worst = math.degrees(math.acos((0.4**2 + 0.3**2 - 0.25**2) / (2 * 0.4 * 0.3)))  # 38.62 deg
    assert np.all(np.isfinite(fourbar.objectives(ORIGINAL, min_transmission_angle=worst - 1e-6)))
    assert np.all(np.isinf(fourbar.objectives(ORIGINAL, min_transmission_angle=worst + 1e-6)))
    assert np.array_equal(fourbar.objectives(ORIGINAL, min_transmission_angle=0), fourbar.objectives(ORIGINAL))
    with pytest.raises(fourbar.InfeasibleDesign, match="transmission angle must stay within \\[40, 140\\]"):
        fourbar.responses(ORIGINAL, min_transmission_angle=40)
    fourbar.responses(ORIGINAL, min_transmission_angle=38)
    for bad in (-1, 91, float("nan"), True, "40"):
        with pytest.raises(ValueError, match="min_transmission_angle"):
            fourbar.objectives(ORIGINAL, min_transmission_angle=bad)
