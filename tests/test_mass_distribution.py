"""The convex inner problem at fixed lengths, checked against independent sources.

Expected values come from the Newton-Euler oracle (tests/reference/newton_euler.py),
from the Berkof-Lowen force-balance conditions (a closed form), and from a closed-form
trade-off for the J_max method; never from the code under test.
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fourbar
from fourbar import mechanism
from fourbar.balancing.errors import BalancingError, NoFeasibleMassDistribution, SolverFailure, UnassemblableLengths
from fourbar.balancing.mass_distribution import solve_mass_distribution
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import layout_or_reference

CASES = {1: fourbar.RESPONSES[:8], 2: fourbar.RESPONSES[:9], 3: ("F_shx", "F_shy", "M_sh")}
MECH = mechanism.builtin("b1")
F0 = ne.objectives(MECH.original)
LAYOUT = layout_or_reference()


def _idx(names):
    return [fourbar.RESPONSES.index(n) for n in names]


def _solve(names, bounds=MECH.bounds, lengths=MECH.original[:4], **kw):
    idx = _idx(names)
    return solve_mass_distribution(LAYOUT, lengths, idx, F0[idx], bounds, grid=MECH.grid, **kw)


@pytest.fixture(scope="module")
def optima():
    return {c: _solve(CASES[c]) for c in (1, 2, 3)}


def _inside(x, bounds):
    return np.all(x >= bounds[:, 0]) and np.all(x <= bounds[:, 1])


@pytest.mark.parametrize("case", [1, 2, 3])
def test_optimum_reevaluated_by_newton_euler_gives_the_reported_value(optima, case):
    r = optima[case]
    idx = _idx(CASES[case])
    oracle = ne.objectives(r.design)[idx] / F0[idx]
    np.testing.assert_allclose(r.values, oracle, rtol=1e-9)
    assert r.value == pytest.approx(oracle.max(), rel=1e-9)
    assert _inside(r.design, MECH.bounds)
    np.testing.assert_array_equal(r.design[:4], MECH.original[:4])


@pytest.mark.parametrize("case", [1, 2, 3])
def test_b1_balanced_optimum_is_certified_with_a_gap_below_a_hundredth_of_a_point(optima, case):
    r = optima[case]
    assert r.status == "optimal"
    assert 100 * abs(r.gap) < 0.01
    # the original design is inside the box, so the optimum cannot be worse than it
    assert r.bound <= r.value + 1e-8 and r.value < 1.0


def _random_mass_distribution(draw_unit, x):
    """A design with x's lengths and the mass-distribution variables drawn in the B1 box."""
    b = MECH.bounds
    y = x.copy()
    y[4:] = b[4:, 0] + np.asarray(draw_unit) * (b[4:, 1] - b[4:, 0])
    return y


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=12, max_size=12))
def test_no_random_mass_distribution_in_the_box_beats_the_bound(unit):
    r = _solve(CASES[3])
    y = _random_mass_distribution(unit, MECH.original)
    idx = _idx(CASES[3])
    assert np.max(ne.objectives(y)[idx] / F0[idx]) >= r.bound - 1e-9


def _local_minimax(x0, idx, bounds):
    """SLSQP on min t s.t. F_j(x) / F0_j <= t over the 12 mass-distribution variables in
    the box, from x0, with fourbar.objectives (the kernel, not the convex code)."""
    from scipy.optimize import minimize

    lo, hi = bounds[4:, 0], bounds[4:, 1]

    def design(z):
        x = x0.copy()
        x[4:] = lo + np.clip(z[:12], 0, 1) * (hi - lo)
        return x

    def gaps(z):
        return z[12] - fourbar.objectives(design(z))[idx] / F0[idx]

    z0 = np.append((x0[4:] - lo) / (hi - lo), np.max(fourbar.objectives(x0)[idx] / F0[idx]))
    res = minimize(
        lambda z: z[12],
        z0,
        jac=lambda z: np.eye(13)[12],
        method="SLSQP",
        constraints=[{"type": "ineq", "fun": gaps}],
        bounds=[(0, 1)] * 12 + [(0, None)],
        options={"maxiter": 200, "ftol": 1e-12},
    )
    return design(res.x)


