"""NSGA-II from pymoo as an Algorithm of the common driver, and `fourbar optimize --algorithm nsga2`."""

import json

import numpy as np
import pytest

from fourbar.cli import main
from fourbar.experiments.cases import case_problem
from fourbar.mechanism import builtin
from fourbar.optim import NSGA2, Problem, Termination, minimize


def _counting(problem):
    calls = []

    def evaluate(X):
        calls.append(len(X))
        return problem.evaluate(X)

    return Problem(problem.lower, problem.upper, evaluate, problem.n_obj, problem.names), calls


def test_nsga2_driver_budget_calls_history_and_seed():
    mech = builtin("b1")
    base = case_problem(mech, 3)
    p, calls = _counting(base)
    seen = []
    res = minimize(
        p,
        "nsga2",
        Termination(evaluations=1050),
        seed=4,
        x0=mech.original,
        callback=lambda s: seen.append((s.iteration, len(s.X), s.evaluations)),
    )
    assert res.evaluations == 1000 <= 1050  # (1050 - 100) // 100 = 9 generations
    assert calls == [100] * 10  # one call per generation
    assert [s[0] for s in seen] == list(range(10)) and all(s[1] == 100 for s in seen)
    assert res.iterations == 9 and res.history.f.shape == (10, 3)
    # the balanced member never gets worse, and the original (1,1,1) bounds it
    worst = res.history.f.max(axis=1)
    assert np.all(np.diff(worst) <= 0) and worst[0] <= 1.0
    again = minimize(base, "nsga2", Termination(evaluations=1050), seed=4, x0=mech.original)
    np.testing.assert_array_equal(res.x, again.x)
    np.testing.assert_array_equal(res.history.f, again.history.f)
    other = minimize(base, "nsga2", Termination(evaluations=1050), seed=5, x0=mech.original)
    assert not np.array_equal(res.x, other.x)


def _pymoo_reference(evaluate, d, n_obj, pop_size, gens, seed, x0=None):
    """pymoo's own ``minimize`` of NSGA2 on the problem the driver sees (PENALTY for inf rows).

    Same initial sampling and pymoo seed as :meth:`NSGA2.setup` draws them from the run's seed.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
    from pymoo.core.problem import Problem as PymooProblem
    from pymoo.optimize import minimize as pymoo_minimize

    from fourbar.optim.nsga2 import PENALTY

    ss = np.random.SeedSequence(seed)
    U0 = np.random.default_rng(ss.spawn(1)[0]).random((pop_size, d))
    if x0 is not None:
        U0[: len(x0)] = x0

    class Static(PymooProblem):  # no constraint: the driver gives infeasible designs a penalty instead
        def __init__(self):
            super().__init__(n_var=d, n_obj=n_obj, xl=0.0, xu=1.0)

        def _evaluate(self, X, out, *args, **kwargs):
            F = np.asarray(evaluate(X), dtype=np.float64).reshape(len(X), n_obj)
            out["F"] = np.where(np.all(np.isfinite(F), axis=1)[:, None], F, PENALTY)

    ref = pymoo_minimize(
        Static(),
        PymooNSGA2(pop_size=pop_size, sampling=U0),
        ("n_gen", gens + 1),
        seed=int(ss.generate_state(1)[0] % (2**31 - 1)),
        verbose=False,
    )
    return ref.algorithm.pop.get("X"), ref.algorithm.pop.get("F")


def _zdt1(X):
    f1 = X[:, 0]
    g = 1 + 9 * X[:, 1:].mean(axis=1)
    return np.column_stack([f1, g * (1 - np.sqrt(f1 / g))])


def _coarse(X):
    """Objectives on a coarse grid: many equal vectors, so the tournament's and the
    survival's random tie-breaks are drawn; a quarter of the box infeasible."""
    F = np.floor(np.column_stack([X[:, 0], 1 - X[:, 0] * X[:, 1], X[:, 2]]) * 4) / 4
    F[(X[:, 0] < 0.25) & (X[:, 1] < 0.25)] = np.inf
    return F


