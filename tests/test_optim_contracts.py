"""fourbar.optim's public contracts that the benchmark tests do not pin down: argument
checks and their messages, rule selection, the fields a callback and a result carry.

Found by mutation testing (tools/mutation.sh, docs/testing.md): each test here fails
for at least one change of the code that the rest of the suite let through.
"""

import numpy as np
import pytest

from fourbar.optim import (
    PARETO,
    SCALAR,
    STRICT_ALL,
    CuckooSearch,
    FireflyAlgorithm,
    HybridCSFA,
    OptimizationInterrupted,
    Problem,
    Result,
    Termination,
    get_algorithm,
    get_rule,
    minimize,
    sanitize,
    update_best,
)
from fourbar.optim.compare import brighter_matrix


def sphere(X):
    return ((X - 0.3) ** 2).sum(axis=1, keepdims=True)


def unit(d=2, f=sphere, n_obj=1):
    return Problem(np.zeros(d), np.ones(d), f, n_obj)


# ---------------------------------------------------------------- Problem
@pytest.mark.parametrize(
    "args,match",
    [
        (([0, 0], [1]), r"^lower and upper must have the same shape \(d,\), got \(2,\) and \(1,\)$"),
        (([], []), r"^lower and upper must have the same shape \(d,\), got \(0,\) and \(0,\)$"),
        (([0, -np.inf], [1, 1]), "^bounds must be finite$"),
        (([0, 0], [1, np.nan]), "^bounds must be finite$"),
        (([0, 2], [1, 1]), "^every upper bound must be >= its lower bound$"),
    ],
)
def test_problem_refuses_bad_bounds(args, match):
    with pytest.raises(ValueError, match=match):
        Problem(*args, sphere, 1)


def test_problem_other_arguments():
    with pytest.raises(ValueError, match="^n_obj must be >= 1, got 0$"):
        Problem([0], [1], sphere, 0)
    with pytest.raises(TypeError, match="^evaluate must be callable$"):
        Problem([0], [1], "sphere", 1)
    with pytest.raises(ValueError, match="^1 names for 2 variables$"):
        Problem([0, 0], [1, 1], sphere, 1, names=["a"])
    p = Problem([0, 5], [1, 5], sphere, 1, names=("a", 7))  # a fixed variable is allowed
    assert p.names == ("a", "7") and p.d == 2 and p.n_obj == 1 and p.width.tolist() == [1.0, 0.0]
    assert Problem([0], [1], sphere, 1).names is None
    assert repr(p) == "Problem(d=2, n_obj=1)"


def test_unit_cube_maps_with_a_fixed_variable():
    p = Problem([1.0, 5.0, -2.0], [3.0, 5.0, 2.0], sphere, 1)
    U = np.array([[0.0, 0.3, 1.0], [0.25, 0.9, 0.5]])
    X = p.to_bounds(U)
    np.testing.assert_array_equal(X, [[1.0, 5.0, 2.0], [1.5, 5.0, 0.0]])
    np.testing.assert_array_equal(p.to_unit(X), [[0.0, 0.0, 1.0], [0.25, 0.0, 0.5]])  # fixed -> 0


def test_check_designs_accepts_the_bounds_themselves():
    p = Problem([0.0, 1.0], [1.0, 2.0], sphere, 1)
    np.testing.assert_array_equal(p.check_designs([0.0, 2.0]), [[0.0, 2.0]])
    np.testing.assert_array_equal(p.check_designs([[1.0, 1.0], [0.5, 1.5]]), [[1.0, 1.0], [0.5, 1.5]])
    with pytest.raises(ValueError, match=r"^x0 must have shape \(2,\) or \(k, 2\), got \(3,\)$"):
        p.check_designs([0.0, 1.0, 2.0])
    for bad in ([-1e-12, 1.0], [0.0, 2.0 + 1e-12], [1.0 + 1e-12, 1.5], [0.5, 1.0 - 1e-12]):
        with pytest.raises(ValueError, match="^x0 row 0 lies outside the bounds$"):
            p.check_designs(bad)


