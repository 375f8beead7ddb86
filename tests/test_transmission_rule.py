"""The transmission-angle rule as a constraint of the case problem and of every algorithm.

The oracle is independent of fourbar.linkages.fourbar.assembly: the transmission angle mu at O3 from
the law of cosines in the triangle O2 O3 O4, cos mu = (L2^2 + L3^2 - |O2O4|^2) /
(2 L2 L3) with |O2O4|^2 = L1^2 + L4^2 - 2 L1 L4 cos theta1, on a dense sampling of the
revolution (the conventions are in docs/conventions.md).
"""

import json
import math

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin
from tests.helpers import one_line_error, random_designs, run_cli

RULE = 40.0


def dense_worst_mu(x, n=4001):
    """min over theta1 of min(mu, 180 - mu) in degrees; NaN if some angle cannot be assembled."""
    L1, L2, L3, L4 = (float(v) for v in np.asarray(x)[:4])
    th = np.linspace(0.0, 2.0 * math.pi, n)
    r2 = L1 * L1 + L4 * L4 - 2.0 * L1 * L4 * np.cos(th)
    c = (L2 * L2 + L3 * L3 - r2) / (2.0 * L2 * L3)
    if np.any(np.abs(c) > 1.0):
        return math.nan
    mu = np.degrees(np.arccos(c))
    return float(np.minimum(mu, 180.0 - mu).min())


def test_b1_breaks_a_40_degree_rule_by_the_oracle():
    assert dense_worst_mu(benchmark.ORIGINAL) == pytest.approx(38.62, abs=0.01)


@pytest.mark.parametrize("case", [1, 3])
def test_case_problem_with_the_rule_matches_the_law_of_cosines(case):
    free = fourbar.problem(case, bounds="b1-wide")
    ruled = fourbar.problem(case, bounds="b1-wide", min_transmission_angle=RULE)
    # F_j(original) without the rule: B1 itself breaks it
    assert np.array_equal(ruled.original_objectives, fourbar.objectives(benchmark.ORIGINAL))
    assert np.all(np.isinf(ruled(ruled.original_design)))
    X = random_designs(np.random.default_rng(7), 400, "b1-wide")
    worst = np.array([dense_worst_mu(x) for x in X])
    F, G = ruled(X), free(X)
    meets = worst >= RULE + 1e-6
    breaks = (worst <= RULE - 1e-6) | np.isnan(worst)
    assert meets.sum() > 50 and breaks.sum() > 50  # both kinds are exercised
    assert np.array_equal(F[meets], G[meets])
    assert np.all(np.isinf(F[breaks]))


@pytest.mark.parametrize("algorithm", ["cs", "fa", "hcsfa", "nsga2"])
def test_every_algorithm_keeps_the_rule(algorithm):
    mech = builtin("b1").replace(min_transmission_angle=RULE)
    r = run_optimization(mech, 3, algorithm, 1, evaluations=1200)
    assert r["feasible"] and r["min_transmission_angle"] == RULE
    assert dense_worst_mu(list(r["design"].values())) >= RULE - 1e-9
    assert r["archive"]  # every non-dominated design kept meets it too
    assert all(dense_worst_mu(list(m["design"].values())) >= RULE - 1e-9 for m in r["archive"])
    # reductions against the original without the rule
    F0 = fourbar.objectives(benchmark.ORIGINAL)
    assert r["original_objectives"]["F_shx"] == F0[fourbar.RESPONSES.index("F_shx")]


def test_convex_search_keeps_the_rule():
    mech = builtin("b1").replace(min_transmission_angle=RULE)
    r = run_optimization(mech, 3, "convex", 1, iterations=3, balanced=True)
    assert r["feasible"]
    assert dense_worst_mu(list(r["design"].values())) >= RULE - 1e-9
    assert all(dense_worst_mu(list(m["design"].values())) >= RULE - 1e-9 for m in r["archive"])


def test_pymoo_constraint_of_the_rule():
    p = fourbar.problem(3, min_transmission_angle=RULE).to_pymoo()
    assert p.n_ieq_constr == 1  # the b1 box always assembles: the rule alone declares it
    X = random_designs(np.random.default_rng(3), 200, "b1")
    out = {}
    p._evaluate(X, out)
    worst = np.array([dense_worst_mu(x) for x in X])
    assert np.all(out["G"][worst >= RULE + 1e-6, 0] <= 0)
    assert np.all(out["G"][worst <= RULE - 1e-6, 0] > 0)


def _mechanism_file(tmp_path, extra=""):
    x = benchmark.ORIGINAL
    text = "[design]\n" + "".join(f"{n} = {float(v)!r}\n" for n, v in zip(fourbar.DESIGN_VARIABLES, x))
    path = tmp_path / "m.toml"
    path.write_text(text + extra)
    return path


