"""derive/ on a linkage with two loops: the method for n motion coordinates and k cuts.

The toy linkage is a double slider-crank (a 90-degree V-twin): crank 1 = O1A (L1, th1);
rod 2 = AB (L2, th2) with a slider 3 (point mass) at B on the guide y = 0; rod 4 = AC
(L4, th4) with a slider 5 (point mass) at C on the guide x = 0.  Two loops, cut at B
and at C: n = 5 motion coordinates (th1, th2, x_B, th4, y_C), 2 x 2 cut force
components, open-constraint coordinates at O1, at A (one pair per rod) and off each
guide.  It is written here as a linkage module of derive/linkages/ would be, so the
derivation runs it through the same interface.

The expected values come from a plain Newton-Euler solve of the five free bodies
written in this file (13 linear equations in the 12 joint forces and the driving
torque), which shares nothing with derive/ but the geometry.  The crank's equation
involves the actions of both rods' joints (M_2 and M_4), which a derivation written
for one cut would get wrong.
"""

import types

import numpy as np
import pytest
import sympy as sp

from derive import DeriveError, kinematics
from derive.codegen import KernelStatements, rate_statements
from derive.kane import check_linkage, derive
from derive.symbols import c1, s1

L1, L2, L4 = sp.symbols("L1 L2 L4", positive=True)
m1, m2, m3, m4, m5 = sp.symbols("m1 m2 m3 m4 m5", positive=True)
J1, J2, J4 = sp.symbols("J1 J2 J4", positive=True)
d1, d2, d4 = sp.symbols("d1 d2 d4", nonnegative=True)
g = sp.Symbol("g", positive=True)
th1, th2, xB, th4, yC = sp.symbols("th1 th2 xB th4 yC", real=True)
dth1, dth2, dxB, dth4, dyC = sp.symbols("dth1 dth2 dxB dth4 dyC", real=True)
ddth1, ddth2, ddxB, ddth4, ddyC = sp.symbols("ddth1 ddth2 ddxB ddth4 ddyC", real=True)
X_B, Y_B, X_C, Y_C = sp.symbols("X_B Y_B X_C Y_C", real=True)
Ms = sp.symbols("M1^* M2^* P3^* M4^* P5^*", real=True)
Mss = sp.symbols("M1^** M2^** P3^** M4^** P5^**", real=True)
c2, s2, c4, s4 = sp.symbols("c2 s2 c4 s4", real=True)
PARAMETERS = (L1, L2, L4, m1, m2, m3, m4, m5, J1, J2, J4, d1, d2, d4, g)
STATE = (th1, th2, xB, th4, yC, dth1, dth2, dxB, dth4, dyC, ddth1, ddth2, ddxB, ddth4, ddyC)


def _mass_centres(q):
    q1, q2, q3, q4, q5, *s = q
    ax, ay = s[0] + L1 * sp.cos(q1), s[1] + L1 * sp.sin(q1)
    return [
        sp.Matrix([s[0] + d1 * sp.cos(q1), s[1] + d1 * sp.sin(q1), 0]),
        sp.Matrix([ax + s[2] + d2 * sp.cos(q2), ay + s[3] + d2 * sp.sin(q2), 0]),
        sp.Matrix([q3, s[6], 0]),
        sp.Matrix([ax + s[4] + d4 * sp.cos(q4), ay + s[5] + d4 * sp.sin(q4), 0]),
        sp.Matrix([s[7], q5, 0]),
    ]


def _loads_I():
    M1, M2, P3, M4, P5 = Ms
    forces = [sp.Matrix([0, -m * g, 0]) for m in (m1, m2, m3, m4, m5)]
    forces[2][0], forces[4][1] = P3, P5 - m5 * g
    return forces, [sp.Matrix([0, 0, M]) for M in (M1 - M2 - M4, M2, 0, M4, 0)]


