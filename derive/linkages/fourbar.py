"""The four-bar O1-O2-O3-O4 cut at O3 (paper, Sec. 2): what differs from other linkages.

Coordinates q1..q3 = th1..th3, open-constraint s1..s6 = the prohibited translations
at O1 (link 1 on the ground), O2 (link 2 on link 1) and O4 (link 3 on the ground).
Mechanism I: the links with mass, torques M*_1..3; mechanism II: massless, the O3
force pair (on link 2; its opposite on link 3), torques M**_1..3.

The loop O1 -> O2 -> O3 = O1 -> O4 -> O3 reads (paper's Fig. 1, absolute angles)

    L1 e(th1) + L2 e(th2) - L3 e(th3) - L4 e_x = 0,      e(th) = (cos th, sin th).

Positions: with D = O4 - O2, |D + L3 e3| = L2 gives D.e3 = K; the branch with O3 on
the left of the directed line O2 -> O4 (the brief's assembly branch) takes the
positive root.  Everything is written with the cosines and sines of the angles as
plain symbols, so the generated kernel needs one square root per sample and no
trigonometric call.  Velocities and accelerations: :mod:`derive.kinematics`.
"""

import sympy as sp

from ..symbols import DESIGN as DESIGN  # its interface, with RESPONSES: codegen and render read them here
from ..symbols import (
    J1,
    J2,
    J3,
    L1,
    L2,
    L3,
    L4,
    alpha1,
    alpha2,
    alpha3,
    c1,
    d1,
    d2,
    d3,
    ddth1,
    ddth2,
    ddth3,
    dth1,
    dth2,
    dth3,
    g,
    m1,
    m2,
    m3,
    s1,
    th1,
    th2,
    th3,
)
from ..symbols import RESPONSES as RESPONSES

NAME, TITLE = "", "four-bar"
DESIGN_SOURCE, GEOMETRY_DOC = "the paper's eq. (50)", "L1..L4"
#: Also an objective kernel vectorised across designs (generated/batch.py).
BATCH = True
GEOMETRY = LENGTHS = (L1, L2, L3, L4)
ALPHAS = (alpha1, alpha2, alpha3)

POSITIONS, RATES, ACCELERATIONS = (th1, th2, th3), (dth1, dth2, dth3), (ddth1, ddth2, ddth3)
N_OPEN = 6

MASSES = (m1, m2, m3)
INERTIAS = (J1, J2, J3)
ROTATIONS = (0, 1, 2)

X_O3, Y_O3 = sp.symbols("X_O3 Y_O3", real=True)
M1s, M2s, M3s = sp.symbols("M1^* M2^* M3^*", real=True)  # mechanism I torques
M1ss, M2ss, M3ss = sp.symbols("M1^** M2^** M3^**", real=True)  # mechanism II torques
ACTUATORS_I, ACTUATORS_II = (M1s, M2s, M3s), (M1ss, M2ss, M3ss)
CUTS = ((X_O3, Y_O3),)
#: X_O1 Y_O1 X_O2 Y_O2 (lambda1..4), X_O3 Y_O3 (the cut), X_O4 Y_O4 (lambda5, 6).
REACTIONS = (0, 1, 2, 3, X_O3, Y_O3, 4, 5)


def mass_centres(q):
    """r_Cp in q1..q9 (m), the paper's Appendix."""
    q1, q2, q3, s1, s2, s3, s4, s5, s6 = q
    return [
        sp.Matrix([s1 + d1 * sp.cos(q1 + alpha1), s2 + d1 * sp.sin(q1 + alpha1), 0]),
        sp.Matrix(
            [
                s1 + L1 * sp.cos(q1) + s3 + d2 * sp.cos(q2 + alpha2),
                s2 + L1 * sp.sin(q1) + s4 + d2 * sp.sin(q2 + alpha2),
                0,
            ]
        ),
        sp.Matrix([L4 + s5 + d3 * sp.cos(q3 + alpha3), s6 + d3 * sp.sin(q3 + alpha3), 0]),
    ]


def loads_I():
    """Gravity through the mass centres and the joint torques M*_p (eqs. 3-6)."""
    return (
        [sp.Matrix([0, -mp * g, 0]) for mp in MASSES],
        [sp.Matrix([0, 0, M1s - M2s]), sp.Matrix([0, 0, M2s]), sp.Matrix([0, 0, M3s])],
    )


def loads_II(q):
    """The O3 force pair moved to C2 and C3 with its couple, torques M**_p (eqs. 7-12)."""
    q2, q3 = q[1], q[2]
    return (
        [sp.zeros(3, 1), sp.Matrix([X_O3, Y_O3, 0]), sp.Matrix([-X_O3, -Y_O3, 0])],
        [
            sp.Matrix([0, 0, M1ss - M2ss]),
            sp.Matrix(
                [
                    0,
                    0,
                    M2ss
                    + X_O3 * (d2 * sp.sin(q2 + alpha2) - L2 * sp.sin(q2))
                    + Y_O3 * (-d2 * sp.cos(q2 + alpha2) + L2 * sp.cos(q2)),
                ]
            ),
            sp.Matrix(
                [
                    0,
                    0,
                    M3ss
                    + X_O3 * (-d3 * sp.sin(q3 + alpha3) + L3 * sp.sin(q3))
                    - Y_O3 * (-d3 * sp.cos(q3 + alpha3) + L3 * sp.cos(q3)),
                ]
            ),
        ],
    )


