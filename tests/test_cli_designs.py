"""Designs travel between commands: result.json wherever a design goes, design.json and
mechanism.toml written by optimize, numbers that are the shortest that round-trip."""

import json
import re
from pathlib import Path

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from fourbar.grid import grid_for
from fourbar.mechanism import load_mechanism
from tests.helpers import one_line_error, run_cli

ROOT = Path(__file__).resolve().parents[1]
NUMBER = re.compile(r"(?<![\w.])-?\d+\.\d+(?:e-?\d+)?|(?<![\w.])-?\d+e-?\d+")


@pytest.fixture(scope="module")
def run450(tmp_path_factory):
    """A short Case 3 run at 450 rpm: (folder, result dict)."""
    from fourbar.cli import main

    out = tmp_path_factory.mktemp("designs") / "r"
    assert (
        main(
            [
                "optimize",
                "--case",
                "3",
                "--algorithm",
                "cs",
                "--evaluations",
                "1025",
                "--rpm",
                "450",
                "--min-transmission-angle",
                "30",
                "--quiet",
                "--out",
                str(out),
            ]
        )
        == 0
    )
    return out, json.loads((out / "result.json").read_text())


def _x(d):
    return np.array([d[n] for n in fourbar.DESIGN_VARIABLES])


def shortest(text):
    """Every decimal number in ``text`` (TOML comments aside) is the shortest text of its float (Python's repr)."""
    values = "\n".join(line.split("#")[0] for line in text.splitlines())
    bad = [t for t in NUMBER.findall(values) if repr(float(t)) != t]
    assert not bad, bad


def no_noise(text):
    """No float noise such as 0.09000000000000001 (0.9 * 0.1): at most 15 digits, pi aside."""
    values = "\n".join(line.split("#")[0] for line in text.splitlines())
    digits = [
        t for t in NUMBER.findall(values) if abs(float(t)) != np.pi and len(re.sub(r"e.*|[-.]", "", t).strip("0")) > 15
    ]
    assert not digits, digits


def test_optimize_writes_design_and_mechanism_files(run450):
    out, r = run450
    assert r["rpm"] == 450.0 and r["mechanism"] == "B1"
    design = json.loads((out / "design.json").read_text())
    assert np.array_equal(_x(design), _x(r["design"]))  # bit for bit through JSON
    m = load_mechanism(out / "mechanism.toml")
    assert np.array_equal(m.original, _x(r["design"]))
    assert np.array_equal(m.bounds, np.array([r["bounds_box"][n] for n in fourbar.DESIGN_VARIABLES]))
    assert m.rpm == 450.0 and m.min_transmission_angle == 30.0
    text = (out / "mechanism.toml").read_text()
    assert "L1 = [0.09, 0.11]" in text and "m1 = [0.098125, 0.490625]" in text
    shortest(text)
    no_noise(text.split("[bounds]")[1])  # B1's box, as the decimal numbers
    shortest((out / "design.json").read_text())


def test_b1_box_holds_the_decimal_numbers():
    b = benchmark.BOUNDS["b1"]
    assert b[0].tolist() == [0.09, 0.11] and b[1].tolist() == [0.36, 0.44]
    assert b[7].tolist() == [0.098125, 0.490625] and b[4].tolist() == [-np.pi, np.pi]


@pytest.mark.parametrize("name", ["b1.toml", "b1_counterweights.toml", "b1_fixed_lengths.toml", "b1_design.json"])
def test_examples_hold_shortest_numbers(name):
    shortest((ROOT / "examples" / name).read_text())
    no_noise((ROOT / "examples" / name).read_text())


def test_simulate_takes_a_result_with_its_rpm(run450, capsys):
    out, r = run450
    code, text, _ = run_cli(capsys, "simulate", "--design", out / "result.json")
    assert code == 0 and "B1 optimised" in text and "at 450 rpm" in text
    F = fourbar.objectives(_x(r["design"]), **grid_for(450.0))
    line = next(l for l in text.splitlines() if l.startswith("M_sh "))
    assert float(line.split()[1]) == pytest.approx(F[fourbar.RESPONSES.index("M_sh")], rel=1e-5)
    code, text, _ = run_cli(capsys, "simulate", "--design", out, "--rpm", 300)  # the folder; --rpm wins
    assert code == 0 and "at 300 rpm" in text


def test_draw_takes_a_result_as_a_design(run450, capsys, tmp_path):
    out, r = run450
    code, text, _ = run_cli(capsys, "draw", "--design", out / "result.json", "--out", tmp_path / "d.png")
    assert code == 0 and "at 450 rpm" in text
    facts = fourbar.registry.get("four-bar").kinematic_facts(_x(r["design"]))
    assert f"worst {facts['worst_transmission_angle_deg']:.2f}" in text


@pytest.mark.slow  # two runs: 3.9 s
def test_optimize_from_a_result_as_original_and_as_start(run450, capsys, tmp_path):
    out, r = run450
    code, text, _ = run_cli(
        capsys,
        "optimize",
        "--case",
        3,
        "--algorithm",
        "cs",
        "--evaluations",
        1025,
        "--quiet",
        "--design",
        out / "result.json",
        "--out",
        tmp_path / "a",
    )
    assert code == 0 and "at 450 rpm" in text
    a = json.loads((tmp_path / "a" / "result.json").read_text())
    assert np.array_equal(_x(a["original_design"]), _x(r["design"])) and a["rpm"] == 450.0
    # as the start: under the paper's rule the reported design is the start or better in every objective
    code, text, _ = run_cli(
        capsys,
        "optimize",
        "--case",
        3,
        "--algorithm",
        "hcsfa",
        "--evaluations",
        1025,
        "--quiet",
        "--rpm",
        450,
        "--start",
        out / "result.json",
        "--out",
        tmp_path / "b",
    )
    assert code == 0 and "started from the given design" in text
    b = json.loads((tmp_path / "b" / "result.json").read_text())
    assert np.array_equal(_x(b["start_design"]), _x(r["design"]))
    assert np.array_equal(_x(b["original_design"]), benchmark.ORIGINAL)
    F_start = fourbar.objectives(_x(r["design"]), **grid_for(450.0))
    for n in b["objective_names"]:
        assert b["objectives"][n] <= F_start[fourbar.RESPONSES.index(n)]


def test_start_outside_the_bounds(tmp_path, capsys):
    x = benchmark.original()
    x["L1"] = 0.2
    f = tmp_path / "far.json"
    f.write_text(json.dumps(x))
    code, _, err = run_cli(capsys, "optimize", "--case", 3, "--start", f, "--out", tmp_path / "o")
    one_line_error(code, err, "start design: L1 = 0.2 is outside its bounds [0.09, 0.11]")


def test_a_result_without_a_feasible_design(tmp_path, capsys):
    f = tmp_path / "result.json"
    f.write_text(
        json.dumps(
            {
                "design": {n: None for n in fourbar.DESIGN_VARIABLES},
                "original_design": benchmark.original(),
                "feasible": False,
                "rpm": 300,
            }
        )
    )
    code, _, err = run_cli(capsys, "simulate", "--design", f)
    one_line_error(code, err, "the run found no feasible design")
