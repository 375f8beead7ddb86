"""The bad inputs of issue 28, each with the one line it must print (exit 2) and nothing
left behind that was not there before (no empty output folder, no empty report).

A NaN from a plugin's evaluations_per_generation(), a plugin that proposes only NaN
designs (also in a study, whose runs then all fail), numbers that can only be typos
(a counterweight plate thicker than the link is long, a density no material has, zero
radii and allowances), a box with no free variable, and an infinite length in a design
file (an error, not a warning about millimetres).
"""

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from fourbar import benchmark
from fourbar.optim import ALGORITHMS
from tests.helpers import one_line_error, run_cli

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: A user's algorithm, broken in one of two ways by BROKEN ("per_generation" or "designs").
PLUGIN = textwrap.dedent("""
    import numpy as np
    from types import SimpleNamespace
    from fourbar.optim import Algorithm, register

    BROKEN = {broken!r}

    @register
    class Broken(Algorithm):
        name, label = "broken", "broken search"

        def initial_evaluations(self):
            return 20

        def evaluations_per_generation(self):
            return float("nan") if BROKEN == "per_generation" else 20

        def _population(self, ctx):
            return np.full((20, ctx.d), np.nan) if BROKEN == "designs" else ctx.rng.random((20, ctx.d))

        def setup(self, ctx):
            U = self._population(ctx)
            return SimpleNamespace(U=U, F=ctx.evaluate(U))

        def step(self, ctx, state, generation):
            state.U = self._population(ctx)
            state.F = ctx.evaluate(state.U)
""")


@pytest.fixture
def plugin(tmp_path):
    """plugin(broken) -> the path of a plugin file; its algorithm is forgotten afterwards."""

    def write(broken):
        path = tmp_path / f"plugin_{broken}.py"
        path.write_text(PLUGIN.format(broken=broken))
        return path

    yield write
    ALGORITHMS.pop("broken", None)


def _entries(folder):
    return sorted(p.name for p in Path(folder).iterdir())


def test_nan_evaluations_per_generation_is_one_line_and_leaves_no_folder(plugin, tmp_path, capsys):
    out = tmp_path / "run"
    for budget in (["--evaluations", "200"], ["--iterations", "3"]):
        code, _, err = run_cli(
            capsys, "optimize", "--plugin", plugin("per_generation"), "--case", 3, "--algorithm", "broken", *budget,
            "--quiet", "--out", out,
        )  # fmt: skip
        one_line_error(code, err, "broken search: evaluations_per_generation() must be an integer, got nan")
        assert not out.exists()


def test_a_plugin_proposing_only_nan_designs_is_told_so_and_leaves_no_folder(plugin, tmp_path, capsys):
    out = tmp_path / "run"
    code, _, err = run_cli(
        capsys, "optimize", "--plugin", plugin("designs"), "--case", 3, "--algorithm", "broken",
        "--evaluations", 200, "--quiet", "--out", out,
    )  # fmt: skip
    one_line_error(code, err, "broken search proposed no design that could be evaluated: each had a NaN")
    assert "turned a whole revolution" not in err  # the bounds are not at fault
    assert not out.exists()


def test_an_existing_output_folder_is_left_as_it_was(plugin, tmp_path, capsys):
    out = tmp_path / "run"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    code, _, err = run_cli(
        capsys, "optimize", "--plugin", plugin("designs"), "--case", 3, "--algorithm", "broken",
        "--evaluations", 200, "--quiet", "--out", out,
    )  # fmt: skip
    assert code == 2 and _entries(out) == ["notes.txt"]