def _loads_II(q):
    M1, M2, P3, M4, P5 = Mss
    q2, q4 = q[1], q[3]
    # each cut force on its rod's tip, moved to the rod's mass centre with its couple
    couple_B = (L2 - d2) * (sp.cos(q2) * Y_B - sp.sin(q2) * X_B)
    couple_C = (L4 - d4) * (sp.cos(q4) * Y_C - sp.sin(q4) * X_C)
    forces = [sp.zeros(3, 1), sp.Matrix([X_B, Y_B, 0]), sp.Matrix([P3 - X_B, -Y_B, 0])]
    forces += [sp.Matrix([X_C, Y_C, 0]), sp.Matrix([-X_C, P5 - Y_C, 0])]
    torques = [sp.Matrix([0, 0, M]) for M in (M1 - M2 - M4, M2 + couple_B, 0, M4 + couple_C, 0)]
    return forces, torques


def _loop_closure(q1, q2, q3, q4, q5):
    """B on y = 0 at x_B, C on x = 0 at y_C."""
    return sp.Matrix(
        [
            L1 * sp.cos(q1) + L2 * sp.cos(q2) - q3,
            L1 * sp.sin(q1) + L2 * sp.sin(q2),
            L1 * sp.cos(q1) + L4 * sp.cos(q4),
            L1 * sp.sin(q1) + L4 * sp.sin(q4) - q5,
        ]
    )


VTWIN = types.SimpleNamespace(
    TITLE="double slider-crank",
    POSITIONS=(th1, th2, xB, th4, yC),
    RATES=(dth1, dth2, dxB, dth4, dyC),
    ACCELERATIONS=(ddth1, ddth2, ddxB, ddth4, ddyC),
    N_OPEN=8,
    MASSES=(m1, m2, m3, m4, m5),
    INERTIAS=(J1, J2, 0, J4, 0),
    ROTATIONS=(0, 1, None, 3, None),
    mass_centres=_mass_centres,
    loads_I=_loads_I,
    loads_II=_loads_II,
    ACTUATORS_I=Ms,
    ACTUATORS_II=Mss,
    CUTS=((X_B, Y_B), (X_C, Y_C)),
    # X_O1 Y_O1 X_A2 Y_A2 (lambda1..4), the cut at B, N_B (lambda7), X_A4 Y_A4 (lambda5, 6),
    # the cut at C, N_C (lambda8)
    REACTIONS=(0, 1, 2, 3, X_B, Y_B, 6, 4, 5, X_C, Y_C, 7),
    RESPONSES=(
        "X_O1",
        "Y_O1",
        "X_A2",
        "Y_A2",
        "X_B",
        "Y_B",
        "N_B",
        "X_A4",
        "Y_A4",
        "X_C",
        "Y_C",
        "N_C",
        "M1",
        "F_shx",
        "F_shy",
        "M_sh",
    ),  # fmt: skip
    # the closure and the kernel symbols, for the rates
    loop_closure=_loop_closure,
    TRIG={sp.cos(th1): c1, sp.sin(th1): s1, sp.cos(th2): c2, sp.sin(th2): s2, sp.cos(th4): c4, sp.sin(th4): s4},
    LENGTHS=(L1, L2, L4),
    ALPHAS=sp.symbols("alpha1 alpha2 alpha4", real=True),  # the mass centres on the link lines: 0 here
    # the loops' 2x2 blocks: L2 cos th2 (B's guide) and L4 sin th4 (C's guide)
    DETERMINANTS=((None, c2, sp.Symbol("ic2", real=True)), (None, s4, sp.Symbol("is4", real=True))),
)


