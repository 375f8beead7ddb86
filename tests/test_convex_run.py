"""`--algorithm convex` as a run of the driver, and the certificate in every result and table.

Expected values from the Newton-Euler oracle (tests/reference) and from the certificate's
definition (B >= D, D the smallest reduction of the reported design), not from the code
under test.
"""

import json

import numpy as np
import pytest

import fourbar
from fourbar.cli import main
from fourbar.experiments.reproduce import table3
from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin
from tests.reference import newton_euler as ne

CASE3 = [fourbar.RESPONSES.index(n) for n in ("F_shx", "F_shy", "M_sh")]


def _design(r):
    return np.array([r["design"][n] for n in fourbar.DESIGN_VARIABLES])


@pytest.fixture(scope="module")
def convex_case3(tmp_path_factory):
    out = tmp_path_factory.mktemp("convex")
    code = main(
        [
            "optimize",
            "--case",
            "3",
            "--balanced",
            "--algorithm",
            "convex",
            "--iterations",
            "1",
            "--quiet",
            "--out",
            str(out),
        ]
    )
    assert code == 0
    return json.loads((out / "result.json").read_text())


@pytest.mark.slow
def test_convex_run_is_certified_and_recomputed_by_the_oracle(convex_case3):
    r = convex_case3
    x = _design(r)
    F0 = ne.objectives(builtin("b1").original)
    ratio = ne.objectives(x)[CASE3] / F0[CASE3]
    D = 100 * (1 - ratio.max())
    assert r["balanced_reduction_percent"] == pytest.approx(D, abs=1e-7)
    cert = r["certificate"]
    assert cert["design_percent"] == pytest.approx(D, abs=1e-7)
    assert cert["bound_percent"] >= cert["design_percent"] - 1e-9
    assert cert["gap_points"] < 0.01  # the inner problem's optimum is certified at its lengths
    assert cert["lengths"] == {k: r["design"][k] for k in ("L1", "L2", "L3", "L4")}
    lo = np.array([r["bounds_box"][n][0] for n in fourbar.DESIGN_VARIABLES])
    hi = np.array([r["bounds_box"][n][1] for n in fourbar.DESIGN_VARIABLES])
    assert np.all(lo <= x) and np.all(x <= hi)
    # one start: the original (1 evaluation), then at most 60 inner solves
    assert 2 <= r["evaluations"] <= 61 and r["iterations"] == 1
    assert D > 95  # CS needs 150 025 evaluations to pass 99 % on this case (docs/study.md §7)


def test_convex_needs_the_balanced_mode(tmp_path, capsys):
    code = main(["optimize", "--case", "3", "--algorithm", "convex", "--quiet", "--out", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "--balanced" in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("algorithm", ["cs", "nsga2"])
def test_every_result_has_a_sound_certificate(algorithm):
    r = run_optimization(builtin("b1"), 3, algorithm, 4, evaluations=600)
    cert = r["certificate"]
    x = _design(r)
    F0 = ne.objectives(builtin("b1").original)
    D = 100 * (1 - (ne.objectives(x)[CASE3] / F0[CASE3]).max())
    assert cert["design_percent"] == pytest.approx(D, abs=1e-7)
    assert cert["bound_percent"] >= D
    assert cert["gap_points"] == pytest.approx(cert["bound_percent"] - D, abs=1e-7)
    # a short metaheuristic run is far from the best mass distribution at its lengths
    assert cert["gap_points"] > 1


def test_table3_shows_the_certificates():
    runs = [run_optimization(builtin("b1"), 3, a, 1, evaluations=300) for a in ("fa", "cs")]
    md, csv_text = table3([(f"run{k}", r) for k, r in enumerate(runs)])
    rows = {line.split(",")[0]: line.split(",")[1:] for line in csv_text.splitlines()}
    for key in ("design_percent", "bound_percent", "gap_points"):
        assert [float(v) for v in rows[f"certificate {key}"]] == [r["certificate"][key] for r in runs]
    assert "best possible at its lengths" in md


def test_convex_bad_input_is_one_line_and_writes_nothing(tmp_path, capsys):
    narrow = tmp_path / "narrow.toml"  # alpha bounds narrower than the circle: not a convex set
    narrow.write_text("[bounds]\nalpha1 = [-0.5, 0.5]\n")
    out = tmp_path / "run"
    code = main(
        [
            "optimize",
            "--case",
            "3",
            "--balanced",
            "--algorithm",
            "convex",
            "--iterations",
            "1",
            "--bounds",
            str(narrow),
            "--quiet",
            "--out",
            str(out),
        ]
    )
    err = capsys.readouterr().err
    assert code == 2 and err.startswith("fourbar: error: convex:") and len(err.strip().splitlines()) == 1
    assert not (out / "result.json").exists()
    # any other algorithm still runs there, and says why its result has no certificate
    r = run_optimization(
        builtin("b1").__class__(
            "B1",
            builtin("b1").original,
            np.where(np.arange(16)[:, None] == 4, [-0.5, 0.5], builtin("b1").bounds),
            "narrow",
        ),
        3,
        "cs",
        1,
        evaluations=200,
    )
    assert set(r["certificate"]) == {"error"} and "alpha" in r["certificate"]["error"]
