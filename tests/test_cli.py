"""The command line: outputs on good input, one clear line and exit 2 on bad input."""
import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from fourbar.cli import main


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, match):
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fourbar: error:"), err
    assert match in lines[0], lines[0]


@pytest.fixture
def design_file(tmp_path):
    def write(obj, name="d.json"):
        p = tmp_path / name
        p.write_text(obj if isinstance(obj, str) else json.dumps(obj))
        return str(p)
    return write


def test_simulate_b1_prints_objectives_and_writes_files(capsys, tmp_path, design_file):
    csv_path, png = tmp_path / "r.csv", tmp_path / "r.png"
    code, out, err = run(capsys, "simulate", "--design", design_file(benchmark.original()),
                         "--csv", str(csv_path), "--plot", str(png))
    assert code == 0, err
    F = fourbar.objectives(benchmark.ORIGINAL)
    for name, v in zip(fourbar.RESPONSES, F):
        assert f"{name:8s} {v:.6g}" in out
    rows = list(csv.reader(csv_path.open()))
    assert rows[0] == ["t", "theta1", "theta2", "theta3", *fourbar.RESPONSES]
    assert len(rows) == 202
    s = fourbar.responses(benchmark.ORIGINAL)
    np.testing.assert_array_equal([float(r[4]) for r in rows[1:]], s["X_O1"])
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_simulate_rpm_scales_inertial_loads(capsys, design_file):
    # no gravity-free shortcut: compare with the API at the same speed
    code, out, _ = run(capsys, "simulate", "--rpm", "600")
    F = fourbar.objectives(benchmark.ORIGINAL, rpm=600, duration=0.1)
    assert code == 0 and f"F_shx    {F[9]:.6g}" in out


@pytest.mark.parametrize("content, match", [
    (None, "design file not found"),
    ("{not json", "invalid JSON"),
    ("[1, 2]", "expected a JSON object"),
    ({"L1": 0.1}, "missing design variable"),
    ({**benchmark.original(), "L9": 1}, "unknown design variable(s): L9"),
    ({**benchmark.original(), "m1": "x"}, "m1 must be a number"),
    ('{"L1": NaN}', "L1 = nan is not a finite number"),
    ({**benchmark.original(), "m2": -0.5}, "m2 = -0.5 kg must be positive"),
    ({**benchmark.original(), "L3": 0.0}, "L3 = 0.0 m must be positive"),
    ({**benchmark.original(), "J2": 0}, "J2 = 0.0 kg m^2 must be positive"),
    ({**benchmark.original(), "L1": 0.3}, "cannot be assembled"),
])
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


@pytest.mark.parametrize("argv, match", [
    (["simulate", "--rpm", "fast"], "not a number"),
    (["simulate", "--rpm", "-3"], "positive"),
    (["frobnicate"], "invalid choice"),
    (["optimize", "--case", "4", "--algorithm", "cs", "--out", "x"], "invalid choice"),
    (["optimize", "--case", "1", "--algorithm", "pso", "--out", "x"], "invalid choice"),
    (["optimize", "--case", "1", "--algorithm", "cs", "--seed", "1.5", "--out", "x"], "invalid int value"),
    (["optimize", "--case", "1", "--algorithm", "cs", "--bounds", "nope.toml", "--out", "x"], "file not found"),
    (["optimize", "--case", "1", "--algorithm", "cs", "--iterations", "3", "--evaluations", "9", "--out", "x"],
     "not allowed with"),
])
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


@pytest.mark.parametrize("text, match", [
    ("[bounds]\nL1 = [0.2, 0.1]\n", "low 0.2 > high 0.1"),
    ("[bounds]\nL7 = [0.1, 0.2]\n", "unknown variable 'L7'"),
    ("[bounds]\nL1 = [0.11, 0.2]\n", "original L1 = 0.1 is outside its bounds"),
    ("[bounds]\nL1 = 0.1\n", "must be [low, high]"),
    ("bounds = [", "invalid TOML"),
    ("[design]\nL1 = 1\n", "missing design variable"),
])
def test_optimize_bad_bounds_and_mechanism_files(capsys, tmp_path, text, match):
    f = _toml(tmp_path, text)
    flag = "--mechanism" if text.startswith("[design]") else "--bounds"
    code, _, err = run(capsys, "optimize", "--case", "3", "--algorithm", "cs", flag, f,
                       "--iterations", "1", "--out", str(tmp_path / "o"))
    one_line_error(code, err, match)


def test_mechanism_file_unreadable_and_unassemblable(capsys, tmp_path):
    code, _, err = run(capsys, "optimize", "--case", "3", "--algorithm", "cs", "--mechanism",
                       str(tmp_path), "--out", str(tmp_path / "o"))
    one_line_error(code, err, "cannot read")
    f = _toml(tmp_path, _design_table(L1=0.3))
    code, _, err = run(capsys, "optimize", "--case", "3", "--algorithm", "cs", "--mechanism", f,
                       "--out", str(tmp_path / "o"))
    one_line_error(code, err, "cannot be assembled")


def test_no_traceback_from_the_installed_command(tmp_path):
    r = subprocess.run([sys.executable, "-m", "fourbar.cli", "simulate", "--design",
                        str(tmp_path / "none.json")], capture_output=True, text=True)
    assert r.returncode == 2 and "Traceback" not in r.stderr and r.stderr.count("\n") == 1


def test_optimize_balanced_default_algorithm_and_archive_output(capsys, tmp_path):
    code, out, err = run(capsys, "optimize", "--case", "3", "--balanced", "--iterations", "3", "--quiet",
                         "--out", str(tmp_path))
    assert code == 0, err
    r = json.loads((tmp_path / "result.json").read_text())
    assert r["algorithm"] == "hcsfa" and r["balanced"] is True and r["rule"] == "scalar"
    assert "balanced (min max F_j/F_j0)" in out and "hypervolume" in out and "non-dominated designs" in out
    assert r["archive"] and set(r["archive"][0]) == {"design", "objectives"}
    assert set(r["archive"][0]["objectives"]) == {"F_shx", "F_shy", "M_sh"}


@pytest.mark.parametrize("argv, match", [
    (["optimize", "--case", "3", "--archive-cap", "0", "--out", "x"], "must be a positive integer"),
    (["optimize", "--case", "3", "--archive-cap", "3", "--iterations", "1", "--out", "x"],
     "archive cap: cap must be at least n_obj + 1 = 4"),
    (["optimize", "--case", "1", "--algorithm", "nsga2", "--evaluations", "50", "--out", "x"],
     "does not cover the initial population (100)"),
])
def test_optimize_archive_and_nsga2_usage_errors(capsys, tmp_path, monkeypatch, argv, match):
    monkeypatch.chdir(tmp_path)
    code, _, err = run(capsys, *argv)
    one_line_error(code, err, match)
