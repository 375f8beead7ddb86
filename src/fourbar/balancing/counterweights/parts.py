"""The parts: a pair of identical plate discs with given moments (:func:`plate_parts`), and
the moments of discs (:func:`parts_moments`)."""

from __future__ import annotations

import math

import numpy as np

from .spec import CounterweightSpec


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
