"""The exact Pareto front of Case 3 at B1's lengths, checked with the Newton-Euler oracle."""

import numpy as np
import pytest

from fourbar import mechanism
from fourbar.balancing.exact_front import exact_front
from fourbar.experiments.quality import hypervolume
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import layout_or_reference

MECH = mechanism.builtin("b1")
IDX = [9, 10, 11]
F0 = ne.objectives(MECH.original)[IDX]


@pytest.fixture(scope="module")
def front():
    return exact_front(layout_or_reference(), MECH.original[:4], IDX, F0, MECH.bounds, grid=MECH.grid, points=7)


def test_every_point_is_the_oracle_value_of_its_design_inside_the_bounds(front):
    for p, x in zip(front.points[::7], front.designs[::7]):
        np.testing.assert_allclose(ne.objectives(x)[IDX] / F0, p, rtol=1e-9, atol=1e-12)
        assert np.all(x >= MECH.bounds[:, 0]) and np.all(x <= MECH.bounds[:, 1])
        np.testing.assert_array_equal(x[:4], MECH.original[:4])


def test_points_do_not_dominate_each_other(front):
    P = front.points
    for i, p in enumerate(P):
        dominated = np.all(P <= p, axis=1) & np.any(P < p, axis=1)
        assert not dominated.any(), i


def test_force_balance_puts_the_front_at_zero_force(front):
    # Berkof-Lowen balance is inside B1 (tests/test_mass_distribution.py): min f1 = min f2 = 0
    assert front.a[0] < 1e-6 and front.b[0] < 1e-6
    assert front.points[:, :2].min() < 1e-6


def test_no_set_of_designs_at_these_lengths_exceeds_the_upper_hypervolume(front):
    rng = np.random.default_rng(5)
    b = MECH.bounds
    X = np.repeat(MECH.original[None], 200, axis=0)
    X[:, 4:] = b[4:, 0] + rng.random((200, 12)) * (b[4:, 1] - b[4:, 0])
    F = np.array([ne.objectives(x)[IDX] for x in X]) / F0
    assert hypervolume(np.vstack([front.points, F, np.ones((1, 3))])) <= front.hypervolume_upper + 1e-12
    assert front.hypervolume <= front.hypervolume_upper
    assert front.hypervolume_upper - front.hypervolume < 0.01


def test_bounds_from_two_different_grids_bracket_each_other(front):
    # Each grid's points are feasible designs (a lower bound of the true hypervolume),
    # each grid's cell sum an upper bound: every lower must lie below every upper.
    other = exact_front(
        layout_or_reference(), MECH.original[:4], IDX, F0, MECH.bounds, grid=MECH.grid, points=6, spacing=1.0
    )
    assert other.hypervolume <= front.hypervolume_upper
    assert front.hypervolume <= other.hypervolume_upper


def test_unassemblable_lengths_are_one_clear_error():
    from fourbar.balancing.errors import UnassemblableLengths

    with pytest.raises(UnassemblableLengths, match="cannot be assembled"):
        exact_front(layout_or_reference(), [0.1, 0.1, 0.1, 0.5], IDX, F0, MECH.bounds, grid=MECH.grid, points=2)