def test_evaluate_shapes():
    p1 = Problem([0, 0], [1, 1], lambda X: X.sum(axis=1), 1)  # (n,) accepted for one objective
    np.testing.assert_array_equal(p1.evaluate(np.ones((3, 2))), np.full((3, 1), 2.0))
    p2 = Problem([0, 0], [1, 1], lambda X: X.sum(axis=1), 2)  # (n,) is not (n, 2)
    with pytest.raises(ValueError, match=r"^evaluate returned shape \(3,\), expected \(3, 2\)$"):
        p2.evaluate(np.ones((3, 2)))
    p3 = Problem([0, 0], [1, 1], lambda X: X.sum(axis=1)[:2], 1)  # wrong length
    with pytest.raises(ValueError, match=r"^evaluate returned shape \(2,\), expected \(3, 1\)$"):
        p3.evaluate(np.ones((3, 2)))
    got = []
    p4 = Problem([0, 0], [1, 1], lambda X: got.append(X) or X[:, :1], 1)
    p4.evaluate(np.asfortranarray(np.ones((3, 2), dtype=np.float32)))
    assert got[0].dtype == np.float64 and got[0].flags.c_contiguous


# ---------------------------------------------------------------- Termination
def test_termination_arguments_and_generations():
    with pytest.raises(ValueError, match="^give exactly one of iterations= or evaluations=$"):
        Termination()
    with pytest.raises(ValueError, match="^give exactly one of iterations= or evaluations=$"):
        Termination(iterations=1, evaluations=100)
    with pytest.raises(ValueError, match="^iterations must be >= 0, got -1$"):
        Termination(iterations=-1)
    with pytest.raises(ValueError, match="^evaluations must be >= 1, got 0$"):
        Termination(evaluations=0)
    assert Termination(iterations=0).max_generations(25, 50) == 0
    assert Termination(evaluations=1).evaluations == 1 and Termination(evaluations=1).iterations is None
    assert Termination(iterations=7).iterations == 7 and Termination(iterations=7).evaluations is None
    assert Termination(evaluations=25).max_generations(25, 50) == 0  # exactly the initial population
    assert Termination(evaluations=124).max_generations(25, 50) == 1
    assert Termination(evaluations=125).max_generations(25, 50) == 2
    with pytest.raises(
        ValueError,
        match="^an evaluation budget of 24 does not cover the initial population "
        r"\(25\)$",
    ):
        Termination(evaluations=24).max_generations(25, 50)
    assert repr(Termination(iterations=3)) == "Termination(iterations=3)"
    assert repr(Termination(evaluations=300)) == "Termination(evaluations=300)"


# ---------------------------------------------------------------- rules
def test_get_rule_defaults_names_and_errors():
    assert get_rule(None, 1) is SCALAR and get_rule(None, 2) is STRICT_ALL and get_rule(None, 9) is STRICT_ALL
    assert get_rule("pareto", 3) is PARETO and get_rule(PARETO, 3) is PARETO and get_rule("scalar", 1) is SCALAR
    assert get_rule("strict-all", 1) is STRICT_ALL
    with pytest.raises(
        ValueError,
        match=r"^unknown comparison rule 'best'; known: \['balanced-member', "
        r"'pareto', 'scalar', 'strict-all'\]$",
    ):
        get_rule("best", 2)
    for rule in ("scalar", SCALAR):
        with pytest.raises(ValueError, match="^the scalar rule needs exactly one objective$"):
            get_rule(rule, 2)
    assert (SCALAR.name, STRICT_ALL.name, PARETO.name) == ("scalar", "strict-all", "pareto")
    assert repr(STRICT_ALL) == "<Rule 'strict-all'>"


