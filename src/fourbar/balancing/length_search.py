"""Outer search over a linkage's geometry, with the globally optimal mass distribution at each point.

The balanced objective of a design splits into an exact inner problem over the mass
distribution at fixed geometry (:func:`fourbar.balancing.mass_distribution.solve_mass_distribution`,
a convex cone program) and a non-convex search over the k geometry numbers L only
(:class:`fourbar.balancing.layout.InertialLayout`; the four-bar's L1..L4, the
slider-crank's L1, L2, e):

    v(L) = min over the mass distribution in the box of max_j F_j(L, phi) / F_j(original).

v is minimised by L-BFGS-B (scipy) in the length box, with its exact gradient from the
inner problem's dual multipliers and dY/dL (envelope theorem: dv/dL_k = sum_j lambda_j
d||A_j(L) phi*||/dL_k). v is only piecewise smooth (the active objectives change), so
the search restarts from several points: the original lengths first (when given), then
points drawn uniformly in the box by ``numpy.random.default_rng(seed)``. Same seed,
same result, bit for bit (L-BFGS-B and Clarabel are deterministic).

Every inner solve is one *evaluation*; the budget ``evaluations`` is never exceeded.
Lengths that cannot be assembled count as an evaluation too and return the value
:data:`UNASSEMBLABLE_VALUE` with a zero gradient, so the line search backs off.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .. import interrupts
from .errors import UnassemblableLengths
from .layout import InertialLayout
from .mass_distribution import InnerResult, solve_mass_distribution

__all__ = ["LengthSearchResult", "SearchOptions", "search_lengths", "UNASSEMBLABLE_VALUE"]

#: Value returned to L-BFGS-B for lengths that cannot be assembled (the original design is 1).
UNASSEMBLABLE_VALUE = 10.0


@dataclass
class LengthSearchResult:
    """Best design of the outer search.

    Attributes
    ----------
    design : ndarray (d,)
        Best design found (inside the bounds), SI units.
    value : float
        Its balanced objective max_j F_j / scale_j (reduction: 100 (1 - value) percent).
    inner : InnerResult
        The inner problem's solution at the best lengths (bound, gap, multipliers).
    evaluations : int
        Inner solves used (including unassemblable lengths tried).
    history : list of dict
        One entry per evaluation: ``evaluations``, ``start``, ``lengths`` (k,) (the geometry),
        ``value`` (inf when unassemblable) and ``best`` (best value so far).
    starts : list of ndarray (k,)
        Starting geometry of the restarts actually run.
    designs, values : ndarray (n, d), ndarray (n, k)
        Every inner optimum found (one row per successful evaluation) and its
        normalised objectives F_j / scale_j: what a run's archive is fed with.
    interrupted : bool
        True when Ctrl-C or the callback stopped the search (the best so far is kept).
    """

    design: np.ndarray
    value: float
    inner: InnerResult
    evaluations: int
    history: list = field(default_factory=list)
    starts: list = field(default_factory=list)
    designs: np.ndarray | None = None
    values: np.ndarray | None = None
    interrupted: bool = False


@dataclass(frozen=True)
class SearchOptions:
    """How the outer search runs.

    Attributes
    ----------
    seed : int
        Seed of the restart points.
    evaluations : int
        Budget of inner solves (never exceeded).
    restarts : int
        Number of L-BFGS-B starts (the original geometry counts as one when given).
    iterations_per_start : int
        L-BFGS-B iteration limit of each start.
    time_limit : float
        Seconds per conic solve.
    """

    seed: int = 1
    evaluations: int = 600
    restarts: int = 8
    iterations_per_start: int = 60
    time_limit: float = 10.0


class _Budget(Exception):
    """Raised inside the objective when the evaluation budget is spent."""


class _Search:
    """The objective handed to L-BFGS-B: counts evaluations, keeps the best, honours the budget."""

    def __init__(self, lo, hi, solve, budget, callback):
        self.lo, self.hi, self.solve, self.budget, self.callback = lo, hi, solve, budget, callback
        self.count, self.best, self.history, self.start = 0, None, [], 0
        self.designs, self.values = [], []

    def lengths(self, y):
        return self.lo + np.clip(y, 0.0, 1.0) * (self.hi - self.lo)

    def __call__(self, y):
        if self.count >= self.budget:
            raise _Budget
        L = self.lengths(y)
        with interrupts.deferred():  # Ctrl-C between solves, not in one: the solve and its record are kept
            self.count += 1
            try:
                r = self.solve(L)
            except UnassemblableLengths:
                self._record(L, math.inf)
                return UNASSEMBLABLE_VALUE, np.zeros(len(L))
            if self.best is None or r.value < self.best.value:
                self.best = r
            self.designs.append(r.design)
            self.values.append(r.values)
            self._record(L, r.value)
        if self.callback is not None and self.callback(self.count, self.best):
            raise KeyboardInterrupt
        return r.value, r.gradient * (self.hi - self.lo)

    def _record(self, L, value):
        best = self.best.value if self.best is not None else math.inf
        self.history.append(
            {"evaluations": self.count, "start": self.start, "lengths": L.tolist(), "value": value, "best": best}
        )


def _starts(lo, hi, original, restarts, rng):
    """Restart points in the unit box: the original geometry first, then uniform draws."""
    out, width = [], np.where(hi > lo, hi - lo, 1.0)
    if original is not None:
        out.append(np.clip((np.asarray(original, dtype=np.float64) - lo) / width, 0.0, 1.0))
    while len(out) < restarts:
        out.append(rng.random(len(lo)))
    return out


def search_lengths(
    layout: InertialLayout,
    case_indices,
    scale,
    bounds,
    *,
    grid: Mapping[str, Any],
    options: SearchOptions = SearchOptions(),
    original_lengths=None,
    callback=None,
    min_transmission_angle=None,
) -> LengthSearchResult:
    """Minimise the balanced objective over the geometry and the mass distribution.

    Parameters
    ----------
    layout : InertialLayout
        The linkage's geometry and links (``model.inertial_layout()``).
    case_indices : array_like of int (k,)
        Indices into the linkage's responses of the case's objectives.
    scale : array_like (k,)
        F_j of the original design (N or N m).
    bounds : array_like (d, 2)
        The design box (its geometry rows bound the search; the rest as in
        :class:`fourbar.balancing.layout.MassBox`).
    grid : TimeGrid or mapping
        Time grid and gravity as in :func:`fourbar.responses`.
    options : SearchOptions
        Seed, budget, restarts, iteration limit and solver time limit.
    original_lengths : array_like (k,) or None
        The geometry tried as the first start (m).
    callback : callable or None
        ``callback(evaluations, best: InnerResult)`` after every successful inner solve;
        a true return value stops the search (the best so far is returned).
    min_transmission_angle : float or None
        Degrees: geometry whose transmission angle leaves [this, 180 - this] over the
        revolution is treated as geometry that cannot be assembled (one evaluation,
        value :data:`UNASSEMBLABLE_VALUE`, zero gradient). Only for a layout with
        ``worst_transmission_angle``.

    Raises
    ------
    fourbar.balancing.BalancingError
        When no geometry tried can be assembled, or the inner problem fails.
    """
    from scipy.optimize import minimize

    b = np.asarray(bounds, dtype=np.float64)
    rows = list(layout.geometry)
    lo, hi = b[rows, 0], b[rows, 1]
    positive = np.array(layout.positive)
    if not (np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)) and np.all(hi >= lo) and np.all(lo[positive] > 0)):
        raise ValueError("geometry bounds must be finite, low <= high, and positive for lengths")
    if min_transmission_angle is not None and layout.worst_transmission_angle is None:
        raise ValueError("a transmission-angle rule needs a linkage with a transmission angle")

    limit = None if min_transmission_angle is None else math.radians(min_transmission_angle)

    def solve(L):
        if limit is not None and not layout.worst_transmission_angle(L) >= limit:
            raise UnassemblableLengths("the lengths break the transmission-angle rule")
        return solve_mass_distribution(
            layout, L, case_indices, scale, b, grid=grid, gradient=True, time_limit=options.time_limit
        )

    search = _Search(lo, hi, solve, int(options.evaluations), callback)
    starts = _starts(lo, hi, original_lengths, max(1, int(options.restarts)), np.random.default_rng(options.seed))
    fixed = hi - lo <= 0
    run, interrupted = [], False
    try:
        for k, y0 in enumerate(starts):
            search.start = k
            run.append(lo + y0 * (hi - lo))
            if np.all(fixed):
                search(y0)
                break
            box = [(0.0, 0.0) if f else (0.0, 1.0) for f in fixed]
            minimize(
                search,
                y0,
                jac=True,
                method="L-BFGS-B",
                bounds=box,
                options={"maxiter": int(options.iterations_per_start), "ftol": 1e-12, "gtol": 1e-9},
            )
    except _Budget:
        pass
    except KeyboardInterrupt:
        interrupted = True
    if search.best is None:
        if interrupted:
            raise KeyboardInterrupt
        raise UnassemblableLengths("no lengths tried in the bounds can be assembled over the revolution")
    best = search.best
    return LengthSearchResult(
        best.design,
        best.value,
        best,
        search.count,
        search.history,
        run,
        np.array(search.designs),
        np.array(search.values),
        interrupted,
    )
