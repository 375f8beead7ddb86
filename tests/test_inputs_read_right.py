"""No input misread (issue 24, item 6): gravity in ``[motion]``, design.json with its
motion, names suggested whatever their case, counterweight lists as long as their links,
a partial bounds file filled around the user's design, a counterweight run's
mechanism.toml reusable, an assembly failure that names the ground and an order that
turns, and warnings that catch grams and millimetres by the physics of a link.

Expected values come from physics (the weight of the moving links), from the
independent Newton-Euler oracle (tests/reference/newton_euler.py) or from an
independent check of the Grashof condition written here.
"""

import itertools
import json

import numpy as np
import pytest

from fourbar import registry
from fourbar.design import closest_hint, plausibility_warnings
from fourbar.io import UsageError
from fourbar.linkages.fourbar import benchmark
from fourbar.linkages.fourbar.assembly import assembly_failure
from fourbar.mechanism import load_mechanism
from tests.helpers import one_line_error, run_cli
from tests.reference import newton_euler as ne
from tests.test_fixed_parts import LENGTHS, RPM, TOOL_TABLE, _file, bars, folded

NAMES = registry.get("four-bar").design_variables


def _measure(out, name, column=1):
    return float(next(line for line in out.splitlines() if line.startswith(name + " ")).split()[column])


def test_gravity_in_motion_is_the_oracles_and_shifts_the_shaking_force_by_the_weight(tmp_path, capsys):
    path = _file(tmp_path, TOOL_TABLE)
    text = path.read_text().replace(f"rpm = {RPM}", f"rpm = {RPM}\ng = 0")
    level = tmp_path / "level.toml"
    level.write_text(text)
    mech = load_mechanism(level)
    assert mech.g == 0.0 and mech.grid["g"] == 0.0
    flat = mech.model.response_series(mech.original, **mech.grid)
    upright = mech.model.response_series(mech.original, **load_mechanism(path).grid)
    # the frame carries the moving links' weight (bars and tool) through O1 and O4 when
    # g = 9.81: a constant shift of Y_O1 + Y_O4; the shaking force and moment leave gravity out
    weight = 9.81 * (float(np.sum(bars()[7:10])) + 0.4)
    lift = (upright["Y_O1"] + upright["Y_O4"]) - (flat["Y_O1"] + flat["Y_O4"])
    assert np.ptp(lift) < 1e-9 * weight and abs(float(np.mean(lift))) == pytest.approx(weight, rel=1e-12)
    side = (upright["X_O1"] + upright["X_O4"]) - (flat["X_O1"] + flat["X_O4"])
    assert np.max(np.abs(side)) < 1e-9 * weight
    for name in ("F_shx", "F_shy", "M_sh"):
        np.testing.assert_allclose(upright[name], flat[name], rtol=0, atol=1e-9, err_msg=name)
    # and each series is the independent oracle's at g = 0 (the bars without the tool)
    (tmp_path / "plain").mkdir()
    plain = _file(tmp_path / "plain", "")
    plain.write_text(plain.read_text().replace(f"rpm = {RPM}", f"rpm = {RPM}\ng = 0"))
    m0 = load_mechanism(plain)
    got = m0.model.response_series(m0.original, **m0.grid)
    ref = ne.responses(m0.original, rpm=RPM, duration=60 / RPM, g=0.0)
    for name in ne.RESPONSES:
        scale = max(1.0, float(np.max(np.abs(ref[name]))))
        np.testing.assert_allclose(got[name], ref[name], rtol=0, atol=1e-9 * scale, err_msg=name)
    code, out, err = run_cli(capsys, "simulate", "--mechanism", level)
    assert code == 0, err
    assert f"at {RPM:g} rpm, g = 0 m/s^2:" in out
    F = ne.objectives(folded(), rpm=RPM, duration=60 / RPM, g=0.0)
    assert _measure(out, "Y_O1") == pytest.approx(F[1], rel=1e-5)  # 6 digits printed
    assert _measure(out, "M1") == pytest.approx(F[8], rel=1e-5)


@pytest.mark.parametrize(
    "g, match",
    [("-9.81", "g must be a number of m/s^2 within [0, 98.1]"), ('"9.81"', "got '9.81'"), ("1e3", "got 1000.0")],
)
def test_bad_gravity_is_one_line(tmp_path, capsys, g, match):
    f = tmp_path / "m.toml"
    f.write_text(_file(tmp_path, "").read_text().replace(f"rpm = {RPM}", f"rpm = {RPM}\ng = {g}"))
    code, _, err = run_cli(capsys, "simulate", "--mechanism", f)
    one_line_error(code, err, match)


