"""The numbers that README.md and docs/ quote from runs, written by their commands.

    python tools/quoted_numbers.py write [BLOCK ...]   re-run the cheap claims (or the named
                                                        blocks' runs), store them, rewrite the blocks
    python tools/quoted_numbers.py write --all [--workers 1] [--skip-studies]
                                                        every claim: also the two 30-seed studies
                                                        and the 400 000-evaluation runs (17 min)
    python tools/quoted_numbers.py render               rewrite the blocks from the stored results
    python tools/quoted_numbers.py check                the blocks are what the stored results give
    python tools/quoted_numbers.py check --cheap        ...and the cheap runs, re-run now, still give
                                                        the stored results and the text (41 s)
    python tools/quoted_numbers.py list                 every block, its file, its commands, its cost

A quoted number lives in a marked block of the markdown,

    <!-- quoted:NAME: python tools/quoted_numbers.py write NAME -->
    ...text written by this script...
    <!-- /quoted:NAME -->

whose text is rendered (``BLOCKS``) from stored results in ``docs/quoted/``: ``runs.json``
(one entry per ``fourbar optimize`` command: evaluations, reductions, certificate; the
command is the key) and one folder per study (its ``summary.csv`` and ``tests.csv``, as
``fourbar study`` wrote them). The rendered text names the commands beside the numbers.

An optimize command is run in this process exactly as the command line runs it (its
arguments parsed by fourbar's own parser, the mechanism built by the CLI's function,
``run_optimization`` without files): the checkout's ``src/`` and ``generated/`` are imported
(``tests/_checkout/sitecustomize.py``, as the tests do), not an installed copy.
A study runs as ``python -m fourbar.cli study ...`` in a subprocess (the checkout too: the
tests' ``tests/_checkout`` first on its ``PYTHONPATH``), into ``results/quoted/`` (gitignored;
a rerun resumes the runs already there).

Cheap: every single run but the 400 000-evaluation ones (44 runs, 40 s in all on this 2-core
machine, Dec 20 2026, warm kernel caches). Expensive: the two studies (360 runs each: 8.5 and
6 minutes with one worker) and three runs of 400 000 evaluations (36 s). The check compares
the re-run results with the stored ones (to 1e-7 relative: a cone solver's last digits may
move with the BLAS) and the rendered text with the markdown.

Timings are not quoted here: they stay in the prose with their machine and command.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import importlib.util
import io
import json
import math
import os
import re
import shlex
import subprocess
import sys
import tempfile
import textwrap
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CHECKOUT = ROOT / "tests" / "_checkout"  # its sitecustomize puts src/ and generated/ first, as the tests do
_spec = importlib.util.spec_from_file_location("_fourbar_checkout", CHECKOUT / "sitecustomize.py")
_spec.loader.exec_module(importlib.util.module_from_spec(_spec))

DATA = ROOT / "docs" / "quoted"
RUNS_FILE = DATA / "runs.json"
STUDY_OUT = ROOT / "results" / "quoted"

# ---------------------------------------------------------------------------------------------
# The commands whose results are quoted. Cheap: seconds each, re-run by ``check --cheap``.

C3_BAL = "fourbar optimize --case 3 --balanced --seed 1"
C1_BAL = "fourbar optimize --case 1 --balanced --seed 1"


def _opt(base: str, alg: str, evaluations: int | None = None, extra: str = "", out: str = "") -> str:
    cmd = f"{base} --algorithm {alg}"
    if evaluations is not None:
        cmd += f" --evaluations {evaluations}"
    if extra:
        cmd += f" {extra}"
    return f"{cmd} --out {out}" if out else cmd


CONVEX_C3 = _opt(C3_BAL, "convex", out="runs/c3-convex")
CONVEX_C1 = _opt(C1_BAL, "convex", out="runs/c1-convex")
CS_C3_25K = _opt(C3_BAL, "cs", 25025, out="runs/c3-bal")
HCSFA_C3 = {n: _opt(C3_BAL, "hcsfa", n) for n in (25025, 50025, 100025, 200025, 400000)}
HCSFA_C1 = _opt(C1_BAL, "hcsfa", out="runs/c1-bal")
HCSFA_C1_5K = _opt(C1_BAL, "hcsfa", 5025)
CS_C3 = {n: _opt(C3_BAL, "cs", n) for n in (125025, 150025)}
FA_C3_400K = _opt(C3_BAL, "fa", 400000)
NSGA2_C3_400K = _opt(C3_BAL, "nsga2", 400000)
CS_C1_25K = _opt(C1_BAL, "cs", 25025)
CS_C1_150K = _opt(C1_BAL, "cs", 150025)
NSGA2_C1_50K = _opt(C1_BAL, "nsga2", 50100)
CONVEX_WIDE = {
    c: _opt(f"fourbar optimize --case {c} --balanced --seed 1", "convex", extra="--bounds b1-wide") for c in (1, 3)
}
CS_WIDE_C3 = _opt(C3_BAL, "cs", 150025, extra="--bounds b1-wide")
B2_CONVEX = "fourbar optimize --linkage slider-crank --case 3 --balanced --algorithm convex --out runs/sc-c3"
COUNTERWEIGHTS_C3 = "fourbar optimize --counterweights --case 3 --balanced --out runs/c3-cw"
COUNTER_ROTOR_C3 = "fourbar optimize --counterweights --counter-rotor --case 3 --balanced --out runs/c3-rotor"
SC_BASE = "fourbar optimize --linkage slider-crank --case 3 --balanced --algorithm {alg} --seed {seed}"
SC_ROWS = (  # docs/slider_crank.md's comparison: (label, algorithm, evaluations), seeds 1-5
    ("convex (default: 8 starts x 60 solves)", "convex", None),
    ("CS, `--evaluations 108`", "cs", 108),
    ("H-CS-FA, `--evaluations 108`", "hcsfa", 108),
    ("CS, `--evaluations 25025`", "cs", 25025),
    ("H-CS-FA, `--evaluations 25025`", "hcsfa", 25025),
)
SC_SEEDS = (1, 2, 3, 4, 5)


def sc_command(alg: str, seed: int, evaluations: int | None) -> str:
    cmd = SC_BASE.format(alg=alg, seed=seed)
    return cmd if evaluations is None else f"{cmd} --evaluations {evaluations}"


SC_COMMANDS = tuple(sc_command(a, seed, e) for _, a, e in SC_ROWS for seed in SC_SEEDS)


STUDY_ARGS = "--cases 1 2 3 --algorithms fa cs hcsfa nsga2 --seeds 30 --evaluations 25025"
STUDIES = {
    "study": f"fourbar study {STUDY_ARGS} --out results/study",
    "study-balanced": f"fourbar study {STUDY_ARGS} --balanced --out results/study-balanced",
}

# ---------------------------------------------------------------------------------------------
# Running a command


def _parse(command: str):
    from fourbar.cli.parser import build_parser

    words = shlex.split(command)
    assert words[0] == "fourbar", command
    if "--out" not in words:  # a quoted command may leave it out; nothing is written here
        words += ["--out", "unused"]
    return build_parser().parse_args(words[1:])


def run_command(command: str) -> dict:
    """One ``fourbar optimize`` command, run as the CLI runs it (no files): what the docs quote."""
    from fourbar.cli.common import _mechanism_from_args
    from fourbar.experiments.run import run_optimization

    args = _parse(command)
    assert args.command == "optimize", command
    mech = _mechanism_from_args(args)
    if args.counterweights or args.counter_rotor:
        import dataclasses

        from fourbar.balancing.counterweights.run import run_counterweights
        from fourbar.balancing.counterweights.spec import counterweight_spec
        from fourbar.counter_rotor import CounterRotor

        spec = counterweight_spec(mech)
        if not args.counterweights:  # the rotor alone
            spec = dataclasses.replace(spec, links=())
        rotor = CounterRotor() if args.counter_rotor else None
        with tempfile.TemporaryDirectory() as tmp:
            r = run_counterweights(mech, args.case, balanced=args.balanced, spec=spec, out=Path(tmp), rotor=rotor)
        out = {
            "reduction_percent": {n: r["reduction_percent"][n] for n in r["objective_names"]},
            "smallest_percent": r["certificate"]["design_percent"],
            "ideal_limit_percent": r["certificate"]["ideal_limit_percent"],
        }
        if rotor is not None:
            out["rotor_inertia"] = r["counter_rotor"]["parts"]["inertia"]
        return out
    r = run_optimization(
        mech,
        args.case,
        args.algorithm,
        args.seed,
        iterations=args.iterations,
        evaluations=args.evaluations,
        out=None,
        quiet=True,
        figures=False,
        balanced=args.balanced,
        archive_cap=args.archive_cap,
    )
    red = {n: float(r["reduction_percent"][n]) for n in r["objective_names"]}
    cert = r.get("certificate") or {}
    return {
        "evaluations": int(r["evaluations"]),
        "reduction_percent": red,
        "smallest_percent": min(red.values()),
        "balanced_reduction_percent": float(r["balanced_reduction_percent"]),
        "certificate_bound_percent": cert.get("bound_percent"),
        "certificate_gap_points": cert.get("gap_points"),
        "lengths": [float(r["design"][n]) for n in ("L1", "L2", "L3", "L4") if n in r["design"]],
    }


def run_study(name: str, workers: int) -> None:
    """``fourbar study ...`` into results/quoted/NAME (resumes), then its CSVs into docs/quoted/NAME/."""
    words = shlex.split(STUDIES[name])
    out_at = words.index("--out")
    out = STUDY_OUT / name
    argv = words[1:out_at] + ["--out", str(out), "--workers", str(workers), "--quiet"] + words[out_at + 2 :]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(CHECKOUT), str(ROOT), os.environ.get("PYTHONPATH", "")])}
    print(f"running {STUDIES[name]} (into {out}, {workers} worker(s))", flush=True)
    subprocess.run([sys.executable, "-m", "fourbar.cli", *argv], check=True, env=env, cwd=ROOT)
    (DATA / name).mkdir(parents=True, exist_ok=True)
    for f in ("summary.csv", "tests.csv"):
        (DATA / name / f).write_text((out / f).read_text())
    (DATA / name / "runs.csv").write_text(runs_csv(out))


def runs_csv(out: Path) -> str:
    """Each run's best balanced reduction (its archive's) and whether its archive was pruned to
    the cap, from a study folder's run files."""
    from fourbar import load_result

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(["case", "algorithm", "seed", "evaluations", "best balanced reduction %", "pruned"])
    rows = []
    for f in (out / "runs").glob("case*/*/seed*.json"):
        r = load_result(f, arrays=False)
        rows.append(
            (
                int(r["case"]),
                r["algorithm"],
                int(r["seed"]),
                int(r["evaluations"]),
                repr(float(r["balanced_reduction_percent"])),
                bool(r["archive_info"]["pruned"]),
            )
        )
    writer.writerows(sorted(rows))
    return buffer.getvalue()


