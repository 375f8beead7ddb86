"""``fourbar optimize --counterweights``: result.json, the printed parts, one-line errors."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import fourbar
from fourbar.cli import main
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import library_or_reference

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "b1.toml"


@pytest.fixture(autouse=True)
def regressor(monkeypatch):
    if getattr(fourbar, "regressor", None) is None:  # until fourbar.regressor lands (issue 10)
        monkeypatch.setattr(fourbar, "regressor", library_or_reference(), raising=False)


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_counterweights_case3_writes_the_result_and_prints_the_parts(capsys, tmp_path):
    code, out, err = _run(capsys, "optimize", "--counterweights", "--case", "3", "--balanced", "--out", str(tmp_path))
    assert code == 0, err
    r = json.loads((tmp_path / "result.json").read_text())
    assert r["algorithm"] == "counterweights" and r["balanced"] is True and r["case"] == 3
    c = r["certificate"]
    # the branch and bound's gap: no pair above bound_percent, and this design within 0.01 points of it
    assert 0.0 <= c["gap_points"] <= 0.01 and c["gap_points"] == pytest.approx(c["bound_percent"] - c["design_percent"])
    x = np.array([r["design"][n] for n in fourbar.DESIGN_VARIABLES])
    F, F0 = ne.objectives(x), ne.objectives(ne.B1)
    for j, n in enumerate(fourbar.RESPONSES):
        assert r["reduction_percent"][n] == pytest.approx(100 * (1 - F[j] / F0[j]), abs=1e-6)
    worst = min(r["reduction_percent"][n] for n in r["objective_names"])
    assert worst == pytest.approx(r["certificate"]["design_percent"], abs=1e-6)
    # the case's objectives apart: min() of them is the balanced reduction, by the oracle
    assert list(r["case_reduction_percent"]) == ["F_shx", "F_shy", "M_sh"]
    assert min(r["case_reduction_percent"].values()) == worst
    assert r["certificate"]["ideal_limit_percent"] >= worst - 1e-6
    parts = [q for link in r["counterweights"]["links"].values() for q in link["parts"]]
    assert parts and all(f"diameter {q['diameter'] * 1e3:.1f} mm" in out for q in parts)
    assert r["buildability"]["buildable"] is True


def test_counterweights_table_from_the_mechanism_file(capsys, tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(EXAMPLE.read_text() + "\n[counterweights]\nlinks = [3]\nmax_mass = 0.2\n")
    code, out, err = _run(
        capsys, "optimize", "--counterweights", "--case", "3", "--mechanism", str(f), "--out", str(tmp_path / "o")
    )
    assert code == 0, err
    r = json.loads((tmp_path / "o" / "result.json").read_text())
    assert r["balanced"] is False and r["weights"] == [1 / 3] * 3
    assert list(r["counterweights"]["links"]) == ["3"]
    added = sum(q["mass"] + q["arm_mass"] for q in r["counterweights"]["links"]["3"]["parts"])  # discs, arms
    assert 0 < added <= 0.2 * (1 + 1e-9)
    assert r["design"]["m1"] == ne.B1[7] and r["design"]["m2"] == ne.B1[8]
    assert math.isclose(r["design"]["m3"], ne.B1[9] + added, rel_tol=1e-12)


def test_counterweights_unknown_key_is_one_line_naming_the_closest(capsys, tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(EXAMPLE.read_text() + "\n[counterweights]\nmax_mas = 0.2\n")
    code, _, err = _run(
        capsys, "optimize", "--counterweights", "--case", "3", "--mechanism", str(f), "--out", str(tmp_path / "o")
    )
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "unknown key 'max_mas'" in err and "'max_mass'" in err


def test_the_linkage_picture_draws_the_parts_where_they_are(tmp_path):
    """Each disc is drawn at base joint + radius (cos, sin)(link angle + part angle), by the
    oracle's kinematics, and the picture is written."""
    from fourbar.linkages.fourbar.drawing import draw_linkage

    assert main(["optimize", "--counterweights", "--case", "3", "--balanced", "--out", str(tmp_path)]) == 0
    r = json.loads((tmp_path / "result.json").read_text())
    assert (tmp_path / "mechanism.png").stat().st_size > 0
    x = np.array([r["design"][n] for n in fourbar.DESIGN_VARIABLES])
    parts = {int(p): link["parts"] for p, link in r["counterweights"]["links"].items()}
    assert sum(map(len, parts.values())) > 0
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    theta1 = 0.7
    drawn = draw_linkage(ax, x, theta1, parts=parts)
    plt.close(fig)
    k = ne.kinematics(x, theta1, 10 * math.pi)
    th = {1: theta1, 2: float(k["theta2"][0]), 3: float(k["theta3"][0])}
    base = {1: np.zeros(2), 2: x[0] * np.array([math.cos(theta1), math.sin(theta1)]), 3: np.array([x[3], 0.0])}
    want = [
        (
            p,
            base[p] + q["radius"] * np.array([math.cos(th[p] + q["angle"]), math.sin(th[p] + q["angle"])]),
            q["diameter"] / 2,
        )
        for p in (1, 2, 3)
        for q in parts.get(p, [])
    ]
    assert len(drawn["parts"]) == len(want)
    for (p, c, a), (pw, cw, aw) in zip(drawn["parts"], want):
        assert p == pw and a == pytest.approx(aw)
        np.testing.assert_allclose(c, cw, atol=1e-12)
