"""What a transmission-angle rule costs in balancing on B1.

    .venv/bin/python tools/transmission_rule_cost.py [--algorithm cs] [--evaluations 25025]
        [--seeds 3] [--limits 0 40 45 50] [--cases 1 3]

For each case and limit (degrees; 0 = no rule), runs the balanced mode (minimise the
largest F_j / F_j(original) of the case, B1 bounds, 300 rpm) on the case problem
``fourbar.problem(case, balanced=True, min_transmission_angle=limit)`` (what
``fourbar optimize --balanced --min-transmission-angle`` runs), seeds 1..N, with the
original in the initial population as ``fourbar optimize`` has it, and prints the
median (min..max) best balanced reduction in percent and the kinematic facts of the
best seed's design.  The reductions are against the original B1 without the rule;
B1 itself (worst transmission angle 38.6 deg) breaks a 40 deg rule, so under it the
original in the population is infeasible and loses to any feasible design.
"""

import argparse
import math
import statistics

import fourbar
import fourbar.balancing.convex  # noqa: F401  (registers --algorithm convex)
from fourbar.linkages.fourbar.assembly import kinematic_facts
from fourbar.linkages.fourbar.benchmark import ORIGINAL
from fourbar.optim import Termination, minimize


def run(case, limit, algorithm, evaluations, seed):
    p = fourbar.problem(case, balanced=True, min_transmission_angle=limit or None)
    r = minimize(p, algorithm, Termination(evaluations=evaluations), seed=seed, x0=p.original_design, rule="scalar")
    return 100 * (1 - float(r.f[0])), r.x


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--algorithm", default="cs")
    ap.add_argument("--evaluations", type=int, default=25025)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--limits", type=float, nargs="+", default=[0, 40, 45, 50])
    ap.add_argument("--cases", type=int, nargs="+", default=[1, 3])
    a = ap.parse_args(argv)
    print(f"B1, balanced mode, {a.algorithm}, {a.evaluations} evaluations, seeds 1..{a.seeds}")
    print("| case | rule | balanced reduction %, median (min..max) | best design: worst mu, mu range, rocker swing |")
    print("|---|---|---|---|")
    for case in a.cases:
        for limit in a.limits:
            runs = [run(case, limit, a.algorithm, a.evaluations, s) for s in range(1, a.seeds + 1)]
            red = [r for r, _ in runs if math.isfinite(r)]  # not the runs that found no feasible design
            rule = f"mu in [{limit:g}, {180 - limit:g}] deg" if limit else "none"
            best = max(runs, key=lambda t: t[0])
            if not math.isfinite(best[0]):
                print(f"| {case} | {rule} | no feasible design found | |", flush=True)
                continue
            f = kinematic_facts(best[1])
            swing = "n/a" if f["rocker_swing_deg"] is None else f"{f['rocker_swing_deg']:.2f} deg"
            few = "" if len(red) == len(runs) else f", {len(red)} of {len(runs)} seeds found a feasible design"
            print(
                f"| {case} | {rule} | {statistics.median(red):.2f} ({min(red):.2f}..{max(red):.2f}){few} | "
                f"{f['worst_transmission_angle_deg']:.2f} deg, {f['transmission_angle_min_deg']:.2f}.."
                f"{f['transmission_angle_max_deg']:.2f} deg, {swing} |",
                flush=True,
            )
    f = kinematic_facts(ORIGINAL)
    print(
        f"original B1: worst mu {f['worst_transmission_angle_deg']:.2f} deg, mu "
        f"{f['transmission_angle_min_deg']:.2f}..{f['transmission_angle_max_deg']:.2f} deg, "
        f"rocker swing {f['rocker_swing_deg']:.2f} deg"
    )


if __name__ == "__main__":
    main()
