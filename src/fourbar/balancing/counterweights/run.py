"""The counterweight run: the optimum of the pairs of discs on arms and the ideal limit of a case, its result
dict and files (:func:`run_counterweights`), the printed summary and ``fourbar optimize
--counterweights`` (:func:`cli_counterweights`)."""

from __future__ import annotations

import dataclasses
import math

from ... import __version__, objective_sets
from ...counter_rotor import ROTOR_RESPONSES, CounterRotor, WithCounterRotor, load_counter_rotor, rotor_costs
from ...design import RESPONSES, as_dict
from ...experiments.cases import case_field, case_text
from ...experiments.identity import g_field, parts_field
from ...experiments.run import case_reductions, reduction_percent
from ...experiments.run_files import write_run
from ...io import UsageError
from ...linkages.fourbar.drawing import comparison_figure
from ...measures import resultant_measures
from ..errors import BalancingError, SolverFailure
from .buildable import buildability
from .clearance import Clearance, clearance_check, clearance_line, load_clearance, respecting
from .cone_program import CounterweightResult, case_objectives, solve_counterweights
from .spec import counterweight_spec, load_counterweights
from .workshop import write_parts_csv, write_parts_dxf

#: The files a counterweight run writes beside a run's (RUN_FILES).
WORKSHOP_FILES = ("parts.csv", "parts.dxf")

#: Certificate tolerance (percentage points): the cone program's optimum and the
#: re-evaluated design agree to the solver's tolerance, about 1e-6 points.
GAP_TOLERANCE_POINTS = 1e-4


def _certificate(res: CounterweightResult, limit: CounterweightResult) -> dict:
    B, D, S = 100.0 * (1.0 - res.bound), 100.0 * (1.0 - res.value), 100.0 * (1.0 - res.solver_value)
    if abs(S - D) > GAP_TOLERANCE_POINTS:
        raise SolverFailure(
            f"the cone program's optimum ({S:.6f} %) and its design's re-evaluated value "
            f"({D:.6f} %) disagree: the solver's answer is not accurate enough"
        )
    return {
        "kind": "counterweights: branch and bound over the pairs' disc masses and arm lengths, relaxed and exact cone programs",
        "bound_percent": B,
        "design_percent": D,
        "gap_points": max(B - D, 0.0),
        "boxes": res.boxes,
        "failed_solves": res.failed_solves,
        "solver_residual_points": S - D,
        "ideal_limit_percent": 100.0 * (1.0 - limit.bound),
    }


