"""A mechanism to study: original design, bounds of the design variables, motion.

Read from the built-in benchmark or from a user's TOML file::

    [design]            # the 16 names of fourbar.DESIGN_VARIABLES, SI units
    L1 = 0.10
    ...
    [bounds]            # optional; name = [low, high]; names left out keep the
    L1 = [0.09, 0.11]   # base box's bounds ("b1" scaled to this design when absent)
    [motion]
    rpm = 300           # optional, default 300
    g = 9.81            # optional, m/s^2 along -y; 0 for a linkage in a horizontal plane
    [constraints]       # optional
    min_transmission_angle = 40   # deg: mu stays within [40, 140] deg (the optimisers' rule)

A slider-crank (docs/slider_crank.md) says so in a ``[linkage]`` table; its
``[design]`` holds the 12 names of :data:`fourbar.linkages.slider_crank.evaluate.DESIGN_VARIABLES`,
unlisted bounds follow the "b2" rules, the default speed is 1500 rpm, and it has no
``[constraints]`` or ``[counterweights]``::

    [linkage]
    type = "slider-crank"

A four-bar's links may be given as uniform bars of a section and a material
(:mod:`fourbar.bars`): ``[design]`` then holds the lengths (and the m, J, d, alpha of any
link that is not a bar)::

    [bars]
    width = 0.030
    thickness = 0.008
    density = 7850

Fixed parts (a tool, a bearing; :mod:`fourbar.fixed_parts`) are ``[[parts]]`` tables; the
``[design]`` then describes the bars, and every evaluation adds the parts::

    [[parts]]
    link = 3
    mass = 0.4
    at = [0.20, 0.0]

Bounds alone may also come from a TOML file with only a ``[bounds]`` table.
"""

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import bars, registry
from .design import InfeasibleDesign, closest_hint
from .fixed_parts import FixedPart, WithFixedParts, parse_parts
from .grid import G, TimeGrid, grid_for
from .io import UsageError, check_g, check_rpm, read_toml, warn_implausible
from .linkages.fourbar import benchmark
from .model import LinkageModel

#: The tables of a mechanism file and the keys each holds (None: checked by its reader:
#: the design variables by :func:`fourbar.design.as_vector` and :func:`_bounds_table`,
#: ``[counterweights]`` by :mod:`fourbar.balancing.counterweights`, ``[counter_rotor]`` by
#: :mod:`fourbar.counter_rotor`).
TABLES = {
    "design": None,
    "bounds": None,
    "motion": ("rpm", "g"),
    "constraints": ("min_transmission_angle",),
    "counterweights": None,
    "linkage": ("type",),
    "parts": None,
    "clearance": ("lowest_y", "gap"),
    "bars": bars.KEYS,
    "counter_rotor": None,
}
#: The tables a linkage's file has only if its model lists them (LinkageModel.file_tables).
OPTIONAL_TABLES = ("constraints", "counterweights", "clearance", "bars", "counter_rotor")


def check_tables(data: dict, where: str) -> None:
    """Unknown tables and keys are errors naming the closest valid name (difflib)."""
    for name, table in data.items():
        if name not in TABLES:
            raise UsageError(f"{where}: unknown table [{name}]{closest_hint(name, tuple(TABLES))}")
        keys = TABLES[name]
        if keys is not None and isinstance(table, dict):
            for key in table:
                if key not in keys:
                    raise UsageError(f"{where}: [{name}] has an unknown key {key!r}{closest_hint(key, keys)}")


@dataclass(frozen=True)
class Mechanism:
    """Original design (d,), bounds (d, 2) as [low, high], crank speed in rpm, the
    optimisers' rule: the least transmission angle in degrees (None: no rule; the
    four-bar's only), the linkage's name (d = 16 for the four-bar, 12 for the
    slider-crank: ``model.design_variables``), its fixed parts and gravity ``g`` in m/s^2
    along -y."""

    name: str
    original: np.ndarray
    bounds: np.ndarray
    bounds_name: str
    rpm: float = benchmark.RPM
    min_transmission_angle: float | None = None
    linkage: str = registry.DEFAULT
    parts: tuple[FixedPart, ...] = ()
    g: float = G
    hardware: Any = None

    @property
    def model(self) -> LinkageModel:
        """The :class:`fourbar.model.LinkageModel` of :attr:`linkage`; with :attr:`parts`, one
        that adds them to every evaluation (:class:`fourbar.fixed_parts.WithFixedParts`);
        with :attr:`hardware`, the model whose designs are the counterweights and rotor
        added to a mechanism (:mod:`fourbar.balancing.counterweights.hardware`)."""
        if self.hardware is not None:
            return self.hardware.model()
        model = registry.get(self.linkage)
        return WithFixedParts(model, self.parts) if self.parts else model

    @property
    def grid(self) -> TimeGrid:
        """One revolution at :attr:`rpm` under :attr:`g` (``**grid``: keywords of
        :func:`fourbar.objectives`), without the rule."""
        return grid_for(self.rpm, g=self.g)

    @property
    def rule(self) -> dict:
        """The rule as keywords of :func:`fourbar.objectives` (empty without one)."""
        if self.min_transmission_angle is None:
            return {}
        return {"min_transmission_angle": self.min_transmission_angle}

    def replace(self, **changes) -> "Mechanism":
        """A copy with some fields changed (``dataclasses.replace``), validated."""
        mech = dataclasses.replace(self, **changes)
        validate(mech)
        return mech


