"""The cone program of the counterweights: their best moments for a case at the mechanism's
lengths (:func:`solve_counterweights`), over the ideal sets IDEAL_p (one program, no
relaxation) or over pairs of discs on arms (a box of disc masses and arm lengths at a time, for the branch and
bound of :mod:`.branch_and_bound`; the package's doc)."""

from __future__ import annotations

import functools
import warnings
from dataclasses import dataclass

import numpy as np

from ... import objective_sets
from ..errors import BalancingError, EmptyRegion, SolverFailure
from .branch_and_bound import best_pairs
from .pair_region import PairRegion
from .parts import disc_arm_parts, parts_moments
from .spec import CounterweightSpec, counterweight_spec

_TOLERANCES = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}


def _scales(spec: CounterweightSpec) -> np.ndarray:
    """Scale of each added moment (12,): the solver works on dphi / scale (order 1)."""
    s = []
    for p in range(3):
        m, r = max(spec.max_mass[p], 1e-6), max(spec.radius[p], 1e-3)
        s += [m, m * r, m * r, m * r * r]
    return np.array(s)


class _Program:
    """One cached DPP problem in z = dphi / scales; ``P[j]`` (12, 12) and ``b[j]`` (12,)
    are objective j's triangular factor (times the scales) and its value at dphi = 0.

    With ``peak`` (one flag per objective: a magnitude's two components, or one
    response) objective j is max_i |f_j(t_i)| over the ``samples`` instead: ``P[j]``
    (samples, 12) and ``b[j]`` (samples,) its rows themselves (a peak is no norm of a
    factor), and ``Q[j]``, ``c[j]`` a magnitude's second component; the value is then
    the least s_j >= |P_j z + b_j| row by row (or >= the rows' 2-norms with Q_j, c_j): a
    linear program, or one cone of three entries per sample.

    Over the pairs of discs on arms (``ideal=False``) each link's region is the
    relaxation of :class:`.pair_region.PairRegion` over a box of disc masses and arm
    lengths (:meth:`set_box`; exact on a box of one point), its box a Parameter, so the
    branch and bound (:mod:`.branch_and_bound`) re-solves one compiled problem."""

    def __init__(self, k, spec: CounterweightSpec, ideal: bool, weighted: bool, peak=None, samples=0):
        import cvxpy as cp

        self.spec, self.peak = spec, peak
        self.S = _scales(spec)
        self.z, s = cp.Variable(12), cp.Variable(k)
        self.region: PairRegion | None = None
        cons: list
        if peak is None:
            self.P = [cp.Parameter((12, 12)) for _ in range(k)]
            self.b = [cp.Parameter(12) for _ in range(k)]
            cons = [cp.SOC(s[j], self.P[j] @ self.z + self.b[j]) for j in range(k)]
        else:
            self.P = [cp.Parameter((samples, 12)) for _ in range(k)]
            self.b = [cp.Parameter(samples) for _ in range(k)]
            self.Q = [cp.Parameter((samples, 12)) if two else None for two in peak]
            self.c = [cp.Parameter(samples) if two else None for two in peak]
            cons = []
            for j in range(k):
                x = self.P[j] @ self.z + self.b[j]
                if self.Q[j] is None:
                    cons += [x <= s[j], -x <= s[j]]
                else:
                    y = self.Q[j] @ self.z + self.c[j]
                    cons.append(cp.SOC(cp.hstack([s[j]] * samples), cp.vstack([x, y]), axis=0))
        cons += self._regions(cp, spec, ideal)
        self.weights = cp.Parameter(k, nonneg=True) if weighted else None
        self.refine = None
        if weighted:
            self.problem = cp.Problem(cp.Minimize(self.weights @ s), cons)
        else:
            t = cp.Variable()
            self.problem = cp.Problem(cp.Minimize(t), cons + [s <= t])
            # among the Chebyshev optima, the least sum: a Pareto-optimal one (the max alone
            # leaves the others free, e.g. in Case 1 where the max cannot move at all)
            self.cap = cp.Parameter(nonneg=True)
            self.refine = cp.Problem(cp.Minimize(cp.sum(s)), cons + [s <= self.cap])

    def _regions(self, cp, spec, ideal):
        out = []
        moments = [tuple(self.S[4 * p + i] * self.z[4 * p + i] for i in range(4)) for p in range(3)]
        for p in range(3):
            if p + 1 not in spec.links:
                out.append(self.z[4 * p : 4 * p + 4] == 0)
            elif ideal:
                m, u, v, inertia = moments[p]
                R, uv = spec.radius[p], cp.hstack([u, v])
                out += [m >= 0, m <= spec.max_mass[p], cp.quad_over_lin(uv, m) <= inertia, inertia <= R * R * m]
        if not ideal:
            self.region = PairRegion(cp, spec, moments)
            out += self.region.constraints
        return out

    def set_box(self, box) -> None:
        """The pairs' box (m_lo, m_hi, r_lo, r_hi), each (3,) kg or m (:class:`.pair_region.PairRegion`)."""
        assert self.region is not None  # a program over the pairs
        self.region.set_box(*box)

    def solve(self, time_limit, refine=True):
        """(dphi (12,), optimal value); balanced (and ``refine``): then the least sum among the optima."""
        value = _solve(self.problem, time_limit)
        first = self.S * self.z.value
        if self.refine is not None and refine:
            self.cap.value = value + _REFINE_SLACK
            try:
                _solve(self.refine, time_limit)
            except SolverFailure:  # only a tie-break: the Chebyshev optimum itself stands
                return first, value
            return self.S * self.z.value, value
        return first, value

    def objectives_at(self, dphi) -> np.ndarray:
        """The normalised objectives (k,) at the added moments ``dphi`` (12,), from the
        program's own rows (no solve): what its value would be there."""
        z = np.asarray(dphi, dtype=np.float64) / self.S
        out = []
        for j, (P, b) in enumerate(zip(self.P, self.b)):
            x = P.value @ z + b.value
            Q = None if self.peak is None else self.Q[j]
            if self.peak is None:
                out.append(float(np.linalg.norm(x)))  # a cone: the factor's norm
            elif Q is None:
                out.append(float(np.max(np.abs(x))))  # the peak of one response
            else:
                c = self.c[j]
                assert c is not None  # a magnitude has both components' rows
                out.append(float(np.max(np.hypot(x, Q.value @ z + c.value))))  # a magnitude's peak
        return np.array(out)

    def value_at(self, dphi) -> float:
        """The program's objective (max, or the weighted sum) at ``dphi`` (12,)."""
        v = self.objectives_at(dphi)
        return float(self.weights.value @ v) if self.weights is not None else float(v.max())


