"""The cone program of the counterweights: their best moments for a case at the mechanism's
lengths (:func:`solve_counterweights`), over the ideal sets IDEAL_p (one program, no
relaxation) or over pairs of discs on arms (a box of disc masses and arm lengths at a time, for the branch and
bound of :mod:`.branch_and_bound`; the package's doc)."""

from __future__ import annotations

import dataclasses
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


def _scales(spec: CounterweightSpec, rotor_max: float = 0.0) -> np.ndarray:
    """Scale of each added moment (12,), then of the rotor's inertia when it has one
    (``rotor_max`` kg m^2): the solver works on dphi / scale (order 1)."""
    s = []
    for p in range(3):
        m, r = max(spec.max_mass[p], 1e-6), max(spec.radius[p], 1e-3)
        s += [m, m * r, m * r, m * r * r]
    return np.array(s + ([rotor_max] if rotor_max > 0 else []))


class _Program:
    """One cached DPP problem in z = dphi / scales; ``P[j]`` (n, n) and ``b[j]`` (n,)
    are objective j's triangular factor (times the scales) and its value at dphi = 0;
    n = 12, or 13 with a counter-rotor (``rotor_max`` > 0: its inertia J_r the last
    entry, in [0, rotor_max]: :mod:`fourbar.counter_rotor`).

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

    def __init__(self, k, spec: CounterweightSpec, ideal: bool, weighted: bool, peak=None, samples=0, rotor_max=0.0):
        import cvxpy as cp

        self.spec, self.peak = spec, peak
        self.S = _scales(spec, rotor_max)
        n = len(self.S)
        self.z, s = cp.Variable(n), cp.Variable(k)
        self.region: PairRegion | None = None
        cons: list
        if peak is None:
            self.P = [cp.Parameter((n, n)) for _ in range(k)]
            self.b = [cp.Parameter(n) for _ in range(k)]
            cons = [cp.SOC(s[j], self.P[j] @ self.z + self.b[j]) for j in range(k)]
        else:
            self.P = [cp.Parameter((samples, n)) for _ in range(k)]
            self.b = [cp.Parameter(samples) for _ in range(k)]
            self.Q = [cp.Parameter((samples, n)) if two else None for two in peak]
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
        if n > 12:  # the rotor's inertia, 0..rotor_max
            cons += [self.z[12] >= 0, self.z[12] <= 1]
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
        """(dphi (n,), optimal value); balanced (and ``refine``): then the least sum among the optima."""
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
        """The normalised objectives (k,) at the added moments ``dphi`` (n,), from the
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
        """The program's objective (max, or the weighted sum) at ``dphi`` (n,)."""
        v = self.objectives_at(dphi)
        return float(self.weights.value @ v) if self.weights is not None else float(v.max())


#: Slack of the balanced optimum allowed to the second stage (normalised units, 1e-7 points).
_REFINE_SLACK = 1e-9


#: Tolerances of the one retry when Clarabel fails at :data:`_TOLERANCES`: its
#: round-off is about 1e-9, and the Case-3 program on B1 failed at 1e-10 and 3e-10
#: for a change of one of its scale factors F0 in the last bit.
_RETRY_TOLERANCES = {"tol_gap_abs": 1e-9, "tol_gap_rel": 1e-9, "tol_feas": 1e-9}


#: Clarabel's statuses: solved (or to reduced accuracy) and proved empty; any other but
#: MaxTime is retried once at :data:`_RETRY_TOLERANCES` (cvxpy's SolverError did so).
_SOLVED, _EMPTY = ("Solved", "AlmostSolved"), ("PrimalInfeasible",)


def _clarabel(problem, options):
    """Clarabel on ``problem``'s data with its parameters applied (cvxpy's DPP map), without
    cvxpy's inversion of the solution (every dual, every variable: half the time of a
    branch-and-bound box). Returns (Clarabel's solution, the stuffed problem's variable
    offsets, the objective's constant)."""
    import cvxpy as cp

    data, chain, inverse = problem.get_problem_data(cp.CLARABEL)
    offsets = next(i for i in reversed(inverse) if hasattr(i, "var_offsets")).var_offsets
    for reduction, inv in zip(chain.reductions, inverse):
        if type(reduction).__name__ == "CvxAttr2Constr" and inv:  # a nonneg variable's stand-in
            offsets = {**offsets, **{old: offsets[new.id] for old, new in inv[0].items() if new.id in offsets}}
    raw = chain.solver.solve_via_data(data, False, False, options)
    return raw, offsets, float(inverse[-1].inverse_data.get("offset", 0.0))