# ---------------------------------------------------------------------------------------------
# Stored results


def load_runs() -> dict:
    return json.loads(RUNS_FILE.read_text()) if RUNS_FILE.exists() else {}


def save_runs(runs: dict) -> None:
    DATA.mkdir(parents=True, exist_ok=True)
    RUNS_FILE.write_text(json.dumps(dict(sorted(runs.items())), indent=1) + "\n")


@dataclass
class Study:
    summary: dict  # (case, algorithm, metric) -> (q25, median, q75)
    tests: list  # rows of tests.csv as dicts
    runs: list  # rows of runs.csv as dicts: each run's best balanced reduction


def load_study(name: str) -> Study:
    folder = DATA / name
    summary = {}
    for row in csv.DictReader(io.StringIO((folder / "summary.csv").read_text())):
        key = (int(row["case"]), row["algorithm"], row["metric"])
        summary[key] = tuple(float(row[k]) for k in ("q25", "median", "q75"))
    tests = list(csv.DictReader(io.StringIO((folder / "tests.csv").read_text())))
    runs = list(csv.DictReader(io.StringIO((folder / "runs.csv").read_text())))
    return Study(summary, tests, runs)


class Sources:
    """What the blocks render from: the stored runs (or fresh ones) and the studies."""

    def __init__(self, runs: dict):
        self.runs = runs
        self._studies: dict = {}

    def run(self, command: str) -> dict:
        if command not in self.runs:
            raise KeyError(f"no stored result of `{command}`: run `python tools/quoted_numbers.py write --all`")
        return self.runs[command]

    def study(self, name: str) -> Study:
        if name not in self._studies:
            self._studies[name] = load_study(name)
        return self._studies[name]


