"""What the command line says about the linkage: `fourbar draw`, the kinematic
facts and the peak and RMS figures of `simulate` and `optimize` (mechanism.png,
result.json), checked against the Newton-Euler oracle and closed forms, not
against the library."""

import json
import math

import numpy as np
import pytest
from PIL import Image

from fourbar import benchmark
from fourbar.linkages.fourbar import drawing
from tests.helpers import one_line_error, run_cli
from tests.reference import newton_euler

B1 = benchmark.ORIGINAL
NAMES = ("L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3").split()


def run(capsys, *argv):
    return run_cli(capsys, *argv)


@pytest.fixture
def spy(monkeypatch):
    """Records the calls of the drawing functions (and lets them draw)."""
    calls = {}

    def wrap(name):
        real = getattr(drawing, name)

        def f(*a, **k):
            calls[name] = (a, k, real(*a, **k))
            return calls[name][2]

        monkeypatch.setattr(drawing, name, f)

    wrap("comparison_figure")
    wrap("animate_revolution")
    return calls


def test_draw_a_result_side_by_side_and_animated(capsys, tmp_path, spy):
    opt = B1.copy()
    opt[[4, 7, 13]] = math.pi, 0.4, 0.06  # a counterweighted crank
    res = tmp_path / "result.json"
    res.write_text(json.dumps({"design": dict(zip(NAMES, opt)), "original_design": dict(zip(NAMES, B1)), "rpm": 450.0}))
    png, gif = tmp_path / "m.png", tmp_path / "m.gif"
    code, out, err = run(capsys, "draw", res, "--angle", 30, "--out", png, "--animate", gif, "--frames", 4)
    assert code == 0, err
    assert out.count("crank-rocker") == 2 and f"wrote {png}" in out
    (path, designs, theta1), _, drawn = spy["comparison_figure"]
    assert [label for label, _ in designs] == ["original", "optimised"]
    np.testing.assert_array_equal(designs[0][1], B1)
    np.testing.assert_array_equal(designs[1][1], opt)
    assert theta1 == pytest.approx(math.radians(30))
    ref = newton_euler.kinematics(opt, np.array([math.radians(30)]), 1.0)
    O3 = opt[0] * np.array([math.cos(theta1), math.sin(theta1)]) + opt[1] * np.array(
        [math.cos(ref["theta2"][0]), math.sin(ref["theta2"][0])]
    )
    np.testing.assert_allclose(drawn[1]["O3"], O3, atol=1e-9)
    np.testing.assert_allclose(
        drawn[1]["C1"], 0.06 * np.array([math.cos(theta1 + math.pi), math.sin(theta1 + math.pi)]), atol=1e-12
    )
    (gpath, x), kw, anim = spy["animate_revolution"]
    np.testing.assert_array_equal(x, opt)
    assert kw["rpm"] == 450.0 and kw["frames"] == 4
    # the arrow's scale is the original's: 0.4 L4 per its largest shaking force
    ref0 = newton_euler.responses(B1, rpm=450.0, samples=5, duration=60 / 450.0)
    assert anim["arrow_scale"] == pytest.approx(
        0.4 * opt[3] / np.hypot(ref0["F_shx"][:-1], ref0["F_shy"][:-1]).max(), rel=1e-9
    )
    with Image.open(gif) as im:
        assert im.n_frames == 4
    assert png.read_bytes()[:4] == b"\x89PNG"


def test_draw_defaults_to_b1_and_mechanism_png(capsys, tmp_path, monkeypatch, spy):
    monkeypatch.chdir(tmp_path)
    code, out, err = run(capsys, "draw")
    assert code == 0, err
    assert (tmp_path / "mechanism.png").exists()
    np.testing.assert_array_equal(spy["comparison_figure"][0][1][0][1], B1)
    # B1 by hand: transmission angle 38.62..78.58 deg (law of cosines at |O2O4| = 0.25, 0.45 m)
    assert "transmission angle 38.62..78.58 deg" in out


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--design", "d.json", "--mechanism", "m.toml"], "give one of"),
        (["--out", "m.jpg2"], "--out must end in"),
        (["--animate", "m.png"], "--animate must end in .gif"),
        (["--angle", "inf"], "must be a finite number"),
        (["--frames", "1"], "must be an integer >= 2"),
        (["--rpm", "-3"], "must be a positive number"),
        (["nothere.json"], "result file not found"),
        (["."], "is a folder"),
        (["bad_result.json"], "not a fourbar result"),
        (["--design", "unassemblable.json"], "cannot be assembled over a whole revolution"),
    ],
)
def test_draw_bad_input(capsys, tmp_path, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "bad_result.json").write_text(json.dumps({"design": {}}))
    bad = dict(zip(NAMES, B1))
    bad["L1"] = 0.3
    (tmp_path / "unassemblable.json").write_text(json.dumps(bad))
    code, _, err = run(capsys, "draw", *argv)
    one_line_error(code, err, match)
    assert not (tmp_path / "mechanism.png").exists()


