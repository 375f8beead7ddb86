"""The compiled generation step (``fourbar.optim.kernels``) against the rules' NumPy methods and by-hand loops.

The four built-in rules are compiled; their NumPy methods in ``compare.py`` (tested on
examples in ``test_optim.py``) are the reference here, on populations with
infeasible (inf, NaN, -inf) rows. The firefly step with drawn noise is checked
against ``firefly_move`` with the same draws placed by hand at ``noise[i, j]`` in the
documented order (fireflies by index, attractors brightest first, then the walk).
"""

import numpy as np
import pytest

from fourbar.optim import BALANCED_MEMBER, PARETO, RULES, SCALAR, STRICT_ALL, Rule, update_best
from fourbar.optim.compare import brighter_matrix, rule_code
from fourbar.optim.cuckoo import greedy_replace
from fourbar.optim.firefly import firefly_move, firefly_step, move_order

BUILTIN = [SCALAR, STRICT_ALL, PARETO, BALANCED_MEMBER]


def population(rng, n, m):
    """Values with ties, a few infeasible rows (inf, NaN, -inf) and one partly NaN row."""
    F = rng.integers(0, 4, size=(n, m)).astype(float) + (rng.random((n, m)) < 0.5) * 0.5
    F[1] = np.inf
    F[3, 0] = np.nan
    F[5, -1] = -np.inf
    return F


class NumpyOnly(Rule):
    """A user's rule with the behaviour of a built-in one: it takes the NumPy path."""

    def __init__(self, rule):
        self.rule, self.name = rule, "user-" + rule.name

    def better(self, a, b):
        return self.rule.better(a, b)

    def accept(self, a, b):
        return self.rule.accept(a, b)


@pytest.mark.parametrize("rule", BUILTIN, ids=lambda r: r.name)
@pytest.mark.parametrize("seed", range(5))
def test_compiled_rules_equal_their_numpy_methods(rule, seed):
    rng = np.random.default_rng(seed)
    m = 1 if rule is SCALAR else int(rng.integers(2, 5))
    F, G = population(rng, 9, m), population(rng, 7, m)[::-1].copy()
    assert rule_code(rule, F, G) >= 0 and rule_code(NumpyOnly(rule), F, G) == -1
    want = rule.better(G[None, :, :], F[:, None, :])
    np.testing.assert_array_equal(brighter_matrix(F, rule, G), want)
    assert brighter_matrix(F, rule, G).dtype == np.bool_  # documented: (n, k) bool
    np.testing.assert_array_equal(brighter_matrix(F, rule), rule.better(F[None, :, :], F[:, None, :]))
    # Algorithm 2: a sequential pass with the NumPy method
    for best in (np.full(m, np.inf), F[0].copy(), np.full(m, 1.0)):
        k, cur = -1, best
        for i, row in enumerate(F):
            if rule.better(row, cur):
                k, cur = i, row
        assert update_best(best, F, rule) == k
    # greedy replacement: accept, then copy the accepted rows
    U, T = rng.random((9, 3)), rng.random((9, 3))
    F_new = population(rng, 9, m)[rng.permutation(9)]
    ok = rule.accept(F_new, F)
    U2, F2 = U.copy(), F.copy()
    got = greedy_replace(U2, F2, T, F_new, rule)
    np.testing.assert_array_equal(got, ok)
    assert got.dtype == np.bool_  # documented: (n,) bool
    np.testing.assert_array_equal(U2, np.where(ok[:, None], T, U))
    np.testing.assert_array_equal(F2, np.where(ok[:, None], F_new, F))
    U3, F3 = U.copy(), F.copy()
    greedy_replace(U3, F3, T, F_new, NumpyOnly(rule))  # the NumPy path gives the same
    np.testing.assert_array_equal(U3, U2)
    np.testing.assert_array_equal(F3, F2)


def test_rule_code_only_for_the_builtin_objects_and_float_arrays():
    F = np.ones((3, 2))
    assert [rule_code(r, F) for r in BUILTIN[1:]] == [1, 2, 3]
    assert rule_code(SCALAR, F) == -1 and rule_code(SCALAR, np.ones((3, 1))) == 0  # the scalar rule needs m = 1
    assert rule_code(STRICT_ALL, F.astype(np.float32)) == -1 and rule_code(STRICT_ALL, F, np.ones((3, 3))) == -1
    assert set(RULES.values()) == set(BUILTIN)
    with pytest.raises(ValueError, match="exactly one objective"):  # the NumPy path keeps its check
        brighter_matrix(F, SCALAR)


