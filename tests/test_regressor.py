"""The regressor form (fourbar.regressor, derive/regressor.py) against independent sources.

Expected values: the response kernels (fourbar.responses), the Newton-Euler oracle of
tests/reference/, central differences for the length derivatives, the inertia of a
uniform bar about its end (m L^2 / 3), and a symbolic proof that the derived responses
equal Y phi.
"""

import numpy as np
import pytest
import sympy as sp

import fourbar
from derive.linkages import fourbar as linkage
from derive.symbols import RESPONSES, alpha1, alpha2, alpha3
from tests.helpers import amplitude_error, random_designs
from tests.reference import newton_euler

GRIDS = [dict(), dict(rpm=600.0, g=0.0), dict(rpm=90.0, g=1.62), dict(rpm=300.0, samples=57, duration=0.05)]


def test_public_names():
    assert fourbar.INERTIAL_PARAMETERS == ("m1", "u1", "v1", "I1", "m2", "u2", "v2", "I2", "m3", "u3", "v3", "I3")
    from fourbar.generated import regressor as generated

    assert generated.RESPONSES == fourbar.RESPONSES


def test_inertial_parameters_of_uniform_bars():
    """B1's links are uniform bars with the mass centre at mid-length on the link
    line: u = m L/2, v = 0, and the inertia about the end is m L^2 / 3."""
    x = fourbar.benchmark.ORIGINAL
    phi = fourbar.inertial_parameters(x)
    L, m = x[:3], x[7:10]
    np.testing.assert_allclose(phi[0::4], m, rtol=1e-15)
    np.testing.assert_allclose(phi[1::4], m * L / 2, rtol=1e-15)
    np.testing.assert_array_equal(phi[2::4], 0.0)
    np.testing.assert_allclose(phi[3::4], m * L**2 / 3, rtol=1e-5)  # J in B1 has 7 digits
    X = np.array([x, x])
    X[1, 4] = np.pi / 2  # alpha1 = 90 deg: the first moment turns into v1
    both = fourbar.inertial_parameters(X)
    assert both.shape == (2, 12)
    np.testing.assert_array_equal(both[0], phi)
    np.testing.assert_allclose(both[1, 1:3], [0.0, m[0] * L[0] / 2], atol=1e-17)
    with pytest.raises(ValueError, match="shape"):
        fourbar.inertial_parameters(x[:15])


@pytest.mark.parametrize("grid", GRIDS)
def test_regressor_times_phi_equals_kernel_responses(grid):
    rng = np.random.default_rng(101)
    for x in random_designs(rng, 5):
        Y = fourbar.regressor(x[:4], **grid)
        phi = fourbar.inertial_parameters(x)
        r = fourbar.responses(x, **grid)
        assert Y.shape == (12, r["t"].size, 12)
        have = np.array([Y[k] @ phi for k in range(12)])
        want = np.array([r[name] for name in fourbar.RESPONSES])
        assert amplitude_error(have, want).max() < 1e-12


@pytest.mark.parametrize("grid", GRIDS[:3])
def test_regressor_times_phi_equals_newton_euler(grid):
    rng = np.random.default_rng(202)
    worst = 0.0
    for x in random_designs(rng, 6):
        Y = fourbar.regressor(x[:4], **grid)
        have = np.array([Y[k] @ fourbar.inertial_parameters(x) for k in range(12)])
        ref = newton_euler.responses(x, **grid)
        want = np.array([ref[name] for name in newton_euler.RESPONSES])
        worst = max(worst, amplitude_error(have, want).max())
    assert worst < 1e-12


def test_length_derivatives_equal_central_differences():
    rng = np.random.default_rng(303)
    h = 1e-5  # m: truncation (h^2) and rounding (eps / h) errors both near 1e-10
    for x in random_designs(rng, 4):
        L = x[:4]
        Y, dY = fourbar.regressor(L, derivatives=True, rpm=450.0)
        assert dY.shape == (4, 12, 201, 12)
        np.testing.assert_allclose(Y, fourbar.regressor(L, rpm=450.0), rtol=0, atol=1e-12 * np.abs(Y).max())
        for k in range(4):
            step = np.zeros(4)
            step[k] = h
            central = (fourbar.regressor(L + step, rpm=450.0) - fourbar.regressor(L - step, rpm=450.0)) / (2 * h)
            # per response: relative to the largest derivative of that response
            scale = np.abs(dY[k]).max(axis=(1, 2), keepdims=True)
            assert scale.max() > 0
            error = np.abs(dY[k] - central) / np.where(scale > 0, scale, 1.0)
            assert error.max() < 1e-7, (k, error.max(axis=(1, 2)))


