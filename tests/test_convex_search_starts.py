"""The convex search (``--algorithm convex``): its starting lengths under a transmission-angle
rule, and Ctrl-C between its solves (issue 28).

docs/balancing.md and the convex module promise: every start meets the rule; the original
lengths are the first start when they meet it. A start is the first lengths a generation
tries (L-BFGS-B evaluates its starting point first), so it is the first design the
generation evaluates, as the driver's callback sees it. The oracle of the rule is the law
of cosines on a dense sampling of the revolution (as in tests/test_transmission_rule.py).
"""

import importlib
import math
import signal
import sys

import numpy as np
import pytest

import fourbar
import tests.experiments_api  # noqa: F401  (the orchestration layer: registers "convex")
from fourbar import benchmark
from fourbar.optim import ALGORITHMS, Termination, minimize

#: B1's worst transmission angle is 38.62 deg: it breaks a 40 deg rule and meets a 35 deg one.
BREAKS_B1, MET_BY_B1 = 40.0, 35.0


def worst_mu(x, n=4001):
    """min over the revolution of min(mu, 180 - mu), degrees (law of cosines); NaN if it cannot turn."""
    L1, L2, L3, L4 = (float(v) for v in np.asarray(x)[:4])
    th = np.linspace(0.0, 2.0 * math.pi, n)
    c = (L2 * L2 + L3 * L3 - (L1 * L1 + L4 * L4 - 2.0 * L1 * L4 * np.cos(th))) / (2.0 * L2 * L3)
    if np.any(np.abs(c) > 1.0):
        return math.nan
    mu = np.degrees(np.arccos(c))
    return float(np.minimum(mu, 180.0 - mu).min())


def starts(rule, generations=4):
    """The starting lengths (4,) of each generation of a convex run of balanced Case 3 on b1."""
    problem = fourbar.problem(3, balanced=True, min_transmission_angle=rule)
    first = {}

    def callback(state):
        if state.iteration >= 1:
            first[state.iteration] = state.X[0, :4].copy()

    search = ALGORITHMS["convex"](solves_per_start=3)  # the starts do not depend on the budget
    res = minimize(problem, search, Termination(iterations=generations), seed=1, x0=problem.original_design,
                   callback=callback)  # fmt: skip
    assert not res.interrupted and sorted(first) == list(range(1, generations + 1))
    return [first[g] for g in sorted(first)]


def test_b1_breaks_one_rule_and_meets_the_other_by_the_oracle():
    assert MET_BY_B1 < worst_mu(benchmark.ORIGINAL) < BREAKS_B1


@pytest.mark.parametrize("rule", [BREAKS_B1, MET_BY_B1])
def test_every_start_meets_the_rule(rule):
    lo, hi = benchmark.BOUNDS["b1"][:4, 0], benchmark.BOUNDS["b1"][:4, 1]
    for L in starts(rule):
        assert np.all((lo <= L) & (L <= hi))
        assert worst_mu(L) >= rule - 1e-9, L


def test_the_original_is_the_first_start_when_it_meets_the_rule():
    first, *later = starts(MET_BY_B1)
    np.testing.assert_allclose(first, benchmark.ORIGINAL[:4], rtol=1e-12)
    assert all(not np.allclose(L, benchmark.ORIGINAL[:4]) for L in later)  # then drawn in the box


def test_the_original_is_not_a_start_when_it_breaks_the_rule():
    assert all(not np.allclose(L, benchmark.ORIGINAL[:4]) for L in starts(BREAKS_B1))


# ----------------------------------------------------------------- Ctrl-C between solves


def _length_search():
    """The module whose ``solve_mass_distribution`` the convex search calls for each solve
    (found from the convex algorithm, so that it follows the module when it moves)."""
    convex = sys.modules[ALGORITHMS["convex"].__module__]
    return importlib.import_module(convex.__name__.rpartition(".")[0] + ".length_search")


@pytest.fixture
def python_sigint():
    """Python's own SIGINT handler (a KeyboardInterrupt), whatever the test runner set."""
    old = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, old)


def test_the_convex_search_polls_for_the_interrupt_between_solves(monkeypatch, python_sigint):
    module = _length_search()
    solve, calls = module.solve_mass_distribution, []

    def interrupted_in_the_third(*args, **kwargs):
        calls.append(args[0])
        if len(calls) == 3:
            signal.raise_signal(signal.SIGINT)  # Ctrl-C while the third solve runs
        return solve(*args, **kwargs)

    monkeypatch.setattr(module, "solve_mass_distribution", interrupted_in_the_third)
    problem = fourbar.problem(3, balanced=True)
    res = minimize(problem, "convex", Termination(iterations=2), seed=1, x0=problem.original_design)
    assert res.interrupted
    assert len(calls) == 3  # no solve after it ...
    assert res.evaluations == 1 + 3  # ... and the one it came in finished and counts (1: the original)
