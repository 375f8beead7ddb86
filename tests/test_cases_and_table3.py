"""The paper's three cases fixed against the brief, and Table 3 recomputed from the run files.

Expected values are written here literally from ``docs/conventions.md`` (Responses:
the response order; Objective: the cases) and the paper's Table 3 layout, and recomputed from
the Newton-Euler oracle; nothing is read from the code under test.
"""

import csv
import json

import numpy as np
import pytest

from fourbar.io import UsageError
from tests.experiments_api import CASES, builtin, case_problem, reproduce, run_optimization
from tests.reference import newton_euler

DESIGN_VARIABLES = [
    "L1",
    "L2",
    "L3",
    "L4",
    "alpha1",
    "alpha2",
    "alpha3",
    "m1",
    "m2",
    "m3",
    "J1",
    "J2",
    "J3",
    "d1",
    "d2",
    "d3",
]  # docs/conventions.md, the paper's eq. 50

# docs/conventions.md: "Response order wherever a vector of the 12 responses appears"
RESPONSES = ["X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh"]
# docs/conventions.md: "Case 1: the 8 reaction components. Case 2: the 8 reactions and M1. Case 3: F_shx, F_shy, M_sh."
CASE_OBJECTIVES = {
    1: ["X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4"],
    2: ["X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1"],
    3: ["F_shx", "F_shy", "M_sh"],
}
# The paper's Table 3: FA, CS, H-CS-FA for each case on the Table-1 bounds, then
# H-CS-FA in Case 3 on the wide (Table-2) bounds.
TABLE3_RUNS = [
    ("case1-fa", 1, "fa", "b1", "Case 1 FA"),
    ("case1-cs", 1, "cs", "b1", "Case 1 CS"),
    ("case1-hcsfa", 1, "hcsfa", "b1", "Case 1 H-CS-FA"),
    ("case2-fa", 2, "fa", "b1", "Case 2 FA"),
    ("case2-cs", 2, "cs", "b1", "Case 2 CS"),
    ("case2-hcsfa", 2, "hcsfa", "b1", "Case 2 H-CS-FA"),
    ("case3-fa", 3, "fa", "b1", "Case 3 FA"),
    ("case3-cs", 3, "cs", "b1", "Case 3 CS"),
    ("case3-hcsfa", 3, "hcsfa", "b1", "Case 3 H-CS-FA"),
    ("case3-hcsfa-b1-wide", 3, "hcsfa", "b1-wide", "Case 3 H-CS-FA (wide)"),
]


CERTIFICATE_KEYS = ["design_percent", "bound_percent", "gap_points"]
CERTIFICATE_TITLES = [
    "certificate: design D %",
    "certificate: best possible at its lengths B %",
    "certificate: gap B - D [points]",
]


def test_the_cases_are_the_briefs():
    assert {c: list(v) for c, v in CASES.items()} == CASE_OBJECTIVES


@pytest.mark.parametrize("case", [1, 2, 3])
def test_case_problem_is_the_cases_objectives_over_the_originals(case):
    mech = builtin("b1")
    problem = case_problem(mech, case)
    F0 = problem.original_objectives
    idx = [RESPONSES.index(n) for n in CASE_OBJECTIVES[case]]
    ref0 = newton_euler.objectives(newton_euler.B1)
    np.testing.assert_allclose(F0, ref0, rtol=1e-9)
    assert problem.n_obj == len(idx) and problem.d == 16
    np.testing.assert_array_equal(problem.lower, mech.bounds[:, 0])
    np.testing.assert_array_equal(problem.upper, mech.bounds[:, 1])
    X = problem.to_bounds(np.random.default_rng(case).random((3, 16)))
    X = np.vstack([newton_euler.B1, X])
    V = problem.evaluate(X)
    want = np.array([newton_euler.objectives(x)[idx] / ref0[idx] for x in X])
    np.testing.assert_allclose(V, want, rtol=1e-9)
    np.testing.assert_allclose(V[0], 1.0, rtol=1e-12)  # the original design is (1, ..., 1)


@pytest.mark.parametrize("case", [1, 2, 3])
def test_a_run_minimises_the_cases_objectives(case):
    r = run_optimization(builtin("b1"), case, "cs", 1, iterations=0)
    assert r["objective_names"] == CASE_OBJECTIVES[case] and r["case"] == case
    assert list(r["objectives"]) == RESPONSES and list(r["reduction_percent"]) == RESPONSES
    assert len(r["archive"][0]["objectives"]) == len(CASE_OBJECTIVES[case])


