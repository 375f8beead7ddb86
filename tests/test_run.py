"""Optimisation runs end to end: reported figures, files, Ctrl-C, reproduce."""

import json
import os

import numpy as np
import pytest

import fourbar
from fourbar.cli import main
from fourbar.experiments import cases, identity, run
from fourbar.experiments.reproduce import CERTIFICATE_ROWS, reproduce, reproduce_runs
from fourbar.linkages.fourbar import evaluate
from fourbar.mechanism import builtin
from tests.reference import newton_euler

# The paper's Table 3, H-CS-FA, Case 3 with the Table 1 bounds (published figures),
# used below only as fixed levels: they were measured on the paper's mechanism, not
# on B1, and FA reaches them on B1 too, so passing them reproduces nothing.
PAPER_CASE3 = {"F_shx": 99.186, "F_shy": 77.396, "M_sh": 76.383}


# tools/mutation.sh runs every covering test once per mutant: there the run below takes
# a few generations instead of the paper's 500 (the figures it reports are checked the same way)
CASE3_ITERATIONS = os.environ.get("FOURBAR_CASE3_ITERATIONS")


@pytest.fixture(scope="module")
def case3_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("case3")
    iterations = int(CASE3_ITERATIONS) if CASE3_ITERATIONS else None
    r = run.run_optimization(builtin("b1"), 3, "hcsfa", 1, out=out, iterations=iterations)
    return r, out


@pytest.mark.skipif(CASE3_ITERATIONS is not None, reason="the paper's budget only (FOURBAR_CASE3_ITERATIONS is set)")
def test_case3_hcsfa_seed1_spends_the_paper_budget_and_clears_fixed_levels(case3_run):
    r, _ = case3_run
    assert r["evaluations"] == 25 + 500 * 50
    for name, paper in PAPER_CASE3.items():
        assert r["reduction_percent"][name] >= paper, (name, r["reduction_percent"][name])


def test_reported_figures_agree_with_independent_recomputation(case3_run):
    r, out = case3_run
    on_disk = fourbar.load_result(out / "result.json")
    x = np.array([on_disk["design"][n] for n in fourbar.DESIGN_VARIABLES])
    lo = np.array([on_disk["bounds_box"][n][0] for n in fourbar.DESIGN_VARIABLES])
    hi = np.array([on_disk["bounds_box"][n][1] for n in fourbar.DESIGN_VARIABLES])
    assert np.all(lo <= x) and np.all(x <= hi)
    F = newton_euler.objectives(x)
    F0 = newton_euler.objectives(newton_euler.B1)
    for j, name in enumerate(fourbar.RESPONSES):
        assert on_disk["objectives"][name] == pytest.approx(F[j], rel=1e-9)
        assert on_disk["original_objectives"][name] == pytest.approx(F0[j], rel=1e-9)
        assert on_disk["reduction_percent"][name] == pytest.approx(100 * (1 - F[j] / F0[j]), abs=1e-7)
    for key in (
        "case",
        "algorithm",
        "seed",
        "bounds",
        "design",
        "objectives",
        "original_objectives",
        "reduction_percent",
        "evaluations",
        "wall_time_s",
        "history",
    ):
        assert key in on_disk
    for f in ("responses.csv", "responses.png", "convergence.png"):
        assert (out / f).stat().st_size > 0
    # history: best-so-far never worse in any objective (Algorithm 2)
    H = np.array([[h[n] for n in on_disk["objective_names"]] for h in on_disk["history"]])
    assert np.all(np.diff(H, axis=0) <= 0)


@pytest.mark.parametrize("case,alg", [(1, "fa"), (2, "cs"), (3, "hcsfa")])
def test_every_case_objective_is_reduced_or_kept(case, alg):
    r = run.run_optimization(builtin("b1"), case, alg, 3, iterations=20)
    for name in cases.CASES[case]:
        assert r["reduction_percent"][name] >= 0.0
    assert r["feasible"]


def test_same_seed_same_result():
    a = run.run_optimization(builtin("b1-wide"), 2, "hcsfa", 5, iterations=15)
    b = run.run_optimization(builtin("b1-wide"), 2, "hcsfa", 5, iterations=15)
    assert a["design"] == b["design"] and a["history"] == b["history"]