# ---------------------------------------------------------------------------------------------
# Formatting


def pct(x: float, digits: int = 3) -> str:
    return f"{x:.{digits}f} %"


def count(n: int) -> str:
    return f"{n:,}".replace(",", " ")


def pval(p: float) -> str:
    """A Holm-adjusted p as the docs write it: 1, 0.04, 0.0062, 1e-9."""
    if p >= 0.9995:
        return "1"
    if p < 1e-4:
        return f"{p:.0e}".replace("e-0", "e-")
    return f"{p:.2g}"


ALGS = {"fa": "FA", "cs": "CS", "hcsfa": "H-CS-FA", "nsga2": "NSGA-II"}
HV, BB, SR = "hypervolume", "best balanced reduction %", "smallest reduction of the reported design %"
MEASURE_WORDS = {HV: "hypervolume", BB: "best balanced reduction", SR: "smallest reduction of the reported design"}


def _cases_words(cases: list[int]) -> str:
    if len(cases) == 1:
        return f"Case {cases[0]}"
    return "Cases " + ", ".join(map(str, cases[:-1])) + f" and {cases[-1]}"


def _tests(study: Study, other: str, metric: str) -> list[dict]:
    return sorted(
        (t for t in study.tests if t["algorithm"] == "hcsfa" and t["other"] == other and t["metric"] == metric),
        key=lambda t: int(t["case"]),
    )


def _significant(t: dict) -> bool:
    return t["significant"].strip().lower() == "true"


def _better(t: dict) -> bool:
    return float(t["a12"]) > 0.5


# ---------------------------------------------------------------------------------------------
# The blocks (name -> renderer, and the commands it quotes)


NUMBER_WORDS = "none one two three four five six seven eight nine ten eleven twelve".split()


def words(n: int) -> str:
    return NUMBER_WORDS[n] if 0 <= n < len(NUMBER_WORDS) else str(n)


def over_budgets(results: list[dict], digits: int = 3) -> str:
    """'99.005 % at 25 025 and 99.111 % from 50 025 to 399 975 evaluations': equal values (as
    printed) over consecutive budgets said once."""
    groups: list[list] = []
    for r in results:
        v = pct(r["smallest_percent"], digits)
        if groups and groups[-1][0] == v:
            groups[-1][2] = r["evaluations"]
        else:
            groups.append([v, r["evaluations"], r["evaluations"]])
    parts = [f"{v} at {count(a)}" if a == b else f"{v} from {count(a)} to {count(b)}" for v, a, b in groups]
    return (", ".join(parts[:-1]) + " and " + parts[-1] if len(parts) > 1 else parts[0]) + " evaluations"


def hcsfa_budget_sentence(s: Sources) -> str:
    """The balanced H-CS-FA Case 3 claim of seed 1 over the budgets, as a clause."""
    return "H-CS-FA (seed 1, Case 3) reaches " + over_budgets([s.run(c) for c in HCSFA_C3.values()])


def block_study_summary(s: Sources) -> str:
    st = s.study("study")
    best_everywhere = all(
        st.summary[(c, "nsga2", m)][1] == max(st.summary[(c, a, m)][1] for a in ALGS)
        for c in (1, 2, 3)
        for m in (HV, BB)
    )
    above = [t for m in (HV, BB) for t in _tests(st, "nsga2", m)]
    nsga_all = all(_significant(t) and not _better(t) for t in above)
    cs_same = not any(_significant(t) for m in (HV, BB) for t in _tests(st, "cs", m))
    fa = [t for m in (HV, BB, SR) for t in _tests(st, "fa", m)]
    fa_wins = sum(_significant(t) and _better(t) for t in fa)
    fa_losses = sum(_significant(t) and not _better(t) for t in fa)
    if not (best_everywhere and nsga_all and cs_same and fa_losses == 0):
        raise ClaimChanged("study-summary: the study no longer says what the sentence says; rewrite its renderer")
    cs150 = s.run(CS_C3[150025])
    return (
        "What the study found on B1 (30 seeds, 25 025 evaluations each; `" + STUDIES["study"] + "`):\n"
        "NSGA-II has the highest median hypervolume and best balanced reduction in all three cases,\n"
        "significantly above H-CS-FA; H-CS-FA is not distinguishable from CS on those\n"
        f"measures in any case, and beats FA in {words(fa_wins)} of {words(len(fa))} comparisons. "
        f"In the balanced mode {hcsfa_budget_sentence(s)}\n"
        f"(`{C3_BAL} --algorithm hcsfa --evaluations N`), where CS reaches "
        f"{pct(cs150['smallest_percent'])} at {count(cs150['evaluations'])}."
    )


