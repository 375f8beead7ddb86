"""The report's files: the figures, ``report.md``, ``summary.csv``, ``tests.csv`` and ``convergence.csv`` of a study."""

from __future__ import annotations

from pathlib import Path

from ...io import atomic_write_text
from .csv_files import render_convergence_csv, render_summary_csv, render_tests_csv
from .figures import draw_case_figures
from .markdown import exact_front_lines, render_markdown
from .records import REFERENCE_ALGORITHM, analyse


def write_report(out, results, settings=None, figures=True, reference=REFERENCE_ALGORITHM) -> str:
    """Write ``out/report.md``, ``out/summary.csv``, ``out/tests.csv``, ``out/convergence.csv``
    and figures; return the markdown.

    ``results``: the study's result dicts; ``settings``: its ``study.json`` settings
    (``evaluations``, ``balanced``, ``mechanism``, ``bounds``), else taken from the runs;
    ``reference``: the algorithm tested against each other one.
    """
    out = Path(out)
    study = analyse(results, settings, reference=reference)
    drawn = {c.case: draw_case_figures(out, c, study.budget) for c in study.cases} if figures else None
    text = render_markdown(study, drawn) + "".join(f"\n{line}" for line in exact_front_lines(study))
    atomic_write_text(out / "report.md", text)
    atomic_write_text(out / "summary.csv", render_summary_csv(study))
    atomic_write_text(out / "tests.csv", render_tests_csv(study))
    atomic_write_text(out / "convergence.csv", render_convergence_csv(study))
    return text
