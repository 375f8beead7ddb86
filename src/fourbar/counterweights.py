"""Buildable balancing: counterweights added to the real links, the exact optimum, the parts.

Each link p keeps its own body (its inertial parameters phi0_p of the original design)
and receives a non-negative mass distribution inside a disc of radius R_p about its
base joint (O1, O2, O4) of mass at most M_p. In the moments (dm, du, dv, dI) of the
added mass (kg, kg m, kg m, kg m^2; u, v along and across the link line, I about the
base joint) every such distribution lies in

    IDEAL_p = {0 <= dm <= M_p,  (du^2 + dv^2) / dm <= dI <= R_p^2 dm}

and every point of IDEAL_p is the moment vector of one (the set is the convex hull of
the point masses (1, x, |x|^2), |x| <= R_p, scaled by dm; docs/counterweights.md).
The responses are linear in phi = phi0 + dphi at fixed lengths (:mod:`fourbar.regressor`),
so the best counterweights of a case are a second-order cone program over these sets
with no relaxation: the solver's optimum is the global one.

The parts: a counterweight of mass dm is a *pair* of identical solid discs cut from a
plate of density rho and thickness t (areal density sigma = rho t), one on each face of
the link, centred at c +- w n (c = (du, dv)/dm the mass centre, n normal to c): each disc
has mass dm/2 and radius a = sqrt(dm / (2 pi sigma)), so the pair has
dI = |c|^2 dm + w^2 dm + dm^2 / (4 pi sigma). What such pairs can make is

    PLATE_p = {0 <= dm <= M'_p,  (du^2 + dv^2)/dm + dm^2/(4 pi sigma) <= dI <= (R_p - a'_p)^2 dm}

(a'_p the radius of a disc of mass M'_p / 2; M'_p = M_p unless that disc would be wider
than R_p / 2, then the mass that fills R_p / 2). Both bounds are convex, so the buildable
problem is an SOCP too; its optimum is exact for PLATE_p and every point of PLATE_p is a
pair inside the region (:func:`plate_parts`). :func:`solve_counterweights` solves over
PLATE (``ideal=False``, the default: what you can make) or IDEAL (the limit of any
counterweight in the regions).
"""

from __future__ import annotations

import difflib
import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np

from .design import DESIGN_VARIABLES, RESPONSES, as_dict
from .evaluate import objectives
from .io import UsageError, read_toml
from .mass_distribution import BalancingError, SolverFailure, default_regressor, design_from_parameters
from .regressor import inertial_parameters as parameters_of

__all__ = [
    "CounterweightSpec",
    "CounterweightResult",
    "counterweight_spec",
    "load_counterweights",
    "solve_counterweights",
    "plate_parts",
    "parts_moments",
    "buildability",
    "run_counterweights",
    "summary_lines",
    "cli_counterweights",
    "STEEL_DENSITY",
    "PLATE_THICKNESS",
]

#: Default plate: steel, 10 mm.
STEEL_DENSITY = 7850.0
PLATE_THICKNESS = 0.01
#: The mechanism-file keys of the [counterweights] table.
KEYS = ("links", "radius", "max_mass", "density", "thickness")
_LINK_LENGTH = {1: "L1", 2: "L2", 3: "L3"}
_TOLERANCES = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}
#: Relative slack in membership tests (solver round-off is about 1e-9).
_REL_TOL = 1e-7


@dataclass(frozen=True)
class CounterweightSpec:
    """Where and how much mass each link may receive (tuples of 3, links 1..3).

    ``links``: the links that may carry a counterweight; ``radius`` R_p (m), ``max_mass``
    M_p (kg); ``density`` (kg/m^3) and ``thickness`` (m) of the plate the discs are cut from.
    """

    links: tuple
    radius: tuple
    max_mass: tuple
    density: float = STEEL_DENSITY
    thickness: float = PLATE_THICKNESS

    @property
    def sigma(self) -> float:
        """Areal density of the plate, kg/m^2."""
        return self.density * self.thickness

    def plate_mass_cap(self, p: int) -> float:
        """M'_p (kg): M_p, or less when a disc of M_p / 2 would be wider than R_p / 2."""
        return min(self.max_mass[p], 2 * math.pi * self.sigma * (self.radius[p] / 2) ** 2)

    def to_dict(self) -> dict:
        return {
            "links": list(self.links),
            "radius": list(self.radius),
            "max_mass": list(self.max_mass),
            "density": self.density,
            "thickness": self.thickness,
        }


