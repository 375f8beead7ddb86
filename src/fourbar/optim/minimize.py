"""``minimize(problem, algorithm, termination, seed=...)``: the common driver.

The driver owns everything the algorithms share: the random generator, the map from
the unit cube to the bounds, the evaluation counter, sanitising of objective values,
the best-so-far (updated by the comparison rule after every evaluator call, as in
the paper's Algorithm 2), the history, the callback, the termination and Ctrl-C.
"""
from __future__ import annotations

import numpy as np

from .compare import get_rule, sanitize, update_best
from .cuckoo import CuckooSearch
from .firefly import FireflyAlgorithm
from .hybrid import HybridCSFA
from .problem import Algorithm, History, OptimizationInterrupted, Problem, Result, State, Termination

__all__ = ["minimize", "ALGORITHMS", "get_algorithm"]

#: Algorithm classes by registry name; ``ALGORITHMS[name](**params)`` builds one.
ALGORITHMS = {"cs": CuckooSearch, "fa": FireflyAlgorithm, "hcsfa": HybridCSFA}


def get_algorithm(algorithm, **params):
    """Return an algorithm object from a registry name or pass an object through.

    Parameters
    ----------
    algorithm : str or Algorithm
        ``"cs"``, ``"fa"``, ``"hcsfa"`` or an instance.
    **params
        Constructor parameters (only with a name).

    Returns
    -------
    Algorithm
    """
    if isinstance(algorithm, Algorithm):
        if params:
            raise TypeError("parameters can only be given with an algorithm name")
        return algorithm
    try:
        cls = ALGORITHMS[algorithm]
    except (KeyError, TypeError):
        raise ValueError(f"unknown algorithm {algorithm!r}; known: {sorted(ALGORITHMS)}") from None
    return cls(**params)


class _Context:
    """Run-time services the algorithms use (unit-cube coordinates throughout)."""

    def __init__(self, problem, rule, rng, x0):
        self.problem = problem
        self.rule = rule
        self.rng = rng
        self.d = problem.d
        self.n_obj = problem.n_obj
        self.evaluations = 0
        self.best_f = np.full(problem.n_obj, np.inf)
        self._best_u = None
        self._x0 = x0
        self._gen_X = []
        self._gen_F = []

    @property
    def best_u(self):
        """Best-so-far in the unit cube, shape (d,); the cube's centre while none is feasible."""
        if self._best_u is None:
            return np.full(self.d, 0.5)
        return self._best_u

    @property
    def has_best(self):
        return self._best_u is not None

    def initial_population(self, n):
        """Uniform random population in the unit cube, shape (n, d), with ``x0`` rows first."""
        U = self.rng.random((n, self.d))
        if self._x0 is not None:
            k = min(n, self._x0.shape[0])
            U[:k] = self._x0[:k]
        return U

    def evaluate(self, U):
        """Evaluate unit-cube points ``U`` (n, d) in one call; return sanitised F (n, m)."""
        X = self.problem.to_bounds(U)
        F = sanitize(self.problem.evaluate(X))
        self.evaluations += X.shape[0]
        self._gen_X.append(X)
        self._gen_F.append(F)
        k = update_best(self.best_f, F, self.rule)
        if k >= 0:
            self.best_f = F[k].copy()
            self._best_u = np.array(U[k], dtype=np.float64)
        return F

    def take_generation(self):
        """Designs and values evaluated since the last call, stacked: (k, d), (k, m)."""
        if self._gen_X:
            X, F = np.vstack(self._gen_X), np.vstack(self._gen_F)
        else:
            X, F = np.empty((0, self.d)), np.empty((0, self.n_obj))
        self._gen_X, self._gen_F = [], []
        return X, F

    def best_x(self):
        if self._best_u is None:
            return np.full(self.d, np.nan)
        return self.problem.to_bounds(self._best_u[None, :])[0]