def test_scalar_rule_refuses_several_objectives_on_either_side():
    for a, b in ((np.zeros((2, 2)), np.zeros(1)), (np.zeros((2, 1)), np.zeros(2))):
        for op in (SCALAR.better, SCALAR.accept):
            with pytest.raises(ValueError, match="^the scalar rule needs exactly one objective$"):
                op(a, b)


def test_scalar_accept_is_yangs_less_or_equal_and_infeasible_never_replaces_feasible():
    a = np.array([[1.0], [2.0], [np.inf], [np.nan], [np.inf]])
    b = np.array([[1.0], [1.0], [1.0], [np.inf], [np.nan]])
    assert SCALAR.accept(a, b).tolist() == [True, False, False, True, True]
    assert SCALAR.better(a, b).tolist() == [False, False, False, False, False]


@pytest.mark.parametrize("m", [2, 3, 4, 5, 9])
def test_strict_all_needs_every_objective_smaller(m):
    b = np.ones(m)
    for k in range(m):  # equal in objective k only, smaller in all others
        a = np.full(m, 0.5)
        a[k] = 1.0
        assert not STRICT_ALL.better(a[None], b)[0], k
        assert STRICT_ALL.accept(a[None], b).tolist() == [False]
        assert PARETO.better(a[None], b)[0]
    assert STRICT_ALL.better(np.full((1, m), 0.5), b)[0]
    # broadcasting (n, m) against (k, 1, m), the shape the firefly's brightness needs
    A = np.array([np.full(m, 0.5), np.full(m, 2.0)])
    assert STRICT_ALL.better(A[None, :, :], A[:, None, :]).tolist() == [[False, False], [True, False]]


def test_rules_clean_rows_with_any_non_finite_value():
    a = np.array([[0.0, np.nan], [np.inf, 0.0], [0.0, -np.inf], [0.5, 0.5]])
    inf_row = np.array([np.inf, np.inf])
    for rule in (STRICT_ALL, PARETO):
        assert rule.better(a, np.array([1.0, 1.0])).tolist() == [False, False, False, True]
        # every non-finite row counts as all +inf, so any finite row beats it ...
        assert rule.better(np.array([[5.0, 5.0]]), a[:3]).tolist() == [True, True, True]
        # ... and it beats nothing, not even another infeasible row
        assert not rule.better(a[:3], inf_row).any()


def test_sanitize_makes_whole_rows_infinite():
    F = np.array([[1.0, np.nan, 2.0], [3.0, 4.0, 5.0], [-np.inf, 0.0, 0.0]])
    S = sanitize(F)
    assert S.tolist() == [[np.inf] * 3, [3.0, 4.0, 5.0], [np.inf] * 3]
    assert np.isnan(F[0, 1])  # a copy: the input is untouched
    clean = np.ones((2, 2))
    out = sanitize(clean)
    assert out is not clean and out.tolist() == clean.tolist()
    with pytest.raises(ValueError, match=r"^objective array must be 2-D \(n, m\), got shape \(3,\)$"):
        sanitize(np.ones(3))


def test_update_best_takes_the_chain_and_the_first_of_equals():
    F = np.array([[5.0], [3.0], [3.0], [4.0], [1.0], [1.0]])
    assert update_best(np.array([np.inf]), F, SCALAR) == 4
    assert update_best(np.array([3.0]), F[:4], SCALAR) == -1
    assert update_best(np.array([6.0]), F[:1], SCALAR) == 0
    assert update_best(np.array([6.0]), F[[3, 1]], SCALAR) == 1


def test_brighter_matrix_against_other_attractors():
    F = np.array([[1.0, 1.0], [3.0, 3.0]])
    G = np.array([[0.5, 0.5], [2.0, 2.0], [0.5, 4.0]])
    M = brighter_matrix(F, STRICT_ALL, G)
    assert M.shape == (2, 3)
    assert M.tolist() == [[True, False, False], [True, True, False]]
    assert brighter_matrix(F, STRICT_ALL).tolist() == [[False, False], [True, False]]


