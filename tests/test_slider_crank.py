"""The slider-crank (benchmark B2) against sources independent of derive/: the
Newton-Euler oracle tests/reference/slider_crank_newton_euler.py, the frame's
balance of forces and moments, the power balance and a closed form of the slider's
inertia force."""

import math

import numpy as np
import pytest

import fourbar
from fourbar.linkages.slider_crank import evaluate as sc
from tests.helpers import amplitude_error
from tests.reference import slider_crank_newton_euler as ne

G = 9.81
OMEGA = sc.RPM * 2 * math.pi / 60


def random_b2(rng, n):
    """n designs drawn uniformly from the bounds B2, shape (n, 12)."""
    lo, hi = sc.BOUNDS["b2"].T
    return lo + (hi - lo) * rng.random((n, 12))


def test_b2_is_the_brief_design_and_its_bounds():
    assert sc.DESIGN_VARIABLES == tuple("L1 L2 e alpha1 alpha2 m1 m2 m3 J1 J2 d1 d2".split())
    assert sc.RESPONSES == ne.RESPONSES
    np.testing.assert_array_equal(sc.ORIGINAL, ne.B2)
    lo, hi = sc.BOUNDS["b2"].T
    assert lo[7] == hi[7] == 0.5  # the piston is given
    assert (lo[2], hi[2]) == (-0.005, 0.005)
    np.testing.assert_allclose(hi[10:], [0.06, 0.24])


def test_objectives_agree_with_newton_euler_on_random_b2_designs():
    X = np.vstack([sc.ORIGINAL, random_b2(np.random.default_rng(15), 24)])
    F = fourbar.objectives(X, linkage="slider-crank")
    want = np.array([ne.objectives(x) for x in X])
    assert F.shape == (25, 11)
    np.testing.assert_allclose(F, want, rtol=1e-9, atol=0)


def test_time_series_agree_with_newton_euler():
    for x in random_b2(np.random.default_rng(3), 5):
        r = fourbar.responses(x, linkage="slider-crank")
        ref = ne.responses(x)
        for name in ne.RESPONSES:
            assert amplitude_error(r[name], ref[name]) < 1e-10, name
        np.testing.assert_allclose(r["xB"], ref["xB"], rtol=1e-12)


def test_the_frame_balances_the_shaking_loads():
    """Ground on crank at O1 plus guide on slider = -(F_sh) + the weight; the moment
    about O1 of the motor, the guide and gravity = -M_sh."""
    for x in random_b2(np.random.default_rng(7), 4):
        r = fourbar.responses(x, linkage="slider-crank")
        m1, m2, m3 = x[5:8]
        k = ne.kinematics(x, r["theta1"], OMEGA)
        np.testing.assert_allclose(r["X_O1"], -r["F_shx"], rtol=0, atol=1e-9 * np.abs(r["X_O1"]).max())
        fy = r["Y_O1"] + r["N"]
        np.testing.assert_allclose(fy, -r["F_shy"] + (m1 + m2 + m3) * G, rtol=0, atol=1e-9 * np.abs(fy).max())
        gravity = -G * (m1 * k["C1"][0][0] + m2 * k["C2"][0][0] + m3 * r["xB"])
        moment = r["M1"] + r["xB"] * r["N"] + gravity
        np.testing.assert_allclose(moment, -r["M_sh"], rtol=0, atol=1e-9 * np.abs(r["M1"]).max())


def test_power_balance():
    """M1 omega = d(T + V)/dt, the derivative by a 5-point stencil of the oracle's energy."""
    h = 1e-6
    for x in random_b2(np.random.default_rng(11), 3):
        r = fourbar.responses(x, linkage="slider-crank")
        th = r["theta1"]
        E = [ne.energy(x, th + k * OMEGA * h, OMEGA) for k in (-2, -1, 1, 2)]
        dE = (E[0] - 8 * E[1] + 8 * E[2] - E[3]) / (12 * h)
        power = r["M1"] * OMEGA
        assert np.max(np.abs(power - dE)) < 1e-6 * np.max(np.abs(power))


def test_slider_share_of_f_shx_is_minus_m3_xb_ddot_with_its_first_harmonic():
    """The regressor's constant term of F_shx is -m3 x_B'' (closed form, e = 0), and
    its first harmonic is exactly m3 L1 omega^2 cos theta1: the square root in x_B
    holds only even harmonics, and bin 1 of a 200-point DFT aliases odd ones only."""
    x = sc.ORIGINAL
    L1, L2, m3 = x[0], x[1], x[7]
    Y, y0 = sc.regressor(x[:3], m3)
    r = fourbar.responses(x, linkage="slider-crank")
    th = r["theta1"]
    # x_B = L1 cos th + sqrt(L2^2 - L1^2 sin^2 th), twice differentiated by hand
    s, c = np.sin(th), np.cos(th)
    R = np.sqrt(L2**2 - L1**2 * s**2)
    xdd = OMEGA**2 * (-L1 * c - L1**2 * (c**2 - s**2) / R - L1**4 * s**2 * c**2 / R**3)
    fx = sc.RESPONSES.index("F_shx")
    np.testing.assert_allclose(y0[fx], -m3 * xdd, rtol=0, atol=1e-11 * m3 * L1 * OMEGA**2)
    coeff = 2 * np.fft.rfft(y0[fx][:-1])[1] / 200
    assert abs(coeff.real - m3 * L1 * OMEGA**2) < 1e-10 * m3 * L1 * OMEGA**2
    assert abs(coeff.imag) < 1e-10 * m3 * L1 * OMEGA**2


