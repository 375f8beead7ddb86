"""What the commands share: their linkage, mechanism and design from the arguments, and
the one-line checks of output paths."""

from __future__ import annotations

from pathlib import Path

from .. import registry
from ..fixed_parts import WithFixedParts, parse_parts
from ..grid import G
from ..io import UsageError, design_linkage, read_design_source
from ..mechanism import builtin, keep_lengths, linkage_of_file, load_bounds, load_mechanism


def _output_file(path, option):
    """Fail now, not after the work, when an output file names a folder."""
    if path and Path(path).is_dir():
        raise UsageError(f"{option} {path} is a folder; give a file name")


def _output_folder(path, option="--out"):
    if Path(path).exists() and not Path(path).is_dir():
        raise UsageError(f"{option} {path} is a file, not a folder")


def _with_rule(mech, args):
    """``mech`` with the command line's --min-transmission-angle, if given (it wins over the file's)."""
    deg = getattr(args, "min_transmission_angle", None)
    return mech if deg is None else mech.replace(min_transmission_angle=deg)


def _mechanism_from_args(args):
    """The run's mechanism: --mechanism or the linkage's benchmark (B1, B2), with --design
    as its original (optimize), --bounds, --rpm and --min-transmission-angle applied."""
    linkage = _linkage(args)
    _refuse_options(args, registry.get(linkage))
    free = getattr(args, "free_lengths", False)
    mech = load_mechanism(args.mechanism, free_lengths=free) if args.mechanism else None
    if args.mechanism and not getattr(args, "counter_rotor", False):
        from ..counter_rotor import file_rotor

        if file_rotor(args.mechanism) is not None:
            raise UsageError(
                f"{args.mechanism}: [counter_rotor] inertia: this machine has a counter-rotor, which "
                f"{args.command} would leave out; --counter-rotor chooses it (optimize), or remove `inertia`"
            )
    design = getattr(args, "design", None)
    if design:
        mech = _with_original(mech, design, args.bounds, linkage, free)
    elif mech is None:
        mech = builtin(args.bounds, linkage)
    elif args.bounds:  # a partial file fills the rest around the mechanism's design
        box, name = load_bounds(args.bounds, linkage, base=mech.bounds)
        mech = mech.replace(bounds=box, bounds_name=name)
    if getattr(args, "rpm", None) is not None:
        mech = mech.replace(rpm=args.rpm)
    return _with_rule(mech, args)


def _refuse_fixed_box(mech):
    """One line, before any run, for bounds that leave nothing to optimise."""
    if all(low == high for low, high in mech.bounds):
        raise UsageError(f"bounds {mech.bounds_name}: every design variable is fixed (low = high); nothing to optimise")


def _with_original(mech, path, bounds, linkage=None, free_lengths=False):
    """``mech`` (None: the linkage's benchmark) with the design of ``path`` (a design file
    or a result.json) as its original; bounds from --bounds, else the mechanism file's,
    else the linkage's default rules scaled to the design."""
    src = read_design_source(path)
    base = mech if mech is not None else builtin(linkage=linkage)
    model = registry.get(linkage)
    around, kept = model.box(src.design), False  # the default rules around this design
    if not free_lengths:  # a design of one's own keeps the kinematics chosen (keep_lengths)
        around, kept = keep_lengths(model, src.design, around)
    if bounds:  # a partial file fills the rest around the design
        box, box_name = load_bounds(bounds, linkage, base=around)
    elif mech is not None:
        box, box_name = mech.bounds, mech.bounds_name
    else:
        box, box_name = around, f"{model.default_bounds} (scaled{', lengths kept' if kept else ''})"
    return base.replace(
        name=src.label,
        original=src.design,
        bounds=box,
        bounds_name=box_name,
        rpm=base.rpm if src.rpm is None else src.rpm,
        g=base.g if src.g is None else src.g,
        parts=parse_parts(list(src.parts), base.model, str(path)) if src.parts else base.parts,
    )


def _rule_line(deg, facts, who="the design") -> str:
    """One line on the transmission-angle rule ``deg`` and whether ``facts``
    (:func:`fourbar.linkages.fourbar.assembly.kinematic_facts`) meet it."""
    worst = facts["worst_transmission_angle_deg"]
    met = worst is not None and worst >= deg
    return (
        f"rule: transmission angle within [{deg:g}, {180 - deg:g}] deg: {who} "
        + ("meets it" if met else "does NOT meet it")
        + (f" (worst {worst:.2f} deg)" if worst is not None else " (no full revolution)")
    )


def _linkage(args) -> str:
    """The command's linkage: what --linkage, a --mechanism file's ``[linkage]`` table and
    the linkage of a --design, --start or RESULT file say (they must agree), else the
    default (:data:`fourbar.registry.DEFAULT`). A file that cannot be read is left to the
    command's own checks."""
    said = {}
    if getattr(args, "linkage", None):
        said["--linkage"] = args.linkage
    mech = getattr(args, "mechanism", None)
    if mech is not None and Path(mech).is_file():
        said[str(mech)] = linkage_of_file(mech)
    for option in ("design", "start", "result"):
        path = getattr(args, option, None)
        name = design_linkage(path) if path else None
        if name is not None:
            said[str(path)] = name
    for (a, ka), (b, kb) in zip(said.items(), list(said.items())[1:]):
        if ka != kb:
            if a == "--linkage":
                raise UsageError(f"{b} is a {kb} but --linkage says {ka}")
            raise UsageError(f"{a} is a {ka} but {b} is a {kb}")
    return next(iter(said.values()), registry.DEFAULT)