def _per_link(value, name, where):
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value] * 3
    if not (
        isinstance(value, list)
        and len(value) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    ):
        raise UsageError(
            f"{where}: [counterweights] {name} must be a number or a list of 3 numbers (links 1, 2, 3), got {value!r}"
        )
    if not all(math.isfinite(v) and v >= 0 for v in value):
        raise UsageError(f"{where}: [counterweights] {name} must be finite and >= 0, got {value!r}")
    return tuple(float(v) for v in value)


def _positive(table, key, default, where):
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
        raise UsageError(f"{where}: [counterweights] {key} must be a positive number, got {v!r}")
    return float(v)


def counterweight_spec(mech, table=None, where="[counterweights]") -> CounterweightSpec:
    """The :class:`CounterweightSpec` of a ``[counterweights]`` table (dict) on ``mech``.

    Defaults: all three links; R_p = the link's length; M_p = 1.5 x the link's own mass;
    steel (7850 kg/m^3), 10 mm plate. Raises :class:`fourbar.io.UsageError` (one line).
    """
    table = {} if table is None else table
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [counterweights] must be a table")
    for key in table:
        if key not in KEYS:
            close = difflib.get_close_matches(str(key), KEYS, n=1, cutoff=0.0)
            raise UsageError(f"{where}: [counterweights] has an unknown key {key!r}; did you mean {close[0]!r}?")
    links = table.get("links", [1, 2, 3])
    if not (
        isinstance(links, list)
        and links
        and all(isinstance(p, int) and not isinstance(p, bool) and p in (1, 2, 3) for p in links)
        and len(set(links)) == len(links)
    ):
        raise UsageError(
            f"{where}: [counterweights] links must be a list of distinct links among 1, 2, 3, got {links!r}"
        )
    x = mech.original
    radius = _per_link(
        table.get("radius", [float(x[DESIGN_VARIABLES.index(_LINK_LENGTH[p])]) for p in (1, 2, 3)]), "radius", where
    )
    max_mass = _per_link(table.get("max_mass", [1.5 * float(m) for m in x[7:10]]), "max_mass", where)
    return CounterweightSpec(
        tuple(sorted(links)),
        radius,
        max_mass,
        _positive(table, "density", STEEL_DENSITY, where),
        _positive(table, "thickness", PLATE_THICKNESS, where),
    )


def load_counterweights(path, mech) -> CounterweightSpec:
    """The spec of the ``[counterweights]`` table of the mechanism file ``path`` (defaults when absent)."""
    return counterweight_spec(mech, read_toml(path).get("counterweights", {}), str(path))


# ---------------------------------------------------------------- the cone program


def _scales(spec: CounterweightSpec) -> np.ndarray:
    """Scale of each added moment (12,): the solver works on dphi / scale (order 1)."""
    s = []
    for p in range(3):
        m, r = max(spec.max_mass[p], 1e-6), max(spec.radius[p], 1e-3)
        s += [m, m * r, m * r, m * r * r]
    return np.array(s)


class _Program:
    """One cached DPP problem in z = dphi / scales; ``P[j]`` (12, 12) and ``b[j]`` (12,)
    are objective j's triangular factor (times the scales) and its value at dphi = 0."""

    def __init__(self, k, spec: CounterweightSpec, ideal: bool, weighted: bool):
        import cvxpy as cp

        self.S = _scales(spec)
        self.z, s = cp.Variable(12), cp.Variable(k)
        self.P = [cp.Parameter((12, 12)) for _ in range(k)]
        self.b = [cp.Parameter(12) for _ in range(k)]
        cons: list = [cp.SOC(s[j], self.P[j] @ self.z + self.b[j]) for j in range(k)]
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
        for p in range(3):
            m, u, v, inertia = (self.S[4 * p + i] * self.z[4 * p + i] for i in range(4))
            if p + 1 not in spec.links:
                out.append(self.z[4 * p : 4 * p + 4] == 0)
                continue
            R, uv = spec.radius[p], cp.hstack([u, v])
            if ideal:
                out += [m >= 0, m <= spec.max_mass[p], cp.quad_over_lin(uv, m) <= inertia, inertia <= R * R * m]
            else:
                cap = spec.plate_mass_cap(p)
                reach = R - math.sqrt(cap / (2 * math.pi * spec.sigma))
                out += [
                    m >= 0,
                    m <= cap,
                    cp.quad_over_lin(uv, m) + cp.square(m) / (4 * math.pi * spec.sigma) <= inertia,
                    inertia <= reach * reach * m,
                ]
        return out

    def solve(self, time_limit):
        """(dphi (12,), optimal value); balanced: then the least sum among the optima."""
        value = _solve(self.problem, time_limit)
        if self.refine is not None:
            self.cap.value = value + _REFINE_SLACK
            _solve(self.refine, time_limit)
        return self.S * self.z.value, value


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
                problem.solve(solver=cp.CLARABEL, time_limit=float(time_limit), **_TOLERANCES)
            except cp.SolverError:
                problem.solve(solver=cp.CLARABEL, time_limit=float(time_limit), **_RETRY_TOLERANCES)
    except cp.SolverError as e:
        raise SolverFailure(f"the conic solver (Clarabel) failed: {str(e).splitlines()[0]}") from None
    if problem.status not in (cp.OPTIMAL, cp.OPTIMAL_INACCURATE):
        raise SolverFailure(f"the conic solver (Clarabel) stopped with status {problem.status!r}")
    return float(problem.value)