def _convex_sentence(s: Sources, lead: str, link: str = "") -> str:
    c3, c1 = s.run(CONVEX_C3), s.run(CONVEX_C1)
    cs150, h1 = s.run(CS_C3[150025]), s.run(HCSFA_C1)
    gaps = [abs(r["certificate_gap_points"]) for r in (c3, c1)]
    gap = (
        "each with a certificate gap of 0"
        if max(gaps) < 5e-4
        else f"certificate gaps {gaps[0]:.3f} and {gaps[1]:.3f} points"
    )
    return (
        f"{lead} reaches {pct(c3['smallest_percent'])} in balanced Case 3\n"
        f"(every one of F_shx, F_shy, M_sh reduced by at least that) with {c3['evaluations']} inner solves, and\n"
        f"{pct(c1['smallest_percent'])} in balanced Case 1 with {c1['evaluations']}, {gap}\n"
        f"(`{CONVEX_C3}`, `--case 1`); the best of the\n"
        f"metaheuristics is CS with {pct(cs150['smallest_percent'])} after {count(cs150['evaluations'])} evaluations (Case 3) and H-CS-FA with\n"
        f"{pct(h1['smallest_percent'], 4)} (Case 1, {count(h1['evaluations'])} evaluations, `{C1_BAL}`){link}."
    )


def block_convex_readme(s: Sources) -> str:
    return _convex_sentence(
        s, "`--algorithm convex` on B1 (bounds b1, seed 1)", " ([`docs/balancing.md`](docs/balancing.md))"
    )


def block_convex_balancing(s: Sources) -> str:
    return _convex_sentence(s, "On B1 (bounds b1, seed 1) it")


def block_counterweights_readme(s: Sources) -> str:
    r = s.run(COUNTERWEIGHTS_C3)
    return (
        f"Counterweights (discs on arms) on B1's real links cut the shaking force and moment together by {pct(r['smallest_percent'], 1)}\n"
        f"({pct(r['ideal_limit_percent'], 1)} with ideal point masses; `{COUNTERWEIGHTS_C3}`) "
        "([`docs/counterweights.md`](docs/counterweights.md))."
    )


def block_counter_rotor_readme(s: Sources) -> str:
    r, cw = s.run(COUNTER_ROTOR_C3), s.run(COUNTERWEIGHTS_C3)
    return (
        f"A counter-rotor geared to the rocker (k = -1, J_r at most 0.1 kg m^2; it takes {r['rotor_inertia']:.3f}) with\n"
        f"the same counterweights lifts that to {pct(r['smallest_percent'], 1)} (from {pct(cw['smallest_percent'], 1)}; "
        f"`{COUNTER_ROTOR_C3}`); with more room for\n"
        "counterweights the shaking force and moment vanish together "
        "([`docs/counterweights.md`](docs/counterweights.md#a-counter-rotor))."
    )


def block_figure_b1(s: Sources) -> str:
    r = s.run(CS_C3_25K)
    red = r["reduction_percent"]
    return (
        f"B1 and its Case 3 balanced design (CS, {count(r['evaluations'])} evaluations, seed 1: F_shx, F_shy and\n"
        f"M_sh reduced by {red['F_shx']:.2f}, {red['F_shy']:.2f} and {pct(red['M_sh'], 2)}; `{CS_C3_25K}`, then\n"
        "`fourbar draw runs/c3-bal/result.json --angle 60`),\n"
        "and a revolution of B1 with its shaking force at O1 (`fourbar draw --animate b1.gif`):"
    )


def block_figure_b2(s: Sources) -> str:
    r = s.run(B2_CONVEX)
    red = r["reduction_percent"]
    same = max(red.values()) - min(red.values()) < 0.05
    what = (
        f"F_shx, F_shy, M_sh each\nreduced by {pct(r['smallest_percent'], 1)}"
        if same
        else f"F_shx, F_shy, M_sh reduced by\n{red['F_shx']:.1f}, {red['F_shy']:.1f}, {pct(red['M_sh'], 1)}"
    )
    return (
        f"B2 and its certified Case 3 balanced design (`{B2_CONVEX}`: {what}), one revolution with the shaking force at O1 to the original's\n"
        "scale (`fourbar draw runs/sc-c3/result.json --animate b2.gif --frames 36`):"
    )


def _median_iqr(q: tuple, digits: int, bold: bool = False) -> str:
    med = f"{q[1]:.{digits}f}"
    return f"{'**' + med + '**' if bold else med} [{q[0]:.{digits}f}, {q[2]:.{digits}f}]"


