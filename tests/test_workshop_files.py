"""parts.csv and parts.dxf of a counterweight result, read back as a workshop would and
re-evaluated: the discs drawn, with the plate's density and thickness, rebuild the
counterweighted design, whose objectives by the independent Newton-Euler oracle are the
reported reductions (issue 24, item 3).

The rebuild is written here from the files' own numbers: a solid disc of radius a and
thickness t at (x, y) from the joint has mass rho t pi a^2 and adds m (1, x, y, x^2 + y^2 +
a^2 / 2) to (m, u, v, I) of its link (its centroidal inertia is m a^2 / 2); an arm, a
rectangle of the plate with sides L and b (its outline's corners), has mass rho t L b at
its corners' mean c and adds m (1, c_x, c_y, |c|^2 + (L^2 + b^2) / 12).
"""

import csv
import json
import math

import ezdxf
import numpy as np
import pytest

from tests.helpers import run_cli
from tests.reference import newton_euler as ne


def _added_from_dxf(path, density, thickness, arm_kg_per_m=None):
    """(3, 4) moments (dm, du, dv, dI) per link from the circles (discs) and the closed
    outlines (arms) of the FRONT and BACK layers; and the arms' (length, width) (m). An
    arm is of the plate, or of ``arm_kg_per_m`` (kg/m, from parts.csv) when given."""
    added, arms = np.zeros((3, 4)), []
    doc = ezdxf.readfile(path)
    for p in (1, 2, 3):
        for e in doc.blocks.get(f"LINK{p}"):
            if e.dxf.layer not in ("FRONT", "BACK"):
                continue
            if e.dxftype() == "CIRCLE":
                a, x, y = e.dxf.radius / 1e3, e.dxf.center.x / 1e3, e.dxf.center.y / 1e3
                m = density * thickness * math.pi * a * a
                added[p - 1] += m * np.array([1.0, x, y, x * x + y * y + a * a / 2])
            elif e.dxftype() == "LWPOLYLINE":
                corners = np.array([(q[0], q[1]) for q in e.get_points()]) / 1e3
                assert e.closed and len(corners) == 4
                sides = np.hypot(*(np.roll(corners, -1, axis=0) - corners).T)
                L, b = max(sides), min(sides)
                c = corners.mean(axis=0)
                m = density * thickness * L * b if arm_kg_per_m is None else arm_kg_per_m * L
                added[p - 1] += m * np.array([1.0, c[0], c[1], c @ c + (L * L + b * b) / 12])
                arms.append((p, L, b))
    return added, arms


def _design_with(x0, added):
    """The original design (16,) with moments ``added`` on its links, by hand (parallel axes)."""
    x = np.array(x0, dtype=float)
    for p in range(3):
        m, J, d, al = x[7 + p], x[10 + p], x[13 + p], x[4 + p]
        phi = np.array([m, m * d * math.cos(al), m * d * math.sin(al), J + m * d * d]) + added[p]
        M = phi[0]
        D = math.hypot(phi[1], phi[2]) / M
        x[7 + p], x[13 + p], x[4 + p], x[10 + p] = M, D, math.atan2(phi[2], phi[1]), phi[3] - M * D * D
    return x


