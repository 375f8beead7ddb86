"""Figures of the convex balancing on B1 (docs/balancing.md): inner solves, length search, front.

    .venv/bin/python tools/bench_convex.py [--reps 7] [--front-points 21] [--seed 1]

(a) the inner problem at B1's original lengths, balanced Cases 1, 2, 3: the certified
    optimum (bound and the design's value, in percent), the gap in percentage points and
    the warm wall time per solve (median of ``--reps``; the first, cold solve builds the
    cvxpy problem and is reported apart);
(b) the length search (fourbar.balancing.length_search, default settings), balanced Cases 1, 2, 3:
    reduction, lengths, certificate, inner solves and wall time, in a warm process;
(c) the exact Case-3 front at B1's lengths: hypervolume bounds and wall time.

The regressor is ``fourbar.regressor`` when it exists, else the numerical one of
tests/reference (named in the output). Timings are of this machine at this moment.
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
from fourbar.balancing.certificate import mechanism_certificate  # noqa: E402
from fourbar.balancing.exact_front import exact_front  # noqa: E402
from fourbar.balancing.length_search import SearchOptions, search_lengths  # noqa: E402
from fourbar.balancing.mass_distribution import solve_mass_distribution  # noqa: E402

CASES = {1: fourbar.RESPONSES[:8], 2: fourbar.RESPONSES[:9], 3: ("F_shx", "F_shy", "M_sh")}


def regressor():
    """The four-bar's inertial layout, with the generated regressor (or the numerical one)."""
    layout = fourbar.registry.get("four-bar").inertial_layout()
    if getattr(fourbar, "regressor", None) is not None:
        return layout, "fourbar.regressor"
    import dataclasses

    from tests.reference.numeric_regressor import regressor as numeric

    return dataclasses.replace(layout, regressor=numeric), "tests/reference/numeric_regressor.py"


def inner_rows(mech, F0, reg, reps):
    print("| case | bound % | design % | gap (points) | cold s | warm s (median) |")
    print("|---|---:|---:|---:|---:|---:|")
    for case, names in CASES.items():
        idx = [fourbar.RESPONSES.index(n) for n in names]
        times = []
        for _ in range(reps + 1):
            t = time.perf_counter()
            r = solve_mass_distribution(reg, mech.original[:4], idx, F0[idx], mech.bounds, grid=mech.grid)
            times.append(time.perf_counter() - t)
        print(
            f"| {case} | {100 * (1 - r.bound):.4f} | {100 * (1 - r.value):.4f} | "
            f"{100 * r.gap:.2e} | {times[0]:.3f} | {statistics.median(times[1:]):.3f} |"
        )


def search_rows(mech, F0, reg, seed):
    print("| case | reduction % | L1 L2 L3 L4 (m) | bound % | gap (points) | inner solves | wall s |")
    print("|---|---:|---|---:|---:|---:|---:|")
    for case, names in CASES.items():
        idx = [fourbar.RESPONSES.index(n) for n in names]
        t = time.perf_counter()
        r = search_lengths(
            reg,
            idx,
            F0[idx],
            mech.bounds,
            grid=mech.grid,
            options=SearchOptions(seed=seed),
            original_lengths=mech.original[:4],
        )
        wall = time.perf_counter() - t
        c = mechanism_certificate(r.design, names, mech, layout=reg)
        L = " ".join(f"{v:.5g}" for v in r.design[:4])
        print(
            f"| {case} | {100 * (1 - r.value):.4f} | {L} | {c['bound_percent']:.4f} | "
            f"{c['gap_points']:.1e} | {r.evaluations} | {wall:.1f} |"
        )


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--front-points", type=int, default=21)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--bounds", default="b1")
    a = ap.parse_args()
    mech = mechanism.builtin(a.bounds)
    F0 = fourbar.objectives(mech.original, **mech.grid)
    reg, name = regressor()
    print(f"machine: {cpu_model()}; regressor: {name}; bounds {a.bounds}\n")
    inner_rows(mech, F0, reg, a.reps)
    print()
    search_rows(mech, F0, reg, a.seed)
    print()
    t = time.perf_counter()
    fr = exact_front(
        reg, mech.original[:4], [9, 10, 11], F0[[9, 10, 11]], mech.bounds, grid=mech.grid, points=a.front_points
    )
    print(
        f"exact Case-3 front at the original lengths, {a.front_points}^2 grid: {len(fr.points)} "
        f"points, hypervolume in [{fr.hypervolume:.5f}, {fr.hypervolume_upper:.5f}] "
        f"(reference 1.1), {time.perf_counter() - t:.1f} s"
    )


if __name__ == "__main__":
    main()