def block_study_table(s: Sources) -> str:
    st = s.study("study")
    lines = ["| case | measure | FA | CS | H-CS-FA | NSGA-II |", "|---|---|---|---|---|---|"]
    for c in (1, 2, 3):
        for m, digits in ((HV, 3 if c < 3 else 4), (BB, 2)):
            best = max(st.summary[(c, a, m)][1] for a in ALGS)
            cells = [_median_iqr(st.summary[(c, a, m)], digits, st.summary[(c, a, m)][1] == best) for a in ALGS]
            lines.append(f"| {c} | {m} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _p_list(ts: list[dict]) -> str:
    return ", ".join(pval(float(t["p_holm"])) for t in ts)


def block_study_tests(s: Sources) -> str:
    st = s.study("study")
    out = []
    nsga = [t for m in (HV, BB, SR) for t in _tests(st, "nsga2", m)]
    if all(_significant(t) and not _better(t) for t in nsga):
        ps = sorted(float(t["p_holm"]) for t in nsga)
        out.append(
            "* **NSGA-II wins everywhere** on the Pareto measures: highest median hypervolume\n"
            "  and best balanced reduction in all three cases, significantly above H-CS-FA in\n"
            f"  all {words(len(nsga))} (case × {{hypervolume, best balanced reduction, smallest reduction of the\n"
            f"  reported design}}) comparisons (p_Holm from {pval(ps[0])} to {pval(ps[-1])})."
        )
    else:
        raise ClaimChanged("study-tests: NSGA-II no longer beats H-CS-FA in every comparison; rewrite the renderer")
    for other in ("cs", "fa"):
        pieces = []
        for m in (HV, BB, SR):
            ts = _tests(st, other, m)
            for better in (True, False):
                sig = [t for t in ts if _significant(t) and _better(t) == better]
                if sig:
                    word = "better" if better else "worse"
                    cases = [int(t["case"]) for t in sig]
                    pieces.append(f"{word} {MEASURE_WORDS[m]} in {_cases_words(cases)} (p_Holm = {_p_list(sig)})")
        name = ALGS[other]
        if pieces:
            out.append(f"* **H-CS-FA vs {name}**: " + "; ".join(pieces) + "; otherwise not distinguishable.")
        else:
            out.append(f"* **H-CS-FA vs {name}: no significant difference** on any of the three measures in any case.")
    return "\n".join(out)


def block_study_balanced(s: Sources) -> str:
    st = s.study("study-balanced")
    n = len(s.study("study-balanced").runs)
    lines = [
        f"`{STUDIES['study-balanced']}` ({n} runs; median [IQR] over the seeds, p from two-sided",
        "Mann–Whitney U of H-CS-FA against the method, Holm-adjusted over the tests of the case):",
        "",
        "| case | best balanced reduction % | FA | CS | H-CS-FA | NSGA-II (GA) |",
        "|---|---|---|---|---|---|",
    ]
    for c in (1, 2, 3):
        best = max(st.summary[(c, a, BB)][1] for a in ALGS)
        cells = []
        for a in ALGS:
            q = st.summary[(c, a, BB)]
            cells.append(_median_iqr(q, 3 if q[1] > 70 and c < 3 else 2, q[1] == best))
        lines.append(f"| {c} | median [IQR] | " + " | ".join(cells) + " |")
    lines.append("")
    for c in (1, 2, 3):
        meds = {a: st.summary[(c, a, BB)][1] for a in ALGS}
        top = max(meds, key=meds.get)
        said = []
        for other in ("fa", "cs", "nsga2"):
            t = next(t for t in _tests(st, other, BB) if int(t["case"]) == c)
            p = pval(float(t["p_holm"]))
            if _significant(t):
                said.append(f"{'better' if _better(t) else 'worse'} than {ALGS[other]} (p_Holm = {p})")
            else:
                said.append(f"not distinguishable from {ALGS[other]} (p_Holm = {p})")
        near = [a for a in ALGS if meds[top] - meds[a] < 0.1]
        spread = max(meds[a] for a in near) - min(meds[a] for a in near)
        tail = ""
        if len(near) > 1:
            tail = f"; the medians of {', '.join(ALGS[a] for a in near)} lie within {spread:.3f} percentage points"
            if c == 1:
                tail += (
                    f" of each other, below the convex search's certified {pct(s.run(CONVEX_C1)['smallest_percent'])}"
                    " (the differences are real but of no engineering consequence)"
                )
        head = (
            "H-CS-FA has the best median and is " if top == "hcsfa" else f"{ALGS[top]} has the best median; H-CS-FA is "
        )
        lines.append(f"* Case {c}: {head}" + ", ".join(said) + tail + ".")
    return "\n".join(lines)


def block_budget(s: Sources) -> str:
    h = [s.run(HCSFA_C3[n]) for n in HCSFA_C3]
    fa, ga = s.run(FA_C3_400K), s.run(NSGA2_C3_400K)
    cs125, cs150 = s.run(CS_C3[125025]), s.run(CS_C3[150025])
    r = cs150["reduction_percent"]
    reach = [f"{count(x['evaluations'])}" for x in h if x["smallest_percent"] >= 99.0]
    hsay = over_budgets(h)
    return (
        "* Reaching ≥ 99 % on F_shx, F_shy and M_sh together (seed 1, "
        f"`{C3_BAL} --algorithm ALG --evaluations N`): H-CS-FA gives\n"
        f"  {hsay}"
        + (f" (≥ 99 % from {reach[0]} on)" if reach else " (never 99 %)")
        + f"; FA {pct(fa['smallest_percent'], 1)} at {count(fa['evaluations'])};\n"
        f"  NSGA-II {pct(ga['smallest_percent'], 2)} at {count(ga['evaluations'])}. "
        f"CS gives {r['F_shx']:.3f} / {r['F_shy']:.3f} / {pct(r['M_sh'])} at {count(cs150['evaluations'])} evaluations\n"
        f"  ({count(cs125['evaluations'])} gives {pct(cs125['smallest_percent'], 2)}): "
        f"`{CS_C3[150025]}`."
    )


def block_case1(s: Sources) -> str:
    h, h5 = s.run(HCSFA_C1), s.run(HCSFA_C1_5K)
    return (
        f"* All 8 reactions ≥ 70 % together: `{C1_BAL}`\n"
        f"  (H-CS-FA, {count(h['evaluations'])} evaluations) gives {pct(h['smallest_percent'], 4)} (min over the 8; "
        f"{pct(h5['smallest_percent'], 2)} already at\n"
        f"  {count(h5['evaluations'])} evaluations, `--evaluations 5025`)."
    )


def block_balancing_other(s: Sources) -> str:
    cs3, h3 = s.run(CS_C3[150025]), s.run(HCSFA_C3[25025])
    cs1, cv1 = s.run(CS_C1_150K), s.run(CONVEX_C1)
    h1, cs1s, ga1 = s.run(HCSFA_C1), s.run(CS_C1_25K), s.run(NSGA2_C1_50K)
    w1, w3, csw = s.run(CONVEX_WIDE[1]), s.run(CONVEX_WIDE[3]), s.run(CS_WIDE_C3)
    same_corner = len(cs1["lengths"]) == 4 and all(
        math.isclose(a, b, rel_tol=1e-9) for a, b in zip(cs1["lengths"], cv1["lengths"])
    )
    gap1 = abs(cs1["certificate_gap_points"])
    return (
        f"Other algorithms (`{C3_BAL} --algorithm A --evaluations N`, `--case 1`, bounds\n"
        f"b1): Case 3, CS at {count(cs3['evaluations'])} evaluations {pct(cs3['smallest_percent'])} (its certificate: "
        f"B = {pct(cs3['certificate_bound_percent'])} at its\n"
        f"lengths, {cs3['certificate_gap_points']:.3f} points below), H-CS-FA {pct(h3['smallest_percent'])} "
        f"({count(h3['evaluations'])}); Case 1, CS at {count(cs1['evaluations'])}\n"
        f"evaluations {cs1['smallest_percent']:.6f} %"
        + (" at the convex search's corner" if same_corner else "")
        + (" (certificate gap 0: CS found the optimum there too)" if gap1 < 5e-4 else f" (certificate gap {gap1:.3f})")
        + f", the convex search {cv1['smallest_percent']:.6f} %, H-CS-FA "
        f"{pct(h1['smallest_percent'], 6)}, CS {pct(cs1s['smallest_percent'], 3)} ({count(cs1s['evaluations'])}), "
        f"NSGA-II {pct(ga1['smallest_percent'], 3)} ({count(ga1['evaluations'])}). Bounds b1-wide (`--bounds b1-wide`):\n"
        f"Case 1 {pct(w1['smallest_percent'])} ({w1['evaluations']} solves), Case 3 {pct(w3['smallest_percent'])} "
        f"({w3['evaluations']} solves;\n"
        f"CS at {count(csw['evaluations'])}: {pct(csw['smallest_percent'])}), part of the length box unassemblable."
    )


def block_study_archive_best(s: Sources) -> str:
    runs = s.study("study").runs
    best = {c: max((r for r in runs if int(r["case"]) == c), key=lambda r: float(r[BB])) for c in (1, 3)}
    over99 = [r for r in runs if int(r["case"]) == 3 and float(r[BB]) >= 99.0]
    over70 = [r for r in runs if int(r["case"]) == 1 and float(r[BB]) >= 70.0]
    b3, b1 = best[3], best[1]
    first = (
        f"No multi-objective run of the study got to 99 % in Case 3 (best archive: {pct(float(b3[BB]), 2)}, "
        f"{ALGS[b3['algorithm']]} seed {b3['seed']})"
        if not over99
        else f"{len(over99)} multi-objective run(s) of the study got to 99 % in Case 3"
    )
    names = "; ".join(f"{ALGS[r['algorithm']]} seed {r['seed']}: {pct(float(r[BB]), 2)}" for r in over70)
    n = len(over70)
    return (
        f"* {first}; in Case 1 {words(n)} run{'' if n == 1 else 's'} of {len(runs)} "
        f"({names or 'best: ' + pct(float(b1[BB]), 2)}) had a design with all 8 reactions ≥ 70 % in "
        f"{'its archive' if n == 1 else 'their archives'} (`{STUDIES['study']}`)."
    )


def block_slider_crank(s: Sources) -> str:
    import statistics

    lines = [
        f"`{SC_BASE.format(alg='A', seed='S')} [--evaluations E] --out DIR`, seeds 1-5:",
        "smallest reduction of F_shx, F_shy, M_sh (median [min, max]) and the certificate's gap.",
        "",
        "| algorithm | evaluations | smallest reduction % | gap, points (median) |",
        "|---|---|---|---|",
    ]
    for label, alg, evaluations in SC_ROWS:
        runs = [s.run(sc_command(alg, seed, evaluations)) for seed in SC_SEEDS]
        used = sorted(r["evaluations"] for r in runs)
        ev = count(used[0]) if used[0] == used[-1] else f"{used[0]}-{used[-1]} (median {statistics.median(used):g})"
        red = [r["smallest_percent"] for r in runs]
        digits = 3 if min(red) > 50 else 2
        cell = f"{statistics.median(red):.{digits}f} [{min(red):.{digits}f}, {max(red):.{digits}f}]"
        gap = statistics.median(abs(r["certificate_gap_points"]) for r in runs)
        lines.append(
            f"| {label} | {ev} | {cell} | {gap:.1f} |" if gap >= 10 else f"| {label} | {ev} | {cell} | {gap:.3f} |"
        )
    return "\n".join(lines)


def block_study_archives(s: Sources) -> str:
    runs = s.study("study").runs
    pruned = {
        (c, a): sum(r["pruned"] == "True" for r in runs if int(r["case"]) == c and r["algorithm"] == a)
        for c in (1, 2, 3)
        for a in ALGS
    }
    n = {(c, a): sum(1 for r in runs if int(r["case"]) == c and r["algorithm"] == a) for c in (1, 2, 3) for a in ALGS}
    each = "; ".join(f"Case {c}: " + ", ".join(f"{ALGS[a]} {pruned[(c, a)]}" for a in ALGS) for c in (1, 2, 3))
    runs_per = sorted(set(n.values()))
    return (
        f"* Archives pruned to the cap of 2000 (runs of {'/'.join(map(str, runs_per))} per algorithm and case): {each}."
    )


class ClaimChanged(RuntimeError):
    """The results no longer support the wording of a block: its renderer must be rewritten."""


@dataclass
class Block:
    render: Callable[[Sources], str]
    commands: tuple  # the optimize commands it quotes
    studies: tuple = ()


BLOCKS = {
    "figure-b1": Block(block_figure_b1, (CS_C3_25K,)),
    "figure-b2": Block(block_figure_b2, (B2_CONVEX,)),
    "study-summary": Block(block_study_summary, (*HCSFA_C3.values(), CS_C3[150025]), ("study",)),
    "convex-b1": Block(block_convex_readme, (CONVEX_C3, CONVEX_C1, CS_C3[150025], HCSFA_C1)),
    "convex-b1-balancing": Block(block_convex_balancing, (CONVEX_C3, CONVEX_C1, CS_C3[150025], HCSFA_C1)),
    "counterweights-b1": Block(block_counterweights_readme, (COUNTERWEIGHTS_C3,)),
    "counter-rotor-b1": Block(block_counter_rotor_readme, (COUNTER_ROTOR_C3, COUNTERWEIGHTS_C3)),
    "study-table": Block(block_study_table, (), ("study",)),
    "study-tests": Block(block_study_tests, (), ("study",)),
    "study-balanced": Block(block_study_balanced, (CONVEX_C1,), ("study-balanced",)),
    "budget-c3": Block(block_budget, (*HCSFA_C3.values(), FA_C3_400K, NSGA2_C3_400K, *CS_C3.values())),
    "case1-hcsfa": Block(block_case1, (HCSFA_C1, HCSFA_C1_5K)),
    "study-archive-best": Block(block_study_archive_best, (), ("study",)),
    "slider-crank-comparison": Block(block_slider_crank, SC_COMMANDS),
    "study-archives": Block(block_study_archives, (), ("study",)),
    "balancing-other": Block(
        block_balancing_other,
        (
            CS_C3[150025],
            HCSFA_C3[25025],
            CS_C1_150K,
            CONVEX_C1,
            HCSFA_C1,
            CS_C1_25K,
            NSGA2_C1_50K,
            *CONVEX_WIDE.values(),
            CS_WIDE_C3,
        ),
    ),
}

ALL_COMMANDS = tuple(dict.fromkeys(c for b in BLOCKS.values() for c in b.commands))
# cheap: every single run but those of 400 000 evaluations (about a minute in all; the whole
# of ALL_COMMANDS about a minute and a half, the two studies about 15 minutes with one worker)
LONG = (HCSFA_C3[400000], FA_C3_400K, NSGA2_C3_400K)
CHEAP = tuple(c for c in ALL_COMMANDS if c not in LONG)

# ---------------------------------------------------------------------------------------------
# The markdown

OPEN = re.compile(r"^<!-- quoted:([a-z0-9-]+)(?::[^>]*)? -->$")


def markdown_files(root: Path = ROOT) -> list[Path]:
    return [root / "README.md", *sorted((root / "docs").glob("*.md"))]


def open_marker(name: str) -> str:
    return f"<!-- quoted:{name}: python tools/quoted_numbers.py write {name} -->"


def close_marker(name: str) -> str:
    return f"<!-- /quoted:{name} -->"


@dataclass
class Found:
    path: Path
    name: str
    start: int  # index of the opening marker's line
    end: int  # index of the closing marker's line
    text: str


def find_blocks(text: str, path: Path) -> list[Found]:
    """The marked blocks of a markdown text; a marker without its pair is an error."""
    lines = text.split("\n")
    found, i = [], 0
    while i < len(lines):
        m = OPEN.match(lines[i])
        if m is None:
            if lines[i].startswith("<!-- /quoted:") or lines[i].startswith("<!-- quoted:"):
                raise SyntaxError(f"{path}:{i + 1}: a quoted marker out of place: {lines[i]}")
            i += 1
            continue
        name = m.group(1)
        try:
            j = lines.index(close_marker(name), i + 1)
        except ValueError:
            raise SyntaxError(f"{path}:{i + 1}: quoted:{name} has no closing {close_marker(name)}") from None
        if any(OPEN.match(x) for x in lines[i + 1 : j]):
            raise SyntaxError(f"{path}:{i + 1}: quoted:{name} holds another block")
        found.append(Found(path, name, i, j, "\n".join(lines[i + 1 : j])))
        i = j + 1
    return found


WIDTH = 90


# a line of a paragraph must not start like a list item, a heading, a quote, a rule or a table row
_STARTS_A_BLOCK = re.compile(r"^\s*([-+*](\s|$)|[>#|]|[-=_*]+\s*$|\d+[.)](\s|$))")
# spaces a line must not break at: inside "150 025" and before "%"
_KEEP = re.compile(r"(?<=\d) (?=\d{3}\b)|(?<=\d) (?=%)")


def fill(unit: str) -> str:
    """One paragraph or bullet filled to at most WIDTH columns, no line starting a new block."""
    bullet = unit.startswith("* ")
    kept = _KEEP.sub("\x00", unit)
    for width in range(WIDTH, WIDTH - 20, -1):
        lines = textwrap.wrap(
            kept, width, subsequent_indent="  " if bullet else "", break_long_words=False, break_on_hyphens=False
        )
        if not any(_STARTS_A_BLOCK.match(line) for line in lines[1:]):
            return "\n".join(lines).replace("\x00", " ")
    raise ValueError(f"cannot fill without a line that starts a markdown block: {unit}")


def wrap(text: str) -> str:
    """Paragraphs and bullets filled (:func:`fill`; a bullet's lines indented by two); table
    rows and blank lines as they are."""
    units: list[str] = []
    out: list[str] = []

    def flush():
        out.extend(fill(u) for u in units)
        units.clear()

    for line in text.split("\n"):
        if not line.strip() or line.startswith("|"):
            flush()
            out.append(line)
        elif line.startswith("* ") or not units:
            flush()
            units.append(line.strip())
        else:
            units[-1] += " " + line.strip()
    flush()
    return "\n".join(out)


def render_all(sources: Sources, names=None) -> dict:
    return {n: wrap(BLOCKS[n].render(sources)) for n in (names or BLOCKS)}


def rewrite(rendered: dict, root: Path = ROOT) -> list[Path]:
    changed = []
    for path in markdown_files(root):
        text = path.read_text()
        blocks = find_blocks(text, path)
        if not blocks:
            continue
        lines = text.split("\n")
        for b in reversed(blocks):
            if b.name in rendered:
                lines[b.start : b.end + 1] = [open_marker(b.name), *rendered[b.name].split("\n"), close_marker(b.name)]
        new = "\n".join(lines)
        if new != text:
            path.write_text(new)
            changed.append(path)
    return changed


def compare(rendered: dict, root: Path = ROOT) -> list[str]:
    """Every difference between the markdown's blocks and ``rendered`` (empty: they agree)."""
    problems, seen = [], set()
    for path in markdown_files(root):
        for b in find_blocks(path.read_text(), path):
            where = f"{path.relative_to(root)}:{b.start + 1}"
            if b.name not in BLOCKS:
                problems.append(f"{where}: unknown block quoted:{b.name}")
                continue
            seen.add(b.name)
            want = rendered[b.name]
            if b.text != want:
                diff = difflib.unified_diff(
                    b.text.split("\n"), want.split("\n"), "markdown", "results", lineterm="", n=0
                )
                problems.append(f"{where}: quoted:{b.name} is not what its results give:\n" + "\n".join(diff))
    for name in sorted(set(BLOCKS) - seen):
        problems.append(f"block quoted:{name} is in no markdown file")
    return problems


# ---------------------------------------------------------------------------------------------
# Commands


def same_result(a: dict, b: dict, rel: float = 1e-7) -> bool:
    """Equal to ``rel`` (the metaheuristics' runs are bit-identical; a cone solver's last
    digits may move with the BLAS), differences of about 0 (certificate gaps) to 1e-6."""
    if a.keys() != b.keys():
        return False
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, dict):
            if not isinstance(y, dict) or not same_result(x, y, rel):
                return False
        elif isinstance(x, list):
            if (
                not isinstance(y, list)
                or len(x) != len(y)
                or any(not math.isclose(p, q, rel_tol=rel) for p, q in zip(x, y))
            ):
                return False
        elif isinstance(x, float) and isinstance(y, (int, float)):
            if not math.isclose(x, y, rel_tol=rel, abs_tol=1e-6):
                return False
        elif x != y:
            return False
    return True