@pytest.fixture(scope="module")
def table3_folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("reproduce")
    reproduce(out, seed=2, iterations=3, figures=False)
    return out


def test_reproduce_runs_the_papers_table3(table3_folder):
    for folder, case, alg, bounds, _ in TABLE3_RUNS:
        r = json.loads((table3_folder / folder / "result.json").read_text())
        assert (r["case"], r["algorithm"], r["bounds"], r["seed"]) == (case, alg, bounds, 2)
        assert r["objective_names"] == CASE_OBJECTIVES[case] and r["iterations"] == 3
        lo = np.array([r["bounds_box"][n][0] for n in DESIGN_VARIABLES])
        box = builtin(bounds).bounds
        np.testing.assert_array_equal(lo, box[:, 0])


def _reductions_by_oracle(r):
    x = np.array([r["design"][n] for n in DESIGN_VARIABLES])
    F, F0 = newton_euler.objectives(x), newton_euler.objectives(newton_euler.B1)
    return {n: 100 * (1 - F[j] / F0[j]) for j, n in enumerate(RESPONSES)}


def _results(folder):
    return {f: json.loads((folder / f / "result.json").read_text()) for f, *_ in TABLE3_RUNS}


def test_run_files_reductions_agree_with_the_oracle(table3_folder):
    for f, r in _results(table3_folder).items():
        oracle = _reductions_by_oracle(r)
        for n in RESPONSES:
            assert r["reduction_percent"][n] == pytest.approx(oracle[n], abs=1e-7), (f, n)
    # the evaluations of 3 generations: 25 + 3 * 50 for CS and H-CS-FA, 40 + 3 * 40 for FA
    assert [r["evaluations"] for r in _results(table3_folder).values()] == [160, 175, 175] * 3 + [175]


def test_table3_md_cells_are_the_run_files_reductions(table3_folder):
    results = _results(table3_folder)
    lines = (table3_folder / "table3.md").read_text().splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("| quantity |"))
    header = lines[start]
    assert [c.strip() for c in header.strip("|").split("|")][1:] == [h for *_, h in TABLE3_RUNS]
    table = lines[start + 2 :]
    table = table[: table.index("")] if "" in table else table  # the first table only (more may follow)
    body = {line.split("|")[1].strip(): [c.strip() for c in line.strip("|").split("|")[1:]] for line in table}
    assert [k for k in body if k in RESPONSES] == RESPONSES
    for n in RESPONSES:
        # the same numbers to 3 decimals, bold where the run's case minimises the quantity
        for (f, case, *_), cell in zip(TABLE3_RUNS, body[n], strict=True):
            text = f"{results[f]['reduction_percent'][n]:.3f}"
            assert cell == (f"**{text}**" if n in CASE_OBJECTIVES[case] else text), (f, n)
    assert body["evaluations"] == [str(results[f]["evaluations"]) for f, *_ in TABLE3_RUNS]
    for key, title in zip(CERTIFICATE_KEYS, CERTIFICATE_TITLES):
        want = [_certificate_value(results[f], key) for f, *_ in TABLE3_RUNS]
        assert body[title] == ["n/a" if v is None else f"{v:.3f}" for v in want]


def _certificate_value(r, key):
    """The run file's certificate figure, or None when the run has none (e.g. {"error": ...})."""
    v = (r.get("certificate") or {}).get(key)
    return None if v is None else float(v)


def test_certificate_rows_are_the_designs_smallest_reduction_and_its_gap(table3_folder):
    results = _results(table3_folder)
    if all("error" in (r.get("certificate") or {"error": 1}) for r in results.values()):
        pytest.skip("no run has a certificate here: " + str(next(iter(results.values())).get("certificate")))
    for f, case, *_ in TABLE3_RUNS:
        r = results[f]
        cert = r["certificate"]
        if "error" in cert:
            continue
        D = min(r["reduction_percent"][n] for n in CASE_OBJECTIVES[case])
        assert cert["design_percent"] == pytest.approx(D, abs=1e-9), f
        assert cert["gap_points"] == pytest.approx(cert["bound_percent"] - cert["design_percent"], abs=1e-9), f
        assert cert["bound_percent"] >= cert["design_percent"] - 1e-6, f  # a bound on what the design reaches


