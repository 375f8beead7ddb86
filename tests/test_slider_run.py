"""The slider-crank through the project's one run driver: the same result keys and files
as a four-bar run, its results accepted where a result is read, the overwrite policy,
Ctrl-C and its kinematic facts. Expected values come from the Newton-Euler oracle
(tests/reference/slider_crank_newton_euler.py), brute-force geometry and plain
definitions (the hypervolume of a few boxes by counting grid cells), not from fourbar."""

import json

import numpy as np
import pytest

import fourbar
from fourbar.experiments.run_files import RUN_FILES
from fourbar.linkages.slider_crank import assembly as slider_assembly
from fourbar.linkages.slider_crank import evaluate as sc
from tests.helpers import one_line_error, run_cli
from tests.reference import slider_crank_newton_euler as ne

SMALL = ["--case", "3", "--algorithm", "cs", "--evaluations", "150", "--quiet"]
SLIDER = ["optimize", "--linkage", "slider-crank", *SMALL]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """(four-bar run folder, slider-crank run folder) of the same small command."""
    from fourbar.cli import main

    base = tmp_path_factory.mktemp("runs")
    assert main(["optimize", *SMALL, "--out", str(base / "fb")]) == 0
    assert main([*SLIDER, "--out", str(base / "sc")]) == 0
    return base / "fb", base / "sc"


def _keys(d, depth=2, prefix=""):
    """The key paths of nested dicts down to ``depth`` (lists and values are leaves)."""
    out = set()
    for k, v in d.items():
        out.add(prefix + k)
        if isinstance(v, dict) and depth > 1:
            out |= _keys(v, depth - 1, prefix + k + ".")
    return out


def _hypervolume_by_cells(F, ref):
    """Lebesgue measure of the union of the boxes [f, ref] (3 objectives), by the cells of
    the grid of all coordinates: a cell is covered when some point is below its low corner."""
    F = F[np.all(F < ref, axis=1)]
    axes = [np.unique(np.append(F[:, j], ref)) for j in range(3)]
    lows = np.stack(np.meshgrid(*[a[:-1] for a in axes], indexing="ij"), -1).reshape(-1, 3)
    sizes = np.prod(np.stack(np.meshgrid(*[np.diff(a) for a in axes], indexing="ij"), -1).reshape(-1, 3), axis=1)
    covered = np.any(np.all(F[None, :, :] <= lows[:, None, :], axis=2), axis=1)
    return float(np.sum(sizes[covered]))


def test_a_slider_run_has_the_four_bar_runs_keys_and_files(runs):
    fb, slider = runs
    a, b = (json.loads((d / "result.json").read_text()) for d in runs)
    # the same fields, two levels deep where they do not name a linkage's own variables;
    # the slider-crank's result names its linkage (a four-bar's, as before, does not)
    own = (
        "design",
        "original_design",
        "objectives",
        "original_objectives",
        "reduction_percent",
        "kinematics",
        "original_kinematics",
        "measures",
        "original_measures",
        "resultants",
        "original_resultants",
        "bounds_box",
        "balanced_member",
        "certificate",
        "buildability",
        "start_design",
    )
    assert set(b) == set(a) | {"linkage"} and b["linkage"] == "slider-crank" and "linkage" not in a
    strip = {k for k in _keys(a) if k.split(".")[0] in own and "." in k}
    assert _keys(b) - {k for k in _keys(b) if k.split(".")[0] in own and "." in k} == _keys(a) - strip | {"linkage"}
    assert sorted(p.name for p in fb.iterdir()) == sorted(p.name for p in slider.iterdir()) == sorted(RUN_FILES)
    for name in ("responses.png", "convergence.png", "mechanism.png"):
        assert (slider / name).stat().st_size > 10_000
    assert list(b["design"]) == list(sc.DESIGN_VARIABLES) and list(b["objectives"]) == list(ne.RESPONSES)
    assert b["buildability"] is None  # counterweights are the four-bar's


