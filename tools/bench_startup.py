"""Start-up times: ``import fourbar``, ``fourbar --help`` and a warm ``fourbar simulate``.

Each command runs ``--reps`` times in a fresh process (the Numba cache warm: one untimed
run of each first); the table gives medians in seconds and, since these machines are
shared, each as a ratio to ``python -c pass`` measured in the same run, interleaved.

    .venv/bin/python tools/bench_startup.py [--reps 7]
"""

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
from _machine import cpu_model  # noqa: E402

FOURBAR = str(Path(sys.executable).with_name("fourbar"))
COMMANDS = {
    "python -c pass (baseline)": [sys.executable, "-c", "pass"],
    "import fourbar": [sys.executable, "-c", "import fourbar"],
    "fourbar --help": [FOURBAR, "--help"],
    "fourbar simulate (warm)": [FOURBAR, "simulate"],
}
TARGETS = {"import fourbar": 0.4, "fourbar --help": 0.3, "fourbar simulate (warm)": 1.0}


def timed(argv):
    t = time.perf_counter()
    subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=os.environ)
    return time.perf_counter() - t


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=7)
    a = ap.parse_args()
    for argv in COMMANDS.values():  # warm the caches (Numba's, the OS's)
        timed(argv)
    times = {name: [] for name in COMMANDS}
    for _ in range(a.reps):  # interleaved, so a burst of load falls on all alike
        for name, argv in COMMANDS.items():
            times[name].append(timed(argv))
    base = statistics.median(times["python -c pass (baseline)"])
    print(f"machine: {cpu_model()}, {os.cpu_count()} CPUs; load average {os.getloadavg()[0]:.2f}; {a.reps} runs each\n")
    print("| command | median s | / python -c pass | target s |")
    print("|---|---:|---:|---:|")
    for name, ts in times.items():
        m = statistics.median(ts)
        target = TARGETS.get(name)
        print(f"| {name} | {m:.3f} | {m / base:.1f} | {'' if target is None else f'{target:g}'} |")


if __name__ == "__main__":
    main()
