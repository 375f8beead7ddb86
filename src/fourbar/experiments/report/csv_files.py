"""``summary.csv`` and ``tests.csv``: the records of :mod:`fourbar.experiments.report.records` as rows."""

from __future__ import annotations

import csv
import io

from .records import StudyAnalysis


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