@pytest.mark.parametrize("seed", range(5))
def test_move_order_is_the_stable_sort_of_the_counts(seed):
    M = np.random.default_rng(seed).random((12, 12)) < 0.3
    np.testing.assert_array_equal(move_order(M), np.argsort(M.sum(axis=1), kind="stable"))


@pytest.mark.parametrize("walk", [True, False])
@pytest.mark.parametrize("seed", range(4))
def test_firefly_step_draws_one_rand_per_move_in_the_order_of_the_moves(seed, walk):
    rng = np.random.default_rng(seed)
    n, d = 8, 3
    U, A = rng.random((n, d)), rng.random((n, d))
    M = brighter_matrix(population(rng, n, 2), STRICT_ALL)
    order = move_order(M)
    draws = np.random.default_rng(100 + seed)
    noise = np.full((n, n, d), np.nan)  # entries that no move uses stay NaN and would show
    for i in range(n):
        js = [j for j in order if M[i, j]]
        for j in js:
            noise[i, j] = draws.random(d)
        if not js and walk:
            noise[i, i] = draws.random(d)
    want = firefly_move(U, A, M, noise, 0.3, 1.0, 0.2, 2.0, order=order, walk_unattracted=walk)
    assert np.all(np.isfinite(want))
    rng2 = np.random.default_rng(100 + seed)
    got = firefly_step(U, A, M, rng2, 0.3, 1.0, 0.2, 2.0, walk_unattracted=walk)
    np.testing.assert_array_equal(got, want)
    assert rng2.random() == draws.random()  # and nothing more was drawn


def test_firefly_move_refuses_arrays_that_do_not_fit():
    U, M = np.zeros((3, 2)), np.zeros((3, 3), dtype=bool)
    with pytest.raises(ValueError, match="noise must have shape"):
        firefly_move(U, U, M, np.zeros((3, 2, 2)), 0.1)
    with pytest.raises(ValueError, match="shapes do not match"):
        firefly_move(U, np.zeros((2, 2)), M, np.zeros((3, 3, 2)), 0.1)
    with pytest.raises(ValueError, match="order must hold attractor indices"):
        firefly_move(U, U, M, np.zeros((3, 3, 2)), 0.1, order=[0, 3])
    with pytest.raises(IndexError, match="k >= n"):  # the walk of firefly 2 would need noise[2, 2]
        firefly_move(U, U[:2], np.zeros((3, 2), dtype=bool), np.zeros((3, 2, 2)), 0.1)


@pytest.mark.parametrize(
    "shapes",
    [
        ((9, 3), (9, 3), (9, 2), (5, 2)),  # fewer trials than nests
        ((9, 3), (9, 4), (9, 2), (9, 2)),  # trials of another dimension
        ((4, 9), (4, 9), (9, 2), (9, 2)),  # 4 nests, 9 values
        ((2, 3), (2, 3), (9, 2), (9, 2)),
    ],
)  # 2 nests, 9 values of 2 objectives
def test_greedy_replace_refuses_arrays_that_do_not_fit(shapes):
    """Only arrays that fit reach the compiled kernel (which reads them unchecked); the others
    take the NumPy path, whose broadcasting refuses them."""
    rng = np.random.default_rng(0)
    U, T, F, F_new = (rng.random(s) for s in shapes)
    with pytest.raises(ValueError):
        greedy_replace(U, F, T, F_new, STRICT_ALL)


def test_move_order_of_a_relation_that_is_not_square_by_hand():
    from fourbar.optim import kernels

    M = np.array([[True, True], [False, False], [True, False]])  # counts 2, 0, 1
    np.testing.assert_array_equal(kernels.move_order(M), [1, 2, 0])