def test_a_runs_design_json_and_mechanism_toml_carry_its_motion(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text(_file(tmp_path, "").read_text().replace(f"rpm = {RPM}", f"rpm = {RPM}\ng = 1.62"))
    run = tmp_path / "run"
    argv = ("optimize", "--mechanism", f, "--case", "1", "--algorithm", "cs", "--evaluations", 30, "--quiet")
    code, out, err = run_cli(capsys, *argv, "--out", run)
    assert code == 0, err
    r = json.loads((run / "result.json").read_text())
    assert r["g"] == 1.62 and r["rpm"] == RPM
    d = json.loads((run / "design.json").read_text())
    assert d["rpm"] == RPM and d["g"] == 1.62 and set(d) == {*NAMES, "rpm", "g"}
    x = np.array([d[n] for n in NAMES])
    F = ne.objectives(x, rpm=RPM, duration=60 / RPM, g=1.62)
    assert [r["objectives"][n] for n in ne.RESPONSES] == pytest.approx(list(F), rel=1e-9)
    # simulate of the design file runs at its speed and gravity, not at 300 rpm and 9.81
    code, out, err = run_cli(capsys, "simulate", "--design", run / "design.json")
    assert code == 0, err
    assert "at 450 rpm, g = 1.62 m/s^2:" in out
    assert _measure(out, "M1") == pytest.approx(F[8], rel=1e-5)
    again = load_mechanism(run / "mechanism.toml")
    assert again.g == 1.62 and again.rpm == RPM
    # the same run on Earth is another run: its folder is not reused
    code, _, err = run_cli(capsys, *argv[:2], _file(tmp_path, ""), *argv[3:], "--out", run)
    one_line_error(code, err, "holds another run")


def test_names_are_suggested_whatever_their_case():
    assert closest_hint("D3", NAMES) == "; did you mean 'd3'?"
    assert closest_hint("j1", NAMES) == "; did you mean 'J1'?"
    assert closest_hint("ALPHA2", NAMES) == "; did you mean 'alpha2'?"
    assert closest_hint("m4", NAMES) == "; did you mean 'm3'?"


def test_a_misspelt_design_name_in_a_file_suggests_the_right_case(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text(_file(tmp_path, "").read_text().replace("d3 =", "D3 ="))
    code, _, err = run_cli(capsys, "simulate", "--mechanism", f)
    one_line_error(code, err, "unknown design variable(s): D3; did you mean 'd3'?")


def test_counterweight_lists_may_be_as_long_as_their_links(tmp_path):
    from fourbar.balancing.counterweights import counterweight_spec

    mech = load_mechanism(_file(tmp_path, ""))
    spec = counterweight_spec(mech, {"links": [3, 1], "max_mass": [0.6, 0.3], "radius": [0.15, 0.05]})
    assert spec.links == (1, 3)
    assert spec.max_mass[0] == 0.3 and spec.max_mass[2] == 0.6
    assert spec.radius[0] == 0.05 and spec.radius[2] == 0.15
    assert spec.radius[1] == LENGTHS[1]  # the link left out keeps its default
    with pytest.raises(UsageError, match=r"a list of 2 \(links 3, 1\) or a list of 3"):
        counterweight_spec(mech, {"links": [3, 1], "max_mass": [0.6, 0.3, 0.1, 0.2]})


def _grashof_turns(L1, L2, L3, L4):
    """Written here from Grashof's rule: the shortest link is the crank or the ground, s + l < p + q
    (strict), and the crank turns iff the linkage assembles at theta1 = 0 and 180 deg."""
    s = sorted((L1, L2, L3, L4))
    grashof = s[0] + s[3] < s[1] + s[2]
    # the crank L1 turns fully iff it is the shortest or the ground is (a double crank)
    return grashof and min(L1, L4) == s[0]


def test_an_assembly_failure_names_the_ground_and_an_order_that_turns():
    x = np.array(benchmark.ORIGINAL)
    for given in ((0.30, 0.08, 0.28, 0.20), (0.28, 0.30, 0.08, 0.20), (0.28, 0.20, 0.08, 0.30)):
        x[:4] = given
        assert not _grashof_turns(*given)
        why = assembly_failure(x)
        assert "L1 is the crank, L2 the coupler, L3 the rocker, L4 the ground (O1O4)" in why
        said = why.split("in the order ")[1].removesuffix(" it turns")
        order = [float(part.split(" = ")[1]) for part in said.split(", ")]
        assert sorted(order) == sorted(given) and _grashof_turns(*order)
        assert order[0] == min(given)  # a crank-rocker: the shortest turns
    x[:4] = (0.1, 0.1, 0.1, 0.5)  # no order turns: none is suggested
    assert not any(_grashof_turns(*p) for p in itertools.permutations(x[:4]))
    assert "in the order" not in assembly_failure(x)


def _rocker(**changes):
    x = bars()
    for name, value in changes.items():
        x[NAMES.index(name)] = value
    return x


def test_grams_and_millimetres_are_caught_by_the_physics_of_a_link():
    assert plausibility_warnings(bars()) == []
    assert plausibility_warnings(np.array(benchmark.ORIGINAL)) == []
    # the m3 = 776.8 (grams given as kg, below the 1000 kg threshold)
    (line,) = plausibility_warnings(_rocker(m3=776.8))
    assert line.startswith("link 3 ") and "grams given?" in line
    # every link in millimetres, masses in kg: one line for the lengths, no duplicates
    mm = _rocker(**{n: bars()[NAMES.index(n)] * 1000 for n in ("L1", "L2", "L3", "L4", "d1", "d2", "d3")})
    (line,) = plausibility_warnings(mm)
    assert "millimetres given?" in line
    # a crank 5 m long of 20 g with a bar's inertia: lighter than a steel wire that long
    (line,) = plausibility_warnings(_rocker(L1=5.0, d1=2.5, m1=0.02, J1=0.02 * 25 / 12))
    assert line.startswith("link 1 ") and "steel wire" in line and "millimetres given?" in line
    # the length alone in mm (L1 = 8 m, the bar's mass and inertia): its radius of gyration is too short
    (line,) = plausibility_warnings(_rocker(L1=8.0, d1=4.0))
    assert line.startswith("link 1 ") and "radius of gyration" in line and "mm given?" in line
    # inertias in kg mm^2: the radius of gyration is 1000 x too long
    (line,) = plausibility_warnings(_rocker(J2=bars()[NAMES.index("J2")] * 1e6))
    assert line.startswith("link 2 ") and "radius of gyration" in line


def test_plausible_designs_across_the_b1_box_are_not_warned():
    model = registry.get("four-bar")
    box = model.bounds["b1"]
    rng = np.random.default_rng(7)
    X = box[:, 0] + rng.random((500, 16)) * (box[:, 1] - box[:, 0])
    assert all(plausibility_warnings(x) == [] for x in X)


def test_a_partial_bounds_file_fills_the_rest_around_the_users_design(tmp_path, capsys):
    path = _file(tmp_path, TOOL_TABLE)
    lengths = tmp_path / "lengths.toml"
    lengths.write_text("[bounds]\nL1 = [0.075, 0.085]\nL2 = [0.27, 0.29]\n")
    run = tmp_path / "run"
    argv = ("optimize", "--mechanism", path, "--bounds", lengths, "--case", "1", "--algorithm", "cs")
    code, _, err = run_cli(capsys, *argv, "--evaluations", 30, "--quiet", "--out", run)
    assert code == 0, err  # was: "original J1 = ... is outside its bounds" (B1's absolute box)
    box = json.loads((run / "result.json").read_text())["bounds_box"]
    assert box["L1"] == [0.075, 0.085] and box["L2"] == [0.27, 0.29]
    assert box["L3"] == [LENGTHS[2], LENGTHS[2]]  # unlisted lengths kept, the designer's
    x = bars()
    for n in ("m1", "J1", "d3"):
        lo, hi = box[n]
        assert lo < x[NAMES.index(n)] < hi
    # the same with --design: a design file of one's own
    design = tmp_path / "mine.json"
    design.write_text(json.dumps(dict(zip(NAMES, map(float, x)))))
    code, _, err = run_cli(
        capsys, *argv[:1], "--design", design, *argv[3:], "--evaluations", 30, "--quiet", "--out", tmp_path / "d"
    )
    assert code == 0, err


@pytest.mark.slow  # a counterweight run's branch and bound, then a run from its file: 8 s
def test_a_counterweight_runs_mechanism_toml_is_a_valid_original(tmp_path, capsys):
    path = _file(tmp_path, TOOL_TABLE)
    cw = tmp_path / "cw"
    code, out, err = run_cli(
        capsys, "optimize", "--mechanism", path, "--case", "3", "--balanced", "--counterweights", "--out", cw
    )
    assert code == 0, err
    text = (cw / "mechanism.toml").read_text()
    assert "seed None" not in text and "bounds by the b1 rules around this design" in text
    again = load_mechanism(cw / "mechanism.toml")
    r = json.loads((cw / "result.json").read_text())
    assert [r["design"][n] for n in NAMES] == list(again.original)
    lo, hi = again.bounds[:, 0], again.bounds[:, 1]
    assert np.all((lo <= again.original) & (again.original <= hi))
    code, out, err = run_cli(
        capsys, "optimize", "--mechanism", cw / "mechanism.toml", "--case", "1", "--algorithm", "cs",
        "--evaluations", 30, "--quiet", "--out", tmp_path / "next",
    )  # fmt: skip
    assert code == 0, err
