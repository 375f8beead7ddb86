"""``fourbar reproduce``: the paper's Table 3 study on B1, and the table itself.

Ten runs (Cases 1-3 with FA, CS and H-CS-FA on the bounds "b1", and Case 3 with
H-CS-FA on "b1-wide"), one folder each; finished runs are not run again, so an
interrupted study resumes. ``table3.md``/``.csv`` give every quantity's percentage
reduction per run, laid out like the paper's Table 3.

``linkage="slider-crank"``: the same table for B2 (Cases 1-3 with FA, CS and H-CS-FA
on "b2", and Case 3 by the certified ``convex``, balanced), through the same driver.
"""

from __future__ import annotations

import csv
import io
import sys
from pathlib import Path

from .. import interrupts, registry
from ..io import UsageError, atomic_write_text
from ..measures import F_J_MEANING
from ..mechanism import builtin
from ..optim import label
from .archive import DEFAULT_CAP
from .identity import existing_run
from .run import DEFAULT_ITERATIONS, _algorithm, run_identity, run_optimization, termination

__all__ = ["reproduce_runs", "reproduce", "table3"]


def reproduce_runs(linkage=None):
    """The paper's Table 3 columns of the linkage: (folder, case, algorithm, bounds)
    (:attr:`fourbar.model.LinkageModel.reproduce_runs`; a run of a ``balanced_only``
    algorithm, as the slider-crank's certified one, is balanced)."""
    return list(registry.get(linkage).reproduce_runs)


def _balanced(algorithm: str) -> bool:
    return bool(getattr(type(_algorithm(algorithm)), "balanced_only", False))


def reproduce(
    out: Path,
    seed: int,
    iterations=None,
    evaluations=None,
    quiet=True,
    figures=True,
    min_transmission_angle=None,
    force=False,
    linkage=None,
    hardware=None,
):
    """Run the 10 runs of Table 3 and write table3.md/.csv.

    A run folder that holds the same run, finished, is reused (an interrupted study
    resumes); one that holds another run (another seed, budget or rule) is an error
    naming it unless ``force``, which replaces it (:func:`fourbar.experiments.identity.existing_run`).
    ``min_transmission_angle`` (degrees) puts the transmission-angle rule on every run;
    the reductions stay against the original B1 (which breaks a 40 deg rule).
    ``linkage="slider-crank"``: B2's runs (:func:`reproduce_runs`). ``hardware``: a function
    of the benchmark mechanism giving the mechanism of its counterweights and counter-rotor
    (:func:`fourbar.balancing.counterweights.hardware.hardware_mechanism`): the runs are then
    its model's (FA, CS, H-CS-FA per case), each certified against the exact optimum.
    """
    if hardware is not None and min_transmission_angle is not None:
        raise UsageError("--counterweights keeps the lengths: a transmission-angle rule cannot change by them")
    wrap = hardware if hardware is not None else (lambda m: m)
    columns = wrap(builtin(None, linkage)).model.reproduce_runs if hardware is not None else reproduce_runs(linkage)
    if iterations is None and evaluations is None:
        iterations = DEFAULT_ITERATIONS
    for alg in {alg for _, _, alg, _ in columns}:  # a bad budget: one line, before any run
        termination(alg, iterations, evaluations)
    out.mkdir(parents=True, exist_ok=True)
    runs = []
    for folder, case, alg, bounds in columns:  # every folder checked before anything runs
        if hardware is not None:  # the hardware's box is its own
            mech = wrap(builtin(None, linkage))
        else:
            mech = builtin(bounds, linkage).replace(min_transmission_angle=min_transmission_angle)
        want = run_identity(
            mech, case, alg, seed, iterations=iterations, evaluations=evaluations, balanced=_balanced(alg)
        )
        runs.append((folder, case, alg, mech, existing_run(out / folder, want, DEFAULT_CAP, force)))
    results = []
    for folder, case, alg, mech, done in runs:
        interrupts.check()  # between runs: a Ctrl-C swallowed in the last one's files stops here
        if done is None:
            if not quiet:
                print(f"running {folder} ...", file=sys.stderr, flush=True)
            done = run_optimization(
                mech,
                case,
                alg,
                seed,
                iterations=iterations,
                evaluations=evaluations,
                out=out / folder,
                quiet=quiet,
                figures=figures,
                balanced=_balanced(alg),
            )
        results.append((folder, done))
    md, table_csv = table3(results)
    atomic_write_text(out / "table3.md", md)
    atomic_write_text(out / "table3.csv", table_csv)
    return results


#: (certificate key, row title) of the certificate rows.
CERTIFICATE_ROWS = (
    ("design_percent", "certificate: design D %"),
    ("bound_percent", "certificate: best possible at its lengths B %"),
    ("gap_points", "certificate: gap B - D [points]"),
)


