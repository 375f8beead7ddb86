"""The report of a study: ``DIR/report.md``, ``DIR/summary.csv``, ``DIR/tests.csv``, ``DIR/figures/``.

Per case and algorithm, over the seeds: median and interquartile range of the
archive's hypervolume, of the best balanced reduction (max over the archive of the
smallest reduction of the case's objectives), of the smallest reduction of the
run's reported design and of each objective's reduction by that design; box plots
across seeds; median convergence curves against evaluations; two-sided
Mann-Whitney U tests of H-CS-FA against every other algorithm, with Vargha-Delaney
A12 and Holm-adjusted p-values (:mod:`fourbar.experiments.statistics`); and a plain verdict.

First the data, then the text: :func:`analyse` turns the result dicts into records
(:class:`RunGroup`, :class:`MetricSummary`, :class:`~fourbar.experiments.statistics.Comparison`,
:class:`CaseAnalysis`, :class:`StudyAnalysis`); :func:`render_markdown`,
:func:`render_summary_csv` and :func:`render_tests_csv` are pure functions of those
records; :func:`write_report` draws the figures and writes the files. A metric has
one name, the same in ``report.md``, ``summary.csv`` and ``tests.csv``.

The modules: :mod:`~fourbar.experiments.report.records` (the metrics, the records and the analysis),
:mod:`~fourbar.experiments.report.markdown` (``report.md``), :mod:`~fourbar.experiments.report.csv_files`
(``summary.csv``, ``tests.csv``), :mod:`~fourbar.experiments.report.figures` (``figures/``) and
:mod:`~fourbar.experiments.report.write` (:func:`write_report`, the files of a study).
"""

from .csv_files import render_summary_csv, render_tests_csv
from .figures import convergence_curves, draw_case_figures, step_curve
from .markdown import CERTIFICATE_COLUMNS, exact_front_lines, format_number, format_p, median_iqr, render_markdown
from .records import (
    ALPHA,
    BALANCED_REDUCTION,
    HEADLINE_METRICS,
    HYPERVOLUME,
    REFERENCE_ALGORITHM,
    SMALLEST_REDUCTION,
    CaseAnalysis,
    MetricSummary,
    RunGroup,
    StudyAnalysis,
    algorithm_order,
    analyse,
    analyse_case,
    case_metrics,
    group_runs,
    reduction_metric,
    run_metrics,
)
from .write import write_report

__all__ = [
    "ALPHA",
    "BALANCED_REDUCTION",
    "CERTIFICATE_COLUMNS",
    "HEADLINE_METRICS",
    "HYPERVOLUME",
    "REFERENCE_ALGORITHM",
    "SMALLEST_REDUCTION",
    "CaseAnalysis",
    "MetricSummary",
    "RunGroup",
    "StudyAnalysis",
    "algorithm_order",
    "analyse",
    "analyse_case",
    "case_metrics",
    "convergence_curves",
    "draw_case_figures",
    "exact_front_lines",
    "format_number",
    "format_p",
    "group_runs",
    "median_iqr",
    "reduction_metric",
    "render_markdown",
    "render_summary_csv",
    "render_tests_csv",
    "run_metrics",
    "step_curve",
    "write_report",
]