@pytest.mark.parametrize(
    "U, A, brighter, order, match",
    [
        (np.zeros((3, 2)), np.zeros((2, 2)), np.zeros((2, 2), bool), None, "shapes do not match"),  # 3 movers, 2 rows
        (np.zeros((2, 2)), np.zeros((2, 2)), np.zeros(2, bool), None, "shapes do not match"),  # a relation of 1-D
        (np.zeros((2, 2)), np.zeros((2, 2)), np.zeros((2, 2), bool), [5], r"order must hold attractor indices 0\.\.1$"),
    ],
)
def test_firefly_move_names_what_does_not_fit(U, A, brighter, order, match):
    with pytest.raises(ValueError, match=match):
        firefly_move(U, A, brighter, np.zeros((U.shape[0], A.shape[0], 2)), 0.1, order=order)


def test_balanced_member_rule_of_one_objective_is_the_scalar_order():
    """With one objective the smallest largest value is the smaller value (ties: equal sums)."""
    from fourbar.optim import kernels

    F = np.array([[3.0], [1.0], [2.0], [np.inf], [1.0]])
    assert rule_code(BALANCED_MEMBER, F, F) == 3
    np.testing.assert_array_equal(kernels.brighter(3, F, F), F[None, :, 0] < F[:, None, 0])
    np.testing.assert_array_equal(brighter_matrix(F, BALANCED_MEMBER), BALANCED_MEMBER.better(F[None], F[:, None]))


@pytest.mark.parametrize("rule", BUILTIN, ids=lambda r: r.name)
@pytest.mark.parametrize("seed", range(4))
def test_sanitize_and_best_is_sanitize_then_algorithm_2(rule, seed):
    from fourbar.optim import kernels
    from fourbar.optim.compare import sanitize

    rng = np.random.default_rng(seed)
    m = 1 if rule is SCALAR else int(rng.integers(2, 5))
    F = population(rng, 9, m)
    for best in (np.full(m, np.inf), F[0].copy(), np.full(m, 1.0)):
        # the reference: NumPy's mask by hand, then the rule's NumPy method in a sequential pass
        want = np.where(np.all(np.isfinite(F), axis=1)[:, None], F, np.inf)
        k, cur = -1, best
        for i, row in enumerate(want):
            if rule.better(row, cur):
                k, cur = i, row
        G, got = kernels.sanitize_and_best(rule_code(rule, F), best[None, :], F)
        np.testing.assert_array_equal(G, want)
        assert got == k and G is not F and np.isnan(F[3, 0])  # a new array, F unchanged
        np.testing.assert_array_equal(G, sanitize(F))


@pytest.mark.parametrize("walk", [True, False])
@pytest.mark.parametrize("rule", BUILTIN, ids=lambda r: r.name)
def test_attraction_is_brightness_order_and_count_by_numpy(rule, walk):
    from fourbar.optim import kernels

    rng = np.random.default_rng(5)
    F = population(rng, 10, 1 if rule is SCALAR else 3)
    M, order, moves = kernels.attraction(rule_code(rule, F), F, walk)
    want = rule.better(F[None, :, :], F[:, None, :])  # M[i, j]: j brighter than i
    np.testing.assert_array_equal(M, want)
    np.testing.assert_array_equal(order, np.argsort(want.sum(axis=1), kind="stable"))
    per_row = want.sum(axis=1)
    assert moves == per_row.sum() + (walk * (per_row == 0)).sum()


@pytest.mark.parametrize("seed", range(4))
def test_attracted_eggs_are_the_levy_eggs_moved_by_firefly_move(seed):
    from fourbar.optim import kernels
    from fourbar.optim.cuckoo import mantegna_sigma

    rng = np.random.default_rng(seed)
    n, d, beta, scale = 9, 4, 1.5, 0.01
    U, best = rng.random((n, d)), rng.random(d)
    a, b, z = rng.standard_normal((3, n, d))
    M = brighter_matrix(population(rng, n, 2), STRICT_ALL)
    order = move_order(M)
    moves = int(M.sum() + (~M.any(axis=1)).sum())
    noise = rng.random((moves, d))
    sigma = mantegna_sigma(beta)
    # NumPy's statement of Yang's get_cuckoos (the last place may differ: pow)
    eggs = np.clip(U + scale * (sigma * a / np.abs(b) ** (1 / beta)) * (U - best) * z, 0.0, 1.0)
    np.testing.assert_allclose(kernels.lay_eggs(U, best, a, b, z, sigma, beta, scale), eggs, rtol=0, atol=1e-15)
    # the firefly move with the draws placed by hand in the documented order (see above)
    dense = np.full((n, n, d), np.nan)
    row = 0
    for i in range(n):
        js = [j for j in order if M[i, j]] or [i]
        for j in js:
            dense[i, j] = noise[row]
            row += 1
    want = firefly_move(
        kernels.lay_eggs(U, best, a, b, z, sigma, beta, scale), U, M, dense, 0.4, 1.0, 0.2, 1.0, order=order
    )
    got = kernels.attracted_eggs(U, best, a, b, z, sigma, beta, scale, M, order, noise, 0.4, 1.0, 0.2, 1.0)
    np.testing.assert_array_equal(got, want)
    assert np.all((got >= 0) & (got <= 1))


