"""CS, FA and H-CS-FA generation by generation against a re-statement of docs/algorithms.md.

``Reference`` below is written from the formulas of ``docs/algorithms.md`` (§4 CS,
§5 FA, §6 H-CS-FA, §3 rules, §7 driver) and the paper's parameters
(``docs/algorithms.md`` §1), not from ``fourbar.optim``: Mantegna's sigma from its
formula with ``math.gamma``, the 0.01 step size, Yang's attractiveness, the FA
attraction of the eggs toward brighter nests, brightest first. It draws the same
random numbers in the same order (the order is part of the bit-for-bit promise:
same seed, same result) and the test compares every population passed to the
evaluator, so any change of a formula, a parameter or a step shows up.
"""

import math

import numpy as np
import pytest

from fourbar.optim import (
    CuckooSearch,
    FireflyAlgorithm,
    HybridCSFA,
    Problem,
    Termination,
    levy_steps,
    mantegna_sigma,
    minimize,
)

BETA = 1.5  # Yang's Levy index
# Mantegna (1994): sigma_u = [Gamma(1+b) sin(pi b/2) / (Gamma((1+b)/2) b 2^((b-1)/2))]^(1/b)
SIGMA = (
    math.gamma(1 + BETA) * math.sin(math.pi * BETA / 2) / (math.gamma((1 + BETA) / 2) * BETA * 2 ** ((BETA - 1) / 2))
) ** (1 / BETA)
STEP = 0.01  # Yang's step size
PA = 0.25
ALPHA0, DELTA, GAMMA, BETA0, BETA_MIN = 0.5, 0.97, 1.0, 1.0, 0.2


def two_targets(X):
    """Two conflicting objectives on [0, 1]^3 (distances to two points): a partial order."""
    return np.column_stack([((X - 0.2) ** 2).sum(1), ((X - np.array([0.9, 0.6, 0.3])) ** 2).sum(1)])


def bowl(X):
    return ((X - np.array([0.3, 0.7, 0.55])) ** 2).sum(1, keepdims=True)


class InfeasibleFirst:
    """``bowl``, but every design of the first population is infeasible (inf): until a
    feasible design is found, the Levy steps are taken relative to the cube's centre."""

    def __init__(self):
        self.calls = 0

    def __call__(self, X):
        self.calls += 1
        F = bowl(X)
        return np.full_like(F, np.inf) if self.calls == 1 else F


def better(a, b):
    """docs/algorithms.md §3: one objective '<'; several: every objective strictly smaller."""
    return bool(np.all(a < b))


def accept(a, b):
    """Greedy replacement: '<=' for one objective (Yang's CS), the strict rule for several."""
    return bool(a[0] <= b[0]) if len(a) == 1 else better(a, b)


