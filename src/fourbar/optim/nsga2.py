"""NSGA-II from pymoo as an :class:`~fourbar.optim.Algorithm` of the common driver.

pymoo's ``NSGA2`` with its defaults (population 100, 100 offspring per generation by
simulated binary crossover, eta 15, p 0.9, and polynomial mutation, eta 20;
duplicates eliminated), run through pymoo's ask-and-tell interface inside
:meth:`NSGA2.step`, so :func:`fourbar.optim.minimize` is its loop as for CS, FA and
H-CS-FA (budget, history, archive, callback, Ctrl-C). See ``docs/study.md``.

* pymoo works in the unit cube, like the other algorithms; each offspring
  population is evaluated by one :meth:`Context.evaluate` call and handed back to
  pymoo as fixed values (pymoo's ``StaticProblem``). An infeasible design (a row of
  inf) gets ``F = PENALTY`` in every objective: every feasible design (objectives
  below ``PENALTY``) dominates it, so pymoo's non-dominated sorting and its
  tournament rank it behind every feasible design, without infinities in the
  crowding distances. No constraint is declared to pymoo: its constraint handling
  (feasibility split before the survival, per-individual constraint-violation
  look-ups) cost about half of its bookkeeping per generation, and where every
  design is feasible (the built-in boxes) the run is the same, bit for bit. Where
  there are infeasible designs, pymoo orders them among themselves by crowding
  instead of by constraint violation (all have the same violation anyway).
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

from types import SimpleNamespace
from typing import Any

import numpy as np

from .compare import BALANCED_MEMBER, Rule
from .context import Context
from .checks import integer
from .problem import Algorithm

__all__ = ["NSGA2", "PENALTY"]

#: Objective value given to pymoo for an infeasible design (the case problems' normalised
#: objectives are ~ 1; a feasible design must stay below it to dominate an infeasible one).
PENALTY = 1e30


def _positions(pop: Any) -> np.ndarray:
    """``pop.get("X")`` without pymoo's per-individual attribute look-up (the same array)."""
    return np.array([ind.X for ind in pop])


def _pymoo_nsga2(pop_size: int, sampling: np.ndarray) -> Any:
    """pymoo's NSGA2 with its defaults, two pieces of bookkeeping made cheaper, same results.

    * duplicate elimination (pymoo's default, distance <= 1e-16 to the population or
      the other offspring) reads the positions directly (:func:`_positions`);
    * ``opt`` (pymoo's record of the best, not used by its mating or survival) is the
      first front, what pymoo's own ``_set_optimum`` gives without constraints, without
      its feasibility check of every individual.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2 as PymooNSGA2
    from pymoo.core.duplicate import DefaultDuplicateElimination

    class _NSGA2(PymooNSGA2):
        def _set_optimum(self, **kwargs: Any) -> None:
            self.opt = self.pop[self.pop.get("rank") == 0]

    return _NSGA2(pop_size=pop_size, sampling=sampling, eliminate_duplicates=DefaultDuplicateElimination(func=_positions))


def _pymoo_problem(d: int, n_obj: int) -> Any:
    """The unit cube as a pymoo problem; its values always come from the driver."""
    from pymoo.core.problem import Problem as PymooProblem

    return PymooProblem(n_var=d, n_obj=n_obj, xl=np.zeros(d), xu=np.ones(d), vtype=float)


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
        from pymoo.core.termination import NoTermination

        ss = ctx.seed_sequence
        sampling_rng = np.random.default_rng(ss.spawn(1)[0])
        pymoo_seed = int(ss.generate_state(1)[0] % (2 ** 31 - 1))
        U0 = ctx.initial_population(self.pop_size, rng=sampling_rng)
        state = SimpleNamespace(problem=_pymoo_problem(ctx.d, ctx.n_obj), U=U0, F=None, pymoo=None)
        state.pymoo = _pymoo_nsga2(self.pop_size, U0)
        state.pymoo.setup(state.problem, termination=NoTermination(), seed=pymoo_seed, verbose=False)
        self._evaluate_and_tell(ctx, state)
        return state

    def step(self, ctx: Context, state: Any, generation: int) -> None:
        self._evaluate_and_tell(ctx, state)

    def _evaluate_and_tell(self, ctx: Context, state: Any) -> None:
        from pymoo.problems.static import StaticProblem

        offspring = state.pymoo.ask()
        F = ctx.evaluate(np.asarray(offspring.get("X"), dtype=np.float64))
        bad = ~np.all(np.isfinite(F), axis=1)
        state.pymoo.evaluator.eval(StaticProblem(state.problem, F=np.where(bad[:, None], PENALTY, F)), offspring)
        state.pymoo.tell(infills=offspring)
        X, F = state.pymoo.pop.get("X", "F")  # one pass over pymoo's individuals
        state.U = np.asarray(X, dtype=np.float64)
        state.F = np.array(F, dtype=np.float64)
        state.F[np.all(state.F == PENALTY, axis=1)] = np.inf
