"""The cheaper paths of the optimiser loop give what the NumPy expressions they replace gave.

``Problem.to_bounds`` of a population runs compiled (``kernels.to_bounds``): bit for bit
NumPy's ``lower + U * width`` (two roundings, no fused multiply-add). ``sanitize``
runs compiled too: rows with a NaN or +-inf are all +inf, by hand. The driver skips
stacking a generation's designs when neither an archive nor a callback reads them
(``Context.take_generation(stack=False)``), and maps the history's best to the bounds
once at the end: the history equals the best-so-far the callback sees.
"""

import numpy as np

from fourbar.optim import Problem, Termination, minimize, sanitize
from fourbar.optim.compare import STRICT_ALL
from fourbar.optim.context import Context


def test_population_to_bounds_is_numpys_expression_bit_for_bit():
    rng = np.random.default_rng(7)
    for _ in range(50):
        d = int(rng.integers(1, 20))
        lower = rng.normal(size=d) * 10.0 ** rng.integers(-6, 6)
        upper = lower + np.abs(rng.normal(size=d)) * 10.0 ** rng.integers(-6, 6)
        fixed = rng.random(d) < 0.2
        upper[fixed] = lower[fixed]  # fixed variables: width 0
        p = Problem(lower, upper, lambda X: X[:, :1], n_obj=1)
        U = rng.random((int(rng.integers(0, 40)), d)) * 3 - 1  # also outside the cube
        U[U < -0.9] = np.nan
        want = lower + U * (upper - lower)
        got = p.to_bounds(U)
        assert got.shape == want.shape
        assert np.array_equal(got.view(np.int64), want.view(np.int64))
    # one design (d,) and lists keep NumPy's broadcasting
    assert np.array_equal(p.to_bounds(U[0]), lower + U[0] * (upper - lower), equal_nan=True)


def test_sanitize_by_hand():
    F = np.array([[1.0, 2.0], [np.nan, 0.0], [3.0, -np.inf], [np.inf, 4.0], [-0.0, 5e-324]])
    got = sanitize(F)
    want = np.array([[1.0, 2.0], [np.inf, np.inf], [np.inf, np.inf], [np.inf, np.inf], [-0.0, 5e-324]])
    assert np.array_equal(got, want)
    assert np.isnan(F[1, 0]) and got is not F  # a new array, the input unchanged
    assert np.array_equal(sanitize(np.asfortranarray(F)), want)
    assert np.array_equal(sanitize([[1, 2]]), [[1.0, 2.0]])


def test_take_generation_without_stacking_forgets_the_calls():
    p = Problem([0, 0], [2, 4], lambda X: X.copy(), n_obj=2)
    ctx = Context(p, STRICT_ALL, np.random.SeedSequence(1))
    ctx.evaluate(np.array([[0.5, 0.5]]))
    X, F, out = ctx.take_generation(stack=False)
    assert X.shape == (0, 2) and F.shape == (0, 2) and out == {}
    ctx.evaluate(np.array([[0.25, 1.0]]))
    X, F, _ = ctx.take_generation()
    assert np.array_equal(X, [[0.5, 4.0]]) and np.array_equal(F, [[0.5, 4.0]])


def test_history_without_archive_or_callback_is_the_best_the_callback_sees():
    # sphere around (1, -2, 3), nothing feasible in the initial population (NaN), so the
    # history starts with a NaN row
    def problem():
        calls = []

        def f(X):
            calls.append(len(X))
            F = ((X - [1.0, -2.0, 3.0]) ** 2).sum(axis=1, keepdims=True)
            return F + (np.nan if len(calls) == 1 else 0.0)

        return Problem([-5, -5, -5], [5, 5, 5], f, n_obj=1)

    seen = []
    plain = minimize(problem(), "cs", Termination(iterations=30), seed=3)
    watched = minimize(problem(), "cs", Termination(iterations=30), seed=3, callback=lambda s: seen.append(s.best_x))
    assert np.array_equal(plain.history.x, np.array(seen), equal_nan=True)
    assert np.array_equal(plain.history.x, watched.history.x, equal_nan=True)
    assert np.array_equal(plain.history.x[-1], plain.x)
    assert np.isnan(plain.history.x[0]).all() and np.isfinite(plain.history.x[1:]).all()


def test_to_bounds_refuses_rows_of_another_length_on_either_path():
    # (n, d + 1) is no population of this problem: NumPy's broadcasting error, as before the
    # compiled path existed (which must not read past the bounds' d values)
    import pytest

    p = Problem([0.0, 1.0, 2.0], [1.0, 3.0, 6.0], lambda X: X.copy(), 1)
    with pytest.raises(ValueError, match="broadcast"):
        p.to_bounds(np.zeros((4, 4)))
    np.testing.assert_array_equal(p.to_bounds(np.ones((2, 3))), [[1.0, 3.0, 6.0]] * 2)