class Reference:
    """One run of an algorithm, written from the documentation, recording every evaluated population."""

    def __init__(self, f, n, d, seed, gamma=GAMMA, step=STEP):
        self.f, self.n, self.d, self.gamma, self.step = f, n, d, gamma, step
        self.rng = np.random.default_rng(seed)
        self.calls = []
        self.best_u, self.best_f = None, None

    def evaluate(self, U):
        F = self.f(U.copy())
        self.calls.append(U.copy())
        for u, fu in zip(U, F):  # Algorithm 2: a sequential pass over the new rows
            if np.all(np.isfinite(fu)) and (self.best_f is None or better(fu, self.best_f)):
                self.best_u, self.best_f = u.copy(), fu.copy()
        return F

    def greedy(self, U, F, T, FT):
        for i in range(self.n):
            if accept(FT[i], F[i]):
                U[i], F[i] = T[i], FT[i]

    def levy_eggs(self, U):
        a = self.rng.standard_normal(U.shape) * SIGMA
        b = self.rng.standard_normal(U.shape)
        L = a / np.abs(b) ** (1 / BETA)
        best = np.full(self.d, 0.5) if self.best_u is None else self.best_u  # nothing feasible yet: the centre
        return np.clip(U + self.step * L * (U - best) * self.rng.standard_normal(U.shape), 0, 1)

    def discovery(self, U):
        keep = self.rng.random(U.shape) > PA
        r = self.rng.random()
        p1, p2 = self.rng.permutation(self.n), self.rng.permutation(self.n)
        return np.clip(U + r * (U[p1] - U[p2]) * keep, 0, 1)

    def attract(self, movers, A, FA, alpha, walk=True):
        """Yang's move of each mover i toward every attractor j brighter than A[i], brightest first;
        like Yang's ffa_move, every move (and every random walk) draws its own rand(d), in the
        order the moves are made."""
        n = len(A)
        brighter = [[better(FA[j], FA[i]) for j in range(n)] for i in range(n)]
        rank = [sum(brighter[j]) for j in range(n)]  # how many are brighter than j
        out = movers.copy()
        for i in range(n):
            js = sorted((j for j in range(n) if brighter[i][j]), key=lambda j: (rank[j], j))
            e = movers[i].copy()
            for j in js:
                r2 = np.sum((A[j] - e) ** 2)
                beta = (BETA0 - BETA_MIN) * math.exp(-self.gamma * r2) + BETA_MIN
                e = e + beta * (A[j] - e) + alpha * (self.rng.random(self.d) - 0.5)
            if not js and walk:  # nothing brighter: the random walk
                e = e + alpha * (self.rng.random(self.d) - 0.5)
            out[i] = e
        return np.clip(out, 0, 1)

    def run(self, algorithm, generations):
        U = self.rng.random((self.n, self.d))
        F = self.evaluate(U)
        for k in range(1, generations + 1):
            alpha = ALPHA0 * DELTA ** (k - 1)
            if algorithm == "fa":
                U = self.attract(U, U.copy(), F, alpha)
                F = self.evaluate(U)
                continue
            eggs = self.levy_eggs(U)
            if algorithm == "hcsfa":
                eggs = self.attract(eggs, U, F, alpha)
            self.greedy(U, F, eggs, self.evaluate(eggs))
            trial = self.discovery(U)
            self.greedy(U, F, trial, self.evaluate(trial))
        return self


def library_run(f, n_obj, algorithm, n, generations, seed):
    calls = []

    def record(X):
        calls.append(X.copy())
        return f(X)

    d = 3
    res = minimize(
        Problem(np.zeros(d), np.ones(d), record, n_obj), algorithm, Termination(iterations=generations), seed=seed
    )
    return res, calls


CASES = [(bowl, 1), (two_targets, 2)]


@pytest.mark.parametrize(
    "f,n_obj", CASES + [("infeasible first", 1)], ids=["one objective", "two objectives", "infeasible first population"]
)
@pytest.mark.parametrize(
    "name,algorithm", [("cs", CuckooSearch(n=6)), ("hcsfa", HybridCSFA(n=6)), ("fa", FireflyAlgorithm(n=6))]
)
def test_every_evaluated_population_matches_the_documented_algorithm(f, n_obj, name, algorithm):
    generations = 4  # > 1: the decay of alpha and the moving best are exercised
    mine, theirs = (InfeasibleFirst(), InfeasibleFirst()) if f == "infeasible first" else (f, f)
    res, calls = library_run(mine, n_obj, algorithm, 6, generations, seed=3)
    ref = Reference(theirs, 6, 3, seed=3).run(name, generations)
    assert len(calls) == len(ref.calls) == 1 + generations * (1 if name == "fa" else 2)
    for k, (got, want) in enumerate(zip(calls, ref.calls)):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13, err_msg=f"evaluator call {k}")
    np.testing.assert_allclose(res.f, ref.best_f, rtol=0, atol=1e-13)
    np.testing.assert_allclose(res.x, ref.best_u, rtol=0, atol=1e-13)


