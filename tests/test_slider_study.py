"""``fourbar study`` on the slider-crank (B2): the same driver, Dask, resume and report.

The report's numbers are recomputed here from the run files on disk (quartiles by
numpy, the tests by scipy.stats.mannwhitneyu, A12 by counting, Holm by its
definition, the hypervolume by counting grid cells), not by fourbar.experiments.report."""

import csv
import io
import itertools
import json

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

import fourbar
from fourbar.experiments import study
from tests.helpers import one_line_error, run_cli
from tests.reference import slider_crank_newton_euler as ne
from tests.test_slider_run import _hypervolume_by_cells

ALGORITHMS, SEEDS, BUDGET = ("cs", "hcsfa"), (1, 2, 3), 200
ARGV = [
    "study",
    "--linkage",
    "slider-crank",
    "--cases",
    "3",
    "--algorithms",
    *ALGORITHMS,
    "--seeds",
    "3",
    "--evaluations",
    str(BUDGET),
    "--workers",
    "2",
    "--quiet",
]


def _metrics(r):
    red = {n: r["reduction_percent"][n] for n in r["objective_names"]}
    return {
        "hypervolume": r["hypervolume"],
        "best balanced reduction %": r["balanced_reduction_percent"],
        "smallest reduction of the reported design %": min(red.values()),
        **{f"{n} reduction %": v for n, v in red.items()},
    }


def _holm(p):
    """Holm's step-down adjusted p-values, by the definition."""
    order = np.argsort(p)
    adjusted, running = np.empty(len(p)), 0.0
    for rank, k in enumerate(order):
        running = max(running, min(1.0, (len(p) - rank) * p[k]))
        adjusted[k] = running
    return adjusted


@pytest.mark.slow  # a Dask study: 5.5 s
def test_a_tiny_slider_crank_study_and_its_report(tmp_path, capsys):
    out = tmp_path / "study"
    code, _, err = run_cli(capsys, *ARGV, "--out", out)
    assert code == 0, err
    assert json.loads((out / "study.json").read_text())["settings"]["linkage"] == "slider-crank"
    runs = {}
    for a, s in itertools.product(ALGORITHMS, SEEDS):
        r = fourbar.load_result(study.run_path(out, 3, a, s))
        assert (r["linkage"], r["mechanism"], r["algorithm"], r["seed"]) == ("slider-crank", "B2", a, s)
        assert 0 < r["evaluations"] <= BUDGET and r["archive"]
        x = np.array(list(r["design"].values()))
        np.testing.assert_allclose([r["objectives"][n] for n in ne.RESPONSES], ne.objectives(x), rtol=1e-9)
        F0 = ne.objectives(ne.B2)[8:]
        V = np.array([[m["objectives"][n] for n in r["objective_names"]] for m in r["archive"]])
        # a study stores its archives in float32: a stored value s = fl32(v) has |s - v| <= u |v|,
        # u = 2^-24, so the run's float64 archive lies between V / (1 + u) and V / (1 - u); the
        # hypervolume falls as any objective grows, so the reported value lies between theirs
        u = 2.0**-24
        low, high = (_hypervolume_by_cells(V / (1 - k * u) / F0, 1.1) for k in (1, -1))
        assert low * (1 - 1e-12) <= r["hypervolume"] <= high * (1 + 1e-12)
        assert high - low <= 1e-5 * r["hypervolume"]  # the bracket is narrow enough to mean something
        runs[a, s] = r
    values = {
        a: {m: np.array([_metrics(runs[a, s])[m] for s in SEEDS]) for m in _metrics(runs[a, 1])} for a in ALGORITHMS
    }
    # summary.csv: the quartiles over the seeds of every metric
    summary = list(csv.DictReader(io.StringIO((out / "summary.csv").read_text())))
    assert {(row["algorithm"], row["metric"]) for row in summary} == {(a, m) for a in ALGORITHMS for m in values[a]}
    for row in summary:
        assert row["case"] == "3" and row["runs"] == "3"
        assert [float(row[k]) for k in ("q25", "median", "q75")] == pytest.approx(
            np.percentile(values[row["algorithm"]][row["metric"]], [25, 50, 75]), rel=1e-12, abs=0
        )
    # tests.csv: H-CS-FA against CS on every metric, Holm over the case's tests
    tests = list(csv.DictReader(io.StringIO((out / "tests.csv").read_text())))
    assert [(t["algorithm"], t["other"]) for t in tests] == [("hcsfa", "cs")] * len(values["cs"])
    p = []
    for t in tests:
        a, b = values["hcsfa"][t["metric"]], values["cs"][t["metric"]]
        u, pv = mannwhitneyu(a, b, alternative="two-sided", method="exact")
        a12 = np.mean([(x > y) + 0.5 * (x == y) for x in a for y in b])
        assert float(t["U"]) == u and float(t["p"]) == pytest.approx(pv, rel=1e-12)
        assert float(t["a12"]) == pytest.approx(a12, abs=1e-15)
        assert float(t["median"]) == np.median(a) and float(t["median_other"]) == np.median(b)
        p.append(pv)
    for t, ph in zip(tests, _holm(np.array(p))):
        assert float(t["p_holm"]) == pytest.approx(ph, rel=1e-12)
        assert t["significant"] == str(ph < 0.05)
    report = (out / "report.md").read_text()
    assert "Mechanism B2 (slider-crank), bounds b2; 6 runs, seeds 1..3" in report
    assert "## Case 3: F_shx, F_shy, M_sh" in report and "Mann-Whitney" in report
    # 3 runs against 3: the smallest exact two-sided p is 2 / C(6, 3) = 0.1
    assert "smallest two-sided p any test here can give is 0.1," in report
    for name in ("box_case3.png", "convergence_case3.png"):
        assert (out / "figures" / name).stat().st_size > 0
    # the same command again: every run is on disk, none runs again
    stamps = {p: p.stat().st_mtime_ns for p in (out / "runs").rglob("seed*.json")}
    code, _, err = run_cli(capsys, *ARGV, "--out", out)
    assert code == 0 and "6 of 6 runs already in" in err
    assert {p: p.stat().st_mtime_ns for p in (out / "runs").rglob("seed*.json")} == stamps


