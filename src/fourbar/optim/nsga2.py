"""NSGA-II from pymoo as an :class:`~fourbar.optim.Algorithm` of the common driver.

pymoo's ``NSGA2`` with its defaults (population 100, 100 offspring per generation by
binary tournament, simulated binary crossover, eta 15, p 0.9, and polynomial
mutation, eta 20; duplicates eliminated; rank-and-crowding survival), run inside
:meth:`NSGA2.step`, so :func:`fourbar.optim.minimize` is its loop as for CS, FA and
H-CS-FA (budget, history, archive, callback, Ctrl-C). See ``docs/study.md``.

* pymoo's loop on arrays (:class:`_ArrayNSGA2`): the population is a few NumPy
  arrays instead of pymoo's ``Population`` of ``Individual`` objects, whose
  attribute look-ups were ~2 s of a 25 000-evaluation run (5-8x the evaluations'
  time). Every random draw and every piece of arithmetic is pymoo's own, in its
  order, from the operator objects of a pymoo ``NSGA2``: its tournament's
  permutations and tie draws, its ``SBX._do`` and ``PM._do``, its crossover and
  mutation probabilities, its duplicate elimination, its non-dominated sorting,
  crowding distance and randomised sort. So the population of every generation is
  pymoo's own ``minimize``'s, bit for bit (``tests/test_nsga2.py`` checks it).
* pymoo works in the unit cube, like the other algorithms; each offspring
  population is evaluated by one :meth:`Context.evaluate` call. An infeasible
  design (a row of inf) gets ``F = PENALTY`` in every objective: every feasible
  design (objectives below ``PENALTY``) dominates it, so the non-dominated sorting
  and the tournament rank it behind every feasible design, without infinities in
  the crowding distances. No constraint is declared to pymoo (its constraint
  handling, feasibility split before the survival, is not used): where every design
  is feasible (the built-in boxes) the run is the same as with it, and infeasible
  designs are ordered among themselves by crowding instead of by constraint
  violation (all have the same violation anyway).
* The initial population is ``x0`` (e.g. the original design) followed by uniform
  random designs drawn from a child of the run's seed; pymoo's own generator is
  seeded from the same seed.
* Budget: one generation costs ``pop_size`` evaluations, so
  ``Termination(evaluations=B)`` runs ``(B - 100) // 100`` generations and never
  exceeds the budget (25 025 -> 249 generations, 25 000 evaluations).
* The reported best is the **balanced member** of everything evaluated (the rule
  :data:`~fourbar.optim.compare.BALANCED_MEMBER`: smallest largest objective, ties by
  the smallest sum), a non-dominated design. For one objective (the balanced mode)
  that is simply the best value, and NSGA-II's non-dominated sorting reduces to
  sorting: an elitist real-coded GA.
"""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import Any

import numpy as np

from .checks import integer
from .compare import BALANCED_MEMBER, Rule
from .context import Context
from .problem import Algorithm

__all__ = ["NSGA2", "PENALTY"]

#: Objective value given to pymoo for an infeasible design (the case problems' normalised
#: objectives are ~ 1; a feasible design must stay below it to dominate an infeasible one).
PENALTY = 1e30


class _Duplicates:
    """pymoo's ``DefaultDuplicateElimination`` (Euclidean distance <= 1e-16) on arrays, cheaper.

    pymoo computes every distance between the offspring and the population (and
    among the offspring). Two rows within ``epsilon`` have coordinate sums within
    ``sqrt(d) epsilon`` plus the sums' round-off (below ``2 d eps sum|x|``), so only
    the pairs whose sums are that close (in practice the copies of a parent that
    neither crossover nor mutation changed) are measured, by pymoo's own
    ``calc_dist``: the same rows are removed.
    """

    def __init__(self) -> None:
        from pymoo.core.duplicate import DefaultDuplicateElimination

        self.pymoo = DefaultDuplicateElimination(func=lambda X: X)

    def do(self, X: np.ndarray, *others: np.ndarray) -> np.ndarray:
        """``X`` (n, d) without its rows equal to an earlier row or to a row of ``others``."""
        X = X[~self._duplicated(X, None)]
        for other in others:
            if len(X) and len(other):
                X = X[~self._duplicated(X, other)]
        return X

    def _duplicated(self, X: np.ndarray, other: np.ndarray | None) -> np.ndarray:
        ref = X if other is None else other
        d = X.shape[1]
        sx, sr = X.sum(axis=1), ref.sum(axis=1)
        size = max(np.abs(X).sum(axis=1).max(), np.abs(ref).sum(axis=1).max())
        margin = 4.0 * (math.sqrt(d) * self.pymoo.epsilon + 2 * d * np.finfo(np.float64).eps * size)
        near = np.abs(sx[:, None] - sr[None, :]) <= margin  # NaN: never near, never equal (as in pymoo)
        if other is None:  # pymoo: an earlier row of X only
            near &= np.tri(len(X), k=-1, dtype=np.bool_)
        dup = np.zeros(len(X), dtype=np.bool_)
        rows = np.flatnonzero(near.any(axis=1))
        if len(rows):  # pymoo's distances (its calc_dist, pair by pair) of the near pairs, in one call
            cols = np.flatnonzero(near[rows].any(axis=0))
            D = self.pymoo.calc_dist(X[rows], ref[cols])
            D[np.isnan(D)] = np.inf
            dup[rows] = np.any((D <= self.pymoo.epsilon) & near[np.ix_(rows, cols)], axis=1)
        return dup


