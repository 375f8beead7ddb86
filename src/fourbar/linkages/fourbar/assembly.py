"""Where the linkage is: the exact whole-revolution assembly condition, the joint
positions at any crank angle, and the kinematic facts of a design.

Everything here is closed form in the lengths L1..L4 (no time grid); the proofs
are in ``docs/assembly.md``.  Conventions (``docs/conventions.md``): O1 = (0, 0),
O4 = (L4, 0); crank L1 (O1O2), coupler L2 (O2O3), rocker L3 (O4O3); the branch
with O3 on the left of the directed line O2 -> O4.

>>> from fourbar.benchmark import ORIGINAL
>>> bool(full_rotation(ORIGINAL))
True
>>> f = kinematic_facts(ORIGINAL)
>>> f["grashof"], round(f["transmission_angle_min_deg"], 3), round(f["transmission_angle_max_deg"], 3)
('crank-rocker', 38.625, 78.585)
"""

import itertools
import math

import numba
import numpy as np

from ...design import DESIGN_VARIABLES as _NAMES
from ...design import InfeasibleDesign, as_vector

__all__ = [
    "full_rotation",
    "inf_unless_full_rotation",
    "assembly_failure",
    "transmission_angle_range",
    "worst_transmission_angle",
    "positions",
    "grashof_type",
    "kinematic_facts",
    "facts_line",
    "assembly_violation",
    "can_be_infeasible",
    "constraint_violation",
]


_L = [_NAMES.index(n) for n in ("L1", "L2", "L3", "L4")]
_POSITIVE = [_NAMES.index(n) for n in ("L1", "L2", "L3", "L4", "m1", "m2", "m3", "J1", "J2", "J3")]
_D = [_NAMES.index(n) for n in ("d1", "d2", "d3")]


def assembly_violation(X: np.ndarray) -> np.ndarray:
    """``max(L1 + L4 - L2 - L3, |L2 - L3| - |L4 - L1|)`` of designs ``X`` (n, 16), m: shape (n,).

    ``<= 0`` iff the linkage assembles over the whole revolution.
    """
    L1, L2, L3, L4 = (X[:, k] for k in _L)
    return np.maximum(L1 + L4 - L2 - L3, np.abs(L2 - L3) - np.abs(L4 - L1))


def can_be_infeasible(bounds: np.ndarray) -> bool:
    """Does the box ``bounds`` (16, 2) hold a design that is not physical or does not assemble?

    Exact for the assembly conditions (their extremes over a box are at its corners
    or where ``|L4 - L1|`` is 0); strict, so a box touching the boundary counts as
    possibly infeasible.
    """
    lo, hi = bounds[:, 0], bounds[:, 1]
    if np.any(lo[_POSITIVE] <= 0) or np.any(lo[_D] < 0):
        return True
    (l1, h1), (l2, h2), (l3, h3), (l4, h4) = ((lo[k], hi[k]) for k in _L)
    longest = h1 + h4 - (l2 + l3)  # max of L1 + L4 - L2 - L3
    gap = 0.0 if (l4 <= h1 and l1 <= h4) else max(l4 - h1, l1 - h4)  # min of |L4 - L1|
    spread = max(abs(h2 - l3), abs(h3 - l2))  # max of |L2 - L3|
    return not (longest < 0 and spread < gap)


def constraint_violation(X: np.ndarray, min_transmission_angle: float | None = None) -> np.ndarray:
    """pymoo's ``G`` of designs ``X`` (n, 16): :func:`assembly_violation` (m) and, with a
    transmission-angle rule (degrees), ``radians(limit) - worst transmission angle`` (rad; 1
    where the crank cannot turn), the larger of the two; shape (n,), <= 0 where feasible."""
    G = assembly_violation(X)
    if min_transmission_angle is not None:
        mu = worst_transmission_angle(X)
        G = np.maximum(G, np.where(np.isnan(mu), 1.0, np.radians(min_transmission_angle) - mu))
    return G


def _lengths(X):
    """L1, L2, L3, L4 as arrays of shape (n,) (or scalars) from X (..., >= 4)."""
    A = np.asarray(X, dtype=np.float64)
    return A[..., 0], A[..., 1], A[..., 2], A[..., 3]


