"""Clearance of counterweights (issue 24, item 2): ``[clearance] lowest_y`` respected by
the search, both rules checked over the revolution.

Disc paths come from the independent oracle's angles (tests/reference/newton_euler.py
kinematics: theta1, theta2, theta3) and the link frames of docs/counterweights.md,
written out here.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from fourbar import DESIGN_VARIABLES
from fourbar.balancing.counterweights.clearance import Clearance, parse_clearance
from fourbar.io import UsageError
from tests.helpers import one_line_error, run_cli
from tests.reference import newton_euler as ne

CW = "[counterweights]\nlinks = [1, 3]\nradius = [0.2, 0.4, 0.4]\nmax_mass = [0.6, 2.4, 1.8]\n"


def _file(tmp_path, extra):
    b1 = (Path(__file__).parents[1] / "examples" / "b1.toml").read_text()
    f = tmp_path / "m.toml"
    f.write_text(b1 + "\n" + CW + "\n" + extra)
    return f


def _point_to_segment(pt, a, b):
    """Distance from points pt (n, 2) to the segments a-b (n, 2): the nearest point's projection."""
    d = b - a
    n = np.sum(d * d, axis=1)
    t = np.clip(np.sum((pt - a) * d, axis=1) / np.where(n > 0, n, 1.0), 0.0, 1.0)
    return np.linalg.norm(pt - a - t[:, None] * d, axis=1)


def _capsule_gap(s1, e1, r1, s2, e2, r2):
    """Least distance (n,) between capsules (segment s-e, radius r): along the first segment
    the distance to the second is convex, so a golden-section search finds its minimum."""
    lo, hi = np.zeros(len(s1)), np.ones(len(s1))
    g = (math.sqrt(5) - 1) / 2

    def f(t):
        return _point_to_segment(s1 + t[:, None] * (e1 - s1), s2, e2)

    for _ in range(80):
        a, b = hi - g * (hi - lo), lo + g * (hi - lo)
        left = f(a) < f(b)
        hi, lo = np.where(left, b, hi), np.where(left, lo, a)
    return f(0.5 * (lo + hi)) - r1 - r2


def _lowest_and_gap(x, discs, n=20000):
    """The lowest point of every counterweight (each disc, and its arm: the strip of its
    width from the joint to the disc's centre, held by the capsule of radius half its
    width) and the least gap between counterweights of different links over the
    revolution, from the oracle's angles, m."""
    th1 = np.linspace(0, 2 * math.pi, n, endpoint=False)
    k = ne.kinematics(x, th1, 2 * math.pi * 5)
    L4 = x[3]
    base = {1: np.zeros((n, 2)), 3: np.column_stack([np.full(n, L4), np.zeros(n)])}
    heading = {1: k["theta1"], 3: k["theta3"]}
    paths = []
    for p, parts in discs.items():
        for q in parts:
            t = heading[int(p)] + q["angle"]
            c = base[int(p)] + q["radius"] * np.column_stack([np.cos(t), np.sin(t)])
            paths.append((int(p), q["diameter"] / 2, c, c))
            paths.append((int(p), q["arm_width"] / 2, base[int(p)], c))
    low = min(float(np.min(np.minimum(s[:, 1], e[:, 1]) - a)) for _, a, s, e in paths)
    gap = min(
        float(np.min(_capsule_gap(s1, e1, a1, s2, e2, a2)))
        for i, (l1, a1, s1, e1) in enumerate(paths)
        for (l2, a2, s2, e2) in paths[i + 1 :]
        if l1 != l2
    )
    return low, gap


@pytest.mark.slow  # two counterweight runs, one of 400 boxes: 7 s
def test_the_lowest_y_is_respected_and_both_rules_are_checked(tmp_path, capsys):
    out = tmp_path / "cw"
    f = _file(tmp_path, "[clearance]\nlowest_y = -0.05\ngap = 0.01\n")
    code, text, err = run_cli(
        capsys, "optimize", "--mechanism", f, "--counterweights", "--case", 3, "--balanced", "--out", out
    )
    assert code == 0, err
    r = json.loads((out / "result.json").read_text())
    discs = {p: link["parts"] for p, link in r["counterweights"]["links"].items() if link["parts"]}
    assert discs, "B1 takes counterweights within the rule"
    x = np.array([r["design"][n] for n in DESIGN_VARIABLES])
    low, gap = _lowest_and_gap(x, discs)
    assert low >= -0.05 - 1e-9  # respected at every crank angle
    c = r["clearance"]
    assert c["lowest_y_met"] is True and c["gap_met"] is (gap >= 0.01)
    assert c["lowest_y"]["y"] == pytest.approx(low, abs=2e-4)  # 3600 angles against 20 000
    assert c["least_gap"]["gap"] == pytest.approx(gap, abs=2e-4)
    assert "clearance: lowest counterweight point" in text and "rule >= -50.0 mm: met" in text
    # without the rule the rocker's disc goes below it: the rule changed the answer
    code, _, err = run_cli(capsys, "optimize", "--mechanism", _file(tmp_path / "", ""), "--counterweights", "--case", 3,
                           "--balanced", "--out", tmp_path / "free", "--force")  # fmt: skip
    assert code == 0, err
    free = json.loads((tmp_path / "free" / "result.json").read_text())
    assert free["clearance"]["lowest_y"]["y"] < -0.05 and free["clearance"]["lowest_y_met"] is None


def test_a_rule_the_bars_break_leaves_no_room(tmp_path, capsys):
    f = _file(tmp_path, "[clearance]\nlowest_y = -0.05\n").read_text().replace("links = [1, 3]", "links = [1, 2, 3]")
    g = tmp_path / "g.toml"
    g.write_text(f)
    code, _, err = run_cli(
        capsys, "optimize", "--mechanism", g, "--counterweights", "--case", 3, "--out", tmp_path / "o"
    )
    one_line_error(
        code, err, "leaves link 2 no room for a counterweight (its joint O2 itself comes down to y = -0.1 m)"
    )


@pytest.mark.parametrize(
    "table, message",
    [
        ({"lowest": -0.1}, "unknown key 'lowest'; did you mean 'lowest_y'?"),
        ({"lowest_y": "low"}, "lowest_y must be a number of metres"),
        ({"gap": -0.01}, "gap must be >= 0 m"),
    ],
)
def test_bad_clearance_tables_are_one_line_errors(table, message):
    with pytest.raises(UsageError, match=message.replace("(", r"\(").replace(")", r"\)").replace("?", r"\?")):
        parse_clearance(table, "m.toml")
    assert parse_clearance({"lowest_y": -0.1}, "m.toml") == Clearance(-0.1, None)
