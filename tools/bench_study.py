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

``--runs-cpu BASE`` times the runs alone instead of a study, against another tree in the
same session: each (case, algorithm) of the study for ``--seeds`` seeds (default 2 here),
one after the other in one process on one thread (what a study's worker does, without
Dask, the files and the report), CPU time per run (``time.process_time``), this tree
and ``BASE/src`` alternately for ``--rounds`` rounds; printed are the medians over the
rounds per (case, algorithm) and of the total, and whether every run's hypervolume is
the same double in both trees::

    .venv/bin/python tools/bench_study.py --runs-cpu /tmp/base --rounds 3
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


RUNS = r"""
import json, sys, time
from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin
from fourbar.threads import set_threads

set_threads(1)
seeds, evaluations = json.loads(sys.argv[1]), int(sys.argv[2])
mech = builtin("b1")
for c in (1, 3):  # every kernel loaded (a small cap prunes) before anything is timed
    for a in ("fa", "cs", "hcsfa", "nsga2"):
        run_optimization(mech, c, a, 1, evaluations=1000, archive_cap=30, figures=False)
out = {}
for c in (1, 2, 3):
    for a in ("fa", "cs", "hcsfa", "nsga2"):
        for s in seeds:
            t = time.process_time()
            r = run_optimization(mech, c, a, s, evaluations=evaluations, figures=False)
            out[f"{c} {a} {s}"] = [time.process_time() - t, r["hypervolume"]]
print(json.dumps(out))
"""


def runs_cpu(base, seeds, evaluations, rounds):
    """The runs' CPU time, this tree against ``base``'s, alternately (see the module's doc)."""
    trees = {"this tree": ROOT / "src", "base": Path(base).resolve() / "src"}
    if not (trees["base"] / "fourbar" / "__init__.py").is_file():
        sys.exit(f"{trees['base']} holds no fourbar package")
    per = {name: [] for name in trees}
    load = []
    for k in range(rounds):
        for name in list(trees)[:: 1 if k % 2 else -1]:  # base first in even rounds
            env = dict(os.environ)
            env["PYTHONPATH"] = os.pathsep.join(
                [str(trees[name])] + [q for q in env.get("PYTHONPATH", "").split(os.pathsep) if q]
            )
            load.append(os.getloadavg()[0])
            args = [sys.executable, "-c", RUNS, json.dumps(list(range(1, seeds + 1))), str(evaluations)]
            res = subprocess.run(args, env=env, capture_output=True, text=True, check=True)
            per[name].append(json.loads(res.stdout.strip().splitlines()[-1]))
    keys = list(per["base"][0])
    same = all(r[key][1] == per["base"][0][key][1] for rs in per.values() for r in rs for key in keys)
    print(
        f"# runs alone, {seeds} seeds x 12 (case, algorithm), {evaluations} evaluations, one thread; "
        f"medians of {rounds} rounds, this tree and {base} alternately"
    )
    print(f"# {cpu_model()}; load average (1 min) {min(load):.1f}-{max(load):.1f} at the rounds' starts")
    print("| case | algorithm | base CPU s | this tree CPU s | ratio |")
    print("|---|---|---:|---:|---:|")
    groups = sorted({tuple(key.split()[:2]) for key in keys})
    for c, a in groups + [("all", "")]:
        sel = [key for key in keys if c == "all" or key.split()[:2] == [c, a]]
        t = {name: statistics.median(sum(r[key][0] for key in sel) for r in per[name]) for name in trees}
        print(f"| {c} | {a} | {t['base']:.2f} | {t['this tree']:.2f} | {t['this tree'] / t['base']:.2f} |")
    print(f"every run's hypervolume the same double in both trees: {'yes' if same else 'NO'}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seeds", type=int, default=30)
    ap.add_argument("--evaluations", type=int, default=25025)
    ap.add_argument("--out", help="the study's folder (kept); default a temporary one")
    ap.add_argument("--keep", action="store_true", help="keep the temporary folder")
    ap.add_argument("--src", help="time another revision's tree: DIR/src first on PYTHONPATH")
    ap.add_argument("--runs-cpu", metavar="BASE", help="the runs alone, this tree against BASE/src (see above)")
    ap.add_argument("--rounds", type=int, default=3, help="--runs-cpu: rounds of both trees")
    a = ap.parse_args(argv)
    if a.runs_cpu:
        seeds = a.seeds if "--seeds" in (argv or sys.argv) else 2
        runs_cpu(a.runs_cpu, seeds, a.evaluations, a.rounds)
        return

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
