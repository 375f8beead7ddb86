"""``minimize(problem, algorithm, termination, seed=...)``: the one driver of every algorithm.

The driver owns everything the algorithms share: the random generator, the map from
the unit cube to the bounds, the evaluation counter, sanitising of objective values,
the best-so-far (updated by the comparison rule after every evaluator call, as in
the paper's Algorithm 2; see :class:`fourbar.optim.Context`), the archive, the
history, the callback, the termination and Ctrl-C.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .. import interrupts
from .compare import Rule, get_rule
from .context import Context
from .problem import Algorithm, History, OptimizationInterrupted, Problem, Result, State, Termination
from .registry import get_algorithm

__all__ = ["minimize"]


class _Run:
    """The loop's bookkeeping: history rows, the archive and the callback's states."""

    def __init__(
        self, ctx: Context, algorithm: Algorithm, max_gen: int, callback: Callable[[State], Any] | None, archive: Any
    ):
        self.ctx, self.algorithm, self.max_gen = ctx, algorithm, max_gen
        self.callback, self.archive = callback, archive
        self.best_f: list[np.ndarray] = []
        self.best_u: list[np.ndarray | None] = []  # unit cube, None while nothing is feasible
        self.best_outputs: list[dict[str, np.ndarray] | None] = []
        self.evaluations: list[int] = []
        self.archive_seconds = 0.0

    def feed_archive(self) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        """The generation's designs into the archive; returns them for the callback."""
        X, F, outputs = self.ctx.take_generation()
        if self.archive is not None and len(X):
            t0 = time.perf_counter()
            self.archive.add(X, outputs.get("objectives", F))
            self.archive_seconds += time.perf_counter() - t0
        return X, F, outputs

    def record(self, iteration: int, population: Any) -> bool:
        """History row, archive and callback after a generation; True asks to stop."""
        ctx = self.ctx
        self.best_f.append(ctx.best_f.copy())
        # mapped to the bounds once, in history(): the same bits, one NumPy call instead of one a generation
        self.best_u.append(ctx.best_u.copy() if ctx.has_best else None)
        self.best_outputs.append(ctx.best_outputs)
        self.evaluations.append(ctx.evaluations)
        if self.callback is None and self.archive is None:
            ctx.take_generation(stack=False)  # nothing reads the designs: do not stack them
            return False
        X, F, outputs = self.feed_archive()
        if self.callback is None:
            return False
        state = State(
            algorithm=self.algorithm.name,
            iteration=iteration,
            max_iterations=self.max_gen,
            evaluations=ctx.evaluations,
            X=X,
            F=F,
            best_x=ctx.best_x(),
            best_f=ctx.best_f.copy(),
            pop_X=ctx.problem.to_bounds(population.U),
            pop_F=population.F.copy(),
            outputs=outputs,
        )
        return bool(self.callback(state))

    def history(self, problem: Problem) -> History:
        n = len(self.best_f)
        best_u = np.array(
            [np.full(problem.d, np.nan) if u is None else u for u in self.best_u], dtype=np.float64
        ).reshape(n, problem.d)
        return History(
            f=np.array(self.best_f, dtype=np.float64).reshape(n, problem.n_obj),
            x=problem.to_bounds(best_u),  # NaN rows stay NaN
            evaluations=np.array(self.evaluations, dtype=np.int64),
            outputs=self._output_history(),
        )

    def _output_history(self) -> dict[str, np.ndarray]:
        """Extra outputs of the best-so-far per history row (``inf`` while nothing is feasible)."""
        known = next((o for o in self.best_outputs if o is not None), None)
        if known is None:
            return {}
        return {
            key: np.array(
                [np.full(np.shape(v), np.inf) if o is None else o[key] for o in self.best_outputs], dtype=np.float64
            )
            for key, v in known.items()
        }


def _seed_sequence(seed: Any) -> np.random.SeedSequence:
    return seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)


