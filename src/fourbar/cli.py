"""The ``fourbar`` command line: simulate, draw, optimize, reproduce, study.

Every argument is defined here; the commands call the library (:mod:`fourbar.run`,
:mod:`fourbar.reproduce`, :mod:`fourbar.study`). Every user error ends in one line on
stderr and exit status 2; never a traceback.
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import warnings
from pathlib import Path

from . import registry
from .archive import DEFAULT_CAP
from .design import InfeasibleDesign
from .io import (
    InputWarning,
    UsageError,
    design_linkage,
    read_design_source,
    read_result_json,
    write_series_csv,
)
from .measures import F_J_MEANING, response_measures, series_header
from .mechanism import builtin, linkage_of_file, load_bounds, load_mechanism

DEFAULT_ALGORITHM = "hcsfa"
MAX_FRAMES = 3600  # a GIF of more frames than this is a typo, not a wish
MAX_SEEDS = 10_000
MAX_WORKERS = 4 * (os.cpu_count() or 1)  # worker processes of a local Dask cluster


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not argparse's usage block
        raise UsageError(message)


def _number(text, ok, what):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and ok(v)):
        raise argparse.ArgumentTypeError(f"must be a {what}, got {text!r}")
    return v


def _finite_float(text):
    return _number(text, lambda v: True, "finite number")


def _integer(text, lo, hi=None):
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    if v < lo:
        what = "a positive integer" if lo == 1 else f"an integer >= {lo}"
        raise argparse.ArgumentTypeError(f"must be {what}, got {text!r}")
    if hi is not None and v > hi:
        raise argparse.ArgumentTypeError(f"must be an integer <= {hi}, got {text!r}")
    return v


def positive_int(text):
    return _integer(text, 1)


def _seed(text):
    return _integer(text, 0)  # numpy's SeedSequence takes non-negative integers


def _at_most(hi):
    """A positive integer up to ``hi``, as an argparse type."""

    def check(text):
        return _integer(text, 1, hi)

    return check


def _frames(text):
    return _integer(text, 2, MAX_FRAMES)  # one revolution needs two pictures


def _rpm(text):
    from .io import RPM_RANGE

    lo, hi = RPM_RANGE
    v = _number(text, lambda v: v > 0, "positive number")
    if not lo <= v <= hi:
        raise argparse.ArgumentTypeError(f"must be a crank speed within [{lo:g}, {hi:g}] rpm, got {text!r}")
    return v


def _output_file(path, option):
    """Fail now, not after the work, when an output file names a folder."""
    if path and Path(path).is_dir():
        raise UsageError(f"{option} {path} is a folder; give a file name")


def _output_folder(path, option="--out"):
    if Path(path).exists() and not Path(path).is_dir():
        raise UsageError(f"{option} {path} is a file, not a folder")


def _algorithm_names():
    from . import convex  # noqa: F401  (registers "convex")
    from .optim import ALGORITHMS

    return list(ALGORITHMS)


def _transmission_degrees(text):
    return _number(text, lambda v: 0 <= v <= 90, "number of degrees in [0, 90]")


def _add_rule_option(p):
    p.add_argument(
        "--min-transmission-angle",
        type=_transmission_degrees,
        metavar="DEG",
        help="the transmission angle must stay within [DEG, 180 - DEG] over the revolution "
        "(default the mechanism's [constraints], else no rule); designers often ask 40",
    )


def _with_rule(mech, args):
    """``mech`` with the command line's --min-transmission-angle, if given (it wins over the file's)."""
    deg = getattr(args, "min_transmission_angle", None)
    return mech if deg is None else mech.replace(min_transmission_angle=deg)


def _mechanism_from_args(args):
    """The run's mechanism: --mechanism or the linkage's benchmark (B1, B2), with --design
    as its original (optimize), --bounds, --rpm and --min-transmission-angle applied."""
    kind = _linkage(args)
    _refuse_options(args, registry.get(kind))
    mech = load_mechanism(args.mechanism) if args.mechanism else None
    design = getattr(args, "design", None)
    if design:
        mech = _with_original(mech, design, args.bounds, kind)
    elif mech is None:
        mech = builtin(args.bounds, kind)
    elif args.bounds:
        box, name = load_bounds(args.bounds, kind)
        mech = mech.replace(bounds=box, bounds_name=name)
    if getattr(args, "rpm", None) is not None:
        mech = mech.replace(rpm=args.rpm)
    return _with_rule(mech, args)


def _with_original(mech, path, bounds, linkage=None):
    """``mech`` (None: the linkage's benchmark) with the design of ``path`` (a design file
    or a result.json) as its original; bounds from --bounds, else the mechanism file's,
    else the linkage's default rules scaled to the design."""
    src = read_design_source(path)
    base = mech if mech is not None else builtin(linkage=linkage)
    if bounds:
        box, box_name = load_bounds(bounds, linkage)
    elif mech is not None:
        box, box_name = mech.bounds, mech.bounds_name
    else:
        model = registry.get(linkage)
        box, box_name = model.box(src.design), f"{model.default_bounds} (scaled)"
    return base.replace(
        name=src.label,
        original=src.design,
        bounds=box,
        bounds_name=box_name,
        rpm=base.rpm if src.rpm is None else src.rpm,
    )


