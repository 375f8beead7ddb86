"""Benchmark of the optimiser loop, the command line, the kernel compile and the derivation.

    .venv/bin/python tools/bench_optimizer.py [--reps 3] [--cli-reps 5] [--profile]

One run prints one table (medians of repetitions):

1. a paper-sized H-CS-FA run, Case 3 on B1 with the defaults (25 nests, 500
   generations, 25 025 evaluations, seed 1, the original design in the initial
   population; ``--case``, ``--algorithm``, ``--seed`` choose another), in process: wall
   time split into the time spent in the problem's evaluator (a timer wraps it; inside
   it, the time in the Numba kernel, timed by a wrapper around ``fourbar.linkages.fourbar.evaluate.batch``,
   the kernel vectorised across designs) and the optimiser's own time (the rest); and,
   between the runs, one scalar evaluation of the hand-written C (``tools/c/fourbar_ref.c``
   built as in ``bench_evaluator.py``, 20 000 random B1 designs in one call), so that the
   loop's time per evaluation is a ratio to it measured in the same run;
2. ``fourbar optimize --case 3 --algorithm hcsfa --out TMP --quiet`` as a subprocess,
   start to result, with a warm kernel cache (one untimed run first);
3. the first-call compile time with a cold cache: a subprocess with NUMBA_CACHE_DIR
   pointed at an empty directory times ``import fourbar`` and the first
   ``fourbar.objectives`` call (and the first ``fourbar.responses`` call);
4. ``python -m derive --out TMPDIR`` (the whole derivation and code generation).

``--profile`` adds a cProfile listing of the optimiser's own functions.
"""

import argparse
import cProfile
import json
import os
import platform
import pstats
import statistics
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import numpy as np
from _machine import cpu_model  # tools/ is on sys.path when a tool runs

ROOT = Path(__file__).resolve().parent.parent

COLD = r"""
import json, time
t0 = time.perf_counter()
import numpy as np
import fourbar
t1 = time.perf_counter()
fourbar.objectives(fourbar.benchmark.ORIGINAL[None, :])
t2 = time.perf_counter()
fourbar.responses(fourbar.benchmark.ORIGINAL)
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "objectives": t2 - t1, "responses": t3 - t2}))
"""


class _Timed:
    """Callable wrapper that adds up the wall time spent inside ``fn``."""

    def __init__(self, fn):
        self.fn, self.total, self.calls, self.rows = fn, 0.0, 0, 0

    def __call__(self, X, *args, **kw):
        t0 = time.perf_counter()
        try:
            return self.fn(X, *args, **kw)
        finally:
            self.total += time.perf_counter() - t0
            self.calls += 1
            self.rows += len(X)


def paper_run(profile=False, case=3, algorithm="hcsfa", seed=1):
    """One run (default H-CS-FA, Case 3): (wall, evaluator, kernel, calls, rows, result, profile stats)."""
    import fourbar.linkages.fourbar.evaluate as ev
    from fourbar.experiments.cases import case_problem
    from fourbar.mechanism import builtin
    from fourbar.optim import Problem, Termination, minimize

    mech = builtin("b1")
    problem = case_problem(mech, case)
    timed = _Timed(problem._evaluate)
    timed_problem = Problem(problem.lower, problem.upper, timed, problem.n_obj, problem.names)
    kern = ev.batch
    kern_timed = _Timed(kern.objectives)
    ev.batch = types.SimpleNamespace(objectives=kern_timed)
    prof = cProfile.Profile() if profile else None
    try:
        t0 = time.perf_counter()
        if prof:
            prof.enable()
        res = minimize(timed_problem, algorithm, Termination(iterations=500), seed=seed, x0=mech.original)
        if prof:
            prof.disable()
        wall = time.perf_counter() - t0
    finally:
        ev.batch = kern
    return wall, timed.total, kern_timed.total, timed.calls, timed.rows, res, prof