# ---------------------------------------------------------------- driver
def test_get_algorithm_names_objects_and_errors():
    assert isinstance(get_algorithm("cs"), CuckooSearch) and isinstance(get_algorithm("fa"), FireflyAlgorithm)
    assert get_algorithm("hcsfa", n=7).n == 7
    cs = CuckooSearch(n=5)
    assert get_algorithm(cs) is cs
    with pytest.raises(TypeError, match="^parameters can only be given with an algorithm name$"):
        get_algorithm(cs, n=3)
    for bad in ("nope", None, 3):
        with pytest.raises(ValueError, match=r"^unknown algorithm .*; known: fa, cs, hcsfa, nsga2"):
            get_algorithm(bad)
    assert repr(CuckooSearch(n=5)) == "CuckooSearch(n=5, pa=0.25, beta=1.5, step_scale=0.01)"


def test_minimize_argument_errors():
    with pytest.raises(TypeError, match=r"^problem must be a fourbar.optim.Problem$"):
        minimize(sphere, "cs", 1)
    with pytest.raises(ValueError, match=r"^on_interrupt must be 'return' or 'raise'$"):
        minimize(unit(), "cs", 1, on_interrupt="ignore")


def test_an_int_termination_is_a_number_of_generations():
    res = minimize(unit(), "cs", np.int64(3), seed=0)
    assert res.iterations == 3 and res.evaluations == 25 + 3 * 50


def test_result_fields():
    res = minimize(unit(3), HybridCSFA(n=6), Termination(iterations=4), seed=12, rule="scalar")
    assert (res.algorithm, res.seed, res.rule, res.iterations) == ("hcsfa", 12, "scalar", 4)
    assert res.evaluations == 6 + 4 * 12 and res.feasible and not res.stopped_early and not res.interrupted
    assert res.pop_X.shape == (6, 3) and res.pop_F.shape == (6, 1)
    np.testing.assert_array_equal(res.pop_F, sphere(res.pop_X))
    np.testing.assert_array_equal(res.history.evaluations, [6, 18, 30, 42, 54])
    assert res.history.evaluations.dtype == np.int64
    fa = minimize(unit(3, lambda X: np.column_stack([sphere(X)[:, 0], X[:, 0]]), 2), "fa", 2, seed=1)
    assert (fa.algorithm, fa.rule, fa.seed) == ("fa", "strict-all", 1)
    r = Result(x=np.zeros(1), f=np.zeros(1), evaluations=0, iterations=0, history=None)
    assert (r.stopped_early, r.interrupted, r.feasible, r.algorithm, r.seed, r.rule) == (
        False,
        False,
        True,
        "",
        None,
        "",
    )
    assert r.pop_X.shape == (0, 0) and r.pop_F.shape == (0, 0) and r.archive_seconds == 0.0


def test_callback_state_fields():
    states = []
    p = Problem([0.0, 10.0], [2.0, 20.0], sphere, 1)
    minimize(p, CuckooSearch(n=4), Termination(evaluations=4 + 3 * 8 + 5), seed=3, callback=states.append)
    assert [s.iteration for s in states] == [0, 1, 2, 3]
    assert [s.evaluations for s in states] == [4, 12, 20, 28]
    assert all(s.max_iterations == 3 and s.algorithm == "cs" for s in states)
    for s in states:
        assert s.pop_X.shape == (4, 2) and s.pop_F.shape == (4, 1) and s.feasible
        assert np.all((s.pop_X >= p.lower) & (s.pop_X <= p.upper))  # bounds space, not the unit cube
        np.testing.assert_array_equal(s.pop_F, sphere(s.pop_X))
        np.testing.assert_array_equal(s.best_f, sphere(s.best_x[None])[0])
        assert s.best_f[0] == min(s.F.min(), s.best_f[0])
    assert states[-1].best_f[0] <= min(s.F.min() for s in states)


