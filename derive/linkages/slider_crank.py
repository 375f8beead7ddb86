"""The offset slider-crank O1-A-B cut at B (docs/slider_crank.md): what differs from the four-bar.

Crank 1 = O1A (L1, th1), connecting rod 2 = AB (L2, th2), slider 3 a point mass m3
at B on the guide y = e, right of O1 (cos th2 > 0).  Coordinates q1 = th1, q2 = th2,
q3 = x_B; open-constraint s1..s4 = the prohibited translations at O1 (crank on the
ground) and A (rod on crank), s5 = the slider's translation off its guide (along +y).
Mechanism I: the bodies with mass, torques M*_1 (O1), M*_2 (A) and the force P*_3
along the guide; mechanism II: massless, the B force pair (X_B, Y_B on the rod, its
opposite on the slider), M**_1, M**_2, P**_3.  The multiplier of s5 is the guide's
force N on the slider.

Closure: L1 e(th1) + L2 e(th2) = (x_B, e), so sin th2 = (e - L1 s1)/L2 and
cos th2 = +sqrt(L2^2 - (e - L1 s1)^2)/L2 on the branch right of O1: one square
root per sample, no trigonometric call.
"""

import sympy as sp

from ..symbols import c1, s1

L1, L2 = sp.symbols("L1 L2", positive=True)
e = sp.Symbol("e", real=True)
alpha1, alpha2 = sp.symbols("alpha1 alpha2", real=True)
m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)
J1, J2 = sp.symbols("J1 J2", positive=True)
d1, d2 = sp.symbols("d1 d2", nonnegative=True)
g = sp.symbols("g", positive=True)

NAME, TITLE = "slider_crank", "offset slider-crank"
DESIGN_SOURCE, GEOMETRY_DOC = "docs/slider_crank.md", "L1, L2, e"
#: Its objectives are evaluated one design at a time (no generated batch kernel).
BATCH = False
#: docs/slider_crank.md's order.
DESIGN = (L1, L2, e, alpha1, alpha2, m1, m2, m3, J1, J2, d1, d2)
RESPONSES = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N", "M1", "F_shx", "F_shy", "M_sh")
GEOMETRY = (L1, L2, e)
LENGTHS = (L1, L2)
ALPHAS = (alpha1, alpha2)

th1, th2, xB = sp.symbols("th1 th2 xB", real=True)
dth1, dth2, dxB = sp.symbols("dth1 dth2 dxB", real=True)
ddth1, ddth2, ddxB = sp.symbols("ddth1 ddth2 ddxB", real=True)
POSITIONS, RATES, ACCELERATIONS = (th1, th2, xB), (dth1, dth2, dxB), (ddth1, ddth2, ddxB)
N_OPEN = 5

MASSES = (m1, m2, m3)
INERTIAS = (J1, J2, 0)
ROTATIONS = (0, 1, None)

X_B, Y_B = sp.symbols("X_B Y_B", real=True)
M1s, M2s, P3s = sp.symbols("M1^* M2^* P3^*", real=True)  # mechanism I
M1ss, M2ss, P3ss = sp.symbols("M1^** M2^** P3^**", real=True)  # mechanism II
ACTUATORS_I, ACTUATORS_II = (M1s, M2s, P3s), (M1ss, M2ss, P3ss)
CUTS = ((X_B, Y_B),)
#: X_O1 Y_O1 X_A Y_A (lambda1..4), X_B Y_B (the cut), N (lambda5).
REACTIONS = (0, 1, 2, 3, X_B, Y_B, 4)


def mass_centres(q):
    """r_C1, r_C2 and the slider's B in q1..q8 (m)."""
    q1, q2, q3, s1, s2, s3, s4, s5 = q
    return [
        sp.Matrix([s1 + d1 * sp.cos(q1 + alpha1), s2 + d1 * sp.sin(q1 + alpha1), 0]),
        sp.Matrix(
            [
                s1 + L1 * sp.cos(q1) + s3 + d2 * sp.cos(q2 + alpha2),
                s2 + L1 * sp.sin(q1) + s4 + d2 * sp.sin(q2 + alpha2),
                0,
            ]
        ),
        sp.Matrix([q3, e + s5, 0]),
    ]