def _check_table3_csv(folder):
    results = _results(folder)
    rows = list(csv.reader((folder / "table3.csv").read_text().splitlines()))
    assert rows[0] == ["quantity"] + [f for f, *_ in TABLE3_RUNS]
    assert [row[0] for row in rows[1:]] == (
        RESPONSES + [f"certificate {k}" for k in CERTIFICATE_KEYS] + ["buildable by counterweights", "evaluations"]
    )
    for row in rows[1:13]:
        for f, cell in zip(rows[0][1:], row[1:], strict=True):
            # a number (a fresh run once wrote 'np.float64(...)' here), the run file's exactly
            assert float(cell) == results[f]["reduction_percent"][row[0]], (f, row[0])
    for row, key in zip(rows[13:16], CERTIFICATE_KEYS):
        for f, cell in zip(rows[0][1:], row[1:], strict=True):
            want = _certificate_value(results[f], key)
            assert (cell == "") if want is None else (float(cell) == want), (f, key)
    for f, cell in zip(rows[0][1:], rows[16][1:], strict=True):  # "yes" exactly when the run file says so
        assert cell.startswith("yes") == bool(results[f]["buildability"]["buildable"]), f
    assert rows[17][1:] == [str(results[f]["evaluations"]) for f, *_ in TABLE3_RUNS]


def test_table3_csv_cells_of_fresh_runs_are_the_run_files_reductions(table3_folder):
    _check_table3_csv(table3_folder)


def test_table3_csv_cells_of_resumed_runs_are_the_run_files_reductions(table3_folder, tmp_path):
    import shutil

    shutil.copytree(table3_folder, tmp_path / "again")
    (tmp_path / "again" / "table3.csv").unlink()
    reproduce(tmp_path / "again", seed=2, iterations=3, figures=False)  # every run finished: read back
    _check_table3_csv(tmp_path / "again")


def _fake_result(case, alg, bounds, reductions, cert, evaluations):
    return {
        "case": case,
        "algorithm": alg,
        "bounds": bounds,
        "objective_names": CASE_OBJECTIVES[case],
        "reduction_percent": dict(zip(RESPONSES, reductions)),
        "certificate": cert,
        "evaluations": evaluations,
        "wall_time_s": 1.234,
    }


def test_table3_of_given_results_by_hand():
    from tests.experiments_api import table3

    red1 = [10.0 + k + 0.00049 for k in range(12)]
    red3 = [-5.5, None] + [np.float64(1.0 / 3.0)] * 10
    results = [
        (
            "case1-fa",
            _fake_result(
                1, "fa", "b1", red1, {"design_percent": 10.0, "bound_percent": 12.5, "gap_points": 2.5}, 20040
            ),
        ),
        ("case3-hcsfa-b1-wide", _fake_result(3, "hcsfa", "b1-wide", red3, None, 25025)),
    ]
    md, text = table3(results)
    lines = md.splitlines()
    assert lines[0] == "# Percentage decrease relative to the original design (B1)"
    assert "| quantity | Case 1 FA | Case 3 H-CS-FA (wide) |" in lines
    assert "| X_O1 | **10.000** | -5.500 |" in lines  # bold: minimised by case 1 only
    assert "| Y_O1 | **11.000** | n/a |" in lines
    assert "| M1 | 18.000 | 0.333 |" in lines  # case 2's objective, minimised by neither
    assert "| F_shx | 19.000 | **0.333** |" in lines
    assert "| certificate: design D % | 10.000 | n/a |" in lines
    assert "| certificate: best possible at its lengths B % | 12.500 | n/a |" in lines
    assert "| certificate: gap B - D [points] | 2.500 | n/a |" in lines
    assert "| evaluations | 20040 | 25025 |" in lines
    assert "| wall time [s] | 1.23 | 1.23 |" in lines
    rows = list(csv.reader(text.splitlines()))
    assert rows[0] == ["quantity", "case1-fa", "case3-hcsfa-b1-wide"]
    assert rows[1] == ["X_O1", repr(10.00049), "-5.5"]
    assert rows[2] == ["Y_O1", repr(11.00049), ""]
    assert rows[10] == ["F_shx", repr(19.00049), repr(1.0 / 3.0)]
    assert rows[13:] == [
        ["certificate design_percent", "10.0", ""],
        ["certificate bound_percent", "12.5", ""],
        ["certificate gap_points", "2.5", ""],
        ["buildable by counterweights", "n/a", "n/a"],
        ["evaluations", "20040", "25025"],
    ]