def check_transmission_limit(deg, where: str) -> float | None:
    """The least transmission angle in degrees, checked: None or a number in [0, 90]."""
    if deg is None:
        return None
    if isinstance(deg, bool) or not isinstance(deg, (int, float)) or not (math.isfinite(deg) and 0 <= deg <= 90):
        raise UsageError(f"{where}: min_transmission_angle must be a number of degrees in [0, 90], got {deg!r}")
    return float(deg)


def _bounds_table(table, base: np.ndarray, where: str, names=benchmark.DESIGN_VARIABLES) -> np.ndarray:
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [bounds] must be a table of name = [low, high]")
    out = base.copy()
    for name, pair in table.items():
        if name not in names:
            raise UsageError(f"{where}: [bounds] names an unknown variable {name!r}{closest_hint(name, names)}")
        if not (
            isinstance(pair, list)
            and len(pair) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in pair)
        ):
            raise UsageError(f"{where}: bounds of {name} must be [low, high] numbers, got {pair!r}")
        lo, hi = float(pair[0]), float(pair[1])
        if not (math.isfinite(lo) and math.isfinite(hi)):
            raise UsageError(f"{where}: bounds of {name} must be finite, got {pair!r}")
        if lo > hi:
            raise UsageError(f"{where}: bounds of {name} have low {lo} > high {hi}")
        out[names.index(name)] = (lo, hi)
    return out


def load_bounds(spec, linkage=None, base=None) -> tuple[np.ndarray, str]:
    """A named box of the linkage (``"b1"``, ``"b1-wide"``; the slider-crank's ``"b2"``) or a
    TOML file with a [bounds] table: the names it lists, the others from ``base`` (d, 2),
    the box around the user's design (default the linkage's default box, around its
    benchmark)."""
    model = registry.get(linkage)
    if isinstance(spec, str) and spec not in model.bounds and spec.lower() in model.bounds and not Path(spec).exists():
        spec = spec.lower()  # "B1" is the box b1 (the names are lower case), unless a file has that name
    if spec in model.bounds:
        return model.bounds[spec].copy(), spec
    for other in registry.names():
        if other != model.name and spec in registry.get(other).bounds:
            raise UsageError(
                f"bounds {spec} are the {other}'s; the {model.name}'s are "
                f"{' / '.join(model.bounds)} or a file with a [bounds] table"
            )
    data = read_toml(spec)
    check_tables(data, str(spec))
    if "bounds" not in data:
        raise UsageError(f"{spec}: no [bounds] table (or use {' / '.join(model.bounds)})")
    base = model.bounds[model.default_bounds] if base is None else np.asarray(base, dtype=np.float64)
    return _bounds_table(data["bounds"], base, str(spec), model.design_variables), str(spec)


def linkage_of_file(path) -> str:
    """The linkage a mechanism file's ``[linkage] type`` names (:data:`fourbar.registry.DEFAULT` without the table)."""
    return _linkage_type(read_toml(path), str(path))


def _linkage_type(data: dict, where: str) -> str:
    table = data.get("linkage", {})
    name = table.get("type", registry.DEFAULT) if isinstance(table, dict) else None
    if name not in registry.names():
        raise UsageError(
            f"{where}: [linkage] type must be " + " or ".join(f'"{n}"' for n in registry.names()) + f", got {name!r}"
        )
    return name


def keep_lengths(model: LinkageModel, x: np.ndarray, box: np.ndarray, listed=()) -> tuple[np.ndarray, bool]:
    """The default box of a user's design ``x``: its geometry (lengths, offsets) kept at
    ``x``'s, the kinematics the designer chose, except the names ``listed`` in a
    ``[bounds]`` table. The built-in benchmark's own design (B1, B2; ``examples/b1.toml``)
    keeps the paper's box. Returns (box, whether the lengths were kept)."""
    layout = model.inertial_layout()
    if layout is None or np.array_equal(x, model.original):
        return box, False
    out = np.array(box, dtype=np.float64)
    kept = False
    for i in layout.geometry:
        if model.design_variables[i] not in listed:
            out[i] = (x[i], x[i])
            kept = True
    return out, kept


def _box_name(name: str, kept: bool) -> str:
    return f"{name}, lengths kept" if kept else name


