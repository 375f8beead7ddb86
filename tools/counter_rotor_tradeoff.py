"""Figures of the counter-rotor on B1 (docs/counterweights.md, "A counter-rotor"): trade-off,
timings and one picture.

    .venv/bin/python tools/counter_rotor_tradeoff.py [--reps 5] [--figure docs/figures/b1_counter_rotor.png]

(a) The rotor geared to the rocker (k = -1, rocker pitch radius 50 mm, axis 100 mm right
    of O4, 20 deg teeth, a 200 mm steel disc) with its inertia allowed up to J_max: the
    best balanced Case 3 (F_shx, F_shy, M_sh) with the default counterweights (pairs of
    discs on arms, branch and bound: reduction and gap; the ideal limit) and with the rotor
    alone; the J_r chosen and the drive torque, O4 bearing and mesh force that come with it.
(b) Roomier counterweight tables (R = 0.2, 0.4, 0.4 m, M_p = k m_p) with the rotor: whether
    the shaking force and moment can be cancelled together (the ideal limit near 100 %).
(c) The warm wall time of ``run_counterweights`` with the rotor (median of ``--reps``).
(d) The picture: F_sh and M_sh over the revolution, original, counterweights alone and
    counterweights with the rotor.

Timings are of this machine at this moment.
"""

import argparse
import dataclasses
import statistics
import sys
import time
from pathlib import Path

from _machine import cpu_model  # tools/ is on sys.path when a tool runs

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import numpy as np  # noqa: E402

from fourbar import mechanism  # noqa: E402
from fourbar.balancing.counterweights import counterweight_spec, run_counterweights  # noqa: E402
from fourbar.counter_rotor import CounterRotor, WithCounterRotor  # noqa: E402

LIMITS = (0.0, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1)
ROOMY_RADIUS = (0.2, 0.4, 0.4)


def _case3(r) -> str:
    return " / ".join(f"{r['reduction_percent'][n]:.1f}" for n in ("F_shx", "F_shy", "M_sh"))