def _rule_line(deg, facts, who="the design") -> str:
    """One line on the transmission-angle rule ``deg`` and whether ``facts``
    (:func:`fourbar.assembly.kinematic_facts`) meet it."""
    worst = facts["worst_transmission_angle_deg"]
    met = worst is not None and worst >= deg
    return (
        f"rule: transmission angle within [{deg:g}, {180 - deg:g}] deg: {who} "
        + ("meets it" if met else "does NOT meet it")
        + (f" (worst {worst:.2f} deg)" if worst is not None else " (no full revolution)")
    )


# ---------------------------------------------------------------- simulate


def _print_measures(series, model):
    """F_j, peak and RMS of the linkage's responses, one line each (F_j second: scripts read it)."""
    print(f"{'response':8s} {'F_j':>12s} {'peak':>12s} {'RMS':>12s} unit")
    for name, m in response_measures(series, model.responses, model.units).items():
        print(f"{name:8s} {m['F_j']:12.6g} {m['peak']:12.6g} {m['rms']:12.6g} {m['unit']}")
    print(f"({F_J_MEANING}; peak = max |f| over the samples, RMS over one revolution)")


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
    """(design (d,), rpm, label, rule) from --mechanism or --design (a design file or a
    result.json: its optimised design and rpm), default the linkage's benchmark; --rpm and
    --min-transmission-angle (where the command has them) win."""
    if args.design and args.mechanism:
        raise UsageError("give --design or --mechanism, not both")
    rule = None
    if args.mechanism:
        mech = load_mechanism(args.mechanism)
        x, rpm, label, rule = mech.original, mech.rpm, mech.name, mech.min_transmission_angle
    elif args.design:
        src = read_design_source(args.design)
        x, rpm, label = src.design, src.rpm, src.label
    else:
        x, rpm, label = model.original, None, f"{model.benchmark} original"
    rpm = args.rpm if args.rpm is not None else (model.rpm if rpm is None else rpm)
    if getattr(args, "min_transmission_angle", None) is not None:
        rule = args.min_transmission_angle
    return x, rpm, label, rule


