"""Cross-checks of the two independent reference implementations.

``tests/reference/newton_euler.py`` (NumPy, free-body diagrams) and
``tests/reference/mechanics_kane.py`` (sympy.physics.mechanics, Kane's method
with auxiliary speeds) share no code; agreement between them to ~1e-10
relative is evidence that both are right, and they then serve as oracles for
the library.
"""

import math

import numpy as np
import pytest

try:
    from tests.reference import mechanics_kane as mk
    from tests.reference import newton_euler as ne
except ImportError:  # tests/ itself on sys.path (pytest rootdir-less mode)
    from reference import mechanics_kane as mk
    from reference import newton_euler as ne

G = 9.81
RTOL = 1e-10
B1 = ne.B1


def random_design(rng):
    """A design in the B1 bounds box (fourbar.benchmark.BOUNDS["b1"]), shape (16,)."""
    x = B1.copy()
    x[0:4] = B1[0:4] * rng.uniform(0.9, 1.1, 4)
    x[4:7] = rng.uniform(-math.pi, math.pi, 3)
    x[7:13] = B1[7:13] * rng.uniform(0.5, 2.5, 6)
    x[13:16] = rng.uniform(0.0, 1.2, 3) * B1[0:3]
    return x


def states(k):
    """Stack a kinematics dict into (th, dth, ddth), each shape (3, n)."""
    return tuple(np.array([k[f"{pre}theta{i}"] for i in (1, 2, 3)]) for pre in ("", "d", "dd"))


def kane_matrix(x, th, dth, ddth, g=G):
    """Kane responses at each column of the states, shape (12, n)."""
    return np.array(
        [[mk.evaluate(x, th[:, i], dth[:, i], ddth[:, i], g=g)[r] for i in range(th.shape[1])] for r in ne.RESPONSES]
    )


def relative_error(a, b):
    """Max over samples of |a - b| / amplitude of b over the samples, (12,)."""
    amp = np.max(np.abs(b), axis=1)
    amp = np.where(amp > 0, amp, 1.0)
    return np.max(np.abs(a - b), axis=1) / amp


# ---------------------------------------------------------------- kinematics


def test_loop_closure_residuals_vanish():
    rng = np.random.default_rng(1)
    for _ in range(10):
        x = random_design(rng)
        t1 = np.linspace(0.0, 2 * np.pi, 361)
        k = ne.kinematics(x, t1, 10 * np.pi)
        r = ne.loop_residual(x, k["theta1"], k["theta2"], k["theta3"])
        assert np.max(np.abs(r)) < 1e-14 * x[:4].sum()


def test_rates_match_finite_differences():
    # theta(t) = theta1(t) along a motion with constant crank acceleration:
    # central differences of the positions must reproduce the solved rates.
    x = random_design(np.random.default_rng(2))
    w0, e = 7.0, 3.0
    t = np.linspace(0.0, 0.5, 11)

    def at(tt):
        return ne.kinematics(x, w0 * tt + 0.5 * e * tt**2, w0 + e * tt, e)

    k0 = at(t)
    hv, ha = 1e-6, 1e-4  # balance truncation against rounding
    kp, km = at(t + hv), at(t - hv)
    Kp, Km = at(t + ha), at(t - ha)
    for i in (2, 3):
        th = f"theta{i}"
        fd_v = (kp[th] - km[th]) / (2 * hv)
        fd_a = (Kp[th] - 2 * k0[th] + Km[th]) / ha**2
        np.testing.assert_allclose(fd_v, k0[f"dtheta{i}"], rtol=1e-7, atol=1e-7)
        np.testing.assert_allclose(fd_a, k0[f"ddtheta{i}"], rtol=1e-5, atol=1e-3)


def test_assembly_branch_is_left_of_O2_O4():
    t1 = np.linspace(0.0, 2 * np.pi, 73)
    k = ne.kinematics(B1, t1, 1.0)
    L1, L2, L3, L4 = B1[:4]
    o2 = np.array([L1 * np.cos(t1), L1 * np.sin(t1)])
    o3 = o2 + L2 * np.array([np.cos(k["theta2"]), np.sin(k["theta2"])])
    o4 = np.array([L4, 0.0])[:, None]
    c = (o4 - o2)[0] * (o3 - o2)[1] - (o4 - o2)[1] * (o3 - o2)[0]
    assert np.all(c > 0)
    assert o3[1, 0] > 0  # y_O3 > 0 at theta1 = 0


