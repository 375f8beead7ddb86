"""The parts: a pair of identical plate discs, each on its own arm from the link's base
joint (:func:`disc_arm_parts`, :func:`plate_parts` from moments), and the moments of
such parts (:func:`parts_moments`).

A pair of total disc mass dm (each disc dm/2, radius a = sqrt(dm / (2 pi sigma))) with
both centres at the distance r from the joint, at c +- w n (c their mass centre, n
normal to c, r^2 = |c|^2 + w^2), each disc on an arm of length r (mass lambda r, width
b: a thin plate from the joint to the disc's centre) adds

    M = dm + 2 lambda r,
    U = (dm + lambda r) c,                 |c| <= r,
    I = dm r^2 + dm^2 / (4 pi sigma) + 2 lambda r^3 / 3 + lambda r b^2 / 6

(each arm: lambda r at r/2 along it, lambda r (r^2/3 + b^2/12) about the joint), and
fits in the region |x| <= R_p when r + max(a, b/2) <= R_p.
"""

from __future__ import annotations

import math

import numpy as np

from .spec import CounterweightSpec

#: Relative slack of the membership tests (the solver's round-off is about 1e-9).
_REL_TOL = 1e-7


def pair_moments(spec: CounterweightSpec, p: int, dm: float, r: float, c) -> np.ndarray:
    """(M, u, v, I) (4,) of link ``p``'s (0-based) pair: disc mass ``dm`` kg, arms of ``r`` m,
    the discs' mass centre ``c`` (2,) m (module doc)."""
    lam, b, k = spec.arm_mass_per_length[p], spec.arm_width[p], 4 * math.pi * spec.sigma
    first = (dm + lam * r) * np.asarray(c, dtype=np.float64)
    inertia = dm * r * r + dm * dm / k + 2 * lam * r**3 / 3 + lam * r * b * b / 6
    return np.array([dm + 2 * lam * r, first[0], first[1], inertia])


def disc_arm_parts(spec: CounterweightSpec, link: int, dm: float, r: float, first) -> list:
    """The pair of link ``link`` with disc mass ``dm`` (kg), arms of length ``r`` (m) and added
    first moment ``first`` (2,) kg m (discs and arms): two dicts, each with ``mass`` (kg),
    ``radius`` (m, its centre from the base joint), ``angle`` (rad, from the link line),
    ``diameter``, ``thickness`` (m), ``face`` ("front" or "back"), ``arm_length`` (m),
    ``arm_width`` (m) and ``arm_mass`` (kg). A centre farther than r by round-off is
    moved onto the circle; ``dm`` <= 0 gives bare arms (discs of zero mass)."""
    p = link - 1
    lam = spec.arm_mass_per_length[p]
    dm, r = max(float(dm), 0.0), max(float(r), 0.0)
    carried = dm + lam * r
    c = np.asarray(first, dtype=np.float64) / carried if carried > 0 else np.zeros(2)
    D = min(float(np.hypot(*c)), r)
    angle = math.atan2(c[1], c[0]) if D > 0 else 0.0
    spread = math.acos(D / r) if r > 0 else 0.0
    a = math.sqrt(dm / (2 * math.pi * spec.sigma))
    return [
        {
            "mass": dm / 2,
            "radius": r,
            "angle": angle + sign * spread,
            "diameter": 2 * a,
            "thickness": spec.thickness,
            "face": face,
            "arm_length": r if lam > 0 else 0.0,  # no arms: the discs clamped where they are
            "arm_width": spec.arm_width[p] if lam > 0 else 0.0,
            "arm_mass": lam * r,
        }
        for sign, face in ((1, "front"), (-1, "back"))
    ]


def _fits(spec: CounterweightSpec, p: int, dm: float, r: float, slack: float) -> bool:
    a = math.sqrt(max(dm, 0.0) / (2 * math.pi * spec.sigma))
    return r + max(a, spec.arm_width[p] / 2) <= spec.radius[p] + slack


def plate_parts(added, spec: CounterweightSpec, link: int) -> list:
    """A pair of discs on arms with the moments ``added`` (4,) = (M, u, v, I) on ``link``,
    or [] when none makes them (or the mass is below 1e-9 M_p): see :func:`pair_parts`."""
    return pair_parts(added, spec, link)[0]


def pair_parts(added, spec: CounterweightSpec, link: int) -> tuple[list, str | None]:
    """(parts, None), or ([], why not) for the moments ``added`` (4,) on ``link``.

    Given M and I, the arm length r solves the cubic I(r) with dm = M - 2 lambda r (module
    doc); a root with dm >= 0 that fits and carries the first moment (|U| <= (dm + lambda
    r) r) makes the parts (:func:`disc_arm_parts`); their moments equal ``added`` to
    round-off.
    """
    M, du, dv, inertia = (float(v) for v in added)
    p = link - 1
    if not M > 1e-9 * max(spec.max_mass[p], 1e-12):
        return [], None
    lam, b, k = spec.arm_mass_per_length[p], spec.arm_width[p], 4 * math.pi * spec.sigma
    U = math.hypot(du, dv)
    slack_r = _REL_TOL * spec.radius[p]
    # I(r) - inertia = 0 with dm = M - 2 lam r, as a cubic in r
    coeffs = [-4 * lam / 3, M + 4 * lam * lam / k, lam * b * b / 6 - 4 * M * lam / k, M * M / k - inertia]
    roots = np.roots(coeffs) if lam > 0 else np.roots(coeffs[1:])
    tol = _REL_TOL * max(spec.max_mass[p] * spec.radius[p] ** 2, abs(inertia), 1e-12)
    candidates = []
    for z in roots:
        if abs(z.imag) > 1e-9 * spec.radius[p]:
            continue
        if z.real < -slack_r:
            continue
        r = max(float(z.real), 0.0)
        dm = M - 2 * lam * r
        if dm < -_REL_TOL * spec.max_mass[p] or not _fits(spec, p, dm, r, slack_r):
            continue
        if U > (max(dm, 0.0) + lam * r) * r * (1 + _REL_TOL) + tol / max(spec.radius[p], 1e-9):
            continue
        candidates.append((r, max(dm, 0.0)))
    if not candidates:
        least = U * U / M + M * M / k if lam == 0 else None
        if least is not None and inertia < least - tol:
            return [], "reachable by an ideal distribution only: a pair of discs of this plate has more own inertia"
        return [], (
            "reachable by an ideal distribution only: no pair of discs of this plate on arms from the joint "
            "has these mass, first moment and inertia inside the region"
        )
    r, dm = min(candidates)
    return disc_arm_parts(spec, link, dm, r, (du, dv)), None


def parts_moments(parts) -> np.ndarray:
    """(M, u, v, I) (4,) of discs and their arms: each disc m (1, x, y, x^2 + y^2 + a^2 / 2)
    (a = diameter / 2), each arm (the ``arm_*`` keys, absent or 0: none) lambda r (1, x/2,
    y/2, r^2/3 + b^2/12) for its length r towards the disc's centre (x, y)."""
    out = np.zeros(4)
    for q in parts:
        m, r, t, a = q["mass"], q["radius"], q["angle"], q["diameter"] / 2
        x, y = r * math.cos(t), r * math.sin(t)
        out += m * np.array([1.0, x, y, r * r + a * a / 2])
        arm, L, b = q.get("arm_mass", 0.0), q.get("arm_length", 0.0), q.get("arm_width", 0.0)
        if arm > 0 and L > 0:
            out += arm * np.array([1.0, x / 2 * L / r, y / 2 * L / r, L * L / 3 + b * b / 12])
    return out
