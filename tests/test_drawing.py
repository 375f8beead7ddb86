"""Pictures of the linkage checked by their content: the drawn joints, mass centres
and shaking-force arrow equal the kinematics and loads of the independent
Newton-Euler oracle (tests/reference/newton_euler.py), placed by the conventions
of docs/conventions.md (C_p at d_p, alpha_p from the base joint O1, O2, O4)."""

import numpy as np
import pytest
from PIL import Image

from fourbar.linkages.fourbar import drawing
from fourbar.linkages.fourbar.benchmark import ORIGINAL
from tests.reference import newton_euler

# a counterweighted crank and rocker: C1 beyond O1, C2 and C3 off their links' lines
COUNTERWEIGHTED = ORIGINAL.copy()
COUNTERWEIGHTED[[4, 5, 6, 7, 13, 15]] = np.pi, 0.3, 0.5, 0.4, 0.08, 0.2


def e(a):
    return np.array([np.cos(a), np.sin(a)])


def expected_points(x, th1, th2, th3):
    """Joints and mass centres from the oracle's angles, by the conventions, m."""
    L1, L2, L3, L4, a1, a2, a3 = x[:7]
    d1, d2, d3 = x[13:16]
    O2 = L1 * e(th1)
    O4 = np.array([L4, 0.0])
    return {
        "O1": np.zeros(2),
        "O2": O2,
        "O3": O2 + L2 * e(th2),
        "O4": O4,
        "C1": d1 * e(th1 + a1),
        "C2": O2 + d2 * e(th2 + a2),
        "C3": O4 + d3 * e(th3 + a3),
        "O3_from_rocker": O4 + L3 * e(th3),
    }


#: every drawn bar and arm: (gid, start point, end point)
SEGMENTS = (
    ("link1", "O1", "O2"),
    ("link2", "O2", "O3"),
    ("link3", "O4", "O3_from_rocker"),
    ("arm1", "O1", "C1"),
    ("arm2", "O2", "C2"),
    ("arm3", "O4", "C3"),
)


def check_drawn(artists, want):
    """Every bar, arm, marker as the artists hold it (Line2D data) equals ``want``, m."""
    xy = {g: a.get_xydata() for g, a in artists.items() if g != "shaking"}
    for gid, a, b in SEGMENTS:
        np.testing.assert_allclose(xy[gid], [want[a], want[b]], atol=1e-9, err_msg=gid)
    for c in ("C1", "C2", "C3"):
        np.testing.assert_allclose(xy[c], [want[c]], atol=1e-9, err_msg=c)
    np.testing.assert_allclose(xy["pivots"], [want["O1"], want["O4"]], atol=1e-12)
    np.testing.assert_allclose(xy["joints"], [want[p] for p in ("O1", "O2", "O3", "O4")], atol=1e-9)


def test_comparison_picture_shows_the_true_joints_and_mass_centres(tmp_path):
    k, n = 2, 12  # theta1 = 60 deg on a 12-step revolution
    ref = {
        name: newton_euler.responses(x, samples=n + 1, duration=0.2)
        for name, x in (("original", ORIGINAL), ("counterweighted", COUNTERWEIGHTED))
    }
    th1 = ref["original"]["theta1"][k]
    out = tmp_path / "cmp.png"
    drawn = drawing.comparison_figure(out, [("original", ORIGINAL), ("counterweighted", COUNTERWEIGHTED)], th1)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for d, (name, x) in zip(drawn, (("original", ORIGINAL), ("counterweighted", COUNTERWEIGHTED))):
        r = ref[name]
        check_drawn(d["artists"], expected_points(x, r["theta1"][k], r["theta2"][k], r["theta3"][k]))
    # the counterweight lies beyond O1, opposite the crank pin
    assert drawn[1]["C1"] @ drawn[1]["O2"] < 0 < drawn[0]["C1"] @ drawn[0]["O2"]


def test_svg_output(tmp_path):
    out = tmp_path / "b1.svg"
    drawing.linkage_figure(out, ORIGINAL, 0.3)
    assert "<svg" in out.read_text()[:2000]