def test_reproduce_runs_are_the_papers_columns():
    from tests.experiments_api import reproduce_runs

    assert [tuple(r) for r in reproduce_runs()] == [(f, c, a, b) for f, c, a, b, _ in TABLE3_RUNS]


def test_reproduce_resumes_only_runs_with_the_same_settings(table3_folder, tmp_path, capsys):
    import shutil

    out = tmp_path / "nested" / "again"  # parents are created
    shutil.copytree(table3_folder, out)
    stamp = lambda f: (out / f / "result.json").stat().st_mtime_ns
    before = {f: stamp(f) for f, *_ in TABLE3_RUNS}
    edited = json.loads((out / "case2-cs" / "result.json").read_text())
    edited["seed"] = 3  # another run's file: not this study's
    (out / "case2-cs" / "result.json").write_text(json.dumps(edited))
    (out / "case3-fa" / "result.json").write_text("{")  # damaged: not trusted
    (out / "case1-hcsfa" / "result.json").unlink()  # missing
    capsys.readouterr()
    with pytest.raises(UsageError, match="case2-cs holds another run .*seed 3.*--force"):
        reproduce(out, seed=2, iterations=3, figures=False, quiet=False)  # refused: another run is there
    assert {f for f, *_ in TABLE3_RUNS if (out / f / "result.json").exists() and stamp(f) != before.get(f)} == {
        "case2-cs",
        "case3-fa",
    }  # the two edited by hand above, nothing run
    reproduce(out, seed=2, iterations=3, figures=False, quiet=False, force=True)  # --force replaces it
    rerun = {f for f, *_ in TABLE3_RUNS if stamp(f) != before.get(f)}
    assert rerun == {"case2-cs", "case3-fa", "case1-hcsfa"}
    assert capsys.readouterr().err.splitlines() == [f"running {f} ..." for f in ("case1-hcsfa", "case2-cs", "case3-fa")]
    for f in rerun:
        r = json.loads((out / f / "result.json").read_text())
        assert r["seed"] == 2 and r == json.loads((table3_folder / f / "result.json").read_text()) | {
            k: r[k] for k in ("wall_time_s", "archive_time_s", "run_time_s") if k in r
        }
    fresh = tmp_path / "a" / "b"
    reproduce(fresh, seed=2, evaluations=45, figures=False)  # a budget instead of generations
    r = json.loads((fresh / "case1-fa" / "result.json").read_text())
    assert r["termination"] == {"iterations": None, "evaluations": 45} and r["evaluations"] == 40
    assert json.loads((fresh / "case1-cs" / "result.json").read_text())["evaluations"] == 25


def test_table3_caption_buildable_row_and_peak_table_by_hand():
    from tests.experiments_api import table3

    red = [1.0] * 12
    ok = _fake_result(1, "fa", "b1", red, None, 100) | {"buildability": {"buildable": True, "links": {}}}
    no = _fake_result(3, "cs", "b1", red, None, 100) | {
        "buildability": {
            "buildable": False,
            "ground_length_changed": True,
            "links": {"link 1": {"why": []}, "link 2": {"why": ["mass", "inertia"]}},
        }
    }
    peaks = {n: {"peak": 12.3456 * (j + 1)} for j, n in enumerate(RESPONSES)}
    ok |= {"original_measures": peaks, "measures": {n: {"peak": 1.23456} for n in RESPONSES}}
    md, text = table3([("case1-fa", ok), ("case3-cs", no)])
    lines = md.splitlines()
    assert lines[2] == (
        "Bold: the quantities the run's case minimises. Runs by `fourbar reproduce`. "
        "Certificate rows: the design's smallest reduction over its case's objectives (D), "
        "the largest smallest reduction any mass distribution within the bounds reaches at "
        "the design's lengths (B, a certified bound), and B - D in percentage points."
    )
    assert "| buildable by counterweights | yes | no (link 2: mass, inertia; L4) |" in lines
    assert ["buildable by counterweights", "yes", "no (link 2: mass, inertia; L4)"] in list(
        csv.reader(text.splitlines())
    )
    peak = lines.index("| quantity | unit | original | Case 1 FA | Case 3 CS |")
    assert lines[peak - 2].startswith(
        "Peak |f| over the revolution, the figure parts are sized with (the reductions above are of F_j: "
    )
    assert lines[peak + 2] == "| X_O1 | N | 12.35 | 1.235 | n/a |"  # 4 significant digits; no measures: n/a
    assert lines[peak + 10] == "| M1 | N m | 111.1 | 1.235 | n/a |"  # 9 x 12.3456 = 111.1104


