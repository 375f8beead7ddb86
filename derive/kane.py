"""Kane's equations with undetermined multipliers for the cut four-bar (paper, Sec. 2).

Cutting joint O3 splits the linkage into mechanism I (the links with their masses,
torques M*_1..3) and mechanism II (the same links massless, loaded by the O3 force
pair and torques M**_1..3).  The open-constraint coordinates s1..s6 are the
prohibited translations at O1, O2 and O4; with q1..q3 = th1..th3 and q4..q9 = s1..s6
the generalized active and inertia forces (eqs. 19-22) are formed for both
mechanisms, the equations (15)-(18) are written, and only then s = s' = s'' = 0.

The result is a set of expressions in the plain state symbols of
:mod:`derive.symbols`: the joint reactions, the driving torque M1 and the shaking
force and moment.  Nothing here is evaluated numerically.
"""
from dataclasses import dataclass, field

import sympy as sp

from .symbols import (
    DESIGN, J1, J2, J3, L1, L2, L3, L4, RESPONSES, alpha1, alpha2, alpha3, d1, d2, d3,
    ddth1, ddth2, ddth3, dth1, dth2, dth3, g, m1, m2, m3, th1, th2, th3,
)

t = sp.Symbol("t", real=True)
X_O3, Y_O3 = sp.symbols("X_O3 Y_O3", real=True)
M1s, M2s, M3s = sp.symbols("M1^* M2^* M3^*", real=True)        # mechanism I torques
M1ss, M2ss, M3ss = sp.symbols("M1^** M2^** M3^**", real=True)  # mechanism II torques


@dataclass
class Derivation:
    """Intermediate and final expressions of the derivation.

    Attributes
    ----------
    responses : dict
        name -> Expr for the 12 responses of :data:`derive.symbols.RESPONSES`
        (N or N*m) in the design symbols, ``g`` and the state symbols.
    multipliers : dict
        ``"lambda1*"``.. ``"lambda6**"`` -> Expr (eqs. 25-34).
    torques : dict
        The solved joint torques ``M2^*, M3^*, M2^**, M3^**`` (functions of X_O3, Y_O3).
    accelerations : dict
        ``"xC1"`` .. ``"yC3"`` -> the mass-centre accelerations at s = 0 (m/s^2).
    open_form : dict
        The responses with X_O3, Y_O3 left as symbols (the form of eqs. 35-40).
    """
    responses: dict = field(default_factory=dict)
    multipliers: dict = field(default_factory=dict)
    torques: dict = field(default_factory=dict)
    accelerations: dict = field(default_factory=dict)
    open_form: dict = field(default_factory=dict)


def _coordinates():
    q = [sp.Function(f"q{j}")(t) for j in range(1, 10)]
    return q, q[:3], q[3:]


def _state_map(q):
    """Replace q(t) and its derivatives by the plain state symbols, s = s' = s'' = 0."""
    th = (th1, th2, th3)
    dth = (dth1, dth2, dth3)
    ddth = (ddth1, ddth2, ddth3)
    m = {}
    for j in range(3):
        m[q[j].diff(t, 2)] = ddth[j]
        m[q[j].diff(t)] = dth[j]
    for j in range(3, 9):
        m[q[j].diff(t, 2)] = 0
        m[q[j].diff(t)] = 0
    m2 = {q[j]: th[j] for j in range(3)}
    m2.update({q[j]: 0 for j in range(3, 9)})
    return m, m2


