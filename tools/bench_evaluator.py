"""Benchmark of the evaluator: µs per design for a population of random B1 designs.

    .venv/bin/python tools/bench_evaluator.py [--n 20000] [--reps 7] [--lambdify-n 200]

Rows, all in one run (medians of ``--reps`` repetitions, interleaved so that the
noise of a shared machine hits every row alike; ratios are times against row 1):

(a) ``fourbar.objectives``, the generated Numba kernels, all threads;
(b) the same with ``numba.set_num_threads(1)``;
(c) ``tools/c/fourbar_ref.c``, the same formulas by hand (closed-form Newton-Euler),
    compiled now with ``gcc -O3 -march=native`` into a shared library and called
    through ctypes over the whole population in one call, one thread; its objectives
    must agree with ``fourbar.objectives`` to 1e-9 relative before it is timed;
(c2) the same C on all threads (one ctypes call per Python thread on its share of
    the rows; ctypes releases the GIL): what the cores deliver in parallel at the
    moment of the run, the reference for the threads' speed-up of row (a);
(e) the closed-form whole-revolution check alone (``fourbar.assembly.full_rotation``
    on the (n, 16) array), which row (a) includes: the cost of exact feasibility;
(f) ``fourbar.assembly.worst_transmission_angle`` alone, what
    ``min_transmission_angle=`` adds to row (a);
(d) what a user would write without this tool: SymPy ``lambdify`` (NumPy backend)
    of the derived expressions (``derive.kane.derive()`` responses and
    ``derive.kinematics``), vectorised over the time grid, a Python loop over the
    designs; timed on a subsample of ``--lambdify-n`` designs.
"""
import argparse
import ctypes
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

import numpy as np

from _machine import cpu_model  # tools/ is on sys.path when a tool runs

import fourbar
from fourbar.assembly import full_rotation, worst_transmission_angle
from fourbar.benchmark import BOUNDS
from fourbar.evaluate import G, time_grid

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))  # derive/ lives at the repository root
C_SOURCE = HERE / "c" / "fourbar_ref.c"


def population(n, seed):
    b = BOUNDS["b1"]
    rng = np.random.default_rng(seed)
    return b[:, 0] + rng.random((n, 16)) * (b[:, 1] - b[:, 0])


def build_c(tmp):
    lib = Path(tmp) / "libfourbar_ref.so"
    cmd = ["gcc", "-O3", "-march=native", "-shared", "-fPIC", "-o", str(lib), str(C_SOURCE), "-lm"]
    subprocess.run(cmd, check=True)
    so = ctypes.CDLL(str(lib))
    f = so.fourbar_objectives
    dp = ctypes.POINTER(ctypes.c_double)
    f.argtypes = [dp, ctypes.c_long, dp, dp, ctypes.c_long, ctypes.c_double, ctypes.c_double, dp]
    f.restype = None

    def objectives(X, c1, s1, omega, g=G):
        X = np.ascontiguousarray(X, dtype=np.float64)
        out = np.empty((X.shape[0], 12))
        p = lambda a: a.ctypes.data_as(dp)  # noqa: E731
        f(p(X), X.shape[0], p(c1), p(s1), c1.shape[0], omega, g, p(out))
        return out
    return objectives, " ".join(cmd[:3])


def lambdify_evaluator():
    """SymPy lambdify of the derivation, NumPy backend, vectorised over the time grid."""
    import sympy as sp
    from derive import kinematics as kin
    from derive.kane import derive
    from derive.symbols import DESIGN, RESPONSES, STATE, ddth1, dth1, g

    t0 = time.perf_counter()
    d = derive()
    pos = kin.positions()
    rates = kin.rates()
    syms = [kin.c1, kin.s1, kin.c2, kin.s2, kin.c3, kin.s3]
    f_pos = sp.lambdify([DESIGN, kin.c1, kin.s1],
                        [pos[k] for k in ("disc", "c2", "s2", "c3", "s3")], "numpy")
    f_vel = sp.lambdify([DESIGN, syms, dth1], [rates[s] for s in STATE[4:6]], "numpy")
    f_acc = sp.lambdify([DESIGN, syms, dth1, ddth1, STATE[4], STATE[5]],
                        [rates[s] for s in STATE[7:9]], "numpy")
    f_dyn = sp.lambdify([DESIGN, STATE, g], [d.responses[r] for r in RESPONSES], "numpy")
    setup = time.perf_counter() - t0

    def objectives(X, t, th1, c1, s1, omega, gg=G):
        out = np.empty((len(X), 12))
        z = np.zeros_like(th1)
        w1 = omega + z
        for k, x in enumerate(X):
            disc, c2, s2, c3, s3 = f_pos(x, c1, s1)
            if not np.all(disc > 0):
                out[k] = np.inf
                continue
            cs = [c1, s1, c2, s2, c3, s3]
            w2, w3 = f_vel(x, cs, omega)
            e2, e3 = f_acc(x, cs, omega, 0.0, w2, w3)
            th2, th3 = np.arctan2(s2, c2), np.arctan2(s3, c3)
            f = f_dyn(x, [th1, th2, th3, w1, w2, w3, z, e2, e3], gg)
            f = np.array([np.broadcast_to(v, th1.shape) for v in f])
            out[k] = np.sqrt(np.sum(f * f, axis=1)) / (len(t) - 1)
        return out
    return objectives, setup


def rel_err(a, b):
    fin = np.isfinite(b)
    assert np.array_equal(fin, np.isfinite(a)), "infeasible rows differ"
    return float(np.max(np.abs(a[fin] - b[fin]) / np.abs(b[fin]))) if fin.any() else 0.0