#: Slack of the balanced optimum allowed to the second stage (normalised units, 1e-7 points).
_REFINE_SLACK = 1e-9


#: Tolerances of the one retry when Clarabel fails at :data:`_TOLERANCES`: its
#: round-off is about 1e-9, and the Case-3 program on B1 failed at 1e-10 and 3e-10
#: for a change of one of its scale factors F0 in the last bit.
_RETRY_TOLERANCES = {"tol_gap_abs": 1e-9, "tol_gap_rel": 1e-9, "tol_feas": 1e-9}


def _solve(problem, time_limit) -> float:
    import cvxpy as cp

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            try:
                problem.solve(solver=cp.CLARABEL, warm_start=False, time_limit=float(time_limit), **_TOLERANCES)
            except cp.SolverError:
                problem.solve(solver=cp.CLARABEL, warm_start=False, time_limit=float(time_limit), **_RETRY_TOLERANCES)
    except cp.SolverError as e:
        raise SolverFailure(f"the conic solver (Clarabel) failed: {str(e).splitlines()[0]}") from None
    if problem.status == cp.INFEASIBLE:
        raise EmptyRegion("no counterweight in this region (the solver proved it infeasible)")
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise SolverFailure(f"the conic solver (Clarabel) stopped with status {problem.status!r}")
    return float(problem.value)


@functools.lru_cache(maxsize=32)
def _program(k, spec, ideal, weighted, peak=None, samples=0) -> _Program:
    return _Program(k, spec, ideal, weighted, peak, samples)


@dataclass
class CounterweightResult:
    """The best counterweights of a case at the mechanism's lengths.

    Attributes
    ----------
    design : ndarray (16,)
        The original design with the counterweights' moments added (SI units).
    added : ndarray (3, 4)
        Per link (dm, du, dv, dI): kg, kg m, kg m, kg m^2 (u along the link line, I about
        the base joint). With ``ideal=False`` these are the moments of ``parts`` exactly.
    values : ndarray (k,)
        F_j(design) / F_j(original) of the case's objectives.
    value : float
        max(values) (balanced) or weights @ values.
    bound : float
        No counterweight in the modelled sets does better: the cone program's optimum
        (``ideal``), or the branch and bound's least lower bound over every pair on arms
        in the regions (:mod:`.branch_and_bound`; ``value - bound`` its gap).
    reduction_percent : dict
        100 (1 - values_j) by objective name.
    parts : dict
        Per link "1", "2", "3" with mass: its two discs on arms (:func:`.parts.disc_arm_parts`,
        ``ideal=False``).
    """

    design: np.ndarray
    added: np.ndarray
    values: np.ndarray
    value: float
    bound: float
    reduction_percent: dict
    parts: dict
    ideal: bool
    solver_value: float = float("nan")  # the cone program's value at the reported design
    boxes: int | None = None  # boxes the branch and bound solved (pairs on arms)
    failed_solves: int = 0  # its cone programs the solver could not finish (the bound stays valid)


def case_objectives(case):
    """(names, indices) of a case number or of a tuple of objective names (responses and
    resultant magnitudes: :mod:`fourbar.objective_sets`); indices into the extended vector."""
    from ...experiments.cases import case_indices, case_names

    return list(case_names(case)), case_indices(case)


