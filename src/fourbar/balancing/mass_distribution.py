"""The globally optimal mass distribution at fixed geometry: a second-order cone program.

At fixed geometry (the four-bar's L1..L4; the slider-crank's L1, L2, e) and crank speed
every response is linear in the inertial parameters phi of the moving links
(:class:`fourbar.balancing.layout.InertialLayout`: ``(m_p, u_p, v_p, I_p)`` per turning
link, with u_p = m_p d_p cos(alpha_p), v_p = m_p d_p sin(alpha_p) and I_p = J_p + m_p d_p^2
(kg, kg m, kg m, kg m^2); ``m_p`` per translating one), so ``f_j(t_i) = Y_j(t_i; L) phi``
and each objective F_j = ||Y_j phi||_2 / (samples - 1) is convex in phi. The bounds of the
design box become, per turning link (a translating link has only m_lo <= m <= m_hi):

* m_lo <= m <= m_hi                                     (linear)
* ||(u, v)|| <= d_max m                                 (second-order cone)
* J >= J_min:  (u^2 + v^2) / m <= I - J_min             (rotated cone, convex)
* J <= J_max:  (u^2 + v^2) / m >= I - J_max             (reverse-convex)
* I <= J_max + d_max^2 m                                (implied by the two bounds
                                                         above: a valid linear cut)

The *relaxation* drops only the reverse-convex J_max constraint (keeping the cut): its
optimum is a certified lower bound on the objective of every design in the box at
these lengths. When its solution satisfies J <= J_max the bound is attained and the
design is globally optimal. Otherwise, when lowering the excess I until J = J_max
costs nothing (I1: no reaction depends on it at constant crank speed), that repaired
point is returned. Else a convex-concave procedure (CCP) runs: the convex function
(u^2 + v^2)/m is replaced by its tangent plane at the current design, which lies below
it, so every CCP iterate satisfies J <= J_max exactly (an inner approximation). It runs
from two repaired starts (I lowered; the mass centre moved outwards at fixed I) until
the objective improves by less than 1e-9, and the better end is kept (:mod:`fourbar.jmax`).
The returned design is always inside all bounds; ``gap`` says how far it may be from
the optimum (docs/balancing.md). A layout with fixed parts (``layout.fixed``: a tool on a
link) optimises the bars' phi under the bars' bounds, with every response Y (phi + fixed).

Only box bounds with alpha_p over the full circle [-pi, pi] and d_min = 0 are
handled; other boxes (a restricted angle or d_min > 0 make the set non-convex) are
refused with :class:`BalancingError`.

Problems are built once per (number of objectives, bounds, mode) with cvxpy
Parameters (DPP) and reused: only Y changes between solves
(:mod:`fourbar.balancing.cone_program`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..design import InfeasibleDesign
from ..grid import TimeGrid
from .cone_program import conic_program
from .errors import BalancingError, NoFeasibleMassDistribution, SolverFailure, UnassemblableLengths
from .jmax import enforce_jmax
from .layout import InertialLayout, MassBox

__all__ = [
    "BalancingError",
    "UnassemblableLengths",
    "NoFeasibleMassDistribution",
    "SolverFailure",
    "MassBox",
    "InnerResult",
    "solve_mass_distribution",
]

#: A gap below this (normalised objective units, 1e-6 = 1e-4 percentage points) counts as closed.
GAP_TOL = 1e-6


@dataclass
class InnerResult:
    """Solution of the inner problem at fixed lengths.

    Attributes
    ----------
    design : ndarray (d,)
        The returned design, inside all bounds (SI units).
    values : ndarray (k,)
        Its normalised objectives F_j / scale_j, evaluated by :func:`fourbar.objectives`.
    value : float
        Its scalar objective: max of ``values`` (balanced) or ``weights @ values``.
    bound : float
        The relaxation's optimum: no design in the box at these lengths has a smaller
        scalar objective (to the solver's tolerance, about 1e-8).
    gap : float
        ``value - bound`` (normalised units; x100 for percentage points).
    status : str
        ``"optimal"`` (gap <= :data:`GAP_TOL`) or ``"gap_open"`` (J_max binds and the
        CCP did not close the gap; the design is feasible, its optimality is not proven).
    multipliers : ndarray (k,)
        Dual multipliers of the objective cones (balanced: sum to 1; the weight of
        each objective at the optimum).
    gradient : ndarray (k,) or None
        d(value)/d geometry_k (1/m for a length), by the envelope theorem, when asked for.
    phi, relaxed_phi : ndarray (P,)
        Inertial parameters of the design and of the relaxation's solution.
    ccp_iterations : int
        Convex-concave iterations (0 when the relaxation is feasible).
    solves : int
        Conic solves used.
    """

    design: np.ndarray
    values: np.ndarray
    value: float
    bound: float
    gap: float
    status: str
    multipliers: np.ndarray
    gradient: np.ndarray | None
    phi: np.ndarray
    relaxed_phi: np.ndarray
    ccp_iterations: int = 0
    solves: int = 1


def regress(layout: InertialLayout, geometry, grid: Mapping[str, Any], derivatives: bool):
    """Y (and dY) of ``layout`` at ``geometry`` (k,); UnassemblableLengths when it cannot be assembled."""
    try:
        return layout.regressor(np.asarray(geometry, dtype=np.float64), derivatives=derivatives, **grid)
    except InfeasibleDesign as e:
        L = ", ".join(f"{v:.6g}" for v in np.asarray(geometry, dtype=float))
        raise UnassemblableLengths(f"lengths ({L}) m: {e}") from None


def _check_case(case_indices, scale, weights, caps):
    idx = np.asarray(case_indices, dtype=np.int64).ravel()
    sc = np.asarray(scale, dtype=np.float64).ravel()
    if len(idx) == 0 or sc.shape != idx.shape or not np.all(np.isfinite(sc) & (sc > 0)):
        raise BalancingError("scale must hold one positive finite value per objective of the case")
    for name, arr in (("weights", weights), ("caps", caps)):
        if arr is not None:
            a = np.asarray(arr, dtype=np.float64)
            if a.shape != idx.shape or np.any(np.isnan(a)) or np.any(a < 0):
                raise BalancingError(f"{name} must hold one non-negative value per objective")
    return idx, sc


def _measure(f, peak: bool) -> np.ndarray:
    """Each objective's value from its rows' values ``f`` (k, samples): their 2-norm, or
    with ``peak`` (stacked rows, 2 samples) the largest sqrt(top^2 + bottom^2)."""
    if not peak:
        return np.linalg.norm(f, axis=1)
    half = f.shape[1] // 2
    return np.max(np.hypot(f[:, :half], f[:, half:]), axis=1)


def _scorer(A, S, weights, caps, c=None, peak=False):
    """The scalar objective of phi (P,) from the normalised regressors A (k, samples, P)
    (and the fixed parts' constant c (k, samples))."""

    def score(phi):
        f = A @ (phi / S)
        values = _measure(f if c is None else f + c, peak)
        if caps is not None and np.any(values > np.asarray(caps) + 1e-9):
            return math.inf
        return float(values.max() if weights is None else np.asarray(weights) @ values)

    return score


def _peak_gradient(Y, dY, idx, S, sc, z, row_duals, magnitudes, fixed=None):
    """Envelope theorem for peaks: d(value)/dL_k = sum_j sum_i w_ji d f_ji / dL_k, each
    row's multiplier w_ji signed by its side (a response) or times the unit vector of
    (top, bottom) (a magnitude's sample: ``magnitudes[j]``), shape (k,)."""
    phi = S * z if fixed is None else S * z + fixed
    f = Y[idx] @ phi / sc[:, None]  # (k, 2 samples)
    df = dY[:, idx] @ phi / sc[None, :, None]  # (k geometry, k, 2 samples)
    half = f.shape[1] // 2
    out = np.zeros(dY.shape[0])
    for j, w in enumerate(row_duals):
        top, bottom = f[j, :half], f[j, half:]
        if not magnitudes[j]:  # one response: w carries the sign
            out += df[:, j, :half] @ w
        else:
            n = np.hypot(top, bottom)
            n = np.where(n > 0, n, 1.0)
            out += (df[:, j, :half] * (top / n) + df[:, j, half:] * (bottom / n)) @ w
    return out


def _gradient(Y, dY, idx, S, sc, delta, z, duals, fixed=None):
    """Envelope theorem: d(value)/dL_k = sum_j lambda_j d||A_j(L) z* + c_j(L)|| / dL_k, shape (k,)."""
    phi = S * z if fixed is None else S * z + fixed
    A = Y[idx] @ phi / (delta * sc[:, None])  # (k, samples)
    dA = dY[:, idx] @ phi / (delta * sc[None, :, None])  # (k geometry, k, samples)
    norms = np.linalg.norm(A, axis=1)
    safe = np.where(norms > 0, norms, 1.0)
    dnorm = np.einsum("js,kjs->kj", A, dA) / safe  # (k geometry, k)
    return dnorm @ duals


def solve_mass_distribution(
    layout: InertialLayout,
    geometry,
    case_indices,
    scale,
    bounds,
    *,
    grid: Mapping[str, Any],
    weights=None,
    caps=None,
    gradient=False,
    time_limit=10.0,
) -> InnerResult:
    """The globally optimal mass distribution at fixed geometry (see the module doc).

    Parameters
    ----------
    layout : InertialLayout
        The linkage's geometry and links (``model.inertial_layout()``).
    geometry : array_like (k,)
        The geometry numbers (m; the four-bar's L1..L4).
    case_indices : array_like of int (k,)
        Indices into the linkage's responses of the case's objectives.
    scale : array_like (k,)
        F_j of the original design (N or N m): objectives are F_j / scale_j.
    bounds : array_like (d, 2)
        The design box; only its mass rows are used.
    grid : TimeGrid or mapping
        The time grid and gravity (``rpm``, ``samples``, ``duration``, ``g``).
    weights : array_like (k,) or None
        None: the balanced objective max_j F_j / scale_j (Chebyshev). Otherwise
        sum_j w_j F_j / scale_j (w >= 0; a unit vector gives an epsilon-constraint problem).
    caps : array_like (k,) or None
        Constraints F_j / scale_j <= caps_j (epsilon-constraints; a large value = no cap).
    gradient : bool
        Also return d(value)/d geometry (k,), 1/m (envelope theorem).
    time_limit : float
        Seconds per conic solve.

    Raises
    ------
    UnassemblableLengths, NoFeasibleMassDistribution, SolverFailure, BalancingError
    """
    box = MassBox.from_bounds(layout, bounds)
    idx, sc = _check_case(case_indices, scale, weights, caps)
    grid = TimeGrid(float(grid["rpm"]), int(grid["samples"]), float(grid["duration"]), float(grid["g"]))
    reg = regress(layout, geometry, grid, gradient)
    Y, dY = reg if gradient else (reg, None)
    fixed = None if layout.fixed is None else np.asarray(layout.fixed, dtype=np.float64)
    peak = bool(layout.peak)
    # a peak's rows are not divided by delta (it is no norm); a response's second half is zeros
    delta = 1 if peak else grid.samples - 1
    flags = tuple(bool(np.any(Y[i, Y.shape[1] // 2 :])) for i in idx) if peak else None
    conic = conic_program(
        len(idx), box, weights is not None, caps is not None, fixed is not None, flags, Y.shape[1] // 2 if peak else 0
    )
    S = conic.S
    A = Y[idx] * S / (delta * sc[:, None, None])
    c = None if fixed is None else Y[idx] @ fixed / (delta * sc[:, None])  # the fixed parts' share (k, samples)
    conic.set_objectives(A, c)
    if weights is not None:
        assert conic.weights is not None  # built with weights: the same key of the cache
        conic.weights.value = np.asarray(weights, dtype=np.float64)
    if caps is not None:
        assert conic.caps is not None
        conic.caps.value = np.minimum(np.asarray(caps, dtype=np.float64), 1e6)
    conic.release()  # a CCP stopped by an error or Ctrl-C may have left tangent rows
    relaxed, bound, duals = conic.solve(time_limit)
    phi, _, duals, iterations = enforce_jmax(
        conic, relaxed, bound, duals, time_limit, _scorer(A, S, weights, caps, c, peak)
    )
    design = layout.design(geometry, phi, bounds)
    # The returned design's own objectives (after clipping), from the regressor: equal to
    # the linkage's objectives(design) to round-off.
    values = _measure(Y[idx] @ layout.total(design), peak) / (delta * sc)
    value = float(values.max() if weights is None else np.asarray(weights) @ values)
    gap = value - bound
    grad = None
    if peak:  # the multipliers of the solution kept, with each row's (Conic)
        duals, rows = duals
        if gradient:
            assert flags is not None
            grad = _peak_gradient(Y, dY, idx, S, sc, phi / S, rows, flags, fixed)
    elif gradient:
        grad = _gradient(Y, dY, idx, S, sc, delta, phi / S, duals, fixed)
    return InnerResult(
        design,
        values,
        value,
        bound,
        gap,
        "optimal" if gap <= GAP_TOL else "gap_open",
        duals,
        grad,
        phi,
        relaxed,
        iterations,
        1 + iterations,
    )