def tradeoff(mech):
    print(
        "| J_max [kg m^2] | with counterweights: Case 3 % | gap | ideal limit % | F_shx / F_shy / M_sh % "
        "| J_r [kg m^2] | M1 peak / RMS [N m] | O4 peak [N] | mesh peak [N] | rotor alone: Case 3 % | M_sh only % |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    alone_spec = dataclasses.replace(counterweight_spec(mech), links=())  # the rotor alone
    for J in LIMITS:
        rotor = CounterRotor(max_inertia=J) if J > 0 else None
        r = run_counterweights(mech, 3, rotor=rotor)
        c = r["certificate"]
        if rotor is None:
            s = mech.model.response_series(np.array(list(r["design"].values())), **mech.grid)
            M1 = np.asarray(s["M1"])
            cost = f"{np.max(np.abs(M1)):.2f} / {np.sqrt(np.mean(M1[:-1] ** 2)):.2f}"
            o4 = f"{np.max(np.hypot(s['X_O4'], s['Y_O4'])):.0f}"
            inertia, mesh, alone, moment = "0", "-", "0.0", "0.0"
        else:
            k, p = r["counter_rotor"]["costs"], r["counter_rotor"]["parts"]
            cost, o4 = f"{k['M1_peak']:.2f} / {k['M1_rms']:.2f}", f"{k['O4_peak']:.0f}"
            inertia, mesh = f"{p['inertia']:.4f}", f"{k['mesh_force_peak']:.0f}"
            a = run_counterweights(mech, 3, rotor=rotor, spec=alone_spec)
            m = run_counterweights(mech, ("M_sh",), rotor=rotor, spec=alone_spec)
            alone, moment = f"{a['certificate']['design_percent']:.1f}", f"{m['certificate']['design_percent']:.1f}"
        print(
            f"| {J:g} | {c['design_percent']:.2f} | {c['gap_points']:.3f} | {c['ideal_limit_percent']:.2f} "
            f"| {_case3(r)} | {inertia} | {cost} | {o4} | {mesh} | {alone} | {moment} |"
        )
    orig = mech.model.response_series(mech.original, **mech.grid)
    M1 = np.asarray(orig["M1"])
    print(
        f"\noriginal: M1 peak / RMS {np.max(np.abs(M1)):.2f} / {np.sqrt(np.mean(M1[:-1] ** 2)):.2f} N m, "
        f"O4 peak {np.max(np.hypot(orig['X_O4'], orig['Y_O4'])):.0f} N"
    )


def roomy(mech):
    print(f"\nroomier counterweights: radius {ROOMY_RADIUS} m, M_p = k x m_p, 10 mm steel, arms of the bar section\n")
    print(
        "| k | J_max [kg m^2] | Case 3 (discs on arms) % | gap | ideal limit % | F_shx / F_shy / M_sh % | J_r [kg m^2] |"
    )
    print("|---|---|---|---|---|---|---|")
    for k in (6.0, 12.0):
        table = {"radius": list(ROOMY_RADIUS), "max_mass": [k * float(m) for m in mech.original[7:10]]}
        spec = counterweight_spec(mech, table)
        for J in (0.1, 1.0):
            r = run_counterweights(mech, 3, spec=spec, rotor=CounterRotor(max_inertia=J))
            c = r["certificate"]
            each = " / ".join(f"{r['reduction_percent'][n]:.4f}" for n in ("F_shx", "F_shy", "M_sh"))
            print(
                f"| {k:g} | {J:g} | {c['design_percent']:.4f} | {c['gap_points']:.4f} | {c['ideal_limit_percent']:.4f} "
                f"| {each} | {r['counter_rotor']['parts']['inertia']:.4f} |"
            )


def timings(mech, reps):
    rotor = CounterRotor()
    run_counterweights(mech, 3, rotor=rotor)  # compiles, loads the solver
    warm = []
    for _ in range(reps):
        t0 = time.perf_counter()
        r = run_counterweights(mech, 3, rotor=rotor)
        warm.append(time.perf_counter() - t0)
    print(
        f"\nwarm run_counterweights, B1 Case 3 balanced, default counterweights + rotor (J_r <= 0.1): "
        f"median {statistics.median(warm):.2f} s of {reps} (the solves: wall_time_s {r['wall_time_s']:.2f} s; "
        f"{r['certificate']['boxes']} boxes)"
    )


def figure(mech, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cw = run_counterweights(mech, 3)
    both = run_counterweights(mech, 3, rotor=CounterRotor())
    x_cw = np.array([cw["design"][n] for n in mech.model.design_variables])
    x_both = np.array([both["design"][n] for n in mech.model.design_variables])
    rotor, J = CounterRotor(), both["counter_rotor"]["parts"]["inertia"]
    hardware = mech.replace(parts=(rotor.rocker_gear(),)).model
    table = {"radius": list(ROOMY_RADIUS), "max_mass": [6.0 * float(m) for m in mech.original[7:10]]}
    roomy = run_counterweights(mech, 3, spec=counterweight_spec(mech, table), rotor=rotor)
    x_roomy = np.array([roomy["design"][n] for n in mech.model.design_variables])
    J_roomy = roomy["counter_rotor"]["parts"]["inertia"]
    runs = [
        ("original", mech.model.response_series(mech.original, **mech.grid)),
        (
            f"counterweights ({cw['certificate']['design_percent']:.1f} %)",
            mech.model.response_series(x_cw, **mech.grid),
        ),
        (
            f"counterweights + rotor J_r = {J:.4f} kg m^2 ({both['certificate']['design_percent']:.1f} %)",
            WithCounterRotor(hardware, rotor, J).response_series(x_both, **mech.grid),
        ),
        (
            f"6 x the links' mass in counterweights + rotor J_r = {J_roomy:.4f} ({roomy['certificate']['design_percent']:.2f} %)",
            WithCounterRotor(hardware, rotor, J_roomy).response_series(x_roomy, **mech.grid),
        ),
    ]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for label, s in runs:
        deg = np.degrees(s["theta1"])
        axes[0].plot(deg, np.hypot(s["F_shx"], s["F_shy"]), label=label)
        axes[1].plot(deg, s["M_sh"], label=label)
    axes[0].set_ylabel("|F_sh| [N]")
    axes[1].set_ylabel("M_sh [N m]")
    for ax in axes:
        ax.set_xlabel("theta1 [deg]")
        ax.grid(alpha=0.3)
    fig.legend(*axes[1].get_legend_handles_labels(), loc="lower center", ncol=2, fontsize=8)
    fig.suptitle("B1, balanced Case 3: the shaking force and moment over a revolution")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.savefig(path, dpi=90)
    print(f"\nwrote {path}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    ap.add_argument("--figure", type=Path, default=Path("docs/figures/b1_counter_rotor.png"))
    args = ap.parse_args()
    print(f"machine: {cpu_model()}\n")
    mech = mechanism.builtin("b1")
    tradeoff(mech)
    roomy(mech)
    timings(mech, args.reps)
    figure(mech, args.figure)


if __name__ == "__main__":
    main()
