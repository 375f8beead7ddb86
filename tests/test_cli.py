"""The command line: outputs on good input, one clear line and exit 2 on bad input."""

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from tests.helpers import one_line_error, run_cli
from tests.reference import newton_euler


def run(capsys, *argv):
    return run_cli(capsys, *argv)


@pytest.fixture
def design_file(tmp_path):
    def write(obj, name="d.json"):
        p = tmp_path / name
        p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
        return str(p)

    return write


def _printed_objectives(out):
    """The 12 numbers of the ``name value unit`` lines printed by ``simulate``."""
    vals = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0] in newton_euler.RESPONSES:
            vals[parts[0]] = float(parts[1])
    assert list(vals) == list(newton_euler.RESPONSES), out
    return np.array([vals[n] for n in newton_euler.RESPONSES])


def test_simulate_b1_prints_objectives_and_writes_files(capsys, tmp_path, design_file):
    # expected values: the independent Newton-Euler oracle on the published B1 design
    csv_path, png = tmp_path / "r.csv", tmp_path / "r.png"
    code, out, err = run(
        capsys, "simulate", "--design", design_file(benchmark.original()), "--csv", str(csv_path), "--plot", str(png)
    )
    assert code == 0, err
    F = newton_euler.objectives(newton_euler.B1, rpm=300, samples=201, duration=0.2)
    # printed with %.6g: 6 significant digits
    np.testing.assert_allclose(_printed_objectives(out), F, rtol=1e-5, atol=0)
    rows = list(csv.reader(csv_path.open()))
    columns = ["t", "theta1", "theta2", "theta3", *newton_euler.RESPONSES]
    units = ["s", "rad", "rad", "rad", *["N"] * 8, "N m", "N", "N", "N m"]
    assert rows[0] == [f"{c} [{u}]" for c, u in zip(columns, units)]
    assert len(rows) == 202
    data = np.array([[float(v) for v in r] for r in rows[1:]])
    assert data.shape == (201, len(columns))
    ref = newton_euler.responses(newton_euler.B1, rpm=300, samples=201, duration=0.2)
    for j, name in enumerate(columns):
        want = ref[name]
        # CSV is full precision: agreement to 1e-9 of the column's amplitude
        np.testing.assert_allclose(data[:, j], want, rtol=0, atol=1e-9 * np.max(np.abs(want)), err_msg=name)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_rpm_scales_inertial_loads(capsys, design_file):
    code, out, err = run(capsys, "simulate", "--rpm", "600")
    assert code == 0, err
    F600 = _printed_objectives(out)
    # the oracle at 600 rpm over one revolution (0.1 s, 200 steps); printed %.6g
    want = newton_euler.objectives(newton_euler.B1, rpm=600, samples=201, duration=0.1)
    np.testing.assert_allclose(F600, want, rtol=1e-5, atol=0)

    # Physical scaling: at constant crank speed the mass-centre accelerations are
    # omega^2 times functions of the crank angle, so over one revolution (same
    # crank angles) the gravity-free shaking force and moment at 600 rpm are
    # exactly 4x those at 300 rpm.
    code, out, err = run(capsys, "simulate", "--rpm", "300")
    assert code == 0, err
    F300 = _printed_objectives(out)
    for name in ("F_shx", "F_shy", "M_sh"):
        j = newton_euler.RESPONSES.index(name)
        assert F600[j] == pytest.approx(4.0 * F300[j], rel=1e-5), name
    # ...while the joint reactions, which include the weights, do not scale by 4
    j = newton_euler.RESPONSES.index("Y_O1")
    assert F600[j] != pytest.approx(4.0 * F300[j], rel=1e-3)


@pytest.mark.parametrize(
    "content, match",
    [
        (None, "design file not found"),
        ("{not json", "invalid JSON"),
        ("[1, 2]", "expected a JSON object"),
        ({"L1": 0.1}, "missing design variable"),
        ({**benchmark.original(), "L9": 1}, "unknown design variable(s): L9"),
        ({**benchmark.original(), "m1": "x"}, "m1 must be a real number"),
        ('{"L1": NaN}', "L1 = nan is not a finite number"),
        ({**benchmark.original(), "m2": -0.5}, "m2 = -0.5 kg must be positive"),
        ({**benchmark.original(), "L3": 0.0}, "L3 = 0.0 m must be positive"),
        ({**benchmark.original(), "J2": 0}, "J2 = 0.0 kg m^2 must be positive"),
        ({**benchmark.original(), "L1": 0.3}, "cannot be assembled"),
    ],
)
def test_simulate_bad_input(capsys, design_file, tmp_path, content, match):
    if content is None:
        path = str(tmp_path / "missing.json")
    elif content == '{"L1": NaN}':
        d = {k: str(v) for k, v in benchmark.original().items()}
        path = design_file("{" + ", ".join(f'"{k}": {"NaN" if k == "L1" else v}' for k, v in d.items()) + "}")
    else:
        path = design_file(content)
    code, _, err = run(capsys, "simulate", "--design", path)
    one_line_error(code, err, match)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["simulate", "--rpm", "fast"], "not a number"),
        (["simulate", "--rpm", "-3"], "positive"),
        (["frobnicate"], "invalid choice"),
        (["optimize", "--case", "4", "--algorithm", "cs", "--out", "x"], "invalid choice"),
        (["optimize", "--case", "1", "--algorithm", "pso", "--out", "x"], "invalid choice"),
        (["optimize", "--case", "1", "--algorithm", "cs", "--seed", "1.5", "--out", "x"], "invalid int value"),
        (["optimize", "--case", "1", "--algorithm", "cs", "--bounds", "nope.toml", "--out", "x"], "file not found"),
        (
            ["optimize", "--case", "1", "--algorithm", "cs", "--iterations", "3", "--evaluations", "9", "--out", "x"],
            "not allowed with",
        ),
    ],
)
def test_cli_usage_errors(capsys, argv, match):
    code, _, err = run(capsys, *argv)
    one_line_error(code, err, match)


