"""Every argument of every command with bad input: one line on stderr, exit status 2.

Negative, zero, huge, non-finite, wrong type, unknown names, a path that is a folder
or a file where a folder goes; and mechanism/design files with unknown tables or keys
(named with the closest valid name) or implausible magnitudes (a warning, one line).
"""

import json
from pathlib import Path

import pytest

from fourbar import benchmark
from fourbar.optim import ALGORITHMS
from tests.helpers import one_line_error, run_cli

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"

#: A plugin algorithm "bad" whose evaluations_per_generation() is {per_generation} and
#: whose designs are all {value} (issue 28).
BAD_PLUGIN = """
import numpy as np
from types import SimpleNamespace
from fourbar.optim import Algorithm, register

@register
class Bad(Algorithm):
    name, label = "bad", "bad search"
    def initial_evaluations(self):
        return 20
    def evaluations_per_generation(self):
        return {per_generation}
    def setup(self, ctx):
        U = np.full((20, ctx.d), {value})
        return SimpleNamespace(U=U, F=ctx.evaluate(U))
    def step(self, ctx, state, generation):
        state.U = np.full((20, ctx.d), {value})
        state.F = ctx.evaluate(state.U)
"""


@pytest.fixture
def files(tmp_path):
    """Placeholders of the table below: {dir} a folder, {file} a file, {typo} a design
    file with a misspelt name, {json} a design file of B1; {nan_per_generation} and
    {nan_designs} plugin files, {cw_*} mechanism files with counterweight typos, {fixed}
    one whose bounds fix every variable, {inf} a design file with "L2": Infinity. The
    plugins' algorithms are forgotten afterwards."""
    d = tmp_path / "folder"
    d.mkdir()
    f = tmp_path / "plain.txt"
    f.write_text("x")
    x = benchmark.original()
    (tmp_path / "b1.json").write_text(json.dumps(x))
    (tmp_path / "inf.json").write_text(json.dumps({**x, "L2": "INF"}).replace('"INF"', "Infinity"))
    x["alpa1"] = x.pop("alpha1")
    (tmp_path / "typo.json").write_text(json.dumps(x))
    (tmp_path / "nan_per_generation.py").write_text(BAD_PLUGIN.format(per_generation="float('nan')", value="0.5"))
    (tmp_path / "nan_designs.py").write_text(BAD_PLUGIN.format(per_generation="20", value="np.nan"))
    cw = (EXAMPLES / "b1_counterweights.toml").read_text()
    for name, old, new in [
        ("thick", "thickness = 0.01 ", "thickness = 1e9 "),
        ("density", "density = 7850 ", "density = 7.85e6 "),
        ("radius", "radius = [0.2, 0.4, 0.4]", "radius = [0.2, 0.0, 0.4]"),
        ("allowance", "max_mass = [0.58875, 2.355, 1.76625]", "max_mass = [0.0, 2.355, 1.76625]"),
    ]:
        assert old in cw
        (tmp_path / f"cw_{name}.toml").write_text(cw.replace(old, new))
    b1 = (EXAMPLES / "b1.toml").read_text()
    box = "".join(f"{k} = [{v!r}, {v!r}]\n" for k, v in benchmark.original().items())
    (tmp_path / "fixed.toml").write_text(b1[: b1.index("[bounds]")] + "[bounds]\n" + box + b1[b1.index("[motion]") :])
    yield {
        "dir": str(d),
        "file": str(f),
        "typo": str(tmp_path / "typo.json"),
        "json": str(tmp_path / "b1.json"),
        "out": str(tmp_path / "out"),
        "inf": str(tmp_path / "inf.json"),
        "fixed": str(tmp_path / "fixed.toml"),
        **{p: str(tmp_path / f"{p}.py") for p in ("nan_per_generation", "nan_designs")},
        **{f"cw_{n}": str(tmp_path / f"cw_{n}.toml") for n in ("thick", "density", "radius", "allowance")},
    }
    ALGORITHMS.pop("bad", None)


