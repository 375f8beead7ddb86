"""``fourbar optimize``: one run of a case, its files and its summary."""

from __future__ import annotations

import math
import sys
from pathlib import Path

from .. import registry
from ..balancing.counterweights import cli_counterweights
from ..balancing.counterweights.run import WORKSHOP_FILES
from ..experiments.cases import case_names, case_text
from ..experiments.identity import existing_run
from ..experiments.results import RunResult
from ..experiments.run import default_iterations, run_identity, run_optimization, termination
from ..experiments.run_files import RUN_FILES
from ..fixed_parts import WithFixedParts, parse_parts
from ..io import UsageError, read_design_source
from ..optim import label
from .common import _linkage, _mechanism_from_args, _output_folder, _refuse_fixed_box, _rule_line, parts_lines


def _print_run_summary(r: RunResult, out: Path) -> None:
    model = registry.get(r.get("linkage"))

    measure = {"paper": "F_j", "rms": "RMS", "peak": "peak"}[str(r.get("norm", "paper"))]
    mode = f", balanced (min max {measure}/{measure}0)" if r["balanced"] else ""
    whole = r.get("run_time_s", r["wall_time_s"])
    print(
        f"{case_text(r['case'], r['objective_names'])}, {label(r['algorithm'])}{mode}, seed {r['seed']}: "
        f"{r['evaluations']} evaluations; the whole run took {whole:.2f} s "
        f"(the optimiser {r['wall_time_s']:.2f} s, its archive included; then the certificate and files)"
    )
    print(f"{r['mechanism']} at {r['rpm']:g} rpm, bounds {r['bounds']}")
    if r.get("parts"):
        for line in parts_lines(WithFixedParts(model, parse_parts(r["parts"], model, "result"))):
            print(line)
    if r.get("start_design"):
        print("started from the given design (--start); reductions against the original")
    print(f"{'':8s} {measure + (' (minimised: --norm)' if r.get('norm') else ''):>25s} {'':12s} {'peak':>25s}")
    print(
        f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s} "
        f"{'original':>12s} {'optimised':>12s} unit"
    )
    peak0 = {n: m["peak"] for n, m in r["original_measures"].items()}
    peak = {n: m["peak"] for n, m in (r["measures"] or {}).items()}
    peak0.update({n: m["peak"] for n, m in (r.get("original_resultants") or {}).items()})
    peak.update({n: m["peak"] for n, m in (r.get("resultants") or {}).items()})
    for n in r["objectives"]:  # the responses, then any magnitude that is an objective
        mark = "*" if n in r["objective_names"] else " "
        value = r["reduction_percent"][n]
        red = f"{'n/a':>12s}" if value is None else f"{value:12.3f}"
        print(
            f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} {red}{mark}"
            f"{peak0[n]:12.6g} {peak.get(n, math.inf):12.6g} {model.units.get(n, 'N')}"
        )
    for line in _resultant_lines(r) + _worse_lines(r, model) + [_buildable_line(r, model)]:
        print(line)
    print(f"original:  {model.facts_line(r['original_kinematics'])}")
    print(f"optimised: {model.facts_line(r['kinematics'])}")
    rule = r.get("min_transmission_angle")
    if rule is not None:
        print(_rule_line(rule, r["original_kinematics"], "the original"))
        print(_rule_line(rule, r["kinematics"], "the optimised design"))
    a = r["archive_info"]
    # a case's objectives have F_j(original) > 0 (the case problem refuses a zero), so no None here
    worst = min(float(r["reduction_percent"][n] or 0.0) for n in r["objective_names"])
    print(
        f"(* minimised: {case_text(r['case'], r['objective_names'])}) smallest reduction of the design: {worst:.3f} %"
    )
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


def _change(new: float, old: float) -> str:
    return f"{100.0 * (new / old - 1.0):+.1f} %" if old > 0 else "n/a"


def _resultant_lines(r: RunResult) -> list[str]:
    """The resultant pin forces and the shaking force's magnitude: peak and RMS, both designs."""
    orig, new = r.get("original_resultants"), r.get("resultants")
    if not orig or not new:
        return []
    out = [
        f"{'':8s} {'peak of |F|':>35s} {'RMS of |F|':>35s}",
        f"{'resultant':8s} {'original':>12s} {'optimised':>12s} {'change':>9s} "
        f"{'original':>12s} {'optimised':>12s} {'change':>9s}",
    ]
    for n, m0 in orig.items():
        m = new[n]
        out.append(
            f"{n:8s} {m0['peak']:12.6g} {m['peak']:12.6g} {_change(m['peak'], m0['peak']):>9s} "
            f"{m0['rms']:12.6g} {m['rms']:12.6g} {_change(m['rms'], m0['rms']):>9s} {m0['unit']}"
        )
    return out


