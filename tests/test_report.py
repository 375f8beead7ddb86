"""The study report from small synthetic result dicts: cells, CSV values and verdicts.

Expected values are recomputed here from the run dicts with numpy (quartiles of the
right field) or counted by hand (exact Mann-Whitney p of separated samples), never
taken from fourbar.experiments.report itself.
"""

import csv
import io
import math
import re

import numpy as np
import pytest

from fourbar.experiments.report import write_report

# Case 3's objectives, from docs/conventions.md, Objective (not from the code under test)
CASE3 = ("F_shx", "F_shy", "M_sh")
# the metric names the report and summary.csv must share, case 3
CASE3_METRICS = {
    "hypervolume",
    "best balanced reduction %",
    "smallest reduction of the reported design %",
    "F_shx reduction %",
    "F_shy reduction %",
    "M_sh reduction %",
}


def fake_run(algorithm, seed, hypervolume, balanced, reductions, evaluations=100, case=3):
    """A result dict with the fields the report reads (as fourbar.experiments.run.run_optimization writes them)."""
    names = CASE3 if case == 3 else ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4")
    ratio = None if balanced is None else 1 - balanced / 100
    return {
        "case": case,
        "algorithm": algorithm,
        "seed": seed,
        "objective_names": list(names),
        "reduction_percent": dict(zip(names, reductions)),
        "hypervolume": hypervolume,
        "balanced_reduction_percent": balanced,
        "evaluations": evaluations,
        "balanced": False,
        "archive_info": {"size": 4 + seed, "pruned": seed == 1, "cap": 2000},
        "wall_time_s": 0.1 * seed,
        "mechanism": "B1",
        "bounds": "b1",
        "convergence": {
            "evaluations": [10, evaluations],
            "balanced_ratio": [1.0, ratio],
            "hypervolume": [
                {"evaluations": 0, "hypervolume": 0.0},
                {"evaluations": evaluations, "hypervolume": hypervolume},
            ],
        },
    }


def sample_runs(seeds, better="hcsfa", worse="cs"):
    """``better``'s runs all above ``worse``'s in every metric (separated samples)."""
    rng = np.random.default_rng(7)
    runs = []
    for alg, base in ((better, 1.0), (worse, 0.0)):
        for s in range(1, seeds + 1):
            u = rng.uniform(0, 0.9, size=5)  # below the gap of 1 between the two groups
            runs.append(
                fake_run(
                    alg,
                    s,
                    hypervolume=0.5 + 0.2 * (base + u[0]),
                    balanced=40 + 10 * (base + u[1]),
                    reductions=[30 + 10 * (base + x) for x in u[2:]],
                )
            )
    return runs


def metric_values(runs, algorithm, metric):
    """The metric straight from the result dicts' fields."""
    rs = [r for r in runs if r["algorithm"] == algorithm]
    if metric == "hypervolume":
        v = [r["hypervolume"] for r in rs]
    elif metric == "best balanced reduction %":
        v = [np.nan if r["balanced_reduction_percent"] is None else r["balanced_reduction_percent"] for r in rs]
    elif metric == "smallest reduction of the reported design %":
        v = [min(r["reduction_percent"][n] for n in CASE3) for r in rs]
    else:
        v = [r["reduction_percent"][metric.split()[0]] for r in rs]
    return np.array(v, dtype=np.float64)


def read_csv(path):
    return list(csv.DictReader(io.StringIO(path.read_text())))


def table_row(text, heading_start, label):
    """The cells of the row ``label`` in the first table after a line starting with ``heading_start``."""
    block = text[text.index(heading_start) :]
    for line in block.splitlines():
        if line.startswith(f"| {label} |"):
            return [c.strip() for c in line.strip("|").split("|")]
    raise AssertionError(f"no row {label!r} after {heading_start!r}")


def parse_cell(cell):
    """ "median [q25, q75]" -> (q25, median, q75)."""
    med, lo, hi = map(float, re.fullmatch(r"(\S+) \[(\S+), (\S+)\]", cell).groups())
    return lo, med, hi


def test_summary_csv_holds_the_quartiles_of_each_metric(tmp_path):
    runs = sample_runs(5)
    runs[0]["balanced_reduction_percent"] = None  # hcsfa seed 1 without a value
    write_report(tmp_path, runs, figures=False)
    rows = read_csv(tmp_path / "summary.csv")
    assert {r["metric"] for r in rows} == CASE3_METRICS
    assert len(rows) == 2 * len(CASE3_METRICS)
    for row in rows:
        v = metric_values(runs, row["algorithm"], row["metric"])
        assert row["case"] == "3" and int(row["runs"]) == 5
        got = [float(row[k]) for k in ("q25", "median", "q75")]
        if np.all(np.isfinite(v)):
            assert got == list(np.percentile(v, [25, 50, 75]))  # exact: plain floats written by repr
        else:
            assert all(math.isnan(g) for g in got)  # a run without a value: no summary


