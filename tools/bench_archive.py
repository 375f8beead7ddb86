"""Benchmark of the non-dominated archive: µs per offered row against one evaluation.

    .venv/bin/python tools/bench_archive.py [--sizes 100 250 500 1000 2000] [--gens 40]

For 8 objectives (Case 1) and 3 objectives (Case 3), an archive with ``cap = S`` is
filled to S by a stream of random fronts (generations of 50 rows, improving as an
optimiser's do), then ``--gens`` more generations are timed: the steady state at the
cap, where every generation adds members and prunes. Printed: µs per offered row
(median over generations) and its ratio to one evaluation of ``fourbar.objectives``
(µs per design on a 50-design B1 population, one thread), measured in the same run.
"""
import argparse
import statistics
import time

import numba
import numpy as np

from _machine import cpu_model

import fourbar
from fourbar.archive import ParetoArchive
from fourbar.benchmark import BOUNDS


def stream(rng, m, g):
    F = rng.random((50, m)) ** (1 + g / 20)
    return F


def evaluation_us(reps=50):
    b = BOUNDS["b1"]
    X = b[:, 0] + np.random.default_rng(1).random((50, 16)) * (b[:, 1] - b[:, 0])
    fourbar.objectives(X)
    t = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fourbar.objectives(X)
        t.append((time.perf_counter() - t0) / 50 * 1e6)
    return statistics.median(t)


def archive_us(m, size, gens, seed=0):
    rng = np.random.default_rng(seed)
    arch = ParetoArchive(m, 16, cap=size)
    g = 0
    while len(arch) < size and g < 100000:
        arch.add(rng.random((50, 16)), stream(rng, m, g % 200))
        g += 1
    t = []
    for k in range(gens):
        F = stream(rng, m, g % 200)
        X = rng.random((50, 16))
        t0 = time.perf_counter()
        arch.add(X, F)
        t.append((time.perf_counter() - t0) / 50 * 1e6)
        g += 1
    return statistics.median(t), len(arch)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[100, 250, 500, 1000, 2000])
    ap.add_argument("--gens", type=int, default=40)
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    archive_us(3, 10, 2)  # compile
    ev = evaluation_us()
    print(f"machine: {cpu_model()}; one evaluation (50-design population, 1 thread): {ev:.2f} us/design")
    print("| objectives | cap (size) | archive us/row | ratio to one evaluation |")
    print("|---|---|---|---|")
    for m in (8, 3):
        for s in a.sizes:
            us, n = archive_us(m, s, a.gens)
            print(f"| {m} | {s} ({n}) | {us:.2f} | {us / ev:.2f} |", flush=True)


if __name__ == "__main__":
    main()
