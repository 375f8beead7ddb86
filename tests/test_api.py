"""The evaluation API's contract: names, shapes, input checks, inf (never NaN)."""

import subprocess
import sys

import numpy as np
import pytest

import fourbar
from fourbar import benchmark


def test_names_in_the_briefs_order():
    assert fourbar.DESIGN_VARIABLES == (
        "L1",
        "L2",
        "L3",
        "L4",
        "alpha1",
        "alpha2",
        "alpha3",
        "m1",
        "m2",
        "m3",
        "J1",
        "J2",
        "J3",
        "d1",
        "d2",
        "d3",
    )
    assert fourbar.RESPONSES == (
        "X_O1",
        "Y_O1",
        "X_O2",
        "Y_O2",
        "X_O3",
        "Y_O3",
        "X_O4",
        "Y_O4",
        "M1",
        "F_shx",
        "F_shy",
        "M_sh",
    )


def test_benchmark_b1_is_uniform_steel_bars():
    x = dict(zip(fourbar.DESIGN_VARIABLES, benchmark.ORIGINAL))
    for p in (1, 2, 3):
        L = x[f"L{p}"]
        assert x[f"m{p}"] == pytest.approx(7850 * 0.025 * 0.010 * L)
        assert x[f"J{p}"] == pytest.approx(x[f"m{p}"] * L**2 / 12, rel=1e-5)
        assert x[f"d{p}"] == pytest.approx(L / 2)
    lo, hi = benchmark.BOUNDS["b1"].T
    assert np.all(lo <= benchmark.ORIGINAL) and np.all(benchmark.ORIGINAL <= hi)
    assert lo[0] == pytest.approx(0.09) and hi[13] == pytest.approx(0.12)
    wlo, whi = benchmark.BOUNDS["b1-wide"].T
    assert np.all(wlo <= lo) and np.all(hi <= whi)


def test_responses_keys_shapes_and_mapping_input():
    s = fourbar.responses(benchmark.original())
    for k in ("t", "theta1", "theta2", "theta3", *fourbar.RESPONSES):
        assert s[k].shape == (201,)
    assert s["t"][-1] == pytest.approx(0.2) and s["t"][1] == pytest.approx(0.001)
    assert s["theta1"][-1] == pytest.approx(2 * np.pi)
    s2 = fourbar.responses(list(benchmark.ORIGINAL))
    assert all(np.array_equal(s[k], s2[k]) for k in s)


def test_objective_is_papers_eq_51():
    s = fourbar.responses(benchmark.ORIGINAL)
    F = fourbar.objectives(benchmark.ORIGINAL)
    want = [np.sqrt(np.sum(s[r] ** 2)) / 200 for r in fourbar.RESPONSES]
    np.testing.assert_allclose(F, want, rtol=1e-13)


@pytest.mark.parametrize(
    "bad, error, match",
    [
        ({"L1": 0.1}, ValueError, "missing design variable"),
        ({**benchmark.original(), "L5": 1.0}, ValueError, "unknown design variable"),
        ({**benchmark.original(), "m2": "heavy"}, TypeError, "m2 must be a real number"),
        ([1.0] * 15, ValueError, r"\(16,\)"),
    ],
)
def test_malformed_designs_are_value_or_type_errors_not_infeasible(bad, error, match):
    # a programming error must not be swallowed by `except InfeasibleDesign`
    for call in (fourbar.responses, fourbar.objectives):
        with pytest.raises(error, match=match) as info:
            call(bad)
        assert not isinstance(info.value, fourbar.InfeasibleDesign)


@pytest.mark.parametrize(
    "bad, match",
    [
        ({**benchmark.original(), "J1": float("nan")}, "J1 = nan is not a finite"),
        ({**benchmark.original(), "m1": -1.0}, "m1 = -1.0 kg must be positive"),
        ({**benchmark.original(), "L2": 0.0}, "L2 = 0.0 m must be positive"),
        ({**benchmark.original(), "d3": -0.1}, "d3 = -0.1 m must be non-negative"),
        ({**benchmark.original(), "L1": 0.3}, "cannot be assembled over a whole revolution: at theta1 = 0 deg"),
    ],
)
def test_bad_designs_raise_with_reason(bad, match):
    with pytest.raises(fourbar.InfeasibleDesign, match=match):
        fourbar.responses(bad)
    assert issubclass(fourbar.InfeasibleDesign, ValueError)


def test_objectives_inf_rows_never_nan():
    X = np.tile(benchmark.ORIGINAL, (6, 1))
    X[1, 0] = 0.3  # cannot be assembled
    X[2, 8] = np.nan  # NaN mass
    X[3, 11] = -1.0  # negative inertia
    X[4, 5] = np.inf
    with pytest.warns(fourbar.errors.InputWarning, match="2 of 6 designs have NaN or infinite entries"):
        F = fourbar.objectives(X)
    assert not np.isnan(F).any()
    assert np.all(np.isinf(F[1:5])) and np.all(np.isfinite(F[[0, 5]]))
    assert np.array_equal(F[0], F[5])


def test_objectives_rejects_bad_shapes():
    with pytest.raises(ValueError, match=r"shape \(n, 16\)"):
        fourbar.objectives(np.zeros((3, 15)))


def test_same_input_same_bits():
    rng = np.random.default_rng(0)
    from tests.helpers import random_designs

    X = random_designs(rng, 500, "b1-wide")
    assert np.array_equal(fourbar.objectives(X), fourbar.objectives(X.copy()), equal_nan=True)


def test_import_does_not_load_sympy():
    code = "import sys, fourbar; fourbar.objectives(fourbar.benchmark.ORIGINAL); print('sympy' in sys.modules)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert r.stdout.strip() == "False", r.stderr


