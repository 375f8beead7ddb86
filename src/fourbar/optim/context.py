"""The run-time services an algorithm receives from :func:`fourbar.optim.minimize`.

This is the protocol between the driver and an algorithm (see ``docs/algorithms.md``,
"Adding an algorithm"): :meth:`Algorithm.setup` and :meth:`Algorithm.step` get a
:class:`Context` and may read its attributes and call :meth:`Context.initial_population`,
:meth:`Context.evaluate` and :meth:`Context.best_x`. Everything is in unit-cube
coordinates ``[0, 1]^d``; the context maps to the bounds only to evaluate.

The context is the only place where designs are evaluated, so it is also where the
evaluation counter, the best-so-far (Algorithm 2 after every call) and the designs of
the current generation (for the archive and the callback) are kept.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from . import kernels
from .compare import Rule, rule_code, sanitize, update_best

if TYPE_CHECKING:
    from .problem import Problem

__all__ = ["Context"]


class Context:
    """Services of one run (created by :func:`fourbar.optim.minimize`).

    Attributes
    ----------
    problem : Problem
    rule : Rule
        Comparison rule of the run.
    rng : numpy.random.Generator
        The run's only source of randomness.
    seed_sequence : numpy.random.SeedSequence
        The seed ``rng`` was made from (for algorithms that need further streams, e.g.
        a library with its own generator).
    d, n_obj : int
    evaluations : int
        Rows evaluated so far.
    best_f : ndarray, shape (n_obj,)
        Best-so-far values (``inf`` while nothing is feasible).
    best_outputs : dict or None
        The evaluator's extra outputs (see :class:`Problem`) for the best-so-far.
    """

    def __init__(
        self, problem: Problem, rule: Rule, seed_sequence: np.random.SeedSequence, x0_unit: np.ndarray | None = None
    ):
        self.problem = problem
        self.rule = rule
        self._code = rule_code(rule, np.empty((0, problem.n_obj)))  # the compiled rule, or -1
        self.seed_sequence = seed_sequence
        self.rng = np.random.default_rng(seed_sequence)
        self.d = problem.d
        self.n_obj = problem.n_obj
        self.evaluations = 0
        self.best_f = np.full(problem.n_obj, np.inf)
        self.best_outputs: dict[str, np.ndarray] | None = None  # the evaluator's extra outputs of the best-so-far
        self._best_u: np.ndarray | None = None
        self._x0_unit = x0_unit
        self._generation: list[
            tuple[np.ndarray, np.ndarray, dict[str, Any]]
        ] = []  # (X, F, outputs) of each call since the last take

    @property
    def best_u(self) -> np.ndarray:
        """Best-so-far in the unit cube, shape (d,); the cube's centre while none is feasible."""
        if self._best_u is None:
            return np.full(self.d, 0.5)
        return self._best_u

    @property
    def has_best(self) -> bool:
        """True once a feasible design has been evaluated."""
        return self._best_u is not None

    def initial_population(self, n: int, rng: np.random.Generator | None = None) -> np.ndarray:
        """Uniform random population in the unit cube, shape (n, d), with the ``x0`` rows first.

        ``rng`` (default the run's) draws the random rows.
        """
        U = (self.rng if rng is None else rng).random((n, self.d))
        if self._x0_unit is not None:
            k = min(n, self._x0_unit.shape[0])
            U[:k] = self._x0_unit[:k]
        return U

    def evaluate(self, U: np.ndarray) -> np.ndarray:
        """Evaluate unit-cube points ``U`` (n, d) in one evaluator call.

        Returns
        -------
        ndarray, shape (n, n_obj)
            Sanitised values (a row of ``inf`` for an infeasible design).
        """
        X = self.problem.to_bounds(U)
        out = self.problem.evaluate_outputs(X)
        raw = out.pop("F")  # float64 (n, n_obj)
        outputs = {k: sanitize(v) if k == "objectives" else v for k, v in out.items()} if out else {}
        if self._code >= 0:  # sanitize and Algorithm 2 in one compiled pass
            F, k = kernels.sanitize_and_best(self._code, self.best_f[None, :], raw)
        else:
            F = sanitize(raw)
            k = update_best(self.best_f, F, self.rule)
        self.evaluations += X.shape[0]
        self._generation.append((X, F, outputs))
        if k >= 0:
            self.best_f = F[k].copy()
            self._best_u = np.array(U[k], dtype=np.float64)
            self.best_outputs = {key: np.array(v[k]) for key, v in outputs.items()}
        return F

    def take_generation(self, stack: bool = True) -> tuple[np.ndarray, np.ndarray, dict[str, np.ndarray]]:
        """Designs, values and extra outputs evaluated since the last call, stacked.

        ``stack=False`` forgets them and returns empty arrays (when no one reads them).

        Returns
        -------
        X : ndarray, shape (k, d)
        F : ndarray, shape (k, n_obj)
        outputs : dict of ndarray, each with k rows
        """
        calls, self._generation = self._generation, []
        if not (calls and stack):
            return np.empty((0, self.d)), np.empty((0, self.n_obj)), {}
        X = np.vstack([c[0] for c in calls])
        F = np.vstack([c[1] for c in calls])
        outputs = {k: np.concatenate([c[2][k] for c in calls]) for k in calls[0][2]}
        return X, F, outputs

    def best_x(self) -> np.ndarray:
        """Best-so-far design in bounds space, shape (d,) (NaN while none is feasible)."""
        if self._best_u is None:
            return np.full(self.d, np.nan)
        return self.problem.to_bounds(self._best_u[None, :])[0]