def test_case_problem_repr_names_a_transmission_rule():
    mech = builtin("b1").replace(min_transmission_angle=30.0)
    assert repr(case_problem(mech, 3)) == (
        "CaseProblem(case=3, mechanism='B1', bounds='b1', rpm=300, min_transmission_angle=30, "
        "objectives=['F_shx', 'F_shy', 'M_sh'])"
    )


def test_problem_with_a_transmission_rule_makes_the_original_infeasible_above_its_worst_angle():
    import math

    import fourbar

    # B1 (docs/conventions.md: L1 = 0.1, L2 = 0.4, L3 = 0.3, L4 = 0.35; O2O4 = L4 - L1 = 0.25 at theta1 = 0):
    # law of cosines, the smallest transmission angle of the original is 38.62 deg
    worst = math.degrees(math.acos((0.4**2 + 0.3**2 - 0.25**2) / (2 * 0.4 * 0.3)))
    below = fourbar.problem(3, min_transmission_angle=worst - 1e-6)
    above = fourbar.problem(3, min_transmission_angle=worst + 1e-6)
    assert below.min_transmission_angle == worst - 1e-6 and fourbar.problem(3).min_transmission_angle is None
    assert below(below.original_design).tolist() == [1.0, 1.0, 1.0]  # F_j(original) without the rule
    assert np.all(np.isinf(above(above.original_design)))


def test_reproduce_runs_quietly_and_draws_the_run_figures_by_default(tmp_path, monkeypatch, capsys):
    import fourbar.experiments.reproduce as reproduce_module

    calls = []

    def fake_run(mech, case, alg, seed, **kwargs):
        calls.append(kwargs)
        return _fake_result(case, alg, mech.bounds_name, [10.0] * 12, None, 100)

    monkeypatch.setattr(reproduce_module, "run_optimization", fake_run)
    reproduce(tmp_path, seed=1, iterations=2)
    assert len(calls) == 10  # the paper's 10 columns
    assert all(c["quiet"] is True and c["figures"] is True for c in calls)
    assert capsys.readouterr().err == ""
    reproduce(tmp_path / "loud", seed=1, iterations=2, quiet=False, figures=False)
    assert capsys.readouterr().err.count("running ") == 10


def test_reproduce_budget_defaults_to_the_papers_500_iterations_and_names_the_runs_by_it(tmp_path, monkeypatch):
    """design.md: the paper's control parameters include 500 iterations; a budget given in
    evaluations is part of each run's identity (what a resumed study compares)."""
    import fourbar.experiments.reproduce as reproduce_module

    calls, wants = [], []
    monkeypatch.setattr(
        reproduce_module,
        "run_optimization",
        lambda mech, case, alg, seed, **kw: (
            calls.append(kw) or _fake_result(case, alg, mech.bounds_name, [10.0] * 12, None, 100)
        ),
    )
    real_existing = reproduce_module.existing_run
    monkeypatch.setattr(
        reproduce_module,
        "existing_run",
        lambda out, want, cap, force: wants.append(want) or real_existing(out, want, cap, force),
    )
    reproduce(tmp_path / "a", seed=1)
    assert {c["iterations"] for c in calls} == {500} and {c["evaluations"] for c in calls} == {None}
    assert {w["termination"]["iterations"] for w in wants} == {500}
    calls.clear(), wants.clear()
    reproduce(tmp_path / "b", seed=1, evaluations=1234)
    assert {(c["iterations"], c["evaluations"]) for c in calls} == {(None, 1234)}
    assert all(w["termination"] == {"iterations": None, "evaluations": 1234} for w in wants) and len(wants) == 10
