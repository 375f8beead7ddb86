"""Benchmark of the evaluator: µs per design for a population of random B1 designs.

    .venv/bin/python tools/bench_evaluator.py [--n 20000] [--reps 7] [--lambdify-n 200] [--no-avx512]

``--no-avx512`` compiles the Numba kernels for this CPU with its AVX-512 features
switched off (``NUMBA_CPU_FEATURES``, in a separate Numba cache), as for a CPU with
AVX2 only: 4 doubles per vector instead of 8.

Rows, all in one run (medians of ``--reps`` repetitions, interleaved so that the
noise of a shared machine hits every row alike; ratios are times against row 1):

(a) ``fourbar.objectives``, the generated Numba kernel vectorised across designs
    (``generated/batch.py``), all threads;
(b) the same with ``numba.set_num_threads(1)``;
(b2) the generated kernel that computes one design at a time
    (``generated/kernels.py``'s ``objectives``, what ``fourbar.objectives`` ran
    before the batch kernel), one thread;
(c) ``tools/c/fourbar_ref.c``, the same formulas by hand (closed-form Newton-Euler),
    compiled now with ``gcc -O3 -march=native`` into a shared library and called
    through ctypes over the whole population in one call, one thread; its objectives
    must agree with ``fourbar.objectives`` to 1e-9 relative before it is timed;
(c3) ``tools/c/fourbar_ref_soa.c``, the same C written structure-of-arrays (a block of 8
    designs per sample loop, the loop over designs branch-free), ``gcc -O3
    -march=native -fno-math-errno`` (without it gcc keeps sqrt scalar for errno), one
    thread: the fair C counterpart of a kernel vectorised across designs;
(c2) the same C on all threads (one ctypes call per Python thread on its share of
    the rows; ctypes releases the GIL): what the cores deliver in parallel at the
    moment of the run, the reference for the threads' speed-up of row (a);
(e) the closed-form whole-revolution check alone (``fourbar.linkages.fourbar.assembly.full_rotation``
    on the (n, 16) array), which row (a) includes: the cost of exact feasibility;
(f) ``fourbar.linkages.fourbar.assembly.worst_transmission_angle`` alone, what
    ``min_transmission_angle=`` adds to row (a);
(d) what a user would write without this tool: SymPy ``lambdify`` (NumPy backend)
    of the derived expressions (``derive.kane.derive`` responses, the closed-form
    positions of ``derive.linkages.fourbar``, the rates of ``derive.kinematics``),
    vectorised over the time grid, a Python loop over the designs; timed on a
    subsample of ``--lambdify-n`` designs.

Roofline: the floating-point operations per sample are counted in the per-sample
loop of ``objective_row`` in ``generated/kernels.py`` (its AST: every binary + - * /,
every += and every sqrt counts 1, so an FMA counts 2; negations, comparisons and
loads count 0). The peak of one core is clock x doubles per vector register
(8 with ``avx512f`` in /proc/cpuinfo, 4 with ``avx2``, else 2) x 2 (an FMA) x 2 FMA
units per core (Skylake-SP and later server cores; an assumption the tool states),
the clock from the "@ x GHz" of the model name (else "cpu MHz"). Each row's
fraction of peak is (flops per sample x samples x feasible designs) / its time.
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


def _without_avx512():
    """Set up Numba (before its import) to compile without AVX-512, in its own cache."""
    import llvmlite.binding as ll

    ll.initialize_native_target()
    feats = ll.get_host_cpu_features()
    os.environ["NUMBA_CPU_FEATURES"] = ",".join(
        ("-" if k.startswith("avx512") else "+" if v else "-") + k for k, v in feats.items()
    )
    os.environ["NUMBA_CACHE_DIR"] = str(Path(tempfile.gettempdir()) / "fourbar-numba-no-avx512")


if "--no-avx512" in sys.argv[1:]:
    _without_avx512()

import fourbar
from fourbar.generated import kernels
from fourbar.grid import G, time_grid
from fourbar.linkages.fourbar.assembly import full_rotation, worst_transmission_angle
from fourbar.linkages.fourbar.benchmark import BOUNDS

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent))  # derive/ lives at the repository root
C_SOURCE = HERE / "c" / "fourbar_ref.c"
C_SOA_SOURCE = HERE / "c" / "fourbar_ref_soa.c"
KERNELS = HERE.parent / "generated" / "kernels.py"


def kernel_flops_per_sample(path=KERNELS):
    """+ - * / and sqrt in the per-sample loop of ``objective_row`` (FMA = 2), or None."""
    import ast

    tree = ast.parse(Path(path).read_text())
    fn = next((n for n in ast.walk(tree) if isinstance(n, ast.FunctionDef) and n.name == "objective_row"), None)
    loops = [n for n in ast.walk(fn) if isinstance(n, ast.For)] if fn else []
    loop = next((n for n in loops if isinstance(n.iter, ast.Call) and ast.unparse(n.iter) == "range(m)"), None)
    if loop is None:
        return None
    count = 0
    for node in ast.walk(loop):
        if isinstance(node, (ast.BinOp, ast.AugAssign)) and isinstance(node.op, (ast.Add, ast.Sub, ast.Mult, ast.Div)):
            count += 1
        elif isinstance(node, ast.Call) and ast.unparse(node.func) == "sqrt":
            count += 1
    return count


def core_peak():
    """(GFLOP/s of one core, how it was obtained)."""
    import re

    text = Path("/proc/cpuinfo").read_text() if Path("/proc/cpuinfo").exists() else ""
    flags = set(next((l.split(":", 1)[1].split() for l in text.splitlines() if l.startswith("flags")), []))
    lanes = 8 if "avx512f" in flags else 4 if "avx2" in flags else 2
    ghz = re.search(r"@\s*([0-9.]+)\s*GHz", cpu_model())
    if ghz:
        clock, src = float(ghz.group(1)), "model name"
    else:
        mhz = re.search(r"cpu MHz\s*:\s*([0-9.]+)", text)
        clock, src = (float(mhz.group(1)) / 1000, "cpu MHz") if mhz else (float("nan"), "unknown")
    width = {8: "avx512f", 4: "avx2", 2: "sse2"}[lanes]
    return clock * lanes * 2 * 2, (
        f"{clock:.2f} GHz ({src}) x {lanes} doubles ({width}) x 2 (FMA) x 2 FMA units (assumed)"
    )


def population(n, seed):
    b = BOUNDS["b1"]
    rng = np.random.default_rng(seed)
    return b[:, 0] + rng.random((n, 16)) * (b[:, 1] - b[:, 0])


def build_c(tmp, source=C_SOURCE, flags=()):
    lib = Path(tmp) / f"lib{source.stem}.so"
    cmd = ["gcc", "-O3", "-march=native", *flags, "-shared", "-fPIC", "-o", str(lib), str(source), "-lm"]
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

    return objectives, " ".join(cmd[: 3 + len(flags)])


def lambdify_evaluator():
    """SymPy lambdify of the derivation, NumPy backend, vectorised over the time grid."""
    import sympy as sp

    from derive import kinematics
    from derive.kane import derive
    from derive.linkages import fourbar as linkage
    from derive.symbols import DESIGN, RESPONSES, STATE, ddth1, dth1, g

    t0 = time.perf_counter()
    d = derive(linkage)
    pos = linkage.positions()
    rates = kinematics.rates(linkage)
    syms = [linkage.c1, linkage.s1, linkage.c2, linkage.s2, linkage.c3, linkage.s3]
    f_pos = sp.lambdify([DESIGN, linkage.c1, linkage.s1], [pos[k] for k in ("disc", "c2", "s2", "c3", "s3")], "numpy")
    f_vel = sp.lambdify([DESIGN, syms, dth1], [rates[s] for s in STATE[4:6]], "numpy")
    f_acc = sp.lambdify([DESIGN, syms, dth1, ddth1, STATE[4], STATE[5]], [rates[s] for s in STATE[7:9]], "numpy")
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
    ap.add_argument("--no-avx512", action="store_true", help="compile as for a CPU with AVX2 only")
    args = ap.parse_args(argv)

    import numba

    X = population(args.n, args.seed)
    t, th1, c1, s1, omega = time_grid(300.0, args.samples, 0.2)
    kw = {"samples": args.samples}
    threads = numba.config.NUMBA_NUM_THREADS

    t0 = time.perf_counter()
    F = fourbar.objectives(X, **kw)  # compile / load the cache
    first = time.perf_counter() - t0
    feasible = int(np.isfinite(F[:, 0]).sum())

    with tempfile.TemporaryDirectory() as tmp:
        c_obj, c_cmd = build_c(tmp)
        Fc = c_obj(X, c1, s1, omega)
        err_c = rel_err(Fc, F)
        print(
            f"C reference vs fourbar.objectives: max relative difference {err_c:.2e} "
            f"over {feasible} feasible of {args.n} designs (infeasible rows identical)",
            flush=True,
        )
        if not err_c <= 1e-9:
            sys.exit("C reference disagrees with fourbar.objectives beyond 1e-9")
        soa_obj, soa_cmd = build_c(tmp, C_SOA_SOURCE, ["-fno-math-errno"])
        err_soa = rel_err(soa_obj(X, c1, s1, omega), F)
        print(f"C structure-of-arrays vs fourbar.objectives: max relative difference {err_soa:.2e}", flush=True)
        if not err_soa <= 1e-9:
            sys.exit("C structure-of-arrays disagrees with fourbar.objectives beyond 1e-9")

        def run_numba(nt):
            def f():
                numba.set_num_threads(nt)
                t0 = time.perf_counter()
                fourbar.objectives(X, **kw)
                return time.perf_counter() - t0

            return f

        out_scalar = np.empty((args.n, 12))
        kernels.objectives(X, c1, s1, omega, G, out_scalar)
        fin = np.isfinite(F)
        same = np.all((out_scalar == F) | (~fin & ~np.isfinite(out_scalar)), axis=1)
        err_s = rel_err(np.where(full_rotation(X)[:, None], out_scalar, np.inf), F)
        print(
            f"scalar kernel vs fourbar.objectives: {same.sum()} of {args.n} rows bit-identical, "
            f"max relative difference {err_s:.2e}",
            flush=True,
        )

        def run_scalar():
            numba.set_num_threads(1)
            t0 = time.perf_counter()
            kernels.objectives(X, c1, s1, omega, G, out_scalar)
            return time.perf_counter() - t0

        def run_c():
            t0 = time.perf_counter()
            c_obj(X, c1, s1, omega)
            return time.perf_counter() - t0

        def run_soa():
            t0 = time.perf_counter()
            soa_obj(X, c1, s1, omega)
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

        runs = {
            "a": run_numba(threads),
            "b": run_numba(1),
            "b2": run_scalar,
            "c": run_c,
            "c3": run_soa,
            "c2": run_c_threads,
            "e": run_numpy(full_rotation),
            "f": run_numpy(worst_transmission_angle),
        }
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
    print(
        f"lambdify vs fourbar.objectives: max relative difference {err_l:.2e} "
        f"(derive + lambdify setup {setup:.1f} s, not timed below)"
    )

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
        "b2": "the generated kernel one design at a time (`kernels.objectives`), 1 thread",
        "c": f"hand-written C (`{c_cmd}`), 1 thread",
        "c3": f"the same C structure-of-arrays, block of 8 (`{soa_cmd}`), 1 thread",
        "c2": f"the same C, {threads} threads (one call per thread on 1/{threads} of the rows)",
        "d": f"SymPy `lambdify` + NumPy, Python loop ({len(Xs)} designs)",
        "e": "closed-form whole-revolution check alone (`assembly.full_rotation`, NumPy)",
        "f": "worst transmission angle alone (`assembly.worst_transmission_angle`, NumPy)",
    }
    print()
    print(
        "Machine:",
        cpu_model(),
        f"| {os.cpu_count()} cores |",
        f"Python {platform.python_version()}, numba {numba.__version__}, "
        f"NumPy {np.__version__} | numba threading layer: {layer}, "
        f"NUMBA_NUM_THREADS={threads}, OMP_WAIT_POLICY={os.environ.get('OMP_WAIT_POLICY')}"
        f"{', AVX-512 off (--no-avx512)' if args.no_avx512 else ''} | load average "
        f"{' '.join(f'{v:.2f}' for v in os.getloadavg())}",
    )
    print(
        f"Population: {args.n} random B1 designs (seed {args.seed}, {feasible} feasible), "
        f"{args.samples} samples; medians of {args.reps} repetitions "
        f"({args.lambdify_reps} for lambdify); first call (cache load) {first:.2f} s"
    )
    print()
    flops = kernel_flops_per_sample()
    peak, how = core_peak()
    nthreads = {"a": threads, "c2": threads}
    print("| evaluator | µs per design | time / row 1 | GFLOP/s | fraction of peak |")
    print("|---|---:|---:|---:|---:|")
    for k in ("a", "b", "b2", "c", "c3", "c2", "d", "e", "f"):
        gf = (
            flops * args.samples * feasible / args.n / (per[k] * 1e-6) / 1e9
            if flops and k not in ("e", "f")
            else float("nan")
        )  # (e), (f) are not the kernel
        frac = gf / (peak * nthreads.get(k, 1))
        print(f"| ({k}) {labels[k]} | {per[k]:.2f} | {per[k] / per['a']:.2f} | {gf:.2f} | {100 * frac:.1f} % |")
    print()
    print(
        f"Roofline: {flops} floating-point operations per sample (counted in {KERNELS.name}: "
        f"+ - * / sqrt, FMA = 2); peak of one core {peak:.0f} GFLOP/s = {how}; rows (a) and (c2) "
        f"against {threads} cores; work counted for the {feasible} feasible designs only"
    )
    print(
        f"1 thread of fourbar.objectives / scalar C: {per['b'] / per['c']:.2f}x (target <= 0.35x);  "
        f"/ C structure-of-arrays: {per['b'] / per['c3']:.2f}x (target <= 1);  "
        f"/ the one-design-at-a-time kernel: {per['b'] / per['b2']:.2f}x"
    )
    print(
        f"C structure-of-arrays / scalar C: {per['c3'] / per['c']:.2f}x;  "
        f"1 thread / C structure-of-arrays: {per['b'] / per['c3']:.2f}x"
    )
    print()
    print(
        f"1 thread / C: {per['b'] / per['c']:.2f}x;  1 thread / {threads} threads: "
        f"{per['b'] / per['a']:.2f}x (C: {per['c'] / per['c2']:.2f}x);  lambdify / 1 thread: "
        f"{per['d'] / per['b']:.0f}x;  lambdify / {threads} threads: {per['d'] / per['a']:.0f}x"
    )


if __name__ == "__main__":
    main()
