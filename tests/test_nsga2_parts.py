"""The parts of NSGA-II's array loop (fourbar.optim.nsga2) against pymoo's own operators and rules.

tests/test_nsga2.py compares whole runs with pymoo's ``minimize``; these tests reach the
cases those runs rarely or never draw: near-duplicates whose coordinate sums round apart,
duplicates between mating rounds, a collapsed population, a crossover draw equal to the
crossover probability, and the guards against pymoo operators the loop does not implement.
"""

from types import SimpleNamespace

import numpy as np
import pytest

from fourbar.optim.nsga2 import _ArrayNSGA2, _Duplicates


def _pymoo_duplicates(X, *others):
    """pymoo's DefaultDuplicateElimination.do on Populations: the rows of X it keeps."""
    from pymoo.core.duplicate import DefaultDuplicateElimination
    from pymoo.core.population import Population

    pops = [Population.new(X=np.asarray(o, dtype=np.float64)) for o in others]
    return DefaultDuplicateElimination().do(Population.new(X=np.asarray(X, dtype=np.float64)), *pops).get("X")


def _rows_with_sums_that_round_apart(lead):
    """Two rows 2**-54 apart (pymoo's duplicates: distance <= 1e-16) whose sums differ by 2**-28.

    The coordinates ``lead`` (summing to 0 exactly), 2**24, and v = 0.25 + 2**-29: 2**24 + v
    is halfway between two neighbouring doubles (spacing 2**-28 there) and rounds to the
    even one, below; the next double after v, v + 2**-54, rounds above. So the sums of the
    two rows differ by one spacing, 2**-28 ~ 3.7e-9, far above the rows' distance.
    """
    a = np.array([*lead, 2.0**24, 0.25 + 2.0**-29])
    b = a.copy()
    b[-1] = np.nextafter(a[-1], 1.0)
    return a, b


# 18 zeros ahead: many coordinates; +-2**80 ahead: coordinates far larger than the sums
@pytest.mark.parametrize("lead", [[0.0] * 18, [2.0**80, -(2.0**80)]])
def test_duplicates_found_when_the_sums_of_equal_rows_round_apart(lead):
    a, b = _rows_with_sums_that_round_apart(lead)
    X = np.array([a, b])
    s = X.sum(axis=1)
    assert s[1] - s[0] == 2.0**-28  # the construction: the sums round apart
    assert np.linalg.norm(a - b) == 2.0**-54 <= 1e-16  # and pymoo calls the rows duplicates
    assert len(_pymoo_duplicates(X)) == 1
    np.testing.assert_array_equal(_Duplicates().do(X), X[:1])
    # against another population (the parents): b is a copy of a parent
    other = np.array([np.full(len(a), 0.5), a])
    assert len(_pymoo_duplicates(X[1:], other)) == 0
    assert len(_Duplicates().do(X[1:], other)) == 0


def test_duplicates_of_neighbouring_and_distant_rows_are_pymoos():
    rng = np.random.default_rng(3)
    base = rng.random((5, 3))
    # copies of the row just before, of a row further up, and of a row of `other`
    X = np.array([base[0], base[0], base[1], base[2], base[1], base[3]])
    other = np.array([base[3], base[4]])
    for args in ((X,), (X, other)):
        expected = _pymoo_duplicates(*args)
        np.testing.assert_array_equal(_Duplicates().do(*args), expected)
    np.testing.assert_array_equal(_Duplicates().do(X), base[[0, 1, 2, 3]])
    np.testing.assert_array_equal(_Duplicates().do(X, other), base[[0, 1, 2]])


def test_rows_with_equal_sums_that_are_not_duplicates_stay_as_in_pymoo():
    # (0.3, 0.7) and (0.7, 0.3) have the same sum, so they are measured, and are far apart:
    # only the true copy goes; and a pair exactly pymoo's epsilon (1e-16) apart is a duplicate
    X = np.array([[0.3, 0.7], [0.7, 0.3], [0.3, 0.7], [0.5, 0.5]])
    np.testing.assert_array_equal(_pymoo_duplicates(X), X[[0, 1, 3]])
    np.testing.assert_array_equal(_Duplicates().do(X), X[[0, 1, 3]])
    other = np.array([[0.5, 0.5]])
    np.testing.assert_array_equal(_Duplicates().do(X, other), X[[0, 1]])
    edge = np.array([[0.0], [1e-16], [3e-16]])
    assert np.sqrt((edge[1, 0] - edge[0, 0]) ** 2) == 1e-16  # the distance pymoo computes
    np.testing.assert_array_equal(_pymoo_duplicates(edge), edge[[0, 2]])
    np.testing.assert_array_equal(_Duplicates().do(edge), edge[[0, 2]])


def _ga(pop_size=6, d=3, n_obj=2, seed=1):
    """An _ArrayNSGA2 after its initial population (random positions, random objectives)."""
    rng = np.random.default_rng(seed)
    ga = _ArrayNSGA2(pop_size, d, n_obj, rng.random((pop_size, d)), seed)
    ga.tell(ga.ask(), rng.random((pop_size, n_obj)))
    return ga