def solve_counterweights(
    mech, case, *, balanced=True, weights=None, spec=None, ideal=False, layout=None, time_limit=10.0, norm="paper"
) -> CounterweightResult:
    """The globally best counterweights for ``case`` on ``mech`` (see the module doc).

    ``case``: 1, 2, 3 or a tuple of response names (e.g. ``("F_shx", "F_shy")``).

    ``balanced``: minimise max_j F_j/F_j0 (Chebyshev); otherwise ``weights`` (k,) >= 0
    (default: equal, 1/k each) on the normalised objectives. ``spec``: a
    :class:`CounterweightSpec` (default :func:`counterweight_spec` of ``mech``).
    ``ideal``: optimise over the exact moment sets of any distribution in the regions
    (the limit) instead of the pairs of discs on arms (what the parts realise).
    ``layout``: the :class:`fourbar.balancing.layout.InertialLayout` (default the
    mechanism's linkage's; e.g. one with another regressor). ``norm``: "paper" (F_j),
    "rms" or "peak" (max over the samples of |f|, a magnitude's of sqrt(X^2 + Y^2))
    (:mod:`fourbar.objective_sets`).
    Raises :class:`fourbar.balancing.BalancingError` subclasses.
    """
    spec = counterweight_spec(mech) if spec is None else spec
    names, idx = case_objectives(case)
    k, grid = len(idx), mech.grid
    if not balanced:
        weights = np.full(k, 1.0 / k) if weights is None else np.asarray(weights, dtype=np.float64)
        if weights.shape != (k,) or not np.all(np.isfinite(weights) & (weights >= 0)):
            raise BalancingError("weights must hold one non-negative finite value per objective")
    layout = mech.model.inertial_layout() if layout is None else layout
    magnitudes = objective_sets.has_magnitudes(idx, mech.model)
    if norm == "rms" or (norm == "paper" and magnitudes):  # rows: one period (rms), a magnitude's stacked
        layout = objective_sets.norm_layout(layout, mech.model, norm, magnitudes)
    objectives = (
        mech.model.objectives
        if norm == "paper" and not magnitudes
        else objective_sets.measure_function(mech.model, norm, magnitudes)
    )
    geometry = mech.original[list(layout.geometry)]
    phi0 = layout.parameters(mech.original)  # the bars'; the fixed parts add layout.fixed
    F0 = objectives(mech.original, **grid)[idx]
    Y = layout.regressor(np.asarray(geometry, dtype=np.float64), derivatives=False, **grid)
    delta = grid["samples"] - 1
    total = layout.total(mech.original)
    if norm == "peak":
        rows = objective_sets.component_rows(idx, mech.model)
        prog = _program(k, spec, bool(ideal), not balanced, tuple(len(r) == 2 for r in rows), Y.shape[1])
        for j, r in enumerate(rows):
            for A, (P, b) in zip((Y[i] / F0[j] for i in r), ((prog.P[j], prog.b[j]), (prog.Q[j], prog.c[j]))):
                assert P is not None and b is not None  # a second component only for a magnitude
                P.value, b.value = A * prog.S, A @ total
    else:
        prog = _program(k, spec, bool(ideal), not balanced)
        for j in range(k):
            R = np.linalg.qr(Y[idx[j]] / (delta * F0[j]), mode="r")
            prog.P[j].value, prog.b[j].value = R * prog.S, R @ total
    if not balanced:
        assert prog.weights is not None  # a weighted program has its weights parameter
        prog.weights.value = weights
    search = None
    if ideal:
        dphi, bound = prog.solve(time_limit)
        solver_value = bound
    else:  # the pairs' set is not convex in their mass: branch and bound, certified
        search = best_pairs(prog, spec, time_limit)
        dphi, solver_value, bound = search["dphi"], search["value"], search["bound"]
    added = dphi.reshape(3, 4).copy()
    # the solver's round-off: links without counterweights, or with less than 1e-9 M_p
    # (no part; its moments' ratios would be noise)
    added[
        [
            p - 1
            for p in (1, 2, 3)
            if p not in spec.links or not added[p - 1, 0] > 1e-9 * max(spec.max_mass[p - 1], 1e-12)
        ]
    ] = 0.0
    parts = {}
    if search is not None:  # the pairs of the solution's disc masses and arm lengths, which make its moments
        dm, r = search["pairs"]
        for p in spec.links:
            made = disc_arm_parts(spec, p, dm[p - 1], r[p - 1], added[p - 1, 1:3]) if added[p - 1, 0] > 0 else []
            if made:
                parts[str(p)] = made
            added[p - 1] = parts_moments(made)
    x = layout.design(geometry, phi0 + added.ravel())
    values = objectives(x, **grid)[idx] / F0
    value = float(values.max() if balanced else weights @ values)
    reductions = {n: 100.0 * (1.0 - float(v)) for n, v in zip(names, values)}
    return CounterweightResult(
        x,
        added,
        values,
        value,
        bound,
        reductions,
        parts,
        bool(ideal),
        solver_value,
        None if search is None else search["boxes"],
        0 if search is None else search["failed_solves"],
    )
