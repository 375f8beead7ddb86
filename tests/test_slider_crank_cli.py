"""The slider-crank on the command line and its certificate, checked against the
Newton-Euler oracle (tests/reference/slider_crank_newton_euler.py), not the library."""

import json

import numpy as np
import pytest

from fourbar import registry
from fourbar.grid import grid_for
from fourbar.linkages.slider_crank import evaluate as sc
from tests.helpers import one_line_error, run_cli
from tests.reference import slider_crank_newton_euler as ne

CASE3 = [8, 9, 10]


def _table(out):
    rows = {}
    for line in out.splitlines():
        parts = line.split()
        if parts and parts[0] in ne.RESPONSES and len(parts) >= 3:
            rows[parts[0]] = float(parts[1])
    return rows


def test_simulate_prints_b2s_eleven_objectives(capsys):
    code, out, err = run_cli(capsys, "simulate", "--linkage", "slider-crank")
    assert code == 0, err
    rows = _table(out)
    assert list(rows) == list(ne.RESPONSES)
    np.testing.assert_allclose([rows[n] for n in ne.RESPONSES], ne.objectives(ne.B2), rtol=1e-5)


def test_a_mechanism_file_selects_the_slider_crank(capsys, tmp_path):
    x = ne.B2.copy()
    x[2] = 0.004  # an offset guide
    design = "\n".join(f"{n} = {float(v)!r}" for n, v in zip(sc.DESIGN_VARIABLES, x))
    f = tmp_path / "engine.toml"
    f.write_text(f'[linkage]\ntype = "slider-crank"\n[design]\n{design}\n[motion]\nrpm = 1200\n')
    code, out, err = run_cli(capsys, "simulate", "--mechanism", f)
    assert code == 0, err
    rows = _table(out)
    np.testing.assert_allclose([rows[n] for n in ne.RESPONSES], ne.objectives(x, rpm=1200.0), rtol=1e-5)
    f.write_text(f'[linkage]\ntype = "slider"\n[design]\n{design}\n')
    code, _, err = run_cli(capsys, "simulate", "--mechanism", f)
    one_line_error(code, err, "[linkage] type")


def test_optimize_balanced_case3_result_and_certificate(capsys, tmp_path):
    out = tmp_path / "c3"
    code, text, err = run_cli(
        capsys,
        "optimize",
        "--linkage",
        "slider-crank",
        "--case",
        "3",
        "--balanced",
        "--algorithm",
        "cs",
        "--evaluations",
        "300",
        "--out",
        out,
    )
    assert code == 0, err
    r = json.loads((out / "result.json").read_text())
    x = np.array([r["design"][n] for n in sc.DESIGN_VARIABLES])
    lo, hi = sc.BOUNDS["b2"].T
    assert np.all(lo <= x) and np.all(x <= hi)
    F, F0 = ne.objectives(x), ne.objectives(ne.B2)
    np.testing.assert_allclose([r["objectives"][n] for n in ne.RESPONSES], F, rtol=1e-9)
    c = r["certificate"]
    D = 100 * (1 - np.max(F[CASE3] / F0[CASE3]))
    assert abs(c["design_percent"] - D) < 1e-6
    assert c["bound_percent"] >= D and c["gap_points"] >= 0
    # the bound is attained: the solver's own design, evaluated by the oracle
    best = np.array([c["best_design"][n] for n in sc.DESIGN_VARIABLES])
    assert np.all(lo - 1e-12 <= best) and np.all(best <= hi + 1e-12)
    attained = 100 * (1 - np.max(ne.objectives(best)[CASE3] / F0[CASE3]))
    assert abs(attained - c["bound_percent"]) < 1e-4
    assert "certificate:" in text


