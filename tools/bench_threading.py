"""Benchmark of numba's threading layers for ``fourbar.objectives``: µs per design.

    .venv/bin/python tools/bench_threading.py [--rounds 5] [--reps 7]

A process can load only one threading layer, so every layer runs in its own child
process (``NUMBA_THREADING_LAYER=...``), and the children of all layers take turns
(``--rounds`` rounds, round-robin) so that the load of a shared machine hits every
layer alike. Each child times populations of random B1 designs (201 samples) on 1
and 2 threads, ``--reps`` repetitions each, and reports medians; the table gives the
median over the rounds and the ratio to the old choice, row "omp, passive" (GNU
OpenMP with ``OMP_WAIT_POLICY=PASSIVE``, what ``import fourbar`` set before and
what it now sets only while the layer loads). The last column times a process
forked from the child after it used the layer (a ``multiprocessing`` fork pool's
worker; under GNU OpenMP fourbar's fork guard runs it in serial chunks, where it
used to abort).
``tbb`` is timed when numba can load it (the PyPI wheel puts ``libtbb.so.12`` in
``<venv>/lib``, which is not on the loader's path: the child gets it through
``LD_LIBRARY_PATH``).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import time

LAYERS = {  # label -> environment of the child
    "omp, OMP_WAIT_POLICY=PASSIVE in the environment (old)": {
        "NUMBA_THREADING_LAYER": "omp",
        "OMP_WAIT_POLICY": "PASSIVE",
    },
    "omp, nothing set (now: passive while the layer loads)": {"NUMBA_THREADING_LAYER": "omp"},
    "omp, OMP_WAIT_POLICY=ACTIVE": {"NUMBA_THREADING_LAYER": "omp", "OMP_WAIT_POLICY": "ACTIVE"},
    "workqueue": {"NUMBA_THREADING_LAYER": "workqueue"},
    "tbb": {"NUMBA_THREADING_LAYER": "tbb"},
}
SIZES = (50, 100, 1000, 20000)


def child(reps):
    import numba
    import numpy as np

    import fourbar
    from fourbar.linkages.fourbar.benchmark import BOUNDS

    b = BOUNDS["b1"]
    X = b[:, 0] + np.random.default_rng(20240).random((max(SIZES), 16)) * (b[:, 1] - b[:, 0])
    fourbar.objectives(X)  # load the cache and the layer
    out = {"layer": numba.threading_layer()}
    for n in SIZES:
        Xn = X[:n]
        loops = max(1, 20000 // n)  # ~20 000 designs per timing
        for nt in (1, 2):
            numba.set_num_threads(nt)
            fourbar.objectives(Xn)
            ts = []
            for _ in range(reps):
                t0 = time.perf_counter()
                for _ in range(loops):
                    fourbar.objectives(Xn)
                ts.append((time.perf_counter() - t0) / (loops * n) * 1e6)
            out[f"{n}/{nt}"] = statistics.median(ts)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    # a process forked after this one used the layer (a multiprocessing "fork" pool's
    # worker): fourbar's fork guard runs it in serial chunks under GNU OpenMP
    import multiprocessing as mp

    with mp.get_context("fork").Pool(1) as pool:
        out["forked"], out["guarded"] = pool.apply(_forked_timing, (X, reps))
    print(json.dumps(out))


def _forked_timing(X, reps):
    import fourbar

    fourbar.objectives(X)
    ts = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fourbar.objectives(X)
        ts.append((time.perf_counter() - t0) / len(X) * 1e6)
    return statistics.median(ts), fourbar.threads.serial_only()


def run_child(label, reps):
    env = {k: v for k, v in os.environ.items() if k not in ("NUMBA_THREADING_LAYER", "OMP_WAIT_POLICY")}
    env.update(LAYERS[label])
    if env["NUMBA_THREADING_LAYER"] == "tbb":
        env["LD_LIBRARY_PATH"] = os.path.join(sys.prefix, "lib") + os.pathsep + env.get("LD_LIBRARY_PATH", "")
    p = subprocess.run(
        [sys.executable, __file__, "--child", "--reps", str(reps)], env=env, capture_output=True, text=True
    )
    if p.returncode != 0:
        return None
    return json.loads(p.stdout.strip().splitlines()[-1])


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--reps", type=int, default=7)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        return child(args.reps)

    results = {label: [] for label in LAYERS}
    for _ in range(args.rounds):
        for label in LAYERS:
            r = run_child(label, args.reps)
            if r is not None:
                results[label].append(r)
    results = {k: v for k, v in results.items() if v}
    import platform

    import numba
    import numpy as np

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from _machine import cpu_model

    print(
        "Machine:",
        cpu_model(),
        f"| {os.cpu_count()} cores | Python {platform.python_version()}, "
        f"numba {numba.__version__}, NumPy {np.__version__} | {args.rounds} rounds x {args.reps} reps",
    )
    missing = [k for k in LAYERS if k not in results]
    if missing:
        print("not loadable here:", ", ".join(missing))
    cols = [f"{n}/{nt}" for n in SIZES for nt in (1, 2)] + ["forked"]
    print()
    print("µs per design (median over rounds); in brackets: time / old choice's")
    heads = [f"n={c.split('/')[0]}, {c.split('/')[1]} thr" for c in cols[:-1]] + [f"n={max(SIZES)}, forked child"]
    print("| layer | " + " | ".join(heads) + " |")
    print("|---|" + "---:|" * len(cols))
    old = next(iter(results.values()))
    base = {c: statistics.median(r[c] for r in old) for c in cols}
    for label, rs in results.items():
        cells = []
        for c in cols:
            v = statistics.median(r[c] for r in rs)
            cells.append(f"{v:.2f} ({v / base[c]:.2f})")
        guard = " (fork guard on)" if any(r.get("guarded") for r in rs) else ""
        print(f"| {label}{guard} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
