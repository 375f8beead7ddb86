"""``report.md``: the numbers as text, the header, the verdict and the sections of each case,
and the Case-3 section against the exact front; pure functions of the records of
:mod:`fourbar.experiments.report.records`.
"""

from __future__ import annotations

import numpy as np

from ... import registry
from ...grid import G
from ...optim import label
from ..cases import case_text
from ..statistics import Comparison, quartiles, runs_needed
from .records import HEADLINE_METRICS, HYPERVOLUME, CaseAnalysis, MetricSummary, StudyAnalysis, reduction_metric

# ---------------------------------------------------------------- numbers as text


def format_number(x, digits=4) -> str:
    """``digits`` decimals without trailing zeros; scientific when tiny or huge; "n/a" if not finite."""
    if x is None or not np.isfinite(x):
        return "n/a"
    if abs(x) < 1e-3 or abs(x) >= 1e5:
        return f"{x:.{digits}g}"
    return f"{x:.{digits}f}".rstrip("0").rstrip(".")


def format_p(p) -> str:
    """A p-value with two significant digits; "n/a" if not finite."""
    if p is None or not np.isfinite(p):
        return "n/a"
    return f"{p:.2g}" if p >= 1e-4 else f"{p:.1e}"


def median_iqr(summary: MetricSummary, digits=4) -> str:
    """ "median [25th percentile, 75th percentile]"."""
    return (
        f"{format_number(summary.median, digits)} "
        f"[{format_number(summary.q25, digits)}, {format_number(summary.q75, digits)}]"
    )


def _label(algorithm: str) -> str:
    return label(algorithm)


def _enumerate(words) -> str:
    """ "a", "a and b", "a, b and c"."""
    words = list(words)
    return " and ".join(words) if len(words) < 3 else ", ".join(words[:-1]) + " and " + words[-1]


def _cases_phrase(cases) -> str:
    """ "case 3", "cases 1, 2", or a designer's own objectives (:func:`_case_name`), of CaseAnalysis records."""
    if any(c.case is None for c in cases):
        return "; ".join(_case_name(c) for c in cases)
    numbers = [str(c.case) for c in cases]
    return f"case{'s' if len(numbers) > 1 else ''} {', '.join(numbers)}"


def _case_name(case: CaseAnalysis, capital: bool = False) -> str:
    """ "case 3", or "objectives F_sh, M1" for a study of a designer's own objectives."""
    return case_text(case.case, case.objectives, capital=capital)


def _sizes_phrase(case: CaseAnalysis) -> str:
    sizes = sorted({len(g.runs) for g in case.groups})
    return f"{sizes[0]} runs of each algorithm" if len(sizes) == 1 else f"{sizes[0]} to {sizes[-1]} runs per algorithm"


# ---------------------------------------------------------------- report.md


def _norm_lines(study: StudyAnalysis) -> list[str]:
    """One line for a study of another measure than the paper's F_j (--norm)."""
    if study.norm == "paper":
        return []
    what = {"rms": "the RMS over one period", "peak": "the peak max |f| over the samples"}[study.norm]
    return [f"- Measure (--norm {study.norm}): {what} of each series, in place of the paper's F_j, everywhere below."]


def _mode_lines(study: StudyAnalysis) -> list[str]:
    paper_rule = [_label(a) for a in study.algorithms if a != "nsga2"]
    nsga2 = "nsga2" in study.algorithms
    if study.balanced:
        mode = "**balanced** (each run minimises max_j F_j/F_j(original), one objective)"
    else:
        parts = ([f"the paper rule, Algorithm 2, for {'/'.join(paper_rule)}"] if paper_rule else []) + (
            ["Pareto ranking for NSGA-II"] if nsga2 else []
        )
        mode = f"multi-objective ({'; '.join(parts)})"
    reported = []
    if paper_rule:
        rule = (
            "(the smallest max ratio)"
            if study.balanced
            else "under Algorithm 2 (strict improvement in every objective)"
        )
        reported.append(f"{'/'.join(paper_rule)}: the best-so-far {rule}")
    if nsga2:
        reported.append(
            "NSGA-II: the balanced member of everything it evaluated (smallest largest normalised objective)"
        )
    return [f"- Mode: {mode}.", f"- Reported design: {'; '.join(reported)}."]