def test_no_callback_runs_the_same():
    a = minimize(unit(), "cs", 5, seed=4)
    b = minimize(unit(), "cs", 5, seed=4, callback=lambda s: False)
    np.testing.assert_array_equal(a.history.f, b.history.f)
    np.testing.assert_array_equal(a.pop_X, b.pop_X)


def test_state_feasible_while_nothing_is_feasible():
    seen = []

    def f(X):
        F = sphere(X)
        if len(seen) < 1:
            F[:] = np.inf
        return F

    minimize(unit(2, f), CuckooSearch(n=4), 2, seed=0, callback=lambda s: seen.append(s.feasible))
    assert seen == [False, True, True]


def test_x0_rows_fill_the_initial_population():
    calls = []

    def f(X):
        calls.append(X.copy())
        return sphere(X)

    p = Problem([0.0, 0.0], [2.0, 4.0], f, 1)
    x0 = np.array([[0.5, 1.0], [2.0, 0.0]])
    minimize(p, CuckooSearch(n=5), 0, seed=1, x0=x0)
    np.testing.assert_array_equal(calls[0][:2], x0)
    U = np.random.default_rng(1).random((5, 2))  # the rest: the run's first uniform draws
    np.testing.assert_array_equal(calls[0][2:], p.to_bounds(U)[2:])
    many = np.tile([1.0, 1.0], (8, 1))
    calls.clear()
    minimize(p, CuckooSearch(n=5), 0, seed=1, x0=many)  # more rows than nests: the first n
    np.testing.assert_array_equal(calls[0], many[:5])


def test_interrupt_in_the_first_population_returns_an_empty_result():
    def f(X):
        raise KeyboardInterrupt

    res = minimize(unit(), "cs", 5, seed=0)
    assert res.feasible
    res = minimize(unit(2, f), "cs", 5, seed=0)
    assert res.interrupted and res.stopped_early and not res.feasible and res.iterations == 0
    assert res.pop_X.shape == (0, 2) and res.pop_F.shape == (0, 1) and res.history.f.shape == (0, 1)
    assert res.evaluations == 0 and np.all(np.isnan(res.x)) and np.all(np.isposinf(res.f))
    with pytest.raises(OptimizationInterrupted, match="^optimisation interrupted$") as e:
        minimize(unit(2, f), "cs", 5, seed=0, on_interrupt="raise")
    assert e.value.result.interrupted


def test_pareto_rule_is_ordinary_dominance():
    b = np.array([1.0, 1.0])
    a = np.array([[0.5, 2.0], [2.0, 2.0], [1.0, 1.0], [1.0, 0.5], [0.5, 0.5]])
    assert PARETO.better(a, b).tolist() == [False, False, False, True, True]
    # broadcasting (n, m) against (k, 1, m), the shape the firefly's brightness needs
    A = np.array([[0.5, 0.5], [1.0, 0.5], [np.inf, 0.0]])
    assert PARETO.better(A[None, :, :], A[:, None, :]).tolist() == [
        [False, False, False],
        [True, False, False],
        [True, True, False],
    ]
    assert brighter_matrix(A, PARETO).tolist() == [[False, False, False], [True, False, False], [True, True, False]]


def test_attractiveness_is_yangs():
    from fourbar.optim import attractiveness

    assert attractiveness(0.0) == pytest.approx(1.0, rel=1e-15)  # beta0 at r = 0
    assert attractiveness(1e6) == pytest.approx(0.2, rel=1e-15)  # beta_min far away
    assert attractiveness(1.0) == pytest.approx(0.8 / np.e + 0.2, rel=1e-15)
    np.testing.assert_allclose(
        attractiveness([0.5, 2.0], beta0=2.0, beta_min=0.5, gamma=3.0),
        [1.5 * np.exp(-1.5) + 0.5, 1.5 * np.exp(-6.0) + 0.5],
        rtol=1e-15,
    )
    assert attractiveness(np.array([1], dtype=np.int64)).dtype == np.float64


