"""How far a design is from the best possible mass distribution at its own lengths.

For a design x with geometry L(x) (its lengths, and offsets where it has them) and a case with objectives F_j (scaled by the
ORIGINAL design's F_j, as every run reports them):

* ``design_percent`` D = min_j 100 (1 - F_j(x) / F_j(original)): the design's smallest
  reduction over the case's objectives (its balanced reduction);
* ``bound_percent`` B = 100 (1 - v*), v* the optimum of the convex relaxation of
  min over the mass distribution in the bounds of max_j F_j / F_j(original) at L(x)
  (:mod:`fourbar.balancing.mass_distribution`): no mass distribution within the bounds reaches a
  larger smallest reduction at these lengths;
* ``gap_points`` = B - D >= 0: percentage points of balanced reduction that the mass
  distribution alone could still gain. 0 means the design is globally optimal at its
  lengths (a better design must change the lengths).

B is computed to the solver's tolerance (about 1e-6 percentage points); when D
exceeds it by at most :data:`BOUND_TOLERANCE_POINTS` (a design that is itself the
optimum), B is reported as D, so ``gap_points`` is never negative; a larger excess
would mean an unsound bound and raises :class:`BalancingError` instead of being hidden.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from .errors import BalancingError
from .layout import InertialLayout
from .mass_distribution import solve_mass_distribution

__all__ = ["certificate", "mechanism_certificate", "BOUND_TOLERANCE_POINTS"]

#: How far (percentage points) a design may exceed the computed bound and still be
#: reported as meeting it; the solver's tolerance is about 1e-6 points.
BOUND_TOLERANCE_POINTS = 1e-4


def certificate(
    layout: InertialLayout,
    objectives,
    design,
    case_indices,
    scale,
    bounds,
    *,
    grid: Mapping[str, Any],
    time_limit=10.0,
) -> dict:
    """The certificate of ``design`` (d,) for a case.

    Parameters
    ----------
    layout : InertialLayout
        The linkage's geometry and links (``model.inertial_layout()``).
    objectives : callable
        ``objectives(x (d,), **grid)`` -> F (R,): the linkage's evaluator.
    design : array_like (d,)
        The design (SI units, the linkage's design-variable order).
    case_indices : array_like of int (k,)
        Indices into the linkage's responses of the case's objectives.
    scale : array_like (k,)
        F_j of the original design (N or N m).
    bounds : array_like (d, 2)
        The design box of the run.
    grid : TimeGrid or mapping
        The time grid and gravity.
    time_limit : float
        Seconds per conic solve.

    Returns
    -------
    dict
        ``{"geometry": {"L1": m, ...}, "bound_percent": B, "design_percent": D,
        "gap_points": B - D, "best_design": {name: value}}`` (floats, percent and
        percentage points; ``best_design`` is the relaxation's repaired optimum at the
        design's geometry, inside the bounds).

    Raises
    ------
    fourbar.balancing.BalancingError
        Infeasible design, bounds the convex problem cannot represent, solver failure.
    """
    x = np.asarray(design, dtype=np.float64)
    idx = np.asarray(case_indices, dtype=np.int64)
    sc = np.asarray(scale, dtype=np.float64)
    F = objectives(x, **grid)[idx]
    if not np.all(np.isfinite(F)):
        raise BalancingError("the design is not physical or cannot be assembled: no certificate")
    D = 100.0 * (1.0 - float(np.max(F / sc)))
    geometry = x[list(layout.geometry)]
    inner = solve_mass_distribution(layout, geometry, idx, sc, bounds, grid=grid, time_limit=time_limit)
    B = 100.0 * (1.0 - inner.bound)
    if D > B + BOUND_TOLERANCE_POINTS:  # a bound below a feasible design: never hide it
        raise BalancingError(
            f"the relaxation's bound ({B:.6f} %) is below the design's own reduction "
            f"({D:.6f} %): the solver's answer is not accurate enough to certify"
        )
    B = max(B, D)  # within the solver's tolerance: the design is the optimum
    return {
        "geometry": {n: float(v) for n, v in zip(layout.geometry_names, geometry)},
        "bound_percent": B,
        "design_percent": D,
        "gap_points": B - D,
        "best_design": dict(zip(layout.variables, map(float, inner.design))),
    }


def mechanism_certificate(design, names, mech, *, layout: InertialLayout | None = None, time_limit=10.0) -> dict:
    """:func:`certificate` for a :class:`fourbar.mechanism.Mechanism` and a case given by
    its response names (e.g. ``("F_shx", "F_shy", "M_sh")``): scale = the mechanism's
    original design's F_j, bounds and grid the mechanism's, layout its linkage's (or
    ``layout``, e.g. one with another regressor)."""
    model = mech.model
    layout = model.inertial_layout() if layout is None else layout
    idx = [model.responses.index(n) for n in names]
    F0 = model.objectives(mech.original, **mech.grid)[idx]
    if not np.all(F0 > 0) or not np.all(np.isfinite(F0)):
        raise BalancingError("the original design has a zero objective in this case: no certificate")
    return certificate(layout, model.objectives, design, idx, F0, mech.bounds, grid=mech.grid, time_limit=time_limit)
