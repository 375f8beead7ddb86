"""The command line's parser: every argument of every command.

Each command's ``run(args)`` lives in its own module (``fourbar.cli.<command>``), which
:func:`fourbar.cli.main` imports only when that command runs; likewise each command's
arguments are built (and the modules their defaults and choices come from imported)
only for the command given (:func:`build_parser`).
"""

from __future__ import annotations

import argparse
import math
import os

from .. import registry
from ..errors import UsageError

# The heavy modules (numpy, Numba, the optimisers) are imported by the commands' own
# argument builders (_fill_*), and only for the command that runs: `fourbar --help`
# needs none of them.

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
    from ..io import RPM_RANGE

    lo, hi = RPM_RANGE
    v = _number(text, lambda v: v > 0, "positive number")
    if not lo <= v <= hi:
        raise argparse.ArgumentTypeError(f"must be a crank speed within [{lo:g}, {hi:g}] rpm, got {text!r}")
    return v


def _algorithm_names():
    from ..balancing import convex  # noqa: F401  (registers "convex")
    from ..optim import ALGORITHMS

    return list(ALGORITHMS)  # with "convex" and a --plugin's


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


def _fill_simulate(s):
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


def _add_linkage(p):
    p.add_argument(
        "--linkage",
        choices=registry.names(),
        help=_linkages_help(),
    )


def _fill_draw(d):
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


