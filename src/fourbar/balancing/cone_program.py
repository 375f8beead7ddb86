"""The cone program of the mass distribution at fixed geometry, built once per shape and reused.

One cvxpy problem per (number of objectives, mass box, mode), with Parameters (DPP) for
everything that changes between solves: only Y's factors, the weights, the caps and the
J_max rows. Not thread-safe (one cached problem per process is shared); processes are fine.
"""

from __future__ import annotations

import functools
import warnings
from typing import Any

import numpy as np

from .errors import NoFeasibleMassDistribution, SolverFailure
from .layout import MassBox

__all__ = ["Conic", "conic_program"]

#: Clarabel's stopping tolerances, tried in turn: tighter than its defaults, so that the
#: bound is good to about 1e-10 in normalised units (1e-8 percentage points; Clarabel
#: often ends such solves "almost solved", cvxpy's optimal_inaccurate, which is
#: accepted), then its defaults (1e-8) when it cannot get there.
_TOLERANCES: tuple[dict[str, float], ...] = ({"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}, {})


class Conic:
    """One cached DPP problem in z = phi / scales: cvxpy Parameters for everything that varies.

    ``R[j]`` (P, P): the triangular factor of objective j's normalised regressor
    (||A_j z|| = ||R_j z||, so the cones have P + 1 entries, not samples + 1); ``lin``
    (n, 3): per turning link the row (a_u, a_v, a_m) of a_u u + a_v v + a_m m >= I - J_max,
    which is the valid cut I <= J_max + d_max^2 m when released, a tangent plane in the
    CCP (a translating link's row is unused); ``weights`` and ``caps`` (k,) when the mode
    has them. ``offsets[p]`` is link p's first column in phi.

    With ``fixed`` (fixed parts on the links: every response is Y (phi + phi_fixed)), each
    cone is ||R_j z + r_j|| with (R_j, r_j) the factor (P + 1, P + 1) of [A_j | c_j],
    c_j the fixed parts' share; ``r[j]`` holds r_j.

    With ``peak`` (one flag per objective: a magnitude, or one response) objective j is
    the peak over the ``samples``: ``R[j]`` (samples, P) and ``r[j]`` (samples,) are its
    (first component's) rows and constant themselves, ``Rb[j]``, ``rb[j]`` a magnitude's
    second component, and s_j >= |R_j z + r_j| row by row (or >= each sample's 2-norm):
    a peak is no norm of a factor. A solve's multipliers are then (per objective (k,),
    per row: (samples,) each, signed by its side for a response), for the envelope gradient.
    """

    def __init__(self, k, box: MassBox, weighted: bool, capped: bool, fixed: bool = False, peak=None, samples=0):
        import cvxpy as cp

        self.box, self.S, self.peak = box, box.scales(), peak
        self.offsets = tuple(int(o) for o in np.cumsum([0] + [4 if t else 1 for t in box.turns])[:-1])
        n, P = len(box.turns), len(self.S)
        self.z, s = cp.Variable(P), cp.Variable(k)
        self.r: list | None
        self.cones: list[Any]  # a cone per objective; in the peak mode a tuple of row constraints
        if peak is not None:
            self.R = [cp.Parameter((samples, P)) for _ in range(k)]
            self.r = [cp.Parameter(samples) for _ in range(k)]
            self.Rb = [cp.Parameter((samples, P)) if two else None for two in peak]
            self.rb = [cp.Parameter(samples) if two else None for two in peak]
            self.cones = []
            for j in range(k):
                x = self.R[j] @ self.z + self.r[j]
                Rb, rb = self.Rb[j], self.rb[j]
                if Rb is None or rb is None:
                    self.cones.append((x <= s[j], -x <= s[j]))
                else:
                    self.cones.append((cp.SOC(cp.hstack([s[j]] * samples), cp.vstack([x, Rb @ self.z + rb]), axis=0),))
        elif fixed:
            self.R = [cp.Parameter((P + 1, P)) for _ in range(k)]
            self.r = [cp.Parameter(P + 1) for _ in range(k)]
            self.cones = [cp.SOC(s[j], self.R[j] @ self.z + self.r[j]) for j in range(k)]
        else:
            self.R = [cp.Parameter((P, P)) for _ in range(k)]
            self.r = None
            self.cones = [cp.SOC(s[j], self.R[j] @ self.z) for j in range(k)]
        self.lin = cp.Parameter((n, 3))
        cons: list[Any] = [c for cone in self.cones for c in cone] if peak is not None else list(self.cones)
        cons += self._box_constraints(cp)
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

    @property
    def turning(self) -> tuple[int, ...]:
        """The links that turn (those with the J_max constraint)."""
        return tuple(p for p, t in enumerate(self.box.turns) if t)

    def _box_constraints(self, cp):
        b, S, z, out = self.box, self.S, self.z, []
        for p, k in enumerate(self.offsets):
            if not b.turns[p]:
                m = S[k] * z[k]
                out += [m >= b.m_lo[p], m <= b.m_hi[p]]
                continue
            m, u, v, inertia = (S[k + i] * z[k + i] for i in range(4))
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

    def release(self, links=None):
        """Put the J_max rows of ``links`` (default: every turning link) back to the valid cut."""
        n = len(self.box.turns)
        lin = np.array(self.lin.value) if self.lin.value is not None else np.zeros((n, 3))
        for p in self.turning if links is None else links:
            lin[p] = (0.0, 0.0, self.box.d_max[p] ** 2)
        self.lin.value = lin

    def tangent(self, p, phi):
        """Replace link p's row by the tangent plane of (u^2 + v^2)/m at ``phi`` (P,)."""
        k = self.offsets[p]
        m, u, v = phi[k], phi[k + 1], phi[k + 2]
        lin = np.array(self.lin.value)
        lin[p] = (2 * u / m, 2 * v / m, -(u * u + v * v) / (m * m))
        self.lin.value = lin

    def solve(self, time_limit):
        """(phi (P,), optimal value, multipliers (k,)); raise BalancingError on failure.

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
                return self.S * self.z.value, float(self.problem.value), self._duals()
            failure = f"the conic solver (Clarabel) stopped with status {status!r} (time limit {time_limit:g} s)"
            if status == cp.USER_LIMIT:
                break
        raise SolverFailure(failure)

    def _duals(self) -> Any:
        """Each objective's multiplier (k,); in the peak mode (multipliers (k,), each row's
        (samples,) per objective), so that the rows travel with the solution they belong to."""
        if self.peak is None:
            return np.array([float(np.ravel(c.dual_value[0])[0]) for c in self.cones])
        rows = []
        for cone in self.cones:
            if len(cone) == 2:  # x <= s and -x <= s: the side that binds gives the sign
                rows.append(np.asarray(cone[0].dual_value) - np.asarray(cone[1].dual_value))
            else:
                rows.append(np.ravel(np.asarray(cone[0].dual_value[0], dtype=np.float64)))
        return np.array([float(np.sum(np.abs(w))) for w in rows]), rows

    def set_objectives(self, A, c=None):
        """Objective j's normalised regressor ``A[j]`` (samples, P) and, with fixed parts,
        its constant ``c[j]`` (samples,): the cones' factors. In the peak mode ``A[j]``
        (2 samples, P) and ``c[j]`` (2 samples,) are the stacked rows themselves (a
        response's over zeros, a magnitude's two components)."""
        if self.peak is not None:
            for j in range(len(self.R)):
                half = A[j].shape[0] // 2
                const = np.zeros(A[j].shape[0]) if c is None else c[j]
                self.R[j].value, self.r[j].value = A[j][:half], const[:half]
                Rb, rb = self.Rb[j], self.rb[j]
                if Rb is not None and rb is not None:
                    Rb.value, rb.value = A[j][half:], const[half:]
            return
        for j in range(len(self.R)):
            if self.r is None:
                self.R[j].value = np.linalg.qr(A[j], mode="r")
            else:
                R = np.linalg.qr(np.column_stack([A[j], c[j]]), mode="r")
                self.R[j].value, self.r[j].value = R[:, :-1], R[:, -1]


@functools.lru_cache(maxsize=32)
def conic_program(k, box: MassBox, weighted: bool, capped: bool, fixed: bool = False, peak=None, samples=0) -> Conic:
    """The cached :class:`Conic` of ``k`` objectives over ``box`` (``fixed``: with the fixed
    parts' constant; ``peak``: per objective whether it is a magnitude, over ``samples``)."""
    return Conic(k, box, weighted, capped, fixed, peak, samples)
