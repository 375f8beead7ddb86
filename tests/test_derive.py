"""The hand-built Kane derivation (derive/) against independent derivations.

Oracles: sympy.physics.mechanics' KanesMethod with auxiliary speeds and a plain
Newton-Euler solve (tests/reference/, which share no code with derive/), and the
paper's printed eqs. (23)-(24) and (41)-(48).
"""

import math

import numpy as np
import pytest
import sympy as sp

from derive.linkages import fourbar as linkage
from derive.symbols import DESIGN, RESPONSES, STATE, g
from tests.helpers import random_designs
from tests.reference import mechanics_kane, newton_euler

G = 9.81


@pytest.fixture(scope="module")
def derived_fn(derivation):
    exprs = [derivation.responses[r] for r in RESPONSES]
    return sp.lambdify([DESIGN, STATE, g], exprs, modules="math")


def random_states(rng, n):
    """Independent random (theta, dtheta, ddtheta) triples, for algebraic identities
    between two closed forms (not assembled states)."""
    return (rng.uniform(-np.pi, np.pi, (n, 3)), rng.uniform(-40, 40, (n, 3)), rng.uniform(-800, 800, (n, 3)))


def test_kane_agrees_with_sympy_mechanics_and_newton_euler(derived_fn):
    rng = np.random.default_rng(20261214)
    X = random_designs(rng, 20)
    worst_mk = worst_ne = 0.0
    for x in X:
        # an assembled state from the reference kinematics, with a random crank rate
        th1 = rng.uniform(0, 2 * np.pi)
        k = newton_euler.kinematics(x, np.array([th1]), rng.uniform(-40, 40), alpha1_dd=rng.uniform(-300, 300))
        th = np.array([k[f"theta{i}"][0] for i in (1, 2, 3)])
        dth = np.array([k[f"dtheta{i}"][0] for i in (1, 2, 3)])
        ddth = np.array([k[f"ddtheta{i}"][0] for i in (1, 2, 3)])
        ours = np.array(derived_fn(x, [*th, *dth, *ddth], G))
        ref_mk = mechanics_kane.evaluate(x, th, dth, ddth, g=G)
        ref_mk = np.array([ref_mk[r] for r in RESPONSES])
        ref_ne = newton_euler.solve_dynamics(x, th, dth, ddth, g=G)
        scale = np.maximum(np.abs(ref_ne), 1.0)
        worst_mk = max(worst_mk, np.max(np.abs(ours - ref_mk) / scale))
        worst_ne = max(worst_ne, np.max(np.abs(ours - ref_ne) / scale))
    assert worst_mk < 1e-10
    assert worst_ne < 1e-10


def test_O3_force_is_papers_eq_23_24_with_sine_denominator(derived_fn):
    """The paper's eqs. (23)-(24) as printed, but with 2 L2 L3 sin(th2 - th3) in the
    denominator instead of cos(th2 - th3) (docs/derivation.md gives the proof)."""
    rng = np.random.default_rng(3)
    X = random_designs(rng, 20)
    th, dth, ddth = random_states(rng, 20)
    for x, (t1, t2, t3), (w1, _, _), (e1, e2, e3) in zip(X, th, dth, ddth):
        L1, L2, L3, L4, a1, a2, a3, m1, m2, m3, J1, J2, J3, d1, d2, d3 = x
        cos, sin = math.cos, math.sin
        num_x = (
            d2 * L1 * L3 * m2 * (cos(a2 - t1 + t2 - t3) + cos(a2 - t1 + t2 + t3)) * e1
            + 2 * (d2**2 * L3 * m2 + J2 * L3) * e2 * cos(t3)
            + 2 * L2 * (J3 + m3 * d3**2) * e3 * cos(t2)
            + d2 * L1 * L3 * m2 * w1**2 * (sin(a2 - t1 + t2 - t3) + sin(a2 - t1 + t2 + t3))
            + d2 * G * L3 * m2 * (cos(a2 + t2 - t3) + cos(a2 + t2 + t3))
            + d3 * G * L2 * m3 * (cos(a3 - t2 + t3) + cos(a3 + t2 + t3))
        )
        num_y = (
            d2 * L1 * L3 * m2 * (sin(a2 - t1 + t2 + t3) - sin(a2 - t1 + t2 - t3)) * e1
            + 2 * (d2**2 * L3 * m2 + J2 * L3) * e2 * sin(t3)
            + 2 * L2 * (J3 + m3 * d3**2) * e3 * sin(t2)
            + d2 * L1 * L3 * m2 * w1**2 * (cos(a2 - t1 + t2 - t3) - cos(a2 - t1 + t2 + t3))
            + d2 * G * L3 * m2 * (sin(a2 + t2 + t3) - sin(a2 + t2 - t3))
            + d3 * G * L2 * m3 * (sin(a3 + t2 + t3) - sin(a3 - t2 + t3))
        )
        den = 2 * L2 * L3 * sin(t2 - t3)
        if abs(den) < 1e-3:
            continue
        ours = derived_fn(x, [t1, t2, t3, w1, 0.0, 0.0, e1, e2, e3], G)
        np.testing.assert_allclose([ours[4], ours[5]], [-num_x / den, -num_y / den], rtol=1e-10, atol=1e-12)