def load_mechanism(path, free_lengths: bool = False) -> Mechanism:
    """Read a mechanism TOML file; validate everything, with one-line messages.

    A design other than the benchmark's keeps its lengths unless ``[bounds]`` lists them or
    ``free_lengths`` (``--free-lengths``) frees them by the default box's rules
    (:func:`keep_lengths`)."""
    data = read_toml(path)
    where = str(path)
    check_tables(data, where)
    model = registry.get(_linkage_type(data, where))
    for table in OPTIONAL_TABLES:
        if table in data and table not in model.file_tables:
            having = " and ".join(registry.names_with(lambda m, t=table: t in m.file_tables))
            raise UsageError(f"{where}: [{table}] is for the {having}, not the {model.name}")
    if "design" not in data or not isinstance(data["design"], dict):
        raise UsageError(f"{where}: no [design] table with the {len(model.design_variables)} design variables")
    design = dict(data["design"])
    if "bars" in data:  # the bars' m, J, d, alpha from their section and material
        design.update(bars.bar_values(data["bars"], design, where))
    try:
        x = model.as_vector(design)
    except (ValueError, TypeError) as e:  # shape, names or types (as_vector)
        raise UsageError(f"{where}: [design]: {e}") from None
    motion = data.get("motion", {})
    if not isinstance(motion, dict):
        raise UsageError(f"{where}: [motion] must be a table (e.g. rpm = {model.rpm:g})")
    rpm = check_rpm(motion.get("rpm", model.rpm), f"{where}: [motion]")
    g = check_g(motion.get("g", G), f"{where}: [motion]")
    warn_implausible(model.plausibility_warnings(x), where)
    constraints = data.get("constraints", {})
    if not isinstance(constraints, dict):
        raise UsageError(f"{where}: [constraints] must be a table (e.g. min_transmission_angle = 40)")
    limit = check_transmission_limit(constraints.get("min_transmission_angle"), f"{where}: [constraints]")
    parts = parse_parts(data["parts"], model, where) if "parts" in data else ()
    # Unlisted bounds follow the "b1" ("b2") rules around this design (a non-physical
    # design is rejected by validate() before its odd box could matter).
    box, kept = model.box(x), False
    if not free_lengths:
        listed = data.get("bounds", {}) if isinstance(data.get("bounds"), dict) else {}
        box, kept = keep_lengths(model, x, box, tuple(listed))
    bounds = _bounds_table(data.get("bounds", {}), box, where, model.design_variables)
    mech = Mechanism(
        Path(path).stem,
        x,
        bounds,
        _box_name(where if "bounds" in data else f"{model.default_bounds} (scaled)", kept),
        float(rpm),
        limit,
        model.name,
        parts,
        g,
    )
    validate(mech, inside=False)
    return mech


def validate(mech: Mechanism, inside: bool = True) -> None:
    """The original design must be physical, assemble, and (``inside``) lie inside its bounds.

    It need not meet the transmission-angle rule (B1 does not meet 40 deg): the rule
    binds the optimised designs, and the reductions are against the original's F_j.
    Reading a file checks all but ``inside``, so a design outside the default box
    (e.g. alpha1 = 3.2 rad) can be simulated and drawn; the case problem of an
    optimisation checks it too.
    """
    check_transmission_limit(mech.min_transmission_angle, mech.name)
    if mech.min_transmission_angle is not None and not mech.model.transmission_rule:
        having = " and ".join(registry.names_with(lambda m: m.transmission_rule))
        raise UsageError(f"{mech.name}: the transmission-angle rule is for the {having}, not the {mech.linkage}")
    check_rpm(mech.rpm, mech.name)
    check_g(mech.g, mech.name)
    model = mech.model
    try:
        model.check_design(mech.original, **mech.grid)
    except InfeasibleDesign as e:
        raise UsageError(f"{mech.name}: original design: {e}") from None
    if not inside:
        return
    lo, hi = mech.bounds[:, 0], mech.bounds[:, 1]
    for k, name in enumerate(model.design_variables):
        if not lo[k] <= mech.original[k] <= hi[k]:
            unit = " (angles are in radians)" if name.startswith("alpha") else ""
            raise UsageError(
                f"{mech.name}: original {name} = {mech.original[k]:g} is outside "
                f"its bounds [{lo[k]:g}, {hi[k]:g}]{unit}"
            )


def builtin(bounds=None, linkage=None) -> Mechanism:
    """The linkage's benchmark (B1; the slider-crank's B2) with the named bounds or a
    bounds file (default its default box, "b1" or "b2")."""
    model = registry.get(linkage)
    box, name = load_bounds(model.default_bounds if bounds is None else bounds, model.name)
    mech = Mechanism(model.benchmark, model.original.copy(), box, name, model.rpm, None, model.name)
    validate(mech)
    return mech
