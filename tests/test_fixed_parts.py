"""Fixed parts on the links (``[[parts]]``): the bar plus a tool is the linkage a designer
would fold by hand, and balancing acts on the bar only.

The designer's crank-rocker of the issue: crank 0.08 m, coupler 0.28, rocker 0.20, ground
0.30, steel flat bars 30 x 8 mm (uniform: m = rho A L, d = L / 2, J = m (L^2 + w^2) / 12),
a 0.4 kg tool at the rocker's end, 450 rpm. The folded model (one body per link) is
written here by the parallel-axis theorem; its responses come from the independent
Newton-Euler oracle (tests/reference/newton_euler.py).
"""

import math
import pickle

import numpy as np
import pytest

from fourbar import registry
from fourbar.balancing.counterweights import counterweight_spec
from fourbar.io import UsageError
from fourbar.mechanism import load_mechanism
from tests.reference import newton_euler as ne

RHO, W, T = 7850.0, 0.030, 0.008  # steel; flat bar 30 x 8 mm
LENGTHS = (0.08, 0.28, 0.20, 0.30)
TOOL = 0.4  # kg at the rocker's end, along the link from O4
RPM = 450.0


def bar(L):
    m = RHO * W * T * L
    return m, m * (L * L + W * W) / 12.0, L / 2.0


def bars():
    """The design vector of the bars alone (16,)."""
    (m1, J1, d1), (m2, J2, d2), (m3, J3, d3) = (bar(L) for L in LENGTHS[:3])
    return np.array([*LENGTHS, 0.0, 0.0, 0.0, m1, m2, m3, J1, J2, J3, d1, d2, d3])


def folded():
    """The rocker and its tool folded into one body by hand: mass, centre, centroidal inertia."""
    x = bars()
    m3, J3, d3, L3 = x[9], x[12], x[15], LENGTHS[2]
    m = m3 + TOOL
    d = (m3 * d3 + TOOL * L3) / m
    J = J3 + m3 * (d3 - d) ** 2 + TOOL * (L3 - d) ** 2
    x[9], x[12], x[15] = m, J, d
    return x


def _file(tmp_path, parts_toml):
    x = bars()
    names = registry.get("four-bar").design_variables
    design = "\n".join(f"{n} = {float(v)!r}" for n, v in zip(names, x))
    path = tmp_path / "rocker.toml"
    path.write_text(f"[design]\n{design}\n\n[motion]\nrpm = {RPM}\n\n{parts_toml}")
    return path


TOOL_TABLE = f'[[parts]]\nlink = 3\nmass = {TOOL}\nat = [{LENGTHS[2]}, 0.0]\nname = "tool"\n'


@pytest.fixture
def mech(tmp_path):
    return load_mechanism(_file(tmp_path, TOOL_TABLE))


def test_bar_and_tool_evaluate_as_the_linkage_folded_by_hand(mech):
    grid = dict(mech.grid)
    F = mech.model.objectives(mech.original, **grid)
    np.testing.assert_allclose(F, ne.objectives(folded(), rpm=RPM, duration=60 / RPM), rtol=1e-9)
    series = mech.model.response_series(mech.original, **grid)
    whole = registry.get("four-bar").response_series(folded(), **grid)
    for n in registry.get("four-bar").responses:
        np.testing.assert_allclose(series[n], whole[n], rtol=1e-12, atol=1e-12 * np.max(np.abs(whole[n])))


def test_the_tool_counts_in_the_whole_link_not_in_the_bars_box_or_caps(mech, tmp_path):
    # the design vector and its default box are the bar's (m3 = 0.3768 kg, not 0.7768)
    assert mech.original[9] == pytest.approx(RHO * W * T * LENGTHS[2])
    # the counterweight allowance follows the bars' masses, as without the tool
    (tmp_path / "plain").mkdir()
    plain = load_mechanism(_file(tmp_path / "plain", ""))
    assert counterweight_spec(mech).max_mass == counterweight_spec(plain).max_mass
    np.testing.assert_array_equal(mech.bounds, plain.bounds)


def test_a_model_with_parts_pickles_with_them(mech):
    model = pickle.loads(pickle.dumps(mech.model))
    np.testing.assert_array_equal(
        model.objectives(mech.original, **mech.grid), mech.model.objectives(mech.original, **mech.grid)
    )
    assert model.parts == mech.parts


def test_a_bar_that_is_not_physical_stays_infeasible_with_its_parts(mech):
    x = mech.original.copy()
    x[12] = 0.0  # J3 of the bar; bar plus tool would have J > 0
    assert np.all(np.isinf(mech.model.objectives(x, **mech.grid)))


def test_the_certificate_with_a_tool_bounds_every_bar_mass_distribution(mech):
    # D from the oracle of the folded design; B from the cone program with the tool's
    # constant; no bar mass distribution in the box (drawn at random, folded by hand with
    # the tool, evaluated by the oracle) reduces all three case-3 objectives by more than B
    idx = [9, 10, 11]
    F0 = ne.objectives(folded(), rpm=RPM, duration=60 / RPM)[idx]
    c = mech.model.certificate(mech.original, np.array(idx), F0, mech.bounds, dict(mech.grid))
    assert c["design_percent"] == pytest.approx(0.0, abs=1e-9)
    lo, hi = mech.bounds.T
    rng = np.random.default_rng(7)
    best = -math.inf
    for _ in range(200):
        x = lo + (hi - lo) * rng.random(16)
        x[:4] = LENGTHS
        whole = x.copy()
        m = x[9] + TOOL
        d_vec = np.array([x[9] * x[15] * math.cos(x[6]) + TOOL * LENGTHS[2], x[9] * x[15] * math.sin(x[6])]) / m
        J = (
            x[12]
            + x[9] * ((x[15] * math.cos(x[6]) - d_vec[0]) ** 2 + (x[15] * math.sin(x[6]) - d_vec[1]) ** 2)
            + TOOL * ((LENGTHS[2] - d_vec[0]) ** 2 + d_vec[1] ** 2)
        )
        whole[9], whole[12], whole[15], whole[6] = m, J, math.hypot(*d_vec), math.atan2(d_vec[1], d_vec[0])
        F = ne.objectives(whole, rpm=RPM, duration=60 / RPM)[idx]
        best = max(best, 100 * (1 - np.max(F / F0)))
    assert best <= c["bound_percent"] + 1e-6
    assert 0 < c["bound_percent"] < 100