OPT = ["optimize", "--case", "3", "--out", "{out}"]
BAD = [
    # simulate
    (["simulate", "--rpm", "-300"], "argument --rpm: must be a positive number"),
    (["simulate", "--rpm", "0"], "argument --rpm"),
    (["simulate", "--rpm", "inf"], "argument --rpm"),
    (["simulate", "--rpm", "1e300"], "within [0.001, 1e+06] rpm"),
    (["simulate", "--rpm", "fast"], "argument --rpm: not a number"),
    (["simulate", "--min-transmission-angle", "-5"], "argument --min-transmission-angle"),
    (["simulate", "--design", "{dir}"], "is a folder without a result.json"),
    (["simulate", "--design", "{file}"], "invalid JSON"),
    (["simulate", "--design", "{typo}"], "unknown design variable(s): alpa1; did you mean 'alpha1'?"),
    (["simulate", "--mechanism", "{dir}"], "Is a directory"),
    (["simulate", "--csv", "{dir}"], "--csv {dir} is a folder; give a file name"),
    (["simulate", "--plot", "{dir}"], "--plot {dir} is a folder"),
    (["simulate", "--design", "{json}", "--mechanism", "{json}"], "give --design or --mechanism, not both"),
    # draw
    (["draw", "--angle", "nan"], "argument --angle"),
    (["draw", "--frames", "1"], "argument --frames: must be an integer >= 2"),
    (["draw", "--frames", "100000"], "argument --frames: must be an integer <= 3600"),
    (["draw", "--frames", "2.5"], "argument --frames: invalid int value"),
    (["draw", "--rpm", "-1"], "argument --rpm"),
    (["draw", "--out", "{dir}/x.png", "--design", "{typo}"], "did you mean 'alpha1'?"),
    (["draw", "--animate", "{dir}"], "--animate must end in .gif"),
    (["draw", "{dir}"], "is a folder without a result.json"),
    (["draw", "{json}"], "not a fourbar result"),
    # optimize
    ([*OPT, "--seed", "-1"], "argument --seed: must be an integer >= 0"),
    ([*OPT, "--seed", "1.5"], "argument --seed: invalid int value"),
    ([*OPT, "--iterations", "-1"], "iterations must be >= 0"),
    ([*OPT, "--evaluations", "0"], "evaluations must be >= 1"),
    ([*OPT, "--evaluations", "1e9"], "argument --evaluations: invalid int value"),
    ([*OPT, "--archive-cap", "0"], "argument --archive-cap: must be a positive integer"),
    ([*OPT, "--archive-cap", "2"], "archive cap"),
    ([*OPT, "--rpm", "nan"], "argument --rpm"),
    ([*OPT, "--min-transmission-angle", "91"], "argument --min-transmission-angle"),
    ([*OPT, "--bounds", "b2"], "bounds b2 are the slider-crank's; the four-bar's are b1 / b1-wide"),
    ([*OPT, "--bounds", "{dir}"], "Is a directory"),
    ([*OPT, "--design", "{typo}"], "did you mean 'alpha1'?"),
    ([*OPT, "--start", "{dir}"], "is a folder without a result.json"),
    ([*OPT, "--plugin", "no_such_module_x"], "plugin 'no_such_module_x'"),
    (["optimize", "--case", "4", "--out", "{out}"], "argument --case: invalid choice"),
    (["optimize", "--case", "3", "--algorithm", "pso", "--out", "{out}"], "argument --algorithm: invalid choice"),
    (["optimize", "--case", "3", "--out", "{file}"], "--out {file} is a file, not a folder"),
    (["optimize", "--case", "3", "--algorithm", "convex", "--out", "{out}"], "add --balanced"),
    # reproduce
    (["reproduce", "--seed", "-2", "--out", "{out}"], "argument --seed"),
    (["reproduce", "--iterations", "-3", "--out", "{out}"], "iterations must be >= 0"),
    (["reproduce", "--out", "{file}"], "is a file, not a folder"),
    (["reproduce", "--min-transmission-angle", "inf", "--out", "{out}"], "argument --min-transmission-angle"),
    # study
    (["study", "--seeds", "0", "--out", "{out}"], "argument --seeds: must be a positive integer"),
    (["study", "--seeds", "100000", "--out", "{out}"], "argument --seeds: must be an integer <= 10000"),
    (["study", "--workers", "100000", "--out", "{out}"], "argument --workers: must be an integer <="),
    (["study", "--evaluations", "-1", "--out", "{out}"], "argument --evaluations"),
    (["study", "--cases", "7", "--out", "{out}"], "argument --cases: invalid choice"),
    (["study", "--out", "{file}"], "is a file, not a folder"),
    (
        [
            "study",
            "--scheduler",
            "nonsense",
            "--seeds",
            "1",
            "--evaluations",
            "1000",
            "--cases",
            "3",
            "--algorithms",
            "cs",
            "--out",
            "{out}",
        ],
        "cannot reach the Dask scheduler at nonsense",
    ),
    # issue 28: numbers that can only be typos, a plugin's NaN, a box with nothing free
    (
        [*OPT, "--plugin", "{nan_per_generation}", "--algorithm", "bad"],
        "bad search: evaluations_per_generation() must be an integer, got nan",
    ),
    (
        [*OPT, "--plugin", "{nan_designs}", "--algorithm", "bad", "--evaluations", "100"],
        "bad search proposed no design that could be evaluated: each had a NaN or infinite variable "
        "(100 evaluations, seed 1); nothing written",
    ),
    (
        [*OPT, "--counterweights", "--mechanism", "{cw_thick}"],
        "{cw_thick}: [counterweights] thickness = 1e+09 m: a plate thicker than link 1 is long (L1 = 0.1 m)",
    ),
    ([*OPT, "--counterweights", "--mechanism", "{cw_density}"], "density = 7.85e+06 kg/m^3: no material has it"),
    ([*OPT, "--counterweights", "--mechanism", "{cw_radius}"], "radius of link 2 must be > 0, got 0.0"),
    ([*OPT, "--counterweights", "--mechanism", "{cw_allowance}"], "max_mass of link 1 must be > 0, got 0.0"),
    (
        [*OPT, "--mechanism", "{fixed}"],
        "bounds {fixed}: every design variable is fixed (low = high); nothing to optimise",
    ),
    (["study", "--mechanism", "{fixed}", "--out", "{out}"], "bounds {fixed}: every design variable is fixed"),
    (["simulate", "--design", "{inf}"], "fourbar: error: L2 = inf is not a finite number"),
    ([*OPT, "--design", "{inf}"], "original design: L2 = inf is not a finite number"),
    # the command line itself
    ([], "the following arguments are required: command"),
    (["fly"], "invalid choice: 'fly'"),
    (["simulate", "--nonsense"], "unrecognized arguments: --nonsense"),
]