def timed_subprocess(cmd, env=None, cwd=ROOT):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, env=env, cwd=cwd, capture_output=True, text=True)
    dt = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))} failed ({r.returncode}):\n{r.stderr}")
    return dt, r.stdout


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--reps", type=int, default=3, help="repetitions of the in-process run")
    ap.add_argument("--cli-reps", type=int, default=5, help="repetitions of the CLI run")
    ap.add_argument("--cold-reps", type=int, default=2, help="repetitions of the cold compile")
    ap.add_argument("--skip-derive", action="store_true", help="do not time python -m derive")
    ap.add_argument("--profile", action="store_true", help="cProfile the optimiser's own time")
    ap.add_argument("--case", type=int, default=3, help="case of the in-process run (default 3)")
    ap.add_argument("--algorithm", default="hcsfa", help="algorithm of the in-process run (default hcsfa)")
    ap.add_argument("--seed", type=int, default=1, help="seed of the in-process run (default 1)")
    args = ap.parse_args(argv)
    run_kw = {"case": args.case, "algorithm": args.algorithm, "seed": args.seed}

    import numba

    import fourbar

    fourbar.objectives(fourbar.benchmark.ORIGINAL[None, :])  # load the kernels from the cache
    py = sys.executable
    bindir = Path(py).parent
    fourbar_cmd = [str(bindir / "fourbar")] if (bindir / "fourbar").exists() else [py, "-m", "fourbar.cli"]

    # 1. paper-sized run, in process, each followed by one scalar C evaluation of 20 000 designs
    from bench_evaluator import build_c, population

    from fourbar.grid import time_grid

    X_c = population(20000, 20240)
    _, _, c1, s1, omega = time_grid(300.0, 201, 0.2)
    runs, c_times = [], []
    with tempfile.TemporaryDirectory() as tmp:
        c_obj, _ = build_c(tmp)
        c_obj(X_c, c1, s1, omega)
        for _ in range(args.reps):
            runs.append(paper_run(**run_kw))
            t0 = time.perf_counter()
            c_obj(X_c, c1, s1, omega)
            c_times.append(time.perf_counter() - t0)
    c_us = statistics.median(c_times) / len(X_c) * 1e6
    wall = statistics.median(r[0] for r in runs)
    evalt = statistics.median(r[1] for r in runs)
    kern = statistics.median(r[2] for r in runs)
    own = statistics.median(r[0] - r[1] for r in runs)
    _, _, _, calls, rows, res, _ = runs[0]
    assert all(np.array_equal(r[5].x, res.x) for r in runs), "the same seed must repeat bit for bit"

    # 2. CLI, warm cache (--cli-reps 0 skips it, and 3. with --cold-reps 0)
    cli_t = imp_t = []
    if args.cli_reps:
        with tempfile.TemporaryDirectory() as tmp:
            cli = fourbar_cmd + ["optimize", "--case", "3", "--algorithm", "hcsfa", "--quiet"]
            timed_subprocess(cli + ["--out", str(Path(tmp) / "warm")])  # warm the cache
            cli_t = [timed_subprocess(cli + ["--out", str(Path(tmp) / f"r{k}")])[0] for k in range(args.cli_reps)]
            result = json.loads((Path(tmp) / "r0" / "result.json").read_text())
        imp_t = [timed_subprocess([py, "-c", "import fourbar"])[0] for _ in range(args.cli_reps)]

    # 3. cold compile
    cold = []
    for _ in range(args.cold_reps):
        with tempfile.TemporaryDirectory() as cache:
            env = dict(os.environ, NUMBA_CACHE_DIR=cache)
            dt, out = timed_subprocess([py, "-c", COLD], env=env)
            cold.append({**json.loads(out.strip().splitlines()[-1]), "process": dt})
    cold_med = {k: statistics.median(c[k] for c in cold) for k in cold[0]} if cold else {}

    # 4. derive
    if not args.skip_derive:
        with tempfile.TemporaryDirectory() as tmp:
            derive_t, _ = timed_subprocess([py, "-m", "derive", "--out", tmp])

    print(
        "Machine:",
        cpu_model(),
        f"| {os.cpu_count()} cores |",
        f"Python {platform.python_version()}, numba {numba.__version__}, NumPy {np.__version__}"
        f" | numba threading layer: {numba.threading_layer()}, "
        f"NUMBA_NUM_THREADS={numba.config.NUMBA_NUM_THREADS}",
    )
    print(
        f"Paper-sized run: {args.algorithm}, Case {args.case}, B1, 500 generations, seed {args.seed}: {rows} evaluations "
        f"in {calls} evaluator calls ({rows / calls:.0f} designs per call); medians of "
        f"{args.reps} runs; best F/F0 = {np.array2string(res.f, precision=4)}"
    )
    print()
    print("| measurement | time | note |")
    print("|---|---:|---|")
    print(
        f"| paper-sized run, wall (in process) | {wall:.3f} s | {wall / rows * 1e6:.1f} µs per evaluation: "
        f"**{wall / rows * 1e6 / c_us:.2f}x one scalar C evaluation** |"
    )
    print(
        f"| … in the problem's evaluator | {evalt:.3f} s | {evalt / wall * 100:.0f} % of wall; "
        f"{evalt / calls * 1e6:.0f} µs per call |"
    )
    print(f"| … … of which in the Numba kernel | {kern:.3f} s | {kern / rows * 1e6:.2f} µs per design |")
    print(
        f"| … optimiser's own time (wall − evaluator) | {own:.3f} s | **{own / evalt * 100:.0f} % of "
        f"the evaluation time**; {own / max(res.iterations, 1) * 1e6:.0f} µs per generation |"
    )
    print(
        f"| one scalar evaluation of the hand-written C (`tools/c/fourbar_ref.c`, gcc -O3 -march=native) | "
        f"{c_us:.1f} µs | per design, 20 000 random B1 designs in one call, median of {args.reps}, "
        f"between the runs |"
    )
    if cli_t:
        print(
            f"| `fourbar optimize --case 3 --algorithm hcsfa --quiet`, warm cache, start to result | "
            f"{statistics.median(cli_t):.2f} s | median of {args.cli_reps}; min {min(cli_t):.2f} s; "
            f"the run inside: {result['wall_time_s']:.2f} s |"
        )
        print(
            f"| `python -c 'import fourbar'` (process) | {statistics.median(imp_t):.2f} s | median of {args.cli_reps} |"
        )
    if cold_med:
        print(
            f"| cold cache: `import fourbar` | {cold_med['import']:.2f} s | NUMBA_CACHE_DIR empty; median of {args.cold_reps} |"
        )
        print(f"| cold cache: first `fourbar.objectives` call (compile) | {cold_med['objectives']:.2f} s | |")
        print(f"| cold cache: first `fourbar.responses` call (compile) | {cold_med['responses']:.2f} s | |")
        print(f"| cold cache: whole process | {cold_med['process']:.2f} s | |")
    if not args.skip_derive:
        print(f"| `python -m derive --out TMPDIR` | {derive_t:.1f} s | whole derivation + generation |")

    if args.profile:
        *_, prof = paper_run(profile=True, **run_kw)
        print("\ncProfile of one run (tottime; the evaluator's share is in _Timed.__call__ and below):")
        st = pstats.Stats(prof)
        st.sort_stats("tottime").print_stats(25)


if __name__ == "__main__":
    main()
