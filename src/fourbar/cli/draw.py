"""``fourbar draw``: the linkage at one crank angle, and an animated revolution."""

from __future__ import annotations

import math
from pathlib import Path

from .. import registry
from ..design import InfeasibleDesign
from ..fixed_parts import FixedPart, WithFixedParts, parse_parts
from ..grid import G
from ..io import UsageError, _read_json, read_design_source, read_result_json
from .common import _linkage, _one_design, _output_file, grid_of, motion_text, parts_lines

_PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def _discs(path) -> dict | None:
    """A counterweight result's discs per link ({"1": [disc, ...]}, as result.json holds
    them), None for any other result."""
    _, data = _read_json(path, "result")
    links = ((data.get("counterweights") or {}).get("links") or {}) if isinstance(data, dict) else {}
    discs = {p: link["parts"] for p, link in links.items() if link.get("parts")}
    return discs or None


def _rotor(path) -> dict | None:
    """A counter-rotor result's fitted rotor (result.json's ``counter_rotor.parts``), None otherwise."""
    _, data = _read_json(path, "result")
    c = (data.get("counter_rotor") or {}) if isinstance(data, dict) else {}
    return c["parts"] if c.get("fitted") else None


def _designs_to_draw(args, model):
    """([(label, x)], rpm, title, model, g, discs) from RESULT.json (discs: a counterweight
    result's, on the optimised design), else :func:`_one_design`."""
    if sum(bool(a) for a in (args.result, args.mechanism, args.design)) > 1:
        raise UsageError("give one of RESULT.json, --mechanism or --design")
    if args.result:
        x, x0, rpm, name, _ = read_result_json(args.result)
        rpm = args.rpm if args.rpm is not None else rpm
        src = read_design_source(args.result)
        parts = parse_parts(list(src.parts), model, str(args.result)) if src.parts else ()
        rotor = _rotor(args.result)
        if rotor is not None:  # its gear is a part of the rocker
            parts = (
                *parts,
                FixedPart(3, rotor["rocker_gear_mass"], (0.0, 0.0), rotor["rocker_gear_inertia"], "rocker gear"),
            )
        if parts:  # a result's designs are its bars
            model = WithFixedParts(model, parts)
        discs = _discs(args.result)
        return [("original", x0), ("with counterweights" if discs else "optimised", x)], rpm, name, model, src.g, discs
    x, rpm, label, _, model, g = _one_design(args, model)
    return [(label, x)], rpm, label, model, g, None


def run(args):
    out = Path(args.out) if args.out else (None if args.animate else Path("mechanism.png"))
    if out is not None and out.suffix.lower() not in _PICTURE_SUFFIXES:
        raise UsageError(f"--out must end in {', '.join(_PICTURE_SUFFIXES)}, got {out.name!r}")
    if args.animate and Path(args.animate).suffix.lower() != ".gif":
        raise UsageError(f"--animate must end in .gif, got {Path(args.animate).name!r}")
    _output_file(out, "--out")
    _output_file(args.animate, "--animate")
    model = registry.get(_linkage(args))  # --linkage, --mechanism, --design and RESULT must agree
    designs, rpm, name, model, g, discs = _designs_to_draw(args, model)
    print(f"{name} at {motion_text(rpm, g)}, crank at {args.angle:g} deg")
    for line in parts_lines(model):
        print(line)
    for label, x in designs:
        try:
            model.check_design(x, **grid_of(model, rpm, g))
        except InfeasibleDesign as e:  # one line on why not, naming the design
            raise UsageError(f"{label}: {e}") from None
        print(f"{label}: {model.facts_line(model.kinematic_facts(x))}")
    for p, parts in (discs or {}).items():
        print(
            f"counterweight on link {p}: {len(parts)} discs of {sum(q['mass'] for q in parts):.4g} kg, "
            f"diameter {parts[0]['diameter'] * 1e3:.1f} mm (drawn grey)"
        )
    extra = {"parts": discs} if discs else {}  # only a counterweight result has discs to draw
    rotor = _rotor(args.result) if args.result else None
    if rotor is None and hasattr(model, "rotor"):  # a mechanism file's machine with its counter-rotor
        rotor = model.rotor.parts(model.inertia, float(designs[-1][1][3]))
    if rotor is not None:
        extra["rotor"] = rotor
        print(
            f"counter-rotor: J_r {rotor['inertia']:.4g} kg m^2, a disc of {rotor['diameter'] * 1e3:.0f} mm on "
            f"({rotor['axis'][0] * 1e3:.0f}, {rotor['axis'][1] * 1e3:.0f}) mm, k = {rotor['ratio']:g} (drawn purple)"
        )
    if out is not None:
        model.comparison_figure(out, designs, math.radians(args.angle), title=f"{name}, {rpm:g} rpm", **extra)
        print(f"wrote {out}")
    if args.animate:
        motion = {} if g == G else {"g": g}  # a registered linkage's animate may predate g
        shown = model.animate(args.animate, designs, rpm=rpm, frames=args.frames, **motion, **extra)
        print(f"wrote {args.animate} ({' and '.join(shown)}, {args.frames} frames, {rpm:g} rpm)")
    return 0
