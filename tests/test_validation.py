"""Where user input enters the optimisers it is checked: wrong types are TypeError,
wrong values ValueError, each naming the parameter (issue 12's faults are the cases)."""

import numpy as np
import pytest

from fourbar.optim import NSGA2, CuckooSearch, FireflyAlgorithm, HybridCSFA, Problem, Termination, minimize


def sphere():
    return Problem([-1, -1], [1, 1], lambda X: (X**2).sum(axis=1), 1)


@pytest.mark.parametrize(
    "term, error",
    [
        (2.5, TypeError),
        ("10", TypeError),
        (None, TypeError),
        (-1, ValueError),
    ],
)
def test_termination_checked_where_it_enters(term, error):
    with pytest.raises(error, match="termination|iterations"):
        minimize(sphere(), "cs", term)


@pytest.mark.parametrize(
    "kw, error",
    [
        ({"iterations": 2.5}, TypeError),
        ({"iterations": True}, TypeError),
        ({"evaluations": "100"}, TypeError),
        ({"evaluations": 0}, ValueError),
    ],
)
def test_termination_refuses_non_integers(kw, error):
    with pytest.raises(error, match=next(iter(kw))):
        Termination(**kw)


def test_integral_floats_are_integers():
    assert Termination(iterations=3.0).iterations == 3 and CuckooSearch(n=10.0).n == 10


@pytest.mark.parametrize(
    "make, error, match",
    [
        (lambda: CuckooSearch(n=2.5), TypeError, "n must be an integer"),
        (lambda: CuckooSearch(pa="0.2"), TypeError, "pa must be a real number"),
        (lambda: CuckooSearch(pa=1.5), ValueError, r"pa must be a finite number in \[0, 1\]"),
        (lambda: CuckooSearch(step_scale=0), ValueError, "step_scale"),
        (lambda: FireflyAlgorithm(alpha=-1), ValueError, "alpha"),
        (lambda: FireflyAlgorithm(gamma=np.nan), ValueError, "gamma"),
        (lambda: FireflyAlgorithm(n=1), ValueError, "n must be >= 2"),
        (lambda: HybridCSFA(beta=2.0), ValueError, "beta"),
        (lambda: NSGA2(pop_size=10.5), TypeError, "pop_size"),
        (lambda: Problem([0], [1], lambda X: X, 2.7), TypeError, "n_obj"),
    ],
)
def test_algorithm_and_problem_parameters(make, error, match):
    with pytest.raises(error, match=match):
        make()


@pytest.mark.parametrize(
    "x0, error, match",
    [
        ([np.nan, 0.0], ValueError, "row 0 has a NaN"),
        ([[0.0, 0.0], [0.0, np.inf]], ValueError, "row 1 has a NaN or inf"),
        ([0.0, 2.0], ValueError, "row 0 lies outside"),
        ([0.0, 0.0, 0.0], ValueError, r"shape \(2,\) or \(k, 2\)"),
        (np.zeros((1, 1, 2)), ValueError, "shape"),
        ([None, 0.0], TypeError, "real numbers"),
        ([True, False], TypeError, "real numbers"),
    ],
)
def test_x0_checked_before_it_takes_a_slot(x0, error, match):
    with pytest.raises(error, match=match):
        minimize(sphere(), "cs", 1, x0=x0)


def test_callback_and_archive_checked():
    with pytest.raises(TypeError, match="callback"):
        minimize(sphere(), "cs", 1, callback=3)
    with pytest.raises(TypeError, match="archive"):
        minimize(sphere(), "cs", 1, archive=[])