def cmd_simulate(args):
    if args.design and args.mechanism:  # before reading either file
        raise UsageError("give --design or --mechanism, not both")
    model = registry.get(_linkage(args))
    _refuse_options(args, model)
    _output_file(args.csv, "--csv")
    _output_file(args.plot, "--plot")
    x, rpm, label, rule = _one_design(args, model)
    grid = model.grid_for(rpm)
    series = model.response_series(x, **grid)  # raises InfeasibleDesign with the reason
    print(
        f"{label} at {rpm:g} rpm: one revolution in {grid['samples'] - 1} steps of "
        f"{grid['duration'] / (grid['samples'] - 1):.6g} s"
    )
    facts = model.kinematic_facts(x)
    print(f"kinematics: {model.facts_line(facts)}")
    if rule is not None:
        print(_rule_line(rule, facts))
    _print_measures(series, model)
    if args.csv:
        cols = ["t", "theta1", *model.simulate_columns, *model.responses]
        write_series_csv(args.csv, series, cols, header=[series_header(c, model.series_units) for c in cols])
        print(f"wrote {args.csv} ({label}, {rpm:g} rpm)")
    if args.plot:
        model.responses_figure(args.plot, [(label, series)], title=f"{label}, {rpm:g} rpm")
        print(f"wrote {args.plot}")
    return 0


# ---------------------------------------------------------------- draw

_PICTURE_SUFFIXES = (".png", ".svg", ".pdf")


def _designs_to_draw(args, model):
    """([(label, x)], rpm, title) from RESULT.json, else :func:`_one_design`."""
    if sum(bool(a) for a in (args.result, args.mechanism, args.design)) > 1:
        raise UsageError("give one of RESULT.json, --mechanism or --design")
    if args.result:
        x, x0, rpm, name, _ = read_result_json(args.result)
        rpm = args.rpm if args.rpm is not None else rpm
        return [("original", x0), ("optimised", x)], rpm, name
    x, rpm, label, _ = _one_design(args, model)
    return [(label, x)], rpm, label


def cmd_draw(args):
    out = Path(args.out) if args.out else (None if args.animate else Path("mechanism.png"))
    if out is not None and out.suffix.lower() not in _PICTURE_SUFFIXES:
        raise UsageError(f"--out must end in {', '.join(_PICTURE_SUFFIXES)}, got {out.name!r}")
    if args.animate and Path(args.animate).suffix.lower() != ".gif":
        raise UsageError(f"--animate must end in .gif, got {Path(args.animate).name!r}")
    _output_file(out, "--out")
    _output_file(args.animate, "--animate")
    model = registry.get(_linkage(args))  # --linkage, --mechanism, --design and RESULT must agree
    designs, rpm, name = _designs_to_draw(args, model)
    print(f"{name} at {rpm:g} rpm, crank at {args.angle:g} deg")
    for label, x in designs:
        try:
            model.check_design(x, **model.grid_for(rpm))
        except InfeasibleDesign as e:  # one line on why not, naming the design
            raise UsageError(f"{label}: {e}") from None
        print(f"{label}: {model.facts_line(model.kinematic_facts(x))}")
    if out is not None:
        model.comparison_figure(out, designs, math.radians(args.angle), title=f"{name}, {rpm:g} rpm")
        print(f"wrote {out}")
    if args.animate:
        shown = model.animate(args.animate, designs, rpm=rpm, frames=args.frames)
        print(f"wrote {args.animate} ({' and '.join(shown)}, {args.frames} frames, {rpm:g} rpm)")
    return 0


# ---------------------------------------------------------------- optimize, reproduce