def test_unassemblable_design_raises():
    x = B1.copy()
    x[0] = 0.5  # crank longer than the rest allows
    with pytest.raises(ValueError, match="cannot be assembled"):
        ne.kinematics(x, np.linspace(0, 2 * np.pi, 50), 1.0)
    with pytest.raises(ValueError):
        ne.responses(x)


# ------------------------------------------------------------------- statics


def static_parallelogram():
    """Parallelogram at theta1 = 90 deg: hand statics (see the test)."""
    L, b = 0.2, 0.5
    m1, m2, m3 = 0.3, 1.1, 0.7
    d1, d2, d3 = 0.07, 0.18, 0.12
    x = np.array([L, b, L, b, math.pi / 2, 0.0, 0.0, m1, m2, m3, 1e-3, 2e-2, 3e-3, d1, d2, d3])
    return x, (L, b, m1, m2, m3, d1, d2, d3)


def test_static_case_matches_hand_statics():
    """omega = 0: crank and rocker vertical, coupler horizontal.

    The rocker's weight acts along its line through O4, so the force it
    transmits at O3 is vertical; the coupler's moment balance about O2 then
    gives Y_O3 = m2 g d2 / b and Y_O2 = m2 g (1 - d2 / b), all X = 0. C1 lies
    at (-d1, 0) (alpha1 = 90 deg), so M1 = -m1 g d1 (clockwise, holding the
    crank's weight, which acts counter-clockwise about O1).
    """
    x, (L, b, m1, m2, m3, d1, d2, d3) = static_parallelogram()
    k = ne.kinematics(x, [math.pi / 2], 0.0)
    assert k["theta2"][0] == pytest.approx(0.0, abs=1e-14)
    assert k["theta3"][0] == pytest.approx(math.pi / 2, abs=1e-14)
    th, dth, ddth = states(k)
    expect = {
        "X_O1": 0.0,
        "Y_O1": m1 * G + m2 * G * (1 - d2 / b),
        "X_O2": 0.0,
        "Y_O2": m2 * G * (1 - d2 / b),
        "X_O3": 0.0,
        "Y_O3": m2 * G * d2 / b,
        "X_O4": 0.0,
        "Y_O4": m3 * G + m2 * G * d2 / b,
        "M1": -m1 * G * d1,
        "F_shx": 0.0,
        "F_shy": 0.0,
        "M_sh": 0.0,
    }
    got_ne = dict(zip(ne.RESPONSES, ne.solve_dynamics(x, th, dth, ddth)[:, 0]))
    got_mk = mk.evaluate(x, th[:, 0], dth[:, 0], ddth[:, 0])
    for name, val in expect.items():
        assert got_ne[name] == pytest.approx(val, abs=1e-12), name
        assert got_mk[name] == pytest.approx(val, abs=1e-12), name


def test_static_total_weight_and_virtual_work():
    # Any design at rest: ground reactions carry the whole weight, and M1
    # equals the virtual-work value sum m_p g dy_Cp/dtheta1 (finite differences).
    x = random_design(np.random.default_rng(3))
    t1 = np.linspace(0.1, 6.0, 7)
    k = ne.kinematics(x, t1, 0.0)
    f = ne.solve_dynamics(x, *states(k))
    r = dict(zip(ne.RESPONSES, f))
    W = x[7:10].sum() * G
    np.testing.assert_allclose(r["X_O1"] + r["X_O4"], 0.0, atol=1e-12 * W)
    np.testing.assert_allclose(r["Y_O1"] + r["Y_O4"], W, rtol=1e-12)

    def potential(tt):
        kk = ne.kinematics(x, tt, 0.0)
        L1 = x[0]
        al, m, d = x[4:7], x[7:10], x[13:16]
        y1 = d[0] * np.sin(tt + al[0])
        y2 = L1 * np.sin(tt) + d[1] * np.sin(kk["theta2"] + al[1])
        y3 = d[2] * np.sin(kk["theta3"] + al[2])
        return G * (m[0] * y1 + m[1] * y2 + m[2] * y3)

    h = 1e-6
    dV = (potential(t1 + h) - potential(t1 - h)) / (2 * h)
    np.testing.assert_allclose(r["M1"], dV, rtol=1e-6, atol=1e-9)


# ------------------------------------------------------- dynamics identities


