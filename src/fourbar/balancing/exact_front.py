"""The exact Pareto front of three objectives at fixed geometry, by epsilon-constraint problems.

With the geometry fixed, each objective f_j = F_j / F_j(original) is convex in the inertial
parameters (:mod:`fourbar.balancing.mass_distribution`), so every point of the Pareto front of
(f1, f2, f3) is the solution of a convex epsilon-constraint problem

    g(a, b) = min f3  subject to  f1 <= a, f2 <= b      (mass distribution in the bounds).

Grid: a takes ``points`` values from min f1 to the reference 1.1, b likewise from
min f2 to 1.1 (min f1 and min f2 are solved first), spaced as low + (1.1 - low) s^3,
s evenly spaced in [0, 1] (``spacing=3``: denser near the ideal point, where the front
bends most); ``points**2`` problems in all. Each solved design is evaluated and kept
when non-dominated.

Hypervolume, in the archives' normalisation (:mod:`fourbar.experiments.quality`: objectives over the
original's, reference point 1.1 in each):

* ``hypervolume``: that of the front's points, exact (moocore). They are feasible
  designs, so it is a lower bound of the true front's hypervolume;
* ``hypervolume_upper``: sum over the grid cells [a_i, a_i+1] x [b_k, b_k+1] of the
  cell's area times (1.1 - g_relax(a_i+1, b_k+1)), g_relax the relaxation's optimum
  (<= g). Valid because g is non-increasing in a and b, so it is an upper bound.

The true front's hypervolume lies between the two; the interval shrinks as ``points``
grows (see docs/balancing.md for the measured figures at B1's lengths).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design import InfeasibleDesign
from ..experiments.quality import REFERENCE, hypervolume
from .errors import NoFeasibleMassDistribution, UnassemblableLengths
from .layout import InertialLayout
from .mass_distribution import solve_mass_distribution

__all__ = ["ExactFront", "exact_front"]


@dataclass
class ExactFront:
    """The Pareto front at fixed lengths.

    Attributes
    ----------
    points : ndarray (n, 3)
        Normalised objective vectors f_j = F_j / F_j(original) of the front's designs.
    designs : ndarray (n, d)
        The designs (inside the bounds, SI units).
    hypervolume, hypervolume_upper : float
        Lower and upper bounds of the true front's hypervolume (reference 1.1).
    a, b : ndarray (points,)
        The epsilon grid of f1 and f2.
    solves : int
        Epsilon-constraint problems solved (infeasible ones included).
    """

    points: np.ndarray
    designs: np.ndarray
    hypervolume: float
    hypervolume_upper: float
    a: np.ndarray
    b: np.ndarray
    solves: int


def _axis(low, points, spacing):
    """``points`` values from ``low`` to 1.1, denser near ``low`` for spacing > 1."""
    return low + (REFERENCE - low) * np.linspace(0.0, 1.0, points) ** spacing


def exact_front(
    layout: InertialLayout,
    lengths,
    case_indices,
    scale,
    bounds,
    *,
    grid: Mapping[str, Any],
    points=21,
    spacing=3.0,
    time_limit=10.0,
) -> ExactFront:
    """The exact Pareto front of 3 objectives at geometry ``lengths`` (k,) m (see the module doc).

    Parameters
    ----------
    layout : InertialLayout
        The linkage's geometry and links (``model.inertial_layout()``).
    case_indices : array_like of int (3,)
        Indices into the linkage's responses (the four-bar's Case 3: F_shx, F_shy, M_sh = 9, 10, 11).
    scale : array_like (3,)
        F_j of the original design (N or N m).
    bounds : array_like (d, 2)
        The design box.
    grid : TimeGrid or mapping
        The time grid and gravity.
    points : int
        Grid points per epsilon axis (>= 2).
    spacing : float
        Exponent of the grid spacing (1: even).
    time_limit : float
        Seconds per conic solve.

    Raises
    ------
    fourbar.balancing.BalancingError
        As :func:`~fourbar.balancing.mass_distribution.solve_mass_distribution`.
    """
    if len(case_indices) != 3 or points < 2:
        raise ValueError("exact_front needs 3 objectives and points >= 2")
    try:
        Y = layout.regressor(np.asarray(lengths, dtype=np.float64), derivatives=False, **grid)
    except InfeasibleDesign as e:
        raise UnassemblableLengths(f"no front at these lengths: {e}") from None
    fixed = dataclasses.replace(layout, regressor=lambda *a, **k: Y)  # one regressor for all the solves

    def solve(weights, caps=None):
        return solve_mass_distribution(
            fixed, lengths, case_indices, scale, bounds, grid=grid, weights=weights, caps=caps, time_limit=time_limit
        )

    low = [solve(np.eye(3)[j]).bound for j in (0, 1)]
    a, b = (_axis(max(lo, 0.0), points, spacing) for lo in low)
    relaxed = np.full((points, points), np.inf)
    found, designs = [], []
    for i, ai in enumerate(a):
        for k, bk in enumerate(b):
            try:
                r = solve(np.eye(3)[2], caps=[ai, bk, np.inf])
            except NoFeasibleMassDistribution:
                continue
            relaxed[i, k] = r.bound
            found.append(r.values)
            designs.append(r.design)
    P, X = np.array(found).reshape(-1, 3), np.array(designs).reshape(-1, len(layout.variables))
    import moocore

    keep = moocore.is_nondominated(P, keep_weakly=False)
    cells = np.outer(np.diff(a), np.diff(b))
    upper = float(np.sum(cells * np.clip(REFERENCE - relaxed[1:, 1:], 0.0, None)))
    return ExactFront(P[keep], X[keep], hypervolume(P[keep]), upper, a, b, points * points + 2)