def _print_run_summary(r, out):
    from .optim import label

    kind = registry.get(r.get("linkage"))

    mode = ", balanced (min max F_j/F_j0)" if r["balanced"] else ""
    whole = r.get("run_time_s", r["wall_time_s"])
    print(
        f"case {r['case']}, {label(r['algorithm'])}{mode}, seed {r['seed']}: "
        f"{r['evaluations']} evaluations; the whole run took {whole:.2f} s "
        f"(the optimiser {r['wall_time_s']:.2f} s, its archive included; then the certificate and files)"
    )
    print(f"{r['mechanism']} at {r['rpm']:g} rpm, bounds {r['bounds']}")
    if r.get("start_design"):
        print("started from the given design (--start); reductions against the original")
    print(f"{'':8s} {'F_j':>25s} {'':12s} {'peak':>25s}")
    print(
        f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s} "
        f"{'original':>12s} {'optimised':>12s} unit"
    )
    peak0 = {n: m["peak"] for n, m in r["original_measures"].items()}
    peak = {n: m["peak"] for n, m in (r["measures"] or {}).items()}
    for n in kind.responses:
        mark = "*" if n in r["objective_names"] else " "
        red = r["reduction_percent"][n]
        red = f"{'n/a':>12s}" if red is None else f"{red:12.3f}"
        print(
            f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} {red}{mark}"
            f"{peak0[n]:12.6g} {peak.get(n, math.inf):12.6g} {kind.units[n]}"
        )
    print(f"original:  {kind.facts_line(r['original_kinematics'])}")
    print(f"optimised: {kind.facts_line(r['kinematics'])}")
    rule = r.get("min_transmission_angle")
    if rule is not None:
        print(_rule_line(rule, r["original_kinematics"], "the original"))
        print(_rule_line(rule, r["kinematics"], "the optimised design"))
    a = r["archive_info"]
    worst = min(r["reduction_percent"][n] for n in r["objective_names"])
    print(f"(* minimised in case {r['case']}) smallest reduction of the design: {worst:.3f} %")
    print(
        f"archive: {a['size']} non-dominated designs{' (pruned to the cap)' if a['pruned'] else ''}, "
        f"hypervolume {r['hypervolume']:.6g} (ref 1.1), "
        f"best balanced reduction {r['balanced_reduction_percent']:.3f} %"
    )
    cert = r.get("certificate") or {}
    if "gap_points" in cert:
        print(
            f"certificate: at its lengths no mass distribution within the bounds reduces every "
            f"objective by more than {cert['bound_percent']:.3f} %; this design {cert['design_percent']:.3f} %, "
            f"{cert['gap_points']:.3f} points below"
        )
    elif "error" in cert:
        print(f"certificate: none ({cert['error']})")
    print(f"results in {out}/ (design.json and mechanism.toml: the optimised design, to pass on)")


def _check_rule_at_fixed_lengths(mech):
    """Counterweights keep the lengths: a rule they break cannot be met (one line)."""
    deg = mech.min_transmission_angle
    facts = mech.model.kinematic_facts(mech.original)
    if deg is not None and not (facts["worst_transmission_angle_deg"] or 0.0) >= deg:
        raise UsageError(f"--counterweights keeps the lengths, and {_rule_line(deg, facts, mech.name)}")


def _check_counterweights_folder(out, force):
    """A counterweights run never reuses a folder's result: it replaces it only with --force."""
    from .run import RUN_FILES

    if (out / "result.json").exists() and not force:
        raise UsageError(f"{out} holds a result; give another --out, or --force to replace it")
    if force:
        for name in RUN_FILES:
            (out / name).unlink(missing_ok=True)


def _existing_run(args, mech, out, start):
    """The finished identical run in ``out``, None to run; an error for another run (--force)."""
    from .run import default_iterations, existing_run, run_identity, termination

    iterations, evaluations = args.iterations, args.evaluations
    if iterations is None and evaluations is None:
        iterations = default_iterations(args.algorithm)
    termination(args.algorithm, iterations, evaluations)  # a bad budget first, in one line
    want = run_identity(
        mech,
        args.case,
        args.algorithm,
        args.seed,
        iterations=iterations,
        evaluations=evaluations,
        balanced=args.balanced,
        start=start,
    )
    return existing_run(out, want, args.archive_cap, args.force)


