"""What a workshop gets from a counterweight result: ``parts.csv`` and ``parts.dxf``.

Frames and senses, stated once (docs/counterweights.md): each link's frame has its origin
at the link's base joint (O1 crank, O2 coupler, O4 rocker), x along the link towards its
other joint (O2, O3, O3), y normal to it, counter-clockwise *seen from the front*; the
front face is the one a viewer of ``fourbar draw`` sees (the mechanism's plane seen from
+z), the back face the other. A disc's position is (x, y) in that frame, in mm, and also
its distance from the joint and its angle from the link line (degrees, counter-clockwise
seen from the front). Positions are of the disc's centre; discs are solid, cut from the
plate of the ``[counterweights]`` table. Each disc hangs on its arm: a strip of the
arm's width from the joint's centre to the disc's centre, on the disc's face (disc and
arm one piece of plate, or the arm a bar of the ``arm_mass_per_length``).

A counter-rotor (``optimize --counter-rotor``) adds the rocker's gear to ``LINK3`` (its pitch
circle on O4, layer ``GEAR``) and a block ``ROTOR``: the disc (layer ``ROTOR``) and its gear's
pitch circle about its axis, both dimensioned, its axis' place from O1 written beside it.

The DXF has one block per link (``LINK1``, ``LINK2``, ``LINK3``), drawn in the link's own
frame and inserted side by side along x: the bar as its centre line from the joint (a
circle marks each joint) to its other joint, each disc as a circle and its arm as the
strip's outline (front face: layer ``FRONT``, back face: layer ``BACK``), a diameter
dimension on each disc, an aligned dimension of its arm's length and linear dimensions
of its centre from the joint along and across the link. Units: mm.
"""

from __future__ import annotations

import csv
import io
import math
from pathlib import Path

from ...io import atomic_write_bytes, atomic_write_text

__all__ = ["PARTS_COLUMNS", "parts_rows", "rotor_rows", "write_parts_csv", "write_parts_dxf", "LINK_NAMES", "JOINTS"]

LINK_NAMES = {1: "crank", 2: "coupler", 3: "rocker"}
JOINTS = {1: ("O1", "O2"), 2: ("O2", "O3"), 3: ("O4", "O3")}
#: The columns of parts.csv, in order.
PARTS_COLUMNS = (
    "link",
    "link_name",
    "joint",
    "part",
    "face",
    "material_density_kg_m3",
    "thickness_mm",
    "diameter_mm",
    "mass_kg",
    "x_mm",
    "y_mm",
    "distance_mm",
    "angle_deg",
    "arm_length_mm",
    "arm_width_mm",
    "arm_mass_kg",
)


def parts_rows(result: dict) -> list[dict]:
    """One row per disc (and its arm) of a counterweight result (``run_counterweights``), in the frames above."""
    spec = result["counterweights"]["spec"]
    rows = []
    for p, link in result["counterweights"]["links"].items():
        for k, q in enumerate(link["parts"], 1):
            r, a = q["radius"], q["angle"]
            rows.append(
                {
                    "link": int(p),
                    "link_name": LINK_NAMES.get(int(p), f"link {p}"),
                    "joint": JOINTS.get(int(p), ("", ""))[0],
                    "part": f"disc {k}",
                    "face": q["face"],
                    "material_density_kg_m3": spec["density"],
                    "thickness_mm": 1e3 * q["thickness"],
                    "diameter_mm": 1e3 * q["diameter"],
                    "mass_kg": q["mass"],
                    "x_mm": 1e3 * r * math.cos(a),
                    "y_mm": 1e3 * r * math.sin(a),
                    "distance_mm": 1e3 * r,
                    "angle_deg": math.degrees(a),
                    "arm_length_mm": 1e3 * q.get("arm_length", 0.0),
                    "arm_width_mm": 1e3 * q.get("arm_width", 0.0),
                    "arm_mass_kg": q.get("arm_mass", 0.0),
                }
            )
    return rows


