"""Problem, termination, per-generation state and result objects.

The optimisers work in the unit cube ``[0, 1]^d`` and map to the bounds only to
evaluate (see ``docs/algorithms.md``); the objects here speak in the user's
variables (bounds space) throughout.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from . import kernels
from .checks import integer

if TYPE_CHECKING:
    from .context import Context

__all__ = [
    "Problem",
    "Termination",
    "History",
    "State",
    "Result",
    "OptimizationInterrupted",
    "Algorithm",
]


class Problem:
    """A box-bounded, vectorised minimisation problem.

    Parameters
    ----------
    lower, upper : array_like, shape (d,)
        Finite bounds of the design variables, ``lower <= upper``. A variable with
        ``lower == upper`` is fixed.
    evaluate : callable
        ``evaluate(X) -> F`` with ``X`` an ``(n, d)`` float64 array of designs (rows)
        and ``F`` an ``(n, n_obj)`` array of objective values (an ``(n,)`` array is
        accepted when ``n_obj == 1``). ``inf`` or NaN in a row marks that design as
        infeasible. The optimisers call it once per population, never row by row.
        It may instead return a mapping, like pymoo's ``out`` dict: ``"F"`` as above
        plus extra outputs, arrays with ``n`` rows, that the driver carries beside
        ``F`` (:attr:`State.outputs`). The output ``"objectives"`` (n, m), if given,
        is what the run's archive keeps (e.g. the objective vectors of a
        scalarised problem, whose ``F`` is one number per design).
    n_obj : int
        Number of objectives, ``>= 1``.
    names : sequence of str, optional
        Names of the design variables, length ``d`` (for reports only).

    Attributes
    ----------
    lower, upper : ndarray, shape (d,)
    width : ndarray, shape (d,)
        ``upper - lower``.
    d : int
        Number of design variables.
    """

    def __init__(
        self,
        lower: ArrayLike,
        upper: ArrayLike,
        evaluate: Callable[[np.ndarray], Any],
        n_obj: int,
        names: Sequence[str] | None = None,
    ):
        lower = np.array(lower, dtype=np.float64).reshape(-1)
        upper = np.array(upper, dtype=np.float64).reshape(-1)
        if lower.shape != upper.shape or lower.size == 0:
            raise ValueError(f"lower and upper must have the same shape (d,), got {lower.shape} and {upper.shape}")
        if not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper))):
            raise ValueError("bounds must be finite")
        if np.any(upper < lower):
            raise ValueError("every upper bound must be >= its lower bound")
        n_obj = integer("n_obj", n_obj, 1)
        if not callable(evaluate):
            raise TypeError("evaluate must be callable")
        if names is not None:
            names = tuple(str(s) for s in names)
            if len(names) != lower.size:
                raise ValueError(f"{len(names)} names for {lower.size} variables")
        self.lower = lower
        self.upper = upper
        self.width = upper - lower
        self.d = lower.size
        self.n_obj = n_obj
        self.names = names
        self._evaluate = evaluate

    def to_bounds(self, U: ArrayLike) -> np.ndarray:
        """Map unit-cube points to design space.

        Parameters
        ----------
        U : ndarray, shape (n, d)
            Points in ``[0, 1]^d``.

        Returns
        -------
        ndarray, shape (n, d)
            ``lower + U * (upper - lower)``.
        """
        U = np.asarray(U, dtype=np.float64)
        if U.ndim == 2 and U.shape[1] == self.d:  # a population: one compiled pass, not two array operations
            return kernels.to_bounds(self.lower, self.width, U)
        return self.lower + U * self.width

    def to_unit(self, X: ArrayLike) -> np.ndarray:
        """Map designs to the unit cube (inverse of :meth:`to_bounds`; fixed variables map to 0).

        Parameters
        ----------
        X : ndarray, shape (n, d)

        Returns
        -------
        ndarray, shape (n, d)
        """
        X = np.asarray(X, dtype=np.float64)
        w = np.where(self.width > 0, self.width, 1.0)
        return np.where(self.width > 0, (X - self.lower) / w, 0.0)

    def check_designs(self, X: ArrayLike) -> np.ndarray:
        """Designs given by the user (e.g. ``x0``) as a (k, d) float64 array inside the bounds.

        Raises
        ------
        ValueError
            For a shape other than (d,) or (k, d), a NaN or inf, or a design outside
            the bounds.
        TypeError
            For entries that are not real numbers.
        """
        A = np.asarray(X)
        if A.dtype.kind not in "iuf":
            raise TypeError(f"x0 must hold real numbers, got dtype {A.dtype}")
        A = np.atleast_2d(A.astype(np.float64))
        if A.ndim != 2 or A.shape[1] != self.d or A.shape[0] == 0:
            raise ValueError(f"x0 must have shape ({self.d},) or (k, {self.d}), got {np.shape(X)}")
        bad = ~np.all(np.isfinite(A), axis=1)
        if bad.any():
            raise ValueError(f"x0 row {int(np.flatnonzero(bad)[0])} has a NaN or inf entry")
        out = np.any((A < self.lower) | (A > self.upper), axis=1)
        if out.any():
            raise ValueError(f"x0 row {int(np.flatnonzero(out)[0])} lies outside the bounds")
        return A

    def evaluate(self, X: ArrayLike) -> np.ndarray:
        """Call the user's evaluator once; return its objective values.

        Parameters
        ----------
        X : ndarray, shape (n, d)

        Returns
        -------
        ndarray, shape (n, n_obj), float64
            Raw values (not sanitised; see :func:`fourbar.optim.compare.sanitize`).
        """
        return self.evaluate_outputs(X)["F"]

    def evaluate_outputs(self, X: ArrayLike) -> dict[str, np.ndarray]:
        """Call the user's evaluator once; return ``F`` and any extra outputs.

        Parameters
        ----------
        X : ndarray, shape (n, d)

        Returns
        -------
        dict
            ``"F"``: ndarray (n, n_obj), float64, raw values; and each extra output
            of the evaluator as an ndarray with ``n`` rows.
        """
        X = np.ascontiguousarray(X, dtype=np.float64)
        raw = self._evaluate(X)
        n = X.shape[0]
        if type(raw) is np.ndarray and raw.dtype == np.float64 and raw.shape == (n, self.n_obj):
            return {"F": raw}  # what the checks below would give, without their cost
        out = dict(raw) if isinstance(raw, Mapping) else {"F": raw}
        if "F" not in out:
            raise ValueError("evaluate returned a mapping without 'F'")
        F = np.asarray(out["F"], dtype=np.float64)
        if F.ndim == 1 and self.n_obj == 1 and F.shape[0] == n:
            F = F[:, None]
        if F.shape != (n, self.n_obj):
            raise ValueError(f"evaluate returned shape {F.shape}, expected {(n, self.n_obj)}")
        out["F"] = F
        for key, value in out.items():
            out[key] = value = np.asarray(value)
            if value.shape[:1] != (n,):
                raise ValueError(f"evaluate's output {key!r} has shape {value.shape}, expected {n} rows")
        return out

    def __repr__(self) -> str:
        return f"Problem(d={self.d}, n_obj={self.n_obj})"


class Termination:
    """Stop after a number of generations or of objective evaluations (exactly one).

    Parameters
    ----------
    iterations : int, optional
        Number of generations after the initial population (Yang's ``MaxGeneration``).
    evaluations : int, optional
        Budget of objective evaluations (rows passed to ``evaluate``), counting the
        initial population. A generation is started only if it fits entirely in the
        remaining budget, so the budget is **never exceeded**; the run may end up to
        one generation's worth of evaluations below it. It must cover at least the
        initial population.
    """

    def __init__(self, iterations: int | None = None, evaluations: int | None = None):
        if (iterations is None) == (evaluations is None):
            raise ValueError("give exactly one of iterations= or evaluations=")
        self.iterations = None if iterations is None else integer("iterations", iterations, 0)
        self.evaluations = None if evaluations is None else integer("evaluations", evaluations, 1)

    def max_generations(self, initial: int, per_generation: int) -> int:
        """Number of generations to run.

        Parameters
        ----------
        initial : int
            Evaluations spent on the initial population.
        per_generation : int
            Evaluations spent by one generation.

        Returns
        -------
        int
        """
        initial = integer("initial_evaluations()", initial, 0)  # an algorithm's (a plugin's) own numbers
        per_generation = integer("evaluations_per_generation()", per_generation, 0)
        if self.iterations is not None:
            return self.iterations
        assert self.evaluations is not None
        if self.evaluations < initial:
            raise ValueError(
                f"an evaluation budget of {self.evaluations} does not cover the initial population ({initial})"
            )
        return (self.evaluations - initial) // per_generation

    def __repr__(self) -> str:
        if self.iterations is not None:
            return f"Termination(iterations={self.iterations})"
        return f"Termination(evaluations={self.evaluations})"


@dataclass
class History:
    """Best-so-far after each completed generation (row 0: after the initial population).

    Attributes
    ----------
    f : ndarray, shape (iterations + 1, n_obj)
        Objective values of the best-so-far (``inf`` while nothing feasible was found).
    x : ndarray, shape (iterations + 1, d)
        The best-so-far design (NaN while nothing feasible was found).
    evaluations : ndarray, shape (iterations + 1,), int
        Cumulative number of objective evaluations at the end of each generation.
    outputs : dict of ndarray
        The evaluator's extra outputs (see :class:`Problem`) of the best-so-far, each
        with ``iterations + 1`` rows (``inf`` while nothing was feasible).
    """

    f: np.ndarray
    x: np.ndarray
    evaluations: np.ndarray
    outputs: dict[str, np.ndarray] = field(default_factory=dict)


@dataclass
class State:
    """What the callback sees after each generation (and after the initial population).

    Attributes
    ----------
    algorithm : str
        Registry name of the algorithm.
    iteration : int
        0 after the initial population, then 1, 2, ... after each generation.
    max_iterations : int
        Generations the termination allows (for progress bars).
    evaluations : int
        Cumulative objective evaluations so far.
    X : ndarray, shape (k, d)
        Every design evaluated in this generation, in evaluation order (bounds space).
        For CS and H-CS-FA this is both calls of the generation stacked (``k = 2n``).
    F : ndarray, shape (k, n_obj)
        Their sanitised objective values (infeasible rows all ``inf``).
    best_x : ndarray, shape (d,)
        Best-so-far design (NaN if none is feasible yet).
    best_f : ndarray, shape (n_obj,)
        Its objective values (``inf`` if none is feasible yet).
    pop_X : ndarray, shape (n, d)
        The current population (nests / fireflies) in bounds space.
    pop_F : ndarray, shape (n, n_obj)
        Its objective values.
    outputs : dict of ndarray
        The evaluator's extra outputs for the rows of ``X`` (see :class:`Problem`).

    Notes
    -----
    Arrays are copies owned by the callback; modifying them does not affect the run.
    """

    algorithm: str
    iteration: int
    max_iterations: int
    evaluations: int
    X: np.ndarray
    F: np.ndarray
    best_x: np.ndarray
    best_f: np.ndarray
    pop_X: np.ndarray
    pop_F: np.ndarray
    outputs: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def feasible(self) -> bool:
        """True once a feasible design has been found."""
        return bool(np.all(np.isfinite(self.best_f)))


@dataclass
class Result:
    """Outcome of :func:`fourbar.optim.minimize`.

    Attributes
    ----------
    x : ndarray, shape (d,)
        Best design found (bounds space), NaN-filled if no evaluated design was feasible.
    f : ndarray, shape (n_obj,)
        Its objective values, all ``inf`` if no evaluated design was feasible.
    evaluations : int
        Objective evaluations actually performed (rows passed to ``evaluate``).
    iterations : int
        Generations completed after the initial population.
    history : History
        Best-so-far per completed generation, ``iterations + 1`` rows.
    stopped_early : bool
        True if the run ended before its termination (Ctrl-C, or the callback
        returned True).
    interrupted : bool
        True if a KeyboardInterrupt ended the run.
    feasible : bool
        False if no evaluated design was feasible.
    algorithm : str
        Registry name of the algorithm.
    seed : object
        The seed given to :func:`minimize`.
    rule : str
        Name of the comparison rule used.
    pop_X : ndarray, shape (n, d)
        Final population (bounds space), as :attr:`State.pop_X`.
    pop_F : ndarray, shape (n, n_obj)
        Its objective values.
    archive_seconds : float
        Time spent adding the run's designs to the archive given to ``minimize`` (s).
    """

    x: np.ndarray
    f: np.ndarray
    evaluations: int
    iterations: int
    history: History
    stopped_early: bool = False
    interrupted: bool = False
    feasible: bool = True
    algorithm: str = ""
    seed: Any = None
    rule: str = ""
    pop_X: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    pop_F: np.ndarray = field(default_factory=lambda: np.empty((0, 0)))
    archive_seconds: float = 0.0


class OptimizationInterrupted(KeyboardInterrupt):
    """KeyboardInterrupt carrying the result so far (raised with ``on_interrupt="raise"``).

    Attributes
    ----------
    result : Result
    """

    def __init__(self, result: Result):
        super().__init__("optimisation interrupted")
        self.result = result


class Algorithm:
    """Base class of the optimisers: parameters only, no run state.

    Subclasses implement :meth:`setup` and :meth:`step`; :func:`fourbar.optim.minimize`
    drives them and gives both a :class:`fourbar.optim.Context` (the protocol: its
    ``rng``, ``rule``, ``best_u``, ``best_f``, ``d``, ``initial_population(n)`` and
    ``evaluate(U)``, all in unit-cube coordinates). Run state lives in the object
    :meth:`setup` returns, so one algorithm object can be reused for many runs (and
    seeds). Register a subclass with :func:`fourbar.optim.register` to use it by name
    from ``minimize``, ``fourbar optimize`` and ``fourbar study``.
    """

    #: Registry name.
    name = "algorithm"
    #: Name in reports and tables.
    label = "algorithm"

    def initial_evaluations(self) -> int:
        """Evaluations spent on the initial population."""
        raise NotImplementedError

    def evaluations_per_generation(self) -> int:
        """Evaluations spent by one generation (exact, constant)."""
        raise NotImplementedError

    def default_rule(self, n_obj: int) -> Any:
        """Comparison rule (name or Rule) of the best-so-far when ``minimize`` gets none."""
        return None  # the driver's default: scalar for one objective, strict-all for more

    def setup(self, ctx: Context) -> Any:
        """Create and evaluate the initial population; return the run state.

        The state must have attributes ``U`` (population in the unit cube, shape
        (n, d)) and ``F`` (its sanitised objectives, shape (n, n_obj)).
        """
        raise NotImplementedError

    def step(self, ctx: Context, state: Any, generation: int) -> None:
        """Run generation number ``generation`` (1-based), updating ``state`` in place."""
        raise NotImplementedError

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v!r}" for k, v in vars(self).items())
        return f"{type(self).__name__}({params})"
