"""The outer search over L1..L4: exact gradient, determinism, budget, the B1 targets."""

import numpy as np
import pytest

from fourbar import mechanism
from fourbar.balancing.errors import BalancingError
from fourbar.balancing.length_search import SearchOptions, search_lengths
from fourbar.balancing.mass_distribution import solve_mass_distribution
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import layout_or_reference

MECH = mechanism.builtin("b1")
F0 = ne.objectives(MECH.original)
LAYOUT = layout_or_reference()
CASE1, CASE3 = list(range(8)), [9, 10, 11]
OPTIONS = ("seed", "evaluations", "restarts", "iterations_per_start", "time_limit")


def _search(idx, bounds=MECH.bounds, **kw):
    kw.setdefault("original_lengths", MECH.original[:4])
    options = SearchOptions(**{k: kw.pop(k) for k in OPTIONS if k in kw})
    return search_lengths(LAYOUT, idx, F0[idx], bounds, grid=MECH.grid, options=options, **kw)


@pytest.mark.parametrize("idx", [CASE1, CASE3])
def test_envelope_gradient_matches_central_differences_of_the_inner_optimum(idx):
    L = MECH.original[:4] * np.array([1.03, 0.98, 1.02, 0.99])

    def inner(L, **kw):
        return solve_mass_distribution(LAYOUT, L, idx, F0[idx], MECH.bounds, grid=MECH.grid, **kw)

    grad = inner(L, gradient=True).gradient
    for k in range(4):
        e = np.zeros(4)
        e[k] = 1e-5 * L[k]
        fd = (inner(L + e).value - inner(L - e).value) / (2 * e[k])
        assert grad[k] == pytest.approx(fd, rel=2e-3, abs=1e-3)


def test_same_seed_same_result_bit_for_bit_and_the_budget_holds():
    a = _search(CASE3, seed=4, evaluations=12, restarts=3)
    b = _search(CASE3, seed=4, evaluations=12, restarts=3)
    assert a.evaluations == len(a.history) <= 12
    np.testing.assert_array_equal(a.design, b.design)
    assert a.history == b.history
    assert a.history[0]["lengths"] == list(MECH.original[:4])


def test_result_is_inside_the_bounds_and_its_value_is_the_oracles():
    r = _search(CASE1, evaluations=15, restarts=2)
    assert np.all(r.design >= MECH.bounds[:, 0]) and np.all(r.design <= MECH.bounds[:, 1])
    assert r.value == pytest.approx(np.max(ne.objectives(r.design)[CASE1] / F0[CASE1]), rel=1e-9)
    assert r.value <= r.history[0]["value"]
    assert r.value == min(h["value"] for h in r.history)


def test_balanced_case3_on_b1_beats_cuckoo_search_at_150025_evaluations():
    # CS, seed 1, 150 025 evaluations: 99.014 % (docs/balancing.md; fourbar optimize --case 3
    # --balanced --algorithm cs --evaluations 150025 --seed 1).
    r = _search(CASE3, evaluations=60, restarts=2)
    reduction = 100 * (1 - np.max(ne.objectives(r.design)[CASE3] / F0[CASE3]))
    assert reduction > 99.014
    assert r.inner.status == "optimal"


def test_fixed_lengths_give_one_inner_solve_at_those_lengths():
    b = MECH.bounds.copy()
    b[:4] = MECH.original[:4, None]
    r = _search(CASE3, bounds=b, evaluations=50)
    assert r.evaluations == 1
    np.testing.assert_array_equal(r.design[:4], MECH.original[:4])


def test_callback_stops_the_search_and_keeps_the_best():
    seen = []
    r = _search(CASE3, evaluations=50, callback=lambda n, best: seen.append(best.value) or n >= 3)
    assert r.interrupted and r.evaluations == 3
    assert r.value == min(seen)


def test_bounds_with_no_assemblable_lengths_are_one_clear_error():
    b = MECH.bounds.copy()
    b[:4] = np.array([[0.1, 0.1], [0.1, 0.1], [0.1, 0.1], [0.5, 0.5]])
    with pytest.raises(BalancingError, match="assembled"):
        _search(CASE3, bounds=b, original_lengths=None, evaluations=5)