@pytest.mark.parametrize("case", [1, 3])
def test_a_local_search_from_the_optimum_does_not_beat_the_bound(optima, case):
    # A bound that is too high (a constraint too tight) shows here: the local search
    # in the true box walks below it. Checked with the Newton-Euler oracle.
    r, idx = optima[case], _idx(CASES[case])
    x = _local_minimax(r.design, idx, MECH.bounds)
    assert np.max(ne.objectives(x)[idx] / F0[idx]) >= r.bound - 1e-8


def berkof_lowen(L, m, d2):
    """Force-balanced design at lengths L (4,): the total mass centre is stationary.

    With w_p = m_p d_p e^{i alpha_p} and the loop closure, sum m_p r_Cp is constant iff
    w1 = L1 (w2 / L2 - m2) and w3 = -w2 L3 / L2 (Berkof and Lowen, 1969); alpha2 = 0.
    """
    L1, L2, L3, _ = L
    w2 = m[1] * d2
    w1 = L1 * (w2 / L2 - m[1])
    w3 = -w2 * L3 / L2
    alpha = [math.atan2(0.0, w1), 0.0, math.atan2(0.0, w3)]
    d = [abs(w1) / m[0], d2, abs(w3) / m[2]]
    J = MECH.original[10:13]
    return np.concatenate([L, alpha, m, J, d])


def test_force_only_problem_reaches_100_percent_where_berkof_lowen_balance_is_in_the_box():
    x = berkof_lowen(MECH.original[:4], [0.4, 0.785, 0.58875], 0.2)
    assert _inside(x, MECH.bounds)  # the closed form says 100 % is reachable
    shaking = ne.objectives(x)[[9, 10]]
    assert np.all(shaking < 1e-12 * F0[[9, 10]])  # and the oracle agrees: F_sh = 0
    r = _solve(("F_shx", "F_shy"))
    assert r.bound < 1e-6
    F = ne.objectives(r.design)[[9, 10]] / F0[[9, 10]]
    assert np.all(100 * (1 - F) > 99.999)
    assert _inside(r.design, MECH.bounds)


def test_weights_and_caps_give_an_epsilon_constraint_solution():
    names = CASES[3]
    idx = _idx(names)
    caps = np.array([0.05, 0.05, np.inf])
    r = _solve(names, weights=[0.0, 0.0, 1.0], caps=caps)
    F = ne.objectives(r.design)[idx] / F0[idx]
    assert np.all(F[:2] <= 0.05 + 1e-7)
    assert r.value == pytest.approx(F[2], rel=1e-9)
    # loosening a cap can only help (the epsilon-constraint value is monotone)
    looser = _solve(names, weights=[0.0, 0.0, 1.0], caps=[0.1, 0.1, np.inf])
    assert looser.bound <= r.bound + 1e-9


def _synthetic_regressor(kappa):
    """Y with F_1 ~ |kappa m2 - I2| (sample 0) and F_2 ~ m2 d2 (samples 1, 2); all else 0."""

    def regressor(lengths, *, rpm, samples, duration, g, derivatives):
        Y = np.zeros((12, samples, 12))
        Y[0, 0, 4], Y[0, 0, 7] = kappa, -1.0
        Y[1, 1, 5], Y[1, 2, 6] = 1.0, 1.0
        return (Y, np.zeros((4,) + Y.shape)) if derivatives else Y

    return regressor


SYNTHETIC_BOUNDS = MECH.bounds.copy()
SYNTHETIC_BOUNDS[[8, 11, 14]] = [(1.0, 1.0), (0.01, 0.02), (0.0, 0.5)]  # m2, J2, d2


def _synthetic_problem(**kw):
    return solve_mass_distribution(
        dataclasses.replace(LAYOUT, regressor=_synthetic_regressor(0.2)),
        MECH.original[:4],
        [0, 1],
        np.full(2, 1.0 / 200),
        SYNTHETIC_BOUNDS,
        grid=MECH.grid,
        **kw,
    )


