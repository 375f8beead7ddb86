"""The study report's remaining rules, each on runs written here with the answer by hand:
two algorithms against the reference (which comparison a cell shows), A12 and the
certificate to their stated digits, the boundary p_Holm = alpha, a slider-crank study
(docs/slider_crank.md: Mechanism "B2 (slider-crank)"), the figure links, an empty study,
the number formats' thresholds and the convergence curves.

Exact Mann-Whitney p-values are counted by hand: two samples of n and m values have
C(n + m, n) equally likely orderings under the null; the two-sided p of U is twice the
share of orderings at least as extreme.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from fourbar.experiments.report import (
    analyse,
    analyse_case,
    case_metrics,
    convergence_curves,
    exact_front_lines,
    format_number,
    format_p,
    render_markdown,
    render_summary_csv,
    render_tests_csv,
    run_metrics,
    write_report,
)
from tests.test_report import CASE3, fake_run, read_csv, sample_runs

HEADLINE = ("hypervolume", "best balanced reduction %", "smallest reduction of the reported design %")


def _lines(runs, **kw):
    return render_markdown(analyse(runs, **kw)).splitlines()


# --- two others: each cell is its own comparison -----------------------------------------------


def _three_algorithms():
    """6 runs each. Hypervolume: FA above H-CS-FA, separated, and CS below but for one; balanced reduction: FA below
    H-CS-FA; reductions: H-CS-FA above both. CS's seed-6 hypervolume (0.66) is above all of H-CS-FA's."""
    runs = []
    for s in range(1, 7):
        runs.append(fake_run("hcsfa", s, 0.50 + 0.01 * s, 50.0 + s, [50.0 + s] * 3))
        runs.append(fake_run("cs", s, 0.40 + 0.01 * s + (0.2 if s == 6 else 0.0), 40.0 + s, [40.0 + s] * 3))
        runs.append(fake_run("fa", s, 0.70 + 0.01 * s, 30.0 + s, [30.0 + s] * 3))
    return runs


def test_each_cell_is_the_comparison_of_its_metric_and_algorithm():
    # 6 vs 6 separated: p = 2 / C(12, 6) = 2/924; 12 tests (6 metrics x 2 others), Holm: 12 x 2/924 = 0.026.
    # Hypervolume vs CS: CS's seed-6 0.66 is above all of H-CS-FA's 0.51..0.56, the others below: U = 30 of 36
    # pairs, A12 = 30/36 = 0.83 (its p, not separated, from scipy's exact test)
    from scipy.stats import mannwhitneyu

    runs = _three_algorithms()
    lines = _lines(runs)
    k = lines.index("| metric | vs FA | vs CS |")
    assert lines[k + 1] == "|---|---|---|"
    hv = lambda a: [r["hypervolume"] for r in runs if r["algorithm"] == a]
    p_cs = mannwhitneyu(hv("hcsfa"), hv("cs"), method="exact").pvalue
    assert lines[k + 2].startswith("| hypervolume | ")
    fa_cell, cs_cell = lines[k + 2].split(" | ")[1:3]
    # separated runs: A12 = 0, and 0 in every bootstrap resample
    assert fa_cell == f"p={2 / 924:.2g}, p_Holm={12 * 2 / 924:.2g}, A12=0 [0, 0]: **worse**"
    assert cs_cell.startswith(f"p={p_cs:.2g}, ") and "A12=0.83 [" in cs_cell
    lo, hi = map(float, cs_cell.split("A12=0.83 [")[1].split("]")[0].split(", "))
    assert lo <= 30 / 36 <= hi and hi <= 1.0
    balanced = lines[k + 3].split(" | ")
    assert balanced[0] == "| best balanced reduction %"
    assert balanced[1] == f"p={2 / 924:.2g}, p_Holm={12 * 2 / 924:.2g}, A12=1 [1, 1]: **better**"
    assert balanced[2] == f"p={2 / 924:.2g}, p_Holm={12 * 2 / 924:.2g}, A12=1 [1, 1]: **better** |"
    # the verdict sentence names both, in the registry's order, with their own words
    line = next(x for x in lines if x.startswith("- best balanced reduction %: highest median"))
    assert line == (
        f"- best balanced reduction %: highest median H-CS-FA (53.5); H-CS-FA (median 53.5) is "
        f"significantly better than FA (p_Holm={12 * 2 / 924:.2g}, A12=1), significantly better than CS "
        f"(p_Holm={12 * 2 / 924:.2g}, A12=1)."
    )
    line = next(x for x in lines if x.startswith("- hypervolume: highest median"))
    assert line.startswith(
        f"- hypervolume: highest median FA (0.735); H-CS-FA (median 0.535) is significantly worse "
        f"than FA (p_Holm={12 * 2 / 924:.2g}, A12=0), "
    )
    rows = read_csv_text(render_tests_csv(analyse(runs)))
    assert [(r["metric"], r["other"]) for r in rows[:4]] == [
        ("hypervolume", "fa"),
        ("hypervolume", "cs"),
        ("best balanced reduction %", "fa"),
        ("best balanced reduction %", "cs"),
    ]
    hv_fa = rows[0]
    assert float(hv_fa["median"]) == np.median(hv("hcsfa")) and float(hv_fa["median_other"]) == np.median(hv("fa"))


def read_csv_text(text):
    import csv
    import io

    return list(csv.DictReader(io.StringIO(text)))


def test_a12_is_given_to_two_digits_in_the_sentence_and_the_table():
    # 6 vs 6, one pair reversed: U = 35, A12 = 35/36 = 0.9722 -> "0.97"; two-sided exact p: orderings with
    # U >= 35 are the separated one and the one with the middle pair swapped: p = 2 x 2/924 = 0.0043.
    # Holm over 6 tests: the other five are separated (2/924 each) and smaller; the largest p's adjusted
    # value is the running maximum, max(6 x 2/924, ..., 1 x 4/924) = 12/924 = 0.013 < 0.05: significant
    runs = []
    for s in range(1, 7):
        runs.append(fake_run("hcsfa", s, 0.50 + 0.01 * s, 50.0 + s, [50.0 + s] * 3))
        runs.append(fake_run("cs", s, 0.40 + 0.01 * s + (0.055 if s == 6 else 0.0), 40.0 + s, [40.0 + s] * 3))
    lines = _lines(runs)  # CS 0.41..0.45 and 0.515, H-CS-FA 0.51..0.56: only (0.51, 0.515) reversed
    assert (
        f"- hypervolume: highest median H-CS-FA (0.535); H-CS-FA (median 0.535) is significantly better than CS "
        f"(p_Holm={12 / 924:.2g}, A12=0.97)."
    ) in lines
    row = next(line for line in lines if line.startswith("| hypervolume | p="))
    assert row.startswith(f"| hypervolume | p={4 / 924:.2g}, p_Holm={12 / 924:.2g}, A12=0.97 [")
    assert row.endswith("]: **better** |")
    lo, hi = map(float, row.split("A12=0.97 [")[1].split("]")[0].split(", "))
    assert lo <= 35 / 36 <= hi == 1.0  # the resamples without the reversed pair give 1


# --- sentences and their structure --------------------------------------------------------------


@pytest.mark.parametrize("better, worse, outcome", [("hcsfa", "cs", "better"), ("cs", "hcsfa", "worse")])
def test_significance_line_counts_each_outcome(better, worse, outcome):
    lines = _lines(sample_runs(8, better, worse))
    found = "(case 3 hypervolume; case 3 best balanced reduction %; case 3 smallest reduction of the reported design %)"
    counts = {"better": f"3 {found}", "worse": "0"} if outcome == "better" else {"better": "0", "worse": f"3 {found}"}
    assert (
        f"- H-CS-FA against CS (3 case x measure comparisons): significantly better in {counts['better']}, "
        f"significantly worse in {counts['worse']}, no significant difference in 0."
    ) in lines
    k = next(i for i, x in enumerate(lines) if x.startswith("- H-CS-FA against CS ("))
    assert lines[k + 1] == ""  # the block ends with a blank line


def test_the_report_is_laid_out_line_by_line_with_its_figures():
    study = analyse(sample_runs(5))
    lines = render_markdown(study, {3: {"box": "b3.png", "convergence": "c3.png"}}).splitlines()
    k = lines.index("## Verdict")
    assert lines[k + 1] == "" and lines[k + 2].startswith("**In short**")
    k = lines.index("**Case 3** (F_shx, F_shy, M_sh):")
    # 5 vs 5: 2/252 = 0.0079, Holm over 6 tests 12/252 = 0.048 < 0.05: differences can be significant
    assert lines[k + 1] == (
        "- With 5 runs of each algorithm the smallest two-sided p any test here can give is "
        "0.0079, and 0.048 after Holm's adjustment over the case's 6 tests."
    )
    assert lines[k + 5].startswith("- single objectives of the reported design") and lines[k + 6] == ""
    k = lines.index("## Case 3: F_shx, F_shy, M_sh")
    assert lines[k + 1] == "" and lines[k + 2].startswith("| algorithm | runs |")
    r = lines.index("Reduction (%) of each objective by the run's reported design:")
    assert lines[r - 1] == "" and lines[r + 1] == "" and lines[r + 2] == "| algorithm | F_shx | F_shy | M_sh |"
    assert (
        lines[r + 3] == "|---|---|---|---|"
        and lines[r + 6] == ""
        and lines[r + 7].startswith("Kruskal-Wallis across CS, H-CS-FA")  # the omnibus table: 6 metrics
        and lines[r + 9 : r + 11] == ["| metric | H | p |", "|---|---|---|"]
        and lines[r + 17] == ""
        and lines[r + 18].startswith("Mann-Whitney U, H-CS-FA against each algorithm")
    )
    assert lines[-3:] == ["![box plots, case 3](figures/b3.png)", "", "![convergence, case 3](figures/c3.png)"]
    assert lines.count("## Case 3: F_shx, F_shy, M_sh") == 1


def test_winners_of_two_cases_are_listed_apart():
    runs = sample_runs(3)  # H-CS-FA above CS in case 3
    other = sample_runs(3, better="cs", worse="hcsfa")
    names = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4")  # case 1, docs/conventions.md
    for r in other:
        r.update(case=1, objective_names=list(names), reduction_percent=dict.fromkeys(names, 20.0))
    lines = _lines(runs + other)
    assert "- hypervolume: CS in case 1; H-CS-FA in case 3." in lines


def test_certificate_sentence_of_two_algorithms_and_three_decimals():
    results = []
    for alg, gaps in (("cs", [1.23456, 1.23456, 1.23456]), ("hcsfa", [0.5, 0.5, 0.5])):
        for seed, gap in enumerate(gaps, start=1):
            r = fake_run(alg, seed, 0.5, 90.0, [90.0, 90.0, 90.0])
            r["certificate"] = {"lengths": {}, "bound_percent": 95.0, "design_percent": 95.0 - gap, "gap_points": gap}
            r["buildability"] = {"buildable": (alg == "cs") == (seed == 1), "links": {}}
            results.append(r)
    lines = _lines(results)
    assert (
        "- Certificate: CS's Case-3 design is a median 1.235 points below the best possible at its lengths; "
        "H-CS-FA's Case-3 design is a median 0.5 points below the best possible at its lengths."
    ) in lines
    assert any(x.endswith("docs/counterweights.md): CS 1 of 3; H-CS-FA 2 of 3.") for x in lines)
    assert not any(x.startswith("- Certificate") for x in _lines(sample_runs(3)))  # no certificate: no sentence


def test_p_holm_equal_to_alpha_is_not_significant_and_is_said_so():
    runs = sample_runs(5)
    floor = analyse(runs).cases[0].smallest_p_holm  # 6 x 2/252
    assert floor == pytest.approx(12 / 252, rel=1e-12)
    study = analyse(runs, alpha=floor)
    assert not any(c.significant for c in study.cases[0].comparisons) and study.alpha == floor
    text = render_markdown(study)
    assert "**No difference can be significant in case 3**" in text
    assert "**no difference can be significant at alpha = " in text


def test_alpha_is_passed_to_every_case_and_a_tiny_alpha_needs_more_than_100_runs():
    study = analyse(sample_runs(5), alpha=0.01)  # 12/252 = 0.048 > 0.01: nothing significant
    assert study.alpha == 0.01 and not any(c.significant for c in study.cases[0].comparisons)
    # alpha = 1e-40: even 100 runs each (p about 1e-34) cannot reach it; no run count is promised
    line = next(x for x in _lines(sample_runs(5), alpha=1e-40) if x.startswith("- With 5 runs"))
    assert line.endswith("**no difference can be significant at alpha = 1e-40 in this case, whatever the runs**.")


def test_three_algorithms_of_three_runs_cap_the_holm_floor_at_one():
    runs = sample_runs(3) + [fake_run("fa", s, 0.1, 10.0, [5.0, 5.0, 5.0]) for s in (1, 2, 3)]
    case = analyse(runs).cases[0]
    assert case.smallest_p == pytest.approx(0.1) and case.smallest_p_holm == 1.0  # 12 x 0.1 = 1.2, at most 1
    assert any("and 1 after Holm's adjustment over the case's 12 tests" in x for x in _lines(runs))


def test_a_case_without_the_reference_or_without_runs_has_no_floor():
    case = analyse(sample_runs(3, better="fa", worse="cs")).cases[0]
    assert case.comparisons == () and math.isnan(case.smallest_p) and math.isnan(case.smallest_p_holm)
    empty = analyse_case(3, ())
    assert empty.objectives == CASE3 and empty.comparisons == () and math.isnan(empty.smallest_p_holm)
    assert analyse(sample_runs(3)).cases[0].groups[0].case == 3


def test_an_empty_study_and_runs_without_names():
    study = analyse([])
    assert study.cases == () and study.runs == 0 and study.budget == 1
    lines = render_markdown(study).splitlines()
    assert lines[2] == (
        "- Mechanism ?, bounds ?; 0 runs, seeds - (0 seeds); budget 1 objective evaluations per run "
        "(never exceeded; the evaluations each algorithm actually used are in the tables)."
    )
    runs = sample_runs(3)
    for r in runs:
        del r["mechanism"], r["bounds"]
    assert _lines(runs)[2].startswith("- Mechanism ?, bounds ?; 6 runs, seeds 1..3 (3 seeds); budget 100 ")
    assert exact_front_lines(study) == []


def test_header_states_how_the_hypervolume_is_computed():
    assert (
        "- Hypervolume: of each run's non-dominated archive, objectives divided by the original design's, "
        "reference point 1.1 in every objective (points outside contribute nothing); exact in 3 objectives, "
        "moocore's deterministic approximation in 8-9 (docs/study.md)."
    ) in _lines(sample_runs(3))


# --- a slider-crank study ------------------------------------------------------------------------

# ../shared/design.md §7: B2's case 1 is the 7 reaction components
B2_CASE1 = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N")


def test_a_slider_crank_study_names_its_linkage_and_its_case_objectives(tmp_path):
    runs = sample_runs(3)
    for r in runs:
        r.update(
            case=1,
            linkage="slider-crank",
            mechanism="B2",
            bounds="b2",
            objective_names=list(B2_CASE1),
            reduction_percent={n: 20.0 + k for k, n in enumerate(B2_CASE1)},
        )
    text = write_report(tmp_path, runs, figures=False)
    lines = text.splitlines()
    assert lines[2].startswith("- Mechanism B2 (slider-crank), bounds b2; 6 runs")
    assert "**Case 1** (X_O1, Y_O1, X_A, Y_A, X_B, Y_B, N):" in lines
    assert "| algorithm | X_O1 | Y_O1 | X_A | Y_A | X_B | Y_B | N |" in lines
    assert {r["metric"] for r in read_csv(tmp_path / "summary.csv")} == {
        *HEADLINE,
        *(f"{n} reduction %" for n in B2_CASE1),
    }
    # smallest reduction of the reported design: X_O1's 20
    assert "30 [30, 30]" not in text and "| CS | 3 | 100 |" in text
    # the linkage from the settings (study.json) when the runs do not say
    for r in runs:
        del r["linkage"]
    assert _lines(runs, settings={"linkage": "slider-crank"})[2].startswith("- Mechanism B2 (slider-crank), ")
    assert _lines(runs, settings={"linkage": "four-bar"})[2].startswith("- Mechanism B2, bounds b2")


def test_write_report_reads_the_settings_and_writes_plain_newlines(tmp_path):
    text = write_report(tmp_path, sample_runs(3), settings={"evaluations": 500, "mechanism": "B9"}, figures=False)
    assert text.splitlines()[2].startswith("- Mechanism B9, bounds b1; 6 runs, seeds 1..3 (3 seeds); budget 500 ")
    for name in ("summary.csv", "tests.csv"):
        assert "\r" not in (tmp_path / name).read_text() and (tmp_path / name).read_text().endswith("\n")
    assert "\r" not in render_summary_csv(analyse(sample_runs(3)))


def test_write_report_appends_the_exact_front_section(tmp_path, monkeypatch):
    from fourbar import benchmark
    from fourbar.balancing import exact_front
    from fourbar.design import DESIGN_VARIABLES

    seen = {}

    def front(layout, lengths, columns, scale, bounds, *, grid, points):
        seen.update(points=points, grid=grid, scale=scale, columns=columns)
        return SimpleNamespace(hypervolume=0.123456789, hypervolume_upper=0.5)

    monkeypatch.setattr(exact_front, "exact_front", front)
    box = {n: [float(lo), float(hi)] for n, (lo, hi) in zip(DESIGN_VARIABLES, benchmark.BOUNDS["b1"])}
    for n, v in zip(("L1", "L2", "L3", "L4"), benchmark.ORIGINAL[:4]):
        box[n] = [float(v), float(v)]
    run = fake_run("cs", 1, 0.3086419, 40.0, [30.0, 30.0, 30.0])  # one run: its own fields are read
    run.update(bounds_box=box, original_objectives={"F_shx": 2.0, "F_shy": 3.0, "M_sh": 4.0}, rpm=60.0)
    text = write_report(tmp_path, [run], figures=False)
    # docs/balancing.md: the exact Case-3 front on a 21 x 21 grid; at the run's crank speed
    assert seen["points"] == 21 and seen["grid"]["rpm"] == 60.0 and seen["scale"] == [2.0, 3.0, 4.0]
    assert seen["columns"] == [9, 10, 11]  # F_shx, F_shy, M_sh: the last three of B1's 12 responses
    assert "\n\n## Case 3 against the exact front at the fixed lengths\n\nThe lengths are fixed" in text
    assert "its hypervolume lies in [0.123457, 0.5] (same normalisation" in text
    # 0.3086419 to 6 decimals; 0.3086419 / 0.123456789 = 2.50000 to 4
    assert text.endswith("\n| CS | 0.308642 | 2.5 |\n")
    case1 = [dict(run, case=1, objective_names=list(CASE3))]
    assert exact_front_lines(analyse(case1)) == []  # no Case 3: no section


# --- numbers, metrics and curves -----------------------------------------------------------------


def test_number_formats_at_their_thresholds():
    assert format_number(1.23456789) == "1.2346"  # 4 decimals by default
    assert format_number(0.012345) == "0.0123"  # fixed decimals down to 1e-3 ...
    assert format_number(1e-3, 2) == "0" and format_number(0.00099) == "0.00099"  # ... scientific below it
    assert format_number(99999.5) == "99999.5" and format_number(1e5) == "1e+05"  # and from 1e5 up
    assert format_p(1e-4) == "0.0001" and format_p(1e-5) == "1.0e-05" and format_p(0.5) == "0.5"


def test_case_metrics_default_to_the_four_bars_case():
    # docs/conventions.md: case 3 minimises F_shx, F_shy, M_sh
    assert case_metrics(3) == HEADLINE + ("F_shx reduction %", "F_shy reduction %", "M_sh reduction %")
    assert case_metrics(3, ("N",)) == HEADLINE + ("N reduction %",)


def test_a_run_without_a_reduction_has_nan_metrics():
    r = fake_run("cs", 1, 0.5, None, [30.0, None, 20.0])
    m = run_metrics(r)
    assert math.isnan(m["F_shy reduction %"]) and math.isnan(m["best balanced reduction %"])
    assert m["F_shx reduction %"] == 30.0 and m["M_sh reduction %"] == 20.0 and m["hypervolume"] == 0.5


def test_convergence_curves_by_hand():
    runs = [fake_run("cs", 1, 0.5, 40.0, [30.0] * 3, evaluations=100)]
    runs[0]["convergence"]["balanced_ratio"] = [0.9, 0.25]  # at 10 and 100 evaluations
    (case,) = analyse(runs).cases
    curves = convergence_curves(case.groups[0], [0, 10, 50, 100])
    np.testing.assert_allclose(curves["best balanced reduction %"][0], [np.nan, 10.0, 10.0, 75.0])  # 100 (1 - x)
    np.testing.assert_allclose(curves["hypervolume"][0], [0.0, 0.0, 0.0, 0.5])
