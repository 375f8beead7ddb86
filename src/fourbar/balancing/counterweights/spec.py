"""The ``[counterweights]`` table of a mechanism file: where and how much mass each link may
receive, and the plate the discs are cut from (:class:`CounterweightSpec`)."""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass

from ...bars import bar_section, link_list
from ...design import DESIGN_VARIABLES
from ...io import UsageError, read_toml

#: Default plate: steel, 10 mm.
STEEL_DENSITY = 7850.0
PLATE_THICKNESS = 0.01
#: Densities of materials, kg/m^3: from aerographene to osmium; outside them only a typo.
MATERIAL_DENSITY = (0.16, 22590.0)
#: The mechanism-file keys of the [counterweights] table.
KEYS = ("links", "radius", "max_mass", "density", "thickness", "arm_mass_per_length", "arm_width")
_LINK_LENGTH = {1: "L1", 2: "L2", 3: "L3"}


@dataclass(frozen=True)
class CounterweightSpec:
    """Where and how much mass each link may receive (tuples of 3, links 1..3).

    ``links``: the links that may carry a counterweight; ``radius`` R_p (m), ``max_mass``
    M_p (kg, discs and arms together); ``density`` (kg/m^3) and ``thickness`` (m) of the
    plate the discs are cut from; ``arm_mass_per_length`` lambda_p (kg/m) and
    ``arm_width`` b_p (m) of the arm from the base joint that carries each disc (0: no
    arms, the discs taken as fixed to the link where they are).
    """

    links: tuple
    radius: tuple
    max_mass: tuple
    density: float = STEEL_DENSITY
    thickness: float = PLATE_THICKNESS
    arm_mass_per_length: tuple = (0.0, 0.0, 0.0)
    arm_width: tuple = (0.0, 0.0, 0.0)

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
            "arm_mass_per_length": list(self.arm_mass_per_length),
            "arm_width": list(self.arm_width),
        }


def _per_link(value, name, where, links, default):
    """A number (every link), a list of 3 (links 1, 2, 3) or a list as long as ``links``
    (in their order; the others keep ``default``) -> a tuple of 3."""
    value = default if value is None else value
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = [value] * 3
    if isinstance(value, list) and len(value) == len(links) != 3:
        full = list(default)
        for p, v in zip(links, value):
            full[p - 1] = v
        value = full
    if not (
        isinstance(value, list)
        and len(value) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value)
    ):
        said = f"a list of {len(links)} (links {', '.join(map(str, links))}) or " if len(links) != 3 else ""
        raise UsageError(
            f"{where}: [counterweights] {name} must be a number, {said}a list of 3 numbers "
            f"(links 1, 2, 3), got {value!r}"
        )
    if not all(math.isfinite(v) and v >= 0 for v in value):
        raise UsageError(f"{where}: [counterweights] {name} must be finite and >= 0, got {value!r}")
    return tuple(float(v) for v in value)


def _positive(table, key, default, where):
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (math.isfinite(v) and v > 0):
        raise UsageError(f"{where}: [counterweights] {key} must be a positive number, got {v!r}")
    return float(v)


def counterweight_spec(mech, table=None, where="[counterweights]", bars=None) -> CounterweightSpec:
    """The :class:`CounterweightSpec` of a ``[counterweights]`` table (dict) on ``mech``.

    Defaults: all three links; R_p = the link's length; M_p = 1.5 x the link's own mass;
    steel (7850 kg/m^3), 10 mm plate; arms as heavy per metre as the link's own bar
    (m_p / L_p of the original design, the bar without fixed parts), cut from the plate
    (width lambda_p / (density thickness)); for a link given as a bar (``bars``: link ->
    (width, thickness, density), :func:`fourbar.bars.bar_section`) an arm of its section.
    Raises :class:`fourbar.io.UsageError` (one line).
    """
    table = {} if table is None else table
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [counterweights] must be a table")
    for key in table:
        if key not in KEYS:
            close = difflib.get_close_matches(str(key), KEYS, n=1, cutoff=0.0)
            raise UsageError(f"{where}: [counterweights] has an unknown key {key!r}; did you mean {close[0]!r}?")
    links = link_list(table, "counterweights", where)
    x = mech.original
    lengths = [float(x[DESIGN_VARIABLES.index(_LINK_LENGTH[p])]) for p in (1, 2, 3)]
    radius = _per_link(table.get("radius"), "radius", where, links, lengths)
    max_mass = _per_link(table.get("max_mass"), "max_mass", where, links, [1.5 * float(m) for m in x[7:10]])
    for name, values in (("radius", radius), ("max_mass", max_mass)):  # a link that may carry one needs room
        for p in links:
            if not values[p - 1] > 0:
                raise UsageError(f"{where}: [counterweights] {name} of link {p} must be > 0, got {values[p - 1]!r}")
    density = _positive(table, "density", STEEL_DENSITY, where)
    lo, hi = MATERIAL_DENSITY
    if not lo <= density <= hi:
        raise UsageError(
            f"{where}: [counterweights] density = {density:g} kg/m^3: no material has it "
            f"(they span {lo:g} to {hi:g} kg/m^3, aerographene to osmium)"
        )
    thickness = _positive(table, "thickness", PLATE_THICKNESS, where)
    shortest = min(links, key=lambda p: float(x[DESIGN_VARIABLES.index(_LINK_LENGTH[p])]))
    length = float(x[DESIGN_VARIABLES.index(_LINK_LENGTH[shortest])])
    if thickness > length:
        raise UsageError(
            f"{where}: [counterweights] thickness = {thickness:g} m: a plate thicker than link {shortest} "
            f"is long ({_LINK_LENGTH[shortest]} = {length:g} m); thickness is in metres"
        )
    bar = [float(m) / L for m, L in zip(x[7:10], lengths)]
    cut = [None, None, None]  # the bars' own widths, where the links are bars
    for p, (w, t, rho) in (bars or {}).items():
        bar[p - 1], cut[p - 1] = rho * w * t, w
    arm = _per_link(table.get("arm_mass_per_length"), "arm_mass_per_length", where, links, bar)
    plate = [a / (density * thickness) if c is None else c for a, c in zip(arm, cut)]
    width = _per_link(table.get("arm_width"), "arm_width", where, links, plate)
    for p in links:
        if width[p - 1] >= radius[p - 1]:
            raise UsageError(
                f"{where}: [counterweights] arm_width of link {p} = {width[p - 1]:g} m is not below its "
                f"radius {radius[p - 1]:g} m: no arm fits (widths are in metres)"
            )
    return CounterweightSpec(tuple(sorted(links)), radius, max_mass, density, thickness, arm, width)


def load_counterweights(path, mech) -> CounterweightSpec:
    """The spec of the ``[counterweights]`` table of the mechanism file ``path`` (defaults
    when absent; arms of the bars' section where ``[bars]`` gives the links)."""
    data = read_toml(path)
    bars = bar_section(data["bars"], str(path)) if "bars" in data else None
    return counterweight_spec(mech, data.get("counterweights", {}), str(path), bars)