def test_animation_frames_and_shaking_force_arrow(tmp_path):
    frames, rpm = 6, 600.0
    out = tmp_path / "rev.gif"
    d = drawing.animate_revolution(out, COUNTERWEIGHTED, rpm=rpm, frames=frames, dpi=30)
    with Image.open(out) as im:
        assert im.n_frames == frames
    r = newton_euler.responses(COUNTERWEIGHTED, rpm=rpm, samples=frames + 1, duration=60 / rpm)
    np.testing.assert_allclose(d["theta1"], 2 * np.pi * np.arange(frames) / frames, atol=1e-12)
    F = np.stack([r["F_shx"], r["F_shy"]], axis=-1)[:-1]
    np.testing.assert_allclose(d["F_sh"], F, rtol=1e-9, atol=1e-9 * np.abs(F).max())
    for k in range(frames):
        want = expected_points(COUNTERWEIGHTED, r["theta1"][k], r["theta2"][k], r["theta3"][k])
        for p in ("O2", "O3", "C1", "C2", "C3"):
            np.testing.assert_allclose(d[p][k], want[p], atol=1e-9)
    # the artists hold the last frame: linkage and arrow (from O1, force times the scale)
    k = frames - 1
    check_drawn(d["artists"], expected_points(COUNTERWEIGHTED, r["theta1"][k], r["theta2"][k], r["theta3"][k]))
    q = d["artists"]["shaking"]
    np.testing.assert_allclose(q.get_offsets()[0], [0.0, 0.0])
    np.testing.assert_allclose([q.U[0], q.V[0]], d["arrow_scale"] * F[k], rtol=1e-9)
    assert d["arrow_scale"] > 0


def test_bad_frames(tmp_path):
    with pytest.raises(ValueError, match="frames"):
        drawing.animate_revolution(tmp_path / "x.gif", ORIGINAL, frames=1)


def test_counterweight_discs_turn_with_their_links(tmp_path):
    """Discs given in their link's frame (distance from the base joint, angle from the link
    line, counter-clockwise) are drawn there at every frame, each on an arm from the joint;
    frames from the oracle's angles."""
    discs = {
        "1": [{"mass": 0.1, "radius": 0.06, "angle": 2.8, "diameter": 0.04}],
        "3": [
            {"mass": 0.2, "radius": 0.09, "angle": -2.6, "diameter": 0.05},
            {"mass": 0.2, "radius": 0.09, "angle": 2.9, "diameter": 0.05},
        ],
    }
    frames, rpm = 5, 300.0
    d = drawing.animate_revolution(tmp_path / "cw.gif", ORIGINAL, rpm=rpm, frames=frames, dpi=30, parts=discs)
    r = newton_euler.responses(ORIGINAL, rpm=rpm, samples=frames + 1, duration=60 / rpm)
    L4 = ORIGINAL[3]
    for k in range(frames):
        want = [e(r["theta1"][k] + q["angle"]) * q["radius"] for q in discs["1"]]
        want += [np.array([L4, 0.0]) + e(r["theta3"][k] + q["angle"]) * q["radius"] for q in discs["3"]]
        np.testing.assert_allclose(d["discs"][k], want, atol=1e-9)
        drawn = d["drawn"][k]
        for i, (c, q) in enumerate(zip(want, discs["1"] + discs["3"])):
            np.testing.assert_allclose(drawn[f"part{i}"], [*c, q["diameter"] / 2], atol=1e-9)
            joint = np.zeros(2) if i == 0 else np.array([L4, 0.0])
            np.testing.assert_allclose(drawn[f"partarm{i}"], [joint, c], atol=1e-9)
    # the still picture of a counterweight result: the discs inside the axes
    drawn = drawing.comparison_figure(tmp_path / "cw.png", [("a", ORIGINAL), ("b", ORIGINAL)], 0.5, parts=discs)
    assert len(drawn[0]["parts"]) == 0 and len(drawn[1]["parts"]) == 3


def test_draw_of_a_counterweight_result_shows_its_discs(tmp_path, capsys):
    from tests.helpers import run_cli

    run = tmp_path / "cw"
    code, _, err = run_cli(capsys, "optimize", "--counterweights", "--case", 3, "--balanced", "--out", run)
    assert code == 0, err
    code, out, err = run_cli(
        capsys, "draw", run / "result.json", "--out", tmp_path / "p.png", "--animate", tmp_path / "a.gif", "--frames", 4
    )
    assert code == 0, err
    assert "counterweight on link 1: 2 discs" in out and "counterweight on link 3: 2 discs" in out
    assert "with counterweights:" in out
    with Image.open(tmp_path / "a.gif") as im:
        assert im.n_frames == 4