def test_ctrl_c_keeps_best_so_far(tmp_path, monkeypatch, capsys):
    real = evaluate.objectives
    calls = {"n": 0}

    def interrupting(X, **kw):
        if np.ndim(X) == 2 and len(X) > 1:
            calls["n"] += 1
            if calls["n"] == 40:
                raise KeyboardInterrupt
        return real(X, **kw)

    monkeypatch.setattr(evaluate, "objectives", interrupting)
    code = main(["optimize", "--case", "3", "--algorithm", "cs", "--out", str(tmp_path), "--quiet"])
    assert code == 130
    assert "interrupted" in capsys.readouterr().err
    r = json.loads((tmp_path / "result.json").read_text())
    assert r["interrupted"] is True and r["evaluations"] < 25025
    assert all(r["reduction_percent"][n] >= 0 for n in cases.CASES[3])
    assert not list(tmp_path.glob(".*.tmp"))  # no half-written file left


def test_reproduce_writes_table_and_resumes(tmp_path):
    results = reproduce(tmp_path, seed=2, iterations=2, figures=False)
    assert [f for f, _ in results] == [f for f, *_ in reproduce_runs()]
    table = (tmp_path / "table3.md").read_text()
    assert table.count("\n| ") >= 14 and "Case 3 H-CS-FA (wide)" in table
    csv_lines = (tmp_path / "table3.csv").read_text().splitlines()
    assert len(csv_lines) == 1 + 12 + len(CERTIFICATE_ROWS) + 1 + 1  # quantities, certificate, buildable, evaluations
    # the peak table: the original's peaks from the Newton-Euler oracle
    ref = newton_euler.responses(newton_euler.B1)
    for n, unit in (("F_shx", "N"), ("M_sh", "N m")):
        assert f"| {n} | {unit} | {np.abs(ref[n]).max():.4g} |" in table
    stamp = {f: (tmp_path / f / "result.json").stat().st_mtime_ns for f, _ in results}
    reproduce(tmp_path, seed=2, iterations=2, figures=False)
    assert stamp == {f: (tmp_path / f / "result.json").stat().st_mtime_ns for f, _ in results}


# ---------------------------------------------------------------- archive, hypervolume, balanced mode


def _archive_arrays(r):
    names = r["objective_names"]
    scale = np.array([r["original_objectives"][n] for n in names])
    X = np.array([[m["design"][n] for n in fourbar.DESIGN_VARIABLES] for m in r["archive"]])
    F = np.array([[m["objectives"][n] for n in names] for m in r["archive"]])
    return X, F, F / scale


@pytest.mark.parametrize("case,alg,balanced", [(1, "cs", False), (3, "fa", True), (2, "nsga2", False)])
def test_archive_is_the_front_of_every_evaluated_design(monkeypatch, case, alg, balanced):
    from fourbar.experiments.archive import nondominated_mask
    from fourbar.experiments.quality import hypervolume

    real = evaluate.objectives
    seen = []

    def recording(X, **kw):
        F = real(X, **kw)
        if np.ndim(X) == 2 and len(X) > 1:
            seen.append(F)
        return F

    monkeypatch.setattr(evaluate, "objectives", recording)
    r = run.run_optimization(builtin("b1"), case, alg, 2, evaluations=700, balanced=balanced, archive_cap=10**6)
    idx = [fourbar.RESPONSES.index(n) for n in cases.CASES[case]]
    allF = np.vstack(seen)[:, idx]
    assert len(allF) == r["evaluations"]  # every design evaluated once: no re-evaluation for the history
    allF = allF[: r["evaluations"]]
    scale = np.array([r["original_objectives"][n] for n in r["objective_names"]])
    allV = allF[np.all(np.isfinite(allF), axis=1)] / scale  # what the archive was offered
    front = allV[nondominated_mask(allV)]
    X, F, V = _archive_arrays(r)
    assert len(V) == len(front)
    key = lambda A: A[np.lexsort(A.T[::-1])]
    np.testing.assert_allclose(key(V), key(front), rtol=1e-14)
    assert r["archive_info"] == {
        "size": len(front),
        "cap": 10**6,
        "offered": r["evaluations"],
        "pruned": False,
        "discarded": 0,
    }
    # archive values are the paper's F_j of the archive's designs
    np.testing.assert_allclose(real(X)[:, idx], F, rtol=1e-12)
    assert r["hypervolume"] == pytest.approx(hypervolume(V), rel=1e-9)
    assert r["balanced_reduction_percent"] == pytest.approx(100 * (1 - V.max(axis=1).min()), abs=1e-9)
    assert r["balanced_member"] in r["archive"]
    conv = r["convergence"]
    assert conv["evaluations"][-1] == r["evaluations"] and np.all(np.diff(conv["balanced_ratio"]) <= 0)
    assert conv["balanced_ratio"][-1] == pytest.approx(V.max(axis=1).min(), rel=1e-12)
    G, K = len(r["history"]) - 1, run.HV_CHECKPOINTS
    assert len(conv["hypervolume"]) == len({round(G * k / K) for k in range(K + 1)})
    assert conv["hypervolume"][-1]["hypervolume"] == r["hypervolume"]