def full_rotation(X) -> np.ndarray:
    """True where the crank turns a whole revolution on the branch (exact, closed form).

    The condition (proof in ``docs/assembly.md``): |O2O4| takes every value of
    [|L4 - L1|, L4 + L1] once per half turn, and the dyad O2-O3-O4 closes with
    O3 off the line O2O4 iff |L2 - L3| < |O2O4| < L2 + L3, so

        L1 + L4 < L2 + L3   and   |L2 - L3| < |L4 - L1|.

    Equality is excluded: there the dyad is stretched or folded flat at
    theta1 = 180 deg or 0 deg, where the branch is not determined and the
    transmission angle is 0 or 180 deg.

    Parameters
    ----------
    X : array_like, shape (n, 16) or (16,) (only the first 4 columns, m, are read)

    Returns
    -------
    ndarray of bool, shape (n,) (or a 0-d array); False for NaN lengths.
    """
    L1, L2, L3, L4 = _lengths(X)
    with np.errstate(invalid="ignore"):
        return (L1 + L4 < L2 + L3) & (np.abs(L2 - L3) < np.abs(L4 - L1))


@numba.njit(cache=True, nogil=True)
def inf_unless_full_rotation(X, out):
    """Rows of ``out`` (n, k) set to ``inf`` where :func:`full_rotation` of ``X`` (n, >= 4) is False.

    The same comparisons, row by row in one compiled pass (the NumPy expression costs
    nine array operations per evaluator call, about 40 µs for 25 designs, more than an
    eighth of the call); NaN lengths compare False, so their rows are ``inf`` too.
    """
    for i in range(X.shape[0]):
        L1, L2, L3, L4 = X[i, 0], X[i, 1], X[i, 2], X[i, 3]
        if not (L1 + L4 < L2 + L3 and abs(L2 - L3) < abs(L4 - L1)):
            out[i, :] = np.inf


def assembly_failure(x):
    """The reason, in one line, why design ``x`` (16,) cannot turn a revolution, or None.

    The line says the numbering (L1 crank, L2 coupler, L3 rocker, L4 ground) and, when
    another order of the same four lengths turns, that order (:func:`_assembling_order`).
    """
    L1, L2, L3, L4 = (float(v) for v in as_vector(x)[:4])
    head = "the linkage cannot be assembled over a whole revolution"
    if not L1 + L4 < L2 + L3:
        why = (
            f"{head}: at theta1 = 180 deg |O2O4| = L1 + L4 = {L1 + L4:.9g} m, the coupler "
            f"and rocker reach only L2 + L3 = {L2 + L3:.9g} m (L1 + L4 < L2 + L3 is required)"
        )
    elif not abs(L2 - L3) < abs(L4 - L1):
        why = (
            f"{head}: at theta1 = 0 deg |O2O4| = |L4 - L1| = {abs(L4 - L1):.9g} m is not "
            f"longer than |L2 - L3| = {abs(L2 - L3):.9g} m (|L2 - L3| < |L4 - L1| is required)"
        )
    else:
        return None
    why += "; L1 is the crank, L2 the coupler, L3 the rocker, L4 the ground (O1O4)"
    order = _assembling_order((L1, L2, L3, L4))
    if order is not None:
        why += "; in the order " + ", ".join(f"L{k + 1} = {v:g}" for k, v in enumerate(order)) + " it turns"
    return why


def _assembling_order(lengths):
    """An order of the four ``lengths`` (m) in which the crank turns a revolution, or None:
    one with the shortest as the crank (a crank-rocker) first, then the fewest lengths
    moved from the given order (then the first of ``itertools.permutations``)."""
    best = None
    for perm in itertools.permutations(range(4)):
        L1, L2, L3, L4 = (lengths[i] for i in perm)
        if L1 + L4 < L2 + L3 and abs(L2 - L3) < abs(L4 - L1):
            moved = sum(i != k for k, i in enumerate(perm))
            rank = (L1 != min(lengths), moved)  # a crank-rocker (shortest crank) first
            if moved and (best is None or rank < best[0]):
                best = (rank, tuple(lengths[i] for i in perm))
    return None if best is None else best[1]


def transmission_angle_range(X):
    """Smallest and largest transmission angle over the revolution, rad (exact).

    The transmission angle mu is the angle at O3 between the coupler and the rocker,
    cos mu = (L2^2 + L3^2 - |O2O4|^2) / (2 L2 L3); on the branch mu = theta3 - theta2
    (mod 2 pi), in (0, pi).  It grows with |O2O4|, so its extremes are at theta1 = 0
    (|O2O4| = |L4 - L1|) and theta1 = 180 deg (|O2O4| = L4 + L1).

    Parameters
    ----------
    X : array_like, shape (n, 16) or (16,)

    Returns
    -------
    mu_min, mu_max : ndarray, shape (n,) (or 0-d), rad; NaN where not :func:`full_rotation`.
    """
    L1, L2, L3, L4 = _lengths(X)
    ok = full_rotation(X)
    with np.errstate(invalid="ignore", divide="ignore"):
        den = 2.0 * L2 * L3
        c_min = (L2 * L2 + L3 * L3 - (L4 - L1) ** 2) / den
        c_max = (L2 * L2 + L3 * L3 - (L4 + L1) ** 2) / den
        mu_min = np.where(ok, np.arccos(np.clip(c_min, -1.0, 1.0)), np.nan)
        mu_max = np.where(ok, np.arccos(np.clip(c_max, -1.0, 1.0)), np.nan)
    return mu_min, mu_max


