"""NSGA-II's own time: the array loop against pymoo's Population loop of a git revision.

    .venv/bin/python tools/bench_nsga2.py [--baseline 3ede439] [--reps 3] [--cases 1 3]

For each case, a paper-sized NSGA-II run on B1 (population 100, 25 025 evaluations,
seed 1, the original design in the initial population) of ``fourbar.optim.NSGA2``
and of the ``src/fourbar/optim/nsga2.py`` of git revision ``--baseline`` (pymoo's
ask/tell on its ``Population``), interleaved, medians of ``--reps``. A timer wraps the
problem's evaluator (CPU time of this process, ``time.process_time``, so that other
jobs on a shared machine count less); the algorithm's own time is the rest of the
run's CPU time (the driver's history included, no archive). Before timing, the final populations and best designs
of the two are checked to be equal bit for bit (the baseline is pymoo's own loop).
"""

import argparse
import importlib.util
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _machine import cpu_model  # tools/ is on sys.path when a tool runs

ROOT = Path(__file__).resolve().parent.parent


def baseline_class(rev):
    """NSGA2 of ``src/fourbar/optim/nsga2.py`` at git revision ``rev`` (as a module of fourbar.optim)."""
    text = subprocess.run(
        ["git", "show", f"{rev}:src/fourbar/optim/nsga2.py"], cwd=ROOT, check=True, capture_output=True, text=True
    ).stdout
    path = Path(tempfile.mkdtemp()) / "nsga2_baseline.py"
    path.write_text(text)
    name = "fourbar.optim._nsga2_baseline"
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[name] = mod
    spec.loader.exec_module(mod)
    return mod.NSGA2


class _Timed:
    def __init__(self, fn):
        self.fn, self.total = fn, 0.0

    def __call__(self, X):
        t0 = time.process_time()
        try:
            return self.fn(X)
        finally:
            self.total += time.process_time() - t0


def one_run(cls, case, evaluations):
    """(wall s, cpu s, evaluator cpu s, result) of one run."""
    from fourbar.experiments.cases import case_problem
    from fourbar.mechanism import builtin
    from fourbar.optim import Problem, Termination, minimize

    mech = builtin("b1")
    problem = case_problem(mech, case)
    timed = _Timed(problem._evaluate)
    p = Problem(problem.lower, problem.upper, timed, problem.n_obj, problem.names)
    c0, t0 = time.process_time(), time.perf_counter()
    res = minimize(p, cls(), Termination(evaluations=evaluations), seed=1, x0=mech.original)
    return time.perf_counter() - t0, time.process_time() - c0, timed.total, res


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--baseline", default="3ede439", metavar="REV", help="git revision of the pymoo-loop NSGA2")
    ap.add_argument("--reps", type=int, default=3)
    ap.add_argument("--cases", type=int, nargs="+", default=[1, 3])
    ap.add_argument("--evaluations", type=int, default=25025)
    a = ap.parse_args(argv)

    from fourbar.optim import NSGA2
    from fourbar.threads import set_threads

    set_threads(1)  # as in a study's worker
    base = baseline_class(a.baseline)
    print(
        f"# {cpu_model()}, Python {platform.python_version()}, load average "
        f"{' '.join(f'{x:.1f}' for x in __import__('os').getloadavg())}; {a.evaluations} evaluations, "
        f"seed 1, 1 thread, medians of {a.reps}"
    )
    print("| case | loop | wall s | cpu s | evaluator cpu s | own cpu s | own / evaluator |")
    print("|---|---|---:|---:|---:|---:|---:|")
    for case in a.cases:
        ref, new = one_run(base, case, 1025)[3], one_run(NSGA2, case, 1025)[3]  # warm, and the check
        for name in ("pop_X", "pop_F", "x"):
            if not np.array_equal(getattr(ref, name), getattr(new, name)):
                sys.exit(f"case {case}: {name} differs from the baseline's")
        rows = {"pymoo Population": [], "arrays": []}
        last = None  # the baseline loop's run of the same rep, checked against the arrays run
        for _ in range(a.reps):
            for label, cls in (("pymoo Population", base), ("arrays", NSGA2)):
                wall, cpu, ev, res = one_run(cls, case, a.evaluations)
                rows[label].append((wall, cpu, ev, cpu - ev))
                if label == "arrays":
                    same = np.array_equal(res.pop_X, last.pop_X) and np.array_equal(res.x, last.x)
                    if not same:
                        sys.exit(f"case {case}: the full run differs from the baseline's")
                last = res
        for label, rs in rows.items():
            wall, cpu, ev, own = (statistics.median(r[k] for r in rs) for k in range(4))
            print(f"| {case} | {label} | {wall:.2f} | {cpu:.2f} | {ev:.2f} | {own:.2f} | {own / ev:.1f} |")
    print("populations and designs equal to the baseline's bit for bit: yes")


if __name__ == "__main__":
    main()