def test_offspring_that_repeat_an_earlier_mating_round_are_dropped():
    """pymoo's Mating.do removes from each round the duplicates of the population and of
    the offspring of the earlier rounds (``eliminate_duplicates.do(_off, pop, off)``)."""
    ga = _ga()
    c = [np.full(3, v) for v in (0.11, 0.22, 0.33, 0.44, 0.55, 0.66, 0.77)]
    rounds = iter(
        [
            np.array([c[0], c[1], c[1]]),  # 2 new offspring
            np.array([c[1], ga.X[0], c[2], c[0], c[3]]),  # 2 more: c[1], c[0] seen, X[0] a parent
            np.array([c[4], c[5], c[6]]),
        ]
    )  # the last 2 of 6
    asked = []
    ga._mate = lambda n: asked.append(n) or next(rounds)
    off = ga.ask()
    assert asked == [6, 4, 2]
    np.testing.assert_array_equal(off, np.array([c[0], c[1], c[2], c[3], c[4], c[5]]))


def test_a_population_that_only_mates_copies_of_itself_stops_the_run_with_a_message():
    ga = _ga()
    ga._mate = lambda n: ga.X[:n].copy()
    with pytest.raises(
        RuntimeError,
        match=r"^NSGA-II: pymoo's mating produced no new offspring "
        r"\(the population has collapsed\)$",
    ):
        ga.ask()


class _FirstDraws:
    """A generator whose first ``random`` call returns ``value`` everywhere; every other
    draw is the wrapped generator's."""

    def __init__(self, rng, value):
        self.rng, self.value, self.first = rng, value, True

    def random(self, *args, **kwargs):
        if self.first:
            self.first = False
            return np.full(np.shape(self.rng.random(*args, **kwargs)), self.value)
        return self.rng.random(*args, **kwargs)

    def __getattr__(self, name):
        return getattr(self.rng, name)


class _AllDraws(_FirstDraws):
    """Every ``random`` call returns ``value``."""

    def random(self, *args, **kwargs):
        return np.full(np.shape(self.rng.random(*args, **kwargs)), self.value)


@pytest.mark.parametrize("draw, crossed", [(0.9, False), (np.nextafter(0.9, 0.0), True)])
def test_a_mating_crosses_over_when_its_draw_is_below_the_crossover_probability(draw, crossed):
    """pymoo's Crossover.do: ``cross = random_state.random(n_matings) < prob`` (SBX: prob 0.9).

    The first draw of a mating round is that decision. Without mutation, an offspring that
    was not crossed is a copy of a parent; SBX changes crossed ones (with real draws)."""
    ga = _ga(pop_size=10, d=4)
    assert float(ga.crossover.prob.get()) == 0.9
    ga.random_state = _FirstDraws(ga.random_state, draw)
    ga.mutation = SimpleNamespace(prob=1.0, _do=lambda problem, X, random_state: X.copy())
    off = ga._mate(10)
    copies = [any(np.array_equal(o, x) for x in ga.X) for o in off]
    assert (not all(copies)) if crossed else all(copies)


def test_a_mating_mutates_when_its_draw_is_at_most_the_mutation_probability():
    """pymoo's Mutation.do: ``mut = random_state.random(size=n) <= prob`` (PM: prob 0.9).

    Every draw 0.9: no crossover (0.9 < 0.9 is false), and every offspring mutated; the
    mutation here negates, so each offspring is a parent negated."""
    ga = _ga(pop_size=10, d=4)
    assert float(ga.mutation.prob.get()) == 0.9
    ga.random_state = _AllDraws(ga.random_state, 0.9)
    ga.mutation = SimpleNamespace(prob=ga.mutation.prob, _do=lambda problem, X, random_state: -X)
    off = ga._mate(10)
    assert all(any(np.array_equal(-o, x) for x in ga.X) for o in off)


def test_infeasible_designs_reach_pymoo_without_infinities():
    """The penalty keeps inf out of pymoo's crowding distances (inf - inf would warn)."""
    import warnings

    from fourbar.optim import NSGA2, Problem, Termination, minimize

    infeasible = []

    def evaluate(X):  # a quarter of the box infeasible
        F = X[:, :2].copy()
        bad = (X[:, 0] < 0.5) & (X[:, 1] < 0.5)
        F[bad] = np.inf
        infeasible.append(bad.sum())
        return F

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        res = minimize(
            Problem(np.zeros(3), np.ones(3), evaluate, 2), NSGA2(pop_size=24), Termination(iterations=5), seed=2
        )
    assert sum(infeasible) > 0 and res.feasible


def test_operators_the_loop_does_not_implement_are_refused(monkeypatch):
    from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
    from pymoo.algorithms.moo.nsga2 import binary_tournament
    from pymoo.operators.crossover.sbx import SBX

    ga = _ga()
    P = np.zeros((4, 3), dtype=int)  # tournaments of 3: pymoo's binary tournament refuses them
    with pytest.raises(ValueError) as theirs:
        binary_tournament(None, P, None)
    with pytest.raises(ValueError, match=f"^{theirs.value}$"):
        ga._tournament(P)
    ga.crossover = SBX(n_offsprings=1)
    with pytest.raises(NotImplementedError, match="^crossover with n_offsprings != n_parents$"):
        ga._mate(6)
    init = PymooNSGA2.__init__

    def other_tournament(self, *args, **kwargs):
        init(self, *args, **kwargs)
        self.tournament_type = "comp_by_rank_and_crowding"

    monkeypatch.setattr(PymooNSGA2, "__init__", other_tournament)
    with pytest.raises(NotImplementedError, match="^pymoo NSGA2 tournament 'comp_by_rank_and_crowding'$"):
        _ArrayNSGA2(6, 3, 2, np.random.default_rng(0).random((6, 3)), 0)