def rotor_rows(result: dict) -> list[dict]:
    """A counter-rotor's two rows: the rocker's gear (link 3's frame, centred on O4; its
    face width as the thickness, its pitch diameter as the diameter) and the rotor disc
    ("link 4", the frame: x, y of its axis from O1 in the mechanism's frame). Empty
    without a rotor, or when the run found it does not pay (not fitted)."""
    c = result.get("counter_rotor")
    if not c or not c["fitted"]:
        return []
    p, spec = c["parts"], c["spec"]
    empty = {"face": "", "arm_length_mm": 0.0, "arm_width_mm": 0.0, "arm_mass_kg": 0.0}
    gear = {
        **empty,
        "link": 3,
        "link_name": "rocker",
        "joint": "O4",
        "part": f"rocker gear, pitch radius {1e3 * p['rocker_pitch_radius']:.3f} mm, meshing at {p['direction_deg']:g} deg",
        "material_density_kg_m3": spec["density"],
        "thickness_mm": 1e3 * spec["gear_width"],
        "diameter_mm": 2e3 * p["rocker_pitch_radius"],
        "mass_kg": p["rocker_gear_mass"],
        "x_mm": 0.0,
        "y_mm": 0.0,
        "distance_mm": 0.0,
        "angle_deg": 0.0,
    }
    ax, ay = p["axis"]
    rotor = {
        **empty,
        "link": 4,
        "link_name": "frame",
        "joint": "O1",
        "part": f"counter-rotor disc, J {p['inertia']:.6g} kg m^2, its gear's pitch radius "
        f"{1e3 * p['rotor_pitch_radius']:.3f} mm, ratio {p['ratio']:g}",
        "material_density_kg_m3": spec["density"],
        "thickness_mm": 1e3 * p["thickness"],
        "diameter_mm": 1e3 * p["diameter"],
        "mass_kg": p["mass"],
        "x_mm": 1e3 * ax,
        "y_mm": 1e3 * ay,
        "distance_mm": 1e3 * math.hypot(ax, ay),
        "angle_deg": math.degrees(math.atan2(ay, ax)),
    }
    return [gear, rotor]


def write_parts_csv(path: Path, result: dict) -> None:
    """``parts.csv``: :data:`PARTS_COLUMNS`, a row per disc (full precision: ``repr`` of each
    float), then a counter-rotor's (:func:`rotor_rows`)."""
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=PARTS_COLUMNS, lineterminator="\n")
    w.writeheader()
    for row in parts_rows(result) + rotor_rows(result):
        w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    atomic_write_text(path, buf.getvalue())


def _strip(end, length, width) -> list:
    """The corners (mm) of an arm: a rectangle of ``width`` from the joint (0, 0) to ``end``."""
    x, y = end
    n = (-y / length * width / 2, x / length * width / 2)
    return [(n[0], n[1]), (x + n[0], y + n[1]), (x - n[0], y - n[1]), (-n[0], -n[1])]