def _worse_lines(r: RunResult, model) -> list[str]:
    """Every quantity the optimised design makes worse than the original (F_j, or a resultant's peak or RMS)."""
    worse = [
        f"{n} F_j {_change(r['objectives'][n], r['original_objectives'][n])}"
        for n in r["objectives"]
        if (r["reduction_percent"][n] or 0.0) < 0
    ]
    orig, new = r.get("original_resultants") or {}, r.get("resultants") or {}
    for n, m0 in orig.items():
        for key in ("peak", "rms"):
            if n in new and new[n][key] > m0[key]:
                worse.append(f"{n} {key} {_change(new[n][key], m0[key])}")
    return [f"worse than the original: {', '.join(worse)}"] if worse else ["worse than the original: nothing"]


def _buildable_line(r: RunResult, model) -> str:
    """Whether counterweights added to the original links make the design, per link."""
    b = r.get("buildability")
    what = "buildable by adding counterweights to the original links"
    if b is None:
        if "counterweights" not in model.file_tables:
            return f"{what}: not assessed (the {model.name} has no model of counterweights)"
        return f"{what}: no (no feasible design)"
    if b["buildable"]:
        return f"{what}: yes"
    names = {str(p): link.name for p, link in enumerate(model.inertial_layout().links, 1)}
    why = [f"{names.get(p, p)}: {', '.join(v['why']) or 'ok'}" for p, v in b["links"].items()]
    if b.get("ground_length_changed"):
        why.append("ground: length")
    return f"{what}: no ({'; '.join(why)}; buildability in result.json says why)"


def _check_rule_at_fixed_lengths(mech):
    """Counterweights keep the lengths: a rule they break cannot be met (one line)."""
    deg = mech.min_transmission_angle
    facts = mech.model.kinematic_facts(mech.original)
    if deg is not None and not (facts["worst_transmission_angle_deg"] or 0.0) >= deg:
        raise UsageError(f"--counterweights keeps the lengths, and {_rule_line(deg, facts, mech.name)}")


def _check_counterweights_folder(out, force):
    """A counterweights run never reuses a folder's result: it replaces it only with --force."""
    if (out / "result.json").exists() and not force:
        raise UsageError(f"{out} holds a result; give another --out, or --force to replace it")
    if force:
        for name in RUN_FILES + WORKSHOP_FILES:
            (out / name).unlink(missing_ok=True)


def _existing_run(args, case, mech, out, start):
    """The finished identical run in ``out``, None to run; an error for another run (--force)."""
    iterations, evaluations = args.iterations, args.evaluations
    if iterations is None and evaluations is None:
        iterations = default_iterations(args.algorithm)
    termination(args.algorithm, iterations, evaluations)  # a bad budget first, in one line
    want = run_identity(
        mech,
        case,
        args.algorithm,
        args.seed,
        iterations=iterations,
        evaluations=evaluations,
        balanced=args.balanced,
        start=start,
        norm=args.norm,
    )
    return existing_run(out, want, args.archive_cap, args.force)


def run(args):
    _output_folder(args.out)
    model = registry.get(_linkage(args))
    if args.counterweights and "counterweights" not in model.file_tables:
        having = " and ".join(registry.names_with(lambda m: "counterweights" in m.file_tables))
        raise UsageError(
            f"--counterweights is for the {having}; for the {model.name} a --balanced run's "
            "certificate says what its link masses can reach"
        )
    mech = _mechanism_from_args(args)
    case = args.case if args.objectives is None else case_names(tuple(args.objectives), mech.model)
    out = Path(args.out)
    if args.counter_rotor and "counter_rotor" not in model.file_tables:
        raise UsageError(f"--counter-rotor is geared to a four-bar's rocker; the {model.name} has none")
    if args.counterweights or args.counter_rotor:
        _check_rule_at_fixed_lengths(mech)
        _check_counterweights_folder(out, args.force)
        rotor = False if not args.counter_rotor else (True if args.counterweights else "alone")
        r = cli_counterweights(mech, case, args.balanced, args.mechanism, out, args.norm, rotor)
        for line in _resultant_lines(r) + _worse_lines(r, mech.model) + [_buildable_line(r, mech.model)]:
            print(line)
        print(f"results in {out}/ (parts.csv and parts.dxf: the discs for the workshop, in mm)")
        return 0
    _refuse_fixed_box(mech)
    start = None
    if args.start:  # of the run's linkage (_linkage checked it)
        start = read_design_source(args.start).design
    done = _existing_run(args, case, mech, out, start)
    if done is not None:
        print(f"{out}/ holds this run, finished: not run again (--force runs it anew)")
        _print_run_summary(done, out)
        return 0
    try:
        r = run_optimization(
            mech,
            case,
            args.algorithm,
            args.seed,
            iterations=args.iterations,
            evaluations=args.evaluations,
            out=out,
            quiet=args.quiet,
            balanced=args.balanced,
            archive_cap=args.archive_cap,
            start=start,
            norm=args.norm,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; best result so far written to {out / 'result.json'}", file=sys.stderr)
        return 130
    _print_run_summary(r, out)
    return 0