def newton_euler(p, state):
    """The 16 responses of the double slider-crank from the five bodies' Newton-Euler
    equations (forces and moments about each mass centre), solved as one linear system."""
    L1, L2, L4, m1, m2, m3, m4, m5, J1, J2, J4, d1, d2, d4, g = p
    t1, t2, _, t4, _, w1, w2, vB, w4, vC, e1, e2, aB, e4, aC = state
    e = lambda t: np.array([np.cos(t), np.sin(t)])  # noqa: E731
    n = lambda t: np.array([-np.sin(t), np.cos(t)])  # noqa: E731
    cross = lambda r, f: r[0] * f[1] - r[1] * f[0]  # noqa: E731
    A = L1 * e(t1)
    rA = L1 * (e1 * n(t1) - w1**2 * e(t1))  # acceleration of A
    a = [
        d1 * (e1 * n(t1) - w1**2 * e(t1)),
        rA + d2 * (e2 * n(t2) - w2**2 * e(t2)),
        np.array([aB, 0.0]),
        rA + d4 * (e4 * n(t4) - w4**2 * e(t4)),
        np.array([0.0, aC]),
    ]
    r = [d1 * e(t1), A + d2 * e(t2), A + L2 * e(t2), A + d4 * e(t4), A + L4 * e(t4)]
    m, J, ddth = (m1, m2, m3, m4, m5), (J1, J2, 0.0, J4, 0.0), (e1, e2, 0.0, e4, 0.0)
    # unknowns: X_O1 Y_O1 X_A2 Y_A2 X_B Y_B N_B X_A4 Y_A4 X_C Y_C N_C M1
    K, rhs = np.zeros((13, 13)), np.zeros(13)
    unit = np.eye(2)

    def force(row, k, sign, point=None, centre=None):
        """Column pair k (x, y) acts with ``sign`` in the force rows of a body, and
        at ``point`` in its moment row about ``centre``."""
        K[row : row + 2, k : k + 2] += sign * unit
        if point is not None:
            K[row + 2, k : k + 2] += sign * np.array([-(point - centre)[1], (point - centre)[0]])

    # crank: ground at O1, the rods at A (their opposite), the driving torque
    force(0, 0, 1, np.zeros(2), r[0])
    force(0, 2, -1, A, r[0])
    force(0, 7, -1, A, r[0])
    K[2, 12] = 1.0
    # rod 2: the crank at A, the slider at B; rod 4: the crank at A, the slider at C
    force(3, 2, 1, A, r[1])
    force(3, 4, 1, r[2], r[1])
    force(6, 7, 1, A, r[3])
    force(6, 9, 1, r[4], r[3])
    # slider 3: the rod's opposite at B and the guide's N_B along y; slider 5 likewise, N_C along x
    K[9:11, 4:6] = -unit
    K[10, 6] = 1.0
    K[11:13, 9:11] = -unit
    K[11, 11] = 1.0
    bodies = ((0, 0), (3, 1), (9, 2), (6, 3), (11, 4))  # (first row, body)
    for row, b in bodies:
        rhs[row : row + 2] = m[b] * a[b] + [0.0, m[b] * g]
        if b in (0, 1, 3):
            rhs[row + 2] = J[b] * ddth[b]
    u = np.linalg.solve(K, rhs)
    F = -sum(mb * ab for mb, ab in zip(m, a))
    M = -sum(Jb * eb + cross(rb, mb * ab) for Jb, eb, rb, mb, ab in zip(J, ddth, r, m, a))
    return np.array([*u, *F, M])


@pytest.fixture(scope="module")
def vtwin_responses():
    d = derive(VTWIN)
    return sp.lambdify([PARAMETERS, STATE], [d.responses[k] for k in VTWIN.RESPONSES], modules="math")


def _random_case(rng):
    """Parameters, and a state with assembled positions and independent rates (the
    equations are linear in the loads at any state: no closure of the rates is needed)."""
    l1 = rng.uniform(0.05, 0.1)
    l2, l4 = rng.uniform(0.2, 0.4, 2)
    p = [l1, l2, l4, *rng.uniform(0.1, 2.0, 5), *rng.uniform(1e-4, 1e-2, 3), *rng.uniform(0, 1, 3) * [l1, l2, l4], 9.81]
    t1 = rng.uniform(0, 2 * np.pi)
    t2 = np.arcsin(-l1 * np.sin(t1) / l2)  # B on y = 0, right of A
    t4 = np.arccos(-l1 * np.cos(t1) / l4)  # C on x = 0, above A
    positions = [t1, t2, l1 * np.cos(t1) + l2 * np.cos(t2), t4, l1 * np.sin(t1) + l4 * np.sin(t4)]
    return p, [*positions, *rng.uniform(-40, 40, 5), *rng.uniform(-800, 800, 5)]


