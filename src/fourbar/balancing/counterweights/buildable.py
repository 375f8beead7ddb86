"""Buildability of any design: can it be made from the original links by adding mass in
their regions, link by link, and with which pair of discs on arms (:func:`buildability`)."""

from __future__ import annotations

import math

import numpy as np

from .parts import pair_parts
from .spec import counterweight_spec

#: Relative slack in membership tests (solver round-off is about 1e-9).
_REL_TOL = 1e-7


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


def buildability(design, mech, spec=None) -> dict:
    """Per link, can ``design`` (16,) be built from ``mech``'s original link by adding mass in its region?

    Returns a JSON-able dict ``{"buildable": bool, "ground_length_changed": bool, "spec": {...},
    "links": {"1": {...}, ...}}``; per link: ``buildable``, ``why`` (short codes: "length",
    "not allowed", "lighter", "too heavy", "inertia", "outside"), ``reason`` (None or the
    sentences), ``added`` (dm, du, dv, dI against the original body), ``parts`` (a pair
    of plate discs on arms, when one makes it: :func:`.parts.pair_parts`) and
    ``plate_reason`` (why no pair does, when only an ideal distribution would). A changed length is reported together with what the
    masses would need on the original body.
    """
    spec = counterweight_spec(mech) if spec is None else spec
    x = np.asarray(design, dtype=np.float64)
    layout = mech.model.inertial_layout()
    delta = (layout.parameters(x) - layout.parameters(mech.original)).reshape(3, 4)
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
            entry["parts"], entry["plate_reason"] = pair_parts(delta[p - 1], spec, p)
        links[str(p)] = entry
    ground = bool(abs(x[3] - mech.original[3]) > 1e-9 * mech.original[3])
    return {
        "buildable": bool(not ground and all(v["buildable"] for v in links.values())),
        "ground_length_changed": ground,
        "spec": spec.to_dict(),
        "links": links,
    }