def minimize(
    problem: Problem,
    algorithm: str | Algorithm,
    termination: Termination | int,
    seed: Any = None,
    callback: Callable[[State], Any] | None = None,
    rule: str | Rule | None = None,
    x0: ArrayLike | None = None,
    on_interrupt: str = "return",
    archive: Any = None,
) -> Result:
    """Minimise ``problem`` with a registered or given algorithm.

    Parameters
    ----------
    problem : Problem
        Bounds and vectorised evaluator; ``problem.n_obj >= 1``.
    algorithm : Algorithm or str
        ``CuckooSearch(...)``, ``FireflyAlgorithm(...)``, ``HybridCSFA(...)``,
        ``NSGA2(...)`` or a registry name (``"cs"``, ``"fa"``, ``"hcsfa"``,
        ``"nsga2"``, or one added by :func:`fourbar.optim.register`) for the defaults.
    termination : Termination or int
        An int means ``Termination(iterations=int)``.
    seed : int, numpy.random.SeedSequence or None
        The only source of randomness (``numpy.random.default_rng``), so the same
        seed gives a bit-identical result.
    callback : callable, optional
        ``callback(state: State)`` after the initial population (``state.iteration
        == 0``) and after every generation. Returning ``True`` stops the run
        (``stopped_early=True``).
    rule : None, str or Rule
        Comparison rule; default the algorithm's (:meth:`Algorithm.default_rule`),
        else ``"scalar"`` for one objective and the paper's ``"strict-all"``
        (Algorithm 2) for several.
    x0 : array_like, shape (d,) or (k, d), optional
        Designs (bounds space) to place in the initial population instead of the
        first ``k`` random members, e.g. the original mechanism. With the strict
        rule the reported best then improves on ``x0[0]`` in every objective or is
        ``x0[0]`` itself.
    on_interrupt : {"return", "raise"}
        On KeyboardInterrupt (in the evaluator, the callback or the algorithm):
        ``"return"`` returns the result so far with ``interrupted=True`` and
        ``stopped_early=True``; ``"raise"`` raises :class:`OptimizationInterrupted`
        (a KeyboardInterrupt) whose ``result`` attribute is that result.
    archive : object with ``add(X, F)``, optional
        Receives, after every generation, every design evaluated in it (bounds
        space, (k, d)) with its objective vectors: the evaluator's ``"objectives"``
        output if it gives one, else ``F`` (e.g. a :class:`fourbar.experiments.archive.ParetoArchive`).

    Returns
    -------
    Result
        ``x`` (d,), ``f`` (n_obj,) of the best-so-far, ``history`` with
        ``iterations + 1`` rows. If no evaluated design was feasible, ``f`` is all
        ``inf``, ``x`` all NaN and ``feasible`` False.

    Notes
    -----
    After a KeyboardInterrupt in the middle of a generation, ``x``/``f``,
    ``evaluations`` and the archive include the evaluator calls that completed,
    while ``history`` and ``iterations`` cover completed generations only.

    Examples
    --------
    >>> import numpy as np
    >>> from fourbar.optim import CuckooSearch
    >>> p = Problem([-5, -5], [5, 5], lambda X: (X ** 2).sum(axis=1, keepdims=True), n_obj=1)
    >>> res = minimize(p, CuckooSearch(), Termination(iterations=200), seed=1)
    >>> bool(res.f[0] < 1e-6), res.evaluations
    (True, 10025)
    """
    if not isinstance(problem, Problem):
        raise TypeError("problem must be a fourbar.optim.Problem")
    algorithm = get_algorithm(algorithm)
    if isinstance(termination, (int, np.integer)):
        termination = Termination(iterations=int(termination))
    if not isinstance(termination, Termination):
        raise TypeError(f"termination must be a Termination or an int, got {termination!r}")
    if callback is not None and not callable(callback):
        raise TypeError(f"callback must be callable, got {callback!r}")
    if archive is not None and not callable(getattr(archive, "add", None)):
        raise TypeError("archive must have a method add(X, F)")
    if on_interrupt not in ("return", "raise"):
        raise ValueError("on_interrupt must be 'return' or 'raise'")
    rule = get_rule(algorithm.default_rule(problem.n_obj) if rule is None else rule, problem.n_obj)
    x0_unit = None if x0 is None else problem.to_unit(problem.check_designs(x0))
    max_gen = termination.max_generations(algorithm.initial_evaluations(), algorithm.evaluations_per_generation())

    ctx = Context(problem, rule, _seed_sequence(seed), x0_unit)
    run = _Run(ctx, algorithm, max_gen, callback, archive)
    state = None
    iteration = 0
    stopped = interrupted = False
    try:
        state = algorithm.setup(ctx)
        stopped = run.record(iteration, state)
        while not stopped and iteration < max_gen:
            interrupts.check()  # a Ctrl-C the command line saw but Python swallowed (in a callback)
            algorithm.step(ctx, state, iteration + 1)
            iteration += 1
            stopped = run.record(iteration, state)
    except KeyboardInterrupt:
        interrupted = True
        run.feed_archive()  # the calls of the interrupted generation that completed

    history = run.history(problem)
    n_hist = len(history.evaluations)
    # A stop requested by the callback of the last generation is a normal end; a
    # generation interrupted after its history row was written (in the callback)
    # counts as completed.
    result = Result(
        x=ctx.best_x(),
        f=ctx.best_f.copy(),
        evaluations=ctx.evaluations,
        iterations=max(n_hist - 1, 0),
        history=history,
        stopped_early=interrupted or (stopped and n_hist - 1 < max_gen),
        interrupted=interrupted,
        feasible=ctx.has_best,
        algorithm=algorithm.name,
        seed=seed,
        rule=rule.name,
        pop_X=problem.to_bounds(state.U) if state is not None else np.empty((0, problem.d)),
        pop_F=state.F.copy() if state is not None else np.empty((0, problem.n_obj)),
        archive_seconds=run.archive_seconds,
    )
    if interrupted and on_interrupt == "raise":
        raise OptimizationInterrupted(result)
    return result
