"""``fourbar simulate``: the responses of one design over a revolution."""

from __future__ import annotations

from .. import registry
from ..io import write_series_csv
from ..measures import F_J_MEANING, response_measures, series_header
from .common import (
    UsageError,
    _linkage,
    _one_design,
    _output_file,
    _refuse_options,
    _rule_line,
    grid_of,
    motion_text,
    parts_lines,
)


def _print_measures(series, model):
    """F_j, peak and RMS of the linkage's responses, one line each (F_j second: scripts read it)."""
    print(f"{'response':8s} {'F_j':>12s} {'peak':>12s} {'RMS':>12s} unit")
    names = (*model.responses, *getattr(model, "extra_series", ()))  # a counter-rotor's bearing and mesh
    for name, m in response_measures(series, names, model.units).items():
        print(f"{name:8s} {m['F_j']:12.6g} {m['peak']:12.6g} {m['rms']:12.6g} {m['unit']}")
    print(f"({F_J_MEANING}; peak = max |f| over the samples, RMS over one revolution)")


def run(args):
    if args.design and args.mechanism:  # before reading either file
        raise UsageError("give --design or --mechanism, not both")
    model = registry.get(_linkage(args))
    _refuse_options(args, model)
    _output_file(args.csv, "--csv")
    _output_file(args.plot, "--plot")
    x, rpm, label, rule, model, g = _one_design(args, model)
    grid = grid_of(model, rpm, g)
    series = model.response_series(x, **grid)  # raises InfeasibleDesign with the reason
    print(
        f"{label} at {motion_text(rpm, g)}: one revolution in {grid['samples'] - 1} steps of "
        f"{grid['duration'] / (grid['samples'] - 1):.6g} s"
    )
    facts = model.kinematic_facts(x)
    print(f"kinematics: {model.facts_line(facts)}")
    for line in parts_lines(model):
        print(line)
    if hasattr(model, "rotor"):  # a mechanism file's machine with its counter-rotor
        r = model.rotor
        print(
            f"counter-rotor: J_r {model.inertia:.6g} kg m^2 ({r.mass(model.inertia):.4g} kg, {r.diameter * 1e3:g} mm), "
            f"geared to the rocker at k = {r.ratio:g}, axis at ({r.axis(float(x[3]))[0] * 1e3:.1f}, "
            f"{r.axis(float(x[3]))[1] * 1e3:.1f}) mm; X_R, Y_R its bearing, F_t the mesh force"
        )
    if rule is not None:
        print(_rule_line(rule, facts))
    _print_measures(series, model)
    if args.csv:
        cols = ["t", "theta1", *model.simulate_columns, *model.responses, *getattr(model, "extra_series", ())]
        write_series_csv(args.csv, series, cols, header=[series_header(c, model.series_units) for c in cols])
        print(f"wrote {args.csv} ({label}, {rpm:g} rpm)")
    if args.plot:
        model.responses_figure(args.plot, [(label, series)], title=f"{label}, {rpm:g} rpm")
        print(f"wrote {args.plot}")
    return 0