def test_balanced_mode_minimises_the_largest_ratio():
    mech = builtin("b1")
    plain = run.run_optimization(mech, 3, "hcsfa", 1, iterations=30)
    bal = run.run_optimization(mech, 3, "hcsfa", 1, iterations=30, balanced=True)
    assert set(bal) == set(plain) and bal["balanced"] is True and plain["balanced"] is False
    assert bal["rule"] == "scalar" and plain["rule"] == "strict-all"
    names = bal["objective_names"]
    worst = min(bal["reduction_percent"][n] for n in names)
    # the reported design is the one with the smallest largest ratio evaluated
    assert worst == pytest.approx(bal["balanced_reduction_percent"], abs=1e-9)
    assert worst >= min(plain["reduction_percent"][n] for n in names)
    H = np.array([[h[n] / bal["original_objectives"][n] for n in names] for h in bal["history"]])
    # the original enters the population through the unit cube (lower + u * width), which
    # may move m1, m2 by an ulp: its ratio is 1 to within rounding
    assert np.all(np.diff(H.max(axis=1)) <= 1e-15) and H.max(axis=1)[0] <= 1.0 + 4 * np.finfo(float).eps


def test_small_archive_cap_prunes_and_says_so():
    r = run.run_optimization(builtin("b1"), 1, "fa", 1, iterations=20, archive_cap=30)
    info = r["archive_info"]
    assert info["pruned"] and info["size"] == 30 and info["discarded"] > 0 and len(r["archive"]) == 30
    with pytest.raises(run.UsageError, match="archive cap"):
        run.run_optimization(builtin("b1"), 1, "fa", 1, iterations=1, archive_cap=5)


def test_import_fourbar_stays_light():
    import subprocess
    import sys

    code = (
        "import sys, fourbar, fourbar.cli, fourbar.experiments.run, fourbar.experiments.cases, fourbar.experiments.reproduce, fourbar.experiments.study, fourbar.experiments.report, "
        "fourbar.experiments.archive, fourbar.experiments.quality; heavy = [m for m in ('pymoo', 'dask', 'distributed', "
        "'moocore') if m in sys.modules]; print(heavy); assert not heavy"
    )
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr


def test_same_run_by_its_identity_fields():
    want = {"case": 3, "algorithm": "cs", "balanced": False, "seed": 2, "rpm": 300.0}
    done = {"case": 3, "algorithm": "cs", "seed": 2, "rpm": 300.0, "archive": []}  # written before 'balanced' existed
    assert identity.same_run(done, want)
    assert identity.same_run({k: v for k, v in done.items() if k != "archive"} | {"arrays": "run.npz"}, want)
    assert not identity.same_run({k: v for k, v in done.items() if k != "archive"}, want)  # no archive: unfinished
    assert not identity.same_run(done | {"interrupted": True}, want)
    assert not identity.same_run(done, want | {"balanced": True})
    assert not identity.same_run({k: v for k, v in done.items() if k != "rpm"}, want)  # a field missing
    assert not identity.same_run(done | {"seed": 3}, want)
    assert not identity.same_run([done], want) and not identity.same_run(None, want)
    capped = done | {"archive_info": {"cap": 2000}}
    assert identity.same_run(capped, want, archive_cap=2000) and not identity.same_run(capped, want, archive_cap=100)
    assert not identity.same_run(done, want, archive_cap=2000)


def test_responses_csv_header_names_every_series_with_its_si_unit(tmp_path):
    run.run_optimization(builtin("b1"), 3, "cs", 1, iterations=0, out=tmp_path, figures=False)
    first, second = (tmp_path / "responses.csv").read_text().splitlines()[:2]
    # docs/conventions.md: SI units, the 12 responses in their order, angles in rad; then the original design's
    unit = {n: "N m" if n in ("M1", "M_sh") else "N" for n in RESPONSES_ORDER}
    series = ["theta2 [rad]", "theta3 [rad]"] + [f"{n} [{unit[n]}]" for n in RESPONSES_ORDER]
    assert first.split(",") == ["t [s]", "theta1 [rad]", *series, *[f"original_{s}" for s in series]]
    assert [float(v) for v in second.split(",")[:2]] == [0.0, 0.0]  # t = 0, theta1(0) = 0


RESPONSES_ORDER = ["X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh"]
