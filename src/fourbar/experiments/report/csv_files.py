"""``summary.csv``, ``tests.csv`` and ``convergence.csv``: the records of
:mod:`fourbar.experiments.report.records` as rows."""

from __future__ import annotations

import csv
import io

import numpy as np

from .figures import convergence_curves
from .records import BALANCED_REDUCTION, HYPERVOLUME, StudyAnalysis


def _csv(header, rows) -> str:
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(header)
    writer.writerows(rows)
    return buffer.getvalue()


def render_summary_csv(study: StudyAnalysis) -> str:
    """``summary.csv``: one row per case, algorithm and metric; quartiles as Python floats ("nan": no value)."""
    return _csv(
        ["case", "algorithm", "metric", "runs", "q25", "median", "q75"],
        (
            [s.case, s.algorithm, s.metric, s.runs, repr(s.q25), repr(s.median), repr(s.q75)]
            for case in study.cases
            for s in case.summaries
        ),
    )


def render_tests_csv(study: StudyAnalysis) -> str:
    """``tests.csv``: every comparison with all its fields (``direction``: +1 = ``algorithm`` larger)."""
    header = [
        "case",
        "metric",
        "algorithm",
        "other",
        "n",
        "n_other",
        "median",
        "median_other",
        "U",
        "p",
        "p_holm",
        "a12",
        "direction",
        "significant",
        "outcome",
        "a12_low",
        "a12_high",
    ]
    return _csv(
        header,
        (
            [
                case.case,
                c.metric,
                c.algorithm,
                c.other,
                c.n,
                c.n_other,
                repr(c.median),
                repr(c.median_other),
                repr(c.u),
                repr(c.p),
                repr(c.p_holm),
                repr(c.a12),
                c.direction,
                c.significant,
                c.outcome,
                repr(c.a12_low),
                repr(c.a12_high),
            ]
            for case in study.cases
            for c in case.comparisons
        ),
    )


#: Points of convergence.csv's evaluation grid: every 1 % of the budget, 0 included.
CONVERGENCE_POINTS = 101


def render_convergence_csv(study: StudyAnalysis) -> str:
    """``convergence.csv``, long format: one row per case, algorithm, seed and point of one
    evaluation grid shared by every algorithm (0, 1 %, ..., 100 % of the budget, rounded
    to whole evaluations), so that curves compare at equal cost: the archive's hypervolume
    and the best balanced reduction % so far, each the last checkpoint's value at or before
    the point (empty before the first: an algorithm's own checkpoints differ, by generation)."""
    grid = np.round(np.linspace(0, study.budget, CONVERGENCE_POINTS))

    def cell(v):
        return "" if not np.isfinite(v) else repr(float(v))

    rows = []
    for case in study.cases:
        for g in case.groups:
            curves = convergence_curves(g, grid)
            for k, r in enumerate(g.runs):
                hv, bal = curves[HYPERVOLUME][k], curves[BALANCED_REDUCTION][k]
                rows += [
                    [case.case, g.algorithm, r["seed"], int(e), cell(h), cell(b)] for e, h, b in zip(grid, hv, bal)
                ]
    return _csv(["case", "algorithm", "seed", "evaluations", "hypervolume", "best_balanced_reduction_percent"], rows)
