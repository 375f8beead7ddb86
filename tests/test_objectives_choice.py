"""Objectives a designer chooses (issue 24, item 5): ``--objectives NAME...`` of responses
and resultant magnitudes instead of a paper case, through the metaheuristics, the convex
search, the certificate and the counterweights.

Expected values come from the independent Newton-Euler oracle (tests/reference/
newton_euler.py: a magnitude's F_j from its own series, sqrt(X^2 + Y^2) at every sample)
and from Berkof and Lowen's closed form of a force-balanced four-bar, written here.
"""

import json

import numpy as np
import pytest

from fourbar import objective_sets, registry
from fourbar.experiments.cases import case_problem
from fourbar.io import UsageError
from fourbar.linkages.fourbar import benchmark
from fourbar.mechanism import builtin, load_mechanism
from tests.helpers import one_line_error, run_cli
from tests.reference import newton_euler as ne
from tests.test_fixed_parts import LENGTHS, RPM, TOOL, TOOL_TABLE, _file, _fold

MODEL = registry.get("four-bar")
NAMES = MODEL.design_variables
PAIRS = {"F_O1": ("X_O1", "Y_O1"), "F_O2": ("X_O2", "Y_O2"), "F_O3": ("X_O3", "Y_O3"), "F_O4": ("X_O4", "Y_O4")}
PAIRS["F_sh"] = ("F_shx", "F_shy")


def _oracle_magnitude_Fj(x, name, **grid):
    """The paper's F_j (eq. 51) of the magnitude's own series, from the oracle."""
    s = ne.responses(x, **grid)
    X, Y = PAIRS[name]
    f = np.hypot(s[X], s[Y])
    return float(np.sqrt(np.sum(f * f)) / (len(f) - 1))


def _random_designs(n, seed):
    box = MODEL.bounds["b1"]
    rng = np.random.default_rng(seed)
    X = box[:, 0] + rng.random((n, 16)) * (box[:, 1] - box[:, 0])
    return X[np.isfinite(MODEL.objectives(X)[:, 0])]


def test_a_magnitudes_Fj_is_the_oracles_of_its_own_series():
    for x in _random_designs(8, 3):
        F = objective_sets.extend(MODEL.objectives(x), MODEL)
        for name in PAIRS:
            k = objective_sets.choices(MODEL).index(name)
            assert F[k] == pytest.approx(_oracle_magnitude_Fj(x, name), rel=1e-9)