@functools.lru_cache(maxsize=32)
def _program(k, spec, ideal, weighted) -> _Program:
    return _Program(k, spec, ideal, weighted)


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
        The cone program's optimum: no counterweight in the modelled sets does better.
    reduction_percent : dict
        100 (1 - values_j) by objective name.
    parts : dict
        Per link "1", "2", "3" with mass: :func:`plate_parts` of ``added`` (``ideal=False``).
    """

    design: np.ndarray
    added: np.ndarray
    values: np.ndarray
    value: float
    bound: float
    reduction_percent: dict
    parts: dict
    ideal: bool


def _case(case):
    """(names, indices) of a case number or of a tuple of response names."""
    from .cases import case_indices, case_names

    if isinstance(case, (tuple, list)):
        unknown = [n for n in case if n not in RESPONSES]
        if unknown or not case:
            raise UsageError(f"unknown responses {unknown!r}; choose among {', '.join(RESPONSES)}")
        return list(case), np.array([RESPONSES.index(n) for n in case])
    return list(case_names(case)), case_indices(case)


def solve_counterweights(
    mech, case, *, balanced=True, weights=None, spec=None, ideal=False, regressor=None, time_limit=10.0
) -> CounterweightResult:
    """The globally best counterweights for ``case`` on ``mech`` (see the module doc).

    ``case``: 1, 2, 3 or a tuple of response names (e.g. ``("F_shx", "F_shy")``).

    ``balanced``: minimise max_j F_j/F_j0 (Chebyshev); otherwise ``weights`` (k,) >= 0
    (default: equal, 1/k each) on the normalised objectives. ``spec``: a
    :class:`CounterweightSpec` (default :func:`counterweight_spec` of ``mech``).
    ``ideal``: optimise over the exact moment sets of any distribution in the regions
    (the limit) instead of the plate-disc pairs (what the parts realise).
    ``regressor`` as in :func:`fourbar.mass_distribution.solve_mass_distribution`.
    Raises :class:`fourbar.mass_distribution.BalancingError` subclasses.
    """
    spec = counterweight_spec(mech) if spec is None else spec
    names, idx = _case(case)
    k, grid = len(idx), mech.grid
    if not balanced:
        weights = np.full(k, 1.0 / k) if weights is None else np.asarray(weights, dtype=np.float64)
        if weights.shape != (k,) or not np.all(np.isfinite(weights) & (weights >= 0)):
            raise BalancingError("weights must hold one non-negative finite value per objective")
    phi0 = parameters_of(mech.original)
    F0 = objectives(mech.original, **grid)[idx]
    reg = regressor if regressor is not None else default_regressor()
    Y = reg(np.asarray(mech.original[:4], dtype=np.float64), derivatives=False, **grid)
    delta = grid["samples"] - 1
    prog = _program(k, spec, bool(ideal), not balanced)
    for j in range(k):
        R = np.linalg.qr(Y[idx[j]] / (delta * F0[j]), mode="r")
        prog.P[j].value, prog.b[j].value = R * prog.S, R @ phi0
    if not balanced:
        assert prog.weights is not None  # a weighted program has its weights parameter
        prog.weights.value = weights
    dphi, bound = prog.solve(time_limit)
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
    if not ideal:
        for p in spec.links:
            made = plate_parts(added[p - 1], spec, p)
            if made:
                parts[str(p)] = made
            added[p - 1] = parts_moments(made)
    x = design_from_parameters(mech.original[:4], phi0 + added.ravel())
    values = objectives(x, **grid)[idx] / F0
    value = float(values.max() if balanced else weights @ values)
    reductions = {n: 100.0 * (1.0 - float(v)) for n, v in zip(names, values)}
    return CounterweightResult(x, added, values, value, bound, reductions, parts, bool(ideal))


# ---------------------------------------------------------------- the parts


def plate_parts(added, spec: CounterweightSpec, link: int) -> list:
    """A pair of identical plate discs with the moments ``added`` (4,) = (dm, du, dv, dI) on ``link``.

    Returns a list of 0 or 2 dicts, each with ``mass`` (kg), ``radius`` (m, of its centre
    from the base joint), ``angle`` (rad, from the link line), ``diameter`` (m), ``thickness``
    (m) and ``face`` ("front" or "back"). The pair's mass centre is at (du, dv)/dm, its
    spread w (each centre w from the mass-centre ray, on either side) supplies the
    inertia beyond |c|^2 dm + dm^2 / (4 pi sigma). Round-off (about 1e-9 relative) that
    puts a point just outside PLATE_p is moved onto its boundary; a mass below 1e-9 M_p
    gives no part.
    """
    dm, du, dv, dI = (float(v) for v in added)
    p = link - 1
    if not dm > 1e-9 * max(spec.max_mass[p], 1e-12):
        return []
    a = math.sqrt(dm / (2 * math.pi * spec.sigma))
    reach = max(spec.radius[p] - a, 0.0)
    D = min(math.hypot(du, dv) / dm, reach)
    angle = math.atan2(dv, du) if D > 0 else 0.0
    w = math.sqrt(min(max((dI - dm * D * D - dm * dm / (4 * math.pi * spec.sigma)) / dm, 0.0), reach**2 - D * D))
    r, spread = math.hypot(D, w), math.atan2(w, D)
    return [
        {
            "mass": dm / 2,
            "radius": r,
            "angle": angle + sign * spread,
            "diameter": 2 * a,
            "thickness": spec.thickness,
            "face": face,
        }
        for sign, face in ((1, "front"), (-1, "back"))
    ]


def parts_moments(parts) -> np.ndarray:
    """(dm, du, dv, dI) (4,) of solid discs: sum of m (1, x, y, x^2 + y^2 + a^2 / 2), a = diameter / 2."""
    out = np.zeros(4)
    for q in parts:
        m, r, t, a = q["mass"], q["radius"], q["angle"], q["diameter"] / 2
        out += m * np.array([1.0, r * math.cos(t), r * math.sin(t), r * r + a * a / 2])
    return out


# ---------------------------------------------------------------- buildability of any design


def _link_verdict(delta, p, spec):
    """(code, reason) of why the moments ``delta`` (4,) cannot be added to link ``p``, or (None, None)."""
    dm, du, dv, dI = delta
    p0 = p - 1
    scale_m, scale_i = max(spec.max_mass[p0], 1e-9), max(spec.max_mass[p0] * spec.radius[p0] ** 2, 1e-12)
    if (
        abs(dm) <= _REL_TOL * scale_m
        and math.hypot(du, dv) <= _REL_TOL * scale_m * spec.radius[p0]
        and abs(dI) <= _REL_TOL * scale_i
    ):
        return None, None
    if p not in spec.links:
        return "not allowed", "this link may not carry a counterweight"
    if dm < 0:
        return "lighter", f"lighter than the original link (adds {dm:.4g} kg)"
    if dm > spec.max_mass[p0] * (1 + _REL_TOL):
        return "too heavy", f"needs {dm:.4g} kg added, more than max_mass {spec.max_mass[p0]:.4g} kg"
    least = (du * du + dv * dv) / dm if dm > 0 else (math.inf if (du or dv) else 0.0)
    if dI < least - _REL_TOL * scale_i:
        return "inertia", (
            f"an inertia below what its mass and mass centre imply (added I about the base "
            f"joint {dI:.4g} < {least:.4g} kg m^2)"
        )
    if dI > spec.radius[p0] ** 2 * dm + _REL_TOL * scale_i:
        return "outside", (
            f"outside the region: the added mass would lie {math.sqrt(dI / dm):.4g} m from the "
            f"joint on average (rms), beyond the radius {spec.radius[p0]:.4g} m"
        )
    return None, None


def _plate_verdict(delta, p, spec):
    """None when a plate-disc pair makes ``delta``, else why not (ideal distribution only)."""
    dm, du, dv, dI = delta
    p0 = p - 1
    a = math.sqrt(dm / (2 * math.pi * spec.sigma))
    own = dm * dm / (4 * math.pi * spec.sigma)
    tol = _REL_TOL * max(spec.max_mass[p0] * spec.radius[p0] ** 2, 1e-12)
    if dI < (du * du + dv * dv) / dm + own - tol:
        return "reachable by an ideal distribution only: a pair of discs of this plate has more own inertia"
    if dI - own > dm * max(spec.radius[p0] - a, 0.0) ** 2 + tol:
        return "reachable by an ideal distribution only: a pair of discs of this plate does not fit that far out"
    return None


def buildability(design, mech, spec=None) -> dict:
    """Per link, can ``design`` (16,) be built from ``mech``'s original link by adding mass in its region?

    Returns a JSON-able dict ``{"buildable": bool, "ground_length_changed": bool, "spec": {...},
    "links": {"1": {...}, ...}}``; per link: ``buildable``, ``why`` (short codes: "length",
    "not allowed", "lighter", "too heavy", "inertia", "outside"), ``reason`` (None or the
    sentences), ``added`` (dm, du, dv, dI against the original body), ``parts`` (a
    plate-disc pair, when one makes it) and ``plate_reason`` (why no pair does, when only
    an ideal distribution would). A changed length is reported together with what the
    masses would need on the original body.
    """
    spec = counterweight_spec(mech) if spec is None else spec
    x = np.asarray(design, dtype=np.float64)
    delta = (parameters_of(x) - parameters_of(mech.original)).reshape(3, 4)
    links = {}
    for p in (1, 2, 3):
        why, reasons = [], []
        if abs(x[p - 1] - mech.original[p - 1]) > 1e-9 * mech.original[p - 1]:
            why.append("length")
            reasons.append("its length differs from the original link's (counterweights do not change lengths)")
        code, reason = _link_verdict(delta[p - 1], p, spec)
        if code:
            why.append(code)
            reasons.append(reason)
        entry = {
            "buildable": not why,
            "why": why,
            "reason": "; ".join(reasons) or None,
            "added": dict(zip(("dm", "du", "dv", "dI"), map(float, delta[p - 1]))),
            "parts": [],
        }
        if not why and delta[p - 1, 0] > 1e-9 * max(spec.max_mass[p - 1], 1e-12):
            entry["plate_reason"] = _plate_verdict(delta[p - 1], p, spec)
            if entry["plate_reason"] is None:
                entry["parts"] = plate_parts(delta[p - 1], spec, p)
        links[str(p)] = entry
    ground = bool(abs(x[3] - mech.original[3]) > 1e-9 * mech.original[3])
    return {
        "buildable": bool(not ground and all(v["buildable"] for v in links.values())),
        "ground_length_changed": ground,
        "spec": spec.to_dict(),
        "links": links,
    }


# ---------------------------------------------------------------- the run and its result

#: Certificate tolerance (percentage points): the cone program's optimum and the
#: re-evaluated design agree to the solver's tolerance, about 1e-6 points.
GAP_TOLERANCE_POINTS = 1e-4


def _certificate(res: CounterweightResult, limit: CounterweightResult) -> dict:
    B, D = 100.0 * (1.0 - res.bound), 100.0 * (1.0 - res.value)
    if abs(B - D) > GAP_TOLERANCE_POINTS:
        raise SolverFailure(
            f"the cone program's optimum ({B:.6f} %) and its design's re-evaluated value "
            f"({D:.6f} %) disagree: the solver's answer is not accurate enough"
        )
    return {
        "kind": "counterweights: exact cone program (no relaxation)",
        "bound_percent": B,
        "design_percent": D,
        "gap_points": 0.0,
        "solver_residual_points": B - D,
        "ideal_limit_percent": 100.0 * (1.0 - limit.bound),
    }


def run_counterweights(mech, case, *, balanced=True, spec=None, out=None, regressor=None) -> dict:
    """Solve the counterweight problem of ``case`` on ``mech`` (plate parts and the ideal
    limit) and return the result dict; with ``out`` write result.json and responses.csv."""
    import time

    from . import __version__
    from .run import reduction_percent, write_run

    spec = counterweight_spec(mech) if spec is None else spec
    names, idx = _case(case)
    t0 = time.perf_counter()
    res = solve_counterweights(mech, case, balanced=balanced, spec=spec, regressor=regressor)
    limit = solve_counterweights(mech, case, balanced=balanced, spec=spec, ideal=True, regressor=regressor)
    wall = time.perf_counter() - t0
    F, F0 = objectives(res.design, **mech.grid), objectives(mech.original, **mech.grid)
    links = {
        str(p): {
            "added": dict(zip(("dm", "du", "dv", "dI"), map(float, res.added[p - 1]))),
            "parts": res.parts.get(str(p), []),
        }
        for p in spec.links
    }
    result = {
        "fourbar_version": __version__,
        "case": int(case),
        "objective_names": names,
        "algorithm": "counterweights",
        "balanced": bool(balanced),
        "weights": None if balanced else [1.0 / len(names)] * len(names),
        "seed": None,
        "mechanism": mech.name,
        "rpm": mech.rpm,
        "design": as_dict(res.design),
        "original_design": as_dict(mech.original),
        "objectives": dict(zip(RESPONSES, map(float, F))),
        "original_objectives": dict(zip(RESPONSES, map(float, F0))),
        "reduction_percent": reduction_percent(F, F0),
        "wall_time_s": wall,
        "certificate": _certificate(res, limit),
        "counterweights": {
            "spec": spec.to_dict(),
            "links": links,
            "ideal_limit_reduction_percent": {n: 100.0 * (1.0 - float(v)) for n, v in zip(names, limit.values)},
        },
        "buildability": buildability(res.design, mech, spec),
    }
    if out is not None:
        from pathlib import Path

        from .drawing import comparison_figure

        write_run(Path(out), result, mech, figures=False)
        comparison_figure(
            Path(out) / "mechanism.png",
            [("original", mech.original), ("with counterweights", res.design)],
            0.0,
            title=f"Case {case}, counterweights ({mech.name})",
            parts={int(p): link["parts"] for p, link in links.items()},
        )
    return result


def summary_lines(r: dict) -> list:
    """The printed summary of a counterweight result (lines of text)."""
    mode = "balanced (min max F_j/F_j0)" if r["balanced"] else "weighted (equal weights)"
    c = r["certificate"]
    lines = [
        f"case {r['case']}, counterweights, {mode}: global optimum in {r['wall_time_s']:.2f} s",
        f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s}",
    ]
    for n in RESPONSES:
        red = r["reduction_percent"][n]
        lines.append(
            f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} "
            f"{'n/a' if red is None else f'{red:12.3f}'}{'*' if n in r['objective_names'] else ' '}"
        )
    lines.append(
        f"certificate: exact (no relaxation), gap {c['gap_points']:.3f} points; objective "
        f"{c['design_percent']:.3f} %; any counterweight of any shape in the regions: at most "
        f"{c['ideal_limit_percent']:.3f} %"
    )
    for p, link in r["counterweights"]["links"].items():
        a = link["added"]
        if not link["parts"]:
            lines.append(f"link {p}: no counterweight")
            continue
        lines.append(
            f"link {p}: add {a['dm']:.4g} kg (two discs of {r['counterweights']['spec']['thickness'] * 1e3:g} mm "
            f"plate, one per face):"
        )
        for q in link["parts"]:
            lines.append(
                f"  {q['face']:5s} disc {q['mass']:.4g} kg, diameter {q['diameter'] * 1e3:.1f} mm, "
                f"centre {q['radius'] * 1e3:.1f} mm from the joint at {math.degrees(q['angle']):.1f} deg "
                "from the link line"
            )
    return lines


def cli_counterweights(mech, case, balanced, mechanism_file, out) -> int:
    """``fourbar optimize --counterweights``: solve, write ``out``/result.json, print the summary."""
    spec = load_counterweights(mechanism_file, mech) if mechanism_file else counterweight_spec(mech)
    try:
        r = run_counterweights(mech, case, balanced=balanced, spec=spec, out=out)
    except BalancingError as e:
        raise UsageError(f"counterweights: {e}") from None
    print("\n".join(summary_lines(r)))
    print(f"results in {out}/")
    return 0