def test_a_slider_runs_numbers_agree_with_the_oracle(runs):
    _, slider = runs
    r = fourbar.load_result(slider)
    x = np.array([r["design"][n] for n in sc.DESIGN_VARIABLES])
    F, F0 = ne.objectives(x), ne.objectives(ne.B2)
    np.testing.assert_allclose([r["objectives"][n] for n in ne.RESPONSES], F, rtol=1e-9)
    np.testing.assert_allclose([r["reduction_percent"][n] for n in ne.RESPONSES], 100 * (1 - F / F0), rtol=1e-9)
    idx = [ne.RESPONSES.index(n) for n in r["objective_names"]]
    # the archive (from result.npz) holds designs and their objectives, as the oracle has them
    assert r["archive"] and r["history"][-1]["evaluations"] == r["evaluations"]
    X = np.array([[m["design"][n] for n in sc.DESIGN_VARIABLES] for m in r["archive"]])
    V = np.array([[m["objectives"][n] for n in r["objective_names"]] for m in r["archive"]])
    np.testing.assert_allclose(V, [ne.objectives(v)[idx] for v in X], rtol=1e-9)
    assert r["hypervolume"] == pytest.approx(_hypervolume_by_cells(V / F0[idx], 1.1), rel=1e-9)
    # responses.csv: F_j (eq. 51) of its columns is the result's
    lines = (slider / "responses.csv").read_text().splitlines()
    header, table = lines[0].split(","), np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    assert header[:4] == ["t [s]", "theta1 [rad]", "theta2 [rad]", "xB [m]"]
    for n in r["objective_names"]:
        f = table[:, header.index(f"{n} [{'N m' if n == 'M_sh' else 'N'}]")]
        assert np.sqrt(np.sum(f**2)) / (len(f) - 1) == pytest.approx(r["objectives"][n], rel=1e-12)
    # the certificate's own best design attains its bound (the oracle says)
    c = r["certificate"]
    best = np.array([c["best_design"][n] for n in sc.DESIGN_VARIABLES])
    assert 100 * (1 - np.max(ne.objectives(best)[idx] / F0[idx])) == pytest.approx(c["bound_percent"], abs=1e-4)
    mech = (slider / "mechanism.toml").read_text()
    assert mech.count('type = "slider-crank"') == 1 and "[constraints]" not in mech


@pytest.mark.slow  # 6 s of runs from results
def test_slider_results_are_read_where_a_result_is(runs, capsys, tmp_path):
    fb, slider = runs
    r = json.loads((slider / "result.json").read_text())
    x = np.array([r["design"][n] for n in sc.DESIGN_VARIABLES])
    # simulate --design RESULT: the optimised design, at the result's speed
    code, out, err = run_cli(capsys, "simulate", "--design", slider / "result.json")
    assert code == 0, err
    printed = {
        ln.split()[0]: float(ln.split()[1]) for ln in out.splitlines() if ln.split()[:1] in [[n] for n in ne.RESPONSES]
    }
    np.testing.assert_allclose([printed[n] for n in ne.RESPONSES], ne.objectives(x), rtol=1e-5)
    # optimize --design RESULT: its design is the original the reductions are against
    code, _, err = run_cli(
        capsys,
        "optimize",
        "--design",
        slider,
        "--case",
        "3",
        "--algorithm",
        "cs",
        "--iterations",
        "2",
        "--quiet",
        "--out",
        tmp_path / "d",
    )
    assert code == 0, err
    d = json.loads((tmp_path / "d" / "result.json").read_text())
    assert d["linkage"] == "slider-crank" and d["original_design"] == r["design"]
    np.testing.assert_allclose([d["original_objectives"][n] for n in ne.RESPONSES], ne.objectives(x), rtol=1e-9)
    # optimize --start RESULT on B2
    code, _, err = run_cli(
        capsys, *SLIDER[:-3], "--iterations", "1", "--start", slider, "--quiet", "--out", tmp_path / "s"
    )
    assert code == 0, err
    s = json.loads((tmp_path / "s" / "result.json").read_text())
    assert s["start_design"] == r["design"] and s["original_design"] == dict(zip(sc.DESIGN_VARIABLES, ne.B2))
    # a linkage that does not match is one line, nothing written
    for argv, match in (
        (
            ["optimize", "--linkage", "four-bar", "--design", slider / "result.json"],
            "is a slider-crank but --linkage says four-bar",
        ),
        (
            ["optimize", "--linkage", "slider-crank", "--start", fb / "result.json"],
            "is a four-bar but --linkage says slider-crank",
        ),
        (["optimize", "--design", fb / "result.json", "--start", slider / "result.json"], "is a four-bar but"),
    ):
        code, _, err = run_cli(capsys, *argv, "--case", "3", "--out", tmp_path / "no")
        one_line_error(code, err, match)
    assert not (tmp_path / "no").exists()