def _refuse_options(args, model):
    """One line for an option the linkage does not have."""
    if not model.transmission_rule and getattr(args, "min_transmission_angle", None) is not None:
        having = " and ".join(registry.names_with(lambda m: m.transmission_rule))
        raise UsageError(f"--min-transmission-angle is for the {having}")


def _one_design(args, model):
    """(design (d,), rpm, label, rule, model, g) from --mechanism or --design (a design file
    or a result.json: its optimised design, rpm and g), default the linkage's benchmark;
    --rpm and --min-transmission-angle (where the command has them) win. ``model`` is the
    mechanism file's (with its fixed parts) or the one given; ``g`` in m/s^2."""
    if args.design and args.mechanism:
        raise UsageError("give --design or --mechanism, not both")
    rule, g = None, G
    if args.mechanism:
        mech = load_mechanism(args.mechanism)
        x, rpm, label, rule, model = mech.original, mech.rpm, mech.name, mech.min_transmission_angle, mech.model
        g = mech.g
        from ..counter_rotor import file_rotor, machine_with_rotor

        rotor = file_rotor(args.mechanism)
        if rotor is not None:  # the machine has a counter-rotor (and its gear on the rocker)
            model = machine_with_rotor(mech, rotor)
    elif args.design:
        src = read_design_source(args.design)
        x, rpm, label, g = src.design, src.rpm, src.label, G if src.g is None else src.g
        if src.parts:  # a result's design is its bars: its parts come with it
            model = WithFixedParts(model, parse_parts(list(src.parts), model, str(args.design)))
    else:
        x, rpm, label = model.original, None, f"{model.benchmark} original"
    rpm = args.rpm if args.rpm is not None else (model.rpm if rpm is None else rpm)
    if getattr(args, "min_transmission_angle", None) is not None:
        rule = args.min_transmission_angle
    return x, rpm, label, rule, model, g


def grid_of(model, rpm: float, g: float):
    """``model.grid_for(rpm)`` with gravity ``g`` (m/s^2): a registered linkage's
    ``grid_for`` may predate the ``g`` argument, so g is set only where it is not 9.81."""
    grid = model.grid_for(rpm)
    return grid if g == G else {**dict(grid), "g": float(g)}


def motion_text(rpm: float, g: float) -> str:
    """ "450 rpm", with ", g = 0 m/s^2" when gravity is not the default 9.81."""
    return f"{rpm:g} rpm" + (f", g = {g:g} m/s^2" if g != G else "")


def parts_lines(model) -> list[str]:
    """One line per fixed part of ``model`` (none without): what it adds to which link."""
    parts = getattr(model, "parts", ())
    if not parts:
        return []
    layout, out = model.inertial_layout(), []
    for p in parts:
        link = layout.links[p.link - 1].name
        what = f"{p.name} " if p.name else ""
        out.append(
            f"fixed part: {what}{p.mass:g} kg on the {link} (link {p.link}) at ({p.at[0]:g}, {p.at[1]:g}) m, "
            f"{p.inertia:g} kg m^2 about its centre; the design is the bars'"
        )
    return out


def _with_hardware(mech, args, cases):
    """``mech`` as the mechanism of the counterweights and counter-rotor added to it, when
    ``--counterweights`` or ``--counter-rotor`` asks (the tables of --mechanism, else the
    defaults; one line for a case the rotor cannot take); else ``mech``."""
    cw, rotor_asked = getattr(args, "counterweights", False), getattr(args, "counter_rotor", False)
    if not (cw or rotor_asked):
        return mech
    import dataclasses

    from ..balancing.counterweights import counterweight_spec, load_counterweights
    from ..balancing.counterweights.clearance import Clearance, load_clearance, respecting
    from ..balancing.counterweights.hardware import hardware_mechanism
    from ..counter_rotor import CounterRotor, load_counter_rotor

    if "counterweights" not in mech.model.file_tables:
        raise UsageError(f"--counterweights and --counter-rotor are the four-bar's, not the {mech.model.name}'s")
    if mech.min_transmission_angle is not None:
        raise UsageError("--counterweights keeps the lengths: a transmission-angle rule cannot change by them")
    path = getattr(args, "mechanism", None)
    spec = load_counterweights(path, mech) if path else counterweight_spec(mech)
    spec = respecting(spec, mech.original, load_clearance(path) if path else Clearance(), mech.name)
    if not cw:
        spec = dataclasses.replace(spec, links=())
    rotor = None
    if rotor_asked:
        rotor = load_counter_rotor(path) if path else CounterRotor()
        if any(c in (1, 2) for c in cases):
            raise UsageError(
                "--counter-rotor: Cases 1 and 2 would weigh the rotor's bearing (X_R, Y_R), which the original "
                "machine does not have to normalise by; --cases 3 or --objectives"
            )
    return hardware_mechanism(mech, spec, rotor)
