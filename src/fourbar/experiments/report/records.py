"""The study's analysis as records: the metrics of one run, the runs of a case and algorithm
grouped by seed (:class:`RunGroup`), their quartiles (:class:`MetricSummary`), the Holm family
of tests of a case (:class:`CaseAnalysis`) and the study (:class:`StudyAnalysis`);
:func:`analyse` builds them from the result dicts. A metric has one name, the same in
``report.md``, ``summary.csv`` and ``tests.csv``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ... import registry
from ...optim import ALGORITHMS
from ..cases import CASES
from ..statistics import Comparison, compare, holm_family, kruskal_wallis, quartiles, smallest_p

ALPHA = 0.05
REFERENCE_ALGORITHM = "hcsfa"

HYPERVOLUME = "hypervolume"
BALANCED_REDUCTION = "best balanced reduction %"
SMALLEST_REDUCTION = "smallest reduction of the reported design %"
#: The measures of the verdict's summary: the same for every case.
HEADLINE_METRICS = (HYPERVOLUME, BALANCED_REDUCTION, SMALLEST_REDUCTION)


def reduction_metric(objective: str) -> str:
    """The name of the metric "reduction of ``objective`` by the reported design"."""
    return f"{objective} reduction %"


def case_metrics(case: int, objectives=None) -> tuple[str, ...]:
    """The names of every per-run number compared in a case; larger is better for all.

    ``objectives``: the case's objective names (default the four-bar's; a study of
    another linkage passes its runs' ``objective_names``)."""
    return HEADLINE_METRICS + tuple(reduction_metric(n) for n in (CASES[case] if objectives is None else objectives))


def run_metrics(result: dict) -> dict[str, float]:
    """The metrics of one result dict, by name; NaN where the run has no value."""
    reductions = {n: result["reduction_percent"][n] for n in result["objective_names"]}
    reductions = {n: np.nan if v is None else float(v) for n, v in reductions.items()}
    balanced = result["balanced_reduction_percent"]
    values = {
        HYPERVOLUME: float(result["hypervolume"]),
        BALANCED_REDUCTION: np.nan if balanced is None else float(balanced),
        SMALLEST_REDUCTION: float(np.min(list(reductions.values()))),
    }
    values.update({reduction_metric(n): v for n, v in reductions.items()})
    return values


# ---------------------------------------------------------------- records


@dataclass(frozen=True)
class RunGroup:
    """The runs of one algorithm on one case, by seed, and their metrics.

    ``values`` maps every metric of the case to a (runs,) float64 array.
    """

    case: int
    algorithm: str
    runs: tuple[dict, ...]
    values: dict[str, np.ndarray]

    @property
    def evaluations_used(self) -> list[int]:
        """The distinct numbers of objective evaluations the runs used, ascending."""
        return sorted({r["evaluations"] for r in self.runs})

    @property
    def median_archive_size(self) -> float:
        return float(np.median([r["archive_info"]["size"] for r in self.runs]))

    @property
    def pruned_runs(self) -> int:
        """Runs whose archive reached its cap and was thinned."""
        return sum(bool(r["archive_info"]["pruned"]) for r in self.runs)

    @property
    def median_wall_time_s(self) -> float:
        return float(np.median([r["wall_time_s"] for r in self.runs]))

    def certificate_values(self, key: str) -> np.ndarray:
        """(runs,) values of ``key`` of each run's certificate (NaN where a run has none)."""
        return np.array([float((r.get("certificate") or {}).get(key, np.nan)) for r in self.runs])


@dataclass(frozen=True)
class MetricSummary:
    """Quartiles of one metric over the runs of one algorithm (NaN if a run lacks a value)."""

    case: int
    algorithm: str
    metric: str
    runs: int
    q25: float
    median: float
    q75: float


@dataclass(frozen=True)
class CaseAnalysis:
    """Everything the report says about one case.

    ``comparisons`` is the case's Holm family (every metric x every other
    algorithm, reference first). ``highest_median`` maps each metric to the
    algorithm(s) with the highest median: a description of the runs, not a test.
    ``smallest_p`` is the smallest raw p any of the comparisons can reach with
    these numbers of runs, ``smallest_p_holm`` the smallest Holm-adjusted one
    (number of tests x ``smallest_p``, at most 1); NaN without comparisons.
    """

    case: int
    objectives: tuple[str, ...]
    groups: tuple[RunGroup, ...]
    summaries: tuple[MetricSummary, ...]
    comparisons: tuple[Comparison, ...]
    highest_median: dict[str, tuple[str, ...]]
    smallest_p: float
    smallest_p_holm: float
    omnibus: dict[str, tuple[float, float]] = dataclasses.field(default_factory=dict)

    @property
    def metrics(self) -> tuple[str, ...]:
        return case_metrics(self.case, self.objectives)

    @property
    def algorithms(self) -> tuple[str, ...]:
        return tuple(g.algorithm for g in self.groups)

    @property
    def others(self) -> tuple[str, ...]:
        """The algorithms the reference is tested against, in order."""
        return tuple(dict.fromkeys(c.other for c in self.comparisons))

    def summary(self, algorithm: str, metric: str) -> MetricSummary:
        return next(s for s in self.summaries if s.algorithm == algorithm and s.metric == metric)

    def comparison(self, metric: str, other: str) -> Comparison:
        return next(c for c in self.comparisons if c.metric == metric and c.other == other)