def run_many(commands, runs: dict, save: bool = False) -> dict:
    """``runs`` with the results of ``commands`` run now (stored after each with ``save``)."""
    runs = dict(runs)
    for cmd in commands:
        t = time.perf_counter()
        runs[cmd] = run_command(cmd)
        print(f"  {time.perf_counter() - t:6.1f} s  {cmd}: {runs[cmd]['smallest_percent']:.4f} %", flush=True)
        if save:
            save_runs(runs)
    return runs


def cmd_write(args) -> int:
    runs = load_runs()
    if args.all:
        names = list(BLOCKS)
        commands = ALL_COMMANDS
        for study in STUDIES:
            if not args.skip_studies:
                run_study(study, args.workers)
    elif args.blocks:
        unknown = set(args.blocks) - set(BLOCKS)
        if unknown:
            print(f"unknown blocks: {', '.join(sorted(unknown))}", file=sys.stderr)
            return 2
        names = args.blocks
        commands = tuple(dict.fromkeys(c for n in names for c in BLOCKS[n].commands))
        for study in dict.fromkeys(s for n in names for s in BLOCKS[n].studies):
            run_study(study, args.workers)
    else:
        names, commands = list(BLOCKS), CHEAP
    runs = run_many(commands, runs, save=True)
    for path in rewrite(render_all(Sources(runs))):
        print(f"rewrote {path.relative_to(ROOT)}")
    return 0