def cmd_optimize(args):
    from .run import run_optimization

    _output_folder(args.out)
    model = registry.get(_linkage(args))
    if args.counterweights and "counterweights" not in model.file_tables:
        having = " and ".join(registry.names_with(lambda m: "counterweights" in m.file_tables))
        raise UsageError(
            f"--counterweights is for the {having}; for the {model.name} a --balanced run's "
            "certificate says what its link masses can reach"
        )
    mech = _mechanism_from_args(args)
    out = Path(args.out)
    if args.counterweights:
        from .counterweights import cli_counterweights

        _check_rule_at_fixed_lengths(mech)
        _check_counterweights_folder(out, args.force)
        return cli_counterweights(mech, args.case, args.balanced, args.mechanism, out)
    start = None
    if args.start:  # of the run's linkage (_linkage checked it)
        start = read_design_source(args.start).design
    done = _existing_run(args, mech, out, start)
    if done is not None:
        print(f"{out}/ holds this run, finished: not run again (--force runs it anew)")
        _print_run_summary(done, out)
        return 0
    try:
        r = run_optimization(
            mech,
            args.case,
            args.algorithm,
            args.seed,
            iterations=args.iterations,
            evaluations=args.evaluations,
            out=out,
            quiet=args.quiet,
            balanced=args.balanced,
            archive_cap=args.archive_cap,
            start=start,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; best result so far written to {out / 'result.json'}", file=sys.stderr)
        return 130
    _print_run_summary(r, out)
    return 0


def cmd_reproduce(args):
    import time

    from .reproduce import reproduce

    _output_folder(args.out)
    out = Path(args.out)
    t0 = time.perf_counter()
    kind = args.linkage or registry.DEFAULT
    _refuse_options(args, registry.get(kind))
    try:
        results = reproduce(
            out,
            args.seed,
            iterations=args.iterations,
            evaluations=args.evaluations,
            quiet=args.quiet,
            min_transmission_angle=args.min_transmission_angle,
            force=args.force,
            linkage=kind,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; finished runs are kept in {out}/ and a rerun resumes", file=sys.stderr)
        return 130
    print((out / "table3.md").read_text())
    first = results[0][1]
    print(
        f"{first['mechanism']} at {first['rpm']:g} rpm, {len(results)} runs in {out}/; this command took "
        f"{time.perf_counter() - t0:.2f} s (finished runs found there are reused, not run again)"
    )
    return 0


# ---------------------------------------------------------------- study


def _sigterm_as_interrupt(signum, frame):
    raise KeyboardInterrupt


def cmd_study(args):
    from .study import run_study

    _output_folder(args.out)
    out = Path(args.out)
    mech = _mechanism_from_args(args)
    old = signal.signal(signal.SIGTERM, _sigterm_as_interrupt)  # `kill` stops cleanly too
    try:
        run_study(
            out,
            cases=args.cases,
            algorithms=args.algorithms,
            seeds=args.seeds,
            evaluations=args.evaluations,
            mech=mech,
            balanced=args.balanced,
            archive_cap=args.archive_cap,
            scheduler=args.scheduler,
            workers=args.workers,
            quiet=args.quiet,
            log=sys.stderr,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; finished runs are kept in {out}/runs and a rerun resumes", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, old)
    print(f"wrote {out / 'report.md'}")
    return 0


# ---------------------------------------------------------------- the parser


def _add_simulate(sub):
    s = sub.add_parser("simulate", help="responses of one design over a revolution")
    s.add_argument(
        "--design",
        metavar="FILE.json",
        help="JSON object of the 16 design variables, or a run's "
        "result.json (its optimised design and rpm) (default: B1 original)",
    )
    s.add_argument("--mechanism", metavar="FILE.toml", help="mechanism file; its [design] and [motion] are used")
    s.add_argument("--csv", metavar="OUT.csv", help="write the time series")
    s.add_argument("--plot", metavar="OUT.png", help="draw the responses over the revolution")
    s.add_argument("--rpm", type=_rpm, help="crank speed (default 300, or the mechanism's)")
    _add_rule_option(s)
    _add_linkage(s)
    s.set_defaults(func=cmd_simulate)


def _add_linkage(p):
    p.add_argument(
        "--linkage",
        choices=registry.names(),
        help="four-bar (default, B1) or slider-crank (B2 at 1500 rpm, bounds b2)",
    )


def _add_draw(sub):
    d = sub.add_parser("draw", help="picture of the linkage (and an animated revolution)")
    d.add_argument(
        "result",
        nargs="?",
        metavar="RESULT.json",
        help="a run's result.json: the original and the optimised design side by side",
    )
    d.add_argument(
        "--design",
        metavar="FILE.json",
        help="JSON object of the 16 design variables, or a result.json (its optimised design alone)",
    )
    d.add_argument("--mechanism", metavar="FILE.toml", help="mechanism file; its [design] and [motion]")
    d.add_argument(
        "--angle", type=_finite_float, default=0.0, metavar="DEG", help="crank angle theta1 in degrees (default 0)"
    )
    d.add_argument(
        "--out",
        metavar="FILE.png",
        help="picture, .png, .svg or .pdf (default mechanism.png unless only --animate is given)",
    )
    d.add_argument(
        "--animate",
        metavar="FILE.gif",
        help="a GIF of one revolution (the optimised design for a result), shaking force at O1",
    )
    d.add_argument(
        "--frames", type=_frames, default=72, help=f"frames of the GIF (default 72, at least 2, at most {MAX_FRAMES})"
    )
    _add_linkage(d)
    d.add_argument(
        "--rpm", type=_rpm, help="crank speed for the shaking force (default the result's or mechanism's, else 300)"
    )
    d.set_defaults(func=cmd_draw)


def _add_mechanism_options(p):
    p.add_argument(
        "--bounds",
        help="b1 | b1-wide | FILE.toml with a [bounds] table (default b1; b2 | FILE.toml for the slider-crank)",
    )
    p.add_argument(
        "--mechanism", metavar="FILE.toml", help="your own mechanism: [design], [bounds], [motion], [constraints]"
    )
    p.add_argument("--rpm", type=_rpm, help="crank speed (default the mechanism's or result's, else 300)")
    p.add_argument(
        "--balanced", action="store_true", help="minimise the largest F_j/F_j(original) of the case (one objective)"
    )
    _add_rule_option(p)
    p.add_argument(
        "--archive-cap",
        type=positive_int,
        default=DEFAULT_CAP,
        metavar="N",
        help=f"most non-dominated designs kept (default {DEFAULT_CAP})",
    )
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--plugin",
        action="append",
        metavar="MODULE",
        help="import MODULE (a module name or a .py file) first; its registered algorithms become choices (repeatable)",
    )


def _add_force(p, policy):
    p.add_argument("--force", action="store_true", help=f"replace what --out holds ({policy})")


def _add_budget(p):
    from .run import DEFAULT_ITERATIONS

    g = p.add_mutually_exclusive_group()
    g.add_argument("--iterations", type=int, help=f"generations (default {DEFAULT_ITERATIONS}, the paper's)")
    g.add_argument("--evaluations", type=int, help="budget of objective evaluations instead")


def _add_optimize(sub):
    from .cases import CASES

    o = sub.add_parser("optimize", help="minimise the objectives of one case")
    o.add_argument("--case", type=int, choices=sorted(CASES), required=True)
    o.add_argument(
        "--algorithm",
        choices=_algorithm_names(),
        default=DEFAULT_ALGORITHM,
        help="fa | cs | hcsfa (default) | nsga2 (pymoo's NSGA-II) | convex (the certified "
        "length search, with --balanced) | a registered one",
    )
    o.add_argument("--seed", type=_seed, default=1, help="seed of the run's random numbers (>= 0, default 1)")
    o.add_argument(
        "--design",
        metavar="FILE.json",
        help="the original design (reductions are against it) instead of the mechanism's: a "
        "design file or a result.json (its optimised design and rpm); bounds from --bounds, "
        "else the mechanism file's, else the b1 rules scaled to it",
    )
    o.add_argument(
        "--start",
        metavar="FILE.json",
        help="a design (file or result.json) placed in the initial population instead of the original",
    )
    o.add_argument(
        "--counterweights",
        action="store_true",
        help="keep the lengths and links, add counterweights (the mechanism's [counterweights] "
        "table): the exact optimum and the parts",
    )
    _add_budget(o)
    _add_mechanism_options(o)
    _add_force(
        o, "a finished identical run in --out is reused; another run there is an error unless --force replaces it"
    )
    _add_linkage(o)
    o.set_defaults(func=cmd_optimize)


def _add_reproduce(sub):
    r = sub.add_parser("reproduce", help="the paper's Table 3 study on B1 (10 runs; B2 with --linkage slider-crank)")
    r.add_argument("--seed", type=_seed, default=1, help="seed of every run (>= 0, default 1)")
    _add_budget(r)
    _add_rule_option(r)
    r.add_argument("--out", required=True, metavar="DIR")
    r.add_argument("--quiet", action="store_true")
    _add_force(
        r,
        "finished identical runs in --out are reused; other runs there (another seed, budget or rule) "
        "are an error unless --force replaces them",
    )
    _add_linkage(r)
    r.set_defaults(func=cmd_reproduce)


def _add_study(sub):
    from .cases import CASES
    from .study import DEFAULT_EVALUATIONS, DEFAULT_SEEDS, DEFAULT_WORKERS

    p = sub.add_parser("study", help="many seeds of each (case, algorithm) at equal budgets, on Dask")
    p.add_argument("--cases", type=int, nargs="+", choices=sorted(CASES), default=[1, 2, 3], metavar="CASE")
    p.add_argument(
        "--algorithms",
        nargs="+",
        choices=_algorithm_names(),
        default=["fa", "cs", "hcsfa", "nsga2"],
        metavar="ALG",
        help="fa cs hcsfa nsga2 (default: these four) or registered ones",
    )
    p.add_argument(
        "--seeds", type=_at_most(MAX_SEEDS), default=DEFAULT_SEEDS, help=f"seeds 1..N (default 30, at most {MAX_SEEDS})"
    )
    p.add_argument(
        "--evaluations",
        type=positive_int,
        default=DEFAULT_EVALUATIONS,
        help=f"budget of every run (default {DEFAULT_EVALUATIONS}, the paper's CS budget)",
    )
    _add_mechanism_options(p)
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument(
        "--workers",
        type=_at_most(MAX_WORKERS),
        default=DEFAULT_WORKERS,
        help=f"worker processes of the local cluster (default {DEFAULT_WORKERS})",
    )
    _add_linkage(p)
    p.set_defaults(func=cmd_study)


def build_parser():
    p = _Parser(prog="fourbar", description="Dynamics and dynamic balancing of planar four-bar linkages.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for add in (_add_simulate, _add_draw, _add_optimize, _add_reproduce, _add_study):
        add(sub)
    return p


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Input warnings as one line on stderr; others as Python shows them."""
    if issubclass(category, InputWarning):
        print(f"fourbar: warning: {message}", file=sys.stderr)
    else:
        _PYTHON_SHOWWARNING(message, category, filename, lineno, file, line)


_PYTHON_SHOWWARNING = warnings.showwarning


def main(argv=None):
    with warnings.catch_warnings():
        warnings.showwarning = _show_warning
        warnings.simplefilter("always", InputWarning)
        return _main(argv)


def _main(argv):
    from .plugins import load_plugin, plugins_in_argv

    try:
        for plugin in plugins_in_argv(sys.argv[1:] if argv is None else argv):
            load_plugin(plugin)  # before the parser: it reads the registry's names
        args = build_parser().parse_args(argv)
        return args.func(args)
    except (UsageError, InfeasibleDesign) as e:
        print(f"fourbar: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("fourbar: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except OSError as e:  # an output that cannot be written, a folder that cannot be made
        where = f"{e.filename}: " if e.filename else ""
        print(f"fourbar: error: {where}{e.strerror or e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