def test_objectives_and_responses_accept_the_same_designs():
    x = benchmark.ORIGINAL
    want = fourbar.objectives(x)
    s = fourbar.responses(x)
    ref = [np.sqrt(np.sum(s[r] ** 2)) / 200 for r in fourbar.RESPONSES]  # eq. (51) from the series
    for same in (benchmark.original(), list(x), tuple(x), x[None, :].tolist()):
        np.testing.assert_array_equal(np.reshape(fourbar.objectives(same), -1), want)
    np.testing.assert_allclose(want, ref, rtol=1e-13)
    F2 = fourbar.objectives([benchmark.original(), benchmark.original()])  # a sequence of mappings
    assert F2.shape == (2, 12) and np.array_equal(F2[1], want)
    assert fourbar.objectives(np.ones((0, 16))).shape == (0, 12)


@pytest.mark.parametrize(
    "bad, error, match",
    [
        ([None] * 16, TypeError, "L1 must be a real number, got None"),
        (np.ones(16, dtype=bool), TypeError, "booleans are not designs"),
        (np.ones((2, 16), dtype=complex), TypeError, "real numbers"),
        ([["0.1"] * 16], TypeError, "real numbers"),
        ([[1.0] * 16, [1.0] * 15], ValueError, r"shape \(n, 16\) or \(16,\)"),
        (np.zeros((2, 3, 16)), ValueError, r"got \(2, 3, 16\)"),
        (np.zeros(15), ValueError, r"shape \(n, 16\) or \(16,\), got \(15,\)"),
        (3.0, TypeError, "array of shape"),
    ],
)
def test_objectives_refuses_what_is_not_a_design(bad, error, match):
    with pytest.raises(error, match=match):
        fourbar.objectives(bad)


def test_import_fourbar_loads_no_heavy_library_until_a_name_is_used():
    # issue 27's start-up: the public names load on first use (fourbar/__init__.py, PEP 562)
    import subprocess
    import sys

    heavy = ("numba", "numpy", "scipy", "cvxpy", "matplotlib", "dask", "pymoo", "fourbar.generated.kernels")
    code = "\n".join(
        [
            "import sys, fourbar",
            f"print([m for m in {heavy!r} if m in sys.modules])",
            "print(set(fourbar.__all__) <= set(dir(fourbar)))",
            "fourbar.DESIGN_VARIABLES",
            "print('numba' in sys.modules)",
        ]
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
    assert out == ["[]", "True", "True"]  # nothing heavy; every public name listed; the kernels on use


def test_a_problem_of_one_design_has_the_shape_of_objectives_and_names_its_value():
    # issue 26: p(x) on one design is (n_obj,) like fourbar.objectives(x) is (12,); a
    # population stays (n, n_obj); the balanced value is the largest of the named ratios
    p, pb = fourbar.problem(3), fourbar.problem(3, balanced=True)
    x = fourbar.benchmark.ORIGINAL * np.r_[np.ones(7), 1.2, np.ones(8)]  # m1 1.2 x: another design
    F = fourbar.objectives(x)[[9, 10, 11]] / fourbar.objectives(fourbar.benchmark.ORIGINAL)[[9, 10, 11]]
    assert p(x).shape == (3,) and p(x[None, :]).shape == (1, 3)
    np.testing.assert_allclose(p(x), F, rtol=1e-12)
    assert pb(x).shape == (1,) and pb(x)[0] == pytest.approx(F.max(), rel=1e-12)
    assert pb.objective_names == ("F_shx", "F_shy", "M_sh") and pb.n_obj == 1


def test_a_named_box_in_capitals_is_the_box():
    # issue 26: bounds="B1" said "file not found: B1"
    np.testing.assert_array_equal(fourbar.problem(3, bounds="B1").lower, fourbar.problem(3, bounds="b1").lower)


def test_fourbar_help_loads_no_heavy_library():
    # issue 27's start-up: `fourbar --help` builds the command names alone; each command's
    # arguments (and the modules their choices and defaults come from) only when it runs
    import subprocess
    import sys

    heavy = ("numba", "numpy", "scipy", "cvxpy", "matplotlib", "dask", "pymoo", "fourbar.generated.kernels")
    code = "\n".join(
        [
            "import contextlib, io, sys",
            "from fourbar.cli import main",
            "with contextlib.redirect_stdout(io.StringIO()) as out:",
            "    try:",
            "        code = main(['--help'])",
            "    except SystemExit as e:  # argparse's help exits 0",
            "        code = e.code",
            f"print(code, [m for m in {heavy!r} if m in sys.modules])",
            "print(all(c in out.getvalue() for c in ('simulate', 'draw', 'optimize', 'reproduce', 'study')))",
        ]
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.splitlines() == ["0 []", "True"], done.stdout + done.stderr


def test_a_design_with_a_nan_entry_is_inf_and_said(recwarn):
    # issue 26: a NaN entry became a row of inf silently
    from fourbar.errors import InputWarning

    X = np.array([fourbar.benchmark.ORIGINAL] * 4)
    X[1, 2] = np.nan
    X[3, 9] = np.inf
    with pytest.warns(InputWarning, match=r"2 of 4 designs have NaN or infinite entries \(the first, row 1: L3\)"):
        F = fourbar.objectives(X)
    assert np.all(np.isinf(F[[1, 3]])) and np.all(np.isfinite(F[[0, 2]]))
    fourbar.objectives(X[[0, 2]])  # finite designs: no warning
    assert not [w for w in recwarn if issubclass(w.category, InputWarning)]