def loads_I():
    """Gravity, the joint torques M*_1 at O1 and M*_2 at A, the guide-wise force P*_3."""
    return (
        [sp.Matrix([0, -m1 * g, 0]), sp.Matrix([0, -m2 * g, 0]), sp.Matrix([P3s, -m3 * g, 0])],
        [sp.Matrix([0, 0, M1s - M2s]), sp.Matrix([0, 0, M2s]), sp.zeros(3, 1)],
    )


def loads_II(q):
    """The B force pair: on the rod moved to C2 with its couple, on the slider at B."""
    q2 = q[1]
    return (
        [sp.zeros(3, 1), sp.Matrix([X_B, Y_B, 0]), sp.Matrix([-X_B + P3ss, -Y_B, 0])],
        [
            sp.Matrix([0, 0, M1ss - M2ss]),
            sp.Matrix(
                [
                    0,
                    0,
                    M2ss
                    + X_B * (d2 * sp.sin(q2 + alpha2) - L2 * sp.sin(q2))
                    + Y_B * (-d2 * sp.cos(q2 + alpha2) + L2 * sp.cos(q2)),
                ]
            ),
            sp.zeros(3, 1),
        ],
    )


c2, s2 = sp.symbols("c2 s2", real=True)
TRIG = {sp.cos(th1): c1, sp.sin(th1): s1, sp.cos(th2): c2, sp.sin(th2): s2}
POSITION_RECIPROCALS = {}
#: The rate equations' determinant is L2 cos th2; cos th2 > 0 on the branch.
DETERMINANTS = ((None, c2, sp.Symbol("ic2", real=True)),)
KIN_OUTPUTS = ("atan2(s2, c2)", "xB", dth2, dxB, ddth2, ddxB)
KIN_DOC = "th2 (rad),\n    x_B (m), dth2 (rad/s), dx_B (m/s), ddth2 (rad/s^2), ddx_B (m/s^2)"


def position_closed_form():
    """``h = e - L1 s1``, ``disc = L2^2 - h^2`` (assembles iff > 0), ``S``, ``s2``,
    ``c2``, ``xB`` (m): assignments in evaluation order."""
    h, disc, S = sp.symbols("h disc S", real=True)
    return [(h, e - L1 * s1), (disc, L2**2 - h**2), (S, sp.sqrt(disc)), (s2, h / L2), (c2, S / L2), (xB, L1 * c1 + S)]


def loop_closure(theta1, theta2, x_b):
    """The two loop-closure residuals (x, y) (m)."""
    return sp.Matrix([L1 * sp.cos(theta1) + L2 * sp.cos(theta2) - x_b, L1 * sp.sin(theta1) + L2 * sp.sin(theta2) - e])


LINKS = ((m1, d1, alpha1, J1), (m2, d2, alpha2, J2))
FIXED_MASSES = (m3,)

#: The equations document (generated/slider_crank_equations.md), as the four-bar's DOC.
DOC = {
    "title": "Derived equations of the offset slider-crank",
    "intro": ("`docs/derivation.md` for the steps, and `docs/slider_crank.md` for what changes from\nthe four-bar)."),
    "symbols": (
        "crank and rod angles $\\theta_1$, $\\theta_2$ (absolute, from $+x$), the slider's\n"
        "position $x_B$ along the guide $y = e$, their rates $\\dot\\theta_p$, $\\dot x_B$,\n"
        "$\\ddot\\theta_p$, $\\ddot x_B$"
    ),
    "branch": "the branch with B right of A ($\\cos\\theta_2 > 0$)",
    "cut_heading": "Force at $B$ (the cut: $P^*_3 + P^{**}_3 = 0$ along the guide)",
    "multipliers_heading": ("Multipliers ($s_1$, $s_2$ at $O_1$, $s_3$, $s_4$ at $A$, $s_5$ off the guide)"),
    "reactions_heading": "Reactions at $O_1$, $A$, the guide force $N$ and the driving torque",
    "tex": {
        "X_O1": "X_{O_1}",
        "Y_O1": "Y_{O_1}",
        "X_A": "X_{A}",
        "Y_A": "Y_{A}",
        "X_B": "X_{B}",
        "Y_B": "Y_{B}",
        "N": "N",
        "M1": "M_1",
        "F_shx": "F_{sh,x}",
        "F_shy": "F_{sh,y}",
        "M_sh": "M_{sh}",
    },
    "points": (("C1", "C_1"), ("C2", "C_2")),  # the slider's: x_B'' above, 0 along y
    "symbol_names": {xB: "x_{B}", dxB: "\\dot x_{B}", ddxB: "\\ddot x_{B}"},
}