def minimize(problem: Problem, algorithm, termination: Termination, seed=None, callback=None, rule=None,
             x0=None, on_interrupt="return") -> Result:
    """Minimise ``problem`` with one of the paper's optimisers.

    Parameters
    ----------
    problem : Problem
        Bounds and vectorised evaluator; ``problem.n_obj >= 1``.
    algorithm : Algorithm or str
        ``CuckooSearch(...)``, ``FireflyAlgorithm(...)``, ``HybridCSFA(...)`` or a
        registry name (``"cs"``, ``"fa"``, ``"hcsfa"``) for the defaults.
    termination : Termination or int
        An int means ``Termination(iterations=int)``.
    seed : int, numpy.random.SeedSequence or None
        Passed to ``numpy.random.default_rng``; the only source of randomness, so
        the same seed gives a bit-identical result.
    callback : callable, optional
        ``callback(state: State)`` after the initial population (``state.iteration
        == 0``) and after every generation. Returning ``True`` stops the run
        (``stopped_early=True``).
    rule : None, str or Rule
        Comparison rule; default ``"scalar"`` for one objective and the paper's
        ``"strict-all"`` (Algorithm 2) for several.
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

    Returns
    -------
    Result
        ``x`` (d,), ``f`` (n_obj,) of the best-so-far, ``history`` with
        ``iterations + 1`` rows. If no evaluated design was feasible, ``f`` is all
        ``inf``, ``x`` all NaN and ``feasible`` False.

    Notes
    -----
    After a KeyboardInterrupt in the middle of a generation, ``x``/``f`` and
    ``evaluations`` include the evaluator calls that completed, while ``history``
    and ``iterations`` cover completed generations only.

    Examples
    --------
    >>> import numpy as np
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
    if on_interrupt not in ("return", "raise"):
        raise ValueError("on_interrupt must be 'return' or 'raise'")
    rule = get_rule(rule, problem.n_obj)
    if x0 is not None:
        x0 = problem.check_designs(x0)
        x0 = problem.to_unit(x0)
    max_gen = termination.max_generations(algorithm.initial_evaluations(), algorithm.evaluations_per_generation())

    ctx = _Context(problem, rule, np.random.default_rng(seed), x0)
    hist_f, hist_x, hist_e = [], [], []
    state = None
    iteration = 0
    stopped = interrupted = False

    def record_and_call():
        hist_f.append(ctx.best_f.copy())
        hist_x.append(ctx.best_x())
        hist_e.append(ctx.evaluations)
        if callback is None:
            ctx._gen_X.clear()  # nobody looks at this generation's designs
            ctx._gen_F.clear()
            return False
        X, F = ctx.take_generation()
        s = State(
            algorithm=algorithm.name, iteration=iteration, max_iterations=max_gen, evaluations=ctx.evaluations,
            X=X, F=F, best_x=ctx.best_x(), best_f=ctx.best_f.copy(),
            pop_X=problem.to_bounds(state.U), pop_F=state.F.copy(),
        )
        return bool(callback(s))

    try:
        state = algorithm.setup(ctx)
        stopped = record_and_call()
        while not stopped and iteration < max_gen:
            algorithm.step(ctx, state, iteration + 1)
            iteration += 1
            stopped = record_and_call()
    except KeyboardInterrupt:
        interrupted = True

    n_hist = len(hist_f)
    # A stop requested by the callback of the last generation is a normal end; a
    # generation interrupted after its history row was written (in the callback)
    # counts as completed.
    stopped_early = interrupted or (stopped and n_hist - 1 < max_gen)
    result = Result(
        x=ctx.best_x(),
        f=ctx.best_f.copy(),
        evaluations=ctx.evaluations,
        iterations=max(n_hist - 1, 0),
        history=History(
            f=np.array(hist_f, dtype=np.float64).reshape(n_hist, problem.n_obj),
            x=np.array(hist_x, dtype=np.float64).reshape(n_hist, problem.d),
            evaluations=np.array(hist_e, dtype=np.int64),
        ),
        stopped_early=stopped_early,
        interrupted=interrupted,
        feasible=ctx.has_best,
        algorithm=algorithm.name,
        seed=seed,
        rule=rule.name,
        X=problem.to_bounds(state.U) if state is not None else np.empty((0, problem.d)),
        F=state.F.copy() if state is not None else np.empty((0, problem.n_obj)),
    )
    if interrupted and on_interrupt == "raise":
        raise OptimizationInterrupted(result)
    return result
