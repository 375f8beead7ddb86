"""Benchmark of the non-dominated archive: µs per offered row against one evaluation.

    .venv/bin/python tools/bench_archive.py [--sizes 100 250 500 1000 2000] [--gens 40]

For 8 objectives (Case 1) and 3 objectives (Case 3), an archive with ``cap = S`` is
filled to S by a stream of near-spherical fronts (generations of 50 rows, improving
as an optimiser's do), then ``--gens`` more generations are timed: the steady state at the
cap, where every generation adds members and prunes. Printed: µs per offered row
(median over generations) and its ratio to one evaluation of ``fourbar.objectives``
(µs per design on a 50-design B1 population, one thread), measured in the same run.
With ``--baseline REV`` the archive.py of git revision REV (e.g. ``06c865e``, before
this rewrite) is timed on the same streams in the same run, one more column.
"""

import argparse
import importlib.util
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np
from _machine import cpu_model

import fourbar
from fourbar.experiments.archive import ParetoArchive
from fourbar.linkages.fourbar.benchmark import BOUNDS


def stream(rng, m, g):
    """50 rows near the positive orthant of the unit sphere (mostly mutually
    non-dominated, in 3 objectives as in 8), the noise shrinking as a run improves."""
    v = np.abs(rng.standard_normal((50, m)))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return v * (1 + 0.1 * rng.random((50, 1)) / (1 + g / 20))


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


def baseline_class(rev):
    """ParetoArchive of ``src/fourbar/experiments/archive.py`` at git revision ``rev``."""
    root = Path(__file__).resolve().parent.parent
    text = subprocess.run(
        ["git", "show", f"{rev}:src/fourbar/experiments/archive.py"],
        cwd=root,
        check=True,
        capture_output=True,
        text=True,
    ).stdout
    path = Path(tempfile.mkdtemp()) / "archive_baseline.py"
    path.write_text(text)
    # loaded as a module of the package, so that its relative imports (archive_rules) resolve
    spec = importlib.util.spec_from_file_location("fourbar.archive_baseline", path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules["fourbar.archive_baseline"] = mod
    spec.loader.exec_module(mod)
    return mod.ParetoArchive


def archive_us(m, size, gens, seed=0, cls=ParetoArchive):
    rng = np.random.default_rng(seed)
    arch = cls(m, 16, cap=size)
    g = 0
    while len(arch) < size and g < 400:  # a 3-objective stream settles below large caps
        arch.add(rng.random((50, 16)), stream(rng, m, g % 200))
        g += 1
    t = []
    for _ in range(gens):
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
    ap.add_argument("--baseline", metavar="REV", help="also time archive.py of this git revision")
    a = ap.parse_args(argv)
    numba.set_num_threads(1)
    base = baseline_class(a.baseline) if a.baseline else None
    archive_us(3, 10, 2)  # compile
    if base is not None:
        archive_us(3, 10, 2, cls=base)
    ev = evaluation_us()
    print(f"machine: {cpu_model()}; one evaluation (50-design population, 1 thread): {ev:.2f} us/design")
    extra = f" {a.baseline} us/row | {a.baseline} ratio |" if base is not None else ""
    print("| objectives | cap (size) | archive us/row | ratio to one evaluation |" + extra)
    print("|---|---|---|---|" + ("---|---|" if base is not None else ""))
    for m in (8, 3):
        for s in a.sizes:
            us, n = archive_us(m, s, a.gens)
            row = f"| {m} | {s} ({n}) | {us:.2f} | {us / ev:.2f} |"
            if base is not None:
                ub, _ = archive_us(m, s, a.gens, cls=base)
                row += f" {ub:.2f} | {ub / ev:.2f} |"
            print(row, flush=True)


if __name__ == "__main__":
    main()