def _two_objectives(X):
    F = np.stack([((X - 0.3) ** 2).sum(axis=1), ((X + 0.2) ** 2).sum(axis=1)], axis=1)
    F[X[:, 0] > 0.9] = np.nan  # some infeasible designs
    return F


def _algorithms():
    from fourbar.optim import FireflyAlgorithm, HybridCSFA

    # the registered ones, and FA/H-CS-FA with parameters off their defaults (the NumPy
    # path passes them on by keyword, the compiled one by position)
    return [
        "cs",
        "fa",
        "hcsfa",
        FireflyAlgorithm(n=12, gamma=0.4, beta_min=0.1, walk_unattracted=False),
        HybridCSFA(n=10, gamma=0.4, beta_min=0.1),
    ]


@pytest.mark.parametrize("algorithm", _algorithms(), ids=["cs", "fa", "hcsfa", "fa-no-walk", "hcsfa-gamma"])
def test_the_compiled_steps_give_the_run_of_the_rules_numpy_methods(algorithm):
    # a user's rule (NumpyOnly) takes the checked NumPy path of every step: the same run, bit for bit
    from fourbar.optim import Problem, Termination, minimize

    p = Problem([-1.0] * 5, [1.0] * 5, _two_objectives, n_obj=2)
    fast = minimize(p, algorithm, Termination(iterations=40), seed=4)
    slow = minimize(p, algorithm, Termination(iterations=40), seed=4, rule=NumpyOnly(STRICT_ALL))
    np.testing.assert_array_equal(fast.history.f, slow.history.f)
    np.testing.assert_array_equal(fast.pop_X, slow.pop_X)
    assert fast.evaluations == slow.evaluations and np.isfinite(fast.f).all()


@pytest.mark.parametrize("rule", BUILTIN, ids=lambda r: r.name)
@pytest.mark.parametrize("algorithm", ["cs", "fa", "hcsfa"])
def test_a_builtin_rule_runs_the_compiled_steps_only(monkeypatch, rule, algorithm):
    """The point of the compiled path is its cost: with a built-in rule (the scalar one, code
    0, included) no step of a run goes through the checked NumPy functions; a user's rule
    with the same behaviour goes through them (so the spies see calls when there are some)."""
    from fourbar.optim import Problem, Termination, context, cuckoo, firefly, hybrid, minimize

    calls = []

    def spy(module, name):
        f = getattr(module, name)

        def counted(*args, **kwargs):
            calls.append(f"{module.__name__}.{name}")
            return f(*args, **kwargs)

        monkeypatch.setattr(module, name, counted)

    for module, name in (
        (context, "sanitize"),
        (context, "update_best"),
        (cuckoo, "greedy_replace"),
        (firefly, "brighter_matrix"),
        (firefly, "firefly_step"),
        (hybrid, "brighter_matrix"),
        (hybrid, "firefly_step"),
    ):
        spy(module, name)
    one = rule is SCALAR
    p = Problem(
        [-1.0] * 4, [1.0] * 4, (lambda X: _two_objectives(X)[:, :1]) if one else _two_objectives, n_obj=1 if one else 2
    )
    minimize(p, algorithm, Termination(iterations=3), seed=2, rule=rule)
    assert calls == []
    minimize(p, algorithm, Termination(iterations=3), seed=2, rule=NumpyOnly(rule))
    assert f"{context.__name__}.update_best" in calls
    expected = {"cs": "cuckoo.greedy_replace", "fa": "firefly.brighter_matrix", "hcsfa": "hybrid.brighter_matrix"}
    assert f"fourbar.optim.{expected[algorithm]}" in calls