#: cos and sin of the absolute link angles, as the generated code sees them.
c2, s2, c3, s3 = sp.symbols("c2 s2 c3 s3", real=True)
TRIG = {sp.cos(th1): c1, sp.sin(th1): s1, sp.cos(th2): c2, sp.sin(th2): s2, sp.cos(th3): c3, sp.sin(th3): s3}


def loop_closure(theta1, theta2, theta3):
    """The two scalar loop-closure residuals (x, y) for angle expressions (m)."""
    return sp.Matrix(
        [
            L1 * sp.cos(theta1) + L2 * sp.cos(theta2) - L3 * sp.cos(theta3) - L4,
            L1 * sp.sin(theta1) + L2 * sp.sin(theta2) - L3 * sp.sin(theta3),
        ]
    )


def position_closed_form():
    """Closed-form positions on the brief's branch.

    Returns
    -------
    steps : list of (Symbol, Expr)
        Assignments in evaluation order: ``Dx, Dy, rho2, K, disc`` (the linkage
        assembles iff ``disc > 0``), ``S = sqrt(disc)``, then ``c3, s3, c2, s2``.
    """
    Dx, Dy, rho2, K, disc, S = sp.symbols("Dx Dy rho2 K disc S", real=True)
    steps = [
        (Dx, L4 - L1 * c1),
        (Dy, -L1 * s1),
        (rho2, Dx**2 + Dy**2),
        # |D + L3 e3|^2 = L2^2  <=>  D.e3 = K
        (K, (L2**2 - L3**2 - rho2) / (2 * L3)),
        # (D.e3)^2 + (D x e3)^2 = rho2: real solutions iff disc >= 0
        (disc, rho2 - K**2),
        (S, sp.sqrt(disc)),
        # e3 = (K D + S D_perp) / rho2 with D x e3 = S > 0: O3 left of O2 -> O4
        (c3, (Dx * K - Dy * S) / rho2),
        (s3, (Dy * K + Dx * S) / rho2),
        (c2, (Dx + L3 * c3) / L2),
        (s2, (Dy + L3 * s3) / L2),
    ]
    return steps


def positions():
    """``{disc, c2, s2, c3, s3}`` as explicit expressions in c1, s1 and the lengths."""
    sub = {}
    for sym, e in position_closed_form():
        sub[sym] = sp.sympify(e).subs(sub)
    return {str(k): v for k, v in sub.items() if str(k) in ("disc", "c2", "s2", "c3", "s3")}


POSITION_RECIPROCALS = {"rho2": "irho2"}
#: sin(th2 - th3), the determinant of the loop's 2x2 systems (rates, accelerations).
DETERMINANTS = ((sp.Symbol("s23", real=True), c3 * s2 - c2 * s3, sp.Symbol("is23", real=True)),)
#: What the responses kernel writes into ``kin`` (m, 6) per sample: code or output names.
KIN_OUTPUTS = ("atan2(s2, c2)", "atan2(s3, c3)", dth2, dth3, ddth2, ddth3)
KIN_DOC = "th2, th3\n    (rad, in (-pi, pi]), dth2, dth3 (rad/s), ddth2, ddth3 (rad/s^2)"

LINKS = ((m1, d1, alpha1, J1), (m2, d2, alpha2, J2), (m3, d3, alpha3, J3))
FIXED_MASSES = ()

#: The equations document (generated/equations.md): its wording, the TeX names of the
#: responses and which mass-centre accelerations it lists (key, TeX subscript).
DOC = {
    "title": "Derived equations",
    "intro": "`docs/derivation.md` for the steps, and for where it differs from the paper's text).",
    "symbols": ("link angles $\\theta_p$ (absolute, from $+x$), their rates\n$\\dot\\theta_p$, $\\ddot\\theta_p$"),
    "branch": "the assembly branch (O3 on the left of O2 -> O4)",
    "cut_heading": "Force at $O_3$ (paper's eqs. 23-24)",
    "multipliers_heading": "Multipliers (paper's eqs. 25-34)",
    "reactions_heading": "Reactions at $O_1$, $O_2$, $O_4$ and the driving torque (eqs. 35-40)",
    "tex": {
        "X_O1": "X_{O_1}",
        "Y_O1": "Y_{O_1}",
        "X_O2": "X_{O_2}",
        "Y_O2": "Y_{O_2}",
        "X_O3": "X_{O_3}",
        "Y_O3": "Y_{O_3}",
        "X_O4": "X_{O_4}",
        "Y_O4": "Y_{O_4}",
        "M1": "M_1",
        "F_shx": "F_{sh,x}",
        "F_shy": "F_{sh,y}",
        "M_sh": "M_{sh}",
    },
    "points": (("C1", "C_1"), ("C2", "C_2"), ("C3", "C_3")),
    "symbol_names": {},
}
