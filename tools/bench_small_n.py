"""Benchmark of the objective kernel on one design and small populations.

    .venv/bin/python tools/bench_small_n.py [--sizes 1 2 3 4 5 8 9 16] [--reps 9]

For each population size n (random feasible B1 designs: the one-design kernel stops
at a design's first unassembled sample, the blocks do not; the paper's grid of 201 samples, one
thread; n x 201 is below the kernel's parallel threshold for every default size),
µs per call of:

(a) ``generated/batch.py``'s ``objectives``: full blocks of 8 designs, then the rest
    in the narrowest block of ``batch.WIDTHS`` that holds it (1, 2, 4 or 8 lanes);
(p) the same kernel with every block 8 lanes wide, as before the narrow blocks
    (``batch.objective_block`` over the blocks, the rest in a padded 8-lane block);
(b2) ``generated/kernels.py``'s ``objectives``, one design at a time (the older
    kernel, no vectorisation across designs): the baseline of the ratios;
(L) ``fourbar.objectives`` for n = 1 alone: the library call (input checks, the
    closed-form whole-revolution check in NumPy) around row (a).

Rows are interleaved within each repetition (the machine is shared and noisy: every
row sees the same noise); printed are medians and ratios against (b2) in the same run.
Before timing, (a) and (p) must agree bit for bit on every size.
"""

import argparse
import platform
import statistics
import time

import numba
import numpy as np
from _machine import cpu_model  # tools/ is on sys.path when a tool runs

import fourbar
from fourbar.generated import batch, kernels
from fourbar.grid import time_grid
from fourbar.linkages.fourbar.assembly import full_rotation
from fourbar.linkages.fourbar.benchmark import BOUNDS


def padded_blocks(X, c1, s1, omega, g, out):
    for k0 in range(0, X.shape[0], batch.BLOCK):
        batch.objective_block(X, k0, c1, s1, omega, g, out)


def per_call(f, calls):
    t0 = time.perf_counter()
    for _ in range(calls):
        f()
    return (time.perf_counter() - t0) / calls * 1e6


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[1, 2, 3, 4, 5, 8, 9, 16])
    ap.add_argument("--reps", type=int, default=9, help="repetitions (medians)")
    ap.add_argument("--calls", type=int, default=400, help="calls per timing")
    ap.add_argument("--seed", type=int, default=11)
    args = ap.parse_args(argv)

    numba.set_num_threads(1)
    rng = np.random.default_rng(args.seed)
    lo, hi = BOUNDS["b1"].T
    _, _, c1, s1, omega = time_grid(300.0, 201, 0.2)
    rows = {}
    for n in args.sizes:
        X = lo + (hi - lo) * rng.random((20 * n, 16))
        X = np.ascontiguousarray(X[full_rotation(X)][:n])  # feasible: the scalar kernel stops early on others
        a, p, b = (np.empty((n, 12)) for _ in range(3))
        batch.objectives(X, c1, s1, omega, 9.81, a)
        padded_blocks(X, c1, s1, omega, 9.81, p)
        kernels.objectives(X, c1, s1, omega, 9.81, b)
        if not np.array_equal(a, p):
            raise SystemExit(f"n = {n}: the narrow blocks differ from the 8-lane blocks")
        rows[n, "a"] = lambda X=X, a=a: batch.objectives(X, c1, s1, omega, 9.81, a)
        rows[n, "p"] = lambda X=X, p=p: padded_blocks(X, c1, s1, omega, 9.81, p)
        rows[n, "b2"] = lambda X=X, b=b: kernels.objectives(X, c1, s1, omega, 9.81, b)
        if n == 1:
            rows[n, "L"] = lambda x=X[0]: fourbar.objectives(x)
    times = {k: [] for k in rows}
    for _ in range(args.reps):
        for k, f in rows.items():
            times[k].append(per_call(f, args.calls))
    med = {k: statistics.median(v) for k, v in times.items()}
    print(
        f"# {cpu_model()}, {platform.python_version()}, numba {numba.__version__}, 1 thread, "
        f"201 samples, medians of {args.reps} x {args.calls} calls; ratio = time / (b2)"
    )
    print(f"{'n':>4s} {'(a) narrow rest':>18s} {'(p) 8-lane only':>18s} {'(b2) one at a time':>20s} {'(a)/(p)':>8s}")
    for n in args.sizes:
        base = med[n, "b2"]
        cells = [f"{med[n, r]:9.2f} us x{med[n, r] / base:4.2f}" for r in ("a", "p")]
        print(f"{n:4d} {cells[0]:>18s} {cells[1]:>18s} {base:11.2f} us x1.00 {med[n, 'a'] / med[n, 'p']:8.2f}")
    if (1, "L") in med:
        print(f"(L) fourbar.objectives(x), one design: {med[1, 'L']:.2f} us x{med[1, 'L'] / med[1, 'b2']:.2f}")


if __name__ == "__main__":
    main()