def test_jmax_method_finds_the_closed_form_tradeoff_and_reports_the_open_gap():
    # m2 = 1 kg fixed, J2 <= 0.02, d2 <= 0.5: min max(|0.2 - I|, d) with I = J + d^2.
    # The relaxation (J_max dropped) reaches 0; the true optimum puts J = J_max and
    # balances 0.2 - 0.02 - d^2 = d: d* = (-1 + sqrt(1 + 4 * 0.18)) / 2.
    r, b = _synthetic_problem(), SYNTHETIC_BOUNDS
    d_star = (-1 + math.sqrt(1 + 4 * 0.18)) / 2
    assert r.bound < 1e-6
    assert r.design[11] <= 0.02 and _inside(r.design, b)
    assert r.design[14] == pytest.approx(d_star, rel=1e-5)
    assert r.value == pytest.approx(d_star, rel=1e-5)
    assert r.gap == pytest.approx(d_star, rel=1e-4) and r.status == "gap_open"
    assert r.ccp_iterations > 0


def test_unassemblable_lengths_raise_one_clear_error():
    with pytest.raises(UnassemblableLengths, match="cannot be assembled"):
        _solve(CASES[3], lengths=[0.1, 0.1, 0.1, 0.5])


@pytest.mark.parametrize(
    "row, pair, message",
    [
        ("alpha2", (-1.0, 1.0), "full circle"),
        ("d3", (0.01, 0.3), "d_min = 0"),
    ],
)
def test_bounds_the_convex_problem_cannot_represent_are_refused(row, pair, message):
    b = MECH.bounds.copy()
    b[fourbar.DESIGN_VARIABLES.index(row)] = pair
    with pytest.raises(BalancingError, match=message):
        _solve(CASES[3], bounds=b)


def test_no_feasible_mass_distribution_and_solver_time_out():
    with pytest.raises(NoFeasibleMassDistribution):
        _solve(CASES[3], caps=[1e-3, 1e-3, 1e-3])
    b = MECH.bounds.copy()
    b[7] = (0.0, 0.3)
    with pytest.raises(NoFeasibleMassDistribution, match="positive"):
        _solve(CASES[3], bounds=b)
    with pytest.raises(SolverFailure, match="time limit"):
        _solve(CASES[3], time_limit=1e-7)


def test_errors_are_one_line():
    for call in (lambda: _solve(CASES[3], lengths=[0.1, 0.1, 0.1, 0.5]), lambda: _solve(CASES[3], time_limit=1e-7)):
        with pytest.raises(BalancingError) as e:
            call()
        assert "\n" not in str(e.value)


def test_an_interrupted_ccp_does_not_leave_the_cached_problem_tightened(monkeypatch):
    # Ctrl-C during a convex-concave iteration leaves tangent rows in the cached problem;
    # the next solve must start from the relaxation again (bound 0 here, see above).
    import cvxpy

    solve, calls = cvxpy.Problem.solve, []

    def interrupted_second_solve(self, *a, **k):
        calls.append(1)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return solve(self, *a, **k)

    monkeypatch.setattr(cvxpy.Problem, "solve", interrupted_second_solve)
    with pytest.raises(KeyboardInterrupt):
        _synthetic_problem()
    monkeypatch.setattr(cvxpy.Problem, "solve", solve)
    assert _synthetic_problem().bound < 1e-6


def test_when_tight_tolerances_fail_the_solver_defaults_are_tried(monkeypatch):
    import cvxpy

    solve = cvxpy.Problem.solve

    def fails_when_tight(self, *a, **k):
        if "tol_gap_abs" in k:
            raise cvxpy.SolverError("Solver 'CLARABEL' failed.")
        return solve(self, *a, **k)

    expected = _solve(CASES[3])
    monkeypatch.setattr(cvxpy.Problem, "solve", fails_when_tight)
    r = _solve(CASES[3])
    assert r.bound == pytest.approx(expected.bound, abs=1e-7)  # Clarabel's default tolerance
    monkeypatch.setattr(cvxpy.Problem, "solve", lambda self, *a, **k: fails_when_tight(self, tol_gap_abs=0))
    with pytest.raises(SolverFailure, match="failed"):
        _solve(CASES[3])