@pytest.mark.parametrize("f,n_obj", CASES, ids=["one objective", "two objectives"])
def test_hcsfa_is_not_cs(f, n_obj):
    """Same seed: the same initial nests, then different eggs (the FA attraction), and the
    hybrid's eggs are CS's Levy eggs moved toward brighter nests by hand."""
    cs, cs_calls = library_run(f, n_obj, CuckooSearch(n=6), 6, 1, seed=5)
    hy, hy_calls = library_run(f, n_obj, HybridCSFA(n=6), 6, 1, seed=5)
    np.testing.assert_array_equal(cs_calls[0], hy_calls[0])
    assert np.max(np.abs(cs_calls[1] - hy_calls[1])) > 1e-3
    # the CS eggs by hand, then the FA step on them with the next draws of the same stream
    ref = Reference(f, 6, 3, seed=5)
    U = ref.rng.random((6, 3))
    F = ref.evaluate(U)
    eggs = ref.levy_eggs(U)
    np.testing.assert_allclose(cs_calls[1], eggs, rtol=0, atol=1e-15)
    moved = ref.attract(eggs, U, F, ALPHA0)
    np.testing.assert_allclose(hy_calls[1], moved, rtol=0, atol=1e-13)


def test_hcsfa_differs_from_cs_on_a_case_of_the_paper():
    from tests.experiments_api import builtin, run_optimization

    a = run_optimization(builtin("b1"), 3, "cs", 1, iterations=5)
    b = run_optimization(builtin("b1"), 3, "hcsfa", 1, iterations=5)
    assert a["history"][0] == b["history"][0]  # same initial nests
    assert a["design"] != b["design"] and a["history"] != b["history"]


def test_mantegna_sigma_and_levy_steps_follow_the_formula():
    assert mantegna_sigma(1.5) == pytest.approx(SIGMA, rel=1e-15)
    assert SIGMA == pytest.approx(0.696575, abs=1e-6)  # the value quoted by Yang's codes (0.6966)
    for b in (1.0, 1.3, 1.9):
        s = (math.gamma(1 + b) * math.sin(math.pi * b / 2) / (math.gamma((1 + b) / 2) * b * 2 ** ((b - 1) / 2))) ** (
            1 / b
        )
        assert mantegna_sigma(b) == pytest.approx(s, rel=1e-15)
    assert mantegna_sigma(1.0) == pytest.approx(1.0, rel=1e-15)  # beta = 1: Cauchy steps, sigma = 1
    rng = np.random.default_rng(9)
    a, b = rng.standard_normal((4, 5)) * SIGMA, rng.standard_normal((4, 5))
    np.testing.assert_array_equal(levy_steps(np.random.default_rng(9), (4, 5)), a / np.abs(b) ** (1 / 1.5))


def test_default_parameters_are_the_papers_and_yangs():
    cs, fa, hy = CuckooSearch(), FireflyAlgorithm(), HybridCSFA()
    assert (cs.n, cs.pa, cs.beta, cs.step_scale) == (25, 0.25, 1.5, 0.01)
    assert (fa.n, fa.alpha, fa.gamma, fa.beta0, fa.beta_min, fa.alpha_decay, fa.walk_unattracted) == (
        40,
        0.5,
        1.0,
        1.0,
        0.2,
        0.97,
        True,
    )
    assert (hy.n, hy.pa, hy.alpha, hy.gamma, hy.beta0, hy.beta_min, hy.alpha_decay, hy.beta, hy.step_scale) == (
        25,
        0.25,
        0.5,
        1.0,
        1.0,
        0.2,
        0.97,
        1.5,
        0.01,
    )
    assert (cs.name, fa.name, hy.name) == ("cs", "fa", "hcsfa")