def test_a_slider_crank_mechanism_file_selects_the_study_linkage(tmp_path, capsys):
    from fourbar.cli import build_parser
    from fourbar.cli.common import _mechanism_from_args
    from fourbar.linkages.slider_crank import evaluate as sc

    f = tmp_path / "engine.toml"
    design = "\n".join(f"{n} = {float(v)!r}" for n, v in zip(sc.DESIGN_VARIABLES, ne.B2))
    f.write_text(f'[linkage]\ntype = "slider-crank"\n[design]\n{design}\n[motion]\nrpm = 1200\n')
    args = build_parser().parse_args(["study", "--mechanism", str(f), "--out", str(tmp_path / "s")])
    mech = _mechanism_from_args(args)
    assert (mech.linkage, mech.rpm, mech.name) == ("slider-crank", 1200.0, "engine")
    np.testing.assert_array_equal(mech.original, ne.B2)
    settings = study.study_settings(mech, 100, False, 10)
    assert settings["linkage"] == "slider-crank" and list(settings["original_design"]) == list(sc.DESIGN_VARIABLES)
    code, _, err = run_cli(capsys, "study", "--mechanism", f, "--linkage", "four-bar", "--out", tmp_path / "s")
    one_line_error(code, err, "is a slider-crank but --linkage says four-bar")
    code, _, err = run_cli(
        capsys, "study", "--linkage", "slider-crank", "--min-transmission-angle", "40", "--out", tmp_path / "s"
    )
    one_line_error(code, err, "--min-transmission-angle is for the four-bar")
    code, _, err = run_cli(capsys, "study", "--linkage", "slider-crank", "--bounds", "b1", "--out", tmp_path / "s")
    one_line_error(code, err, "bounds b1 are the four-bar's")
    assert not (tmp_path / "s").exists()