def _solve(problem, time_limit) -> float:
    """Solve ``problem`` (its variables' values set) and return its optimal value.

    Raises :class:`EmptyRegion` when the solver proves it infeasible, :class:`SolverFailure`
    when it fails (after one retry at looser tolerances) or stops short."""
    import cvxpy as cp

    assert isinstance(problem.objective, cp.Minimize)  # Clarabel's obj_val is the minimum's
    options = {"time_limit": float(time_limit), **_TOLERANCES}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        raw, offsets, constant = _clarabel(problem, options)
        if str(raw.status) not in (*_SOLVED, *_EMPTY, "MaxTime"):  # as cvxpy's SolverError: once more
            raw, offsets, constant = _clarabel(problem, {**options, **_RETRY_TOLERANCES})
    status = str(raw.status)
    if status in _EMPTY:
        raise EmptyRegion("no counterweight in this region (the solver proved it infeasible)")
    if status not in (*_SOLVED, "MaxTime", "MaxIterations"):
        raise SolverFailure(f"the conic solver (Clarabel) failed: status {status}")
    if status not in _SOLVED:
        raise SolverFailure(f"the conic solver (Clarabel) stopped with status {status!r}")
    x = np.asarray(raw.x)
    for v in problem.variables():
        k = offsets[v.id]
        v.save_value(x[k : k + v.size].reshape(v.shape, order="F"))  # save_value: no sign check of round-off
    return float(raw.obj_val) + constant


@functools.lru_cache(maxsize=32)
def _program(k, spec, ideal, weighted, peak=None, samples=0, rotor_max=0.0) -> _Program:
    return _Program(k, spec, ideal, weighted, peak, samples, rotor_max)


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
    rotor_inertia: float | None = None  # a counter-rotor's J_r (kg m^2), when it has one
    rotor_fitted: bool = False  # the design has the rotor and its gear (else neither: it did not pay)


def case_objectives(case):
    """(names, indices) of a case number or of a tuple of objective names (responses and
    resultant magnitudes: :mod:`fourbar.objective_sets`); indices into the extended vector."""
    from ...experiments.cases import case_indices, case_names

    return list(case_names(case)), case_indices(case)


