"""Figures of the counterweight mode on B1 (docs/counterweights.md): timings and trade-off.

    .venv/bin/python tools/counterweight_tradeoff.py [--reps 5]

(a) default [counterweights] (all links, R_p = L_p, M_p = 1.5 m_p, 10 mm steel): balanced
    Cases 1, 2, 3 by ``run_counterweights`` (the plate pairs' branch and bound and the
    ideal limit's cone program, the result dict with buildability): reduction, certificate and the warm
    wall time (median of ``--reps``; the first, cold run compiles and is reported apart);
(b) a roomier table (R = 0.2, 0.4, 0.4 m; M_p = k m_p for several k; 10 mm steel; arms
    of each link's bar section, the default): the best balanced Case-3 reduction (discs on
    arms, with the branch and bound's gap; ideal limit), the best shaking-force-only
    reduction (max over F_shx, F_shy) and the best shaking-moment-only reduction.

The regressor is the four-bar's generated one (``fourbar.regressor``, named in the
output). Timings are of this machine at this moment.
"""

import argparse
import statistics
import sys
import time
from pathlib import Path

from _machine import cpu_model  # tools/ is on sys.path when a tool runs

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import fourbar  # noqa: E402
from fourbar import mechanism  # noqa: E402
from fourbar.balancing.counterweights import counterweight_spec, run_counterweights, solve_counterweights  # noqa: E402

ROOMY_RADIUS = (0.2, 0.4, 0.4)
FACTORS = (0.5, 1.5, 3.0, 6.0, 12.0)


def regressor():
    """The four-bar's inertial layout (its generated regressor) and the regressor's name."""
    return fourbar.registry.get("four-bar").inertial_layout(), "fourbar.regressor"


def timings(mech, reps):
    print("| case | smallest reduction % | ideal limit % | gap [points] | cold [s] | warm median [s] |")
    print("|---|---|---|---|---|---|")
    for case in (1, 2, 3):
        t0 = time.perf_counter()
        run_counterweights(mech, case)
        cold = time.perf_counter() - t0
        warm = []
        for _ in range(reps):
            t0 = time.perf_counter()
            r = run_counterweights(mech, case)
            warm.append(time.perf_counter() - t0)
        c = r["certificate"]
        print(
            f"| {case} | {c['design_percent']:.3f} | {c['ideal_limit_percent']:.3f} | {c['gap_points']:.3f} | "
            f"{cold:.2f} | {statistics.median(warm):.3f} |"
        )


def tradeoff(mech, reg):
    print(f"\nroomier table: radius {ROOMY_RADIUS} m, 10 mm steel, M_p = k x m_p\n")
    print(
        "| k | added mass at most [kg] | balanced Case 3 (plate) % | gap [points] | F_shx / F_shy / M_sh % "
        "| ideal limit % | force only % | moment only % |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for k in FACTORS:
        table = {"radius": list(ROOMY_RADIUS), "max_mass": [k * float(m) for m in mech.original[7:10]]}
        spec = counterweight_spec(mech, table)  # the default arms: each link's bar section
        bal = solve_counterweights(mech, 3, spec=spec, layout=reg)
        ideal = solve_counterweights(mech, 3, spec=spec, ideal=True, layout=reg)
        force = solve_counterweights(mech, ("F_shx", "F_shy"), spec=spec, layout=reg)
        moment = solve_counterweights(mech, ("M_sh",), spec=spec, layout=reg)
        each = " / ".join(f"{v:.1f}" for v in bal.reduction_percent.values())
        print(
            f"| {k:g} | {sum(spec.max_mass):.3f} | {100 * (1 - bal.value):.2f} | {100 * (bal.value - bal.bound):.3f} "
            f"| {each} | {100 * (1 - ideal.bound):.2f} "
            f"| {100 * (1 - force.value):.2f} | {100 * (1 - moment.value):.2f} |"
        )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    reg, name = regressor()
    print(f"machine: {cpu_model()}; regressor: {name}\n")
    mech = mechanism.builtin("b1")
    timings(mech, args.reps)
    tradeoff(mech, reg)


if __name__ == "__main__":
    main()