class _ArrayNSGA2:
    """pymoo's ``NSGA2`` (genetic algorithm with ``advance_after_initial_infill``) on arrays.

    ``X`` (n, d) positions in the unit cube, ``F`` (n, m) the objective values pymoo
    sees, ``rank`` and ``crowding`` (n,) as pymoo's survival sets them; the rows in
    the order of pymoo's population. :meth:`ask` is pymoo's ``Mating.do`` (tournament,
    crossover, mutation, duplicate elimination, up to 100 rounds), :meth:`tell` its
    survival; the operators are those of ``pymoo.algorithms.moo.nsga2.NSGA2(pop_size)``.
    """

    def __init__(self, pop_size: int, d: int, n_obj: int, sampling: np.ndarray, seed: int):
        from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
        from pymoo.core.problem import Problem as PymooProblem

        alg = PymooNSGA2(pop_size=pop_size)
        if alg.tournament_type != "comp_by_dom_and_crowding":  # what _tournament implements
            raise NotImplementedError(f"pymoo NSGA2 tournament {alg.tournament_type!r}")
        mating = alg.mating
        self.pop_size, self.n_offsprings = pop_size, alg.n_offsprings
        self.selection, self.crossover, self.mutation = mating.selection, mating.crossover, mating.mutation
        self.n_max_iterations = mating.n_max_iterations
        self.survival = alg.survival
        self.duplicates = _Duplicates()
        self.problem = PymooProblem(n_var=d, n_obj=n_obj, xl=np.zeros(d), xu=np.ones(d), vtype=float)
        self.random_state = np.random.default_rng(seed)  # as pymoo's Algorithm.setup
        # pymoo's Initialization: the sampling, its duplicates removed
        self.X = self.duplicates.do(np.atleast_2d(np.asarray(sampling, dtype=np.float64)))
        # None until the initial population is told (then (n, m), (n,), (n,))
        self.F: Any = None
        self.rank: Any = None
        self.crowding: Any = None

    # -- ask: pymoo's Mating.do (InfillCriterion.do) -------------------------------------
    def ask(self) -> np.ndarray:
        """The offspring (n_offsprings, d) of the current population (pymoo's ``ask``)."""
        if self.F is None:
            return self.X  # the initial infill
        d = self.X.shape[1]
        off = np.empty((0, d))
        for _ in range(self.n_max_iterations):
            if len(off) >= self.n_offsprings:
                break
            new = self._mate(self.n_offsprings - len(off))
            new = self.duplicates.do(new, self.X, off)
            off = np.concatenate([off, new[: self.n_offsprings - len(off)]])
        if len(off) == 0:
            raise RuntimeError("NSGA-II: pymoo's mating produced no new offspring (the population has collapsed)")
        return off

    def _mate(self, n_offsprings: int) -> np.ndarray:
        from pymoo.core.variable import get
        from pymoo.util.misc import random_permutations

        rs = self.random_state
        cx = self.crossover
        n_matings = math.ceil(n_offsprings / cx.n_offsprings)
        # TournamentSelection._do
        pressure = self.selection.pressure
        n_random = n_matings * cx.n_parents * pressure
        n_perms = math.ceil(n_random / len(self.X))
        P = random_permutations(n_perms, len(self.X), random_state=rs)[:n_random]
        P = np.reshape(P, (n_matings * cx.n_parents, pressure))
        S = np.reshape(self._tournament(P), (n_matings, cx.n_parents))
        # Crossover.do
        X = np.swapaxes(self.X[S], 0, 1)  # (n_parents, n_matings, d)
        Xp = np.empty((cx.n_offsprings, n_matings, X.shape[-1]), dtype=X.dtype)
        cross = rs.random(n_matings) < get(cx.prob, size=n_matings)
        if np.any(cross):
            Q = cx._do(self.problem, X, random_state=rs)
            Xp[:, cross] = Q[:, cross]
        if cx.n_offsprings != cx.n_parents:  # pymoo's SBX: 2 and 2
            raise NotImplementedError("crossover with n_offsprings != n_parents")
        Xp[:, ~cross] = X[:, ~cross]
        Xp = Xp.reshape(-1, X.shape[-1])
        # Mutation.do
        mu = self.mutation
        Xm = mu._do(self.problem, Xp, random_state=rs)
        mut = rs.random(size=len(Xp)) <= get(mu.prob, size=len(Xp))
        Xp[mut] = Xm[mut]
        return Xp

    def _tournament(self, P: np.ndarray) -> np.ndarray:
        """pymoo's ``binary_tournament`` (by domination, then crowding) for the pairs ``P``.

        Without constraints every CV is 0, so pymoo compares by domination; where
        neither dominates, the larger crowding distance wins, a tie is drawn by
        ``random_state.choice([a, b])``, in the order of the tournaments.
        """
        if P.shape[1] != 2:
            raise ValueError("Only implemented for binary tournament!")
        a, b = P[:, 0], P[:, 1]
        Fa, Fb = self.F[a], self.F[b]
        better, worse = np.any(Fa < Fb, axis=1), np.any(Fb < Fa, axis=1)
        S = np.where(better & ~worse, a, np.where(worse & ~better, b, -1))
        ca, cb = self.crowding[a], self.crowding[b]
        open_ = S < 0
        S = np.where(open_ & (ca > cb), a, np.where(open_ & (ca < cb), b, S))
        for i in np.flatnonzero(S < 0):  # equal crowding (NaN compares neither way, as in pymoo)
            S[i] = self.random_state.choice([a[i], b[i]])
        return S

    # -- tell: pymoo's GeneticAlgorithm._advance / _initialize_advance ---------------------
    def tell(self, X: np.ndarray, F: np.ndarray) -> None:
        """Merge the evaluated offspring ``X`` (n, d), ``F`` (n, m) and keep the survivors."""
        if self.F is None:  # the initial population: all survive, sorted into fronts
            self.X, self.F = X, F
            self._survive(len(X))
            return
        self.X = np.concatenate([self.X, X])
        self.F = np.concatenate([self.F, F])
        self.rank = np.concatenate([self.rank, np.zeros(len(X), dtype=self.rank.dtype)])
        self.crowding = np.concatenate([self.crowding, np.zeros(len(X))])
        self._survive(self.pop_size)

    def _survive(self, n_survive: int) -> None:
        """pymoo's ``RankAndCrowding._do`` (no constraints): fronts, crowding, the last front cut."""
        from pymoo.util.randomized_argsort import randomized_argsort

        sv = self.survival
        n_survive = min(n_survive, len(self.X))
        F = self.F.astype(float, copy=False)
        rank = np.zeros(len(F), dtype=np.int64) if self.rank is None else self.rank
        crowding = np.zeros(len(F)) if self.crowding is None else self.crowding
        survivors: list[np.ndarray] = []
        count = 0
        for k, front in enumerate(sv.nds.do(F, n_stop_if_ranked=n_survive)):
            I = np.arange(len(front))  # noqa: E741
            if count + len(I) > n_survive:
                n_remove = count + len(front) - n_survive
                cd = sv.crowding_func.do(F[front, :], n_remove=n_remove)
                I = randomized_argsort(
                    cd,
                    order="descending",
                    method="numpy",  # noqa: E741
                    random_state=self.random_state,
                )[:-n_remove]
            else:
                cd = sv.crowding_func.do(F[front, :], n_remove=0)
            rank[front] = k
            crowding[front] = cd
            survivors.append(front[I])
            count += len(I)
        keep = np.concatenate(survivors)
        self.X, self.F, self.rank, self.crowding = self.X[keep], self.F[keep], rank[keep], crowding[keep]