def test_optimize_writes_the_linkage_and_its_facts(capsys, tmp_path):
    out = tmp_path / "run"
    code, printed, err = run(
        capsys, "optimize", "--case", 3, "--algorithm", "cs", "--evaluations", 500, "--quiet", "--out", out
    )
    assert code == 0, err
    assert "B1 at 300 rpm, bounds b1" in printed and "original:  crank-rocker" in printed
    assert (out / "mechanism.png").read_bytes()[:4] == b"\x89PNG"
    r = json.loads((out / "result.json").read_text())
    x = np.array([r["design"][n] for n in NAMES])
    # facts of the optimised design against the oracle's kinematics on a dense revolution
    ref = newton_euler.responses(x, samples=20001, duration=0.2)
    mu = np.degrees(np.mod(ref["theta3"] - ref["theta2"], 2 * np.pi))
    k = r["kinematics"]
    assert k["transmission_angle_min_deg"] == pytest.approx(mu.min(), abs=1e-6)
    assert k["transmission_angle_max_deg"] == pytest.approx(mu.max(), abs=1e-6)
    th3 = np.degrees(ref["theta3"])
    assert k["rocker_swing_deg"] == pytest.approx(th3.max() - th3.min(), abs=1e-3)
    assert r["original_kinematics"]["transmission_angle_min_deg"] == pytest.approx(
        math.degrees(math.acos((0.4**2 + 0.3**2 - 0.25**2) / (2 * 0.4 * 0.3))), rel=1e-12
    )
    # peak and RMS on the run's grid, from the oracle; the summary prints both peaks
    ref = newton_euler.responses(x)
    ref0 = newton_euler.responses(B1)
    rows = {p[0]: p for p in (line.split() for line in printed.splitlines()) if p and p[0] in ref}
    for n in newton_euler.RESPONSES:
        assert float(rows[n][4]) == pytest.approx(np.abs(ref0[n]).max(), rel=1e-5), n
        assert float(rows[n][5]) == pytest.approx(np.abs(ref[n]).max(), rel=1e-5), n
    for n in ("F_shx", "M_sh"):
        assert r["measures"][n]["peak"] == pytest.approx(np.abs(ref[n]).max(), rel=1e-9)
        assert r["measures"][n]["rms"] == pytest.approx(np.sqrt(np.mean(ref[n][:-1] ** 2)), rel=1e-9)
    assert r["measures"]["M_sh"]["unit"] == "N m"


def test_simulate_prints_peak_rms_and_kinematics(capsys):
    code, out, err = run(capsys, "simulate", "--rpm", 600)
    assert code == 0, err
    assert out.startswith("B1 original at 600 rpm")
    assert "kinematics: crank-rocker, transmission angle 38.62..78.58 deg" in out
    ref = newton_euler.responses(B1, rpm=600, samples=201, duration=0.1)
    rows = {p[0]: p for p in (line.split() for line in out.splitlines()) if p and p[0] in ref}
    for n in newton_euler.RESPONSES:
        F_j, peak, rms = (float(v) for v in rows[n][1:4])
        f = ref[n]
        assert F_j == pytest.approx(np.sqrt(np.sum(f**2)) / 200, rel=1e-5)
        assert peak == pytest.approx(np.abs(f).max(), rel=1e-5)
        assert rms == pytest.approx(np.sqrt(np.mean(f[:-1] ** 2)), rel=1e-5)
        assert rows[n][4:] == (["N", "m"] if n in ("M1", "M_sh") else ["N"])
    assert "F_j = sqrt(sum of f_j(t_i)^2" in out