def derive() -> Derivation:
    """Run the paper's Section 2 and return every expression it produces."""
    q, (q1, q2, q3), (s1_, s2_, s3_, s4_, s5_, s6_) = _coordinates()
    qd = [qi.diff(t) for qi in q]

    # Appendix: mass-centre coordinates with the open-constraint coordinates.
    rC = [
        sp.Matrix([s1_ + d1 * sp.cos(q1 + alpha1), s2_ + d1 * sp.sin(q1 + alpha1), 0]),
        sp.Matrix([s1_ + L1 * sp.cos(q1) + s3_ + d2 * sp.cos(q2 + alpha2),
                   s2_ + L1 * sp.sin(q1) + s4_ + d2 * sp.sin(q2 + alpha2), 0]),
        sp.Matrix([L4 + s5_ + d3 * sp.cos(q3 + alpha3), s6_ + d3 * sp.sin(q3 + alpha3), 0]),
    ]
    VC = [r.diff(t) for r in rC]
    aC = [v.diff(t) for v in VC]
    w = [sp.Matrix([0, 0, qd[p]]) for p in range(3)]
    eps = [wp.diff(t) for wp in w]
    mass = (m1, m2, m3)
    inertia = (J1, J2, J3)

    # Partial velocities and partial angular velocities w.r.t. q'_j.
    pV = [[VC[p].diff(qd[j]) for j in range(9)] for p in range(3)]
    pw = [[w[p].diff(qd[j]) for j in range(9)] for p in range(3)]

    # Mechanism I loads (eqs. 3-6).
    F_I = [sp.Matrix([0, -mp * g, 0]) for mp in mass]
    M_I = [sp.Matrix([0, 0, M1s - M2s]), sp.Matrix([0, 0, M2s]), sp.Matrix([0, 0, M3s])]
    # Mechanism II loads (eqs. 7-12): the O3 force pair moved to C2 and C3 with its couple.
    F_II = [sp.zeros(3, 1), sp.Matrix([X_O3, Y_O3, 0]), sp.Matrix([-X_O3, -Y_O3, 0])]
    M_II = [
        sp.Matrix([0, 0, M1ss - M2ss]),
        sp.Matrix([0, 0, M2ss + X_O3 * (d2 * sp.sin(q2 + alpha2) - L2 * sp.sin(q2))
                   + Y_O3 * (-d2 * sp.cos(q2 + alpha2) + L2 * sp.cos(q2))]),
        sp.Matrix([0, 0, M3ss + X_O3 * (-d3 * sp.sin(q3 + alpha3) + L3 * sp.sin(q3))
                   - Y_O3 * (-d3 * sp.cos(q3 + alpha3) + L3 * sp.cos(q3))]),
    ]

    def dot(a, b):
        return (a.T * b)[0, 0]

    # Generalized active (19, 20) and inertia (21, 22) forces.
    Qa_I = [sum(dot(M_I[p], pw[p][j]) + dot(F_I[p], pV[p][j]) for p in range(3)) for j in range(9)]
    Qa_II = [sum(dot(M_II[p], pw[p][j]) + dot(F_II[p], pV[p][j]) for p in range(3)) for j in range(9)]
    Qin_I = [-sum(mass[p] * dot(aC[p], pV[p][j]) + inertia[p] * dot(eps[p], pw[p][j])
                  for p in range(3)) for j in range(9)]

    dmap, qmap = _state_map(q)

    def at_zero(e):
        """The paper's (.)_0: evaluate with s = s' = s'' = 0 (eq. 14)."""
        return sp.expand(sp.sympify(e).subs(dmap).subs(qmap))

    # Eqs. (15) and (17) for i = 1, 2, 3 (Q^in of mechanism II is zero, eq. 22).
    eq15 = [at_zero(Qa_I[i] + Qin_I[i]) for i in range(3)]
    eq17 = [at_zero(Qa_II[i]) for i in range(3)]
    sol_I = sp.solve([eq15[1], eq15[2]], [M2s, M3s], dict=True)[0]
    sol_II = sp.solve([eq17[1], eq17[2]], [M2ss, M3ss], dict=True)[0]

    # Passive joints O2, O4 (eqs. 1, 2) fix the O3 force.
    passive = [sp.expand(sol_I[M2s] + sol_II[M2ss]), sp.expand(sol_I[M3s] + sol_II[M3ss])]
    sol_O3 = sp.solve(passive, [X_O3, Y_O3], dict=True)[0]
    xo3, yo3 = sol_O3[X_O3], sol_O3[Y_O3]

    # Multipliers from (16) and (18): lambda_r = -(Q^a + Q^in) of the s_r equation.
    lam_I = [-at_zero(Qa_I[3 + r] + Qin_I[3 + r]) for r in range(6)]
    lam_II = [-at_zero(Qa_II[3 + r]) for r in range(6)]

    # Driving torque: M1 = M1* + M1**, from the i = 1 equations of (15) and (17).
    M1_I = sp.solve(eq15[0], M1s)[0].subs(M2s, sol_I[M2s])
    M1_II = sp.solve(eq17[0], M1ss)[0].subs(M2ss, sol_II[M2ss])
    M1 = M1_I + M1_II

    o3 = {X_O3: xo3, Y_O3: yo3}
    react_open = [sp.sympify(lam_I[r] + lam_II[r]) for r in range(6)]
    react = [e.subs(o3) for e in react_open]

    acc = {f"{c}C{p + 1}": at_zero(aC[p][k]) for p in range(3) for k, c in enumerate("xy")}
    # Shaking force and moment about O1, gravity excluded (the brief's definition).
    Fsh = [-sum(mass[p] * acc[f"{c}C{p + 1}"] for p in range(3)) for c in "xy"]
    rC0 = [rC[p].subs(qmap) for p in range(3)]
    ddth = (ddth1, ddth2, ddth3)
    Msh = -sum(inertia[p] * ddth[p]
               + mass[p] * (rC0[p][0] * acc[f"yC{p + 1}"] - rC0[p][1] * acc[f"xC{p + 1}"])
               for p in range(3))

    values = [react[0], react[1], react[2], react[3], xo3, yo3, react[4], react[5],
              M1.subs(o3), Fsh[0], Fsh[1], Msh]
    out = Derivation()
    out.open_form = dict(zip(RESPONSES[:9], [*react_open[:4], X_O3, Y_O3, *react_open[4:], M1]))
    out.responses = dict(zip(RESPONSES, values))
    out.multipliers = {f"lambda{r + 1}*": lam_I[r] for r in range(6)}
    out.multipliers.update({f"lambda{r + 1}**": lam_II[r] for r in range(6)})
    out.torques = {M2s: sol_I[M2s], M3s: sol_I[M3s], M2ss: sol_II[M2ss], M3ss: sol_II[M3ss]}
    out.accelerations = acc
    return out