def _tests_line(study: StudyAnalysis) -> str:
    ref = _label(study.reference)
    if not any(c.comparisons for c in study.cases):
        return (
            f"- Tests: none; they compare {ref} with each other algorithm, and {ref} "
            f"{'was not run' if study.reference not in study.algorithms else 'ran alone'}."
        )
    return (
        f"- Tests: two-sided Mann-Whitney U (scipy.stats; exact when an algorithm has at most 8 runs), "
        f"{ref} against each algorithm; A12 = P({ref} > other) (+ ties/2; 0.5 = no tendency) with its "
        f"95 % percentile-bootstrap interval (2000 resamples, seeded); "
        f"a difference is called significant when its Holm-adjusted p (over all tests of the case) "
        f"is below alpha = {study.alpha}. Before them, per case and measure, a Kruskal-Wallis test across "
        f"all the algorithms (scipy.stats, unadjusted): whether any differs. The highest median is a "
        f"description of the runs, not a test."
    )


def _header_lines(study: StudyAnalysis) -> list[str]:
    seeds = study.seeds
    seed_range = f"{seeds[0]}..{seeds[-1]}" if seeds else "-"
    return [
        f"# Study: {_enumerate(_label(a) for a in study.algorithms)} at equal budgets",
        "",
        f"- Mechanism {study.mechanism}, bounds {study.bounds}; {study.runs} runs, seeds {seed_range} "
        f"({len(seeds)} seeds); budget {study.budget} objective evaluations per run (never exceeded; "
        "the evaluations each algorithm actually used are in the tables).",
        *_mode_lines(study),
        *_norm_lines(study),
        "- Hypervolume: of each run's non-dominated archive, objectives divided by the original design's, "
        "reference point 1.1 in every objective (points outside contribute nothing); exact in 3 objectives, "
        "moocore's deterministic approximation in 8-9 (docs/study.md).",
        "- Best balanced reduction: max over the archive of the smallest reduction of the case's objectives, "
        "i.e. 100 (1 - min over designs of max_j F_j/F_j(original)).",
        _tests_line(study),
        "- Cells are median [25th percentile, 75th percentile] over the seeds (n/a when a run has no value); "
        "larger is better everywhere.",
        "",
    ]


def _floor_sentence(case: CaseAnalysis, alpha: float) -> str:
    """What the numbers of runs allow; plainly that nothing can be significant when so."""
    tests = len(case.comparisons)
    text = (
        f"With {_sizes_phrase(case)} the smallest two-sided p any test here can give is "
        f"{format_p(case.smallest_p)}, and {format_p(case.smallest_p_holm)} after Holm's adjustment "
        f"over the case's {tests} tests"
    )
    if case.smallest_p_holm < alpha:
        return text + "."
    needed = runs_needed(tests, alpha)
    more = f"; that takes at least {needed} runs of each algorithm" if needed else ""
    return text + f": **no difference can be significant at alpha = {alpha} in this case, whatever the runs**{more}."


def _against_phrase(c: Comparison) -> str:
    other = _label(c.other)
    stats = f"p_Holm={format_p(c.p_holm)}"
    if c.outcome == "n.s.":
        return f"not distinguishable from {other} ({stats})"
    return f"significantly {c.outcome} than {other} ({stats}, A12={format_number(c.a12, 2)})"


def _highest_phrase(case: CaseAnalysis, metric: str) -> str:
    best = case.highest_median[metric]
    if not best:
        return "n/a"
    return f"{_enumerate(_label(a) for a in best)} ({format_number(case.summary(best[0], metric).median)})"


def _case_verdict_lines(case: CaseAnalysis, study: StudyAnalysis) -> list[str]:
    lines = [
        f"**Case {case.case}** ({', '.join(case.objectives)}):"
        if case.case is not None
        else f"**{_case_name(case, capital=True)}**:"
    ]
    if case.comparisons:
        lines.append(f"- {_floor_sentence(case, study.alpha)}")
    ref = study.reference
    for metric in HEADLINE_METRICS:
        text = f"- {metric}: highest median {_highest_phrase(case, metric)}"
        if case.comparisons:
            against = [_against_phrase(case.comparison(metric, other)) for other in case.others]
            text += f"; {_label(ref)} (median {format_number(case.summary(ref, metric).median)}) is " + ", ".join(
                against
            )
        lines.append(text + ".")
    if case.comparisons:
        singles = [reduction_metric(n) for n in case.objectives]
        counts = []
        for other in case.others:
            outcomes = [case.comparison(m, other).outcome for m in singles]
            counts.append(
                f"{outcomes.count('better')} / {outcomes.count('worse')} of {len(singles)} against {_label(other)}"
            )
        lines.append(
            f"- single objectives of the reported design: {_label(ref)} significantly better / worse in "
            + "; ".join(counts)
            + "."
        )
    return lines + _certificate_sentence(case) + [""]