def _certificate_cell(r: dict, key: str):
    cert = r.get("certificate") or {}
    v = cert.get(key)
    return None if v is None else float(v)


def buildable_cell(b) -> str:
    """ "yes", "n/a", or "no (link: why codes; ...)" of a result's buildability
    (:func:`fourbar.balancing.counterweights.buildability`)."""
    if not b:
        return "n/a"
    if b["buildable"]:
        return "yes"
    why = [f"{p}: {', '.join(v['why'])}" for p, v in b["links"].items() if v["why"]]
    return "no (" + "; ".join(why + (["L4"] if b.get("ground_length_changed") else [])) + ")"


def _rule_note(results) -> str:
    rules = {r.get("min_transmission_angle") for _, r in results} - {None}
    return "".join(f", with the transmission angle kept within [{d:g}, {180 - d:g}] deg" for d in sorted(rules))


def _column_title(r: dict) -> str:
    return (
        f"Case {r['case']} {label(r['algorithm'])}"
        + (" (wide)" if r["bounds"] == "b1-wide" else "")
        + (" balanced" if r.get("balanced") else "")
    )


def table3(results):
    """Percentage reductions, laid out like the paper's Table 3 (rows: the 12 quantities).

    ``results`` is a list of (folder, result dict); returns (markdown, csv) texts.
    """
    model = registry.get(results[0][1].get("linkage") if results else None)
    RESPONSES = model.responses  # noqa: N806
    lines = [
        f"# Percentage decrease relative to the original design ({model.benchmark})",
        "",
        "Bold: the quantities the run's case minimises. Runs by `fourbar reproduce`" + _rule_note(results) + ". "
        "Certificate rows: the design's smallest reduction over its case's objectives (D), "
        "the largest smallest reduction any mass distribution within the bounds reaches at "
        "the design's lengths (B, a certified bound), and B - D in percentage points.",
        "",
        "| quantity | " + " | ".join(_column_title(r) for _, r in results) + " |",
        "|---|" + "---|" * len(results),
    ]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["quantity", *[f"{f}" for f, _ in results]])
    for name in RESPONSES:
        cells, row = [], [name]
        for _, r in results:
            v = r["reduction_percent"][name]
            txt = "n/a" if v is None else f"{v:.3f}"
            cells.append(f"**{txt}**" if name in r["objective_names"] else txt)
            row.append("" if v is None else repr(float(v)))  # a number, not np.float64(...)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
        w.writerow(row)
    hardware = any(
        str((r.get("certificate") or {}).get("kind", "")).startswith("the exact optimum of the same hardware")
        for _, r in results
    )
    for key, title in CERTIFICATE_ROWS:
        if hardware and key == "bound_percent":  # the runs' counterweights (and rotor): their exact optimum
            title = "certificate: exact optimum of the same counterweights (and rotor) B %"
        cells = [_certificate_cell(r, key) for _, r in results]
        lines.append(f"| {title} | " + " | ".join("n/a" if c is None else f"{c:.3f}" for c in cells) + " |")
        w.writerow([f"certificate {key}", *["" if c is None else repr(c) for c in cells]])
    cells = [buildable_cell(r.get("buildability")) for _, r in results]
    lines.append("| buildable by counterweights | " + " | ".join(cells) + " |")
    w.writerow(["buildable by counterweights", *cells])
    lines.append("| evaluations | " + " | ".join(str(r["evaluations"]) for _, r in results) + " |")
    lines.append(
        "| wall time [s] | " + " | ".join(f"{r.get('run_time_s', r['wall_time_s']):.2f}" for _, r in results) + " |"
    )
    w.writerow(["evaluations", *[r["evaluations"] for _, r in results]])
    lines += _peak_table(results)
    return "\n".join(lines) + "\n", buf.getvalue()


def _peak_table(results) -> list:
    """Markdown lines: the peak |f| of each quantity, original and each run's design."""
    model = registry.get(results[0][1].get("linkage") if results else None)
    RESPONSES, UNITS = model.responses, model.units  # noqa: N806

    first = next((r for _, r in results if r.get("original_measures")), None)
    if first is None:
        return []
    lines = [
        "",
        "Peak |f| over the revolution, the figure parts are sized with "
        f"(the reductions above are of F_j: {F_J_MEANING}):",
        "",
        "| quantity | unit | original | " + " | ".join(_column_title(r) for _, r in results) + " |",
        "|---|---|---|" + "---|" * len(results),
    ]
    for name in RESPONSES:
        cells = [f"{r['measures'][name]['peak']:.4g}" if r.get("measures") else "n/a" for _, r in results]
        lines.append(
            f"| {name} | {UNITS[name]} | {first['original_measures'][name]['peak']:.4g} | " + " | ".join(cells) + " |"
        )
    return lines