@pytest.mark.parametrize(
    "make,match",
    [
        (lambda: CuckooSearch(n=1), "n must be >= 2, got 1"),
        (lambda: CuckooSearch(pa=-0.01), r"pa must be a finite number in \[0, 1\], got -0.01"),
        (lambda: CuckooSearch(pa=1.01), r"pa must be a finite number in \[0, 1\], got 1.01"),
        (lambda: CuckooSearch(beta=0.0), r"beta must be a finite number in \(0, 2\), got 0.0"),
        (lambda: CuckooSearch(beta=2.0), r"beta must be a finite number in \(0, 2\), got 2.0"),
        (lambda: HybridCSFA(n=1), "n must be >= 2, got 1"),
        (lambda: HybridCSFA(alpha_decay=0.0), r"alpha_decay must be in \(0, 1\]"),
        (lambda: HybridCSFA(alpha_decay=1.01), r"alpha_decay must be in \(0, 1\]"),
        (lambda: FireflyAlgorithm(n=1), "n must be >= 2, got 1"),
        (lambda: FireflyAlgorithm(alpha_decay=0.0), r"alpha_decay must be in \(0, 1\]"),
        (lambda: FireflyAlgorithm(alpha_decay=1.01), r"alpha_decay must be in \(0, 1\]"),
        (lambda: FireflyAlgorithm(alpha=-0.5), "alpha, gamma and beta_min must be >= 0"),  # each one alone
        (lambda: FireflyAlgorithm(gamma=-1.0), "alpha, gamma and beta_min must be >= 0"),
        (lambda: HybridCSFA(beta_min=-0.1), "alpha, gamma and beta_min must be >= 0"),
        (lambda: CuckooSearch(step_scale=0.0), r"step_scale must be a finite number in \(0, inf\], got 0.0"),
        (lambda: CuckooSearch(step_scale=-1), r"step_scale must be a finite number in \(0, inf\], got -1.0"),
    ],
)
def test_bad_parameters_are_refused(make, match):
    with pytest.raises(ValueError, match=f"^{match}$"):
        make()


def test_parameters_on_the_edges_are_accepted():
    for a in (
        CuckooSearch(n=2, pa=0.0, beta=1.99),
        CuckooSearch(pa=1.0, beta=0.01),
        HybridCSFA(n=2, alpha_decay=1.0),
        FireflyAlgorithm(n=2, alpha_decay=1.0),
    ):
        assert a.n in (2, 25)


def test_fa_without_the_random_walk_leaves_the_brightest_in_place():
    res, calls = library_run(bowl, 1, FireflyAlgorithm(n=6, walk_unattracted=False), 6, 1, seed=3)
    ref = Reference(bowl, 6, 3, seed=3)
    U = ref.rng.random((6, 3))
    F = ref.evaluate(U)
    state = ref.rng.bit_generator.state
    still = ref.attract(U, U.copy(), F, ALPHA0, walk=False)
    ref.rng.bit_generator.state = state
    moved = ref.attract(U, U.copy(), F, ALPHA0)  # the same, and the brightest walks
    b = int(np.argmin(F[:, 0]))
    np.testing.assert_array_equal(calls[1][b], U[b])
    np.testing.assert_allclose(calls[1], still, rtol=0, atol=1e-13)
    assert np.max(np.abs(moved[b] - U[b])) > 1e-3


@pytest.mark.parametrize(
    "name,algorithm", [("fa", FireflyAlgorithm(n=6, gamma=3.0)), ("hcsfa", HybridCSFA(n=6, gamma=3.0))]
)
def test_the_absorption_coefficient_reaches_the_move(name, algorithm):
    res, calls = library_run(bowl, 1, algorithm, 6, 2, seed=4)
    ref = Reference(bowl, 6, 3, seed=4, gamma=3.0).run(name, 2)
    for got, want in zip(calls, ref.calls, strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13)


def test_hybrid_passes_its_cs_parameters_on():
    h = HybridCSFA(n=7, pa=0.4, beta=1.2, step_scale=0.02)
    assert (h.n, h.pa, h.beta, h.step_scale) == (7, 0.4, 1.2, 0.02)


# --- firefly_move's defaults and its argument checks, by hand ---


def test_firefly_move_defaults_are_yangs_parameters_by_hand():
    """One firefly at 0.2 moved toward a brighter one at 0.7, noise 0.5 (no random term):
    Yang's beta0 = 1, beta_min = 0.2, gamma = 1 give beta = 0.8 exp(-0.25) + 0.2."""
    from fourbar.optim.firefly import attractiveness, firefly_move

    beta = 0.8 * math.exp(-0.25) + 0.2
    got = firefly_move(np.array([[0.2]]), np.array([[0.7]]), np.array([[True]]), np.full((1, 1, 1), 0.5), alpha=0.3)
    assert got[0, 0] == pytest.approx(0.2 + beta * 0.5, rel=1e-15)
    # attractiveness computes in float64 whatever the input's type (float32 0.3 is 0.30000001192...)
    r2 = np.array([0.3], dtype=np.float32)
    got = attractiveness(r2)
    assert got.dtype == np.float64
    assert got[0] == 0.8 * math.exp(-float(r2[0])) + 0.2


