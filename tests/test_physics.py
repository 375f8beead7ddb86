"""Physical laws the evaluator must obey (expected values from the laws, not the code)."""

import numpy as np
import pytest

import fourbar
from fourbar import benchmark
from tests.helpers import random_designs

G = 9.81


def _mass_centres(x, s):
    L1, L2, L3, L4, a1, a2, a3 = x[:7]
    t1, t2, t3 = s["theta1"], s["theta2"], s["theta3"]
    O2 = np.array([L1 * np.cos(t1), L1 * np.sin(t1)])
    return [
        x[13] * np.array([np.cos(t1 + a1), np.sin(t1 + a1)]),
        O2 + x[14] * np.array([np.cos(t2 + a2), np.sin(t2 + a2)]),
        np.array([L4 + 0 * t3, 0 * t3]) + x[15] * np.array([np.cos(t3 + a3), np.sin(t3 + a3)]),
    ]


@pytest.fixture(scope="module")
def designs():
    rng = np.random.default_rng(99)
    return random_designs(rng, 6)


def test_loop_closure_residuals_vanish(designs):
    for x in designs:
        s = fourbar.responses(x)
        L1, L2, L3, L4 = x[:4]
        rx = L1 * np.cos(s["theta1"]) + L2 * np.cos(s["theta2"]) - L3 * np.cos(s["theta3"]) - L4
        ry = L1 * np.sin(s["theta1"]) + L2 * np.sin(s["theta2"]) - L3 * np.sin(s["theta3"])
        assert np.max(np.abs(rx)) < 1e-14 and np.max(np.abs(ry)) < 1e-14
        # the brief's branch: O3 left of O2 -> O4 throughout, y_O3 > 0 at theta1 = 0
        O2 = np.array([L1 * np.cos(s["theta1"]), L1 * np.sin(s["theta1"])])
        O3 = np.array([L4 + L3 * np.cos(s["theta3"]), L3 * np.sin(s["theta3"])])
        D, E = np.array([L4, 0.0])[:, None] - O2, O3 - O2
        assert np.all(D[0] * E[1] - D[1] * E[0] > 0) and O3[1, 0] > 0


def test_rates_match_finite_differences(designs):
    n = 20001  # dt = 1e-5 s
    for x in designs:
        s = fourbar.responses(x, samples=n)
        dt = s["t"][1] - s["t"][0]
        for th, w, e in (("theta2", "omega2", "epsilon2"), ("theta3", "omega3", "epsilon3")):
            d1 = (s[th][2:] - s[th][:-2]) / (2 * dt)
            d2 = (s[th][2:] - 2 * s[th][1:-1] + s[th][:-2]) / dt**2
            assert np.max(np.abs(d1 - s[w][1:-1])) < 1e-6 * np.max(np.abs(s[w]))
            assert np.max(np.abs(d2 - s[e][1:-1])) < 1e-4 * np.max(np.abs(s[e]))


def test_power_balance(designs):
    """M1 * omega = d(T + V)/dt: the only external work on the linkage is the motor's."""
    n = 20001
    for x in designs:
        s = fourbar.responses(x, samples=n)
        dt = s["t"][1] - s["t"][0]
        m, J = x[7:10], x[10:13]
        C = _mass_centres(x, s)
        w = [np.full(n, 10 * np.pi), s["omega2"], s["omega3"]]
        E = np.zeros(n)
        for p in range(3):
            v = np.gradient(C[p], dt, axis=1, edge_order=2)
            E += 0.5 * m[p] * (v**2).sum(axis=0) + 0.5 * J[p] * w[p] ** 2 + m[p] * G * C[p][1]
        dE = (E[2:] - E[:-2]) / (2 * dt)
        P = s["M1"][1:-1] * 10 * np.pi
        # one-sided differences at the two ends are less accurate: compare inside
        assert np.max(np.abs(dE - P)[2:-2]) < 1e-6 * np.max(np.abs(P))


def test_frame_loads_equal_shaking_force_and_moment(designs):
    """Newton's third law on the frame: F_sh = -(F_O1 + F_O4) - g sum(m) e_y, and
    M_sh (about O1) = -M1 - L4 Y_O4 + g sum m_p x_Cp."""
    for x in designs:
        s = fourbar.responses(x)
        M = x[7:10].sum()
        np.testing.assert_allclose(s["F_shx"], -(s["X_O1"] + s["X_O4"]), atol=1e-11)
        np.testing.assert_allclose(s["F_shy"], -(s["Y_O1"] + s["Y_O4"]) + G * M, atol=1e-11)
        C = _mass_centres(x, s)
        gx = G * sum(x[7 + p] * C[p][0] for p in range(3))
        np.testing.assert_allclose(s["M_sh"], -s["M1"] - x[3] * s["Y_O4"] + gx, atol=1e-11)


def test_berkof_lowen_design_has_zero_shaking_force():
    """Berkof and Lowen (1969): with m1 d1 e^{i a1} = m2 L1 (d2 e^{i a2}/L2 - 1) and
    m3 d3 e^{i a3} = -m2 d2 e^{i a2} L3/L2 the total mass centre is stationary."""
    x = benchmark.ORIGINAL.copy()
    L1, L2, L3 = x[:3]
    m1, m2, m3 = x[7:10]
    d2, a2 = 0.1, 0.3
    z1 = m2 * L1 * (d2 * np.exp(1j * a2) / L2 - 1) / m1
    z3 = -m2 * d2 * np.exp(1j * a2) * L3 / (L2 * m3)
    x[4], x[5], x[6] = np.angle(z1), a2, np.angle(z3)
    x[13], x[14], x[15] = abs(z1), d2, abs(z3)
    s = fourbar.responses(x)
    scale = fourbar.objectives(benchmark.ORIGINAL)[9]  # original F_shx, for scale
    assert np.max(np.abs(s["F_shx"])) < 1e-12 * 1e3 * scale
    assert np.max(np.abs(s["F_shy"])) < 1e-12 * 1e3 * scale
    F = fourbar.objectives(x)
    assert F[9] < 1e-12 and F[10] < 1e-12
    assert F[11] > 1e-3  # the shaking moment is not balanced by these conditions


def test_static_pendulum_crank():
    """At a very low speed the crank's torque is the weight moments (virtual work):
    M1 = +dV/dtheta1, with V the potential energy, to O(omega^2) (power balance
    M1 omega = dV/dt: the motor supplies the potential energy gained)."""
    x = benchmark.ORIGINAL.copy()
    rpm = 1e-3
    s = fourbar.responses(x, rpm=rpm, samples=2001, duration=60 / rpm)
    C = _mass_centres(x, s)
    V = G * sum(x[7 + p] * C[p][1] for p in range(3))
    dV = np.gradient(V, s["theta1"], edge_order=2)
    np.testing.assert_allclose(s["M1"][5:-5], dV[5:-5], atol=1e-5 * np.max(np.abs(dV)))
