"""An independent check of the counter-rotor mode on a designer's machine (not B1).

    PYTHONPATH=src:. .venv/bin/python tools/counter_rotor_check.py [--reps 5]

examples/crank_rocker_tool.toml (steel bars, a 0.4 kg tool on the rocker, 450 rpm, its
[counterweights] and [clearance]) with a rotor unlike the docs' (k = -1.5, a 40 mm rocker
gear meshing at 30 deg, 25 deg teeth, a 150 mm disc, J_r <= 0.05 kg m^2): the balanced
Case 3 by ``run_counterweights`` (its warm wall time, median of ``--reps``), then its
design re-evaluated by the independent Newton-Euler oracle of tests/reference (the tool
and the gear composed into the rocker by hand).
"""

import argparse
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "src")]

import numpy as np  # noqa: E402

from fourbar.balancing.counterweights import load_counterweights, run_counterweights  # noqa: E402
from fourbar.balancing.counterweights.clearance import load_clearance  # noqa: E402
from fourbar.counter_rotor import load_counter_rotor  # noqa: E402
from fourbar.mechanism import load_mechanism  # noqa: E402
from tests.reference import counter_rotor_newton_euler as oracle  # noqa: E402
from tests.reference import newton_euler as ne  # noqa: E402

ROTOR = """
[counter_rotor]
ratio = -1.5
pitch_radius = 0.04
direction = 30.0
pressure_angle = 25.0
diameter = 0.15
max_inertia = 0.05
"""


def composed(x, parts):
    """Design ``x`` (16,) with point-and-inertia ``parts`` (link, mass, (ax, ay), J) merged into their links."""
    y = np.array(x, dtype=np.float64)
    for link, m, (ax, ay), J in parts:
        i = link - 1
        mp, d, a, Jp = y[7 + i], y[13 + i], y[4 + i], y[10 + i]
        cx, cy = mp * d * math.cos(a) + m * ax, mp * d * math.sin(a) + m * ay
        about_base = Jp + mp * d * d + J + m * (ax * ax + ay * ay)
        M = mp + m
        y[7 + i], y[13 + i], y[4 + i] = M, math.hypot(cx, cy) / M, math.atan2(cy, cx)
        y[10 + i] = about_base - (cx * cx + cy * cy) / M
    return y


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "designer_rotor.toml"
        path.write_text((ROOT / "examples" / "crank_rocker_tool.toml").read_text() + ROTOR)
        mech = load_mechanism(path)
        spec, clearance, rotor = load_counterweights(path, mech), load_clearance(path), load_counter_rotor(path)
    run_counterweights(mech, 3, spec=spec, clearance=clearance, rotor=rotor)  # compiles, loads the solver
    times = []
    for _ in range(args.reps):
        t0 = time.perf_counter()
        r = run_counterweights(mech, 3, spec=spec, clearance=clearance, rotor=rotor)
        times.append(time.perf_counter() - t0)
    c, p = r["certificate"], r["counter_rotor"]["parts"]
    print(
        f"designer's crank-rocker + rotor: Case 3 balanced {c['design_percent']:.3f} % (bound {c['bound_percent']:.3f} %, "
        f"{c['boxes']} boxes), J_r {p['inertia']:.5f} kg m^2, fitted {r['counter_rotor']['fitted']}; warm median "
        f"{statistics.median(times):.2f} s of {args.reps}"
    )
    own = [(q.link, q.mass, q.at, q.inertia) for q in mech.parts]
    gear = [(3, p["rocker_gear_mass"], (0.0, 0.0), p["rocker_gear_inertia"])] if r["counter_rotor"]["fitted"] else []
    x = composed(np.array(list(r["design"].values())), own + gear)
    omega = mech.rpm * 2 * math.pi / 60
    t = (60 / mech.rpm) * np.arange(201) / 200
    k = ne.kinematics(x, omega * t, omega)
    states = [[k[f"{d}theta{i}"] for i in (1, 2, 3)] for d in ("", "d", "dd")]
    spec_r = {
        "Jr": p["inertia"],
        "mr": p["mass"],
        "k": p["ratio"],
        "r3": p["rocker_pitch_radius"],
        "beta": math.radians(p["direction_deg"]),
        "alpha": math.radians(p["pressure_angle_deg"]),
    }
    f = oracle.solve_with_rotor(x, *states, spec_r)
    F = dict(zip(oracle.RESPONSES, np.sqrt((f * f).sum(axis=1)) / 200))
    F0 = dict(zip(ne.RESPONSES, ne.objectives(composed(mech.original, own), rpm=mech.rpm, duration=60 / mech.rpm)))
    worst = max(abs(r["reduction_percent"][n] - 100 * (1 - F[n] / F0[n])) for n in ("F_shx", "F_shy", "M_sh", "M1"))
    print(f"the oracle's reductions differ from the reported ones by at most {worst:.2e} points")


if __name__ == "__main__":
    main()
