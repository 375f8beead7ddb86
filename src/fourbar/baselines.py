"""NSGA-II from pymoo as a baseline, driven like :func:`fourbar.optim.minimize`.

``minimize_nsga2(problem, termination, seed=..., callback=..., x0=...)`` takes the
same :class:`fourbar.optim.Problem`, :class:`~fourbar.optim.Termination` and
``callback(state)`` as the project's optimisers and returns the same
:class:`~fourbar.optim.Result`, so ``fourbar optimize --algorithm nsga2`` and
``fourbar study`` treat it like CS, FA and H-CS-FA (see ``docs/study.md``).

* pymoo's ``NSGA2`` with its defaults (population 100, 100 offspring per
  generation by simulated binary crossover, eta 15, p 0.9, and polynomial
  mutation, eta 20; duplicates eliminated), run by pymoo's ask-and-tell interface.
* The evaluator is :class:`PymooProblem`, a vectorised pymoo ``Problem`` whose
  ``_evaluate(X, out)`` makes one call of the project's evaluator (so one call of
  :func:`fourbar.objectives`) per generation. An infeasible design (a row of inf)
  gets ``F = PENALTY`` in every objective and the constraint ``G = 1 > 0``, so
  pymoo ranks it behind every feasible design (its NSGA-II compares constraint
  violation first) without infinities in its crowding distances.
* The initial population is ``x0`` (e.g. the original design) followed by uniform
  random designs, as for the other algorithms.
* Budget: ``Termination(evaluations=B)`` runs ``(B - 100) // 100`` generations, so
  the budget is never exceeded (25 025 -> 249 generations, 25 000 evaluations).
* The reported best (``Result.x``/``f``, and the history) is the **balanced
  member** of everything evaluated: the smallest largest objective, ties by the
  smallest sum (a non-dominated design, the archive's balanced member). For one
  objective (the balanced mode) that is simply the best value, and NSGA-II's
  non-dominated sorting reduces to sorting: an elitist real-coded GA.
"""
from __future__ import annotations

import numpy as np
from pymoo.core.problem import Problem as _PymooBase

from .optim import History, OptimizationInterrupted, Problem, Result, State, Termination
from .optim.compare import sanitize

__all__ = ["PymooProblem", "minimize_nsga2", "PENALTY", "POP_SIZE"]

#: Objective value given to pymoo for an infeasible design (normalised objectives ~ 1).
PENALTY = 1e6
#: NSGA-II population (and offspring per generation).
POP_SIZE = 100


class PymooProblem(_PymooBase):
    """A :class:`fourbar.optim.Problem` as a vectorised pymoo ``Problem``.

    ``out["F"]`` is the problem's objectives (feasible rows unchanged, infeasible
    rows :data:`PENALTY`), ``out["G"]`` is ``-1`` for a feasible row and ``1`` for
    an infeasible one. ``calls`` counts calls of the wrapped evaluator.
    """

    def __init__(self, problem: Problem):
        super().__init__(n_var=problem.d, n_obj=problem.n_obj, n_ieq_constr=1,
                         xl=problem.lower.copy(), xu=problem.upper.copy(), vtype=float)
        self.fourbar_problem = problem
        self.calls = 0
        self.last_F = None  # sanitised (inf for infeasible) values of the last call

    def _evaluate(self, X, out, *args, **kwargs):
        F = sanitize(self.fourbar_problem.evaluate(np.asarray(X, dtype=np.float64)))
        self.calls += 1
        self.last_F = F
        bad = ~np.all(np.isfinite(F), axis=1)
        out["F"] = np.where(bad[:, None], PENALTY, F)
        out["G"] = np.where(bad, 1.0, -1.0)[:, None]


def _lex_better(fa, fb):
    """(max, sum) of fa smaller than fb's, lexicographically; inf never wins."""
    if not np.all(np.isfinite(fa)):
        return False
    if not np.all(np.isfinite(fb)):
        return True
    ma, mb = fa.max(), fb.max()
    return bool(ma < mb or (ma == mb and fa.sum() < fb.sum()))