def test_no_mass_distribution_beats_the_certificate_at_b2s_geometry():
    """Random crank and rod mass distributions inside B2, evaluated by the oracle,
    never reduce every case-3 objective by more than the certified bound."""
    grid = dict(grid_for(sc.RPM))
    F0 = ne.objectives(ne.B2)[CASE3]
    c = registry.get("slider-crank").certificate(ne.B2, np.array(CASE3), F0, sc.BOUNDS["b2"], grid)
    lo, hi = sc.BOUNDS["b2"].T
    rng = np.random.default_rng(2)
    best = -np.inf
    for _ in range(300):
        x = lo + (hi - lo) * rng.random(12)
        x[:3] = ne.B2[:3]
        best = max(best, 100 * (1 - np.max(ne.objectives(x)[CASE3] / F0)))
    assert best <= c["bound_percent"]
    assert c["bound_percent"] < 100  # the slider's force cannot be cancelled


def test_convex_gives_a_certified_design(capsys, tmp_path):
    out = tmp_path / "cv"
    code, _, err = run_cli(
        capsys,
        "optimize",
        "--linkage",
        "slider-crank",
        "--case",
        "3",
        "--balanced",
        "--algorithm",
        "convex",
        "--iterations",
        "1",
        "--out",
        out,
    )
    assert code == 0, err
    r = json.loads((out / "result.json").read_text())
    assert r["evaluations"] <= 61  # the original, then one start of at most 60 solves
    assert r["certificate"]["gap_points"] < 1e-3
    x = np.array([r["design"][n] for n in sc.DESIGN_VARIABLES])
    F, F0 = ne.objectives(x), ne.objectives(ne.B2)
    assert abs(100 * (1 - np.max(F[CASE3] / F0[CASE3])) - r["certificate"]["design_percent"]) < 1e-6


def test_bad_slider_input_is_one_line(capsys, tmp_path):
    code, _, err = run_cli(
        capsys, "optimize", "--linkage", "slider-crank", "--case", "3", "--algorithm", "convex", "--out", tmp_path / "x"
    )
    one_line_error(code, err, "--balanced")
    code, _, err = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--design", "x.json")
    one_line_error(code, err, "x.json")


def test_a_four_bar_file_without_linkage_table_stays_a_four_bar(capsys, tmp_path):
    f = tmp_path / "fb.toml"
    f.write_text(
        "[design]\n"
        + "\n".join(
            f"{n} = {v!r}"
            for n, v in zip(
                "L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3".split(),
                [
                    0.1,
                    0.4,
                    0.3,
                    0.35,
                    0.0,
                    0.0,
                    0.0,
                    0.19625,
                    0.785,
                    0.58875,
                    1.635417e-4,
                    1.046667e-2,
                    4.415625e-3,
                    0.05,
                    0.2,
                    0.15,
                ],
            )
        )
    )
    code, out, err = run_cli(capsys, "simulate", "--mechanism", f)
    assert code == 0, err
    assert "X_O4" in out
    code, _, err = run_cli(capsys, "simulate", "--mechanism", f, "--linkage", "slider-crank")
    assert code == 2