@pytest.mark.parametrize("argv, match", BAD, ids=[" ".join(a) for a, _ in BAD])
def test_bad_argument(files, capsys, argv, match):
    code, _, err = run_cli(capsys, *[a.format(**files) for a in argv])
    one_line_error(code, err, match.format(**files))
    assert not __import__("os").path.exists(files["out"])  # bad input leaves no folder behind


def _b1_toml(tmp_path, edit=lambda text: text):
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "examples" / "b1.toml").read_text()
    f = tmp_path / "m.toml"
    f.write_text(edit(text))
    return f


@pytest.mark.parametrize(
    "edit, match",
    [
        (
            lambda t: t.replace("[motion]", "[motion]\nspeed = 600"),
            "[motion] has an unknown key 'speed'; valid: rpm, g",
        ),
        (lambda t: t.replace("[bounds]", "[bound]"), "unknown table [bound]; did you mean 'bounds'?"),
        (lambda t: t.replace("[motion]", "[moton]"), "unknown table [moton]; did you mean 'motion'?"),
        (lambda t: t.replace("L1 = [", "L_1 = ["), "[bounds] names an unknown variable 'L_1'; did you mean 'L1'?"),
        (
            lambda t: t.replace("m2 = 0.785", "mass2 = 0.785"),
            "[design]: unknown design variable(s): mass2; did you mean 'm2'?",
        ),
        (lambda t: t + "[constraints]\nmin_transmision_angle = 40\n", "did you mean 'min_transmission_angle'?"),
        (lambda t: "rpm = 600\n" + t, "unknown table [rpm]"),
        (lambda t: t.replace("rpm = 300.0", "rpm = 0"), "[motion]: rpm must be a positive number"),
        (lambda t: t.replace("rpm = 300.0", "rpm = 1e9"), "rpm must be within [0.001, 1e+06]"),
        (lambda t: t.replace("rpm = 300.0", 'rpm = "300"'), "rpm must be a positive number, got '300'"),
    ],
)
def test_mechanism_file_mistakes(tmp_path, capsys, edit, match):
    code, _, err = run_cli(capsys, "simulate", "--mechanism", _b1_toml(tmp_path, edit))
    one_line_error(code, err, match)


def _mm_design(tmp_path):
    x = benchmark.original()
    for n in ("L1", "L2", "L3", "L4", "d1", "d2", "d3"):
        x[n] *= 1000
    f = tmp_path / "mm.json"
    f.write_text(json.dumps(x))
    return f


def test_millimetres_and_degrees_are_warned(tmp_path, capsys):
    code, out, err = run_cli(capsys, "simulate", "--design", _mm_design(tmp_path))
    assert code == 0 and err.count("\n") == 1
    assert err.startswith("fourbar: warning: ") and "L1 = 100, L2 = 400" in err and "millimetres" in err
    f = _b1_toml(tmp_path, lambda t: t.replace("alpha1 = 0.0", "alpha1 = 180"))
    code, out, err = run_cli(capsys, "simulate", "--mechanism", f)  # a valid angle, in radians
    assert (
        code == 0
        and err
        == "fourbar: warning: " + str(f) + ": alpha1 = 180: beyond 2 pi; angles are in radians (degrees given?)\n"
    )
    # a design file is read the same way
    x = benchmark.original()
    x["alpha1"] = 180
    g = tmp_path / "deg.json"
    g.write_text(json.dumps(x))
    code, out, err = run_cli(capsys, "simulate", "--design", g)
    assert code == 0 and "alpha1 = 180: beyond 2 pi" in err
    # and outside the b1 box as an original, whichever the file: the warning, then one error
    for argv in (["--mechanism", f], ["--design", g]):
        code, _, err = run_cli(capsys, "optimize", "--case", 3, *argv, "--out", tmp_path / "o")
        warning, error = err.splitlines()
        assert "alpha1 = 180: beyond 2 pi" in warning
        one_line_error(
            code, error, "original alpha1 = 180 is outside its bounds [-3.14159, 3.14159] (angles are in radians)"
        )


def test_plausible_designs_are_not_warned(tmp_path, capsys):
    code, _, err = run_cli(capsys, "simulate", "--mechanism", _b1_toml(tmp_path))
    assert code == 0 and err == ""