@pytest.mark.parametrize(
    "table, message",
    [
        ("[[parts]]\nlink = 4\nmass = 0.4\n", "link must be one of 1 crank, 2 coupler, 3 rocker, got 4"),
        ("[[parts]]\nlink = 3\nmass = -0.4\n", "mass (kg) must be a positive number, got -0.4"),
        ("[[parts]]\nlink = 3\nmas = 0.4\n", "unknown key 'mas'; did you mean 'mass'?"),
        ("[[parts]]\nlink = 3\nmass = 0.4\nat = [0.2]\n", "at must be [along, normal] in m in the link frame"),
        ("[parts]\nlink = 3\nmass = 0.4\n", "parts must be [[parts]] tables"),
    ],
)
def test_bad_parts_are_one_line_errors(tmp_path, table, message):
    with pytest.raises(UsageError) as e:
        load_mechanism(_file(tmp_path, table))
    assert message in str(e.value) and "\n" not in str(e.value)


def _fold(x):
    """Bar design ``x`` (16,) with the tool added to its rocker, by hand (any alpha3)."""
    whole = np.array(x, dtype=float)
    m3, J3, d3, a3, L3 = x[9], x[12], x[15], x[6], LENGTHS[2]
    cx = (m3 * d3 * math.cos(a3) + TOOL * L3) / (m3 + TOOL)
    cy = m3 * d3 * math.sin(a3) / (m3 + TOOL)
    J = J3 + m3 * ((d3 * math.cos(a3) - cx) ** 2 + (d3 * math.sin(a3) - cy) ** 2) + TOOL * ((L3 - cx) ** 2 + cy**2)
    whole[9], whole[12], whole[15], whole[6] = m3 + TOOL, J, math.hypot(cx, cy), math.atan2(cy, cx)
    return whole


def test_the_inner_optimum_with_a_tool_is_the_oracles_and_closes_its_gap(mech):
    # the cone program carries the tool as a constant: the bar design it returns, folded by
    # hand and evaluated by the oracle, has the reported value, and that value is the bound
    from fourbar.balancing.mass_distribution import solve_mass_distribution

    idx = [9, 10, 11]
    F0 = ne.objectives(folded(), rpm=RPM, duration=60 / RPM)[idx]
    layout = mech.model.inertial_layout()
    r = solve_mass_distribution(layout, LENGTHS, idx, F0, mech.bounds, grid=mech.grid)
    oracle = ne.objectives(_fold(r.design), rpm=RPM, duration=60 / RPM)[idx] / F0
    np.testing.assert_allclose(r.values, oracle, rtol=1e-9)
    assert r.value == pytest.approx(np.max(oracle), rel=1e-9)
    assert r.gap < 1e-6 and r.value < 0.5  # a real reduction, certified
    assert np.all(r.design >= mech.bounds[:, 0]) and np.all(r.design <= mech.bounds[:, 1])  # the bar's box


def test_the_command_line_carries_the_parts_through_a_run_and_back(tmp_path, capsys):
    from tests.helpers import one_line_error, run_cli

    path = _file(tmp_path, TOOL_TABLE)
    code, out, err = run_cli(capsys, "simulate", "--mechanism", path)
    assert code == 0, err
    assert "fixed part: tool 0.4 kg on the rocker (link 3) at (0.2, 0) m" in out
    F_shx = float(next(line for line in out.splitlines() if line.startswith("F_shx")).split()[1])
    assert F_shx == pytest.approx(ne.objectives(folded(), rpm=RPM, duration=60 / RPM)[9], rel=1e-5)  # 6 digits printed

    run = tmp_path / "run"
    argv = ("optimize", "--mechanism", path, "--case", "3", "--algorithm", "cs", "--evaluations", 60, "--quiet")
    code, out, err = run_cli(capsys, *argv, "--out", run)
    assert code == 0, err
    assert "fixed part: tool" in out
    r = __import__("json").loads((run / "result.json").read_text())
    assert r["parts"] == [{"link": 3, "mass": 0.4, "at": [0.2, 0.0], "inertia": 0.0, "name": "tool"}]
    names = registry.get("four-bar").design_variables
    x = np.array([r["design"][n] for n in names])
    F = ne.objectives(_fold(x), rpm=RPM, duration=60 / RPM)
    assert [r["objectives"][n] for n in ne.RESPONSES] == pytest.approx(list(F), rel=1e-9)
    # the run's mechanism.toml is the bars with the tool: it reads back as the same mechanism
    again = load_mechanism(run / "mechanism.toml")
    assert again.parts == load_mechanism(path).parts
    # a run without the tool is another run: the folder is not reused for it
    (tmp_path / "plain").mkdir()
    plain = _file(tmp_path / "plain", "")
    code, _, err = run_cli(capsys, *argv[:2], plain, *argv[3:], "--out", run)
    one_line_error(code, err, "holds another run")