def test_firefly_move_walks_only_when_asked_and_needs_noise_for_each_walk():
    from fourbar.optim.firefly import firefly_move

    U = np.array([[0.1], [0.2], [0.3], [0.4]])
    A = np.array([[0.5], [0.6]])  # k = 2 attractors for n = 4 movers
    noise = np.full((4, 2, 1), 0.75)  # each move adds alpha (0.75 - 0.5) = 0.1 at alpha = 0.4
    beta0 = 1.0
    # firefly 3 has no attractor: without walks it stays where it is; a walk would need noise[3, 3]
    M = np.array([[True, False], [False, True], [True, False], [False, False]])
    got = firefly_move(U, A, M, noise, alpha=0.4, beta0=beta0, beta_min=beta0, walk_unattracted=False)
    # beta0 = beta_min: beta = 1 at any distance, so a move lands on the attractor, plus 0.1
    np.testing.assert_allclose(got[:, 0], [0.6, 0.7, 0.6, 0.4], rtol=1e-15)
    with pytest.raises(IndexError, match=r"^the random walk of firefly i uses noise\[i, i\]: it needs k >= n$"):
        firefly_move(U, A, M, noise, alpha=0.4)
    # (numpy types other than float64 are read as numbers: long double noise is converted)
    got = firefly_move(
        U, A, M, noise.astype(np.longdouble), alpha=0.4, beta0=beta0, beta_min=beta0, walk_unattracted=False
    )
    np.testing.assert_allclose(got[:, 0], [0.6, 0.7, 0.6, 0.4], rtol=1e-15)


@pytest.mark.parametrize(
    "name,algorithm", [("cs", CuckooSearch(n=6, step_scale=0.05)), ("hcsfa", HybridCSFA(n=6, step_scale=0.05))]
)
def test_the_step_size_reaches_the_levy_eggs(name, algorithm):
    res, calls = library_run(bowl, 1, algorithm, 6, 2, seed=5)
    ref = Reference(bowl, 6, 3, seed=5, step=0.05).run(name, 2)
    for got, want in zip(calls, ref.calls, strict=True):
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13)


def test_lay_eggs_defaults_and_checks_by_hand():
    """Defaults beta = 1.5 (Mantegna's sigma from its formula) and Yang's step 0.01."""
    from fourbar.optim.cuckoo import lay_eggs

    assert mantegna_sigma() == pytest.approx(SIGMA, rel=1e-15)
    rng = np.random.default_rng(11)
    U, best = rng.random((4, 3)), rng.random(3)
    draws = np.random.default_rng(12)
    a, b, z = draws.standard_normal((4, 3)), draws.standard_normal((4, 3)), draws.standard_normal((4, 3))
    want = np.clip(U + 0.01 * (SIGMA * a / np.abs(b) ** (1 / 1.5)) * (U - best) * z, 0, 1)
    np.testing.assert_allclose(lay_eggs(U, best, np.random.default_rng(12)), want, rtol=0, atol=1e-15)
    # long double nests are converted (the compiled kernel takes float64 only)
    got = lay_eggs(U.astype(np.longdouble), best.astype(np.longdouble), np.random.default_rng(12))
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"best must have shape \(3,\), got \(2,\)"):
        lay_eggs(U, best[:2], rng)


