"""fourbar.problem: the public case problems, and their pymoo adapter."""

import pickle
import re

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from fourbar.linkages.fourbar.assembly import assembly_violation, can_be_infeasible
from fourbar.pymoo_adapter import PENALTY
from tests.helpers import random_designs


def test_problem_describes_itself():
    p = fourbar.problem(1)
    assert p.objective_names == fourbar.RESPONSES[:8] and p.n_obj == 8 and p.names == fourbar.DESIGN_VARIABLES
    np.testing.assert_array_equal(p.original_design, benchmark.ORIGINAL)
    np.testing.assert_array_equal(p.bounds, benchmark.BOUNDS["b1"])
    np.testing.assert_array_equal(p.original_objectives, fourbar.objectives(benchmark.ORIGINAL))
    np.testing.assert_array_equal(p(p.original_design), np.ones(8))
    b = fourbar.problem(2, balanced=True, bounds="b1-wide", rpm=600)
    assert b.n_obj == 1 and b.mechanism.rpm == 600 and b.mechanism.bounds_name == "b1-wide"
    # omega^2 scaling without gravity: the shaking loads at 600 rpm are 4x those at 300
    s = fourbar.problem(3, rpm=600)
    np.testing.assert_allclose(s.original_objectives[9:], 4 * fourbar.problem(3).original_objectives[9:], rtol=1e-12)


@pytest.mark.parametrize("case", [0, 4, 1.5, True, "3", None])
def test_unknown_case_is_a_clear_value_error(case):
    with pytest.raises(ValueError, match="unknown case .*choose 1, 2, 3"):
        fourbar.problem(case)


def test_problem_pickles_and_evaluates_the_same():
    p = fourbar.problem(3, balanced=True)
    q = pickle.loads(pickle.dumps(p))
    X = random_designs(np.random.default_rng(1), 60, "b1")
    np.testing.assert_array_equal(p(X), q(X))
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(p.to_pymoo())).case_problem(X), p(X))


def test_scipy_objective_conventions():
    p = fourbar.problem(3, balanced=True)
    X = random_designs(np.random.default_rng(2), 5, "b1")
    col = p.scipy_objective(X.T)  # scipy's vectorised convention: designs as columns
    assert col.shape == (5,)
    assert [p.scipy_objective(x) for x in X] == col.tolist()
    np.testing.assert_array_equal(col, fourbar.objectives(X)[:, 9:].__truediv__(p.scale).max(axis=1))
    with pytest.raises(ValueError, match="balanced=True"):
        fourbar.problem(3).scipy_objective(X[0])


def test_box_feasibility_is_exact_against_the_evaluator():
    # B1's box: no design fails; b1-wide: some do, and exactly those the closed form says
    assert not can_be_infeasible(benchmark.BOUNDS["b1"]) and can_be_infeasible(benchmark.BOUNDS["b1-wide"])
    rng = np.random.default_rng(3)
    X = random_designs(rng, 20000, "b1")
    assert np.isfinite(fourbar.objectives(X)).all()
    W = random_designs(rng, 20000, "b1-wide")
    infeasible = ~np.isfinite(fourbar.objectives(W)[:, 0])
    assert 0 < infeasible.sum() < len(W)
    np.testing.assert_array_equal(assembly_violation(W) > 0, infeasible)
    low = benchmark.BOUNDS["b1"].copy()
    low[7, 0] = 0.0  # a mass may be zero: not physical
    assert can_be_infeasible(low)


def test_pymoo_constraint_only_where_designs_can_fail():
    assert fourbar.problem(3).to_pymoo().n_ieq_constr == 0
    wide = fourbar.problem(3, bounds="b1-wide").to_pymoo()
    assert wide.n_ieq_constr == 1
    W = random_designs(np.random.default_rng(4), 400, "b1-wide")
    out = wide.evaluate(W, return_as_dictionary=True)
    bad = assembly_violation(W) > 0
    assert bad.any() and np.all(out["F"][bad] == PENALTY) and np.all(out["G"][bad, 0] > 0)
    assert np.all(out["G"][~bad, 0] <= 0) and np.all(out["F"][~bad] < PENALTY)