def test_report_cells_are_the_medians_and_iqr_of_the_right_field(tmp_path):
    runs = sample_runs(5)
    text = write_report(tmp_path, runs, figures=False)
    assert text == (tmp_path / "report.md").read_text()
    for alg, label in (("hcsfa", "H-CS-FA"), ("cs", "CS")):
        cells = table_row(text, "## Case 3", label)
        assert cells[1] == "5" and cells[2] == "100"  # runs, evaluations
        for k, metric in enumerate(
            ("hypervolume", "best balanced reduction %", "smallest reduction of the reported design %"), start=3
        ):
            np.testing.assert_allclose(
                parse_cell(cells[k]), np.percentile(metric_values(runs, alg, metric), [25, 50, 75]), atol=0.51e-4
            )  # 4 decimals
        archive = [r["archive_info"]["size"] for r in runs if r["algorithm"] == alg]
        assert float(cells[6]) == np.median(archive) and cells[7] == "1"  # one pruned run (seed 1)
        reductions = table_row(text, "Reduction (%) of each objective", label)
        for k, name in enumerate(CASE3, start=1):
            np.testing.assert_allclose(
                parse_cell(reductions[k]),
                np.percentile(metric_values(runs, alg, f"{name} reduction %"), [25, 50, 75]),
                atol=0.51e-3,
            )  # 3 decimals


@pytest.mark.parametrize("better, worse, outcome", [("hcsfa", "cs", "better"), ("cs", "hcsfa", "worse")])
def test_verdict_direction_of_clearly_separated_runs(tmp_path, better, worse, outcome):
    runs = sample_runs(8, better, worse)
    text = write_report(tmp_path, runs, figures=False)
    p = 2 / math.comb(16, 8)  # exact two-sided p of completely separated 8 vs 8
    rows = read_csv(tmp_path / "tests.csv")
    assert {r["metric"] for r in rows} == CASE3_METRICS
    for r in rows:
        assert (r["algorithm"], r["other"], r["n"], r["n_other"]) == ("hcsfa", "cs", "8", "8")
        assert float(r["p"]) == pytest.approx(p, rel=1e-9)
        assert float(r["p_holm"]) == pytest.approx(6 * p, rel=1e-9)  # 6 equal p-values: all 6 p
        assert float(r["a12"]) == (1.0 if outcome == "better" else 0.0)
        assert float(r["U"]) == (64.0 if outcome == "better" else 0.0)
        assert int(r["direction"]) == (1 if outcome == "better" else -1)
        assert r["significant"] == "True" and r["outcome"] == outcome
    cell = table_row(text, "Mann-Whitney U, H-CS-FA against each", "hypervolume")[1]
    a12 = "1 [1, 1]" if outcome == "better" else "0 [0, 0]"  # separated in every bootstrap resample too
    assert cell.endswith(f"A12={a12}: **{outcome}**")
    # the omnibus test over the two algorithms: Kruskal-Wallis of 8 vs 8 separated runs
    H = table_row(text, "Kruskal-Wallis across", "hypervolume")
    assert float(H[1]) == pytest.approx(12 / (16 * 17) * (100**2 / 8 + 36**2 / 8) - 3 * 17, rel=1e-3)
    assert "H-CS-FA (median" in text and f"is significantly {outcome} than CS" in text
    assert f"significantly {outcome} in 3 (case 3 hypervolume; case 3 best balanced reduction %" in text
    assert "no difference can be significant" not in text.lower()
    winner = "H-CS-FA" if better == "hcsfa" else "CS"
    assert f"- hypervolume: {winner} in case 3." in text


def test_three_seeds_say_plainly_that_nothing_can_be_significant(tmp_path):
    text = write_report(tmp_path, sample_runs(3), figures=False)
    # separated runs, yet 3 vs 3 cannot go below p = 2 / C(6, 3) = 0.1
    assert "smallest two-sided p any test here can give is 0.1" in text
    assert "**no difference can be significant at alpha = 0.05 in this case, whatever the runs**" in text
    assert "**No difference can be significant in case 3**" in text
    assert "significantly better than" not in text
    # the highest median stands apart from the significance block, and says it is no test
    short = text[text.index("**In short**") : text.index("**Case 3**")]
    assert (
        short.index("not a test")
        < short.index("- hypervolume: H-CS-FA in case 3.")
        < short.index("Significant differences")
    )
    assert "Holm" not in short[: short.index("Significant differences")]


