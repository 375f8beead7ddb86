"""Clearance of the counterweights: the ``[clearance]`` table (the lowest y the moving
parts may reach, the least gap between parts of different links), how the search
respects it, and the check of a result over the revolution.

    [clearance]
    lowest_y = -0.03   # m: no moving part below this (the frame's x axis is the ground line O1O4)
    gap = 0.005        # m: the least distance between counterweights of different links

**Respected** (``lowest_y``): a disc of radius a on link p, its centre at r from the
link's base joint, has its lowest point at or above y_base(t) - r - a, and the search
keeps r + max(a, b/2) <= R_p (its arm of width b inside too), so the counterweight stays
above ``lowest_y`` at every crank angle when
R_p <= min_t y_base(t) - lowest_y. The base joints' lowest heights are exact: O1 and O4
at 0, O2 at -L1 (the crank turns a full revolution). :func:`respecting` shrinks each
R_p to that: a sufficient rule (a disc that sits above its joint could go lower), so
what it certifies is the best pair within the smaller regions.

**Checked** (both rules): :func:`clearance_check` follows every disc and arm over the
revolution (turned with its link; 3600 crank angles, a point moves at most 2 pi R / 3600
between two, under 0.6 mm for R = 0.3 m) and reports the lowest point reached and the
least gap between counterweights of different links, with whether each rule is met. An
arm is taken as the capsule around its centre line (radius half its width), which holds
the strip: its gaps are at most that much too small, never too large. The gap is a check,
not a constraint of the search (the distance between moving parts is not convex in them).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from ...design import closest_hint
from ...errors import UsageError
from ...io import read_toml
from ...linkages.fourbar.assembly import positions

#: The keys of the ``[clearance]`` table.
KEYS = ("lowest_y", "gap")
#: Crank angles of the check over the revolution.
SAMPLES = 3600
_BASE = {1: "O1", 2: "O2", 3: "O4"}


@dataclasses.dataclass(frozen=True)
class Clearance:
    """``lowest_y`` (m, or None: no rule) and ``gap`` (m >= 0, or None)."""

    lowest_y: float | None = None
    gap: float | None = None

    def to_dict(self) -> dict:
        return {"lowest_y": self.lowest_y, "gap": self.gap}


def parse_clearance(table, where: str) -> Clearance:
    """The :class:`Clearance` of a ``[clearance]`` table (one-line :class:`UsageError` otherwise)."""
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [clearance] must be a table (e.g. lowest_y = -0.03)")
    for key in table:
        if key not in KEYS:
            raise UsageError(f"{where}: [clearance] has an unknown key {key!r}{closest_hint(key, KEYS)}")
    out = {}
    for key in KEYS:
        v = table.get(key)
        if v is None:
            continue
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise UsageError(f"{where}: [clearance] {key} must be a number of metres, got {v!r}")
        if key == "gap" and v < 0:
            raise UsageError(f"{where}: [clearance] gap must be >= 0 m, got {v!r}")
        out[key] = float(v)
    return Clearance(**out)


def load_clearance(path) -> Clearance:
    """The ``[clearance]`` table of the mechanism file ``path`` (no rules when absent)."""
    table = read_toml(path).get("clearance")
    return Clearance() if table is None else parse_clearance(table, str(path))


def base_lowest(x, link: int) -> float:
    """The lowest y (m) of link ``link``'s base joint over the revolution: O1, O4 at 0; O2 at -L1."""
    return -float(x[0]) if link == 2 else 0.0


def respecting(spec, x, clearance: Clearance, where: str):
    """``spec`` (a CounterweightSpec) with each link's radius R_p at most
    min_t y_base(t) - lowest_y (see the module doc); a one-line error when a link that may
    carry a counterweight is left no room."""
    if clearance.lowest_y is None:
        return spec
    radius = list(spec.radius)
    for p in spec.links:
        room = base_lowest(x, p) - clearance.lowest_y
        if not room > 0:
            raise UsageError(
                f"{where}: [clearance] lowest_y = {clearance.lowest_y:g} m leaves link {p} no room for a counterweight "
                f"(its joint {_BASE[p]} itself comes down to y = {base_lowest(x, p):g} m); "
                f"leave link {p} out of [counterweights] links, or lower lowest_y"
            )
        radius[p - 1] = min(radius[p - 1], room)
    return dataclasses.replace(spec, radius=tuple(radius))