@pytest.mark.parametrize("name", ["nsga3", "smsemoa", "moead"])
@pytest.mark.parametrize("bounds", ["b1", "b1-wide"])
def test_pymoo_algorithms_run(name, bounds):
    from pymoo.algorithms.moo.moead import MOEAD
    from pymoo.algorithms.moo.nsga3 import NSGA3
    from pymoo.algorithms.moo.sms import SMSEMOA
    from pymoo.optimize import minimize
    from pymoo.util.ref_dirs import get_reference_directions

    p = fourbar.problem(3, bounds=bounds)
    if name == "moead" and bounds == "b1-wide":
        pytest.skip("MOEA/D has no constraint handling (pymoo refuses it): B1's box is unconstrained")
    ref = get_reference_directions("das-dennis", 3, n_partitions=4)
    alg = {
        "nsga3": lambda: NSGA3(ref),
        "smsemoa": lambda: SMSEMOA(pop_size=20),
        "moead": lambda: MOEAD(ref, n_neighbors=5),
    }[name]()
    res = minimize(p.to_pymoo(), alg, ("n_evals", 300), seed=1)
    F = np.atleast_2d(res.F)
    assert F.shape[1] == 3 and np.all(F < PENALTY)
    np.testing.assert_array_equal(p(np.atleast_2d(res.X)), F)


def test_case_problem_repr_names_case_mechanism_bounds_speed_and_objectives():
    # docs/conventions.md: benchmark B1 at 300 rpm, case 3 = F_shx, F_shy, M_sh, case 2 = the 8 reactions and M1
    assert repr(fourbar.problem(3, balanced=True)) == (
        "CaseProblem(case=3, balanced, mechanism='B1', bounds='b1', rpm=300, objectives=['F_shx', 'F_shy', 'M_sh'])"
    )
    assert repr(fourbar.problem(2, bounds="b1-wide", rpm=450.5)) == (
        "CaseProblem(case=2, mechanism='B1', bounds='b1-wide', rpm=450.5, objectives=['X_O1', 'Y_O1', 'X_O2', "
        "'Y_O2', 'X_O3', 'Y_O3', 'X_O4', 'Y_O4', 'M1'])"
    )


def test_scipy_objective_refuses_other_shapes_and_several_objectives():
    p = fourbar.problem(3, balanced=True)
    for shape in [(5, 16), (16, 2, 1), ()]:  # rows instead of columns, 3-d, a scalar
        with pytest.raises(ValueError, match=rf"^x must have shape \(16,\) or \(16, S\), got {re.escape(str(shape))}$"):
            p.scipy_objective(np.zeros(shape))
    with pytest.raises(
        ValueError,
        match=r"^scipy minimises one objective; case 2 has 9: use "
        r"fourbar\.problem\(case, balanced=True\)$",
    ):
        fourbar.problem(2).scipy_objective(benchmark.ORIGINAL)
    assert p.scipy_objective(benchmark.ORIGINAL) == 1.0  # the original design: every ratio 1
    assert p.scipy_objective(np.array(benchmark.ORIGINAL)[:, None]).tolist() == [1.0]


def test_calling_the_problem_on_one_design_gives_its_values_and_on_rows_a_row_each():
    p = fourbar.problem(1)
    assert p(list(benchmark.ORIGINAL)).tolist() == [1.0] * 8  # as fourbar.objectives(x) is (12,)
    assert p(np.array([benchmark.ORIGINAL] * 2)).shape == (2, 8)


def test_problem_of_a_given_mechanism_keeps_its_bounds_unless_others_are_named():
    from fourbar.mechanism import builtin

    # docs/conventions.md: B1 lengths +-10 %, B1-wide +-30 % of the originals (L1 = 0.10 m)
    own = fourbar.problem(1, mechanism=builtin("b1"))
    wide = fourbar.problem(1, mechanism=builtin("b1"), bounds="b1-wide")
    np.testing.assert_allclose(own.bounds[0], [0.09, 0.11], rtol=1e-12)
    np.testing.assert_allclose(wide.bounds[0], [0.07, 0.13], rtol=1e-12)
    assert (own.mechanism.bounds_name, wide.mechanism.bounds_name) == ("b1", "b1-wide")
    assert wide.mechanism.rpm == 300 and wide.mechanism.name == "B1"
    np.testing.assert_array_equal(wide.original_design, benchmark.ORIGINAL)


def test_scaled_columns_is_numpys_selection_and_division_bit_for_bit():
    from fourbar.experiments.cases import _scaled_columns

    rng = np.random.default_rng(3)
    F = rng.random((7, 12)) * 10.0 ** rng.integers(-3, 4, size=(7, 12))
    F[2] = np.inf
    F[4, 5] = np.nan
    columns, scale = np.array([9, 0, 11, 9]), rng.random(4) + 0.1
    want = F[:, columns] / scale
    got = _scaled_columns(F, columns, scale)
    assert np.array_equal(got.view(np.int64), want.view(np.int64))
    assert np.array_equal(_scaled_columns(np.asfortranarray(F), columns, scale), want, equal_nan=True)
