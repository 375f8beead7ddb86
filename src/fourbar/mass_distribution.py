"""The globally optimal mass distribution at fixed link lengths: a second-order cone program.

At fixed lengths L1..L4 (and crank speed) every response is linear in the 12 inertial
parameters ``phi = (m_p, u_p, v_p, I_p)``, p = 1, 2, 3, with u_p = m_p d_p cos(alpha_p),
v_p = m_p d_p sin(alpha_p) and I_p = J_p + m_p d_p^2 (kg, kg m, kg m, kg m^2), so
``f_j(t_i) = Y_j(t_i; L) phi`` and each objective F_j = ||Y_j phi||_2 / 200 is convex in phi.
The bounds of the design box become, per link:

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
the optimum (docs/balancing.md).

Only box bounds with alpha_p over the full circle [-pi, pi] and d_min = 0 are
handled; other boxes (a restricted angle or d_min > 0 make the set non-convex) are
refused with :class:`BalancingError`.

Problems are built once per (number of objectives, bounds, mode) with cvxpy
Parameters (DPP) and reused: only Y changes between solves. Not thread-safe (one
cached problem per process is shared); processes are fine.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np

from .design import DESIGN_VARIABLES, InfeasibleDesign
from .grid import G
from .jmax import enforce_jmax
from .linkages.fourbar.regressor import inertial_parameters, regressor

__all__ = [
    "BalancingError",
    "UnassemblableLengths",
    "NoFeasibleMassDistribution",
    "SolverFailure",
    "MassBox",
    "InnerResult",
    "solve_mass_distribution",
    "design_from_parameters",
]

#: A gap below this (normalised objective units, 1e-6 = 1e-4 percentage points) counts as closed.
GAP_TOL = 1e-6
#: Clarabel's stopping tolerances, tried in turn: tighter than its defaults, so that the
#: bound is good to about 1e-10 in normalised units (1e-8 percentage points; Clarabel
#: often ends such solves "almost solved", cvxpy's optimal_inaccurate, which is
#: accepted), then its defaults (1e-8) when it cannot get there.
_TOLERANCES: tuple[dict[str, float], ...] = ({"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}, {})


class BalancingError(ValueError):
    """The convex balancing problem cannot be solved; the message is one line for the user."""


class UnassemblableLengths(BalancingError):
    """The link lengths cannot be assembled over the whole revolution."""


class NoFeasibleMassDistribution(BalancingError):
    """No mass distribution inside the bounds meets the constraints."""


class SolverFailure(BalancingError):
    """The conic solver failed or ran out of time."""


def _index(name):
    return DESIGN_VARIABLES.index(name)


@dataclass(frozen=True)
class MassBox:
    """The mass-distribution part of a design box, per link p = 1, 2, 3 (arrays of shape (3,)).

    ``m_lo, m_hi`` kg; ``J_lo, J_hi`` kg m^2 (centroidal); ``d_max`` m.
    """

    m_lo: tuple
    m_hi: tuple
    J_lo: tuple
    J_hi: tuple
    d_max: tuple

    @classmethod
    def from_bounds(cls, bounds) -> MassBox:
        """From a (16, 2) box of [low, high]; refuse what the convex problem cannot represent."""
        b = np.asarray(bounds, dtype=np.float64)
        if b.shape != (16, 2) or not np.all(np.isfinite(b)):
            raise BalancingError(f"bounds must be a finite (16, 2) array, got shape {b.shape}")
        rows = {}
        for key in ("alpha", "m", "J", "d"):
            rows[key] = b[[_index(f"{key}{p}") for p in (1, 2, 3)]]
        for p, (lo, hi) in enumerate(rows["alpha"], 1):
            if lo > -math.pi + 1e-9 or hi < math.pi - 1e-9:
                raise BalancingError(
                    f"alpha{p} bounds [{lo:g}, {hi:g}] restrict the angle: the convex balancing "
                    "problem needs alpha over the full circle [-pi, pi]"
                )
        for p, (lo, _) in enumerate(rows["d"], 1):
            if lo > 0:
                raise BalancingError(f"d{p} bounds start at {lo:g} m > 0: the convex balancing problem needs d_min = 0")
        for key in ("m", "J", "d"):
            for p, (lo, hi) in enumerate(rows[key], 1):
                if lo > hi:
                    raise NoFeasibleMassDistribution(f"{key}{p} bounds are empty: [{lo:g}, {hi:g}]")
                if key != "d" and not lo > 0:
                    raise NoFeasibleMassDistribution(
                        f"{key}{p} bounds [{lo:g}, {hi:g}] admit non-physical values: the low bound must be positive"
                    )
        m, J, d = rows["m"], rows["J"], rows["d"]
        return cls(tuple(m[:, 0]), tuple(m[:, 1]), tuple(J[:, 0]), tuple(J[:, 1]), tuple(d[:, 1]))

    def scales(self) -> np.ndarray:
        """Scale of each inertial parameter (12,): the solver works on phi / scale (order 1)."""
        s = []
        for p in range(3):
            mu = self.m_hi[p] * max(self.d_max[p], 1e-3)
            s += [self.m_hi[p], mu, mu, self.J_hi[p] + self.m_hi[p] * self.d_max[p] ** 2]
        return np.array(s)


def design_from_parameters(lengths, phi, bounds=None) -> np.ndarray:
    """The 16 design variables of ``lengths`` (4,) m and ``phi`` (12,).

    With ``bounds`` (16, 2), each variable is clipped into its box (this removes the
    solver's round-off, about 1e-9 relative; callers re-evaluate the clipped design).
    """
    m, u, v, inertia = np.asarray(phi, dtype=np.float64).reshape(3, 4).T
    d = np.hypot(u, v) / m
    x = np.concatenate([np.asarray(lengths, dtype=np.float64), np.arctan2(v, u), m, inertia - m * d * d, d])
    if bounds is not None:
        b = np.asarray(bounds, dtype=np.float64)
        x[4:] = np.clip(x[4:], b[4:, 0], b[4:, 1])
    return x


@dataclass
class InnerResult:
    """Solution of the inner problem at fixed lengths.

    Attributes
    ----------
    design : ndarray (16,)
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
    gradient : ndarray (4,) or None
        d(value)/dL_k, 1/m, by the envelope theorem, when asked for.
    phi, relaxed_phi : ndarray (12,)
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


class _Conic:
    """One cached DPP problem in z = phi / scales: cvxpy Parameters for everything that varies.

    ``R[j]`` (12, 12): the triangular factor of objective j's normalised regressor
    (||A_j z|| = ||R_j z||, so the cones have 13 entries, not 202); ``lin`` (3, 3): per
    link the row (a_u, a_v, a_m) of a_u u + a_v v + a_m m >= I - J_max, which is the
    valid cut I <= J_max + d_max^2 m when released, a tangent plane in the CCP;
    ``weights`` and ``caps`` (k,) when the mode has them.
    """

    def __init__(self, k, box: MassBox, weighted: bool, capped: bool):
        import cvxpy as cp

        self.box, self.S = box, box.scales()
        self.z, s = cp.Variable(12), cp.Variable(k)
        self.R = [cp.Parameter((12, 12)) for _ in range(k)]
        self.cones = [cp.SOC(s[j], self.R[j] @ self.z) for j in range(k)]
        self.lin = cp.Parameter((3, 3))
        cons = list(self.cones) + self._box_constraints(cp)
        self.weights = cp.Parameter(k, nonneg=True) if weighted else None
        self.caps = cp.Parameter(k, nonneg=True) if capped else None
        if capped:
            cons.append(s <= self.caps)
        if weighted:
            goal = self.weights @ s
        else:
            t = cp.Variable()
            cons.append(s <= t)
            goal = t
        self.problem = cp.Problem(cp.Minimize(goal), cons)
        self.release()

    def _box_constraints(self, cp):
        b, S, z, out = self.box, self.S, self.z, []
        for p in range(3):
            m, u, v, inertia = (S[4 * p + i] * z[4 * p + i] for i in range(4))
            uv = cp.hstack([u, v])
            out += [
                m >= b.m_lo[p],
                m <= b.m_hi[p],
                cp.SOC(b.d_max[p] * m, uv),
                cp.quad_over_lin(uv, m) <= inertia - b.J_lo[p],
                inertia <= b.J_hi[p] + b.d_max[p] ** 2 * m,
                self.lin[p, 0] * u + self.lin[p, 1] * v + self.lin[p, 2] * m >= inertia - b.J_hi[p],
            ]
        return out

    def release(self, links=(0, 1, 2)):
        """Put the J_max rows of ``links`` back to the valid cut (the relaxation)."""
        lin = np.array(self.lin.value) if self.lin.value is not None else np.zeros((3, 3))
        for p in links:
            lin[p] = (0.0, 0.0, self.box.d_max[p] ** 2)
        self.lin.value = lin

    def tangent(self, p, phi):
        """Replace link p's row by the tangent plane of (u^2 + v^2)/m at ``phi`` (12,)."""
        m, u, v = phi[4 * p], phi[4 * p + 1], phi[4 * p + 2]
        lin = np.array(self.lin.value)
        lin[p] = (2 * u / m, 2 * v / m, -(u * u + v * v) / (m * m))
        self.lin.value = lin

    def solve(self, time_limit):
        """(phi (12,), optimal value, multipliers (k,)); raise BalancingError on failure.

        Tight tolerances first; when Clarabel cannot reach them (numerical error,
        insufficient progress) once more with its defaults (1e-8).
        """
        import cvxpy as cp

        for tolerances in _TOLERANCES:
            try:
                with warnings.catch_warnings():  # "inaccurate": accepted, see _TOLERANCES
                    warnings.simplefilter("ignore", UserWarning)
                    # warm_start=False: a fresh Clarabel each time (cvxpy would otherwise reuse
                    # the previous solver and its settings), so a result depends on its data only
                    self.problem.solve(solver=cp.CLARABEL, warm_start=False, time_limit=float(time_limit), **tolerances)
            except cp.SolverError as e:
                failure = f"the conic solver (Clarabel) failed: {str(e).splitlines()[0]}"
                continue
            status = self.problem.status
            if status in (cp.INFEASIBLE, cp.INFEASIBLE_INACCURATE):
                raise NoFeasibleMassDistribution(
                    "no mass distribution inside the bounds meets the constraints at these lengths"
                )
            if status in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
                duals = np.array([float(np.ravel(c.dual_value[0])[0]) for c in self.cones])
                return self.S * self.z.value, float(self.problem.value), duals
            failure = f"the conic solver (Clarabel) stopped with status {status!r} (time limit {time_limit:g} s)"
            if status == cp.USER_LIMIT:
                break
        raise SolverFailure(failure)


@functools.lru_cache(maxsize=32)
def _conic(k, box: MassBox, weighted: bool, capped: bool) -> _Conic:
    return _Conic(k, box, weighted, capped)


def default_regressor():
    """:func:`fourbar.regressor` (the generated kernels of Y and dY/dL)."""
    return regressor


def _regress(regressor, lengths, grid, derivatives):
    reg = regressor if regressor is not None else default_regressor()
    try:
        return reg(np.asarray(lengths, dtype=np.float64), derivatives=derivatives, **grid)
    except InfeasibleDesign as e:
        L = ", ".join(f"{v:.6g}" for v in np.asarray(lengths, dtype=float))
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


def _scorer(A, S, weights, caps):
    """The scalar objective of phi (12,) from the normalised regressors A (k, samples, 12)."""

    def score(phi):
        values = np.linalg.norm(A @ (phi / S), axis=1)
        if caps is not None and np.any(values > np.asarray(caps) + 1e-9):
            return math.inf
        return float(values.max() if weights is None else np.asarray(weights) @ values)

    return score


def _gradient(Y, dY, idx, S, sc, delta, z, duals):
    """Envelope theorem: d(value)/dL_k = sum_j lambda_j d||A_j(L) z*|| / dL_k, shape (4,)."""
    A = Y[idx] @ (S * z) / (delta * sc[:, None])  # (k, samples)
    dA = dY[:, idx] @ (S * z) / (delta * sc[None, :, None])  # (4, k, samples)
    norms = np.linalg.norm(A, axis=1)
    safe = np.where(norms > 0, norms, 1.0)
    dnorm = np.einsum("js,kjs->kj", A, dA) / safe  # (4, k)
    return dnorm @ duals


def solve_mass_distribution(
    lengths,
    case_indices,
    scale,
    bounds,
    *,
    weights=None,
    caps=None,
    rpm=300.0,
    samples=201,
    duration=0.2,
    g=G,
    regressor=None,
    gradient=False,
    time_limit=10.0,
) -> InnerResult:
    """The globally optimal mass distribution at fixed lengths (see the module doc).

    Parameters
    ----------
    lengths : array_like (4,)
        L1..L4, m.
    case_indices : array_like of int (k,)
        Indices into :data:`fourbar.RESPONSES` of the case's objectives.
    scale : array_like (k,)
        F_j of the original design (N or N m): objectives are F_j / scale_j.
    bounds : array_like (16, 2)
        The design box; only the alpha, m, J and d rows are used.
    weights : array_like (k,) or None
        None: the balanced objective max_j F_j / scale_j (Chebyshev). Otherwise
        sum_j w_j F_j / scale_j (w >= 0; a unit vector gives an epsilon-constraint problem).
    caps : array_like (k,) or None
        Constraints F_j / scale_j <= caps_j (epsilon-constraints; a large value = no cap).
    rpm, samples, duration, g
        The time grid and gravity, as in :func:`fourbar.responses`.
    regressor : callable or None
        ``regressor(lengths, *, rpm, samples, duration, g, derivatives)`` -> Y (12,
        samples, 12) or (Y, dY (4, 12, samples, 12)); default ``fourbar.regressor``.
    gradient : bool
        Also return d(value)/dL (4,), 1/m (envelope theorem).
    time_limit : float
        Seconds per conic solve.

    Raises
    ------
    UnassemblableLengths, NoFeasibleMassDistribution, SolverFailure, BalancingError
    """
    box = MassBox.from_bounds(bounds)
    idx, sc = _check_case(case_indices, scale, weights, caps)
    grid = {"rpm": float(rpm), "samples": int(samples), "duration": float(duration), "g": float(g)}
    reg = _regress(regressor, lengths, grid, gradient)
    Y, dY = reg if gradient else (reg, None)
    conic = _conic(len(idx), box, weights is not None, caps is not None)
    S, delta = conic.S, samples - 1
    A = Y[idx] * S / (delta * sc[:, None, None])
    for j in range(len(idx)):
        conic.R[j].value = np.linalg.qr(A[j], mode="r")
    if weights is not None:
        assert conic.weights is not None  # built with weights: the same key of the cache
        conic.weights.value = np.asarray(weights, dtype=np.float64)
    if caps is not None:
        assert conic.caps is not None
        conic.caps.value = np.minimum(np.asarray(caps, dtype=np.float64), 1e6)
    conic.release()  # a CCP stopped by an error or Ctrl-C may have left tangent rows
    relaxed, bound, duals = conic.solve(time_limit)
    phi, _, duals, iterations = enforce_jmax(conic, relaxed, bound, duals, time_limit, _scorer(A, S, weights, caps))
    design = design_from_parameters(lengths, phi, bounds)
    # The returned design's own objectives (after clipping), from the regressor: equal to
    # fourbar.objectives(design) to round-off for the symbolic or numerical regressor.
    values = np.linalg.norm(Y[idx] @ inertial_parameters(design), axis=1) / (delta * sc)
    value = float(values.max() if weights is None else np.asarray(weights) @ values)
    gap = value - bound
    grad = _gradient(Y, dY, idx, S, sc, delta, phi / S, duals) if gradient else None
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
