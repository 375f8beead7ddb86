"""Before/after check of a change that must not alter outputs: run a fixed set of commands
with this checkout, then compare two such folders.

    python tools/compare_outputs.py run OUT        # every command of COMMANDS into OUT/<name>/
    python tools/compare_outputs.py compare A B    # exit 1 and the differences, else "equal"

The commands cover both linkages: simulate, optimize with every built-in algorithm (convex
and counterweights included), reproduce, study and draw, at small budgets (a difference in
any evaluation shows at any budget). What counts as equal:

- ``.json``: equal after loading, times removed (keys ending in ``time_s`` or ``_time``, at any
  depth) and ``fourbar_version``;
- ``.csv``: equal cell for cell, columns whose header names a time removed;
- ``.npz``: the same arrays (names, dtypes, shapes, values bit for bit, NaN equal to NaN);
- ``.md``, ``.toml``, ``.txt`` and each command's stdout: equal line for line, with the
  output folder's path, numbers of seconds (``12.3 s``) and the cells of table columns and
  rows about time masked;
- pictures (``.png``, ``.gif``, ``.svg``, ``.pdf``): listed when their bytes differ, not
  counted as a difference (matplotlib embeds its version; the numbers behind them are in the
  CSV and JSON files).

The checkout is what runs (``tests/_checkout`` on ``PYTHONPATH``, as the tests do), so a
worktree of another commit gives that commit's outputs.
"""

import argparse
import csv
import io
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

EV = "1500"  # small budgets: every algorithm still runs several generations
COMMANDS = {
    "simulate-b1": ["simulate", "--csv", "{out}/r.csv", "--plot", "{out}/r.png"],
    "simulate-b2": ["simulate", "--linkage", "slider-crank", "--csv", "{out}/r.csv"],
    **{
        f"optimize-b1-c3-{alg}": ["optimize", "--case", "3", "--algorithm", alg, "--evaluations", EV, "--out", "{out}"]
        for alg in ("cs", "fa", "hcsfa", "nsga2")
    },
    "optimize-b1-c1-hcsfa-wide": [
        "optimize",
        "--case",
        "1",
        "--algorithm",
        "hcsfa",
        "--evaluations",
        EV,
        "--bounds",
        "b1-wide",
        "--seed",
        "3",
        "--out",
        "{out}",
    ],
    "optimize-b1-c3-balanced-cs": [
        "optimize",
        "--case",
        "3",
        "--balanced",
        "--algorithm",
        "cs",
        "--evaluations",
        EV,
        "--min-transmission-angle",
        "40",
        "--out",
        "{out}",
    ],
    "optimize-b1-c3-convex": ["optimize", "--case", "3", "--balanced", "--algorithm", "convex", "--out", "{out}"],
    "optimize-b1-c2-convex-fixed": [
        "optimize",
        "--case",
        "2",
        "--balanced",
        "--algorithm",
        "convex",
        "--bounds",
        "examples/b1_fixed_lengths.toml",
        "--out",
        "{out}",
    ],
    "optimize-b1-counterweights": [
        "optimize",
        "--counterweights",
        "--case",
        "3",
        "--balanced",
        "--mechanism",
        "examples/b1_counterweights.toml",
        "--out",
        "{out}",
    ],
    "optimize-b2-c3-hcsfa": [
        "optimize",
        "--linkage",
        "slider-crank",
        "--case",
        "3",
        "--algorithm",
        "hcsfa",
        "--evaluations",
        EV,
        "--out",
        "{out}",
    ],
    "optimize-b2-c3-convex": [
        "optimize",
        "--linkage",
        "slider-crank",
        "--case",
        "3",
        "--balanced",
        "--algorithm",
        "convex",
        "--out",
        "{out}",
    ],
    "reproduce-b1": ["reproduce", "--evaluations", EV, "--quiet", "--out", "{out}"],
    "reproduce-b2": ["reproduce", "--linkage", "slider-crank", "--evaluations", EV, "--quiet", "--out", "{out}"],
    "study-b1": [
        "study",
        "--cases",
        "1",
        "3",
        "--algorithms",
        "cs",
        "hcsfa",
        "nsga2",
        "--seeds",
        "2",
        "--evaluations",
        "1000",
        "--quiet",
        "--out",
        "{out}",
    ],
    "study-b2": [
        "study",
        "--linkage",
        "slider-crank",
        "--cases",
        "3",
        "--algorithms",
        "fa",
        "hcsfa",
        "--seeds",
        "2",
        "--evaluations",
        "1000",
        "--balanced",
        "--quiet",
        "--out",
        "{out}",
    ],
    "draw-b1": ["draw", "--angle", "30", "--out", "{out}/b1.png"],
    "draw-b1-result": [
        "draw",
        "{runs}/optimize-b1-c3-hcsfa/result.json",
        "--animate",
        "{out}/c3.gif",
        "--frames",
        "6",
        "--out",
        "{out}/c3.png",
    ],
    "draw-b2-result": [
        "draw",
        "{runs}/optimize-b2-c3-convex/result.json",
        "--animate",
        "{out}/b2.gif",
        "--frames",
        "6",
        "--out",
        "{out}/b2.png",
    ],
}