def part_paths(x, parts: dict, samples: int = SAMPLES):
    """The counterweights of ``parts`` ({"1": [disc, ...]}) over the revolution: crank
    angles (samples,) rad, and per disc and per arm (link, name, radius m, start, end:
    (samples, 2) m each), every part a capsule: the points within ``radius`` of the
    segment from start to end (a disc: start = end = its centre; an arm: from its joint
    to its disc's centre, radius half its width, which holds the strip)."""
    th = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
    p = {k: np.asarray(v) for k, v in positions(x, th).items()}
    ends = {1: ("O1", "O2"), 2: ("O2", "O3"), 3: ("O4", "O3")}
    out = []
    for link, discs in sorted(((int(k), v) for k, v in parts.items())):
        base, end = (np.broadcast_to(p[n], (samples, 2)) for n in ends[link])
        heading = np.arctan2(end[:, 1] - base[:, 1], end[:, 0] - base[:, 0])
        for k, q in enumerate(discs, 1):
            t = heading + q["angle"]
            centre = base + q["radius"] * np.column_stack([np.cos(t), np.sin(t)])
            if q["diameter"] > 0:
                out.append((link, f"disc {k}", q["diameter"] / 2, centre, centre))
            if q.get("arm_length", 0.0) > 0 and q.get("arm_mass", 0.0) > 0:
                out.append((link, f"arm {k}", q["arm_width"] / 2, base, centre))
    return th, out


def _point_segment(pt, a, b):
    """Distance (samples,) from points ``pt`` to the segments a-b (each (samples, 2))."""
    d = b - a
    n = np.einsum("ij,ij->i", d, d)
    t = np.clip(np.einsum("ij,ij->i", pt - a, d) / np.where(n > 0, n, 1.0), 0.0, 1.0)
    return np.hypot(*(pt - a - t[:, None] * d).T)


def _segment_distance(a1, b1, a2, b2):
    """Distance (samples,) between the segments a1-b1 and a2-b2: 0 where they cross."""

    def cross(o, p, q):
        return (p[:, 0] - o[:, 0]) * (q[:, 1] - o[:, 1]) - (p[:, 1] - o[:, 1]) * (q[:, 0] - o[:, 0])

    crossing = (cross(a1, b1, a2) * cross(a1, b1, b2) < 0) & (cross(a2, b2, a1) * cross(a2, b2, b1) < 0)
    d = np.minimum.reduce(
        [_point_segment(a1, a2, b2), _point_segment(b1, a2, b2), _point_segment(a2, a1, b1), _point_segment(b2, a1, b1)]
    )
    return np.where(crossing, 0.0, d)


def clearance_check(x, parts: dict, clearance: Clearance) -> dict:
    """The lowest point any counterweight (disc or arm) reaches and the least gap between
    counterweights of different links, over the revolution (m, and the crank angle in
    degrees), with each rule met or not (None without the rule)."""
    th, paths = part_paths(x, parts)
    out: dict = {"rule": clearance.to_dict(), "samples": len(th)}
    if not paths:
        return {**out, "lowest_y": None, "least_gap": None, "lowest_y_met": None, "gap_met": None}
    lows = []
    for link, name, a, s, e in paths:
        y = np.minimum(s[:, 1], e[:, 1]) - a
        lows.append((float(np.min(y)), link, name, int(np.argmin(y))))
    low, link, name, k = min(lows)
    out["lowest_y"] = {"y": low, "link": link, "part": name, "theta1_deg": math.degrees(th[k])}
    gaps = []
    for i, (l1, n1, a1, s1, e1) in enumerate(paths):
        for l2, n2, a2, s2, e2 in paths[i + 1 :]:
            if l1 != l2:
                g = _segment_distance(s1, e1, s2, e2) - a1 - a2
                gaps.append((float(np.min(g)), (l1, l2), (n1, n2), math.degrees(th[int(np.argmin(g))])))
    if gaps:
        g, links, names, at = min(gaps)
        out["least_gap"] = {"gap": g, "links": list(links), "parts": list(names), "theta1_deg": at}
    else:
        out["least_gap"] = None
    out["lowest_y_met"] = None if clearance.lowest_y is None else low >= clearance.lowest_y - 1e-12
    out["gap_met"] = None if clearance.gap is None or not gaps else min(gaps)[0] >= clearance.gap
    return out


def clearance_line(check: dict) -> str:
    """One line of the summary on a result's clearance."""
    if check.get("lowest_y") is None:
        return "clearance: no counterweight discs"
    low, rule = check["lowest_y"], check["rule"]
    text = (
        f"clearance: lowest counterweight point y = {low['y'] * 1e3:.1f} mm (link {low['link']}'s "
        f"{low.get('part', 'disc')}, theta1 = {low['theta1_deg']:.1f} deg)"
    )
    if rule["lowest_y"] is not None:
        text += f", rule >= {rule['lowest_y'] * 1e3:.1f} mm: {'met' if check['lowest_y_met'] else 'NOT met'}"
    gap = check.get("least_gap")
    if gap is not None:
        text += f"; least gap between counterweights of links {gap['links'][0]} and {gap['links'][1]} {gap['gap'] * 1e3:.1f} mm"
        if rule["gap"] is not None:
            text += f", rule >= {rule['gap'] * 1e3:.1f} mm: {'met' if check['gap_met'] else 'NOT met (a check only)'}"
    return text