def test_discovery_by_hand_keeps_components_whose_draw_is_not_above_pa():
    """Yang's empty_nests: a component moves where rand > pa; a draw equal to pa keeps it."""
    from fourbar.optim import kernels
    from fourbar.optim.cuckoo import discover

    U = np.array([[0.2, 0.4], [0.6, 0.8], [0.1, 0.3]])
    keep = np.array([[0.25, 0.9], [0.1, 0.25000001], [0.26, 0.25]])
    p1, p2 = np.array([1, 2, 0]), np.array([2, 0, 1])
    got = kernels.discover(U, keep, 0.25, 0.5, p1, p2)
    want = np.clip(U + 0.5 * (U[p1] - U[p2]) * (keep > 0.25), 0, 1)  # row 2, column 0: -0.1 -> 0
    np.testing.assert_array_equal(got, want)
    assert got[0, 0] == 0.2 and got[2, 1] == 0.3 and got[1, 1] != 0.8
    # the public step: its draws in Yang's order (keep, r, two permutations), long double nests converted
    draws = np.random.default_rng(3)
    keep, r = draws.random(U.shape), draws.random()
    p1, p2 = draws.permutation(3), draws.permutation(3)
    want = np.clip(U + r * (U[p1] - U[p2]) * (keep > 0.25), 0, 1)
    np.testing.assert_array_equal(discover(U.astype(np.longdouble), 0.25, np.random.default_rng(3)), want)


def test_firefly_step_defaults_and_its_draws_by_hand():
    """Yang's beta0 = 1, beta_min = 0.2, gamma = 1 and the random walk by default; one rand(d)
    per move in the order of the moves (movers by index): here 3 movers, 2 attractors."""
    from fourbar.optim.firefly import firefly_step

    U, A = np.array([[0.2], [0.5], [0.9]]), np.array([[0.7], [0.3]])
    M = np.array([[True, False], [False, False], [False, True]])  # 0 -> 0, 1 walks, 2 -> 1
    draws = np.random.default_rng(6).random((3, 1))
    alpha = 0.3
    beta = lambda r2: 0.8 * math.exp(-r2) + 0.2  # noqa: E731
    want = [
        0.2 + beta(0.25) * 0.5 + alpha * (draws[0, 0] - 0.5),
        0.5 + alpha * (draws[1, 0] - 0.5),
        0.9 + beta(0.36) * (0.3 - 0.9) + alpha * (draws[2, 0] - 0.5),
    ]
    got = firefly_step(U, A, M, np.random.default_rng(6), alpha)
    np.testing.assert_allclose(got[:, 0], np.clip(want, 0, 1), rtol=0, atol=1e-15)


def test_firefly_parameters_on_their_edges_and_beyond():
    FireflyAlgorithm(alpha=0.0, gamma=0.0, beta_min=0.0)  # each may be 0
    FireflyAlgorithm(beta0=0.5, beta_min=0.5)  # beta_min may equal beta0
    with pytest.raises(ValueError, match=r"^beta_min \(0.6\) must not exceed beta0 \(0.5\)$"):
        FireflyAlgorithm(beta0=0.5, beta_min=0.6)
    with pytest.raises(TypeError, match="^alpha must be a real number, got 'x'$"):
        FireflyAlgorithm(alpha="x")


def test_firefly_step_takes_the_given_order_and_converts_long_double_positions():
    from fourbar.optim.firefly import firefly_move, firefly_step

    U, A, M, alpha = np.array([[0.2]]), np.array([[0.7], [0.3]]), np.array([[True, True]]), 0.3
    d = np.random.default_rng(8).random((2, 1))[:, 0]
    beta = lambda r2: 0.8 * math.exp(-r2) + 0.2  # noqa: E731
    e = 0.2 + beta((0.3 - 0.2) ** 2) * (0.3 - 0.2) + alpha * (d[0] - 0.5)  # toward attractor 1 first
    e = e + beta((0.7 - e) ** 2) * (0.7 - e) + alpha * (d[1] - 0.5)  # then toward 0
    got = firefly_step(U, A, M, np.random.default_rng(8), alpha, order=[1, 0])
    assert got[0, 0] == pytest.approx(e, abs=1e-15)
    got = firefly_step(
        U.astype(np.longdouble), A.astype(np.longdouble), M, np.random.default_rng(8), alpha, order=[1, 0]
    )
    assert got[0, 0] == pytest.approx(e, abs=1e-15)
    noise = np.full((1, 2, 1), 0.5)
    want = firefly_move(U, A, M, noise, alpha)
    np.testing.assert_array_equal(firefly_move(U.astype(np.longdouble), A.astype(np.longdouble), M, noise, alpha), want)