TIME_KEY = re.compile(r"(time_s|_time)$")
SECONDS = re.compile(r"\d+(\.\d+)?( ?s\b| seconds| ms\b)")
PICTURES = {".png", ".gif", ".svg", ".pdf"}


def run(out: Path) -> int:
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "tests" / "_checkout"), str(ROOT)]))
    out.mkdir(parents=True, exist_ok=True)
    for name, argv in COMMANDS.items():
        folder = out / name
        folder.mkdir(exist_ok=True)
        args = [a.format(out=folder, runs=out) for a in argv]
        t0 = time.perf_counter()
        r = subprocess.run(
            [sys.executable, "-m", "fourbar.cli", *args], cwd=ROOT, env=env, capture_output=True, text=True
        )
        (folder / "stdout.txt").write_text(r.stdout)
        (folder / "exit.txt").write_text(f"{r.returncode}\n")
        print(f"{name}: exit {r.returncode} in {time.perf_counter() - t0:.1f} s", file=sys.stderr)
        if r.returncode != 0:
            print(r.stderr[-2000:], file=sys.stderr)
    return 0


def _strip_times(value):
    if isinstance(value, dict):
        return {k: _strip_times(v) for k, v in value.items() if not TIME_KEY.search(k) and k != "fourbar_version"}
    if isinstance(value, list):
        return [_strip_times(v) for v in value]
    return value


def _csv_rows(path: Path):
    rows = list(csv.reader(io.StringIO(path.read_text())))
    if not rows:
        return rows
    keep = [i for i, h in enumerate(rows[0]) if "time" not in h]
    return [[r[i] for i in keep if i < len(r)] for r in rows]


def _same_npz(a: Path, b: Path) -> bool:
    with np.load(a, allow_pickle=False) as za, np.load(b, allow_pickle=False) as zb:
        if sorted(za.files) != sorted(zb.files):
            return False
        for k in za.files:
            x, y = za[k], zb[k]
            if x.dtype != y.dtype or x.shape != y.shape:
                return False
            if not np.array_equal(x, y, equal_nan=x.dtype.kind in "fc"):
                return False
    return True


def _masked(text: str, root: Path) -> str:
    """``text`` with what differs between two runs of the same commands masked: the output
    folder, seconds, and the cells of a Markdown table's columns and rows that name a time."""
    lines = [SECONDS.sub("<s>", line) for line in text.replace(str(root), "<out>").splitlines()]
    header = None  # the cells of the current table's first row
    for k, line in enumerate(lines):
        if not line.startswith("|"):
            header = None
            continue
        cells = line.split("|")
        header = cells if header is None else header
        timed = {i for i, c in enumerate(header) if "time" in c or "[s]" in c}
        if len(cells) > 1 and "time" in cells[1]:  # a row about time: all its values
            timed |= set(range(2, len(cells) - 1))
        if cells is not header:
            lines[k] = "|".join("<t>" if i in timed else c for i, c in enumerate(cells))
    return "\n".join(lines)


def same(a: Path, b: Path, roots: tuple[Path, Path]) -> bool:
    suffix = a.suffix
    if suffix == ".json":
        return _strip_times(json.loads(a.read_text())) == _strip_times(json.loads(b.read_text()))
    if suffix == ".csv":
        return _csv_rows(a) == _csv_rows(b)
    if suffix == ".npz":
        return _same_npz(a, b)
    if suffix in (".md", ".toml", ".txt", ".log"):
        return _masked(a.read_text(), roots[0]) == _masked(b.read_text(), roots[1])
    return a.read_bytes() == b.read_bytes()


def compare(a: Path, b: Path) -> int:
    files_a = {p.relative_to(a) for p in a.rglob("*") if p.is_file()}
    files_b = {p.relative_to(b) for p in b.rglob("*") if p.is_file()}
    differ, pictures = [], []
    for rel in sorted(files_a ^ files_b):
        differ.append(f"only in {'A' if rel in files_a else 'B'}: {rel}")
    for rel in sorted(files_a & files_b):
        if not same(a / rel, b / rel, (a, b)):
            (pictures if rel.suffix in PICTURES else differ).append(str(rel))
    counted = len(files_a & files_b)
    for line in differ:
        print(f"differs: {line}")
    for line in pictures:
        print(f"picture bytes differ (not counted): {line}")
    print(f"{counted} files compared, {len(differ)} differ, {len(pictures)} pictures differ in bytes")
    return 1 if differ else 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    r = sub.add_parser("run", help="run every command into OUT")
    r.add_argument("out", type=Path)
    c = sub.add_parser("compare", help="compare two folders written by run")
    c.add_argument("a", type=Path)
    c.add_argument("b", type=Path)
    args = ap.parse_args(argv)
    return run(args.out) if args.command == "run" else compare(args.a, args.b)


if __name__ == "__main__":
    sys.exit(main())