def test_bad_lengths():
    with pytest.raises(ValueError, match="shape"):
        fourbar.regressor([0.1, 0.4, 0.3])
    with pytest.raises(fourbar.InfeasibleDesign, match="L2 = -0.4 m must be"):
        fourbar.regressor([0.1, -0.4, 0.3, 0.35])
    with pytest.raises(fourbar.InfeasibleDesign, match="L4 = nan"):
        fourbar.regressor([0.1, 0.4, 0.3, np.nan])
    # |O2O4| = 0.4 m at theta1 = 0, beyond L2 + L3 = 0.2 m
    with pytest.raises(fourbar.InfeasibleDesign, match="cannot be assembled at t = 0 s"):
        fourbar.regressor([0.1, 0.1, 0.1, 0.5], derivatives=True)
    # assembles at theta1 = 0, not at 36 deg
    with pytest.raises(fourbar.InfeasibleDesign, match=r"at t = 0.02 s \(theta1 = 36.00 deg\)"):
        fourbar.regressor([0.3, 0.1, 0.1, 0.35])


# --- symbolic proof that the derived responses are Y phi --------------------------------


def _circle_normal_form(poly_expr, c, s):
    """The remainder of a polynomial modulo c^2 + s^2 - 1 (even powers of s replaced)."""
    P = sp.Poly(poly_expr, s)
    return sp.expand(sum(coef * s ** (k % 2) * (1 - c**2) ** (k // 2) for (k,), coef in P.terms()))


@pytest.fixture(scope="module")
def symbolic_regressor(derivation):
    from derive import regressor

    return regressor.regressor(derivation, linkage)


_FAST = ("X_O2", "F_shx", "F_shy")


@pytest.mark.parametrize("response", [r if r in _FAST else pytest.param(r, marks=pytest.mark.slow) for r in RESPONSES])
def test_responses_are_Y_phi_symbolically(derivation, symbolic_regressor, response):
    """response(design) - Y . phi(design) is zero as a rational function of the
    design variables and of cos/sin of the angles, modulo cos^2 + sin^2 = 1."""
    from derive.regressor import inertial, inertial_of_design

    INERTIAL, INERTIAL_OF_DESIGN = inertial(linkage), inertial_of_design(linkage)

    row = symbolic_regressor[response]
    kinematic = set(linkage.TRIG.values())
    allowed = kinematic | set(sp.symbols("L1 L2 L3 L4 g", positive=True))
    allowed |= {s for s in derivation.responses[response].free_symbols if s.name[:2] in ("dt", "dd")}  # the rates
    assert set().union(*(e.free_symbols for e in row)) <= allowed  # Y: no mass distribution
    assert any(e != 0 for e in row)
    linear = sum(e * INERTIAL_OF_DESIGN[p] for e, p in zip(row, INERTIAL))
    residual = derivation.responses[response] - linear
    alpha_trig = {}
    for a, name in ((alpha1, "1"), (alpha2, "2"), (alpha3, "3")):
        alpha_trig[sp.cos(a)] = sp.Symbol("ca" + name)
        alpha_trig[sp.sin(a)] = sp.Symbol("sa" + name)
    residual = sp.expand(sp.expand_trig(residual)).subs(linkage.TRIG).subs(alpha_trig)
    numerator = sp.expand(sp.numer(sp.together(residual)))
    pairs = [(linkage.c1, linkage.s1), (linkage.c2, linkage.s2), (linkage.c3, linkage.s3)]
    pairs += [(sp.Symbol("ca" + n), sp.Symbol("sa" + n)) for n in "123"]
    for c, s in pairs:
        numerator = _circle_normal_form(numerator, c, s)
    assert numerator == 0