def cmd_render(args) -> int:
    for path in rewrite(render_all(Sources(load_runs()))):
        print(f"rewrote {path.relative_to(ROOT)}")
    return 0


def cmd_check(args) -> int:
    stored = load_runs()
    problems = []
    missing = [c for c in ALL_COMMANDS if c not in stored]
    problems += [f"docs/quoted/runs.json has no result of `{c}`" for c in missing]
    extra = [c for c in stored if c not in ALL_COMMANDS]
    problems += [f"docs/quoted/runs.json holds `{c}`, which no block quotes" for c in extra]
    runs = dict(stored)
    if args.cheap:
        t0 = time.perf_counter()
        print(f"re-running the {len(CHEAP)} cheap commands", flush=True)
        fresh = run_many(CHEAP, {})  # never stored: compared only
        for cmd, r in fresh.items():
            if cmd in stored and not same_result(r, stored[cmd]):
                problems.append(
                    f"`{cmd}` now gives {json.dumps(r)}; docs/quoted/runs.json holds {json.dumps(stored[cmd])}"
                )
        runs.update(fresh)
        print(f"re-ran in {time.perf_counter() - t0:.0f} s")
    if not missing:
        try:
            problems += compare(render_all(Sources(runs)))
        except ClaimChanged as e:
            problems.append(str(e))
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(
            f"quoted numbers: {len(problems)} problem(s); `python tools/quoted_numbers.py write` (cheap) or "
            "`write --all` regenerates them",
            file=sys.stderr,
        )
        return 1
    print(
        f"quoted numbers: {len(BLOCKS)} blocks agree with their results"
        + (" (cheap runs re-run)" if args.cheap else "")
    )
    return 0


