"""What a transmission-angle rule costs in balancing on B1.

    .venv/bin/python tools/transmission_rule_cost.py [--algorithm cs] [--evaluations 25025]
        [--seeds 3] [--limits 0 40 45 50] [--cases 1 3]

For each case and limit (degrees; 0 = no rule), runs the balanced mode (minimise the
largest F_j / F_j(original) of the case, B1 bounds, 300 rpm) with
``fourbar.objectives(..., min_transmission_angle=limit)`` as the evaluator, seeds
1..N, and prints the median (min..max) best balanced reduction in percent and the
kinematic facts of the best seed's design.  With a rule the original B1 (worst
transmission angle 38.6 deg) is not a starting design: it breaks a 40 deg rule.
"""
import argparse
import statistics

import numpy as np

import fourbar
from fourbar.assembly import kinematic_facts
from fourbar.benchmark import BOUNDS, ORIGINAL
from fourbar.design import RESPONSES
from fourbar.optim import Problem, Termination, minimize

CASES = {1: RESPONSES[:8], 2: RESPONSES[:9], 3: RESPONSES[9:]}  # docs/conventions.md


def run(case, limit, algorithm, evaluations, seed):
    idx = np.array([RESPONSES.index(n) for n in CASES[case]])
    F0 = fourbar.objectives(ORIGINAL)[idx]  # reductions always against the original

    def balanced(X):
        F = fourbar.objectives(X, min_transmission_angle=limit or None)[:, idx] / F0
        return F.max(axis=1)  # a row of inf stays inf

    p = Problem(BOUNDS["b1"][:, 0], BOUNDS["b1"][:, 1], balanced, 1)
    r = minimize(p, algorithm, Termination(evaluations=evaluations), seed=seed,
                 x0=None if limit else ORIGINAL, rule="scalar")
    return 100 * (1 - float(balanced(r.x[None])[0])), r.x


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--algorithm", default="cs")
    ap.add_argument("--evaluations", type=int, default=25025)
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--limits", type=float, nargs="+", default=[0, 40, 45, 50])
    ap.add_argument("--cases", type=int, nargs="+", default=[1, 3])
    a = ap.parse_args(argv)
    print(f"B1, balanced mode, {a.algorithm}, {a.evaluations} evaluations, seeds 1..{a.seeds}")
    print("| case | rule | balanced reduction %, median (min..max) | best design: worst mu, "
          "mu range, rocker swing |")
    print("|---|---|---|---|")
    for case in a.cases:
        for limit in a.limits:
            runs = [run(case, limit, a.algorithm, a.evaluations, s) for s in range(1, a.seeds + 1)]
            red = [r for r, _ in runs]
            f = kinematic_facts(max(runs, key=lambda t: t[0])[1])
            rule = f"mu in [{limit:g}, {180 - limit:g}] deg" if limit else "none"
            print(f"| {case} | {rule} | {statistics.median(red):.2f} ({min(red):.2f}..{max(red):.2f}) | "
                  f"{f['worst_transmission_angle_deg']:.2f} deg, {f['transmission_angle_min_deg']:.2f}.."
                  f"{f['transmission_angle_max_deg']:.2f} deg, {f['rocker_swing_deg']:.2f} deg |",
                  flush=True)
    f = kinematic_facts(ORIGINAL)
    print(f"original B1: worst mu {f['worst_transmission_angle_deg']:.2f} deg, mu "
          f"{f['transmission_angle_min_deg']:.2f}..{f['transmission_angle_max_deg']:.2f} deg, "
          f"rocker swing {f['rocker_swing_deg']:.2f} deg")


if __name__ == "__main__":
    main()