def worst_transmission_angle(X):
    """min over the revolution of min(mu, pi - mu), rad: the designer's "minimum
    transmission angle" (pi/2 is ideal; 0 is a dead point).

    Parameters
    ----------
    X : array_like, shape (n, 16) or (16,)

    Returns
    -------
    ndarray, shape (n,) (or 0-d), rad in (0, pi/2]; NaN where not :func:`full_rotation`.
    """
    mu_min, mu_max = transmission_angle_range(X)
    return np.minimum(mu_min, np.pi - mu_max)


def positions(x, theta1) -> dict:
    """Joints and mass centres of design ``x`` at crank angle(s) ``theta1``.

    O3 is the intersection of the circles (O2, L2) and (O4, L3) on the left of
    O2 -> O4: O3 = O2 + a e + h n, with e the unit vector O2 -> O4, n = e turned
    by +90 deg, a = (L2^2 - L3^2 + r^2) / (2 r), h = sqrt(L2^2 - a^2), r = |O2O4|.

    Parameters
    ----------
    x : sequence of 16 floats or mapping name -> float (SI units)
    theta1 : float or array_like, shape (k,), rad

    Returns
    -------
    dict
        ``O1 O2 O3 O4 C1 C2 C3``: arrays of shape (k, 2) (or (2,) for a scalar
        angle), m; ``theta2``, ``theta3``: shape (k,) (or scalars), rad in (-pi, pi].

    Raises
    ------
    InfeasibleDesign
        If the dyad cannot close at one of the angles.
    """
    v = as_vector(x)
    L1, L2, L3, L4 = v[:4]
    a1, a2, a3 = v[4:7]
    d1, d2, d3 = v[13:16]
    th1 = np.asarray(theta1, dtype=np.float64)
    O2 = L1 * np.stack([np.cos(th1), np.sin(th1)], axis=-1)
    O4 = np.broadcast_to(np.array([L4, 0.0]), O2.shape)
    D = O4 - O2
    r = np.hypot(D[..., 0], D[..., 1])
    if not np.all((r > abs(L2 - L3)) & (r < L2 + L3)):
        raise InfeasibleDesign(
            "the coupler and rocker cannot close the loop at every given "
            "crank angle (|O2O4| outside (|L2 - L3|, L2 + L3))"
        )
    e = D / r[..., None]
    n = np.stack([-e[..., 1], e[..., 0]], axis=-1)
    a = (L2 * L2 - L3 * L3 + r * r) / (2.0 * r)
    h = np.sqrt(L2 * L2 - a * a)
    O3 = O2 + a[..., None] * e + h[..., None] * n
    th2 = np.arctan2(O3[..., 1] - O2[..., 1], O3[..., 0] - O2[..., 0])
    th3 = np.arctan2(O3[..., 1], O3[..., 0] - L4)

    def at(base, d, angle):
        return base + d * np.stack([np.cos(angle), np.sin(angle)], axis=-1)

    O1 = np.zeros_like(O2)
    return {
        "O1": O1,
        "O2": O2,
        "O3": O3,
        "O4": np.array(O4),
        "C1": at(O1, d1, th1 + a1),
        "C2": at(O2, d2, th2 + a2),
        "C3": at(O4, d3, th3 + a3),
        "theta2": th2,
        "theta3": th3,
    }


def grashof_type(x) -> str:
    """Grashof class of the linkage with L4 the ground and L1 the driven crank.

    ``crank-rocker`` (L1 shortest) and ``double-crank`` (L4 shortest) are the two
    types whose crank turns fully (strict Grashof: shortest + longest < the other
    two, the shortest link unique); ``rocker-crank`` (L3 shortest) and
    ``double-rocker`` (L2 shortest, Grashof) cannot be driven round by L1;
    ``change-point`` when shortest + longest = the other two; ``triple-rocker``
    (non-Grashof) when it is larger; ``Grashof, shortest links equal`` for a tie.
    """
    L = [float(v) for v in as_vector(x)[:4]]
    if not all(math.isfinite(v) and v > 0 for v in L):  # e.g. a run that found no design
        return "no linkage (lengths not finite and positive)"
    s, l = min(L), max(L)
    pq = sum(L) - s - l
    if s + l == pq:
        return "change-point"
    if s + l > pq:
        return "triple-rocker"
    shortest = [k for k, v in enumerate(L) if v == s]
    if len(shortest) > 1:
        return "Grashof, shortest links equal"
    return ("crank-rocker", "double-rocker", "rocker-crank", "double-crank")[shortest[0]]