def test_the_workshop_files_rebuild_the_reported_optimum(tmp_path, capsys):
    out = tmp_path / "cw"
    code, text, err = run_cli(capsys, "optimize", "--counterweights", "--case", "3", "--balanced", "--out", out)
    assert code == 0, err
    assert "parts.csv and parts.dxf" in text
    r = json.loads((out / "result.json").read_text())
    spec = r["counterweights"]["spec"]
    rows = list(csv.DictReader((out / "parts.csv").open()))
    assert rows and all(row["face"] in ("front", "back") for row in rows)
    # the CSV and the DXF say the same discs
    added, arms = _added_from_dxf(out / "parts.dxf", spec["density"], spec["thickness"])
    listed = sorted(
        (int(row["link"]), float(row["arm_length_mm"]) / 1e3, float(row["arm_width_mm"]) / 1e3) for row in rows
    )
    assert len(arms) == len(listed)  # one arm per disc, drawn as its outline
    for (p1, L1, b1), (p2, L2, b2) in zip(sorted(arms), listed):
        assert p1 == p2 and L1 == pytest.approx(L2, rel=1e-9) and b1 == pytest.approx(b2, rel=1e-9)
    for row in rows:
        # each arm cut from the plate: its mass is rho t L b
        assert float(row["arm_mass_kg"]) == pytest.approx(
            spec["density"] * spec["thickness"] * float(row["arm_length_mm"]) * float(row["arm_width_mm"]) / 1e6,
            rel=1e-9,
        )
        assert float(row["arm_length_mm"]) == pytest.approx(float(row["distance_mm"]), rel=1e-12)
        m = float(row["mass_kg"])
        a = float(row["diameter_mm"]) / 2e3
        assert m == pytest.approx(spec["density"] * float(row["thickness_mm"]) / 1e3 * math.pi * a * a, rel=1e-9)
        assert float(row["distance_mm"]) == pytest.approx(math.hypot(float(row["x_mm"]), float(row["y_mm"])), rel=1e-12)
    assert added[:, 0].sum() == pytest.approx(
        sum(float(r_["mass_kg"]) + float(r_["arm_mass_kg"]) for r_ in rows), rel=1e-9
    )
    # and they make the reported design: its objectives by the oracle are the reported ones
    names = list(r["original_design"])
    x0 = np.array([r["original_design"][n] for n in names])
    x = _design_with(x0, added)
    F, F0 = ne.objectives(x), ne.objectives(x0)
    for j, n in enumerate(ne.RESPONSES):
        assert 100 * (1 - F[j] / F0[j]) == pytest.approx(r["reduction_percent"][n], abs=1e-6)


@pytest.mark.slow  # a branch and bound, and the clearance followed over 20 000 crank angles: 15 s
def test_the_designers_crank_rocker_with_its_tool_gets_parts_that_rebuild_its_optimum(tmp_path, capsys):
    """examples/crank_rocker_tool.toml (the issue's designer: 30 x 8 mm steel bars, a 0.4 kg
    tool at the rocker's end as a fixed part, 450 rpm, counterweights on links 1 and 3, no
    part below y = -60 mm): the parts read back from parts.dxf, the tool folded in by hand
    (tests/test_fixed_parts.py), give the reported reductions by the oracle; the clearance
    rule holds at every crank angle; the summary prints its buildable line and loads."""
    from pathlib import Path

    from tests.test_clearance import _lowest_and_gap
    from tests.test_fixed_parts import RPM, _fold

    example = Path(__file__).parents[1] / "examples" / "crank_rocker_tool.toml"
    out = tmp_path / "cw"
    code, text, err = run_cli(
        capsys, "optimize", "--counterweights", "--case", "3", "--balanced", "--mechanism", example, "--out", out
    )
    assert code == 0, err
    assert "buildable by adding counterweights to the original links: yes" in text and "F_sh " in text
    r = json.loads((out / "result.json").read_text())
    c = r["certificate"]
    assert c["gap_points"] <= 0.01 + 1e-9 and c["bound_percent"] <= c["ideal_limit_percent"] + 1e-9
    spec = r["counterweights"]["spec"]
    rows = list(csv.DictReader((out / "parts.csv").open()))
    # each arm a piece of the 30 x 8 mm steel bar: 1.884 kg/m
    assert all(float(r_["arm_mass_kg"]) / (float(r_["arm_length_mm"]) / 1e3) == pytest.approx(1.884) for r_ in rows)
    added, arms = _added_from_dxf(out / "parts.dxf", spec["density"], spec["thickness"], 7850 * 0.030 * 0.008)
    assert arms and all(b == pytest.approx(0.030, rel=1e-9) for _, _, b in arms)  # the bars' section
    names = list(r["original_design"])
    x0 = np.array([r["original_design"][n] for n in names])  # the bars, without the tool
    x = _design_with(x0, added)
    grid = {"rpm": RPM, "duration": 60 / RPM}
    F, F0 = ne.objectives(_fold(x), **grid), ne.objectives(_fold(x0), **grid)
    for j, n in enumerate(ne.RESPONSES):
        assert 100 * (1 - F[j] / F0[j]) == pytest.approx(r["reduction_percent"][n], abs=1e-6)
    discs = {p: link["parts"] for p, link in r["counterweights"]["links"].items() if link["parts"]}
    low, _ = _lowest_and_gap(x, discs)
    assert low >= -0.06 - 1e-9 and r["clearance"]["lowest_y_met"] is True