def _highest_median_lines(study: StudyAnalysis) -> list[str]:
    lines = []
    for metric in HEADLINE_METRICS:
        winners = {}
        for case in study.cases:
            for a in case.highest_median[metric]:
                winners.setdefault(_label(a), []).append(case)
        found = "; ".join(f"{a} in {_cases_phrase(cs)}" for a, cs in winners.items()) or "n/a"
        lines.append(f"- {metric}: {found}.")
    return lines


def _significance_lines(study: StudyAnalysis) -> list[str]:
    ref = _label(study.reference)
    tested = [case for case in study.cases if case.comparisons]
    powerless = [case for case in tested if not case.smallest_p_holm < study.alpha]
    lines = []
    if powerless:
        lines.append(
            f"- **No difference can be significant in {_cases_phrase(powerless)}**: with these numbers "
            "of runs the smallest attainable Holm-adjusted p is at least alpha (see the case below); "
            "the counts below are zero there whatever the runs."
        )
    others = list(dict.fromkeys(other for case in tested for other in case.others))
    for other in others:
        found = {"better": [], "worse": []}
        total = 0
        for case in tested:
            for metric in HEADLINE_METRICS:
                if other in case.others:
                    total += 1
                    outcome = case.comparison(metric, other).outcome
                    if outcome in found:
                        found[outcome].append(f"{_case_name(case)} {metric}")
        better, worse = found["better"], found["worse"]
        lines.append(
            f"- {ref} against {_label(other)} ({total} case x measure comparisons): "
            f"significantly better in {len(better)}{' (' + '; '.join(better) + ')' if better else ''}, "
            f"significantly worse in {len(worse)}{' (' + '; '.join(worse) + ')' if worse else ''}, "
            f"no significant difference in {total - len(better) - len(worse)}."
        )
    return lines


def _in_short_lines(study: StudyAnalysis) -> list[str]:
    if not study.cases:
        return []
    lines = [
        f"**In short**: highest median over the seeds of {_enumerate(HEADLINE_METRICS)} "
        "(a description of these runs, not a test):",
        "",
        *_highest_median_lines(study),
        "",
    ]
    significance = _significance_lines(study)
    if significance:
        lines += [
            f"Significant differences ({_label(study.reference)} against each algorithm on these measures; "
            f"two-sided Mann-Whitney U, Holm-adjusted p < {study.alpha}):",
            "",
            *significance,
            "",
        ]
    return lines


def _algorithm_table(case: CaseAnalysis) -> list[str]:
    lines = [
        f"| algorithm | runs | evaluations | {' | '.join(HEADLINE_METRICS)} | archive size | pruned runs "
        "| wall time [s] |",
        "|---|" + "---|" * (5 + len(HEADLINE_METRICS)),
    ]
    for g in case.groups:
        cells = [median_iqr(case.summary(g.algorithm, m)) for m in HEADLINE_METRICS]
        lines.append(
            f"| {_label(g.algorithm)} | {len(g.runs)} | {', '.join(map(str, g.evaluations_used))} "
            f"| {' | '.join(cells)} | {format_number(g.median_archive_size)} | {g.pruned_runs} "
            f"| {format_number(g.median_wall_time_s, 3)} |"
        )
    return lines


def _reduction_table(case: CaseAnalysis) -> list[str]:
    lines = [
        "Reduction (%) of each objective by the run's reported design:",
        "",
        "| algorithm | " + " | ".join(case.objectives) + " |",
        "|---|" + "---|" * len(case.objectives),
    ]
    for g in case.groups:
        cells = [median_iqr(case.summary(g.algorithm, reduction_metric(n)), 3) for n in case.objectives]
        lines.append(f"| {_label(g.algorithm)} | " + " | ".join(cells) + " |")
    return lines


