"""Fixed parts on the links: a tool, a bearing, a clamp that no optimisation changes.

A mechanism file lists them as ``[[parts]]`` tables::

    [[parts]]
    link = 3            # 1 crank, 2 coupler, 3 rocker (the four-bar's numbering; the
                        # slider-crank's: 1 crank, 2 rod, 3 slider)
    mass = 0.4          # kg
    at = [0.20, 0.0]    # m, in the link frame: along the link from its base joint (O1,
                        # O2, O4), then normal to it, counter-clockwise
    inertia = 0.0       # kg m^2 about the part's own mass centre (optional, default 0)
    name = "tool"       # optional

The design vector then describes the *bar* of each link (its m, J, d, alpha): the
bounds, the default box, the counterweight caps and every optimiser act on the bar, and
every evaluation adds the parts. In the inertial parameters of a turning link (m, u, v, I
about its base joint, :mod:`fourbar.balancing.layout`) a part adds

    (m_f, m_f a_x, m_f a_y, J_f + m_f (a_x^2 + a_y^2)),

the sum of bodies being exact; a body that only translates (the slider) takes its mass
only. :class:`WithFixedParts` is the mechanism's :class:`~fourbar.model.LinkageModel`
when it has parts (``mech.model``): its evaluator, certificate and layout include them.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from .design import InfeasibleDesign, closest_hint
from .grid import G
from .io import UsageError
from .model import LinkageModel

__all__ = ["FixedPart", "parse_parts", "parts_parameters", "WithFixedParts", "PART_KEYS"]

#: The keys of a ``[[parts]]`` table.
PART_KEYS = ("link", "mass", "at", "inertia", "name")


@dataclasses.dataclass(frozen=True)
class FixedPart:
    """One fixed part: ``link`` (1..n), ``mass`` kg, ``at`` (x, y) m in the link frame,
    ``inertia`` kg m^2 about its own mass centre, ``name``."""

    link: int
    mass: float
    at: tuple[float, float] = (0.0, 0.0)
    inertia: float = 0.0
    name: str = ""

    def to_dict(self) -> dict:
        return {"link": self.link, "mass": self.mass, "at": list(self.at), "inertia": self.inertia, "name": self.name}


def _number(v: Any, what: str, where: str, *, positive: bool) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or v < 0 or (positive and v == 0):
        raise UsageError(f"{where}: {what} must be a {'positive' if positive else 'non-negative'} number, got {v!r}")
    return float(v)


def parse_parts(tables: Any, model: LinkageModel, where: str) -> tuple[FixedPart, ...]:
    """The ``[[parts]]`` tables of a mechanism file, checked (one-line :class:`UsageError` each)."""
    layout = model.inertial_layout()
    if layout is None:
        raise UsageError(f"{where}: [[parts]]: the {model.name} does not declare its links, so it takes no fixed parts")
    if not isinstance(tables, list):
        raise UsageError(f"{where}: parts must be [[parts]] tables (one per part), not a single [parts] table")
    out = []
    n = len(layout.links)
    for k, t in enumerate(tables, 1):
        w = f"{where}: [[parts]] #{k}"
        if not isinstance(t, dict):
            raise UsageError(f"{w}: must be a table (link, mass, at, inertia, name)")
        for key in t:
            if key not in PART_KEYS:
                raise UsageError(f"{w}: unknown key {key!r}{closest_hint(key, PART_KEYS)}")
        link = t.get("link")
        if isinstance(link, bool) or not isinstance(link, int) or not 1 <= link <= n:
            names = ", ".join(f"{p} {lk.name}" for p, lk in enumerate(layout.links, 1))
            raise UsageError(f"{w}: link must be one of {names}, got {link!r}")
        if "mass" not in t:
            raise UsageError(f"{w}: no mass (kg)")
        mass = _number(t["mass"], "mass (kg)", w, positive=True)
        at = t.get("at", [0.0, 0.0])
        if (
            not isinstance(at, list)
            or len(at) != 2
            or not all(not isinstance(a, bool) and isinstance(a, (int, float)) and math.isfinite(a) for a in at)
        ):
            raise UsageError(f"{w}: at must be [along, normal] in m in the link frame, got {at!r}")
        inertia = _number(t.get("inertia", 0.0), "inertia (kg m^2 about its own centre)", w, positive=False)
        name = t.get("name", "")
        if not isinstance(name, str):
            raise UsageError(f"{w}: name must be a string, got {name!r}")
        out.append(FixedPart(link, mass, (float(at[0]), float(at[1])), inertia, name))
    return tuple(out)


def parts_parameters(parts, layout) -> np.ndarray:
    """The inertial parameters (P,) that ``parts`` add to ``layout``'s links."""
    phi = np.zeros(layout.width)
    for part in parts:
        link, k = layout.links[part.link - 1], layout.offsets[part.link - 1]
        phi[k] += part.mass
        if link.turns:
            ax, ay = part.at
            phi[k + 1] += part.mass * ax
            phi[k + 2] += part.mass * ay
            phi[k + 3] += part.inertia + part.mass * (ax * ax + ay * ay)
    return phi