# seed 6: its first state word, 3060664978, is above 2**31 + 1, where the reduction modulo 2**31 - 1 matters
@pytest.mark.parametrize(
    "name, d, n_obj, pop, gens, seed",
    [
        ("zdt1", 5, 2, 20, 12, 3),
        ("zdt1", 5, 2, 20, 12, 6),
        ("coarse", 3, 3, 24, 15, 2),  # ties, the penalty, and duplicates (3 variables: unchanged copies of parents)
        ("case1", 16, 8, 30, 6, 1),  # the study's 8 objectives on B1, the original design first
    ],
)
def test_nsga2_is_pymoos_algorithm(name, d, n_obj, pop, gens, seed, monkeypatch):
    """The driver's array loop gives exactly the population of pymoo's own minimize(), every generation."""
    from fourbar.optim import nsga2

    if name == "case1":
        mech = builtin("b1")
        base = case_problem(mech, 1)
        problem, x0 = base, mech.original
        evaluate = lambda U: base.evaluate(base.to_bounds(U))  # noqa: E731  (pymoo works in the unit cube)
        x0_unit = base.to_unit(base.check_designs(x0))[0]  # as minimize() maps it
    else:
        evaluate = {"zdt1": _zdt1, "coarse": _coarse}[name]
        problem, x0, x0_unit = (
            Problem(np.zeros(d), np.ones(d), lambda X: seen.append(evaluate(X)) or seen[-1], n_obj),
            None,
            None,
        )
    rounds, seen = [], []
    mate = nsga2._ArrayNSGA2._mate
    monkeypatch.setattr(nsga2._ArrayNSGA2, "_mate", lambda self, n: rounds.append(n) or mate(self, n))
    res = minimize(problem, NSGA2(pop_size=pop), Termination(iterations=gens), seed=seed, x0=x0)
    X, F = _pymoo_reference(evaluate, d, n_obj, pop, gens, seed, None if x0 is None else [x0_unit])
    np.testing.assert_array_equal(problem.to_bounds(X) if name == "case1" else X, res.pop_X)
    F = np.where(F == nsga2.PENALTY, np.inf, F)
    np.testing.assert_array_equal(res.pop_F, F)
    if name == "coarse":  # the duplicate elimination made pymoo mate again in some generation
        assert len(rounds) > gens and len(np.unique(F, axis=0)) < len(F)
        assert any(np.isinf(f).any() for f in seen)  # and designs with the penalty


def test_nsga2_never_reports_an_infeasible_design():
    def evaluate(X):  # half the box infeasible, the optimum (0, 0) on its edge
        F = X[:, :2] ** 2
        F[X[:, 0] + X[:, 1] < 0.5] = np.inf
        return F

    res = minimize(Problem([0, 0], [1, 1], evaluate, 2), NSGA2(pop_size=20), Termination(iterations=15), seed=2)
    assert res.feasible and np.all(np.isfinite(res.f)) and res.x.sum() >= 0.5
    assert np.all(np.isfinite(res.history.f))  # the random start has feasible designs
    feasible = np.all(np.isfinite(res.pop_F), axis=1)
    assert feasible.mean() > 0.9  # the penalty drives the population into the feasible half


def test_nsga2_single_objective_and_stop_by_callback():
    p = Problem([-5] * 3, [5] * 3, lambda X: (X**2).sum(axis=1), 1)
    res = minimize(p, "nsga2", Termination(iterations=60), seed=1)
    assert res.f[0] < 1e-2 and res.evaluations == 100 * 61
    stop = minimize(p, "nsga2", Termination(iterations=60), seed=1, callback=lambda s: s.iteration == 3)
    assert stop.iterations == 3 and stop.stopped_early and not stop.interrupted
    with pytest.raises(ValueError, match="does not cover"):
        minimize(p, "nsga2", Termination(evaluations=50), seed=1)
    with pytest.raises(ValueError, match="pop_size"):
        NSGA2(pop_size=1)


@pytest.mark.slow  # a full NSGA-II run: 5.4 s
def test_optimize_nsga2_writes_the_same_fields(tmp_path, capsys):
    runs = {}
    for alg in ("hcsfa", "nsga2"):
        code = main(
            [
                "optimize",
                "--case",
                "3",
                "--algorithm",
                alg,
                "--evaluations",
                "600",
                "--quiet",
                "--out",
                str(tmp_path / alg),
            ]
        )
        assert code == 0, capsys.readouterr().err
        runs[alg] = json.loads((tmp_path / alg / "result.json").read_text())
    assert set(runs["nsga2"]) == set(runs["hcsfa"])
    r = runs["nsga2"]
    assert r["algorithm"] == "nsga2" and r["evaluations"] == 600
    # its design is the archive's balanced member
    assert r["design"] == r["balanced_member"]["design"]
    assert min(r["reduction_percent"][n] for n in r["objective_names"]) == pytest.approx(
        r["balanced_reduction_percent"], abs=1e-9
    )
    assert "NSGA-II" in capsys.readouterr().out


def test_nsga2_population_size_is_checked():
    assert NSGA2(pop_size=2).pop_size == 2 and NSGA2().pop_size == 100  # pymoo's default
    with pytest.raises(ValueError, match="^pop_size must be >= 2, got 1$"):
        NSGA2(pop_size=1)
    with pytest.raises(TypeError, match="^pop_size must be an integer, got 2.5$"):
        NSGA2(pop_size=2.5)


def test_nsga2_prints_nothing(capsys):
    minimize(Problem(np.zeros(2), np.ones(2), lambda X: X**2, 2), NSGA2(pop_size=10), Termination(iterations=3), seed=1)
    assert capsys.readouterr() == ("", "")


def test_nsga2_population_keeps_infeasible_rows_infinite():
    """pymoo sees a penalty and a violated constraint; the driver's population shows inf, never the penalty."""

    def evaluate(X):  # x0 < 0.5 infeasible
        F = X[:, :2].copy()
        F[X[:, 0] < 0.5] = np.inf
        return F

    res = minimize(Problem([0, 0], [1, 1], evaluate, 2), NSGA2(pop_size=20), Termination(iterations=0), seed=2)
    bad = res.pop_X[:, 0] < 0.5  # the initial population: 9 of 20 with this seed
    assert bad.any() and not bad.all()
    assert np.all(np.isinf(res.pop_F[bad])) and np.all(np.isfinite(res.pop_F[~bad]))