def solve_counterweights(
    mech,
    case,
    *,
    balanced=True,
    weights=None,
    spec=None,
    ideal=False,
    layout=None,
    time_limit=10.0,
    norm="paper",
    rotor=None,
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
    (:mod:`fourbar.objective_sets`). ``rotor``: a :class:`fourbar.counter_rotor.CounterRotor`
    whose inertia J_r in [0, max_inertia] is chosen in the same program (its J_r column is
    exact: one more variable), the rocker's gear a fixed part of the rocker; the objectives
    stay normalised by the original machine's, without rotor and gear.
    The rotor comes with its gear, which costs a little even at J_r = 0: the machine without
    both is a candidate too (its program solved when its ideal limit could beat the
    rotor's design, or when the rotor's best inertia is 0: J_r = 0 fits neither), the better
    one returned (``rotor_fitted``), the bound the least of both.
    Raises :class:`fourbar.balancing.BalancingError` subclasses.
    """
    options = dict(balanced=balanced, weights=weights, spec=spec, layout=layout, time_limit=time_limit, norm=norm)
    found = _one_program(mech, case, ideal=ideal, rotor=rotor, **options)
    if rotor is None:
        return found
    limit = _one_program(mech, case, ideal=True, rotor=None, **options)  # no rotor, no gear: its limit first
    # J_r = 0 is no rotor, so no gear either: the machine without both is then the answer
    plain = limit if ideal else None
    if not ideal and (limit.bound < found.value or not found.rotor_inertia):
        plain = _one_program(mech, case, ideal=False, rotor=None, **options)
    bound = min(found.bound, limit.bound if plain is None else plain.bound)
    if plain is not None and (plain.value < found.value or not found.rotor_inertia):
        return dataclasses.replace(plain, bound=bound, rotor_inertia=0.0)
    return dataclasses.replace(found, bound=bound, rotor_fitted=True)


def _one_program(mech, case, *, balanced, weights, spec, ideal, layout, time_limit, norm, rotor) -> CounterweightResult:
    """One program of :func:`solve_counterweights`: with ``rotor``, its gear always fitted."""
    hardware, model = mech, mech.model
    if rotor is not None:
        from ...counter_rotor import WithCounterRotor

        hardware = mech.replace(parts=(*mech.parts, rotor.rocker_gear()))
    spec = counterweight_spec(mech) if spec is None else spec
    names, idx = case_objectives(case)
    k, grid = len(idx), mech.grid
    if not balanced:
        weights = np.full(k, 1.0 / k) if weights is None else np.asarray(weights, dtype=np.float64)
        if weights.shape != (k,) or not np.all(np.isfinite(weights) & (weights >= 0)):
            raise BalancingError("weights must hold one non-negative finite value per objective")
    layout = hardware.model.inertial_layout() if layout is None else layout
    magnitudes = objective_sets.has_magnitudes(idx, model)

    def measure(m):
        if norm == "paper" and not magnitudes:
            return m.objectives
        return objective_sets.measure_function(m, norm, magnitudes)

    layouts = [layout]
    if rotor is not None:
        from ...counter_rotor import rotor_layout

        layouts.append(rotor_layout(layout, mech.original, rotor))
    if norm == "rms" or (norm == "paper" and magnitudes):  # rows: one period (rms), a magnitude's stacked
        layouts = [objective_sets.norm_layout(lay, model, norm, magnitudes) for lay in layouts]
    geometry = mech.original[list(layout.geometry)]
    phi0 = layout.parameters(mech.original)  # the bars'; the fixed parts add layout.fixed
    F0 = measure(model)(mech.original, **grid)[idx]
    g64 = np.asarray(geometry, dtype=np.float64)
    Y = np.concatenate([lay.regressor(g64, derivatives=False, **grid) for lay in layouts], axis=2)
    delta = grid["samples"] - 1
    total = np.concatenate([layout.total(mech.original), np.zeros(Y.shape[2] - 12)])
    rotor_max = 0.0 if rotor is None else float(rotor.max_inertia)
    if norm == "peak":
        rows = objective_sets.component_rows(idx, mech.model)
        prog = _program(k, spec, bool(ideal), not balanced, tuple(len(r) == 2 for r in rows), Y.shape[1], rotor_max)
        for j, r in enumerate(rows):
            for A, (P, b) in zip((Y[i] / F0[j] for i in r), ((prog.P[j], prog.b[j]), (prog.Q[j], prog.c[j]))):
                assert P is not None and b is not None  # a second component only for a magnitude
                P.value, b.value = A * prog.S, A @ total
    else:
        prog = _program(k, spec, bool(ideal), not balanced, rotor_max=rotor_max)
        for j in range(k):
            R = np.linalg.qr(Y[idx[j]] / (delta * F0[j]), mode="r")
            prog.P[j].value, prog.b[j].value = R * prog.S, R @ total
    if not balanced:
        assert prog.weights is not None  # a weighted program has its weights parameter
        prog.weights.value = weights
    search = None
    if ideal or not spec.links:  # no pairs (e.g. a counter-rotor alone): one exact program
        dphi, bound = prog.solve(time_limit)
        solver_value = bound
    else:  # the pairs' set is not convex in their mass: branch and bound, certified
        search = best_pairs(prog, spec, time_limit)
        dphi, solver_value, bound = search["dphi"], search["value"], search["bound"]
    inertia = None if rotor is None else float(np.clip(dphi[12], 0.0, rotor_max))
    if inertia is not None and inertia < 1e-9 * rotor_max:  # the solver's round-off of "none"
        inertia = 0.0
        dphi = np.concatenate([dphi[:12], [0.0]])
    added = dphi[:12].reshape(3, 4).copy()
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
    exact = hardware.model if rotor is None else WithCounterRotor(hardware.model, rotor, inertia or 0.0)
    values = measure(exact)(x, **grid)[idx] / F0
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
        inertia,
    )