def test_two_cuts_agree_with_newton_euler(vtwin_responses):
    rng = np.random.default_rng(23)
    for _ in range(20):
        p, state = _random_case(rng)
        ref = newton_euler(p, state)
        ours = np.array(vtwin_responses(p, state))
        np.testing.assert_allclose(ours, ref, rtol=1e-10, atol=1e-10 * np.abs(ref).max())


def test_two_loop_rates_match_the_differentiated_closure_and_divide_by_both_determinants():
    rates = kinematics.rates(VTWIN)
    assert list(rates) == [dth2, dxB, dth4, dyC, ddth2, ddxB, ddth4, ddyC]
    rng = np.random.default_rng(5)
    p, state = _random_case(rng)
    t1, t2, _, t4, _, w1, *_ = state
    values = dict(zip((L1, L2, L4), p[:3]))
    values.update({c1: np.cos(t1), s1: np.sin(t1), c2: np.cos(t2), s2: np.sin(t2), c4: np.cos(t4), s4: np.sin(t4)})
    values.update({dth1: w1, ddth1: 0.0})
    l1, l2, l4 = p[:3]
    # by hand: d/dt of L1 s1 + L2 s2 = 0 and L1 c1 + L4 c4 = 0
    w2 = -l1 * np.cos(t1) * w1 / (l2 * np.cos(t2))
    w4 = -l1 * np.sin(t1) * w1 / (l4 * np.sin(t4))
    assert float(rates[dth2].subs(values)) == pytest.approx(w2, rel=1e-12)
    assert float(rates[dth4].subs(values)) == pytest.approx(w4, rel=1e-12)
    vB = -l1 * np.sin(t1) * w1 - l2 * np.sin(t2) * w2
    assert float(rates[dxB].subs(values)) == pytest.approx(vB, rel=1e-12)
    # codegen: one statement per loop's reciprocal; the rates divide by lengths only
    ic2, is4 = sp.Symbol("ic2", real=True), sp.Symbol("is4", real=True)
    pairs = rate_statements(VTWIN)
    assert pairs[:2] == [(ic2, 1 / c2), (is4, 1 / s4)]
    statements = dict(pairs[2:])
    assert ic2 in statements[dth2].free_symbols and is4 in statements[dth4].free_symbols
    assert all(sp.fraction(sp.together(e))[1].free_symbols <= {L1, L2, L4} for e in statements.values())


def test_a_linkage_whose_parts_do_not_fit_is_refused():
    one_cut = types.SimpleNamespace(**{**vars(VTWIN), "CUTS": ((X_B, Y_B),)})
    with pytest.raises(DeriveError, match="4 passive joint equations for 2 cut force components"):
        check_linkage(one_cut)
    shuffled = types.SimpleNamespace(**{**vars(VTWIN), "RESPONSES": VTWIN.RESPONSES[::-1]})
    with pytest.raises(DeriveError, match="the driving torque, then F_shx F_shy M_sh"):
        check_linkage(shuffled)


def test_every_square_root_is_tested_before_it_is_taken():
    """One feasibility test per dyad: each ``S = sqrt(disc)`` of the positions."""
    disc, S, disc2, S2, x = sp.symbols("disc S disc2 S2 x", real=True)
    two = KernelStatements(design=[], position=[(S, sp.sqrt(disc)), (S2, sp.sqrt(disc2))], sample=[], outputs={})
    assert two.roots() == {"S": "disc", "S2": "disc2"}
    inline = KernelStatements(design=[], position=[(x, 1 + sp.sqrt(disc))], sample=[], outputs={})
    with pytest.raises(DeriveError, match="square root that is not a statement of its own"):
        inline.roots()
