"""The ``fourbar`` command line: simulate, optimize, reproduce, study.

Every user error ends in one line on stderr and exit status 2; never a traceback.
"""
import argparse
import math
import sys

from .design import RESPONSES, UNITS, InfeasibleDesign
from .io import UsageError


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, not argparse's usage block
        raise UsageError(message)


def _positive_float(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number: {text!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return v


def _print_objectives(F, names=RESPONSES, header="F_j (paper's eq. 51)"):
    print(f"{'response':8s} {header}")
    for name, v in zip(RESPONSES, F):
        if name in names:
            print(f"{name:8s} {v:.6g} {UNITS[name]}")


def cmd_simulate(args):
    from . import benchmark, evaluate, plots
    from .io import read_design_json, write_series_csv
    from .mechanism import load_mechanism

    if args.design and args.mechanism:
        raise UsageError("give --design or --mechanism, not both")
    if args.mechanism:
        mech = load_mechanism(args.mechanism)
        x, rpm, label = mech.original, mech.rpm, str(args.mechanism)
    elif args.design:
        x, rpm, label = read_design_json(args.design), benchmark.RPM, str(args.design)
    else:
        x, rpm, label = benchmark.ORIGINAL, benchmark.RPM, "B1 original"
    if args.rpm is not None:
        rpm = args.rpm
    grid = evaluate.grid_for(rpm)
    series = evaluate.responses(x, **grid)  # raises InfeasibleDesign with the reason
    _print_objectives(evaluate.objectives(x, **grid))
    if args.csv:
        write_series_csv(args.csv, series, ["t", "theta1", "theta2", "theta3", *RESPONSES])
        print(f"wrote {args.csv}")
    if args.plot:
        plots.responses_figure(args.plot, [(label, series)],
                               title=f"{label}, {rpm:g} rpm")
        print(f"wrote {args.plot}")
    return 0


def build_parser():
    p = _Parser(prog="fourbar", description="Dynamics and dynamic balancing of planar four-bar linkages.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    s = sub.add_parser("simulate", help="responses of one design over a revolution")
    s.add_argument("--design", metavar="FILE.json", help="JSON object of the 16 design variables (default: B1 original)")
    s.add_argument("--mechanism", metavar="FILE.toml", help="mechanism file; its [design] and [motion] are used")
    s.add_argument("--csv", metavar="OUT.csv", help="write the time series")
    s.add_argument("--plot", metavar="OUT.png", help="draw the responses over the revolution")
    s.add_argument("--rpm", type=_positive_float, help="crank speed (default 300, or the mechanism's)")
    s.set_defaults(func=cmd_simulate)

    from . import experiments, study
    experiments.add_commands(sub, _positive_float)
    study.add_command(sub)
    return p


def main(argv=None):
    try:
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
