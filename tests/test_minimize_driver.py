"""The driver's bookkeeping (fourbar.optim.minimize): the archive's objectives and its time,
the history of extra outputs, the default rule, seeds, stops and argument messages."""

import importlib
from types import SimpleNamespace

import numpy as np
import pytest

from fourbar.optim import NSGA2, CuckooSearch, Problem, Termination, minimize

driver = importlib.import_module("fourbar.optim.minimize")  # the module (the package exports the function)


class _Archive:
    def __init__(self):
        self.F = []

    def add(self, X, F):
        self.F.append(np.array(F))


def _with_outputs(n_infeasible_calls=0):
    """2 variables; F = the point's coordinates, extra outputs "objectives" = 10 F, "g" =
    (x0 + x1, 7) and "n" = the integer 7 (int64); the first ``n_infeasible_calls`` evaluator
    calls all infeasible."""
    calls = []

    def evaluate(X):
        calls.append(len(X))
        F = X.copy()
        if len(calls) <= n_infeasible_calls:
            F[:] = np.inf
        return {
            "F": F,
            "objectives": 10 * X,
            "g": np.column_stack([X.sum(axis=1), np.full(len(X), 7)]),
            "n": np.full(len(X), 7),
        }

    return Problem([0, 0], [1, 1], evaluate, 2)


def test_the_archive_gets_the_objectives_output_and_the_time_it_took(monkeypatch):
    ticks = iter(range(0, 1000, 2))  # each perf_counter call 2 s later: each add takes 2 s
    monkeypatch.setattr(driver, "time", SimpleNamespace(perf_counter=lambda: float(next(ticks)) + 1e6))
    arch = _Archive()
    res = minimize(_with_outputs(), CuckooSearch(n=4), Termination(iterations=3), seed=1, archive=arch)
    assert len(arch.F) == 4 and res.archive_seconds == 4 * 2.0
    X = np.vstack([s for s in arch.F])
    assert np.all(X >= 0) and np.all(X <= 10) and X.max() > 1  # the "objectives" output (10 F), not F
    assert minimize(_with_outputs(), CuckooSearch(n=4), Termination(iterations=1), seed=1).archive_seconds == 0.0


def test_history_outputs_are_the_best_so_fars_and_inf_before_any_feasible_design():
    seen = []
    res = minimize(
        _with_outputs(n_infeasible_calls=2),
        CuckooSearch(n=4),
        Termination(iterations=4),
        seed=2,
        callback=lambda s: seen.append(s.outputs),
    )
    g = res.history.outputs["g"]
    assert g.dtype == np.float64 and g.shape == (5, 2)
    # CS evaluates its initial nests (call 1), then two calls per generation: row 0 (call 1
    # infeasible) has no best yet; row 1 (calls 2-3, one feasible) has one
    assert np.all(g[0] == np.inf) and not np.isinf(g[1:]).any()
    np.testing.assert_array_equal(g[1:, 0], res.history.x[1:].sum(axis=1))
    np.testing.assert_array_equal(g[1:, 1], 7.0)
    assert [sorted(o) for o in seen] == [["g", "n", "objectives"]] * 5 and len(seen[1]["g"]) == 8


def test_history_outputs_of_a_run_feasible_from_the_start():
    res = minimize(_with_outputs(), CuckooSearch(n=4), Termination(iterations=2), seed=3)
    np.testing.assert_array_equal(res.history.outputs["g"][:, 0], res.history.x.sum(axis=1))
    assert res.history.outputs["g"].dtype == np.float64
    n = res.history.outputs["n"]  # an integer output, feasible from the first row: float all the same
    assert n.dtype == np.float64 and n.shape == (3,) and np.all(n == 7.0)


def test_the_rule_is_the_given_one_else_the_algorithms_default():
    p = Problem([0, 0], [1, 1], lambda X: X.copy(), 2)
    assert minimize(p, NSGA2(pop_size=10), Termination(iterations=1), seed=1).rule == "balanced-member"
    assert minimize(p, NSGA2(pop_size=10), Termination(iterations=1), seed=1, rule="pareto").rule == "pareto"
    assert minimize(p, CuckooSearch(n=4), Termination(iterations=1), seed=1).rule == "strict-all"


def test_a_seed_sequence_is_the_seed_itself():
    p = Problem([0, 0], [1, 1], lambda X: X.copy(), 2)
    a = minimize(p, CuckooSearch(n=4), Termination(iterations=3), seed=np.random.SeedSequence(11))
    b = minimize(p, CuckooSearch(n=4), Termination(iterations=3), seed=11)
    np.testing.assert_array_equal(a.history.f, b.history.f)
    np.testing.assert_array_equal(a.pop_X, b.pop_X)


@pytest.mark.parametrize("stop_at, early", [(4, True), (5, False)])
def test_a_stop_in_the_last_generation_is_a_normal_end(stop_at, early):
    p = Problem([0, 0], [1, 1], lambda X: X.copy(), 2)
    res = minimize(p, CuckooSearch(n=4), Termination(iterations=5), seed=1, callback=lambda s: s.iteration == stop_at)
    assert res.iterations == stop_at and res.stopped_early is early
    assert res.interrupted is False


def test_bad_arguments_are_refused_with_their_messages():
    p = Problem([0, 0], [1, 1], lambda X: X.copy(), 2)
    with pytest.raises(TypeError, match=r"^termination must be a Termination or an int, got 'x'$"):
        minimize(p, "cs", "x")
    with pytest.raises(TypeError, match="^callback must be callable, got 3$"):
        minimize(p, "cs", 1, callback=3)
    with pytest.raises(TypeError, match=r"^archive must have a method add\(X, F\)$"):
        minimize(p, "cs", 1, archive=object())