def test_a_generation_that_evaluates_nothing_shows_empty_arrays():
    from types import SimpleNamespace

    from fourbar.optim import Algorithm

    class Idle(Algorithm):
        name = "idle"

        def initial_evaluations(self):
            return 3

        def evaluations_per_generation(self):
            return 0

        def setup(self, ctx):
            U = ctx.initial_population(3)
            return SimpleNamespace(U=U, F=ctx.evaluate(U))

        def step(self, ctx, state, generation):
            pass

    states = []
    res = minimize(unit(2, lambda X: np.column_stack([X[:, 0], X[:, 1]]), 2), Idle(), 2, seed=0, callback=states.append)
    assert [s.X.shape for s in states] == [(3, 2), (0, 2), (0, 2)]
    assert [s.F.shape for s in states] == [(3, 2), (0, 2), (0, 2)]
    assert res.evaluations == 3 and repr(Idle()) == "Idle()"


def test_to_unit_with_widths_below_one_and_fixed_variables():
    p = Problem([0.0, 5.0, 1.0], [0.5, 5.0, 1.25], sphere, 1)
    np.testing.assert_allclose(
        p.to_unit([[0.25, 5.0, 1.0], [0.5, 7.0, 1.25]]), [[0.5, 0.0, 0.0], [1.0, 0.0, 1.0]], rtol=0, atol=1e-15
    )  # a fixed variable maps to 0 whatever its value
    assert p.check_designs([0, 5, 1]).dtype == np.float64


def test_balanced_member_rule_by_hand_row_by_row():
    """Smaller largest objective wins; equal largest: the smaller sum; a NaN row never wins."""
    from fourbar.optim.compare import BALANCED_MEMBER

    a = np.array([[1.0, 3.0], [2.0, 2.0], [3.0, 0.2], [3.0, 0.5], [np.nan, 0.0], [0.0, 4.0]])
    b = np.array([[3.0, 0.5], [2.5, 2.5], [3.0, 0.5], [3.0, 0.5], [1.0, 1.0], [5.0, 5.0]])
    # largest 3 = 3 and sum 4 > 3.5; 2 < 2.5; 3 = 3 and 3.2 < 3.5; all equal; NaN; 4 < 5
    assert BALANCED_MEMBER.better(a, b).tolist() == [False, True, True, False, False, True]
    assert BALANCED_MEMBER.better(a, b[0]).tolist() == [False, True, True, False, False, False]


def test_scalar_rule_takes_one_objective_as_a_vector_or_rows():
    assert SCALAR.accept(np.array([1.0]), np.array([2.0])).tolist() is True
    assert SCALAR.accept(np.array([[2.0], [1.0]]), np.array([[1.0], [1.0]])).tolist() == [False, True]
    for a, b in [(np.ones(2), np.ones(1)), (np.ones(1), np.ones((1, 2)))]:
        with pytest.raises(ValueError, match="^the scalar rule needs exactly one objective$"):
            SCALAR.accept(a, b)
        with pytest.raises(ValueError, match="^the scalar rule needs exactly one objective$"):
            SCALAR.better(a, b)


def test_strict_all_broadcasts_one_objective_against_several():
    """numpy's broadcasting of a last axis of 1 against m (the rules take broadcastable arrays):
    0.5 is below 1 and 3 but not below 0.2, so not better in every objective."""
    from fourbar.optim import STRICT_ALL

    a, b = np.array([[0.5]]), np.array([[1.0, 0.2, 3.0]])
    assert STRICT_ALL.better(a, b).tolist() == [False]
    assert STRICT_ALL.better(a, np.array([[1.0, 0.6, 3.0]])).tolist() == [True]
    assert STRICT_ALL.better(b, a).tolist() == [False]  # 1 and 3 are not below 0.5


