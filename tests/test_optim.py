"""Tests of fourbar.optim: CS, FA, H-CS-FA, comparison rules, driver contracts.

Benchmark tolerances (fixed seeds; with these budgets and tolerances, seeds 0-49
all passed for every algorithm and function except FA on 2-D Rastrigin, 1/50,
when the tests were written):

* sphere, d = 5, optimum shifted to 1.234 in [-5, 7]^5: ``f < 1e-4`` and
  ``|x - x*|_inf < 1e-2``, 10 000 evaluations;
* Rosenbrock, d = 2, in [-2, 3]^2: ``f < 1e-2`` and ``|x - 1|_inf < 0.25``,
  10 000 evaluations;
* Rastrigin, optimum shifted to 0.5 in [-5.12, 5.12]^d, d = 3 for CS and H-CS-FA,
  d = 2 for FA (FA with decaying α often ends in a neighbouring basin in 3-D,
  23/50 seeds at this budget): ``f < 0.1`` (the nearest non-global minimum has
  f ≈ 1) and ``|x - x*|_inf < 0.05``, 20 000 evaluations.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from fourbar.optim import (
    ALGORITHMS,
    PARETO,
    SCALAR,
    STRICT_ALL,
    CuckooSearch,
    FireflyAlgorithm,
    HybridCSFA,
    OptimizationInterrupted,
    Problem,
    Termination,
    firefly_move,
    levy_steps,
    minimize,
    sanitize,
    update_best,
)
from fourbar.optim.compare import brighter_matrix
from fourbar.optim.cuckoo import discover, lay_eggs
from tests.helpers import examples


# ---------------------------------------------------------------- test functions
def sphere(X, c=1.234):
    return ((X - c) ** 2).sum(axis=1, keepdims=True)


def rosenbrock(X):
    return (100.0 * (X[:, 1:] - X[:, :-1] ** 2) ** 2 + (1.0 - X[:, :-1]) ** 2).sum(axis=1, keepdims=True)


def rastrigin(X, c=0.5):
    Z = X - c
    return (10.0 * Z.shape[1] + (Z**2 - 10.0 * np.cos(2.0 * np.pi * Z)).sum(axis=1))[:, None]


def box(d, lo, hi, f, n_obj=1):
    return Problem(np.full(d, float(lo)), np.full(d, float(hi)), f, n_obj)


def toy3(X):
    """Three conflicting objectives on [0, 1]^d: distances to two points and the sum."""
    a = np.full(X.shape[1], 0.2)
    b = np.full(X.shape[1], 0.7)
    return np.column_stack([((X - a) ** 2).sum(1), ((X - b) ** 2).sum(1), X.sum(1)])


ALGS = ["cs", "fa", "hcsfa"]


# ---------------------------------------------------------------- benchmarks
@pytest.mark.parametrize("alg", ALGS)
def test_sphere_5d(alg):
    res = minimize(box(5, -5, 7, sphere), alg, Termination(evaluations=10_000), seed=1)
    assert res.f[0] < 1e-4
    assert np.max(np.abs(res.x - 1.234)) < 1e-2


@pytest.mark.parametrize("alg", ALGS)
def test_rosenbrock_2d(alg):
    res = minimize(box(2, -2, 3, rosenbrock), alg, Termination(evaluations=10_000), seed=2)
    assert res.f[0] < 1e-2
    assert np.max(np.abs(res.x - 1.0)) < 0.25


@pytest.mark.parametrize("alg,d", [("cs", 3), ("fa", 2), ("hcsfa", 3)])
def test_rastrigin(alg, d):
    res = minimize(box(d, -5.12, 5.12, rastrigin), alg, Termination(evaluations=20_000), seed=3)
    assert res.f[0] < 0.1
    assert np.max(np.abs(res.x - 0.5)) < 0.05


def test_result_is_consistent_with_evaluator():
    p = box(3, -2, 3, rosenbrock)
    for alg in ALGS:
        res = minimize(p, alg, Termination(iterations=30), seed=4)
        np.testing.assert_array_equal(rosenbrock(res.x[None, :])[0], res.f)
        np.testing.assert_array_equal(res.history.f[-1], res.f)
        np.testing.assert_array_equal(res.history.x[-1], res.x)
        assert np.all((res.x >= p.lower) & (res.x <= p.upper))


# ---------------------------------------------------------------- Lévy flights
def test_levy_steps_have_tail_index_three_halves():
    s = np.sort(np.abs(levy_steps(np.random.default_rng(12345), (1_000_000,), beta=1.5)))
    # Hill estimator of the tail index on the 10 000 largest values; its standard
    # error is about 1.5 / sqrt(10 000) = 0.015.
    k = 10_000
    hill = 1.0 / np.mean(np.log(s[-k:] / s[-k - 1]))
    assert abs(hill - 1.5) < 0.1
    # Power law: P(|s| > 10) / P(|s| > 100) = 10^1.5 ≈ 31.6.
    ratio = np.mean(s > 10) / np.mean(s > 100)
    assert 20 < ratio < 50
    # Heavy compared with a Gaussian of the same interquartile range: P(|z| > 20 IQR)
    # is astronomically small for a Gaussian (|z| > 27 sigma), yet about 1e-3 here.
    iqr = np.subtract(*np.percentile(s, [75, 25]))
    assert np.mean(s > 20 * iqr) > 1e-4


def test_levy_egg_of_best_nest_stays_put():
    rng = np.random.default_rng(0)
    U = rng.random((6, 4))
    eggs = lay_eggs(U, U[2], rng)
    np.testing.assert_array_equal(eggs[2], U[2])
    assert np.all((eggs >= 0) & (eggs <= 1))


def test_discovery_moves_only_unmasked_components():
    U = np.random.default_rng(1).random((25, 7))
    assert np.array_equal(discover(U, 1.0, np.random.default_rng(2)), U)  # rand > 1 never
    new = discover(U, 0.25, np.random.default_rng(2))
    frac = np.mean(new != U)
    assert 0.6 < frac < 0.9  # about 75 % of the components move


# ---------------------------------------------------------------- firefly move
def test_firefly_move_matches_hand_computation():
    # Three fireflies in 2-D, values 3, 2, 1: firefly 2 is the brightest, 1 is
    # attracted by 2, 0 by 2 then by 1 (brightest first, as Yang sorts).
    U = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    F = np.array([[3.0], [2.0], [1.0]])
    M = brighter_matrix(F, SCALAR)
    assert M.tolist() == [[False, True, True], [False, False, True], [False, False, False]]
    noise = np.full((3, 3, 2), 0.5)  # 0.5 -> no random term
    noise[0, 2] = [1.0, 0.5]  # alpha*(1.0-0.5) = +0.25 in x
    noise[1, 2] = [0.5, 0.0]  # -0.25 in y
    noise[2, 2] = [0.7, 0.5]  # random walk of the brightest: +0.1 in x
    new = firefly_move(U, U.copy(), M, noise, alpha=0.5, beta0=1.0, beta_min=0.2, gamma=1.0)
    # Hand computation, beta = (1 - 0.2) exp(-r^2) + 0.2:
    # firefly 0 toward (0,1): r^2 = 1, beta = 0.8/e + 0.2 = 0.4943035529371539,
    #   x0 = (0,0) + beta*(0,1) + (0.25,0) = (0.25, 0.4943035529371539);
    # then toward the old (1,0): diff = (0.75, -0.4943035529371539),
    #   r^2 = 0.5625 + 0.24433600244629 = 0.8068360024462937,
    #   beta = 0.8 exp(-0.8068360024462937) + 0.2 = 0.5570142600935888,
    #   x0 = (0.25 + 0.75 beta, 0.49430355 (1 - beta)) = (0.6677606950701915, 0.21896942513623302).
    # firefly 1 toward (0,1): r^2 = 2, beta = 0.8/e^2 + 0.2 = 0.3082682265892902,
    #   x1 = (1 - beta, beta - 0.25) = (0.6917317734107098, 0.0582682265892902).
    # firefly 2: (0,1) + (0.1, 0) = (0.1, 1.0).
    expected = np.array(
        [
            [0.6677606950701915, 0.21896942513623302],
            [0.6917317734107098, 0.0582682265892902],
            [0.1, 1.0],
        ]
    )
    np.testing.assert_allclose(new, expected, rtol=0, atol=1e-15)
    assert math.isclose(0.8 * math.exp(-1.0) + 0.2, 0.4943035529371539, rel_tol=1e-15)


def test_firefly_move_clips_to_unit_cube():
    U = np.array([[0.0, 0.0], [1.0, 1.0]])
    M = np.array([[False, True], [False, False]])
    noise = np.ones((2, 2, 2))  # +alpha/2 everywhere
    new = firefly_move(U, U.copy(), M, noise, alpha=4.0)
    assert np.all((new >= 0) & (new <= 1))
    np.testing.assert_array_equal(new[1], [1.0, 1.0])


# ---------------------------------------------------------------- comparison rules
def test_rules_on_examples():
    a = np.array([[1.0, 2.0], [1.0, 3.0], [0.0, 0.0], [np.nan, 0.0], [-np.inf, 0.0]])
    b = np.array([2.0, 3.0])
    assert STRICT_ALL.better(a, b).tolist() == [True, False, True, False, False]
    assert PARETO.better(a, b).tolist() == [True, True, True, False, False]
    assert SCALAR.better(np.array([[1.0], [np.inf], [np.nan]]), np.array([np.inf])).tolist() == [True, False, False]
    # A NaN incumbent behaves as +inf: any finite value beats it.
    assert SCALAR.better(np.array([[5.0]]), np.array([np.nan])).tolist() == [True]
    assert SCALAR.accept(np.array([[1.0]]), np.array([1.0])).tolist() == [True]  # Yang's <=
    assert not STRICT_ALL.accept(np.array([[1.0, 1.0]]), np.array([1.0, 2.0]))[0]


finite_or_not = st.one_of(st.floats(-1e3, 1e3), st.just(np.nan), st.just(np.inf), st.just(-np.inf))


@settings(max_examples=examples(200), deadline=None)
@given(arrays(np.float64, (6, 3), elements=finite_or_not), arrays(np.float64, (3,), elements=finite_or_not))
def test_non_finite_rows_never_win(F, b):
    bad = ~np.all(np.isfinite(F), axis=1)
    for rule in (STRICT_ALL, PARETO):
        assert not np.any(rule.better(F, b)[bad])
    assert not np.any(SCALAR.better(F[:, :1], b[:1])[~np.isfinite(F[:, 0])])
    k = update_best(np.full(3, np.inf), F, STRICT_ALL)
    assert k == -1 or np.all(np.isfinite(F[k]))
    S = sanitize(F)
    assert np.all(np.isposinf(S[bad])) and np.array_equal(S[~bad], F[~bad])


def test_update_best_is_sequential_algorithm2():
    best = np.array([10.0, 10.0])
    F = np.array([[9.0, 9.0], [8.0, 9.5], [5.0, 5.0], [6.0, 1.0], [4.0, 4.0]])
    # Row 0 beats the best; row 1 does not beat row 0 in both; row 2 does; row 3 does
    # not beat row 2 in both; row 4 does.
    assert update_best(best, F, STRICT_ALL) == 4
    assert update_best(best, F[:4], STRICT_ALL) == 2
    assert update_best(np.array([0.0, 0.0]), F, STRICT_ALL) == -1


# ---------------------------------------------------------------- driver contracts
@pytest.mark.parametrize("alg", ALGS)
def test_same_seed_bit_identical(alg):
    p = box(4, -5.12, 5.12, rastrigin)
    r1 = minimize(p, alg, Termination(iterations=40), seed=7)
    r2 = minimize(p, alg, Termination(iterations=40), seed=7)
    r3 = minimize(p, alg, Termination(iterations=40), seed=8)
    assert np.array_equal(r1.x, r2.x) and np.array_equal(r1.f, r2.f)
    assert np.array_equal(r1.history.f, r2.history.f) and np.array_equal(r1.pop_X, r2.pop_X)
    assert not np.array_equal(r1.x, r3.x)


@pytest.mark.parametrize("alg", ALGS)
def test_shorter_run_is_prefix_of_longer_run(alg):
    # Nothing depends on the budget (α decays by a fixed factor), so a longer run
    # with the same seed repeats the shorter one.
    p = box(3, -5, 5, sphere)
    short = minimize(p, alg, Termination(iterations=10), seed=11)
    long = minimize(p, alg, Termination(iterations=25), seed=11)
    np.testing.assert_array_equal(long.history.f[:11], short.history.f)


@pytest.mark.parametrize("alg", ALGS)
def test_evaluator_called_once_per_population(alg):
    algo = ALGORITHMS[alg]()
    calls = []

    def f(X):
        calls.append(X.shape)
        return sphere(X)

    gens = 7
    res = minimize(box(3, -5, 5, f), algo, Termination(iterations=gens), seed=0)
    n = algo.n
    per_gen = 1 if alg == "fa" else 2  # CS and H-CS-FA: eggs, then discovery
    assert calls == [(n, 3)] * (1 + per_gen * gens)
    assert (
        res.evaluations
        == n + per_gen * n * gens
        == algo.initial_evaluations() + gens * algo.evaluations_per_generation()
    )
    assert res.iterations == gens and res.history.f.shape == (gens + 1, 1)
    np.testing.assert_array_equal(np.diff(res.history.evaluations), per_gen * n)


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("budget", [40, 100, 1000, 1001, 1049])
def test_evaluation_budget_never_exceeded(alg, budget):
    algo = ALGORITHMS[alg]()
    res = minimize(box(2, -1, 1, sphere), algo, Termination(evaluations=budget), seed=0)
    assert res.evaluations <= budget
    assert budget - res.evaluations < algo.evaluations_per_generation()


def test_budget_below_initial_population_rejected():
    with pytest.raises(ValueError):
        minimize(box(2, -1, 1, sphere), CuckooSearch(), Termination(evaluations=10))
    with pytest.raises(ValueError):
        Termination(iterations=5, evaluations=100)
    with pytest.raises(ValueError):
        Termination()


def test_hybrid_best_never_worsens_multiobjective():
    p = box(4, 0, 1, toy3, n_obj=3)
    seen = []
    res = minimize(p, HybridCSFA(), Termination(iterations=150), seed=5, callback=lambda s: seen.append(s.best_f))
    H = res.history.f
    assert H.shape == (151, 3) and np.all(np.isfinite(H))
    assert np.all(np.diff(H, axis=0) <= 0)
    # Algorithm 2: every change of the best is a strict decrease of every objective.
    changed = np.any(np.diff(H, axis=0) != 0, axis=1)
    assert changed.sum() >= 3
    assert np.all(np.diff(H, axis=0)[changed] < 0)
    np.testing.assert_array_equal(np.array(seen), H)
    np.testing.assert_array_equal(toy3(res.x[None])[0], res.f)


@pytest.mark.parametrize("alg", ["cs", "hcsfa"])
def test_nests_are_replaced_greedily(alg):
    pops = []
    minimize(
        box(3, -5, 5, rastrigin), alg, Termination(iterations=30), seed=2, callback=lambda s: pops.append(s.pop_F[:, 0])
    )
    assert np.all(np.diff(np.array(pops), axis=0) <= 0)


def infeasible_sphere(X, bad_value):
    """Sphere around 0 whose best region (x0 < 0.3) is infeasible, so a bug that let
    an infeasible row win would show up as a tiny objective value."""
    F = sphere(X, c=0.0)
    F[X[:, 0] < 0.3] = bad_value
    return F


@pytest.mark.parametrize("alg", ALGS)
@pytest.mark.parametrize("bad", [np.inf, np.nan, -np.inf])
def test_infeasible_never_best(alg, bad):
    res = minimize(box(2, -1, 1, lambda X: infeasible_sphere(X, bad)), alg, Termination(iterations=80), seed=0)
    assert res.feasible and np.isfinite(res.f[0])
    assert res.x[0] >= 0.3
    assert abs(res.f[0] - 0.09) < 1e-2  # constrained optimum at (0.3, 0)
    assert np.all(np.isfinite(res.history.f[np.isfinite(res.history.f[:, 0])]))


@pytest.mark.parametrize("alg", ALGS)
def test_partially_nan_rows_never_best_multiobjective(alg):
    def f(X):
        F = toy3(X)
        F[X[:, 0] < 0.5, 0] = np.nan  # "good" in objectives 2 and 3, broken in 1
        F[X[:, 1] < 0.3, 2] = -np.inf
        return F

    res = minimize(box(3, 0, 1, f, n_obj=3), alg, Termination(iterations=30), seed=1)
    assert res.feasible and np.all(np.isfinite(res.f))
    assert res.x[0] >= 0.5 and res.x[1] >= 0.3


@pytest.mark.parametrize("alg", ALGS)
def test_all_infeasible_reported_as_such(alg):
    p = box(2, -1, 1, lambda X: np.full((X.shape[0], 2), np.nan), n_obj=2)
    res = minimize(p, alg, Termination(iterations=5), seed=0)
    assert not res.feasible
    assert np.all(np.isposinf(res.f)) and np.all(np.isnan(res.x))
    assert np.all(np.isposinf(res.history.f))


def test_callback_sees_generation_designs_and_can_stop():
    states = []

    def cb(s):
        states.append(s)
        return s.iteration == 3

    res = minimize(box(3, -5, 5, sphere), CuckooSearch(n=10), Termination(iterations=50), seed=0, callback=cb)
    assert [s.iteration for s in states] == [0, 1, 2, 3]
    assert states[0].X.shape == (10, 3) and states[1].X.shape == (20, 3) and states[1].F.shape == (20, 1)
    np.testing.assert_array_equal(states[2].F, sphere(states[2].X))
    assert res.stopped_early and not res.interrupted and res.iterations == 3
    assert res.evaluations == 10 + 3 * 20
    # A stop requested by the last generation's callback is a normal end.
    res = minimize(box(3, -5, 5, sphere), CuckooSearch(n=10), Termination(iterations=3), seed=0, callback=cb)
    assert not res.stopped_early


@pytest.mark.parametrize("where", ["evaluate", "callback"])
def test_keyboard_interrupt_returns_result_so_far(where):
    count = {"n": 0}

    def f(X):
        count["n"] += 1
        if where == "evaluate" and count["n"] == 6:
            raise KeyboardInterrupt
        return sphere(X)

    def cb(s):
        if where == "callback" and s.iteration == 2:
            raise KeyboardInterrupt

    p = box(3, -5, 5, f)
    res = minimize(p, "cs", Termination(iterations=100), seed=0, callback=cb)
    assert res.interrupted and res.stopped_early and res.feasible
    assert res.iterations == 2 and res.history.f.shape == (3, 1)
    assert res.evaluations == (5 * 25 if where == "evaluate" else 25 + 2 * 50)
    np.testing.assert_array_equal(sphere(res.x[None])[0], res.f)

    count["n"] = 0
    with pytest.raises(KeyboardInterrupt) as exc:
        minimize(p, "cs", Termination(iterations=100), seed=0, callback=cb, on_interrupt="raise")
    assert isinstance(exc.value, OptimizationInterrupted)
    assert exc.value.result.interrupted and np.isfinite(exc.value.result.f[0])


def test_x0_seeds_population_and_strict_rule_improves_on_it():
    p = box(4, 0, 1, toy3, n_obj=3)
    x0 = np.full(4, 0.45)
    f0 = toy3(x0[None])[0]
    for alg in ALGS:
        res = minimize(p, alg, Termination(iterations=20), seed=0, x0=x0)
        # x0 = 0.45 is the unique minimiser of f1 + f2, so no other point beats it in
        # both f1 and f2: under the strict rule the best after the initial population
        # is x0 itself, for every algorithm.
        np.testing.assert_array_equal(res.history.f[0], f0, err_msg=alg)
        np.testing.assert_allclose(res.history.x[0], x0, rtol=0, atol=1e-15, err_msg=alg)
        assert np.all(res.f <= f0)


def test_normalisation_handles_badly_scaled_variables():
    # Same sphere in scaled coordinates: variables of size 0.1 and 1e-4, as lengths
    # and inertias are in the mechanism. In the unit cube the runs are identical.
    scale = np.array([0.1, 1e-4, 0.1, 1e-4])

    def f(X):
        return sphere(X / scale, c=0.3)

    p1 = Problem(np.zeros(4), np.ones(4), lambda X: sphere(X, c=0.3), 1)
    p2 = Problem(np.zeros(4), scale, f, 1)
    for alg in ALGS:
        r1 = minimize(p1, alg, Termination(iterations=60), seed=3)
        r2 = minimize(p2, alg, Termination(iterations=60), seed=3)
        np.testing.assert_allclose(r2.x / scale, r1.x, rtol=1e-12, atol=1e-12)
        assert r2.f[0] < 1e-3


def test_registry_and_defaults():
    # "convex" registers itself when fourbar.balancing.convex is first imported (by fourbar.experiments.run or
    # the CLI), so whether it is there depends on what ran before in the session
    assert {"cs", "fa", "hcsfa", "nsga2"} <= set(ALGORITHMS) <= {"cs", "fa", "hcsfa", "nsga2", "convex"}
    cs, fa, hy = CuckooSearch(), FireflyAlgorithm(), HybridCSFA()
    assert (cs.n, cs.pa) == (25, 0.25)
    assert (fa.n, fa.alpha, fa.gamma, fa.beta0, fa.beta_min) == (40, 0.5, 1.0, 1.0, 0.2)
    assert (hy.n, hy.pa, hy.alpha, hy.beta_min) == (25, 0.25, 0.5, 0.2)
    assert cs.evaluations_per_generation() == 50 and fa.evaluations_per_generation() == 40
    assert hy.evaluations_per_generation() == 50
    with pytest.raises(ValueError):
        minimize(box(2, 0, 1, sphere), "nope", Termination(iterations=1))
    with pytest.raises(ValueError):
        minimize(box(2, 0, 1, lambda X: X), "cs", Termination(iterations=1))  # wrong shape