def _tests_table(case: CaseAnalysis, study: StudyAnalysis) -> list[str]:
    if not case.comparisons:
        return []
    ref = _label(study.reference)
    lines = _omnibus_lines(case) + [
        f"Mann-Whitney U, {ref} against each algorithm (p, Holm-adjusted p, A12 [95 % bootstrap interval]; "
        f"**better** / **worse** only when p_Holm < {study.alpha}):",
        "",
        "| metric | " + " | ".join(f"vs {_label(other)}" for other in case.others) + " |",
        "|---|" + "---|" * len(case.others),
    ]
    for metric in case.metrics:
        cells = [
            f"p={format_p(c.p)}, p_Holm={format_p(c.p_holm)}, A12={format_number(c.a12, 2)} "
            f"[{format_number(c.a12_low, 2)}, {format_number(c.a12_high, 2)}]: **{c.outcome}**"
            for c in (case.comparison(metric, other) for other in case.others)
        ]
        lines.append(f"| {metric} | " + " | ".join(cells) + " |")
    return lines + [""]


def _omnibus_lines(case: CaseAnalysis) -> list[str]:
    """The Kruskal-Wallis test across all the case's algorithms, one row per measure."""
    if len(case.groups) < 2 or not case.omnibus:
        return []
    names = ", ".join(_label(a) for a in case.algorithms)
    lines = [
        f"Kruskal-Wallis across {names} (does any algorithm differ on the measure? unadjusted p):",
        "",
        "| metric | H | p |",
        "|---|---|---|",
    ]
    for metric in case.metrics:
        H, p = case.omnibus.get(metric, (np.nan, np.nan))
        lines.append(f"| {metric} | {format_number(H, 3)} | {format_p(p)} |")
    return lines + [""]


#: (certificate key, column title) of the certificate table.
CERTIFICATE_COLUMNS = (
    ("gap_points", "gap B - D [points]"),
    ("bound_percent", "best possible B %"),
    ("design_percent", "design D %"),
)


def _quartile_text(values, digits=3) -> str:
    q25, median, q75 = quartiles(values)
    return f"{format_number(median, digits)} [{format_number(q25, digits)}, {format_number(q75, digits)}]"


#: The certificate table's D and B: of runs on the linkage's numbers, and on counterweights (and a rotor).
_CERTIFICATE_B = {
    False: " at its own lengths: D its smallest reduction over the case's objectives, B the largest that any mass distribution within the bounds reaches at those lengths (a certified bound, docs/balancing.md)",
    True: ": D its smallest reduction over the case's objectives, B the exact optimum of the same counterweights (and counter-rotor), certified by their cone program (docs/counterweights.md)",
}


def _of_hardware(case: CaseAnalysis) -> bool:  # runs on counterweights (and a rotor), certified by their optimum
    return any("same hardware" in str((r.get("certificate") or {}).get("kind")) for g in case.groups for r in g.runs)


def _certificate_table(case: CaseAnalysis) -> list[str]:
    if not any(np.isfinite(g.certificate_values("gap_points")).any() for g in case.groups):
        return []
    lines = [
        f"Certificate of the reported design{_CERTIFICATE_B[_of_hardware(case)]}, gap = B - D:",
        "",
        "| algorithm | " + " | ".join(t for _, t in CERTIFICATE_COLUMNS) + " |",
        "|---|" + "---|" * len(CERTIFICATE_COLUMNS),
    ]
    for g in case.groups:
        lines.append(
            f"| {_label(g.algorithm)} | "
            + " | ".join(_quartile_text(g.certificate_values(k)) for k, _ in CERTIFICATE_COLUMNS)
            + " |"
        )
    return lines + [""]


def _certificate_sentence(case: CaseAnalysis) -> list[str]:
    parts, below = [], "the exact optimum of its hardware" if _of_hardware(case) else "the best possible at its lengths"
    for g in case.groups:
        median = quartiles(g.certificate_values("gap_points"))[1]
        if np.isfinite(median):
            parts.append(
                f"{_label(g.algorithm)}'s {f'Case-{case.case}' if case.case is not None else _case_name(case)} design is a median "
                f"{format_number(median, 3)} points below {below}"
            )
    return [f"- Certificate: {'; '.join(parts)}."] if parts else []