def test_shaking_equals_frame_loads():
    # Momentum balance of the whole moving system: the shaking force is minus
    # the net ground force less weight, the shaking moment about O1 likewise.
    x = random_design(np.random.default_rng(4))
    r = ne.responses(x)
    m = x[7:10]
    W = m.sum() * G
    np.testing.assert_allclose(r["F_shx"], -(r["X_O1"] + r["X_O4"]), atol=1e-10)
    np.testing.assert_allclose(r["F_shy"], -(r["Y_O1"] + r["Y_O4"] - W), atol=1e-10)
    # Moment of the weights about O1: -g sum m_p x_Cp.
    k = ne.kinematics(x, r["theta1"], 10 * np.pi)
    L1, L4 = x[0], x[3]
    al, d = x[4:7], x[13:16]
    xc = np.array(
        [
            d[0] * np.cos(r["theta1"] + al[0]),
            L1 * np.cos(r["theta1"]) + d[1] * np.cos(k["theta2"] + al[1]),
            L4 + d[2] * np.cos(k["theta3"] + al[2]),
        ]
    )
    Mw = -G * (m[:, None] * xc).sum(axis=0)
    np.testing.assert_allclose(r["M_sh"], -(r["M1"] + L4 * r["Y_O4"] + Mw), atol=1e-10)


def test_objectives_definition():
    r = ne.responses(B1, samples=51, duration=0.2)
    F = ne.objectives(B1, samples=51, duration=0.2)
    for j, name in enumerate(ne.RESPONSES):
        assert F[j] == pytest.approx(np.sqrt(np.sum(r[name] ** 2)) / 50, rel=1e-14)
    assert r["t"][1] == pytest.approx(0.004)
    assert r["theta1"][-1] == pytest.approx(2 * np.pi)


# --------------------------------------------------- NE versus Kane (SymPy)


def test_kane_model_builds_and_closes_the_loop():
    mk.build()
    k = ne.kinematics(B1, [0.3, 2.0, 4.0], 5.0)
    th, dth, _ = states(k)
    for i in range(3):
        assert np.max(np.abs(mk.velocity_constraint_residual(B1, th[:, i], dth[:, i]))) < 1e-13


def test_references_agree_on_benchmark_revolution():
    r = ne.responses(B1, samples=25)
    k = ne.kinematics(B1, r["theta1"], 10 * np.pi)
    a = np.array([r[n] for n in ne.RESPONSES])
    b = kane_matrix(B1, *states(k))
    assert np.max(relative_error(a, b)) < RTOL


def test_references_agree_at_random_designs_and_states():
    rng = np.random.default_rng(20240601)
    tested, worst = 0, 0.0
    while tested < 20:
        x = random_design(rng)
        try:  # must assemble over a revolution
            ne.responses(x, rpm=rng.uniform(50, 600), samples=37)
        except ValueError:
            continue
        # Random assembled states: any crank angle, speed and acceleration.
        t1 = rng.uniform(0, 2 * np.pi, 6)
        w1 = rng.uniform(-60, 60, 6)
        e1 = rng.uniform(-500, 500, 6)
        e1[0] = 0.0  # the paper's constant-speed case
        k = ne.kinematics(x, t1, w1, e1)
        g = rng.choice([G, 0.0, 3.7])
        a = ne.solve_dynamics(x, *states(k), g=g)
        b = kane_matrix(x, *states(k), g=g)
        err = np.max(relative_error(a, b))
        worst = max(worst, err)
        assert err < RTOL, (x, err)
        tested += 1
    print(f"worst relative disagreement NE vs Kane: {worst:.2e}")


def test_references_agree_with_horizontal_coupler_in_motion():
    # theta2 = 0 exactly: the configuration where SymPy's default LU
    # constraint solver divides by L2 sin(q2) = 0 (see mechanics_kane).
    x, _ = static_parallelogram()
    k = ne.kinematics(x, [math.pi / 2], 10 * np.pi, 40.0)
    th, dth, ddth = states(k)
    a = ne.solve_dynamics(x, th, dth, ddth)
    b = kane_matrix(x, th, dth, ddth)
    np.testing.assert_allclose(a, b, rtol=RTOL, atol=RTOL * np.max(np.abs(b)))


def test_constant_speed_driving_work_per_revolution_is_zero():
    # No dissipation and periodic motion: the motor does no net work per
    # revolution (trapezoid rule is spectrally accurate for periodic data).
    x = random_design(np.random.default_rng(5))
    r = ne.responses(x, samples=401)
    P = r["M1"] * 10 * np.pi
    work = np.sum(P[:-1]) * (r["t"][1] - r["t"][0])
    assert abs(work) < 1e-10 * np.max(np.abs(P)) * r["t"][-1]