def median_time(fn, reps):
    return statistics.median(fn() for _ in range(reps))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=20000, help="population size (default 20000)")
    ap.add_argument("--samples", type=int, default=201)
    ap.add_argument("--reps", type=int, default=7, help="repetitions per row (median)")
    ap.add_argument("--lambdify-n", type=int, default=200, help="designs for the lambdify row")
    ap.add_argument("--lambdify-reps", type=int, default=3)
    ap.add_argument("--seed", type=int, default=20240)
    args = ap.parse_args(argv)

    import numba
    X = population(args.n, args.seed)
    t, th1, c1, s1, omega = time_grid(300.0, args.samples, 0.2)
    kw = {"samples": args.samples}
    threads = numba.config.NUMBA_NUM_THREADS

    t0 = time.perf_counter()
    F = fourbar.objectives(X, **kw)                      # compile / load the cache
    first = time.perf_counter() - t0
    feasible = int(np.isfinite(F[:, 0]).sum())

    with tempfile.TemporaryDirectory() as tmp:
        c_obj, c_cmd = build_c(tmp)
        Fc = c_obj(X, c1, s1, omega)
        err_c = rel_err(Fc, F)
        print(f"C reference vs fourbar.objectives: max relative difference {err_c:.2e} "
              f"over {feasible} feasible of {args.n} designs (infeasible rows identical)", flush=True)
        if not err_c <= 1e-9:
            sys.exit("C reference disagrees with fourbar.objectives beyond 1e-9")

        def run_numba(nt):
            def f():
                numba.set_num_threads(nt)
                t0 = time.perf_counter()
                fourbar.objectives(X, **kw)
                return time.perf_counter() - t0
            return f

        def run_c():
            t0 = time.perf_counter()
            c_obj(X, c1, s1, omega)
            return time.perf_counter() - t0

        halves = np.array_split(X, threads)

        def run_c_threads():
            # ctypes releases the GIL: one C call per thread on its share of the rows,
            # which tells what this machine's cores deliver at this moment
            ts = [threading.Thread(target=c_obj, args=(h, c1, s1, omega)) for h in halves]
            t0 = time.perf_counter()
            for t_ in ts:
                t_.start()
            for t_ in ts:
                t_.join()
            return time.perf_counter() - t0

        def run_numpy(f):
            def g():
                t0 = time.perf_counter()
                f(X)
                return time.perf_counter() - t0
            return g

        runs = {"a": run_numba(threads), "b": run_numba(1), "c": run_c, "c2": run_c_threads,
                "e": run_numpy(full_rotation), "f": run_numpy(worst_transmission_angle)}
        rows = {k: [] for k in runs}
        for f in runs.values():  # warm-up
            f()
        for _ in range(args.reps):
            for k, f in runs.items():
                rows[k].append(f())
        numba.set_num_threads(threads)
        layer = numba.threading_layer()

    lam, setup = lambdify_evaluator()
    Xs = X[: args.lambdify_n]
    Fl = lam(Xs, t, th1, c1, s1, omega)
    err_l = rel_err(Fl, F[: args.lambdify_n])
    print(f"lambdify vs fourbar.objectives: max relative difference {err_l:.2e} "
          f"(derive + lambdify setup {setup:.1f} s, not timed below)")

    def run_l():
        t0 = time.perf_counter()
        lam(Xs, t, th1, c1, s1, omega)
        return time.perf_counter() - t0
    tl = median_time(run_l, args.lambdify_reps)

    per = {k: statistics.median(v) / args.n * 1e6 for k, v in rows.items()}
    per["d"] = tl / len(Xs) * 1e6
    labels = {
        "a": f"`fourbar.objectives`, {threads} threads",
        "b": "`fourbar.objectives`, 1 thread",
        "c": f"hand-written C (`{c_cmd}`), 1 thread",
        "c2": f"the same C, {threads} threads (one call per thread on 1/{threads} of the rows)",
        "d": f"SymPy `lambdify` + NumPy, Python loop ({len(Xs)} designs)",
        "e": "closed-form whole-revolution check alone (`assembly.full_rotation`, NumPy)",
        "f": "worst transmission angle alone (`assembly.worst_transmission_angle`, NumPy)",
    }
    print()
    print("Machine:", cpu_model(), f"| {os.cpu_count()} cores |",
          f"Python {platform.python_version()}, numba {numba.__version__}, "
          f"NumPy {np.__version__} | numba threading layer: {layer}, "
          f"NUMBA_NUM_THREADS={threads}, OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY')}")
    print(f"Population: {args.n} random B1 designs (seed {args.seed}, {feasible} feasible), "
          f"{args.samples} samples; medians of {args.reps} repetitions "
          f"({args.lambdify_reps} for lambdify); first call (cache load) {first:.2f} s")
    print()
    print("| evaluator | µs per design | time / row 1 |")
    print("|---|---:|---:|")
    for k in ("a", "b", "c", "c2", "d", "e", "f"):
        print(f"| ({k}) {labels[k]} | {per[k]:.3g} | {per[k] / per['a']:.3g} |")
    print()
    print(f"1 thread / C: {per['b'] / per['c']:.2f}x;  1 thread / {threads} threads: "
          f"{per['b'] / per['a']:.2f}x (C: {per['c'] / per['c2']:.2f}x);  lambdify / 1 thread: "
          f"{per['d'] / per['b']:.0f}x;  lambdify / {threads} threads: {per['d'] / per['a']:.0f}x")


if __name__ == "__main__":
    main()
