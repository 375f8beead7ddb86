"""parts.csv and parts.dxf of a counterweight result, read back as a workshop would and
re-evaluated: the discs drawn, with the plate's density and thickness, rebuild the
counterweighted design, whose objectives by the independent Newton-Euler oracle are the
reported reductions (issue 24, item 3).

The rebuild is written here from the files' own numbers: a solid disc of radius a and
thickness t at (x, y) from the joint has mass rho t pi a^2 and adds m (1, x, y, x^2 + y^2 +
a^2 / 2) to (m, u, v, I) of its link (its centroidal inertia is m a^2 / 2).
"""

import csv
import json
import math

import ezdxf
import numpy as np
import pytest

from tests.helpers import run_cli
from tests.reference import newton_euler as ne


def _added_from_dxf(path, density, thickness):
    """(3, 4) moments (dm, du, dv, dI) per link from the circles of the FRONT and BACK layers."""
    added = np.zeros((3, 4))
    doc = ezdxf.readfile(path)
    for p in (1, 2, 3):
        for e in doc.blocks.get(f"LINK{p}"):
            if e.dxftype() == "CIRCLE" and e.dxf.layer in ("FRONT", "BACK"):
                a, x, y = e.dxf.radius / 1e3, e.dxf.center.x / 1e3, e.dxf.center.y / 1e3
                m = density * thickness * math.pi * a * a
                added[p - 1] += m * np.array([1.0, x, y, x * x + y * y + a * a / 2])
    return added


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
    added = _added_from_dxf(out / "parts.dxf", spec["density"], spec["thickness"])
    for row in rows:
        m = float(row["mass_kg"])
        a = float(row["diameter_mm"]) / 2e3
        assert m == pytest.approx(spec["density"] * float(row["thickness_mm"]) / 1e3 * math.pi * a * a, rel=1e-9)
        assert float(row["distance_mm"]) == pytest.approx(math.hypot(float(row["x_mm"]), float(row["y_mm"])), rel=1e-12)
    assert added[:, 0].sum() == pytest.approx(sum(float(row["mass_kg"]) for row in rows), rel=1e-9)
    # and they make the reported design: its objectives by the oracle are the reported ones
    names = list(r["original_design"])
    x0 = np.array([r["original_design"][n] for n in names])
    x = _design_with(x0, added)
    F, F0 = ne.objectives(x), ne.objectives(x0)
    for j, n in enumerate(ne.RESPONSES):
        assert 100 * (1 - F[j] / F0[j]) == pytest.approx(r["reduction_percent"][n], abs=1e-6)