def cmd_list(args) -> int:
    where = {}
    for path in markdown_files():
        for b in find_blocks(path.read_text(), path):
            where.setdefault(b.name, []).append(f"{path.relative_to(ROOT)}:{b.start + 1}")
    for name, b in BLOCKS.items():
        print(f"{name}: {', '.join(where.get(name, ['(nowhere)']))}")
        for s in b.studies:
            print(f"    expensive  {STUDIES[s]}")
        for c in b.commands:
            print(f"    {'cheap    ' if c in CHEAP else 'expensive'}  {c}")
    return 0


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = p.add_subparsers(dest="action", required=True)
    w = sub.add_parser("write", help="re-run and rewrite (the cheap claims, the named blocks, or --all)")
    w.add_argument("blocks", nargs="*")
    w.add_argument("--all", action="store_true", help="every claim, the studies and long runs included")
    w.add_argument("--workers", type=int, default=1, help="the studies' Dask workers (default 1)")
    w.add_argument("--skip-studies", action="store_true", help="with --all: keep the stored studies")
    sub.add_parser("render", help="rewrite the blocks from the stored results")
    c = sub.add_parser("check", help="the blocks agree with the stored results")
    c.add_argument("--cheap", action="store_true", help="re-run the cheap commands and compare too")
    sub.add_parser("list", help="every block and what it quotes")
    args = p.parse_args(argv)
    return {"write": cmd_write, "render": cmd_render, "check": cmd_check, "list": cmd_list}[args.action](args)


if __name__ == "__main__":
    sys.exit(main())