@pytest.mark.slow
def test_reproduce_table_for_the_slider_crank(capsys, tmp_path):
    out = tmp_path / "rep"
    code, text, err = run_cli(
        capsys, "reproduce", "--linkage", "slider-crank", "--evaluations", "300", "--out", out, "--quiet"
    )
    assert code == 0, err
    table = text.split("Peak |f|")[0]  # the reductions, before the table of peaks
    rows = {ln.split("|")[1].strip(): ln.split("|")[2:-1] for ln in table.splitlines() if ln.startswith("| ")}
    assert len(rows["X_O1"]) == 10
    assert rows["quantity"][9].strip() == "Case 3 convex balanced"
    r = json.loads((out / "case3-cs" / "result.json").read_text())
    x = np.array([r["design"][n] for n in sc.DESIGN_VARIABLES])
    red = 100 * (1 - ne.objectives(x) / ne.objectives(ne.B2))
    col = 7  # case 3 cs
    for j, n in enumerate(ne.RESPONSES):
        assert abs(float(rows[n][col].strip().strip("*")) - red[j]) < 0.0006, n
    # X_B = -m3 x_B'' is fixed by the geometry: no mass distribution reduces every
    # reaction by more than X_B's reduction at that geometry
    for c in ("1", "2"):
        for alg in ("fa", "cs", "hcsfa"):
            r = json.loads((out / f"case{c}-{alg}" / "result.json").read_text())
            assert r["certificate"]["bound_percent"] <= r["reduction_percent"]["X_B"] + 1e-6
    convex = json.loads((out / "case3-convex" / "result.json").read_text())
    assert convex["balanced"] and convex["evaluations"] <= 300
    before = (out / "case1-fa" / "result.json").stat().st_mtime_ns
    table_before = (out / "table3.md").read_bytes()
    code, text2, _ = run_cli(
        capsys, "reproduce", "--linkage", "slider-crank", "--evaluations", "300", "--out", out, "--quiet"
    )
    assert code == 0 and (out / "table3.md").read_bytes() == table_before
    assert (out / "case1-fa" / "result.json").stat().st_mtime_ns == before


def test_draw_places_joints_and_mass_centres_by_the_oracle(capsys, tmp_path):
    from fourbar.linkages.slider_crank import drawing as slider_drawing

    for x in (ne.B2, np.array([0.047, 0.21, 0.004, 1.0, -2.0, 0.1, 0.4, 0.5, 2e-5, 1e-3, 0.03, 0.15])):
        for th in (0.0, 1.0, 4.0):
            p = slider_drawing.points(x, th)
            k = ne.kinematics(x, np.array([th]), 1.0)
            for name in ("A", "B", "C1", "C2"):
                np.testing.assert_allclose(p[name], k[name][0][:, 0], atol=1e-14)
    out = tmp_path / "sc.png"
    code, _, err = run_cli(capsys, "draw", "--linkage", "slider-crank", "--angle", "30", "--out", out)
    assert code == 0, err
    assert out.stat().st_size > 0


def _fj(out, name):
    return float(next(line.split()[1] for line in out.splitlines() if line.split()[:1] == [name]))


def test_rpm_reaches_the_slider_crank(capsys):
    # the shaking force is inertial only: at twice the crank speed it is four times larger (omega^2)
    _, slow, _ = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--rpm", "750")
    _, fast, _ = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--rpm", "1500")
    assert "at 750 rpm" in slow and "at 1500 rpm" in fast
    for name in ("F_shx", "F_shy", "M_sh"):
        assert _fj(fast, name) == pytest.approx(4 * _fj(slow, name), rel=1e-5)


def test_four_bar_only_options_are_refused_for_the_slider_crank(capsys, tmp_path):
    code, _, err = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--min-transmission-angle", "40")
    one_line_error(code, err, "--min-transmission-angle is for the four-bar")
    four_bar = tmp_path / "x.json"
    four_bar.write_text(
        json.dumps(
            dict(
                zip(
                    "L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3".split(),
                    [
                        0.1,
                        0.4,
                        0.3,
                        0.35,
                        0.0,
                        0.0,
                        0.0,
                        0.19625,
                        0.785,
                        0.58875,
                        1.635417e-4,
                        1.046667e-2,
                        4.415625e-3,
                        0.05,
                        0.2,
                        0.15,
                    ],
                )
            )
        )
    )
    code, _, err = run_cli(
        capsys,
        "optimize",
        "--linkage",
        "slider-crank",
        "--case",
        "3",
        "--balanced",
        "--start",
        four_bar,
        "--out",
        tmp_path / "o",
    )
    one_line_error(code, err, f"{four_bar} is a four-bar but --linkage says slider-crank")
    code, _, err = run_cli(
        capsys, "optimize", "--linkage", "slider-crank", "--case", "3", "--counterweights", "--out", tmp_path / "o"
    )
    one_line_error(code, err, "--counterweights is for the four-bar")
    assert not (tmp_path / "o").exists()