def _toml(tmp_path, text, name="m.toml"):
    p = tmp_path / name
    p.write_text(text)
    return str(p)


def _design_table(**override):
    d = {**benchmark.original(), **override}
    return "[design]\n" + "\n".join(f"{k} = {v!r}" for k, v in d.items()) + "\n"


@pytest.mark.parametrize(
    "text, match",
    [
        ("[bounds]\nL1 = [0.2, 0.1]\n", "low 0.2 > high 0.1"),
        ("[bounds]\nL7 = [0.1, 0.2]\n", "unknown variable 'L7'"),
        ("[bounds]\nL1 = [0.11, 0.2]\n", "original L1 = 0.1 is outside its bounds"),
        ("[bounds]\nL1 = 0.1\n", "must be [low, high]"),
        ("bounds = [", "invalid TOML"),
        ("[design]\nL1 = 1\n", "missing design variable"),
    ],
)
def test_optimize_bad_bounds_and_mechanism_files(capsys, tmp_path, text, match):
    f = _toml(tmp_path, text)
    flag = "--mechanism" if text.startswith("[design]") else "--bounds"
    code, _, err = run(
        capsys,
        "optimize",
        "--case",
        "3",
        "--algorithm",
        "cs",
        flag,
        f,
        "--iterations",
        "1",
        "--out",
        str(tmp_path / "o"),
    )
    one_line_error(code, err, match)


def test_mechanism_file_unreadable_and_unassemblable(capsys, tmp_path):
    code, _, err = run(
        capsys,
        "optimize",
        "--case",
        "3",
        "--algorithm",
        "cs",
        "--mechanism",
        str(tmp_path),
        "--out",
        str(tmp_path / "o"),
    )
    one_line_error(code, err, "cannot read")
    f = _toml(tmp_path, _design_table(L1=0.3))
    code, _, err = run(
        capsys, "optimize", "--case", "3", "--algorithm", "cs", "--mechanism", f, "--out", str(tmp_path / "o")
    )
    one_line_error(code, err, "cannot be assembled")


def test_no_traceback_from_the_installed_command(tmp_path):
    r = subprocess.run(
        [sys.executable, "-m", "fourbar.cli", "simulate", "--design", str(tmp_path / "none.json")],
        capture_output=True,
        text=True,
    )
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1


def test_optimize_balanced_default_algorithm_and_archive_output(capsys, tmp_path):
    code, out, err = run(
        capsys, "optimize", "--case", "3", "--balanced", "--iterations", "3", "--quiet", "--out", str(tmp_path)
    )
    assert code == 0, err
    r = fourbar.load_result(tmp_path)
    assert r["algorithm"] == "hcsfa" and r["balanced"] is True and r["rule"] == "scalar"
    assert "balanced (min max F_j/F_j0)" in out and "hypervolume" in out and "non-dominated designs" in out
    assert r["archive"] and set(r["archive"][0]) == {"design", "objectives"}
    assert set(r["archive"][0]["objectives"]) == {"F_shx", "F_shy", "M_sh"}


@pytest.mark.parametrize(
    "argv, match",
    [
        (["optimize", "--case", "3", "--archive-cap", "0", "--out", "x"], "must be a positive integer"),
        (
            ["optimize", "--case", "3", "--archive-cap", "3", "--iterations", "1", "--out", "x"],
            "archive cap: cap must be at least n_obj + 1 = 4",
        ),
        (
            ["optimize", "--case", "1", "--algorithm", "nsga2", "--evaluations", "50", "--out", "x"],
            "does not cover the initial population (100)",
        ),
    ],
)
def test_optimize_archive_and_nsga2_usage_errors(capsys, tmp_path, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    one_line_error(code, err, match)
