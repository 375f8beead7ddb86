"""The mutation score per module from mutmut's verdicts, and of the non-equivalent mutants.

Reads ``mutants/**/*.py.meta`` (as tools/mutation_survivors.py) and the reasons of
``tools/mutation_reasons.toml``: a survivor whose reason starts with "equivalent" is left
out of the non-equivalent count, one whose reason starts with "killed by" counts as killed
in the last column (a test added after the measured run, watched failing on it).
``--fallback DIR`` takes the verdicts of mutants that ``mutants/`` has not checked from
another copy of it (an earlier run of the same sources; a new test cannot un-kill).

    python tools/mutation_scores.py [--mutants mutants] [--fallback DIR] [--update docs/testing.md]

``--update`` writes the table between the file's ``<!-- scores -->`` and ``<!-- /scores -->``
lines instead of printing it.
"""

import argparse
import json
import re
from collections import Counter, defaultdict
from pathlib import Path

from mutation_survivors import load_reasons, reason_for, write_between_markers

KILLED = {1, 3, 36, 24, -24, 152, 255, -11, -9}  # killed, timeouts (SIGXCPU) and crashes count as killed
SURVIVED = {0}
NO_TESTS = {5, 33}


def verdicts(root):
    out = {}
    for meta in sorted(Path(root).rglob("*.py.meta")):
        out.update(json.loads(meta.read_text())["exit_code_by_key"])
    return out


def main():
    here = Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mutants", default="mutants")
    ap.add_argument("--fallback", help="another mutants/ folder for the mutants this one has not checked")
    ap.add_argument("--reasons", default=str(here / "mutation_reasons.toml"))
    ap.add_argument("--update", metavar="MARKDOWN", help="write the table into this file between its markers")
    args = ap.parse_args()
    codes = verdicts(args.mutants)
    if args.fallback:
        old = verdicts(args.fallback)
        codes = {k: (v if v is not None else old.get(k)) for k, v in codes.items()}
    reasons = load_reasons(args.reasons)
    rows = defaultdict(Counter)
    for key, code in codes.items():
        c = rows[re.sub(r"\.x.*$", "", key).replace("fourbar.", "", 1)]
        c["mutants"] += 1
        if code is None:
            c["unchecked"] += 1
        elif code in KILLED:
            c["killed"] += 1
        elif code in SURVIVED or code in NO_TESTS:
            c["survived" if code in SURVIVED else "no tests"] += 1
            why = reason_for(key, reasons)
            c[
                "equivalent"
                if why.startswith("equivalent")
                else "killed later"
                if why.startswith("killed by")
                else "unexplained"
            ] += 1
        else:
            c["other"] += 1
    lines = [
        "| module | mutants | checked | killed | survived | no tests | equivalent | killed later "
        "| unexplained | killed / checked | of the non-equivalent, with the later tests |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    total = Counter()
    for module in sorted(rows) + ["all"]:
        c = total if module == "all" else rows[module]
        if module != "all":
            total.update(c)
        checked = c["mutants"] - c["unchecked"] - c["other"]
        non_equivalent = checked - c["equivalent"]
        score = f"{100 * c['killed'] / checked:.1f} %" if checked else "–"
        after = f"{100 * (c['killed'] + c['killed later']) / non_equivalent:.1f} %" if non_equivalent else "–"
        name = "**all**" if module == "all" else f"`{module}`"
        lines.append(
            f"| {name} | {c['mutants']} | {checked} | {c['killed']} | {c['survived']} | {c['no tests']} "
            f"| {c['equivalent']} | {c['killed later']} | {c['unexplained']} | {score} | {after} |"
        )
    if args.update:
        write_between_markers(Path(args.update), "scores", lines)
    else:
        print("\n".join(lines))


if __name__ == "__main__":
    main()