def minimize_nsga2(problem: Problem, termination: Termination, seed=None, callback=None, x0=None,
                   on_interrupt="return", pop_size: int = POP_SIZE) -> Result:
    """Run pymoo's NSGA-II on ``problem``; arguments and result as :func:`fourbar.optim.minimize`.

    ``Result.x``/``f`` and ``history`` follow the balanced member of all evaluated
    designs (module docstring); ``Result.X``/``F`` is NSGA-II's final population.
    """
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.termination import NoTermination

    if isinstance(termination, (int, np.integer)):
        termination = Termination(iterations=int(termination))
    if on_interrupt not in ("return", "raise"):
        raise ValueError("on_interrupt must be 'return' or 'raise'")
    max_gen = termination.max_generations(pop_size, pop_size)
    budget = termination.evaluations
    ss = np.random.SeedSequence(seed)
    rng = np.random.default_rng(ss.spawn(1)[0])
    pymoo_seed = int(ss.generate_state(1)[0] % (2 ** 31 - 1))

    X0 = problem.lower + rng.random((pop_size, problem.d)) * problem.width
    if x0 is not None:
        x0 = problem.check_designs(x0)
        k = min(pop_size, len(x0))
        X0[:k] = x0[:k]

    pp = PymooProblem(problem)
    alg = NSGA2(pop_size=pop_size, sampling=X0)
    alg.setup(pp, termination=NoTermination(), seed=pymoo_seed, verbose=False)

    best_x = np.full(problem.d, np.nan)
    best_f = np.full(problem.n_obj, np.inf)
    hist_f, hist_x, hist_e = [], [], []
    evaluations = 0
    iteration = 0
    stopped = interrupted = False
    gen = (np.empty((0, problem.d)), np.empty((0, problem.n_obj)))

    def population():
        pop = alg.pop if alg.pop is not None else []
        if len(pop) == 0:
            return np.empty((0, problem.d)), np.empty((0, problem.n_obj))
        PX = np.asarray(pop.get("X"), dtype=np.float64)
        PF = np.asarray(pop.get("F"), dtype=np.float64).copy()
        PF[np.asarray(pop.get("CV"), dtype=np.float64).reshape(-1) > 0] = np.inf
        return PX, PF

    def record_and_call():
        hist_f.append(best_f.copy())
        hist_x.append(best_x.copy())
        hist_e.append(evaluations)
        if callback is None:
            return False
        PX, PF = population()
        s = State(algorithm="nsga2", iteration=iteration, max_iterations=max_gen, evaluations=evaluations,
                  X=gen[0].copy(), F=gen[1].copy(), best_x=best_x.copy(), best_f=best_f.copy(),
                  pop_X=PX, pop_F=PF)
        return bool(callback(s))

    try:
        while True:
            if iteration > max_gen:
                break
            pop = alg.ask()
            n = len(pop)
            if budget is not None and evaluations + n > budget:
                break
            alg.evaluator.eval(pp, pop)
            evaluations += n
            X = np.asarray(pop.get("X"), dtype=np.float64)
            F = pp.last_F
            for i in range(n):
                if _lex_better(F[i], best_f):
                    best_f, best_x = F[i].copy(), X[i].copy()
            alg.tell(infills=pop)
            gen = (X, F)
            stopped = record_and_call()
            if stopped:
                break
            iteration += 1
    except KeyboardInterrupt:
        interrupted = True

    n_hist = len(hist_f)
    PX, PF = population()
    result = Result(
        x=best_x.copy(), f=best_f.copy(), evaluations=evaluations, iterations=max(n_hist - 1, 0),
        history=History(f=np.array(hist_f, dtype=np.float64).reshape(n_hist, problem.n_obj),
                        x=np.array(hist_x, dtype=np.float64).reshape(n_hist, problem.d),
                        evaluations=np.array(hist_e, dtype=np.int64)),
        stopped_early=interrupted or (stopped and n_hist - 1 < max_gen),
        interrupted=interrupted, feasible=bool(np.all(np.isfinite(best_f))), algorithm="nsga2",
        seed=seed, rule="balanced member (NSGA-II)", X=PX, F=PF,
    )
    if interrupted and on_interrupt == "raise":
        raise OptimizationInterrupted(result)
    return result