def test_title_names_only_the_algorithms_run_and_no_tests_without_the_reference(tmp_path):
    text = write_report(tmp_path, sample_runs(3, better="fa", worse="cs"), figures=False)
    assert text.splitlines()[0] == "# Study: FA and CS at equal budgets"
    assert "H-CS-FA was not run" in text and "Mann-Whitney U, " not in text
    assert read_csv(tmp_path / "tests.csv") == []
    assert "NSGA-II" not in text
    text = write_report(tmp_path, sample_runs(3), figures=False)
    assert text.splitlines()[0] == "# Study: CS and H-CS-FA at equal budgets"


def test_missing_value_shows_as_n_a_and_figures_are_drawn(tmp_path):
    runs = sample_runs(3)
    runs[0]["balanced_reduction_percent"] = None
    runs[0]["convergence"]["balanced_ratio"][-1] = None
    text = write_report(tmp_path, runs)
    assert table_row(text, "## Case 3", "H-CS-FA")[4] == "n/a [n/a, n/a]"
    for name in ("box_case3.png", "convergence_case3.png"):
        assert f"(figures/{name})" in text
        assert (tmp_path / "figures" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_four_seeds_raw_p_below_alpha_but_holm_makes_nothing_significant(tmp_path):
    text = write_report(tmp_path, sample_runs(4), figures=False)
    # 4 vs 4 separated: p = 2 / C(8, 4) = 0.029 < 0.05 in every test, but Holm over the
    # case's 6 tests gives at least 6 x 0.029 = 0.17; 5 runs: 6 x 2 / C(10, 5) = 0.048
    assert (
        "smallest two-sided p any test here can give is 0.029, and 0.17 after Holm's adjustment "
        "over the case's 6 tests: **no difference can be significant"
    ) in text
    assert "that takes at least 5 runs of each algorithm" in text
    rows = read_csv(tmp_path / "tests.csv")
    assert all(float(r["p"]) < 0.05 and r["significant"] == "False" for r in rows)


def test_certificate_table_and_sentence_are_the_runs_medians():
    from fourbar.experiments.report import analyse, render_markdown

    gaps = {"cs": [0.5, 1.5, 2.5], "hcsfa": [3.0, 4.0, 8.0]}
    results = []
    for alg, values in gaps.items():
        for seed, gap in enumerate(values, start=1):
            r = fake_run(alg, seed, 0.5, 90.0, [90.0, 90.0, 90.0])
            r["certificate"] = {"lengths": {}, "bound_percent": 95.0, "design_percent": 95.0 - gap, "gap_points": gap}
            results.append(r)
    md = render_markdown(analyse(results))
    assert "H-CS-FA's Case-3 design is a median 4 points below the best possible" in md
    assert "CS's Case-3 design is a median 1.5 points below" in md
    row = next(line for line in md.splitlines() if line.startswith("| H-CS-FA |") and "[" in line and "95" in line)
    assert row.split("|")[2].strip() == "4 [3.5, 6]"  # numpy's linear quartiles of 3, 4, 8


def test_exact_front_section_with_fixed_lengths_bounds_every_archive():
    """No archive of feasible designs dominates more than the true front: fraction <= upper/lower."""
    import re

    from fourbar import benchmark
    from fourbar.experiments.report import analyse, exact_front_lines
    from fourbar.experiments.run import run_optimization
    from fourbar.mechanism import Mechanism

    box = benchmark.BOUNDS["b1"].copy()
    box[:4] = np.column_stack([benchmark.ORIGINAL[:4]] * 2)
    mech = Mechanism("B1", benchmark.ORIGINAL.copy(), box, "fixed lengths")
    runs = [run_optimization(mech, 3, alg, 1, evaluations=1000) for alg in ("cs", "nsga2")]
    lines = exact_front_lines(analyse(runs), points=5)
    text = "\n".join(lines)
    low, high = map(float, re.search(r"lies in \[([0-9.]+), ([0-9.]+)\]", text).groups())
    assert 0 < low <= high
    fractions = [float(line.split("|")[3]) for line in lines if line.startswith("| CS") or line.startswith("| NSGA")]
    assert len(fractions) == 2
    assert all(0 < f <= high / low * (1 + 1e-6) for f in fractions)
    free = [dict(r, bounds_box={**r["bounds_box"], "L1": [0.09, 0.11]}) for r in runs]
    assert exact_front_lines(analyse(free)) == []  # lengths that move: no exact front


def test_buildable_counts_are_the_runs():
    from fourbar.experiments.report import analyse, render_markdown

    results = []
    for seed, ok in enumerate([True, False, False], start=1):
        r = fake_run("cs", seed, 0.5, 90.0, [90.0, 90.0, 90.0])
        r["buildability"] = {"buildable": ok, "links": {}}
        results.append(r)
    md = render_markdown(analyse(results))
    assert "counterweights in their regions" in md and "CS 1 of 3." in md


def test_certificate_quartiles_are_given_to_three_decimals():
    from fourbar.experiments.report import analyse, render_markdown

    results = []
    for seed, gap in enumerate([0.12344, 1.23456, 2.5], start=1):
        r = fake_run("cs", seed, 0.5, 90.0, [90.0, 90.0, 90.0])
        r["certificate"] = {"lengths": {}, "bound_percent": 95.0, "design_percent": 95.0 - gap, "gap_points": gap}
        results.append(r)
    md = render_markdown(analyse(results))
    row = next(line for line in md.splitlines() if line.startswith("| CS |") and "[" in line and "95" in line)
    # numpy's linear quartiles of 0.12344, 1.23456, 2.5: 0.679, 1.23456, 1.86728
    assert row.split("|")[2].strip() == "1.235 [0.679, 1.867]"
    for r, gap in zip(results, [0.1, 0.1469, 3.0]):  # quartiles 0.12345, 0.1469, 1.57345
        r["certificate"]["gap_points"] = gap
    md = render_markdown(analyse(results))
    row = next(line for line in md.splitlines() if line.startswith("| CS |") and "[" in line and "95" in line)
    assert row.split("|")[2].strip() == "0.147 [0.123, 1.573]"


def test_step_curve_by_hand():
    from fourbar.experiments.report import step_curve

    got = step_curve([10, 20], [1.0, 2.0], [0, 9, 10, 15, 20, 30])
    np.testing.assert_array_equal(got, [np.nan, np.nan, 1.0, 1.0, 2.0, 2.0])  # NaN before the first record


def test_case_figures_are_drawn_with_their_titles_labels_and_medians(tmp_path, monkeypatch):
    from fourbar import plots
    from fourbar.experiments.report import analyse, draw_case_figures

    calls = {}
    monkeypatch.setattr(
        plots, "box_plots_figure", lambda path, data, labels, title: calls.update(box=(path, data, labels, title))
    )
    monkeypatch.setattr(
        plots,
        "bands_figure",
        lambda path, grid, panels, xlabel, title: calls.update(bands=(path, grid, panels, xlabel, title)),
    )
    runs = [fake_run("cs", s, hv, 40.0, [30.0, 30.0, 30.0]) for s, hv in ((1, 0.5), (2, 0.6), (3, 0.7))]
    (case,) = analyse(runs).cases
    names = draw_case_figures(tmp_path, case, 100)
    assert names == {"box": "box_case3.png", "convergence": "convergence_case3.png"}
    path, data, labels, title = calls["box"]
    assert path == tmp_path / "figures" / "box_case3.png" and labels == ["CS"]
    assert title == "Case 3: across seeds (larger is better)"
    path, grid, panels, xlabel, title = calls["bands"]
    assert path == tmp_path / "figures" / "convergence_case3.png"
    assert (xlabel, title) == ("objective evaluations", "Case 3: convergence")
    np.testing.assert_array_equal(grid, np.linspace(0, 100, 201))
    assert [h for h, _ in panels] == [
        "archive hypervolume (median, IQR band)",
        "best balanced reduction % (median, IQR band)",
    ]
    ((label, lo, med, hi),) = panels[0][1]
    assert label == "CS"
    # hypervolume 0 until the runs' last record at 100 evaluations, then 0.5, 0.6, 0.7
    np.testing.assert_allclose([lo[-1], med[-1], hi[-1]], [0.55, 0.6, 0.65], rtol=1e-12)
    assert med[-2] == 0.0


@pytest.mark.parametrize("better, wins, word", [("hcsfa", "3 / 0", "better"), ("cs", "0 / 3", "worse")])
def test_five_separated_seeds_give_significant_verdicts_by_hand(tmp_path, better, wins, word):
    """5 runs against 5, separated: U = 25 or 0, p = 2 / C(10, 5) = 2/252, Holm over the case's
    6 tests: 6 x 2/252 = 0.048 < 0.05, so every test is significant, A12 = 1 or 0."""
    worse = "cs" if better == "hcsfa" else "hcsfa"
    text = write_report(tmp_path, sample_runs(5, better=better, worse=worse), figures=False)
    lines = text.splitlines()
    assert "## Verdict" in lines
    a12 = "1" if better == "hcsfa" else "0"
    assert (
        f"- single objectives of the reported design: H-CS-FA significantly better / worse in {wins} of 3 against CS."
    ) in lines
    interval = "[1, 1]" if a12 == "1" else "[0, 0]"
    assert f"| F_shx reduction % | p=0.0079, p_Holm=0.048, A12={a12} {interval}: **{word}** |" in lines
    assert f"is significantly {word} than CS (p_Holm=0.048, A12={a12})." in text
    n_better, n_worse = ("3", "0") if word == "better" else ("0", "3")
    assert (
        f"significantly better in {n_better}"
        + (
            " (case 3 hypervolume; case 3 best balanced reduction %; "
            "case 3 smallest reduction of the reported design %)"
            if word == "better"
            else ""
        )
        + f", significantly worse in {n_worse}"
    ) in text
    rows = list(csv.reader(io.StringIO((tmp_path / "tests.csv").read_text())))
    # docs/study.md: sizes, medians, U, p, adjusted p, A12, direction, significance, outcome
    assert rows[0] == [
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
    assert len(rows) == 7
    for row in rows[1:]:
        assert row[:6] == ["3", row[1], "hcsfa", "cs", "5", "5"]
        assert float(row[8]) == (25.0 if word == "better" else 0.0)
        assert float(row[9]) == pytest.approx(2 / 252, rel=1e-12)
        assert float(row[10]) == pytest.approx(12 / 252, rel=1e-12)
        # A12 and its bootstrap interval: separated runs stay separated in every resample
        want = (
            ["1.0", "1", "True", "better", "1.0", "1.0"]
            if word == "better"
            else ["0.0", "-1", "True", "worse", "0.0", "0.0"]
        )
        assert row[11:] == want


def test_missing_numbers_show_as_n_a():
    from fourbar.experiments.report import format_number, format_p

    assert [format_p(None), format_p(math.nan), format_p(math.inf)] == ["n/a"] * 3
    assert [format_number(None), format_number(math.nan)] == ["n/a"] * 2
    assert format_p(0.047619) == "0.048" and format_number(0.0001234) == "0.0001234"


def test_unequal_run_counts_and_a_powerless_case_by_hand(tmp_path):
    """H-CS-FA 5 runs, CS 4, FA 3. Smallest p: 5 against 4 separated, 2 / C(9, 4) = 0.016; Holm over
    6 measures x 2 others = 12 tests: 0.19 >= 0.05, so nothing can be significant; 12 tests need
    C(2n, n) > 480 (C(10, 5) = 252, C(12, 6) = 924): 6 runs each."""
    runs = [r for r in sample_runs(5) if not (r["algorithm"] == "cs" and r["seed"] == 5)]
    runs += [fake_run("fa", s, 0.1, 10.0, [5.0, 5.0, 5.0]) for s in (1, 2, 3)]
    lines = write_report(tmp_path, runs, figures=False).splitlines()
    assert (
        "- With 3 to 5 runs per algorithm the smallest two-sided p any test here can give is 0.016, and 0.19 "
        "after Holm's adjustment over the case's 12 tests: **no difference can be significant at alpha = 0.05 "
        "in this case, whatever the runs**; that takes at least 6 runs of each algorithm."
    ) in lines
    assert any(line.startswith("- **No difference can be significant in case 3**") for line in lines)
    for other in ("FA", "CS"):
        assert (
            f"- H-CS-FA against {other} (3 case x measure comparisons): significantly better in 0, "
            "significantly worse in 0, no significant difference in 3."
        ) in lines
    assert "- Mode: multi-objective (the paper rule, Algorithm 2, for FA/CS/H-CS-FA)." in lines
    assert (
        "- single objectives of the reported design: H-CS-FA significantly better / worse in 0 / 0 of 3 "
        "against FA; 0 / 0 of 3 against CS."
    ) in lines


# --- The report's sentences as docs/study.md §6 describes them; every number in them by hand. ---


def _header(runs, settings=None):
    from fourbar.experiments.report import analyse, render_markdown

    return render_markdown(analyse(runs, settings)).split("## Verdict")[0].splitlines()


def test_header_states_mechanism_bounds_runs_seeds_and_budget_from_the_settings():
    runs = sample_runs(3)  # seeds 1..3 of H-CS-FA and CS: 6 runs, each of 100 evaluations
    lines = _header(runs, {"evaluations": 500, "mechanism": "B9", "bounds": "b1-wide", "balanced": False})
    assert lines[0] == "# Study: CS and H-CS-FA at equal budgets" and lines[1] == ""
    assert lines[2] == (
        "- Mechanism B9, bounds b1-wide; 6 runs, seeds 1..3 (3 seeds); budget 500 objective "
        "evaluations per run (never exceeded; the evaluations each algorithm actually used are in "
        "the tables)."
    )
    # without settings: the first run's mechanism and bounds, the largest evaluations used as the budget
    runs[2]["evaluations"] = 120
    lines = _header(runs)
    assert lines[2].startswith("- Mechanism B1, bounds b1; 6 runs, seeds 1..3 (3 seeds); budget 120 objective ")
    assert (
        "- Best balanced reduction: max over the archive of the smallest reduction of the case's objectives, "
        "i.e. 100 (1 - min over designs of max_j F_j/F_j(original))."
    ) in lines
    assert (
        "- Cells are median [25th percentile, 75th percentile] over the seeds (n/a when a run has no value); "
        "larger is better everywhere."
    ) in lines
    assert lines[-1] == ""


def test_mode_lines_name_each_rule_and_the_reported_design():
    runs = sample_runs(3) + [fake_run("nsga2", s, 0.6, 45.0, [35.0, 35.0, 35.0]) for s in (1, 2, 3)]
    lines = _header(runs)
    assert lines[0] == "# Study: CS, H-CS-FA and NSGA-II at equal budgets"
    assert "- Mode: multi-objective (the paper rule, Algorithm 2, for CS/H-CS-FA; Pareto ranking for NSGA-II)." in lines
    assert (
        "- Reported design: CS/H-CS-FA: the best-so-far under Algorithm 2 (strict improvement in every "
        "objective); NSGA-II: the balanced member of everything it evaluated (smallest largest normalised "
        "objective)."
    ) in lines
    only_nsga2 = _header([r for r in runs if r["algorithm"] == "nsga2"])
    assert "- Mode: multi-objective (Pareto ranking for NSGA-II)." in only_nsga2
    # the balanced mode, taken from the runs when the settings do not say
    for r in runs:
        r["balanced"] = True
    paper = [r for r in runs if r["algorithm"] != "nsga2"]
    lines = _header(paper)
    assert "- Mode: **balanced** (each run minimises max_j F_j/F_j(original), one objective)." in lines
    assert "- Reported design: CS/H-CS-FA: the best-so-far (the smallest max ratio)." in lines
    assert "- Mode: multi-objective (the paper rule, Algorithm 2, for CS/H-CS-FA)." in _header(
        paper, {"balanced": False}
    )


def test_tests_line_says_how_the_reference_is_tested_or_why_not():
    lines = _header(sample_runs(3))
    assert (
        "- Tests: two-sided Mann-Whitney U (scipy.stats; exact when an algorithm has at most 8 runs), H-CS-FA "
        "against each algorithm; A12 = P(H-CS-FA > other) (+ ties/2; 0.5 = no tendency) with its 95 % "
        "percentile-bootstrap interval (2000 resamples, seeded); a difference is "
        "called significant when its Holm-adjusted p (over all tests of the case) is below alpha = 0.05. "
        "Before them, per case and measure, a Kruskal-Wallis test across all the algorithms (scipy.stats, "
        "unadjusted): whether any differs. The highest median is a description of the runs, not a test."
    ) in lines
    alone = _header([r for r in sample_runs(3) if r["algorithm"] == "hcsfa"])
    assert "- Tests: none; they compare H-CS-FA with each other algorithm, and H-CS-FA ran alone." in alone


def test_algorithm_table_row_by_hand():
    from fourbar.experiments.report import analyse, render_markdown

    runs = [
        fake_run("cs", s, hv, 40.0 + s, [30.0, 31.0, 32.0], evaluations=e)
        for s, hv, e in ((1, 0.5, 100), (2, 0.6, 120), (3, 0.7, 100))
    ]
    for r, t in zip(runs, (1.23456, 9.0, 0.5)):
        r["wall_time_s"] = t
    text = render_markdown(analyse(runs))
    header = (
        "| algorithm | runs | evaluations | hypervolume | best balanced reduction % | smallest reduction of the "
        "reported design % | archive size | pruned runs | wall time [s] |"
    )
    lines = text.splitlines()
    k = lines.index(header)
    assert lines[k + 1] == "|---|---|---|---|---|---|---|---|---|"
    # evaluations used 100 and 120; quartiles of 0.5, 0.6, 0.7 and of 41, 42, 43; smallest reduction 30;
    # archive sizes 5, 6, 7; seed 1 pruned; wall times' median 1.23456 to 3 decimals
    assert lines[k + 2] == ("| CS | 3 | 100, 120 | 0.6 [0.55, 0.65] | 42 [41.5, 42.5] | 30 [30, 30] | 6 | 1 | 1.235 |")
    assert lines[k + 3] == ""
    assert "Reduction (%) of each objective by the run's reported design:" in lines
    k = lines.index("| algorithm | F_shx | F_shy | M_sh |")
    assert lines[k + 1 : k + 3] == ["|---|---|---|---|", "| CS | 30 [30, 30] | 31 [31, 31] | 32 [32, 32] |"]


def test_reduction_cells_have_three_decimals_and_headline_cells_four():
    from fourbar.experiments.report import analyse, render_markdown

    runs = [fake_run("cs", s, 0.123456789, 41.23456789, [30.123456, 31.0, 32.0]) for s in (1, 2, 3)]
    lines = render_markdown(analyse(runs)).splitlines()
    assert next(line for line in lines if line.startswith("| CS | 3 |")).split(" | ")[3:5] == [
        "0.1235 [0.1235, 0.1235]",
        "41.2346 [41.2346, 41.2346]",
    ]
    assert "| CS | 30.123 [30.123, 30.123] | 31 [31, 31] | 32 [32, 32] |" in lines


def test_no_value_anywhere_gives_n_a_as_the_highest_median():
    from fourbar.experiments.report import analyse, render_markdown

    runs = sample_runs(3)
    for r in runs:
        r["balanced_reduction_percent"] = None
    lines = render_markdown(analyse(runs)).splitlines()
    assert "- best balanced reduction %: n/a." in lines  # In short
    assert any(
        line.startswith(
            "- best balanced reduction %: highest median n/a; H-CS-FA (median n/a) is "
            "not distinguishable from CS (p_Holm="
        )
        for line in lines
    )


def test_tests_table_header_and_rows_by_hand(tmp_path):
    text = write_report(tmp_path, sample_runs(5), figures=False)
    lines = text.splitlines()
    k = lines.index(
        "Mann-Whitney U, H-CS-FA against each algorithm (p, Holm-adjusted p, A12 [95 % bootstrap interval]; "
        "**better** / **worse** only when p_Holm < 0.05):"
    )
    assert lines[k + 1 : k + 4] == ["", "| metric | vs CS |", "|---|---|"]
    # 5 against 5 separated: p = 2/252 = 0.0079, Holm over 6 tests 12/252 = 0.048, A12 = 1, in every resample
    assert lines[k + 4] == "| hypervolume | p=0.0079, p_Holm=0.048, A12=1 [1, 1]: **better** |"
    # the omnibus table before it: ranks 6..10 against 1..5, H = 12/(10 11) (40^2/5 + 15^2/5) - 3 11
    j = lines.index("Kruskal-Wallis across CS, H-CS-FA (does any algorithm differ on the measure? unadjusted p):")
    assert lines[j + 2 : j + 4] == ["| metric | H | p |", "|---|---|---|"]
    H = 12 / 110 * (40**2 / 5 + 15**2 / 5) - 33
    assert lines[j + 4].startswith(f"| hypervolume | {H:.3f} |")
    # 6 metrics, and the table ends the file (no figures, no exact front)
    assert len(lines) == k + 4 + 6 and lines[-1].startswith("| M_sh reduction % | p=0.0079")
    assert lines[0] == "# Study: CS and H-CS-FA at equal budgets"


def test_case_verdict_heading_names_the_case_objectives_and_the_in_short_block():
    from fourbar.experiments.report import analyse, render_markdown

    lines = render_markdown(analyse(sample_runs(5))).splitlines()
    assert "**Case 3** (F_shx, F_shy, M_sh):" in lines
    assert "## Case 3: F_shx, F_shy, M_sh" in lines
    k = lines.index(
        "**In short**: highest median over the seeds of hypervolume, best balanced reduction % and "
        "smallest reduction of the reported design % (a description of these runs, not a test):"
    )
    assert lines[k + 1 : k + 6] == [
        "",
        "- hypervolume: H-CS-FA in case 3.",
        "- best balanced reduction %: H-CS-FA in case 3.",
        "- smallest reduction of the reported design %: H-CS-FA in case 3.",
        "",
    ]
    assert lines[k + 6] == (
        "Significant differences (H-CS-FA against each algorithm on these measures; two-sided "
        "Mann-Whitney U, Holm-adjusted p < 0.05):"
    )
    assert lines[k + 7] == ""


def test_several_cases_are_named_together():
    from fourbar.experiments.report import analyse, render_markdown

    runs = sample_runs(3)
    other = sample_runs(3)
    names = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4")  # case 1, docs/conventions.md
    for r in other:
        r.update(case=1, objective_names=list(names), reduction_percent=dict.fromkeys(names, 20.0))
    lines = render_markdown(analyse(runs + other)).splitlines()
    assert "- hypervolume: H-CS-FA in cases 1, 3." in lines
    assert (
        "- **No difference can be significant in cases 1, 3**: with these numbers of runs the smallest attainable "
        "Holm-adjusted p is at least alpha (see the case below); the counts below are zero there whatever the "
        "runs."
    ) in lines


def test_exact_front_section_digits_by_hand(monkeypatch):
    """The section's numbers with the exact front stubbed (its own tests are in test_exact_front.py)."""
    from types import SimpleNamespace

    from fourbar import benchmark
    from fourbar.balancing import exact_front
    from fourbar.design import DESIGN_VARIABLES
    from fourbar.experiments.report import analyse, exact_front_lines

    seen = {}

    def front(layout, lengths, columns, scale, bounds, *, grid, points):
        seen.update(lengths=lengths, points=points)
        return SimpleNamespace(hypervolume=0.5, hypervolume_upper=0.123456789 * 5)

    monkeypatch.setattr(exact_front, "exact_front", front)
    box = {n: [float(lo), float(hi)] for n, (lo, hi) in zip(DESIGN_VARIABLES, benchmark.BOUNDS["b1"])}
    for n, v in zip(("L1", "L2", "L3", "L4"), benchmark.ORIGINAL[:4]):
        box[n] = [float(v), float(v)]
    runs = [fake_run("cs", s, hv, 40.0, [30.0, 30.0, 30.0]) for s, hv in ((1, 0.30864), (2, 0.2), (3, 0.4))]
    for r in runs:
        r.update(bounds_box=box, original_objectives=dict.fromkeys(CASE3, 1.0), rpm=60.0)
    lines = exact_front_lines(analyse(runs), points=7)
    assert seen["points"] == 7
    np.testing.assert_array_equal(seen["lengths"], benchmark.ORIGINAL[:4])
    assert lines[:2] == ["## Case 3 against the exact front at the fixed lengths", ""]
    assert (
        "The lengths are fixed, so the exact Pareto front of (F_shx, F_shy, M_sh) is computed by "
        "epsilon-constraint cone programs (7 x 7 grid, docs/balancing.md): its hypervolume lies in "
        "[0.5, 0.617284] (same normalisation as the archives'). Each algorithm's median archive hypervolume as "
        "a fraction of the lower value (at most upper/lower):"
    ) == lines[2]
    assert lines[3:6] == ["", "| algorithm | median hypervolume | fraction of the exact front |", "|---|---|---|"]
    # median 0.30864 / 0.5 = 0.61728 to 4 decimals
    assert lines[6:] == ["| CS | 0.30864 | 0.6173 |", ""]


def test_a_study_of_one_run_takes_its_mechanism_and_bounds():
    run = fake_run("cs", 4, 0.5, 40.0, [30.0, 30.0, 30.0])
    run.update(mechanism="B7", bounds="b1-wide")
    lines = _header([run])
    assert lines[0] == "# Study: CS at equal budgets"
    assert lines[2].startswith("- Mechanism B7, bounds b1-wide; 1 runs, seeds 4..4 (1 seeds); budget 100 ")
    assert "- Tests: none; they compare H-CS-FA with each other algorithm, and H-CS-FA was not run." in lines


def test_certificate_and_buildable_blocks_line_by_line():
    from fourbar.experiments.report import analyse, render_markdown

    results = []
    for seed, gap in enumerate([1.0, 2.0, 4.0], start=1):
        r = fake_run("cs", seed, 0.5, 90.0, [90.0, 90.0, 90.0])
        r["certificate"] = {"lengths": {}, "bound_percent": 96.0, "design_percent": 96.0 - gap, "gap_points": gap}
        r["buildability"] = {"buildable": seed != 2, "links": {}}
        results.append(r)
    lines = render_markdown(analyse(results)).splitlines()
    k = lines.index(
        "Certificate of the reported design at its own lengths: D its smallest reduction over the "
        "case's objectives, B the largest that any mass distribution within the bounds reaches at "
        "those lengths (a certified bound, docs/balancing.md), gap = B - D:"
    )
    # quartiles of the gaps 1, 2, 4 (numpy's linear rule): 1.5, 2, 3; of D = 95, 94, 92: 93, 94, 94.5
    assert lines[k + 1 : k + 6] == [
        "",
        "| algorithm | gap B - D [points] | best possible B % | design D % |",
        "|---|---|---|---|",
        "| CS | 2 [1.5, 3] | 96 [96, 96] | 94 [93, 94.5] |",
        "",
    ]
    assert lines[k + 6 :] == [
        "Reported designs buildable as the original links plus counterweights in their "
        "regions (`buildability` of each result.json, docs/counterweights.md): CS 2 of 3."
    ]
    assert "- Certificate: CS's Case-3 design is a median 2 points below the best possible at its lengths." in lines


def test_convergence_csv_puts_every_run_on_one_evaluation_grid(tmp_path):
    """Long format, one grid of 101 points over the budget for every algorithm; each value
    the run's last checkpoint at or before the point (fake_run: balanced 0 % from 10
    evaluations, its final figure from 100; hypervolume 0 from 0, its final from 100)."""
    runs = sample_runs(3)
    write_report(tmp_path, runs, figures=False)
    rows = read_csv(tmp_path / "convergence.csv")
    assert len(rows) == len(runs) * 101
    grid = sorted({int(r["evaluations"]) for r in rows})
    assert grid[0] == 0 and grid[-1] == 100 and len(grid) == 101
    for run in runs:
        mine = {
            int(r["evaluations"]): r
            for r in rows
            if r["algorithm"] == run["algorithm"] and int(r["seed"]) == run["seed"]
        }
        assert mine[5]["best_balanced_reduction_percent"] == ""  # before its first checkpoint
        assert float(mine[50]["best_balanced_reduction_percent"]) == 0.0
        assert float(mine[100]["best_balanced_reduction_percent"]) == pytest.approx(run["balanced_reduction_percent"])
        assert float(mine[99]["hypervolume"]) == 0.0 and float(mine[100]["hypervolume"]) == run["hypervolume"]