@dataclass(frozen=True)
class StudyAnalysis:
    """The study as a whole: its settings and one :class:`CaseAnalysis` per case."""

    cases: tuple[CaseAnalysis, ...]
    algorithms: tuple[str, ...]
    runs: int
    seeds: tuple[int, ...]
    budget: int
    balanced: bool
    mechanism: str
    bounds: str
    reference: str
    alpha: float
    norm: str = "paper"  # how each series became one number (--norm)


# ---------------------------------------------------------------- analysis


def algorithm_order(present) -> tuple:
    """The algorithms ``present`` in the registry's order (others after them, by name)."""
    return tuple(a for a in ALGORITHMS if a in present) + tuple(sorted(set(present) - set(ALGORITHMS)))


def group_runs(results) -> dict[int, tuple[RunGroup, ...]]:
    """Result dicts by case (ascending), then algorithm (in registry order), runs by seed."""
    grouped = {}
    order = algorithm_order({r["algorithm"] for r in results})
    for case in sorted({r["case"] for r in results}):
        groups = []
        for algorithm in order:
            runs = sorted(
                (r for r in results if r["case"] == case and r["algorithm"] == algorithm), key=lambda r: r["seed"]
            )
            if runs:
                per_run = [run_metrics(r) for r in runs]
                metrics = case_metrics(case, runs[0]["objective_names"])
                values = {m: np.array([v[m] for v in per_run], dtype=np.float64) for m in metrics}
                groups.append(RunGroup(case, algorithm, tuple(runs), values))
        grouped[case] = tuple(groups)
    return grouped


def _highest_median(summaries, metric) -> tuple[str, ...]:
    medians = {s.algorithm: s.median for s in summaries if s.metric == metric and np.isfinite(s.median)}
    if not medians:
        return ()
    best = max(medians.values())
    return tuple(a for a, m in medians.items() if m == best)


def analyse_case(case, groups, reference=REFERENCE_ALGORITHM, alpha=ALPHA) -> CaseAnalysis:
    """Summaries and the Holm family of tests (``reference`` against each other algorithm) of one case."""
    objectives = tuple(groups[0].runs[0]["objective_names"]) if groups else tuple(CASES[case])
    metrics = case_metrics(case, objectives)
    summaries = tuple(
        MetricSummary(case, g.algorithm, m, len(g.runs), *quartiles(g.values[m])) for g in groups for m in metrics
    )
    by_algorithm = {g.algorithm: g for g in groups}
    comparisons, floors = [], []
    if reference in by_algorithm:
        ref = by_algorithm[reference]
        others = [g for g in groups if g.algorithm != reference]
        comparisons = holm_family(
            [
                compare(m, reference, ref.values[m], other.algorithm, other.values[m])
                for m in metrics
                for other in others
            ],
            alpha,
        )
        floors = [smallest_p(len(ref.runs), len(other.runs)) for other in others]
    floor = min(floors) if floors else np.nan
    floor_holm = min(1.0, len(comparisons) * floor) if floors else np.nan
    return CaseAnalysis(
        case=case,
        objectives=objectives,
        groups=tuple(groups),
        summaries=summaries,
        comparisons=tuple(comparisons),
        highest_median={m: _highest_median(summaries, m) for m in metrics},
        smallest_p=floor,
        smallest_p_holm=floor_holm,
        # Kruskal-Wallis across every algorithm of the case, per measure (H, p)
        omnibus={m: kruskal_wallis([g.values[m] for g in groups]) for m in metrics} if len(groups) > 1 else {},
    )


def analyse(results, settings=None, reference=REFERENCE_ALGORITHM, alpha=ALPHA) -> StudyAnalysis:
    """The records of a study's report from its result dicts (as the study writes them)."""
    settings = settings or {}
    first = results[0] if results else {}
    present = {r["algorithm"] for r in results}
    return StudyAnalysis(
        cases=tuple(analyse_case(c, g, reference, alpha) for c, g in group_runs(results).items()),
        algorithms=algorithm_order(present),
        runs=len(results),
        seeds=tuple(sorted({r["seed"] for r in results})),
        budget=int(settings.get("evaluations") or max((r["evaluations"] for r in results), default=1)),
        balanced=bool(settings.get("balanced", any(r.get("balanced") for r in results))),
        mechanism=str(settings.get("mechanism", first.get("mechanism", "?")))
        + _linkage_label(settings.get("linkage", first.get("linkage", registry.DEFAULT))),
        bounds=str(settings.get("bounds", first.get("bounds", "?"))),
        reference=reference,
        alpha=alpha,
        norm=str(settings.get("norm", first.get("norm", "paper"))),
    )


def _linkage_label(name: str) -> str:
    """ " (slider-crank)" after a study's mechanism, nothing for the default linkage's."""
    return "" if name == registry.DEFAULT else f" ({name})"
