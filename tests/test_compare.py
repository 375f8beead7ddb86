"""Comparison rules a user defines (fourbar.optim.compare): the NumPy path of update_best and
brighter_matrix, which the built-in rules' compiled kernels bypass, checked by hand."""

import numpy as np
import pytest

from fourbar.optim.compare import STRICT_ALL, Rule, brighter_matrix, rule_code, sanitize, update_best


class FirstObjective(Rule):
    """A user's rule: only objective 0 counts (NaN and inf never better)."""

    name = "first-objective"

    def better(self, a, b):
        a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
        return np.isfinite(a[..., 0]) & (a[..., 0] < np.where(np.isnan(b[..., 0]), np.inf, b[..., 0]))


class MyStrictAll(type(STRICT_ALL)):
    """A subclass of a built-in rule is a user's rule: same answers, by the NumPy path."""


RULE = FirstObjective()


def test_user_rules_take_the_numpy_path():
    F = np.zeros((2, 2))
    assert rule_code(RULE, F[0], F) == -1 and rule_code(MyStrictAll(), F[0], F) == -1
    assert rule_code(STRICT_ALL, F[0], F) == 1


@pytest.mark.parametrize(
    "best, F, expected",
    [
        # Algorithm 2's pass by hand, objective 0 only, from a best of 5: 4 < 5, then 3 < 4
        ([5.0, 5.0], [[4.0, 9.0], [3.0, 9.0]], 1),
        ([5.0, 5.0], [[2.0, 9.0], [3.0, 9.0]], 0),  # 3 is not below the replaced best 2
        ([5.0, 5.0], [[4.0, 9.0], [6.0, 0.0], [3.0, 9.0], [3.5, 0.0]], 2),
        ([5.0, 5.0], [[6.0, 0.0], [5.0, 0.0]], -1),  # none below 5
        ([5.0, 5.0], [[np.nan, 0.0], [4.5, 1.0]], 1),  # NaN never wins
    ],
)
def test_update_best_with_a_users_rule_by_hand(best, F, expected):
    # (the built-in balanced member rule, what the compiled kernel does for an unknown code,
    # gives -1, -1, 3, 1, 1 here)
    assert update_best(np.array(best), np.array(F), RULE) == expected


def test_a_subclass_of_a_built_in_rule_finds_the_same_best():
    rng = np.random.default_rng(5)
    for _ in range(30):
        F = rng.integers(0, 4, (8, 3)).astype(float)
        best = rng.integers(1, 5, 3).astype(float)
        assert update_best(best, F, MyStrictAll()) == update_best(best, F, STRICT_ALL)
        np.testing.assert_array_equal(brighter_matrix(F, MyStrictAll()), brighter_matrix(F, STRICT_ALL))


def test_brighter_matrix_with_a_users_rule_by_hand():
    F = np.array([[3.0, 0.0], [1.0, 9.0]])
    G = np.array([[2.0, 5.0], [0.5, 9.0], [3.0, 0.0]])
    # M[i, j]: attractor j brighter than firefly i, by objective 0 only
    assert brighter_matrix(F, RULE, G).tolist() == [[True, True, False], [False, True, False]]
    assert brighter_matrix(F, RULE).tolist() == [[False, True], [False, False]]


def test_sanitize_gives_float64_whatever_the_input():
    assert sanitize([[1, 2], [3, 4]]).dtype == np.float64
    S = sanitize(np.array([[1.5, np.inf], [0.25, 0.5]], dtype=np.float32))
    assert S.dtype == np.float64 and S.tolist() == [[np.inf, np.inf], [0.25, 0.5]]
