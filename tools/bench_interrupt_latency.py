"""How long the convex search takes to stop after Ctrl-C (issue 28): SIGINT to
``fourbar optimize --algorithm convex``, the seconds until the process has exited.

    .venv/bin/python tools/bench_interrupt_latency.py [--tries 5] [--case 3] [--at 10 40 80]

Each try starts the command line in a fresh process with a hook that writes a file when
the search starts its N-th cone program (``--at``: several moments of the search); the
signal is sent then, to the whole process group as a terminal does. What follows the
signal: the cone program under way ends (the search polls between solves), the run's
certificate, its files and figures (the best design so far) are written, exit 130.
Prints the machine and, per moment, the median, min and max over ``--tries``. No
assertions: these are this machine's figures at this moment. The fourbar imported is the
environment's (for a checkout: ``PYTHONPATH=tests/_checkout:.``, as the tests do).
"""

import argparse
import os
import platform
import signal
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

from _machine import cpu_model  # tools/ is on sys.path when a tool runs

HOOK = textwrap.dedent("""
    import os
    import cvxpy

    _solve, _calls, _at = cvxpy.Problem.solve, [], int(os.environ["BENCH_AT"])

    def solve(self, *args, **kwargs):
        _calls.append(1)
        if len(_calls) == _at:
            open(os.environ["BENCH_READY"], "w").close()
        return _solve(self, *args, **kwargs)

    cvxpy.Problem.solve = solve
""")


def one_try(case, at, folder):
    ready = folder / f"ready-{at}"
    (folder / "hook.py").write_text(HOOK)
    code = (
        f"import sys; sys.path.insert(0, {str(folder)!r}); import hook; from fourbar.cli import main; sys.exit(main())"
    )
    argv = ["optimize", "--case", str(case), "--algorithm", "convex", "--balanced", "--iterations", "40",
            "--quiet", "--force", "--out", str(folder / "run")]  # fmt: skip
    env = {**os.environ, "BENCH_AT": str(at), "BENCH_READY": str(ready)}
    proc = subprocess.Popen(
        [sys.executable, "-c", code, *argv],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    while not ready.exists():
        if proc.poll() is not None:
            raise SystemExit(f"the run ended before its cone program {at}: {proc.stderr.read()}")
        time.sleep(0.005)
    t0 = time.perf_counter()
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate()
    seconds = time.perf_counter() - t0
    ready.unlink()
    if proc.returncode != 130:
        raise SystemExit(f"exit {proc.returncode}, not 130: {err}")
    return seconds


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--tries", type=int, default=5)
    ap.add_argument("--case", type=int, default=3)
    ap.add_argument("--at", type=int, nargs="+", default=[10, 40, 80], help="the cone program to interrupt in")
    args = ap.parse_args()
    print(f"machine: {cpu_model()}, {os.cpu_count()} cores, Python {platform.python_version()}, {platform.system()}")
    print(f"fourbar optimize --case {args.case} --algorithm convex --balanced: SIGINT in its N-th cone program")
    print("| N | tries | median s | min s | max s |")
    print("|---:|---:|---:|---:|---:|")
    with tempfile.TemporaryDirectory() as tmp:
        for at in args.at:
            times = [one_try(args.case, at, Path(tmp)) for _ in range(args.tries)]
            print(f"| {at} | {len(times)} | {statistics.median(times):.2f} | {min(times):.2f} | {max(times):.2f} |")


if __name__ == "__main__":
    main()