@pytest.mark.slow  # 4 s
def test_the_overwrite_policy_and_ctrl_c_hold_for_the_slider_crank(runs, capsys, tmp_path, monkeypatch):
    import shutil

    out = tmp_path / "run"
    shutil.copytree(runs[1], out)
    before = (out / "result.json").read_bytes()
    code, text, _ = run_cli(capsys, *SLIDER, "--out", out)
    assert code == 0 and text.startswith(f"{out}/ holds this run, finished: not run again")
    code, _, err = run_cli(capsys, *SLIDER, "--seed", "2", "--out", out)
    one_line_error(code, err, f"{out} holds another run (case 3, CS, seed 1, B2 at 1500.0 rpm")
    code, _, err = run_cli(capsys, "optimize", *SMALL, "--out", out)  # the same command on the four-bar
    one_line_error(code, err, "holds another run")
    assert (out / "result.json").read_bytes() == before
    # Ctrl-C in the middle: the best so far is written, marked interrupted; a rerun runs it again
    real, calls = sc.objectives, {"n": 0}

    def interrupting(X, **kw):
        if np.ndim(X) == 2 and len(X) > 1:
            calls["n"] += 1
            if calls["n"] == 3:
                raise KeyboardInterrupt
        return real(X, **kw)

    monkeypatch.setattr(sc, "objectives", interrupting)
    code = fourbar.cli.main([str(a) for a in (*SLIDER, "--seed", "2", "--force", "--out", out)])
    assert code == 130 and "interrupted" in capsys.readouterr().err
    r = json.loads((out / "result.json").read_text())
    assert r["interrupted"] is True and r["seed"] == 2 and r["evaluations"] < 150
    assert not list(out.glob(".*.tmp"))
    monkeypatch.setattr(sc, "objectives", real)
    code, text, _ = run_cli(capsys, *SLIDER, "--seed", "2", "--out", out)
    assert code == 0 and "holds this run" not in text
    assert json.loads((out / "result.json").read_text())["interrupted"] is False


@pytest.mark.parametrize(
    "x",
    [
        ne.B2,
        np.array([0.047, 0.21, 0.004, 1.0, -2.0, 0.1, 0.4, 0.5, 2e-5, 1e-3, 0.03, 0.15]),
        np.array([0.05, 0.18, -0.005, 0, 0, 0.1, 0.4, 0.5, 2e-5, 1e-3, 0.03, 0.1]),
    ],
)
def test_kinematic_facts_by_the_oracles_positions(x):
    """Stroke, dead centres, rod angle and time ratio against B and theta2 of the
    Newton-Euler oracle on a fine grid of crank angles."""
    th = np.linspace(0, 2 * np.pi, 400_001)
    k = ne.kinematics(x, th, 1.0)
    xB = k["B"][0][0]
    f = slider_assembly.kinematic_facts(x)
    assert f["reaches"]
    assert f["slider_max_m"] == pytest.approx(xB.max(), abs=1e-12)
    assert f["slider_min_m"] == pytest.approx(xB.min(), abs=1e-12)
    assert f["stroke_m"] == pytest.approx(xB.max() - xB.min(), abs=1e-12)
    assert f["rod_angle_max_deg"] == pytest.approx(np.degrees(np.abs(k["th2"]).max()), abs=1e-6)
    ext, ret = th[np.argmax(xB)], th[np.argmin(xB)]
    assert np.radians(f["crank_at_extended_deg"]) % (2 * np.pi) == pytest.approx(ext, abs=1e-4)
    assert np.radians(f["crank_at_retracted_deg"]) % (2 * np.pi) == pytest.approx(ret, abs=1e-4)
    turn = (ret - ext) % (2 * np.pi)
    assert f["time_ratio"] == pytest.approx(max(turn, 2 * np.pi - turn) / min(turn, 2 * np.pi - turn), abs=1e-4)
    assert not slider_assembly.kinematic_facts([0.05, 0.054, 0.005, *x[3:]])["reaches"]
