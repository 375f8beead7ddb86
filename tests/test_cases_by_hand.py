"""The case problem beyond B1's defaults: the slider-crank's cases, another crank speed, a
mechanism file, the balanced mode's outputs and the errors a user sees.

Expected values come from ../shared/design.md §7 (B2's responses and cases, written out
here), from a physical law (case 3's shaking force and moment are inertial, so at a
constant crank speed they scale as omega^2: 4 x at 600 rpm against 300), and from the
problem's own definition (1 at the original design).
"""

import numpy as np
import pytest

import fourbar
from fourbar.experiments.cases import CaseProblem, case_indices, case_names, case_problem
from fourbar.io import UsageError
from fourbar.mechanism import builtin

# ../shared/design.md §7: B2's 11 responses and its three cases
B2_RESPONSES = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N", "M1", "F_shx", "F_shy", "M_sh")
B2_CASES = {1: B2_RESPONSES[:7], 2: B2_RESPONSES[:8], 3: ("F_shx", "F_shy", "M_sh")}


@pytest.mark.parametrize("case", [1, 2, 3])
def test_slider_crank_case_names_and_their_positions(case):
    assert case_names(case, "slider-crank") == B2_CASES[case]
    assert case_indices(case, "slider-crank").tolist() == [B2_RESPONSES.index(n) for n in B2_CASES[case]]
    assert case_indices(3, "slider-crank").tolist() == [8, 9, 10]  # the last three of 11, not B1's 9..11


def test_slider_crank_problem_is_b2s_case_normalised_by_its_original():
    p = fourbar.problem(1, linkage="slider-crank")
    assert p.objective_names == B2_CASES[1] and p.indices.tolist() == list(range(7))
    assert p.bounds.shape == (12, 2) and p.mechanism.name == "B2" and p.mechanism.bounds_name == "b2"
    assert p(p.original_design).tolist() == [1.0] * 7
    # the problem's scale is the slider-crank's own F_j of B2 (not the four-bar's function)
    F0 = fourbar.registry.get("slider-crank").objectives(p.original_design, **p.grid)
    np.testing.assert_array_equal(p.original_objectives, F0)
    x = p.original_design.copy()
    x[9] *= 1.5  # J2 half as large again: another design, other reactions
    np.testing.assert_allclose(
        p(x), fourbar.registry.get("slider-crank").objectives(x, **p.grid)[:7] / F0[:7], rtol=1e-12
    )
    assert not np.allclose(p(x), 1.0)


def test_case3_objectives_scale_as_the_crank_speed_squared():
    slow, fast = fourbar.problem(3), fourbar.problem(3, rpm=600)
    np.testing.assert_allclose(
        fast.original_objectives[fast.indices], 4 * slow.original_objectives[slow.indices], rtol=1e-9
    )
    assert fast(fast.original_design).tolist() == [1.0, 1.0, 1.0]  # normalised at its own speed
    x = slow.original_design.copy()
    x[8] *= 1.2  # m2 20 % heavier
    np.testing.assert_allclose(fast(x), slow(x), rtol=1e-9)  # both F_j and F_j(original) scale by 4
    sc_slow = fourbar.problem(3, linkage="slider-crank")
    sc_fast = fourbar.problem(3, linkage="slider-crank", rpm=750)  # B2 runs at 1500 rpm: half the speed
    np.testing.assert_allclose(sc_fast.scale, sc_slow.scale / 4, rtol=1e-9)
    assert sc_fast(sc_fast.original_design).tolist() == [1.0, 1.0, 1.0]


def test_case_problem_is_multi_objective_unless_asked():
    mech = builtin("b1")
    assert CaseProblem(mech, 3).n_obj == 3 and not CaseProblem(mech, 3).balanced
    assert case_problem(mech, 3).n_obj == 3
    balanced = case_problem(mech, 3, balanced=True)
    assert balanced.n_obj == 1 and balanced.balanced
    x = mech.original.copy()
    x[8] *= 1.2
    out = balanced.evaluate_outputs(np.array([mech.original, x]))
    V = CaseProblem(mech, 3).evaluate(np.array([mech.original, x]))
    # the archive keeps the case's vector ("objectives"), F is its largest entry
    np.testing.assert_array_equal(out["objectives"], V)
    np.testing.assert_array_equal(out["F"][:, 0], V.max(axis=1))


def test_an_original_with_a_zero_objective_is_refused(monkeypatch):
    monkeypatch.setattr(CaseProblem, "_objectives", lambda self, X, **grid: np.array([1.0] * 9 + [0.0, 1.0, 1.0]))
    with pytest.raises(
        UsageError, match=r"^B1: the original design has a zero objective in case 3; nothing to reduce$"
    ):
        CaseProblem(builtin("b1"), 3)
    assert CaseProblem(builtin("b1"), 2).scale.tolist() == [1.0] * 9  # case 2 does not read F_shx


def test_problem_of_a_mechanism_file_and_the_linkage_it_says(tmp_path):
    from fourbar.io import mechanism_toml

    b2 = builtin("b2", "slider-crank")
    path = tmp_path / "mine.toml"
    path.write_text(mechanism_toml(b2.original, b2.bounds, b2.rpm, None, "B2 as a file", "slider-crank"))
    p = fourbar.problem(3, mechanism=path)
    assert p.mechanism.linkage == "slider-crank" and p.objective_names == B2_CASES[3]
    np.testing.assert_array_equal(p.original_design, b2.original)
    assert fourbar.problem(3, mechanism=path, linkage="slider-crank").mechanism.linkage == "slider-crank"
    assert fourbar.problem(3, mechanism=builtin("b1"), linkage="four-bar").mechanism.name == "B1"
    with pytest.raises(UsageError, match=rf"^{p.mechanism.name} is a slider-crank, not a four-bar$"):
        fourbar.problem(3, mechanism=path, linkage="four-bar")
    with pytest.raises(UsageError, match=r"^B1 is a four-bar, not a slider-crank$"):
        fourbar.problem(3, mechanism=builtin("b1"), linkage="slider-crank")
    # other bounds for a slider-crank file: the slider-crank's bounds "b2", by name
    q = fourbar.problem(3, mechanism=builtin("b2", "slider-crank"), bounds="b2")
    assert q.mechanism.bounds_name == "b2" and q.bounds.shape == (12, 2)


@pytest.mark.parametrize("rpm", ["300", True, [300.0]])
def test_problem_refuses_an_rpm_that_is_not_a_number(rpm):
    with pytest.raises(TypeError, match=r"^rpm must be a number, got "):
        fourbar.problem(3, rpm=rpm)