def test_the_stacked_regressor_gives_every_objective_as_a_norm():
    layout = objective_sets.stacked_layout(MODEL.inertial_layout(), MODEL)
    grid = MODEL.grid_for(300.0)
    for x in _random_designs(4, 5):
        Z = layout.regressor(x[list(layout.geometry)], derivatives=False, **grid)
        F = np.linalg.norm(Z @ layout.total(x), axis=1) / (grid["samples"] - 1)
        want = list(ne.objectives(x)) + [_oracle_magnitude_Fj(x, n) for n in PAIRS]
        np.testing.assert_allclose(F, want, rtol=1e-9)
        # its derivatives with the lengths too: a central difference
        _, dZ = layout.regressor(x[list(layout.geometry)], derivatives=True, **grid)
        h = 1e-6
        for k in range(4):
            up, dn = x[list(layout.geometry)].copy(), x[list(layout.geometry)].copy()
            up[k] += h
            dn[k] -= h
            fd = (layout.regressor(up, **grid) - layout.regressor(dn, **grid)) / (2 * h)
            np.testing.assert_allclose(dZ[k], fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


def test_a_problem_of_ones_own_objectives():
    p = case_problem(builtin(), ("F_sh", "M1"))
    assert p.objective_names == ("F_sh", "M1") and p.n_obj == 2 and p.magnitudes
    x = _random_designs(1, 11)[0]
    F0 = ne.objectives(benchmark.ORIGINAL)
    want = [_oracle_magnitude_Fj(x, "F_sh") / np.hypot(F0[9], F0[10]), ne.objectives(x)[8] / F0[8]]
    np.testing.assert_allclose(p(x), want, rtol=1e-9)
    np.testing.assert_allclose(p(benchmark.ORIGINAL), [1.0, 1.0], rtol=1e-12)
    with pytest.raises(UsageError, match="unknown objective 'F_s'; did you mean 'F_sh'"):
        case_problem(builtin(), ("F_s",))
    with pytest.raises(UsageError, match="given twice: M1"):
        case_problem(builtin(), ("M1", "M1"))


def test_the_command_line_minimises_ones_own_objectives(tmp_path, capsys):
    run = tmp_path / "run"
    argv = ("optimize", "--objectives", "F_sh", "M1", "--algorithm", "cs", "--evaluations", 60, "--quiet")
    code, out, err = run_cli(capsys, *argv, "--out", run)
    assert code == 0, err
    assert out.startswith("objectives F_sh, M1, CS, seed 1:")
    r = json.loads((run / "result.json").read_text())
    assert r["case"] is None and r["objective_names"] == ["F_sh", "M1"]
    x = np.array([r["design"][n] for n in NAMES])
    assert r["objectives"]["F_sh"] == pytest.approx(_oracle_magnitude_Fj(x, "F_sh"), rel=1e-9)
    assert r["objectives"]["M1"] == pytest.approx(ne.objectives(x)[8], rel=1e-9)
    line = next(line for line in out.splitlines() if line.startswith("F_sh "))
    assert line.split()[3].endswith("*")  # marked as minimised
    # a paper case in the same folder is another run
    code, _, err = run_cli(capsys, "optimize", "--case", 3, *argv[4:], "--out", run)
    one_line_error(code, err, "holds another run (objectives F_sh, M1, CS")
    code, _, err = run_cli(capsys, "optimize", "--case", 3, "--objectives", "M1", "--out", tmp_path / "x")
    one_line_error(code, err, "not allowed with argument")
    code, _, err = run_cli(capsys, "optimize", "--objectives", "D3", "--out", tmp_path / "x")
    one_line_error(code, err, "unknown objective 'D3'")


@pytest.mark.slow
def test_the_convex_search_certifies_a_magnitude(tmp_path, capsys):
    """The balanced F_sh with M_sh on B1: the certificate closes, and the design's F_sh is the oracle's."""
    run = tmp_path / "run"
    code, out, err = run_cli(
        capsys, "optimize", "--objectives", "F_sh", "M_sh", "--balanced", "--algorithm", "convex", "--out", run
    )
    assert code == 0, err
    r = json.loads((run / "result.json").read_text())
    cert = r["certificate"]
    assert cert["gap_points"] < 1e-3
    x = np.array([r["design"][n] for n in NAMES])
    F0 = ne.objectives(benchmark.ORIGINAL)
    got = 1 - _oracle_magnitude_Fj(x, "F_sh") / np.hypot(F0[9], F0[10])
    assert 100 * got == pytest.approx(r["reduction_percent"]["F_sh"], abs=1e-7)
    assert min(r["reduction_percent"][n] for n in ("F_sh", "M_sh")) == pytest.approx(cert["design_percent"], abs=1e-6)


def _moments(x, p, parts=()):
    """(m, m z) of link p (kg, kg m; z complex in the link frame from its base joint) from
    the design's numbers and the fixed parts, by hand."""
    m, d, a = (float(x[NAMES.index(f"{k}{p}")]) for k in ("m", "d", "alpha"))
    mz = m * d * np.exp(1j * a)
    for mass, at in parts:
        m, mz = m + mass, mz + mass * complex(*at)
    return m, mz


def test_counterweights_on_the_crank_and_rocker_cancel_the_shaking_force_as_berkof_and_lowen(tmp_path, capsys):
    """``--objectives F_shx F_shy`` with room enough on links 1 and 3: F_sh = 0, and the
    links' first moments are the closed form (with m2, z2 the coupler's, unchanged):

        m1 z1 = -(L1 / L2) (m2 L2 - m2 z2),    m3 z3 = -(L3 / L2) m2 z2.
    """
    table = "[counterweights]\nlinks = [1, 3]\nradius = [0.12, 0.25]\nmax_mass = [2.0, 4.0]\nthickness = 0.02\n"
    path = _file(tmp_path, TOOL_TABLE + "\n" + table)
    out = tmp_path / "cw"
    code, text, err = run_cli(
        capsys, "optimize", "--mechanism", path, "--objectives", "F_shx", "F_shy", "--balanced",
        "--counterweights", "--out", out,
    )  # fmt: skip
    assert code == 0, err
    r = json.loads((out / "result.json").read_text())
    assert r["case"] is None and r["objective_names"] == ["F_shx", "F_shy"]
    assert min(r["reduction_percent"]["F_shx"], r["reduction_percent"]["F_shy"]) > 99.999
    x = np.array([r["design"][n] for n in NAMES])
    x0 = load_mechanism(path).original
    L1, L2, L3 = LENGTHS[:3]
    m2, m2z2 = _moments(x0, 2)
    _, m1z1 = _moments(x, 1)
    _, m3z3 = _moments(x, 3, [(TOOL, (L3, 0.0))])
    assert _moments(x, 2) == pytest.approx((m2, m2z2), rel=1e-12)  # the coupler is untouched
    scale = abs(m2 * L2)
    assert abs(m1z1 - (-(L1 / L2) * (m2 * L2 - m2z2))) < 1e-5 * scale
    assert abs(m3z3 - (-(L3 / L2) * m2z2)) < 1e-5 * scale
    # the shaking force of the result, by the oracle on the folded links: nothing left
    s = ne.responses(_fold(x), rpm=RPM, duration=60 / RPM)
    s0 = ne.responses(_fold(x0), rpm=RPM, duration=60 / RPM)
    assert np.max(np.hypot(s["F_shx"], s["F_shy"])) < 1e-4 * np.max(np.hypot(s0["F_shx"], s0["F_shy"]))
    assert "worse than the original:" in text and "buildable by adding counterweights" in text


@pytest.mark.slow  # a Dask study: about 9 s
def test_a_study_of_ones_own_objectives_runs_reports_and_resumes(tmp_path, capsys):
    out = tmp_path / "study"
    argv = ("study", "--objectives", "F_sh", "M1", "--algorithms", "cs", "nsga2", "--seeds", 2)
    argv += ("--evaluations", 300, "--workers", 1, "--quiet", "--out", out)
    code, _, err = run_cli(capsys, *argv)
    assert code == 0, err
    runs = sorted((out / "runs" / "objectives-F_sh-M1").glob("*/seed*.json"))
    assert len(runs) == 4
    for f in runs:
        r = json.loads(f.read_text())
        assert r["case"] is None and r["objective_names"] == ["F_sh", "M1"]
        x = np.array([r["design"][n] for n in NAMES])
        assert r["objectives"]["F_sh"] == pytest.approx(_oracle_magnitude_Fj(x, "F_sh"), rel=1e-9)
    report = (out / "report.md").read_text()
    assert "## Objectives F_sh, M1" in report and "Case None" not in report
    assert (out / "figures" / "box_objectives-F_sh-M1.png").exists()
    code, _, err = run_cli(capsys, *argv)  # every run is there: none runs again
    assert code == 0 and "4 of 4 runs already in" in err


def _oracle_measures(x, rpm=300.0):
    """RMS over one period (the end sample, the start's state, once) and peak of every
    response and magnitude, from the oracle's series, written out here."""
    s = ne.responses(x, rpm=rpm, duration=60 / rpm)
    series = {n: np.asarray(s[n]) for n in ne.RESPONSES}
    series.update({m: np.hypot(series[a], series[b]) for m, (a, b) in PAIRS.items()})
    return {n: (float(np.sqrt(np.mean(f[:-1] ** 2))), float(np.max(np.abs(f)))) for n, f in series.items()}


def test_the_rms_and_the_peak_are_the_oracles():
    grid = dict(MODEL.grid_for(300.0))
    names = objective_sets.choices(MODEL)
    X = _random_designs(5, 13)
    R = objective_sets.measured(MODEL, X, "rms", True, grid)
    P = objective_sets.measured(MODEL, X, "peak", True, grid)
    for x, r, p in zip(X, R, P):
        want = _oracle_measures(x)
        np.testing.assert_allclose(r, [want[n][0] for n in names], rtol=1e-9)
        np.testing.assert_allclose(p, [want[n][1] for n in names], rtol=1e-9)
    bad = X[0].copy()
    bad[0] = 0.3  # cannot be assembled: inf in every measure
    for norm in ("rms", "peak"):
        assert np.all(np.isinf(objective_sets.measured(MODEL, bad, norm, True, grid)))


def test_the_command_line_minimises_the_peak(tmp_path, capsys):
    run = tmp_path / "run"
    argv = ("optimize", "--objectives", "M1", "M_sh", "--norm", "peak", "--balanced", "--algorithm", "cs")
    argv += ("--evaluations", 80, "--quiet")
    code, out, err = run_cli(capsys, *argv, "--out", run)
    assert code == 0, err
    assert "balanced (min max peak/peak0)" in out
    r = json.loads((run / "result.json").read_text())
    assert r["norm"] == "peak" and r["objective_names"] == ["M1", "M_sh"]
    x = np.array([r["design"][n] for n in NAMES])
    want = _oracle_measures(x)
    assert r["objectives"]["M1"] == pytest.approx(want["M1"][1], rel=1e-9)
    assert r["objectives"]["M_sh"] == pytest.approx(want["M_sh"][1], rel=1e-9)
    # the certificate bounds the peaks too: the design's own reduction by the oracle, below the bound
    base = _oracle_measures(np.array([r["original_design"][n] for n in NAMES]))
    own = 100 * (1 - max(want[n][1] / base[n][1] for n in ("M1", "M_sh")))
    assert r["certificate"]["design_percent"] == pytest.approx(own, abs=1e-7)
    # the run's own objectives apart from the other quantities: their reductions by the oracle
    assert list(r["case_reduction_percent"]) == ["M1", "M_sh"]
    for n in ("M1", "M_sh"):
        assert r["case_reduction_percent"][n] == pytest.approx(100 * (1 - want[n][1] / base[n][1]), abs=1e-7)
    assert min(r["case_reduction_percent"].values()) == pytest.approx(own, abs=1e-7)
    assert r["certificate"]["bound_percent"] >= own - 1e-9
    # the paper's measure in the same folder is another run
    code, _, err = run_cli(capsys, *argv[:4], *argv[6:], "--out", run)
    one_line_error(code, err, "holds another run")


@pytest.mark.slow  # a convex search of 61 inner solves and its certificate: 10 s
def test_the_convex_search_minimises_and_certifies_the_peak(tmp_path, capsys):
    # the peaks of F_sh (a magnitude) and M1 by the oracle are the reported ones; at the
    # design's lengths no mass distribution in the box has lower peaks than the certified
    # bound: not the F_j optimum there either (evaluated by its peaks)
    from fourbar.balancing.mass_distribution import solve_mass_distribution

    run = tmp_path / "c"
    argv = ("optimize", "--objectives", "F_sh", "M1", "--norm", "peak", "--balanced", "--algorithm", "convex")
    code, out, err = run_cli(capsys, *argv, "--evaluations", 61, "--quiet", "--out", run)
    assert code == 0, err
    r = json.loads((run / "result.json").read_text())
    x, x0 = (np.array([r[k][n] for n in NAMES]) for k in ("design", "original_design"))
    got, base = _oracle_measures(x), _oracle_measures(x0)
    ratio = max(got[n][1] / base[n][1] for n in ("F_sh", "M1"))
    assert 100 * (1 - ratio) == pytest.approx(r["certificate"]["design_percent"], abs=1e-7)
    c = r["certificate"]
    assert 0 <= c["gap_points"] <= 1e-4 and c["bound_percent"] > 90
    mech = builtin()
    paper = case_problem(mech, ("F_sh", "M1"), balanced=True)
    bounds = np.column_stack([paper.lower, paper.upper])
    other = solve_mass_distribution(paper.layout, x[:4], paper.indices, paper.scale, bounds, grid=paper.grid)
    theirs = _oracle_measures(other.design)
    assert max(theirs[n][1] / base[n][1] for n in ("F_sh", "M1")) >= 1 - c["bound_percent"] / 100 - 1e-9


@pytest.mark.parametrize("case", [3, ("F_sh", "M1")])
def test_the_peak_search_gradient_is_the_bounds_derivative(case):
    # envelope theorem against central differences of the certified bound (h = 1e-6 m)
    from fourbar.balancing.mass_distribution import solve_mass_distribution

    p = case_problem(builtin(), case, balanced=True, norm="peak")
    bounds = np.column_stack([p.lower, p.upper])
    L = np.asarray(ne.B1[:4]) * np.array([1.02, 0.97, 1.01, 0.99])

    def bound(L):
        return solve_mass_distribution(p.layout, L, p.indices, p.scale, bounds, grid=p.grid).bound

    g = solve_mass_distribution(p.layout, L, p.indices, p.scale, bounds, grid=p.grid, gradient=True).gradient
    fd = [(bound(L + e) - bound(L - e)) / 2e-6 for e in np.eye(4) * 1e-6]
    np.testing.assert_allclose(g, fd, rtol=1e-3, atol=1e-5)


@pytest.mark.slow  # a branch and bound of linear programs: about 4 s
def test_counterweights_minimise_the_peak_from_the_command_line(tmp_path, capsys):
    argv = ("optimize", "--objectives", "F_sh", "M_sh", "--counterweights", "--norm", "peak", "--balanced")
    code, out, err = run_cli(capsys, *argv, "--out", tmp_path)
    assert code == 0, err
    assert "balanced (min max peak/peak0)" in out and "(the peak of each series: --norm)" in out
    r = json.loads((tmp_path / "result.json").read_text())
    x, x0 = (np.array([r[k][n] for n in NAMES]) for k in ("design", "original_design"))
    got, base = _oracle_measures(x), _oracle_measures(x0)
    for n in ("F_sh", "M_sh"):
        assert r["objectives"][n] == pytest.approx(got[n][1], rel=1e-9)
        assert r["reduction_percent"][n] == pytest.approx(100 * (1 - got[n][1] / base[n][1]), abs=1e-7)
    assert r["certificate"]["design_percent"] == pytest.approx(min(r["reduction_percent"][n] for n in ("F_sh", "M_sh")))


@pytest.mark.slow  # a Dask study: about 9 s
def test_a_study_of_peaks(tmp_path, capsys):
    out = tmp_path / "study"
    argv = ("study", "--objectives", "M1", "M_sh", "--norm", "peak", "--balanced", "--algorithms", "cs", "nsga2")
    argv += ("--seeds", 2, "--evaluations", 300, "--workers", 1, "--quiet", "--out", out)
    code, _, err = run_cli(capsys, *argv)
    assert code == 0, err
    for f in sorted((out / "runs" / "objectives-M1-M_sh").glob("*/seed*.json")):
        r = json.loads(f.read_text())
        assert r["norm"] == "peak"
        x = np.array([r["design"][n] for n in NAMES])
        assert r["objectives"]["M_sh"] == pytest.approx(_oracle_measures(x)["M_sh"][1], rel=1e-9)
    assert "- Measure (--norm peak): the peak max |f| over the samples" in (out / "report.md").read_text()
    code, _, err = run_cli(capsys, *argv)
    assert code == 0 and "4 of 4 runs already in" in err  # the same study: resumed, nothing runs


def test_the_period_rows_give_every_rms_as_a_norm():
    layout = objective_sets.norm_layout(MODEL.inertial_layout(), MODEL, "rms", True)
    grid = MODEL.grid_for(300.0)
    names = objective_sets.choices(MODEL)
    for x in _random_designs(4, 17):
        Z, dZ = layout.regressor(x[list(layout.geometry)], derivatives=True, **grid)
        F = np.linalg.norm(Z @ layout.total(x), axis=1) / (grid["samples"] - 1)
        want = _oracle_measures(x)
        np.testing.assert_allclose(F, [want[n][0] for n in names], rtol=1e-9)
        assert dZ.shape == (4, *Z.shape)


def test_counterweights_of_the_rms_are_the_oracles():
    from fourbar.balancing.counterweights import solve_counterweights

    mech = builtin()
    r = solve_counterweights(mech, 3, norm="rms")
    want, want0 = _oracle_measures(r.design), _oracle_measures(mech.original)
    ratios = [want[n][0] / want0[n][0] for n in ("F_shx", "F_shy", "M_sh")]
    np.testing.assert_allclose(r.values, ratios, rtol=1e-9)
    assert r.bound <= max(ratios) + 1e-9 and max(ratios) - r.bound <= 1e-4  # the branch and bound's gap


@pytest.mark.slow  # a convex search: about 5 s
def test_the_convex_search_certifies_the_rms(tmp_path, capsys):
    code, _, err = run_cli(
        capsys, "optimize", "--case", 3, "--balanced", "--norm", "rms", "--algorithm", "convex", "--out", tmp_path / "r"
    )
    assert code == 0, err
    r = json.loads((tmp_path / "r" / "result.json").read_text())
    assert r["norm"] == "rms" and r["certificate"]["gap_points"] < 1e-3
    x = np.array([r["design"][n] for n in NAMES])
    want, want0 = _oracle_measures(x), _oracle_measures(benchmark.ORIGINAL)
    for n in ("F_shx", "F_shy", "M_sh"):
        assert r["reduction_percent"][n] == pytest.approx(100 * (1 - want[n][0] / want0[n][0]), abs=1e-7)