def _add_mechanism_options(p):
    from ..experiments.archive import DEFAULT_CAP

    p.add_argument(
        "--bounds",
        help="a named box of the linkage ("
        + "; ".join(f"{' | '.join(registry.get(n).bounds)} for the {n}" for n in registry.names())
        + ") or FILE.toml with a [bounds] table (default the linkage's benchmark's box)",
    )
    p.add_argument(
        "--mechanism", metavar="FILE.toml", help="your own mechanism: [design], [bounds], [motion], [constraints]"
    )
    p.add_argument(
        "--free-lengths",
        action="store_true",
        help="let the lengths of your own mechanism or --design move by the default box's rules; "
        "by default they are kept (the kinematics you chose) unless [bounds] lists them; "
        "the built-in B1 and B2 free them as the paper does",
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
    from ..experiments.run import DEFAULT_ITERATIONS

    g = p.add_mutually_exclusive_group()
    g.add_argument("--iterations", type=int, help=f"generations (default {DEFAULT_ITERATIONS}, the paper's)")
    g.add_argument("--evaluations", type=int, help="budget of objective evaluations instead")


def _fill_optimize(o):
    from ..experiments.cases import CASES

    what = o.add_mutually_exclusive_group(required=True)
    what.add_argument(
        "--case",
        type=int,
        choices=sorted(CASES),
        help="the paper's: 1 the eight reaction components, 2 those and M1, 3 F_shx F_shy M_sh",
    )
    what.add_argument(
        "--objectives",
        nargs="+",
        metavar="NAME",
        help="your own instead of a case: any responses (X_O1 .. M_sh) and the resultant "
        "magnitudes F_O1 F_O2 F_O3 F_O4 (pin forces) and F_sh (the shaking force), e.g. F_sh M1",
    )
    o.add_argument(
        "--norm",
        choices=("paper", "rms", "peak"),
        default="paper",
        help="how a series over the revolution becomes one number: paper (F_j, eq. 51; default), "
        "rms (over one period) or peak (max |f|, the one that changes the optimum); every mode and "
        "the certificate take each",
    )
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
    o.add_argument(
        "--counter-rotor",
        action="store_true",
        help="add a disc geared to the rocker (the mechanism's [counter_rotor] table, else k = -1, "
        "J_r <= 0.1 kg m^2): its inertia chosen exactly, alone or with --counterweights; Case 3 or --objectives",
    )
    _add_budget(o)
    _add_mechanism_options(o)
    _add_force(
        o, "a finished identical run in --out is reused; another run there is an error unless --force replaces it"
    )
    _add_linkage(o)


def _add_hardware(p, what):
    """--counterweights and --counter-rotor for the metaheuristics' commands."""
    p.add_argument(
        "--counterweights",
        action="store_true",
        help=f"{what} on the counterweights added to the links (the default [counterweights] table, or "
        "--mechanism's), each run certified against their exact optimum",
    )
    p.add_argument(
        "--counter-rotor",
        action="store_true",
        help="and (or alone) the inertia of a disc geared to the rocker ([counter_rotor]; Case 3 or --objectives)",
    )


def _fill_reproduce(r):
    r.add_argument("--seed", type=_seed, default=1, help="seed of every run (>= 0, default 1)")
    _add_hardware(r, "Table 3's runs")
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


def _fill_study(p):
    from ..experiments.cases import CASES
    from ..experiments.study import DEFAULT_EVALUATIONS, DEFAULT_SEEDS, DEFAULT_WORKERS

    what = p.add_mutually_exclusive_group()
    what.add_argument("--cases", type=int, nargs="+", choices=sorted(CASES), default=[1, 2, 3], metavar="CASE")
    what.add_argument(
        "--objectives",
        nargs="+",
        metavar="NAME",
        help="your own objectives instead of the cases (one study case): as optimize --objectives",
    )
    p.add_argument(
        "--norm",
        choices=("paper", "rms", "peak"),
        default="paper",
        help="how a series becomes one number, as optimize --norm",
    )
    p.add_argument(
        "--algorithms",
        nargs="+",
        choices=_algorithm_names(),
        default=["fa", "cs", "hcsfa", "nsga2"],
        metavar="ALG",
        help="fa cs hcsfa nsga2 (default: these four) or registered ones",
    )
    p.add_argument(
        "--reference",
        choices=_algorithm_names(),
        metavar="ALG",
        help="the algorithm the report tests against each other one "
        "(default hcsfa when it runs, else the first of --algorithms)",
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
    _add_hardware(p, "the algorithms")
    p.add_argument("--scheduler", metavar="ADDRESS", help="an existing Dask scheduler, e.g. tcp://host:8786")
    p.add_argument(
        "--workers",
        type=_at_most(MAX_WORKERS),
        default=DEFAULT_WORKERS,
        help=f"worker processes of the local cluster (default {DEFAULT_WORKERS})",
    )
    _add_linkage(p)


def _linkages_help() -> str:
    """Every registered linkage with its benchmark, speed and box, the default first."""
    parts = []
    for n in registry.names():
        m = registry.get(n)
        default = "default, " if n == registry.DEFAULT else ""
        parts.append(f"{n} ({default}{m.benchmark} at {m.rpm:g} rpm, bounds {m.default_bounds})")
    return ", ".join(parts)


#: The commands: name -> (help, the builder of its arguments).
COMMANDS = {
    "simulate": ("responses of one design over a revolution", _fill_simulate),
    "draw": ("picture of the linkage (and an animated revolution)", _fill_draw),
    "optimize": ("minimise the objectives of one case", _fill_optimize),
    "reproduce": ("the paper's Table 3 study on B1 (10 runs; B2 with --linkage slider-crank)", _fill_reproduce),
    "study": ("many seeds of each (case, algorithm) at equal budgets, on Dask", _fill_study),
}


def build_parser(only=None):
    """The ``fourbar`` parser: every command, with the arguments of the commands in
    ``only`` (a name or names; default all). ``build_parser(())``, the names and help
    lines alone, is what ``fourbar --help`` needs."""
    wanted = set(COMMANDS) if only is None else {only} if isinstance(only, str) else set(only)
    p = _Parser(prog="fourbar", description="Dynamics and dynamic balancing of planar four-bar linkages.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    for name, (text, fill) in COMMANDS.items():
        s = sub.add_parser(name, help=text)
        if name in wanted:
            fill(s)
        s.set_defaults(command=name)
    return p