@pytest.mark.slow  # a Dask study: 3.9 s
def test_a_study_whose_runs_all_fail_says_so_in_one_line_and_writes_no_report(plugin, tmp_path):
    out = tmp_path / "study"
    p = subprocess.run(
        [sys.executable, "-m", "fourbar.cli", "study", "--plugin", str(plugin("designs")), "--cases", "3",
         "--algorithms", "broken", "--seeds", "2", "--evaluations", "200", "--workers", "1", "--quiet",
         "--out", str(out)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert p.returncode == 2, p.stderr
    lines = p.stderr.strip().splitlines()
    assert lines[-1].startswith("fourbar: error: all 2 run(s) failed (e.g. case 3 broken seed ")
    assert lines[-1].endswith("; no report written")
    # before it only our own one-line notes of each failed run: no Dask log, no traceback
    assert all(line.startswith("fourbar: run case 3 broken seed ") for line in lines[:-1]), p.stderr
    assert "Traceback" not in p.stderr and "Compute Failed" not in p.stderr
    assert not out.exists()  # no report.md, summary.csv, tests.csv, nor the folder made for them


# ------------------------------------------------------------ numbers that can only be typos


def _counterweights_file(tmp_path, **keys):
    """examples/b1_counterweights.toml with ``keys`` of its [counterweights] table replaced."""
    text = (EXAMPLES / "b1_counterweights.toml").read_text()
    head, table = text.split("[counterweights]")
    lines = [line for line in table.splitlines() if line.split("=")[0].strip() not in keys]
    lines += [f"{k} = {v}" for k, v in keys.items()]
    f = tmp_path / "cw.toml"
    f.write_text(head + "[counterweights]" + "\n".join(lines) + "\n")
    return f


TYPOS = [
    # L1 = 0.1 m is the shortest link of B1 (links 1, 2, 3 carry counterweights)
    ({"thickness": "1e9"}, "thickness = 1e+09 m: a plate thicker than link 1 is long (L1 = 0.1 m)"),
    ({"thickness": "0.2"}, "thickness = 0.2 m: a plate thicker than link 1 is long (L1 = 0.1 m)"),
    ({"density": "7.85e6"}, "density = 7.85e+06 kg/m^3: no material has it"),
    ({"density": "1e-3"}, "density = 0.001 kg/m^3: no material has it"),
    ({"radius": "[0.2, 0.0, 0.4]"}, "radius of link 2 must be > 0, got 0.0"),
    ({"radius": "0"}, "radius of link 1 must be > 0, got 0.0"),
    ({"radius": "-0.1"}, "radius must be finite and >= 0"),
    ({"max_mass": "[0.5, 0, 1.0]"}, "max_mass of link 2 must be > 0, got 0.0"),
    ({"max_mass": "-1"}, "max_mass must be finite and >= 0"),
]


@pytest.mark.parametrize("keys, match", TYPOS, ids=[next(iter(k.items()))[1] for k, _ in TYPOS])
def test_counterweight_numbers_that_can_only_be_typos_are_refused(tmp_path, capsys, keys, match):
    out = tmp_path / "run"
    f = _counterweights_file(tmp_path, **keys)
    code, _, err = run_cli(
        capsys, "optimize", "--counterweights", "--case", 3, "--balanced", "--mechanism", f, "--out", out
    )
    one_line_error(code, err, f"{f}: [counterweights] {match}")
    assert not out.exists()


def test_plausible_counterweight_numbers_are_accepted(tmp_path, capsys):
    # aluminium, a plate as thick as the crank is long, and no allowance for a link that takes none
    f = _counterweights_file(tmp_path, links="[1, 3]", density=2700, thickness=0.1, max_mass="[0.5, 0, 1.0]")
    code, _, err = run_cli(capsys, "optimize", "--counterweights", "--case", 3, "--mechanism", f, "--out", tmp_path)
    assert code == 0, err


def _fixed_box_file(tmp_path):
    """examples/b1.toml with every bound [v, v] at the value of its design."""
    text = (EXAMPLES / "b1.toml").read_text()
    head, rest = text.split("[bounds]")
    motion = rest[rest.index("[motion]") :]
    x = benchmark.original()
    f = tmp_path / "fixed.toml"
    f.write_text(head + "[bounds]\n" + "".join(f"{k} = [{v!r}, {v!r}]\n" for k, v in x.items()) + "\n" + motion)
    return f


@pytest.mark.parametrize("command", [["optimize", "--case", "3", "--evaluations", "200"], ["study", "--cases", "3"]])
def test_a_box_with_no_free_variable_is_refused_before_any_run(tmp_path, capsys, command):
    f = _fixed_box_file(tmp_path)
    out = tmp_path / "out"
    code, _, err = run_cli(capsys, *command, "--mechanism", f, "--quiet", "--out", out)
    one_line_error(code, err, f"bounds {f}: every design variable is fixed (low = high); nothing to optimise")
    assert not out.exists()


def test_an_infinite_length_is_an_error_without_a_warning_about_millimetres(tmp_path, capsys):
    f = tmp_path / "inf.json"
    f.write_text(json.dumps({**benchmark.original(), "L2": "INF"}).replace('"INF"', "Infinity"))
    m = tmp_path / "inf.toml"
    m.write_text((EXAMPLES / "b1.toml").read_text().replace("L2 = 0.4\n", "L2 = inf\n"))
    for argv in (["simulate", "--design", f], ["optimize", "--case", 3, "--design", f, "--out", tmp_path / "o"],
                 ["simulate", "--mechanism", m]):  # fmt: skip
        code, _, err = run_cli(capsys, *argv)
        one_line_error(code, err, "L2 = inf is not a finite number")
    assert not (tmp_path / "o").exists()


def test_a_flat_convergence_curve_draws_without_warnings(tmp_path):
    # a run of one generation that finds nothing better: every point is the original's
    # value, a log axis of zero height; matplotlib warned (divide by zero) on stderr, which
    # broke the one-line promise of an interrupted reproduce (issue 28)
    import warnings

    import numpy as np

    from fourbar.plots import convergence_figure

    history = np.full((2, 3), 5.8)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        convergence_figure(tmp_path / "c.png", np.array([25, 75]), history, ["a", "b", "c"], original=[5.8] * 3)
    assert (tmp_path / "c.png").stat().st_size > 1000