def test_positions_match_papers_half_angle_formulas():
    """Eqs. (41)-(48) (Norton's form) with the minus root give the brief's branch."""
    pos = linkage.positions()
    names = list(pos)
    lam = sp.lambdify([*DESIGN[:4], linkage.c1, linkage.s1], list(pos.values()), modules="math")
    rng = np.random.default_rng(11)
    for x in random_designs(rng, 20):
        L1, L2, L3, L4 = x[:4]
        for t1 in rng.uniform(0, 2 * np.pi, 5):
            vals = dict(zip(names, lam(L1, L2, L3, L4, math.cos(t1), math.sin(t1))))
            K1, K4, K2 = L4 / L1, L4 / L2, L4 / L3
            K5 = (L3**2 - L4**2 - L1**2 - L2**2) / (2 * L1 * L2)
            K3 = (L1**2 - L2**2 + L3**2 + L4**2) / (2 * L1 * L3)
            a2 = math.cos(t1) - K1 + K4 * math.cos(t1) + K5
            b2 = -2 * math.sin(t1)
            c2 = K1 + (K4 - 1) * math.cos(t1) + K5
            a3 = math.cos(t1) - K1 - K2 * math.cos(t1) + K3
            b3 = -2 * math.sin(t1)
            c3 = K1 - (K2 + 1) * math.cos(t1) + K3
            th2 = 2 * math.atan((-b2 - math.sqrt(b2**2 - 4 * a2 * c2)) / (2 * a2))
            th3 = 2 * math.atan((-b3 - math.sqrt(b3**2 - 4 * a3 * c3)) / (2 * a3))
            assert math.cos(th2) == pytest.approx(vals["c2"], abs=1e-12)
            assert math.sin(th2) == pytest.approx(vals["s2"], abs=1e-12)
            assert math.cos(th3) == pytest.approx(vals["c3"], abs=1e-12)
            assert math.sin(th3) == pytest.approx(vals["s3"], abs=1e-12)


def test_closed_form_positions_satisfy_loop_closure_symbolically():
    pos = linkage.positions()
    c2, s2, c3, s3 = (pos[s] for s in ("c2", "s2", "c3", "s3"))
    L1, L2, L3, L4 = DESIGN[:4]
    # use s1^2 = 1 - c1^2 and check at random rational points to keep it exact but fast
    rng = np.random.default_rng(5)
    for _ in range(5):
        t = sp.Rational(int(rng.integers(1, 99)), 100)
        c, s = (1 - t**2) / (1 + t**2), 2 * t / (1 + t**2)  # a rational point on the circle
        vals = {
            L1: sp.Rational(1, 10),
            L2: sp.Rational(2, 5),
            L3: sp.Rational(3, 10),
            L4: sp.Rational(7, 20),
            linkage.c1: c,
            linkage.s1: s,
        }
        r = [
            sp.nsimplify(sp.simplify(e.subs(vals)))
            for e in (
                L1 * linkage.c1 + L2 * c2 - L3 * c3 - L4,
                L1 * linkage.s1 + L2 * s2 - L3 * s3,
                c3**2 + s3**2 - 1,
                c2**2 + s2**2 - 1,
            )
        ]
        assert all(sp.simplify(v.subs(vals)) == 0 for v in r)
