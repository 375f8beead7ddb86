"""The slider-crank's figures checked by their content against the independent
Newton-Euler oracle (tests/reference/slider_crank_newton_euler.py), not the library:
the animated revolution (every frame's drawn joints, block, guide and shaking-force
arrow), ``simulate --plot`` (the plotted curves) and ``simulate --csv`` (the columns)."""

import csv
import json

import numpy as np
import pytest
from PIL import Image

from fourbar import plots, registry
from fourbar.animation import _data
from fourbar.linkages.slider_crank import drawing as slider_drawing
from tests.helpers import one_line_error, run_cli
from tests.reference import slider_crank_newton_euler as ne

NAMES = "L1 L2 e alpha1 alpha2 m1 m2 m3 J1 J2 d1 d2".split()
#: an offset guide, a crank counterweight beyond O1 and the rod's mass centre off its line
BALANCED = np.array([0.047, 0.21, 0.004, np.pi, 2.5, 0.2, 0.5, 0.5, 3e-5, 1.5e-3, 0.04, 0.08])


def _oracle_frames(x, rpm, frames):
    """Oracle positions (frames, 2) of A, B, C1, C2 and shaking force (frames, 2) at
    theta1 = 2 pi k / frames."""
    th = 2 * np.pi * np.arange(frames) / frames
    k = ne.kinematics(x, th, rpm * 2 * np.pi / 60)
    r = ne.responses(x, rpm=rpm, samples=frames + 1)
    pts = {n: k[n][0].T for n in ("A", "B", "C1", "C2")}
    pts["O1"] = np.zeros((frames, 2))
    return th, pts, np.stack([r["F_shx"], r["F_shy"]], axis=-1)[:-1]


def _check_frame(drawn, x, p, F, scale):
    """One frame as the artists held it equals the oracle's points ``p`` (each (2,)) and,
    unless ``F`` is None, its shaking force ``F`` (2,) N as an arrow of ``scale`` m/N."""
    e = x[2]
    for gid, a, b in (("crank", "O1", "A"), ("rod", "A", "B"), ("arm1", "O1", "C1"), ("arm2", "A", "C2")):
        np.testing.assert_allclose(drawn[gid], [p[a], p[b]], atol=1e-12, err_msg=gid)
    np.testing.assert_allclose(drawn["joints"], [p["O1"], p["A"], p["B"]], atol=1e-12)
    for c in ("C1", "C2"):
        np.testing.assert_allclose(drawn[c], [p[c]], atol=1e-12, err_msg=c)
    corner, size = drawn["slider"]
    np.testing.assert_allclose(corner + size / 2, p["B"], atol=1e-12)  # the block is centred on B
    assert np.all(drawn["guide"][:, 1] == e) and drawn["guide"][0, 0] < p["B"][0] < drawn["guide"][1, 0]
    np.testing.assert_allclose(drawn["offset"][:, 1], [0.0, e])  # the offset e, from y = 0
    assert drawn["offset_label"] == {0.0: "e = 0 mm", 0.004: "e = 4 mm"}[e]
    assert np.all(drawn["axis"][:, 1] == 0.0)
    if F is not None:  # the arrow from O1
        np.testing.assert_allclose(drawn["shaking"], [scale * F], rtol=1e-9, atol=1e-12)