def write_parts_dxf(path: Path, result: dict, lengths: dict) -> None:
    """``parts.dxf`` (ezdxf, mm): each link with its discs, dimensioned; ``lengths`` maps
    a link number to its length (m)."""
    import ezdxf  # loaded when a counterweight result is written

    doc = ezdxf.new("R2010", setup=True)
    doc.units = ezdxf.units.MM
    for name, colour in (
        ("LINK", 7),
        ("FRONT", 1),
        ("BACK", 5),
        ("DIMENSIONS", 3),
        ("TEXT", 7),
        ("GEAR", 6),
        ("ROTOR", 4),
    ):
        doc.layers.add(name, color=colour)
    msp = doc.modelspace()
    rows = parts_rows(result)
    extra = rotor_rows(result)  # a counter-rotor's gear and disc, if it has one
    gear, rotor = (extra[0], extra[1]) if extra else (None, None)
    x0 = 0.0
    for p in sorted(lengths):
        L = 1e3 * lengths[p]
        discs = [r for r in rows if r["link"] == p]
        left = min([0.0] + [r["x_mm"] - r["diameter_mm"] / 2 for r in discs])  # a disc behind the joint
        right = max([L] + [r["x_mm"] + r["diameter_mm"] / 2 for r in discs])
        x0 -= left
        start, end = JOINTS.get(p, ("joint", "joint"))
        blk = doc.blocks.new(f"LINK{p}")  # the link in its own frame: a workshop moves it whole
        blk.add_line((0, 0), (L, 0), dxfattribs={"layer": "LINK"})
        blk.add_circle((0, 0), 2.0, dxfattribs={"layer": "LINK"})
        blk.add_circle((L, 0), 2.0, dxfattribs={"layer": "LINK"})
        blk.add_text(
            f"link {p} ({LINK_NAMES.get(p, '')}): {start} at the origin, {end} at {L:.1f} mm; seen from the front",
            height=3.0,
            dxfattribs={"layer": "TEXT", "insert": (0, -15.0)},
        )
        for r in discs:
            c = (r["x_mm"], r["y_mm"])
            if r["diameter_mm"] > 0:
                blk.add_circle(c, r["diameter_mm"] / 2, dxfattribs={"layer": r["face"].upper()})
            if r["arm_length_mm"] > 0 and r["arm_mass_kg"] > 0:
                blk.add_lwpolyline(
                    _strip(c, r["arm_length_mm"], r["arm_width_mm"]),
                    close=True,
                    dxfattribs={"layer": r["face"].upper()},
                )
                blk.add_aligned_dim(
                    p1=(0, 0), p2=c, distance=r["arm_width_mm"] / 2 + 4.0, dxfattribs={"layer": "DIMENSIONS"}
                ).render()
                blk.add_text(
                    f"arm {r['arm_length_mm']:.1f} x {r['arm_width_mm']:g} mm, {r['arm_mass_kg']:.4g} kg",
                    height=2.5,
                    dxfattribs={"layer": "TEXT", "insert": (c[0] / 2, c[1] / 2 - r["arm_width_mm"] / 2 - 4.0)},
                )
            if r["diameter_mm"] > 0:  # (a bare arm, its disc of no mass, has neither)
                blk.add_text(
                    f"{r['part']} {r['face']}: {r['mass_kg']:.4g} kg, t {r['thickness_mm']:g} mm",
                    height=2.5,
                    dxfattribs={"layer": "TEXT", "insert": (c[0], c[1] + r["diameter_mm"] / 2 + 2.0)},
                )
                blk.add_diameter_dim(
                    c, radius=r["diameter_mm"] / 2, angle=45.0, dxfattribs={"layer": "DIMENSIONS"}
                ).render()
            blk.add_linear_dim(base=(0, -8.0), p1=(0, 0), p2=c, dxfattribs={"layer": "DIMENSIONS"}).render()
            blk.add_linear_dim(
                base=(c[0] + 8.0, 0), p1=(c[0], 0), p2=c, angle=90, dxfattribs={"layer": "DIMENSIONS"}
            ).render()
        if p == 3 and gear:  # the rocker's gear, centred on O4
            blk.add_circle((0, 0), gear["diameter_mm"] / 2, dxfattribs={"layer": "GEAR"})
            blk.add_text(
                gear["part"], height=2.5, dxfattribs={"layer": "TEXT", "insert": (0, gear["diameter_mm"] / 2 + 2.0)}
            )
            blk.add_diameter_dim(
                (0, 0), radius=gear["diameter_mm"] / 2, angle=135.0, dxfattribs={"layer": "DIMENSIONS"}
            ).render()
        msp.add_blockref(f"LINK{p}", (x0, 0))
        x0 += right + 60.0
    if rotor:  # the counter-rotor in its own frame: its axis at the origin
        blk = doc.blocks.new("ROTOR")
        r_disc, r_gear = rotor["diameter_mm"] / 2, 1e3 * result["counter_rotor"]["parts"]["rotor_pitch_radius"]
        blk.add_circle((0, 0), r_disc, dxfattribs={"layer": "ROTOR"})
        blk.add_circle((0, 0), r_gear, dxfattribs={"layer": "GEAR"})
        blk.add_circle((0, 0), 2.0, dxfattribs={"layer": "ROTOR"})
        blk.add_diameter_dim((0, 0), radius=r_disc, angle=45.0, dxfattribs={"layer": "DIMENSIONS"}).render()
        blk.add_diameter_dim((0, 0), radius=r_gear, angle=135.0, dxfattribs={"layer": "DIMENSIONS"}).render()
        blk.add_text(
            f"{rotor['part']}: {rotor['mass_kg']:.4g} kg, t {rotor['thickness_mm']:.2f} mm; axis at "
            f"({rotor['x_mm']:.1f}, {rotor['y_mm']:.1f}) mm from O1",
            height=3.0,
            dxfattribs={"layer": "TEXT", "insert": (-r_disc, -r_disc - 10.0)},
        )
        msp.add_blockref("ROTOR", (x0 + r_disc, 0))
    buf = io.StringIO()
    doc.write(buf)
    atomic_write_bytes(path, buf.getvalue().encode("utf-8"))