def _rocker_extremes(L1, L2, L3, L4):
    """Crank angles and theta3 (rad) at the rocker's two extreme positions.

    The rocker stops when crank and coupler are in line (dtheta3/dtheta1 is
    proportional to sin(theta1 - theta2)): O3 = r (cos theta1, sin theta1) with
    r = L1 + L2 (stretched) or L1 - L2 (folded), and |O3 O4| = L3.  On the branch the
    stretched position has sin theta1 > 0 and the folded one sin theta1 < 0.
    Returns None when the rocker turns fully (no such position).
    """
    out = []
    for r, sign in ((L1 + L2, 1.0), (L1 - L2, -1.0)):
        if r == 0.0:
            return None
        c = (r * r + L4 * L4 - L3 * L3) / (2.0 * r * L4)
        if not -1.0 < c < 1.0:
            return None
        th1 = sign * math.acos(c)
        th3 = math.atan2(r * math.sin(th1), r * math.cos(th1) - L4)
        out.append((th1, th3))
    return out


def kinematic_facts(x) -> dict:
    """The linkage's kinematics over a revolution, exact: a small dict (JSON-ready).

    Keys: ``grashof`` (see :func:`grashof_type`), ``full_rotation`` (bool),
    ``transmission_angle_min_deg``, ``transmission_angle_max_deg``,
    ``worst_transmission_angle_deg`` (min of mu and 180 - mu); for a crank-rocker
    also ``rocker_min_deg``, ``rocker_max_deg``, ``rocker_swing_deg`` (theta3 at the
    extreme positions, absolute from +x), ``crank_at_rocker_min_deg``,
    ``crank_at_rocker_max_deg`` (theta1 there, in (-180, 180]) and ``time_ratio``
    (the crank's turn from the rocker's folded to its stretched position over the
    return turn; 1 = no quick return).  Angle entries are None when they do not exist
    (no full rotation; a rocker that turns fully).
    """
    v = as_vector(x)
    L1, L2, L3, L4 = (float(a) for a in v[:4])
    ok = bool(full_rotation(v))
    mu_min, mu_max = (float(a) for a in transmission_angle_range(v))
    facts = {
        "grashof": grashof_type(v),
        "full_rotation": ok,
        "transmission_angle_min_deg": math.degrees(mu_min) if ok else None,
        "transmission_angle_max_deg": math.degrees(mu_max) if ok else None,
        "worst_transmission_angle_deg": (math.degrees(min(mu_min, math.pi - mu_max)) if ok else None),
    }
    rocker = dict.fromkeys(
        (
            "rocker_min_deg",
            "rocker_max_deg",
            "rocker_swing_deg",
            "crank_at_rocker_min_deg",
            "crank_at_rocker_max_deg",
            "time_ratio",
        )
    )
    ext = _rocker_extremes(L1, L2, L3, L4) if ok and L1 < L4 else None
    if ext is not None:
        # a crank-rocker's O3 stays on one side of O1O4 (docs/assembly.md): no wrap at +-pi
        (t_s, r_s), (t_f, r_f) = ext
        (t_lo, r_lo), (t_hi, r_hi) = sorted(ext, key=lambda p: p[1])
        forward = t_s - t_f  # crank turn (ccw) from folded to stretched, through theta1 = 0
        rocker.update(
            rocker_min_deg=math.degrees(r_lo),
            rocker_max_deg=math.degrees(r_hi),
            rocker_swing_deg=math.degrees(r_hi - r_lo),
            crank_at_rocker_min_deg=math.degrees(t_lo),
            crank_at_rocker_max_deg=math.degrees(t_hi),
            time_ratio=max(forward, 2 * math.pi - forward) / min(forward, 2 * math.pi - forward),
        )
    facts.update(rocker)
    return facts


def facts_line(facts: dict) -> str:
    """:func:`kinematic_facts` in one line, for printed outputs."""
    if not facts["full_rotation"]:
        return f"{facts['grashof']}: the crank cannot turn a whole revolution"
    line = (
        f"{facts['grashof']}, transmission angle {facts['transmission_angle_min_deg']:.2f}.."
        f"{facts['transmission_angle_max_deg']:.2f} deg (worst {facts['worst_transmission_angle_deg']:.2f})"
    )
    if facts["rocker_swing_deg"] is None:
        return line + ", the rocker turns fully"
    return (
        line + f", rocker swing {facts['rocker_swing_deg']:.2f} deg ({facts['rocker_min_deg']:.2f}.."
        f"{facts['rocker_max_deg']:.2f}), time ratio {facts['time_ratio']:.3f}"
    )