def _buildable_lines(case: CaseAnalysis) -> list[str]:
    """How many reported designs a designer could build from the original links plus counterweights."""
    counts = []
    for g in case.groups:
        known = [r["buildability"]["buildable"] for r in g.runs if isinstance(r.get("buildability"), dict)]
        if known:
            counts.append(f"{_label(g.algorithm)} {sum(map(bool, known))} of {len(known)}")
    if not counts:
        return []
    return [
        "Reported designs buildable as the original links plus counterweights in their regions "
        "(`buildability` of each result.json, docs/counterweights.md): " + "; ".join(counts) + ".",
        "",
    ]


def _case_section(case: CaseAnalysis, study: StudyAnalysis, figures: dict | None) -> list[str]:
    lines = [
        f"## Case {case.case}: {', '.join(case.objectives)}"
        if case.case is not None
        else f"## {_case_name(case, capital=True)}",
        "",
        *_algorithm_table(case),
        "",
        *_reduction_table(case),
        "",
        *_certificate_table(case),
        *_buildable_lines(case),
        *_tests_table(case, study),
    ]
    if figures:
        lines += [
            f"![box plots, {_case_name(case)}](figures/{figures['box']})",
            "",
            f"![convergence, {_case_name(case)}](figures/{figures['convergence']})",
            "",
        ]
    return lines


def render_markdown(study: StudyAnalysis, figures: dict | None = None) -> str:
    """``report.md`` from the records; ``figures`` maps a case to its {"box", "convergence"} file names."""
    figures = figures or {}
    lines = _header_lines(study) + ["## Verdict", ""] + _in_short_lines(study)
    for case in study.cases:
        lines += _case_verdict_lines(case, study)
    for case in study.cases:
        lines += _case_section(case, study, figures.get(case.case))
    return "\n".join(lines).rstrip() + "\n"


def exact_front_lines(study: StudyAnalysis, points: int = 21) -> list[str]:
    """Case 3 with the lengths held fixed: each algorithm's median archive hypervolume as a
    fraction of the exact front's at those lengths (:func:`fourbar.balancing.exact_front.exact_front`).

    Empty unless the study has a Case 3 of three objectives on a linkage with an inertial
    layout, and every run's bounds fix its geometry (equal low and high).
    """
    case = next((c for c in study.cases if c.case == 3), None)
    if case is None:
        return []
    runs = [r for g in case.groups for r in g.runs]
    box = runs[0].get("bounds_box") if runs else None
    if not runs or not box:
        return []
    model = registry.get(runs[0].get("linkage"))
    layout, names = model.inertial_layout(), runs[0]["objective_names"]
    if layout is None or len(names) != 3:
        return []
    if any(n not in box or box[n][0] != box[n][1] for n in layout.geometry_names):
        return []
    from ...balancing.exact_front import exact_front  # cvxpy and moocore: loaded when a front is asked for

    bounds = np.array([box[n] for n in model.design_variables], dtype=np.float64)
    scale = [runs[0]["original_objectives"][n] for n in names]
    front = exact_front(
        layout,
        bounds[list(layout.geometry), 0],
        [model.responses.index(n) for n in names],
        scale,
        bounds,
        grid=model.grid_for(runs[0]["rpm"], g=runs[0].get("g", G)),
        points=points,
    )
    lines = [
        "## Case 3 against the exact front at the fixed lengths",
        "",
        f"The lengths are fixed, so the exact Pareto front of (F_shx, F_shy, M_sh) is computed by "
        f"epsilon-constraint cone programs ({points} x {points} grid, docs/balancing.md): its hypervolume "
        f"lies in [{format_number(front.hypervolume, 6)}, {format_number(front.hypervolume_upper, 6)}] "
        "(same normalisation as the archives'). Each algorithm's median archive hypervolume as a fraction "
        "of the lower value (at most upper/lower):",
        "",
        "| algorithm | median hypervolume | fraction of the exact front |",
        "|---|---|---|",
    ]
    for g in case.groups:
        median = case.summary(g.algorithm, HYPERVOLUME).median
        lines.append(
            f"| {_label(g.algorithm)} | {format_number(median, 6)} | {format_number(median / front.hypervolume, 4)} |"
        )
    return lines + [""]