def run_counterweights(
    mech, case, *, balanced=True, spec=None, out=None, layout=None, clearance=None, norm="paper", rotor=None
) -> dict:
    """Solve the counterweight problem of ``case`` on ``mech`` (plate parts and the ideal
    limit) and return the result dict; with ``out`` write result.json, responses.csv and
    the workshop's parts.csv and parts.dxf (:mod:`.workshop`). ``clearance``: a
    :class:`.clearance.Clearance`, its lowest y respected (the regions shrunk) and both
    rules checked over the revolution (``result["clearance"]``). ``rotor``: a
    :class:`fourbar.counter_rotor.CounterRotor` optimised with them (``spec.links`` may
    then be empty: the rotor alone); ``result["counter_rotor"]`` its parts and costs."""
    import time

    spec = counterweight_spec(mech) if spec is None else spec
    clearance = Clearance() if clearance is None else clearance
    spec = respecting(spec, mech.original, clearance, mech.name)
    names, idx = case_objectives(case)
    t0 = time.perf_counter()
    res = solve_counterweights(mech, case, balanced=balanced, spec=spec, layout=layout, norm=norm, rotor=rotor)
    limit = solve_counterweights(
        mech, case, balanced=balanced, spec=spec, ideal=True, layout=layout, norm=norm, rotor=rotor
    )
    wall = time.perf_counter() - t0
    model = mech.model  # with the mechanism's fixed parts, if any
    original_model = model
    if rotor is not None:  # the machine with the rotor and its gear on the rocker (or neither)
        hardware = mech.replace(parts=(*mech.parts, rotor.rocker_gear())) if res.rotor_fitted else mech
        model = WithCounterRotor(hardware.model, rotor, res.rotor_inertia or 0.0)
    # the responses, then the resultant magnitudes when one is an objective (objective_sets)
    magnitudes = objective_sets.has_magnitudes(idx, model)
    every = (
        model.objectives
        if norm == "paper" and not magnitudes
        else objective_sets.measure_function(model, norm, magnitudes)
    )
    responses = objective_sets.choices(model) if magnitudes else RESPONSES
    F = every(res.design, **mech.grid)
    F0 = (
        original_model.objectives
        if norm == "paper" and not magnitudes
        else objective_sets.measure_function(original_model, norm, magnitudes)
    )(mech.original, **mech.grid)
    series, original_series = (
        model.response_series(res.design, **mech.grid),
        original_model.response_series(mech.original, **mech.grid),
    )
    links = {
        str(p): {
            "added": dict(zip(("dm", "du", "dv", "dI"), map(float, res.added[p - 1]))),
            "parts": res.parts.get(str(p), []),
        }
        for p in spec.links
    }
    result = {
        "fourbar_version": __version__,
        "case": case_field(case),
        "objective_names": names,
        "algorithm": "counterweights",
        "balanced": bool(balanced),
        "weights": None if balanced else [1.0 / len(names)] * len(names),
        "seed": None,
        **({"norm": norm} if norm != "paper" else {}),
        "mechanism": mech.name,
        "rpm": mech.rpm,
        **parts_field(mech),
        **g_field(mech),
        "design": as_dict(res.design),
        "original_design": as_dict(mech.original),
        "objectives": dict(zip(responses, map(float, F))),
        "original_objectives": dict(zip(responses, map(float, F0))),
        "reduction_percent": reduction_percent(F, F0, responses),
        "case_reduction_percent": case_reductions(reduction_percent(F, F0, responses), names),
        "resultants": resultant_measures(series, model.resultants),
        "original_resultants": resultant_measures(original_series, model.resultants),
        "wall_time_s": wall,
        "certificate": _certificate(res, limit),
        "counterweights": {
            "spec": spec.to_dict(),
            "links": links,
            "ideal_limit_reduction_percent": {n: 100.0 * (1.0 - float(v)) for n, v in zip(names, limit.values)},
        },
        "buildability": buildability(res.design, mech, spec),
        "clearance": clearance_check(res.design, res.parts, clearance),
    }
    if rotor is not None:
        inertia = float(res.rotor_inertia or 0.0)
        result["counter_rotor"] = {
            "fitted": res.rotor_fitted,
            "spec": rotor.to_dict(),
            "parts": rotor.parts(inertia, float(mech.original[3])),
            "ideal_limit_inertia": limit.rotor_inertia,
            "costs": rotor_costs(series, original_series, rotor),
        }
        result["certificate"]["kind"] = (
            result["certificate"]["kind"] + ", with the counter-rotor's inertia a variable of each"
            if spec.links
            else "counter-rotor: one cone program over its inertia, exact"
        )
    if out is not None:
        from pathlib import Path

        write_run(Path(out), result, mech, figures=False, model=model, extra=() if rotor is None else ROTOR_RESPONSES)
        write_parts_csv(Path(out) / "parts.csv", result)
        write_parts_dxf(Path(out) / "parts.dxf", result, {p: float(mech.original[p - 1]) for p in (1, 2, 3)})
        whole = model.inertial_layout().with_fixed  # the links drawn with their fixed parts
        comparison_figure(
            Path(out) / "mechanism.png",
            [("original", whole(mech.original)), (f"with {_hardware(rotor, spec)}", whole(res.design))],
            0.0,
            title=f"{case_text(case, capital=True)}, {_hardware(rotor, spec)} ({mech.name})",
            parts={int(p): link["parts"] for p, link in links.items()},
            rotor=result["counter_rotor"]["parts"] if rotor is not None and res.rotor_fitted else None,
        )
    return result


def _hardware(rotor, spec) -> str:
    """What a run adds: counterweights, a counter-rotor, or both."""
    if rotor is None:
        return "counterweights"
    return "counterweights and a counter-rotor" if spec.links else "a counter-rotor"