class NSGA2(Algorithm):
    """pymoo's NSGA-II (Deb et al. 2002) with pymoo's default operators.

    Parameters
    ----------
    pop_size : int
        Population and offspring per generation (pymoo's default: 100).

    Notes
    -----
    Evaluations: ``pop_size`` for the initial population, then ``pop_size`` per generation.
    """

    name = "nsga2"
    label = "NSGA-II"

    def __init__(self, pop_size: int = 100):
        self.pop_size = integer("pop_size", pop_size, 2)

    def initial_evaluations(self) -> int:
        return self.pop_size

    def evaluations_per_generation(self) -> int:
        return self.pop_size

    def default_rule(self, n_obj: int) -> Rule:
        return BALANCED_MEMBER

    def setup(self, ctx: Context) -> SimpleNamespace:
        ss = ctx.seed_sequence
        sampling_rng = np.random.default_rng(ss.spawn(1)[0])
        pymoo_seed = int(ss.generate_state(1)[0] % (2**31 - 1))
        U0 = ctx.initial_population(self.pop_size, rng=sampling_rng)
        state = SimpleNamespace(U=U0, F=None, nsga2=_ArrayNSGA2(self.pop_size, ctx.d, ctx.n_obj, U0, pymoo_seed))
        self._evaluate_and_tell(ctx, state)
        return state

    def step(self, ctx: Context, state: Any, generation: int) -> None:
        self._evaluate_and_tell(ctx, state)

    def _evaluate_and_tell(self, ctx: Context, state: Any) -> None:
        ga = state.nsga2
        offspring = ga.ask()
        F = ctx.evaluate(offspring)
        bad = ~np.all(np.isfinite(F), axis=1)
        ga.tell(offspring, np.where(bad[:, None], PENALTY, F))
        state.U = ga.X.copy()
        state.F = np.array(ga.F, dtype=np.float64)
        state.F[np.all(state.F == PENALTY, axis=1)] = np.inf
