"""Links given as what they are made of: uniform bars of a cross-section and a material.

A four-bar mechanism file may say, instead of each link's m, J, d and alpha::

    [bars]
    width = 0.030        # m, across the link (a number, or a list for links 1, 2, 3)
    thickness = 0.008    # m, out of the plane (the same forms)
    density = 7850       # kg/m^3 (the same forms; default steel)
    links = [1, 2, 3]    # which links are bars (default all three)

A bar of length L (the link's L1, L2 or L3), width w and thickness t is a uniform
rectangle along the link from its base joint: m = rho w t L, its centre at d = L / 2 on
the link line (alpha = 0) and J = m (L^2 + w^2) / 12 about it. Its m, J, d and alpha are
then computed, not typed: ``[design]`` must leave them out (it keeps the lengths, and
the m, J, d, alpha of links that are not bars). Fixed parts (``[[parts]]``) add to the
bars as to any link; the counterweights' arms default to the bar's section.
"""

from __future__ import annotations

import math
from typing import Any

from .design import closest_hint
from .errors import UsageError

__all__ = ["KEYS", "bar_values", "bar_section", "link_list"]

#: The keys of a ``[bars]`` table.
KEYS = ("width", "thickness", "density", "links")
STEEL = 7850.0
_LENGTH = {1: "L1", 2: "L2", 3: "L3"}


def _per_link(value: Any, key: str, where: str, default: float | None) -> tuple[float, float, float]:
    if value is None:
        if default is None:
            raise UsageError(f"{where}: [bars] needs {key} (m): a number, or a list for links 1, 2, 3")
        value = default
    values = [value] * 3 if isinstance(value, (int, float)) and not isinstance(value, bool) else value
    if not (
        isinstance(values, list)
        and len(values) == 3
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and v > 0 for v in values)
    ):
        raise UsageError(
            f"{where}: [bars] {key} must be a positive number or a list of 3 (links 1, 2, 3), got {value!r}"
        )
    return (float(values[0]), float(values[1]), float(values[2]))


def link_list(table: dict, name: str, where: str) -> tuple[int, ...]:
    """The ``links`` of the table ``[name]`` (default all three), checked: distinct links among
    1, 2, 3 (the four-bar's moving links), in the table's order (lists as long as ``links``
    follow it); a one-line :class:`UsageError` otherwise."""
    links = table.get("links", [1, 2, 3])
    if not (
        isinstance(links, list)
        and links
        and all(isinstance(p, int) and not isinstance(p, bool) and p in (1, 2, 3) for p in links)
        and len(set(links)) == len(links)
    ):
        raise UsageError(f"{where}: [{name}] links must be a list of distinct links among 1, 2, 3, got {links!r}")
    return tuple(links)


def bar_section(table: Any, where: str) -> dict[int, tuple[float, float, float]]:
    """Per bar link: (width m, thickness m, density kg/m^3) of a ``[bars]`` table, checked."""
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [bars] must be a table (width, thickness, density, links)")
    for key in table:
        if key not in KEYS:
            raise UsageError(f"{where}: [bars] has an unknown key {key!r}{closest_hint(str(key), KEYS)}")
    width = _per_link(table.get("width"), "width", where, None)
    thickness = _per_link(table.get("thickness"), "thickness", where, None)
    density = _per_link(table.get("density"), "density", where, STEEL)
    return {p: (width[p - 1], thickness[p - 1], density[p - 1]) for p in sorted(link_list(table, "bars", where))}


def bar_values(table: Any, design: dict, where: str) -> dict[str, float]:
    """The m, J, d and alpha of every bar of ``table`` from the lengths of ``design`` (the
    ``[design]`` table, which must not give them): {name: value}, SI units."""
    out: dict[str, float] = {}
    for p, (w, t, rho) in bar_section(table, where).items():
        given = [n for n in (f"m{p}", f"J{p}", f"d{p}", f"alpha{p}") if n in design]
        if given:
            raise UsageError(
                f"{where}: link {p} is a bar of [bars] (its m, J, d, alpha follow from its section), "
                f"but [design] gives {', '.join(given)} too: leave them out, or the link out of [bars] links"
            )
        L = design.get(_LENGTH[p])
        if isinstance(L, bool) or not isinstance(L, (int, float)) or not (math.isfinite(L) and L > 0):
            raise UsageError(f"{where}: link {p} is a bar: [design] needs its length {_LENGTH[p]} > 0 (m), got {L!r}")
        if w >= L:
            raise UsageError(
                f"{where}: [bars] width of link {p} = {w:g} m is not below its length {_LENGTH[p]} = {L:g} m "
                "(widths are in metres)"
            )
        m = rho * w * t * float(L)
        out.update({f"m{p}": m, f"J{p}": m * (float(L) ** 2 + w * w) / 12.0, f"d{p}": float(L) / 2.0, f"alpha{p}": 0.0})
    return out
