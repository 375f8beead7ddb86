"""NSGA-II from pymoo: the vectorised adapter, the driver and `fourbar optimize --algorithm nsga2`."""
import json

import numpy as np
import pytest

import fourbar
from fourbar import experiments
from fourbar.baselines import PENALTY, PymooProblem, minimize_nsga2
from fourbar.cli import main
from fourbar.mechanism import builtin
from fourbar.optim import Problem, Termination
from tests.conftest import random_designs


@pytest.mark.parametrize("case", [1, 2, 3])
def test_pymoo_adapter_output_equals_fourbar_objectives(case):
    mech = builtin("b1")
    problem, F0 = experiments.case_problem(mech, case)
    idx = [fourbar.RESPONSES.index(n) for n in experiments.CASES[case]]
    X = random_designs(np.random.default_rng(case), 40)
    X[-1] = mech.original
    expected = fourbar.objectives(X)[:, idx] / F0[idx]
    pp = PymooProblem(problem)
    out = pp.evaluate(X, return_as_dictionary=True)
    feasible = np.all(np.isfinite(expected), axis=1)
    assert pp.calls == 1                     # one evaluator call for the whole population
    np.testing.assert_array_equal(out["F"][feasible], expected[feasible])
    np.testing.assert_array_equal(out["G"][:, 0], np.where(feasible, -1.0, 1.0))
    np.testing.assert_allclose(out["F"][-1], 1.0)  # the original design is (1, ..., 1)
    assert pp.n_var == 16 and pp.n_obj == len(idx)
    np.testing.assert_array_equal(pp.xl, mech.bounds[:, 0])
    np.testing.assert_array_equal(pp.xu, mech.bounds[:, 1])


def test_pymoo_adapter_penalises_infeasible_designs():
    def evaluate(X):
        F = X[:, :2].copy()
        F[X[:, 0] > 0.5] = np.inf
        return F

    pp = PymooProblem(Problem([0, 0], [1, 1], evaluate, 2))
    out = pp.evaluate(np.array([[0.2, 0.3], [0.7, 0.1]]), return_as_dictionary=True)
    np.testing.assert_array_equal(out["F"], [[0.2, 0.3], [PENALTY, PENALTY]])
    np.testing.assert_array_equal(out["G"][:, 0], [-1.0, 1.0])
    assert np.all(np.isinf(pp.last_F[1]))


def _counting(problem):
    calls = []

    def evaluate(X):
        calls.append(len(X))
        return problem.evaluate(X)

    return Problem(problem.lower, problem.upper, evaluate, problem.n_obj, problem.names), calls


def test_nsga2_driver_budget_calls_history_and_seed():
    mech = builtin("b1")
    base, _ = experiments.case_problem(mech, 3)
    p, calls = _counting(base)
    seen = []
    res = minimize_nsga2(p, Termination(evaluations=1050), seed=4, x0=mech.original,
                         callback=lambda s: seen.append((s.iteration, len(s.X), s.evaluations)))
    assert res.evaluations == 1000 <= 1050             # (1050 - 100) // 100 = 9 generations
    assert calls == [100] * 10                          # one call per generation
    assert [s[0] for s in seen] == list(range(10)) and all(s[1] == 100 for s in seen)
    assert res.iterations == 9 and res.history.f.shape == (10, 3)
    # the balanced member never gets worse, and the original (1,1,1) bounds it
    worst = res.history.f.max(axis=1)
    assert np.all(np.diff(worst) <= 0) and worst[0] <= 1.0
    again = minimize_nsga2(base, Termination(evaluations=1050), seed=4, x0=mech.original)
    np.testing.assert_array_equal(res.x, again.x)
    np.testing.assert_array_equal(res.history.f, again.history.f)
    other = minimize_nsga2(base, Termination(evaluations=1050), seed=5, x0=mech.original)
    assert not np.array_equal(res.x, other.x)


def test_nsga2_single_objective_and_stop_by_callback():
    p = Problem([-5] * 3, [5] * 3, lambda X: (X ** 2).sum(axis=1), 1)
    res = minimize_nsga2(p, Termination(iterations=60), seed=1)
    assert res.f[0] < 1e-2 and res.evaluations == 100 * 61
    stop = minimize_nsga2(p, Termination(iterations=60), seed=1, callback=lambda s: s.iteration == 3)
    assert stop.iterations == 3 and stop.stopped_early and not stop.interrupted
    with pytest.raises(ValueError, match="does not cover"):
        minimize_nsga2(p, Termination(evaluations=50), seed=1)


def test_optimize_nsga2_writes_the_same_fields(tmp_path, capsys):
    runs = {}
    for alg in ("hcsfa", "nsga2"):
        code = main(["optimize", "--case", "3", "--algorithm", alg, "--evaluations", "600", "--quiet",
                     "--out", str(tmp_path / alg)])
        assert code == 0, capsys.readouterr().err
        runs[alg] = json.loads((tmp_path / alg / "result.json").read_text())
    assert set(runs["nsga2"]) == set(runs["hcsfa"])
    r = runs["nsga2"]
    assert r["algorithm"] == "nsga2" and r["evaluations"] == 600
    # its design is the archive's balanced member
    assert r["design"] == r["balanced_member"]["design"]
    assert min(r["reduction_percent"][n] for n in r["objective_names"]) == pytest.approx(
        r["balanced_reduction_percent"], abs=1e-9)
    assert "NSGA-II" in capsys.readouterr().out
