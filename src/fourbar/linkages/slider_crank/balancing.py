"""The slider-crank's convex balancing, certificate and length search, by the four-bar's own solvers.

The inner problem of :mod:`fourbar.mass_distribution` holds three links of
parameters ``(m_p, u_p, v_p, I_p)``.  The slider-crank's crank and rod are links 1
and 2; its slider is a link 3 whose mass is fixed (bounds [m3, m3]) and whose mass
centre is at its pin (d3 in [0, 0]), so u3 = v3 = 0 and its column in the regressor,
times m3, is the constant term of :func:`fourbar.linkages.slider_crank.evaluate.regressor`.  I3 enters
no response (its columns are zero); it is pinned at 1 kg m^2.

A slider-crank design (12,) is *embedded* in the 16 slots of the four-bar's design
vector: ``L1 L2 (e + SHIFT) SHIFT alpha1 alpha2 0 m1 m2 m3 J1 J2 1 d1 d2 0``.  The
offset SHIFT keeps the geometry slots positive, as the length search needs; the
regressor adapter (:func:`embedded_regressor`) reads e back.  Nothing of the
solvers is copied: :func:`fourbar.mass_distribution.solve_mass_distribution` and
:func:`fourbar.length_search.search_lengths` run unchanged with that regressor.
"""

from __future__ import annotations

import math

import numpy as np

from ...certificate import BOUND_TOLERANCE_POINTS
from ...design import InfeasibleDesign
from ...generated import slider_crank_regressor as kernels
from ...grid import time_grid
from ...length_search import search_lengths
from ...mass_distribution import BalancingError, UnassemblableLengths, solve_mass_distribution
from . import evaluate as sc

__all__ = ["SHIFT", "embed", "embed_bounds", "unembed", "embedded_regressor", "certificate", "search_geometry"]

SHIFT = 1.0  # m
_I3 = 1.0  # kg m^2: the slider's pinned, irrelevant inertia slot
_SLOTS = [0, 1, 2, 4, 5, 7, 8, 9, 10, 11, 13, 14]  # where the 12 slider variables go


def embed(x) -> np.ndarray:
    """(12,) or (n, 12) slider-crank designs -> (16,) or (n, 16) embedded ones."""
    X = np.atleast_2d(np.asarray(x, dtype=np.float64))
    out = np.zeros((X.shape[0], 16))
    out[:, _SLOTS] = X
    out[:, 2] += SHIFT
    out[:, 3] = SHIFT
    out[:, 12] = _I3
    return out[0] if np.ndim(x) == 1 else out


def unembed(x16) -> np.ndarray:
    """The inverse of :func:`embed`."""
    X = np.atleast_2d(np.asarray(x16, dtype=np.float64))[:, _SLOTS].copy()
    X[:, 2] -= SHIFT
    return X[0] if np.ndim(x16) == 1 else X


def embed_bounds(bounds) -> np.ndarray:
    """(12, 2) slider-crank bounds -> (16, 2): the fixed slots as [v, v]; alpha3 the full circle."""
    b = np.asarray(bounds, dtype=np.float64)
    out = np.column_stack([embed(b[:, 0]), embed(b[:, 1])])
    out[6] = (-math.pi, math.pi)
    return out


def embedded_regressor(lengths, *, rpm, samples, duration, g, derivatives=False):
    """Y (11, samples, 12) (and dY (4, 11, samples, 12)) of the embedded slider-crank:
    columns 0-7 the crank's and rod's, 8 the slider's mass, 9-11 zero."""
    L = np.asarray(lengths, dtype=np.float64)
    geometry = np.array([L[0], L[1], L[2] - SHIFT])
    if not geometry[1] > geometry[0] + abs(geometry[2]):
        raise InfeasibleDesign(
            f"the rod cannot reach the guide: L2 = {geometry[1]:.6g} m <= "
            f"L1 + |e| = {geometry[0] + abs(geometry[2]):.6g} m"
        )
    _, _, c1, s1, omega = time_grid(float(rpm), int(samples), float(duration))
    shape = (len(sc.RESPONSES), int(samples), 9)
    Y9 = np.zeros(shape)
    Y = np.zeros(shape[:2] + (12,))
    if not derivatives:
        kernels.regressor(geometry, c1, s1, omega, float(g), Y9)
        Y[..., :9] = Y9
        return Y
    dY9 = np.zeros((3, *shape))
    kernels.regressor_derivatives(geometry, c1, s1, omega, float(g), Y9, dY9)
    dY = np.zeros((4, *Y.shape))
    Y[..., :9], dY[:3, ..., :9] = Y9, dY9
    return Y, dY


def certificate(design, case_indices, scale, bounds, grid, time_limit=10.0) -> dict:
    """As :func:`fourbar.certificate.certificate` for a slider-crank design (12,) in
    its bounds (12, 2): ``bound_percent`` B (no crank and rod mass distribution in the
    bounds at this geometry reduces every objective by more), ``design_percent`` D,
    ``gap_points`` B - D."""
    x = np.asarray(design, dtype=np.float64)
    idx, s = np.asarray(case_indices), np.asarray(scale, dtype=np.float64)
    F = sc.objectives(x, **grid)[idx]
    if not np.all(np.isfinite(F)):
        raise BalancingError("the design is not physical or cannot reach the guide: no certificate")
    D = 100.0 * (1.0 - float(np.max(F / s)))
    inner = solve_mass_distribution(
        embed(x)[:4], idx, s, embed_bounds(bounds), regressor=embedded_regressor, time_limit=time_limit, **grid
    )
    B = 100.0 * (1.0 - inner.bound)
    if D > B + BOUND_TOLERANCE_POINTS:
        raise BalancingError(
            f"the relaxation's bound ({B:.6f} %) is below the design's own reduction "
            f"({D:.6f} %): not accurate enough to certify"
        )
    B = max(B, D)
    return {
        "geometry": {n: float(v) for n, v in zip(("L1", "L2", "e"), x[:3])},
        "bound_percent": B,
        "design_percent": D,
        "gap_points": B - D,
        "best_design": dict(zip(sc.DESIGN_VARIABLES, map(float, unembed(inner.design)))),
    }


def search_geometry(
    case_indices, scale, bounds, grid, *, original, seed=1, evaluations=600, restarts=8, time_limit=10.0
):
    """The certified method on the slider-crank: L-BFGS-B over (L1, L2, e) with the
    globally optimal crank and rod mass distribution at each geometry
    (:func:`fourbar.length_search.search_lengths`).  Returns (best design (12,), its
    balanced value, the search result)."""
    try:
        found = search_lengths(
            case_indices,
            scale,
            embed_bounds(bounds),
            seed=seed,
            evaluations=evaluations,
            restarts=restarts,
            original_lengths=embed(original)[:4],
            regressor=embedded_regressor,
            time_limit=time_limit,
            **grid,
        )
    except UnassemblableLengths as e:
        raise BalancingError(str(e)) from None
    return unembed(found.design), found.value, found