def summary_lines(r: dict) -> list:
    """The printed summary of a counterweight result (lines of text)."""
    m = {"paper": "F_j", "rms": "RMS", "peak": "peak"}[str(r.get("norm", "paper"))]
    mode = f"balanced (min max {m}/{m}0)" if r["balanced"] else "weighted (equal weights)"
    c = r["certificate"]
    lines = [
        f"{case_text(r['case'], r['objective_names'])}, counterweights, {mode}: the best pairs of discs on arms, certified, in {r['wall_time_s']:.2f} s",
        f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s}"
        + ("" if m == "F_j" else f"   (the {m} of each series: --norm)"),
    ]
    for n in r["objectives"]:
        red = r["reduction_percent"][n]
        lines.append(
            f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} "
            f"{'n/a' if red is None else f'{red:12.3f}'}{'*' if n in r['objective_names'] else ' '}"
        )
    if c["boxes"] is None:  # no counterweights: the rotor's one exact program
        lines.append(
            f"certificate: no rotor inertia in [0, {r['counter_rotor']['spec']['max_inertia']:g}] kg m^2 reaches more "
            f"than {round(c['bound_percent'], 3) + 0.0:.3f} % (one cone program, exact); this design "
            f"{round(c['design_percent'], 3) + 0.0:.3f} %"  # + 0.0: no "-0.000" of round-off
        )
    else:
        lines.append(
            f"certificate: no pair of plate discs on arms in the regions reaches more than {c['bound_percent']:.3f} % "
            f"(branch and bound, {c['boxes']} boxes); this design {c['design_percent']:.3f} %, gap "
            f"{c['gap_points']:.3f} points; any counterweight of any shape in the regions: at most "
            f"{c['ideal_limit_percent']:.3f} %"
        )
    if r.get("clearance"):
        lines.append(clearance_line(r["clearance"]))
    if "counter_rotor" in r:
        lines += rotor_lines(r["counter_rotor"])
    for p, link in r["counterweights"]["links"].items():
        a = link["added"]
        if not link["parts"]:
            lines.append(f"link {p}: no counterweight")
            continue
        lines.append(
            f"link {p}: add {a['dm']:.4g} kg (two discs of {r['counterweights']['spec']['thickness'] * 1e3:g} mm "
            f"plate, one per face, each on its arm from the joint):"
        )
        for q in link["parts"]:
            arm = q.get("arm_length", 0.0)
            lines.append(
                f"  {q['face']:5s} disc {q['mass']:.4g} kg, diameter {q['diameter'] * 1e3:.1f} mm, "
                f"centre {q['radius'] * 1e3:.1f} mm from the joint at {math.degrees(q['angle']):.1f} deg "
                "from the link line"
                + (
                    f"; arm {arm * 1e3:.1f} x {q['arm_width'] * 1e3:.1f} mm, {q['arm_mass']:.4g} kg"
                    if arm > 0 and q.get("arm_mass", 0.0) > 0
                    else ""
                )
            )
    return lines


def rotor_lines(c: dict) -> list:
    """The summary's lines of a counter-rotor: its parts, then what it costs."""
    p, k = c["parts"], c["costs"]
    if not c["fitted"]:
        return [
            f"counter-rotor: not fitted: no inertia up to {c['spec']['max_inertia']:g} kg m^2 pays for itself and the "
            f"rocker's gear ({p['rocker_gear_mass']:.3g} kg) in this case; the design above has neither (certified)"
        ]
    return [
        f"counter-rotor: J_r {p['inertia']:.5g} kg m^2 (of {c['spec']['max_inertia']:g} allowed): a disc of "
        f"{p['diameter'] * 1e3:.1f} mm x {p['thickness'] * 1e3:.2f} mm, {p['mass']:.4g} kg, on an axis at "
        f"({p['axis'][0] * 1e3:.1f}, {p['axis'][1] * 1e3:.1f}) mm, geared to the rocker at k = {p['ratio']:g} "
        f"(pitch radii: rocker {p['rocker_pitch_radius'] * 1e3:.1f} mm, rotor {p['rotor_pitch_radius'] * 1e3:.1f} mm; "
        f"the rocker's gear {p['rocker_gear_mass']:.3g} kg)",
        f"  what it costs: drive torque peak {k['original_M1_peak']:.4g} -> {k['M1_peak']:.4g} N m, RMS "
        f"{k['original_M1_rms']:.4g} -> {k['M1_rms']:.4g} N m; bearing O4 peak {k['original_O4_peak']:.4g} -> "
        f"{k['O4_peak']:.4g} N; the rotor's bearing peak {k['R_peak']:.4g} N, mesh force peak "
        f"{k['mesh_force_peak']:.4g} N; rotor speed up to {k['rotor_speed_peak_rpm']:.0f} rpm",
    ]


def cli_counterweights(mech, case, balanced, mechanism_file, out, norm="paper", rotor=False) -> dict:
    """``fourbar optimize --counterweights`` (``--counter-rotor``: ``rotor`` True, with
    counterweights or alone): solve, write ``out``/result.json, print the summary (the
    command adds its loads, worse and buildable lines); the result."""
    spec = load_counterweights(mechanism_file, mech) if mechanism_file else counterweight_spec(mech)
    clearance = load_clearance(mechanism_file) if mechanism_file else Clearance()
    counter_rotor = None
    if rotor:
        counter_rotor = load_counter_rotor(mechanism_file) if mechanism_file else CounterRotor()
        if rotor == "alone":
            spec = dataclasses.replace(spec, links=())
        if case in (1, 2):
            raise UsageError(
                f"--counter-rotor: Case {case} would weigh the rotor's bearing (X_R, Y_R), which the original "
                "machine does not have to normalise by; Case 3 or --objectives (e.g. F_shx F_shy M_sh M1)"
            )
    try:
        r = run_counterweights(
            mech, case, balanced=balanced, spec=spec, out=out, clearance=clearance, norm=norm, rotor=counter_rotor
        )
    except BalancingError as e:
        raise UsageError(f"counterweights: {e}") from None
    print("\n".join(summary_lines(r)))
    return r