def test_every_frame_of_the_animation_is_the_oracles_revolution(tmp_path):
    frames, rpm = 7, 1200.0
    out = tmp_path / "sc.gif"
    d = slider_drawing.animate_revolution(
        out, [("original", ne.B2), ("balanced", BALANCED)], rpm=rpm, frames=frames, dpi=30
    )
    with Image.open(out) as im:
        assert im.n_frames == frames
    th, _, F0 = _oracle_frames(ne.B2, rpm, frames)
    np.testing.assert_allclose(d["theta1"], th, atol=1e-12)
    # one scale for both arrows: the original's largest force is 0.3 (L1 + L2) long
    assert d["arrow_scale"] == pytest.approx(0.3 * (ne.B2[0] + ne.B2[1]) / np.hypot(*F0.T).max(), rel=1e-9)
    for panel, x in zip(d["panels"], (ne.B2, BALANCED)):
        _, pts, F = _oracle_frames(x, rpm, frames)
        np.testing.assert_allclose(panel["F_sh"], F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
        assert len(panel["drawn"]) == frames
        for k, drawn in enumerate(panel["drawn"]):
            _check_frame(drawn, x, {n: v[k] for n, v in pts.items()}, F[k], d["arrow_scale"])
            assert f"{np.degrees(th[k]):5.1f} deg" in drawn["title"]
    # the balanced design's arrow is drawn shorter than the original's at its longest
    longest = [max(np.hypot(*f["shaking"][0]) for f in p["drawn"]) for p in d["panels"]]
    assert longest[1] < longest[0]


def test_the_picture_at_one_angle_is_the_oracles(tmp_path):
    th = np.radians(130.0)
    drawn = slider_drawing.figure(tmp_path / "sc.svg", [("original", ne.B2), ("balanced", BALANCED)], th)
    for d, x in zip(drawn, (ne.B2, BALANCED)):
        k = ne.kinematics(x, np.array([th]), 1.0)
        p = {"O1": np.zeros(2), **{n: k[n][0][:, 0] for n in ("A", "B", "C1", "C2")}}
        _check_frame({g: _data(a) for g, a in d["artists"].items()}, x, p, None, None)
    assert "<svg" in (tmp_path / "sc.svg").read_text()[:2000]


@pytest.mark.parametrize("frames", [1, 0, 2.5, True, "4"])
def test_bad_frames(tmp_path, frames):
    with pytest.raises(ValueError, match="frames must be an integer >= 2"):
        slider_drawing.animate_revolution(tmp_path / "x.gif", [("B2", ne.B2)], frames=frames)
    assert not list(tmp_path.iterdir())


def _slider_result(tmp_path, x, x0=ne.B2, rpm=900.0):
    res = tmp_path / "result.json"
    res.write_text(
        json.dumps(
            {
                "linkage": "slider-crank",
                "design": dict(zip(NAMES, map(float, x))),
                "original_design": dict(zip(NAMES, map(float, x0))),
                "rpm": rpm,
                "mechanism": "b2",
            }
        )
    )
    return res


def test_draw_a_slider_result_animated_original_vs_optimised(capsys, tmp_path, monkeypatch):
    calls = {}
    real = slider_drawing.animate_revolution

    def spy(*a, **k):
        calls["anim"] = (a, k, real(*a, **k))
        return calls["anim"][2]

    monkeypatch.setattr(slider_drawing, "animate_revolution", spy)
    res = _slider_result(tmp_path, BALANCED)
    gif, png = tmp_path / "sc.gif", tmp_path / "sc.png"
    # no --linkage: the result says it is a slider-crank
    code, out, err = run_cli(capsys, "draw", res, "--animate", gif, "--frames", 5, "--out", png)
    assert code == 0, err
    assert f"wrote {gif} (original and optimised, 5 frames, 900 rpm)" in out and f"wrote {png}" in out
    (path, designs), kw, d = calls["anim"]
    assert [label for label, _ in designs] == ["original", "optimised"] and kw["rpm"] == 900.0
    for panel, x in zip(d["panels"], (ne.B2, BALANCED)):
        _, pts, F = _oracle_frames(x, 900.0, 5)
        for k, drawn in enumerate(panel["drawn"]):
            _check_frame(drawn, x, {n: v[k] for n, v in pts.items()}, F[k], d["arrow_scale"])
    with Image.open(gif) as im:
        assert im.n_frames == 5


def test_draw_the_builtin_b2_animated_only(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, "draw", "--linkage", "slider-crank", "--animate", "b2.gif", "--frames", 3)
    assert code == 0, err
    assert "1500 rpm" in out and not (tmp_path / "mechanism.png").exists()  # --animate alone: no picture
    with Image.open(tmp_path / "b2.gif") as im:
        assert im.n_frames == 3


@pytest.mark.parametrize(
    "argv, match",
    [
        (["--linkage", "slider-crank", "--animate", "x.gif", "--frames", "1"], "must be an integer >= 2"),
        (["--linkage", "slider-crank", "--animate", "x.gif", "--frames", "many"], "invalid int value"),
        (["--linkage", "slider-crank", "--animate", "x.png"], "--animate must end in .gif"),
        (["--linkage", "slider-crank", "--animate", "sub"], "--animate must end in .gif"),
        (["--linkage", "slider-crank", "--animate", "folder.gif"], "--animate folder.gif is a folder"),
        (["--linkage", "slider-crank", "--out", "m.jpg2"], "--out must end in"),
        (["--linkage", "slider-crank", "--animate", "/proc/fourbar/x.gif"], "/proc/fourbar"),
        (
            ["four.json", "--linkage", "slider-crank", "--animate", "x.gif"],
            "is a four-bar but --linkage says slider-crank",
        ),
        (
            ["slider.json", "--linkage", "four-bar", "--animate", "x.gif"],
            "is a slider-crank but --linkage says four-bar",
        ),
        (["short.json", "--animate", "x.gif"], "optimised: the rod cannot reach the guide"),
        (["nothere.json", "--linkage", "slider-crank"], "result file not found"),
    ],
)
def test_draw_slider_bad_input_is_one_line(capsys, tmp_path, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    (tmp_path / "folder.gif").mkdir()
    (tmp_path / "four.json").write_text(json.dumps({"design": {"L1": 1.0}, "original_design": {}}))
    _slider_result(tmp_path, BALANCED).rename(tmp_path / "slider.json")
    short = BALANCED.copy()
    short[1] = short[0] + abs(short[2])  # L2 = L1 + |e|: B cannot stay on the guide at 270 deg
    _slider_result(tmp_path, short).rename(tmp_path / "short.json")
    code, _, err = run_cli(capsys, "draw", *argv)
    one_line_error(code, err, match)
    assert not [p for p in tmp_path.glob("*.gif*") if p.is_file()]


def test_simulate_plot_draws_the_oracles_curves(capsys, tmp_path, monkeypatch):
    calls = {}
    real = plots.responses_figure

    def spy(*a, **k):
        calls["plot"] = real(*a, **k)
        return calls["plot"]

    monkeypatch.setattr(plots, "responses_figure", spy)
    png = tmp_path / "r.png"
    code, out, err = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--rpm", "1200", "--plot", png)
    assert code == 0, err
    assert png.read_bytes()[:4] == b"\x89PNG" and f"wrote {png}" in out
    r = ne.responses(ne.B2, rpm=1200.0)
    drawn = calls["plot"]
    assert sorted(name for name, _ in drawn) == sorted(ne.RESPONSES)  # every response, once
    for (name, _), (deg, values) in drawn.items():
        np.testing.assert_allclose(deg, np.degrees(r["theta1"]), atol=1e-12)
        np.testing.assert_allclose(values, r[name], rtol=1e-9, atol=1e-9 * np.abs(r[name]).max(), err_msg=name)


def test_the_slider_panels_are_the_four_bars_layout_with_units():
    four, slider = registry.get("four-bar").panels, registry.get("slider-crank").panels
    assert len(four) == len(slider) == 4
    assert sorted(n for _, names, _ in slider for n in names) == sorted(ne.RESPONSES)
    assert [h for h, _, _ in four][2:] == [h for h, _, _ in slider][2:]  # shaking panels alike
    for _, names, unit in slider:
        assert unit == ("moment [N m]" if set(names) <= {"M1", "M_sh"} else "force [N]")


def test_simulate_csv_columns_with_units_equal_the_oracle(capsys, tmp_path):
    f = tmp_path / "r.csv"
    code, _, err = run_cli(capsys, "simulate", "--linkage", "slider-crank", "--csv", f)
    assert code == 0, err
    rows = list(csv.reader(f.open()))
    head, data = rows[0], np.array(rows[1:], dtype=float)
    assert data.shape == (201, len(head))
    col = {h: data[:, j] for j, h in enumerate(head)}
    r = ne.responses(ne.B2)
    units = {"t": "s", "theta1": "rad", "theta2": "rad", "xB": "m", "M1": "N m", "M_sh": "N m"}
    for name in ("t", "theta1", "theta2", "xB", *ne.RESPONSES):
        h = f"{name} [{units.get(name, 'N')}]"
        np.testing.assert_allclose(col[h], r[name], rtol=1e-9, atol=1e-9 * np.abs(r[name]).max(), err_msg=h)
    # the slider's velocity and acceleration, by differentiating the oracle's x_B over the grid
    dt = r["t"][1]
    np.testing.assert_allclose(
        col["vB [m/s]"][1:-1], (r["xB"][2:] - r["xB"][:-2]) / (2 * dt), atol=2e-3 * np.abs(col["vB [m/s]"]).max()
    )
    np.testing.assert_allclose(
        col["aB [m/s^2]"][1:-1],
        (r["xB"][2:] - 2 * r["xB"][1:-1] + r["xB"][:-2]) / dt**2,
        atol=2e-3 * np.abs(col["aB [m/s^2]"]).max(),
    )


@pytest.mark.parametrize("option", ["--plot", "--csv"])
def test_simulate_slider_output_is_a_folder(capsys, tmp_path, option):
    code, _, err = run_cli(capsys, "simulate", "--linkage", "slider-crank", option, tmp_path)
    one_line_error(code, err, f"{option} {tmp_path} is a folder")