def test_cli_optimize_with_the_rule(tmp_path, capsys):
    out = tmp_path / "run"
    code, text, _ = run_cli(
        capsys,
        "optimize",
        "--case",
        3,
        "--algorithm",
        "cs",
        "--evaluations",
        1025,
        "--min-transmission-angle",
        RULE,
        "--quiet",
        "--out",
        out,
    )
    assert code == 0
    assert "the original does NOT meet it (worst 38.62 deg)" in text
    assert "the optimised design meets it" in text
    r = json.loads((out / "result.json").read_text())
    assert r["min_transmission_angle"] == RULE
    assert dense_worst_mu([r["design"][n] for n in fourbar.DESIGN_VARIABLES]) >= RULE - 1e-9


def test_mechanism_file_constraints_and_the_flag_over_it(tmp_path, capsys):
    path = _mechanism_file(tmp_path, "[constraints]\nmin_transmission_angle = 45\n")
    m = fourbar.mechanism.load_mechanism(path)
    assert m.min_transmission_angle == 45.0
    assert fourbar.problem(3, mechanism=path).min_transmission_angle == 45.0
    code, text, _ = run_cli(capsys, "simulate", "--mechanism", path)
    assert code == 0 and "rule: transmission angle within [45, 135] deg: the design does NOT meet it" in text
    code, text, _ = run_cli(capsys, "simulate", "--mechanism", path, "--min-transmission-angle", 30)
    assert code == 0 and "within [30, 150] deg: the design meets it (worst 38.62 deg)" in text


@pytest.mark.parametrize("bad", ["95", "-1", "nan", "forty"])
def test_bad_rule_on_the_command_line(tmp_path, capsys, bad):
    code, _, err = run_cli(capsys, "optimize", "--case", 3, "--min-transmission-angle", bad, "--out", tmp_path)
    one_line_error(code, err, "--min-transmission-angle")


@pytest.mark.parametrize("bad", ['"40"', "100", "true", "[40]"])
def test_bad_rule_in_a_mechanism_file(tmp_path, capsys, bad):
    path = _mechanism_file(tmp_path, f"[constraints]\nmin_transmission_angle = {bad}\n")
    code, _, err = run_cli(capsys, "simulate", "--mechanism", path)
    one_line_error(code, err, "min_transmission_angle must be a number of degrees in [0, 90]")


def test_counterweights_refuse_a_rule_the_lengths_break(tmp_path, capsys):
    code, _, err = run_cli(
        capsys, "optimize", "--case", 3, "--counterweights", "--min-transmission-angle", RULE, "--out", tmp_path
    )
    one_line_error(code, err, "--counterweights keeps the lengths, and rule: transmission angle within [40, 140]")


def test_length_search_treats_rule_breaking_lengths_as_unassemblable():
    from fourbar.balancing.length_search import SearchOptions, search_lengths
    from fourbar.experiments.cases import case_indices

    idx = case_indices(3)
    scale = fourbar.objectives(benchmark.ORIGINAL)[idx]
    found = search_lengths(
        fourbar.registry.get("four-bar").inertial_layout(),
        idx,
        scale,
        benchmark.BOUNDS["b1"],
        grid=fourbar.grid.grid_for(benchmark.RPM),
        options=SearchOptions(seed=1, evaluations=80, restarts=6),
        original_lengths=benchmark.ORIGINAL[:4],
        min_transmission_angle=RULE,
    )
    tried = [(h["lengths"], h["value"]) for h in found.history]
    worst = [dense_worst_mu(list(L) + [0.0] * 12) for L, _ in tried]
    assert any(w < RULE for w in worst)  # rule-breaking lengths were tried (B1's among them) ...
    assert all(math.isinf(v) for (_, v), w in zip(tried, worst) if w < RULE - 1e-9)  # ... and refused
    assert all(math.isfinite(v) for (_, v), w in zip(tried, worst) if w > RULE + 1e-9)


@pytest.mark.parametrize("algorithm, budget", [("cs", "200"), ("convex", "61")])
def test_a_rule_no_design_in_the_box_meets_is_one_line_and_writes_no_result(tmp_path, capsys, algorithm, budget):
    # cos(mu) spans 2 L1 L4 / (L2 L3) over a revolution (law of cosines, |O2O4| from L4 - L1 to
    # L4 + L1): at least 2 * 0.09 * 0.315 / (0.44 * 0.33) = 0.39 in the b1 box, while mu in
    # [89, 91] deg allows a span of 2 sin(1 deg) = 0.035: no design of the box meets an 89 deg rule.
    assert 2 * 0.09 * 0.315 / (0.44 * 0.33) > 2 * math.sin(math.radians(1.0))
    out = tmp_path / "run"
    code, _, err = run_cli(
        capsys,
        "optimize",
        "--case",
        2,
        "--balanced",
        "--algorithm",
        algorithm,
        "--evaluations",
        budget,
        "--min-transmission-angle",
        89,
        "--out",
        out,
        "--quiet",
    )
    one_line_error(
        code,
        err,
        "found no design in the bounds that turned a whole revolution with the transmission angle in [89, 91] deg",
    )
    assert not (out / "result.json").exists()