def test_check_designs_names_the_first_bad_row_and_refuses_no_rows_and_text():
    p = Problem([0.0, 1.0], [1.0, 2.0], sphere, 1)
    with pytest.raises(ValueError, match="^x0 row 1 has a NaN or inf entry$"):
        p.check_designs([[0.5, 1.5], [0.5, np.nan], [np.inf, 1.5]])
    with pytest.raises(ValueError, match="^x0 row 2 lies outside the bounds$"):
        p.check_designs([[0.5, 1.5], [0.0, 1.0], [0.5, 2.5]])
    with pytest.raises(ValueError, match=r"^x0 must have shape \(2,\) or \(k, 2\), got \(0, 2\)$"):
        p.check_designs(np.empty((0, 2)))
    with pytest.raises(TypeError, match="^x0 must hold real numbers, got dtype <U3$"):
        p.check_designs(["0.5", "1.5"])


def test_fixed_variables_map_to_the_unit_cube_without_a_division_warning():
    import warnings

    p = Problem([1.0, 5.0], [2.0, 5.0], sphere, 1)  # the second variable fixed at 5
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # 0 / 0 for the fixed variable would warn
        np.testing.assert_array_equal(p.to_unit([[1.5, 5.0], [2.0, 5.0]]), [[0.5, 0.0], [1.0, 0.0]])


def test_integer_check_accepts_integral_floats_and_refuses_text():
    from fourbar.optim.checks import integer

    assert integer("n", 25.0) == 25 and integer("n", np.int32(3), 1) == 3
    with pytest.raises(TypeError, match="^n must be an integer, got '3'$"):
        integer("n", "3")
    with pytest.raises(TypeError, match="^n must be an integer, got True$"):
        integer("n", True)


def test_bounds_given_as_a_number_or_nested_are_vectors():
    p = Problem(0.0, 1.0, sphere, 1)
    assert p.lower.shape == (1,) and p.upper.shape == (1,) and p.d == 1
    q = Problem([[0.0, 1.0]], [[2.0, 3.0]], sphere, 1)
    assert q.lower.shape == (2,) and q.width.tolist() == [2.0, 2.0]


def test_evaluate_outputs_are_float64_and_bad_mappings_are_named():
    p = Problem([0, 0], [1, 1], lambda X: np.ones((len(X), 1), dtype=np.int64), 1)
    assert p.evaluate(np.zeros((2, 2))).dtype == np.float64
    q = Problem([0, 0], [1, 1], lambda X: {"G": X}, 2)
    with pytest.raises(ValueError, match="^evaluate returned a mapping without 'F'$"):
        q.evaluate(np.zeros((2, 2)))
    r = Problem([0, 0], [1, 1], lambda X: {"F": X, "g": np.zeros(3)}, 2)
    with pytest.raises(ValueError, match=r"^evaluate's output 'g' has shape \(3,\), expected 2 rows$"):
        r.evaluate(np.zeros((2, 2)))


def test_only_the_objectives_output_is_sanitised():
    class Archive:
        rows = []

        def add(self, X, F):
            self.rows.append(np.array(F))

    def evaluate(X):  # objectives with a NaN in the first row; g with a NaN too
        obj = X.copy()
        obj[0, 1] = np.nan
        g = X[:, :1].copy()
        g[0, 0] = np.nan
        return {"F": X.copy(), "objectives": obj, "g": g}

    seen = []
    arch = Archive()
    minimize(
        Problem([0, 0], [1, 1], evaluate, 2), "cs", 0, seed=1, archive=arch, callback=lambda s: seen.append(s.outputs)
    )
    assert arch.rows[0][0].tolist() == [np.inf, np.inf] and np.isfinite(arch.rows[0][1:]).all()
    assert seen[0]["objectives"][0].tolist() == [np.inf, np.inf]
    assert np.isnan(seen[0]["g"][0, 0]) and np.isfinite(seen[0]["g"][1:]).all()
