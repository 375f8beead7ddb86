"""The study benchmark: a whole ``fourbar study`` timed, with its CPU time, load and size.

    .venv/bin/python tools/bench_study.py [--seeds 30] [--out DIR] [--keep]

Runs ``fourbar study --cases 1 2 3 --algorithms fa cs hcsfa nsga2 --seeds N
--evaluations 25025 --out DIR --quiet`` (the issue's 360-run study with N = 30) as a
subprocess and prints:

* wall time, start to exit;
* CPU time (user + system) of the whole process tree (the client, the Dask
  scheduler, nannies and workers), sampled every 0.5 s with psutil (the last sample
  of each process; a process that lives less than 0.5 s may be missed), and split into
  the client's process (with the scheduler, the files and the report) and the workers';
* the machine's load average (1 min) at the start, its median and maximum while
  the study ran, and the quiet-machine estimate ``CPU time / cores`` (what the wall
  time would be if the study had the machine's cores to itself and kept them busy);
* the runs' own times (``run_time_s`` of every result, summed per algorithm and case),
  the archive-and-hypervolume part of them (``archive_time_s``);
* the folder's size (``du``-like, bytes of the files), per case and per file type.

The folder is removed afterwards unless ``--keep`` or ``--out`` is given.

``--src DIR`` times another revision: ``DIR/src`` goes first on the study's
``PYTHONPATH`` (its workers inherit it), e.g. the baseline of a change::

    git archive c8d3440 | tar -x -C /tmp/base     # warm its Numba caches first:
    PYTHONPATH=/tmp/base/src .venv/bin/fourbar study --cases 1 2 3 --algorithms fa cs hcsfa nsga2 \
        --seeds 1 --evaluations 2000 --out /tmp/warm --quiet
    .venv/bin/python tools/bench_study.py --seeds 30 --src /tmp/base

(``fourbar.generated`` still comes from this checkout: compare revisions with the same
``generated/``.)
"""

import argparse
import collections
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import psutil
from _machine import cpu_model  # tools/ is on sys.path when a tool runs

ROOT = Path(__file__).resolve().parent.parent


def tree_cpu(proc, seen, roles=None):
    """Update ``seen`` {(pid, start): cpu s} with ``proc`` and its descendants, and ``roles``
    {(pid, start): "client" or "worker"} (the study's own process, or one it spawned)."""
    try:
        procs = [proc] + proc.children(recursive=True)
    except psutil.Error:
        return
    for p in procs:
        try:
            t = p.cpu_times()
            key = (p.pid, p.create_time())
            seen[key] = t.user + t.system
            if roles is not None and key not in roles:
                roles[key] = (
                    "client" if p.pid == proc.pid else "worker" if "spawn_main" in " ".join(p.cmdline()) else "other"
                )
        except psutil.Error:
            pass


def folder_sizes(out: Path):
    sizes = collections.Counter()
    for f in out.rglob("*"):
        if f.is_file():
            rel = f.relative_to(out).parts
            where = rel[1] if rel[0] == "runs" and len(rel) > 2 else rel[0] if len(rel) > 1 else "top"
            sizes[(where, f.suffix or f.name)] += f.stat().st_size
    return sizes


def run_times(out: Path):
    total, archive, count = collections.Counter(), collections.Counter(), collections.Counter()
    for f in (out / "runs").glob("case*/*/seed*.json"):
        r = json.loads(f.read_text())
        key = (r["case"], r["algorithm"])
        total[key] += r.get("run_time_s", r["wall_time_s"])
        archive[key] += r["archive_time_s"]
        count[key] += 1
    return total, archive, count


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--evaluations", type=int, default=25025)
    ap.add_argument("--out", help="the study's folder (kept); default a temporary one")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    ap.add_argument("--src", help="time another revision's tree: DIR/src first on PYTHONPATH")
    a = ap.parse_args(argv)

    out = Path(a.out) if a.out else Path(tempfile.mkdtemp(prefix="bench_study_")) / "study"
    if out.exists() and any(out.iterdir()):
        sys.exit(f"{out} is not empty: the benchmark times a study from scratch")
    exe = Path(sys.executable).with_name("fourbar")
    cmd = [
        str(exe),
        "study",
        "--cases",
        "1",
        "2",
        "3",
        "--algorithms",
        "fa",
        "cs",
        "hcsfa",
        "nsga2",
        "--seeds",
        str(a.seeds),
        "--evaluations",
        str(a.evaluations),
        "--out",
        str(out),
        "--quiet",
    ]
    load0 = os.getloadavg()[0]
    seen, loads, roles = {}, [], {}
    t0 = time.perf_counter()
    env = dict(os.environ)
    if a.src:
        src = Path(a.src).resolve() / "src"
        if not (src / "fourbar" / "__init__.py").is_file():
            sys.exit(f"{src} holds no fourbar package")
        env["PYTHONPATH"] = os.pathsep.join([str(src)] + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    proc = psutil.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env)
    while proc.poll() is None:
        tree_cpu(proc, seen, roles)
        loads.append(os.getloadavg()[0])
        time.sleep(0.5)
    wall = time.perf_counter() - t0
    log = proc.stdout.read()
    if proc.returncode != 0:
        sys.exit(f"the study failed ({proc.returncode}):\n{log}")
    cpu = sum(seen.values())
    cores = psutil.cpu_count()
    print(f"# {' '.join(cmd[1:])}" + (f"  (PYTHONPATH {env['PYTHONPATH']})" if a.src else ""))
    print(f"# {cpu_model()}, {cores} logical cores")
    print(
        f"wall {wall:.0f} s; CPU (process tree) {cpu:.0f} s; quiet-machine estimate CPU/{cores} = {cpu / cores:.0f} s"
    )
    by_role = collections.Counter()
    for key, v in seen.items():
        by_role[roles.get(key, "other")] += v
    print("CPU by process: " + ", ".join(f"{r} {v:.0f} s" for r, v in sorted(by_role.items())))
    print(
        f"load average (1 min): {load0:.1f} at the start, median {statistics.median(loads):.1f}, "
        f"max {max(loads):.1f} while running"
    )
    total, archive, count = run_times(out)
    print(
        f"runs: {sum(count.values())}; their own times (run_time_s) sum to {sum(total.values()):.0f} s, "
        f"of which archive and hypervolume {sum(archive.values()):.0f} s"
    )
    print("| algorithm | case 1 s | case 2 s | case 3 s | total s | archive+hv s |")
    print("|---|---:|---:|---:|---:|---:|")
    for alg in sorted({k[1] for k in total}):
        per = [total.get((c, alg), 0.0) for c in (1, 2, 3)]
        arch = sum(v for k, v in archive.items() if k[1] == alg)
        print(f"| {alg} | {per[0]:.0f} | {per[1]:.0f} | {per[2]:.0f} | {sum(per):.0f} | {arch:.0f} |")
    sizes = folder_sizes(out)
    print(f"size: {sum(sizes.values()) / 1e6:.1f} MB")
    for where in sorted({k[0] for k in sizes}):
        parts = ", ".join(f"{kind} {v / 1e6:.2f} MB" for (w, kind), v in sorted(sizes.items()) if w == where)
        print(f"  {where}: {parts}")
    if not (a.out or a.keep):
        shutil.rmtree(out.parent)
    else:
        print(f"kept {out}")


if __name__ == "__main__":
    main()