def test_regressor_reproduces_the_oracle():
    """Y phi + y0 (phi of the crank and rod, y0 the slider's part) = the oracle."""
    for x in random_b2(np.random.default_rng(5), 3):
        Y, y0 = sc.regressor(x[:3], x[7])
        f = Y @ sc.inertial_parameters(x) + y0
        ref = ne.responses(x)
        for j, name in enumerate(ne.RESPONSES):
            assert amplitude_error(f[j], ref[name]) < 1e-10, name


def test_a_rod_too_short_for_the_guide_is_infeasible():
    x = sc.ORIGINAL.copy()
    x[1] = x[0] + 0.004
    x[2] = 0.005  # L2 < L1 + |e|
    assert np.all(np.isinf(fourbar.objectives(x, linkage="slider-crank")))
    with pytest.raises(fourbar.InfeasibleDesign, match="cannot reach the guide"):
        fourbar.responses(x, linkage="slider-crank")
    with pytest.raises(ValueError, match="linkage must be one of"):
        fourbar.objectives(x, linkage="slider")


def test_counterweights_on_crank_and_rod_can_cancel_the_shaking_force():
    """Full force balance (closed form): the rod's mass centre beyond A with
    m2 d2 = m3 L2 puts the rod and slider's mass centre at A; the crank's with
    m1 d1 = (m2 + m3) L1 puts the whole mass centre at O1, so F_sh = 0 at every
    instant, while the shaking moment grows."""
    x = sc.ORIGINAL.copy()
    L1, L2, m2, m3 = x[0], x[1], x[6], x[7]
    x[3] = x[4] = math.pi  # alpha1, alpha2: beyond O1, beyond A
    x[11] = m3 * L2 / m2  # d2
    x[10] = 0.05  # d1
    x[5] = (m2 + m3) * L1 / x[10]  # m1
    F, F0 = fourbar.objectives(x, linkage="slider-crank"), fourbar.objectives(sc.ORIGINAL, linkage="slider-crank")
    i = sc.RESPONSES.index
    assert F[i("F_shx")] < 1e-12 * F0[i("F_shx")] and F[i("F_shy")] < 1e-12 * F0[i("F_shx")]
    assert F[i("M_sh")] > 10 * F0[i("M_sh")]


def test_the_crank_enters_no_shaking_moment_at_constant_speed():
    """Its mass centre accelerates towards O1 (centripetal), so r x m a = 0, and
    J1 theta1'' = 0: the regressor's M_sh row has zero crank columns."""
    Y, _ = sc.regressor(sc.ORIGINAL[:3], sc.ORIGINAL[7])
    assert np.all(Y[sc.RESPONSES.index("M_sh"), :, :4] == 0)
    assert np.any(Y[sc.RESPONSES.index("M_sh"), :, 4:] != 0)


def test_a_linkage_object_selects_the_slider_crank():
    link = fourbar.registry.get("slider-crank")
    assert isinstance(link, fourbar.LinkageModel) and link.cases[1] == ne.RESPONSES[:7]
    np.testing.assert_allclose(fourbar.objectives(link.original, linkage=link), ne.objectives(ne.B2), rtol=1e-9)


def test_loads_agree_with_kanes_method_with_auxiliary_speeds():
    """sympy.physics.mechanics' KanesMethod with u_auxiliary (tests/reference/
    slider_crank_kane.py), at states from the Newton-Euler oracle's kinematics."""
    from tests.reference import slider_crank_kane as kane

    for x in random_b2(np.random.default_rng(21), 3):
        r = fourbar.responses(x, linkage="slider-crank")
        k = ne.kinematics(x, r["theta1"], OMEGA)
        for i in range(0, 201, 20):
            s = (
                k["th1"][i],
                k["th2"][i],
                k["B"][0][0][i],
                OMEGA,
                k["dth2"][i],
                k["B"][1][0][i],
                0.0,
                k["ddth2"][i],
                k["B"][2][0][i],
            )
            want = kane.evaluate(x, s)
            scale = max(abs(v) for v in want.values())
            for name, v in want.items():
                assert abs(r[name][i] - v) < 1e-9 * scale, name