#: What a wrapped model shares with its linkage's model unchanged.
_SHARED = (
    "name",
    "design_variables",
    "responses",
    "units",
    "series_units",
    "kinematics",
    "simulate_columns",
    "benchmark",
    "original",
    "rpm",
    "bounds",
    "default_bounds",
    "cases",
    "panels",
    "picture_angle",
    "file_tables",
    "transmission_rule",
    "reproduce_runs",
    "resultants",
    "first_kernels",
)


class WithFixedParts(LinkageModel):
    """A linkage's model whose designs are the bars, with ``parts`` added to every evaluation.

    Names, units, cases, boxes, kinematic facts and pictures are the linkage's; the
    evaluator, the inertial layout and the certificate carry the parts.
    """

    def __init__(self, base: LinkageModel, parts):
        layout = base.inertial_layout()
        if layout is None:
            raise UsageError(f"the {base.name} does not declare its links, so it takes no fixed parts")
        self.base, self.parts = base, tuple(parts)
        for attr in _SHARED:
            setattr(self, attr, getattr(base, attr))
        self._layout = dataclasses.replace(layout, fixed=tuple(parts_parameters(self.parts, layout)))

    def __repr__(self) -> str:
        return f"<LinkageModel {self.name!r} ({self.benchmark}) with {len(self.parts)} fixed part(s)>"

    def __reduce__(self) -> Any:
        return (WithFixedParts, (self.base, self.parts))

    def _bars_physical(self, A: np.ndarray) -> np.ndarray:
        """Rows of ``A`` (n, d) whose bars are physical (finite; m, J > 0; d >= 0): (n,) bool."""
        ok = np.all(np.isfinite(A), axis=1)
        for link in self._layout.links:
            ok &= A[:, link.m] > 0
            if link.turns:
                _, iJ, id_ = link.rotation
                ok &= (A[:, iJ] > 0) & (A[:, id_] >= 0)
        return ok

    # -- the evaluator, with the parts ---------------------------------------------------

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        A, one = self.as_designs(X)
        F = np.asarray(self.base.objectives(self._layout.with_fixed(A), **grid), dtype=np.float64)
        F[~self._bars_physical(A)] = np.inf
        return F[0] if one else F

    def response_series(self, x: Any, **grid: Any) -> dict:
        x = self.as_vector(x)
        if not self._bars_physical(x[None, :])[0]:
            self.base.response_series(x, **grid)  # raises with the reason
            raise InfeasibleDesign("a bar's mass, inertia or mass-centre distance is not physical")
        return self.base.response_series(self._layout.with_fixed(x), **grid)

    def inertial_layout(self) -> Any:
        return self._layout

    def certificate_record(self, found: dict) -> dict:
        return self.base.certificate_record(found)

    # -- the rest is the linkage's ------------------------------------------------------

    def box(self, x: np.ndarray) -> np.ndarray:
        return self.base.box(x)

    def plausibility_warnings(self, x: np.ndarray) -> list[str]:
        return self.base.plausibility_warnings(x)

    def grid_for(self, rpm: float, samples: int = 201, g: float = G) -> Any:
        return self.base.grid_for(rpm, samples, g)

    def constraint_violation(self, X: np.ndarray, min_transmission_angle: float | None = None) -> np.ndarray | None:
        return self.base.constraint_violation(X, min_transmission_angle)

    def can_be_infeasible(self, bounds: np.ndarray) -> bool:
        return self.base.can_be_infeasible(bounds)

    def kinematic_facts(self, x: np.ndarray) -> dict:
        return self.base.kinematic_facts(x)

    def facts_line(self, facts: dict) -> str:
        return self.base.facts_line(facts)

    def buildability(self, x: np.ndarray, mech: Any) -> dict | None:
        return self.base.buildability(x, mech)

    def comparison_figure(
        self, path: Any, designs: list, theta1: float, title: str | None = None, **options: Any
    ) -> Any:
        # the whole links' mass centres (bar and parts) are the ones drawn
        whole = [(label, self._layout.with_fixed(x)) for label, x in designs]
        return self.base.comparison_figure(path, whole, theta1, title=title, **options)

    def animate(self, path: Any, designs: list, **options: Any) -> list[str]:
        whole = [(label, self._layout.with_fixed(x)) for label, x in designs]
        return self.base.animate(path, whole, **options)

    def responses_figure(self, path: Any, runs: list, title: str | None = None) -> dict:
        return self.base.responses_figure(path, runs, title=title)
