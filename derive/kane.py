"""Kane's equations with undetermined multipliers for the cut four-bar (paper, Sec. 2).

Cutting joint O3 splits the linkage into mechanism I (the links with their masses,
torques M*_1..3) and mechanism II (the same links massless, loaded by the O3 force
pair and torques M**_1..3).  The open-constraint coordinates s1..s6 are the
prohibited translations at O1, O2 and O4; with q1..q3 = th1..th3 and q4..q9 = s1..s6
the generalized active and inertia forces (eqs. 19-22) are formed for both
mechanisms, the equations (15)-(18) are written, and only then s = s' = s'' = 0.

The steps follow the paper's Section 2 and the organisation of SymPy's
``KanesMethod``: link kinematics and partial velocities, loads, generalized active
forces, generalized inertia forces, then the solves (joint torques, the O3 force,
the multipliers, the driving torque) and the shaking loads.  Each is one function.

The result is a set of expressions in the plain state symbols of
:mod:`derive.symbols`: the joint reactions, the driving torque M1 and the shaking
force and moment.  Nothing here is evaluated numerically.
"""
from dataclasses import dataclass, field

import sympy as sp

from .symbols import (
    J1, J2, J3, L1, L2, L3, L4, RESPONSES, alpha1, alpha2, alpha3, d1, d2, d3,
    ddth1, ddth2, ddth3, dth1, dth2, dth3, g, m1, m2, m3, th1, th2, th3,
)

t = sp.Symbol("t", real=True)
X_O3, Y_O3 = sp.symbols("X_O3 Y_O3", real=True)
M1s, M2s, M3s = sp.symbols("M1^* M2^* M3^*", real=True)        # mechanism I torques
M1ss, M2ss, M3ss = sp.symbols("M1^** M2^** M3^**", real=True)  # mechanism II torques

MASSES = (m1, m2, m3)
#: Centroidal moments of inertia J_Cp.
INERTIAS = (J1, J2, J3)
#: Number of generalized coordinates: th1..th3 and the open-constraint s1..s6.
N_COORDINATES = 9


@dataclass
class Derivation:
    """Intermediate and final expressions of the derivation.

    Attributes
    ----------
    responses : dict
        Name -> Expr for the 12 responses of :data:`derive.symbols.RESPONSES`
        (N or N*m), in the design symbols, ``g`` and the state symbols.
    multipliers : dict
        ``"lambda1*"`` to ``"lambda6*"`` (mechanism I) and ``"lambda1**"`` to
        ``"lambda6**"`` (mechanism II) -> Expr (eqs. 25-34).
    torques : dict
        The solved joint torques ``M2^*, M3^*, M2^**, M3^**`` (functions of X_O3, Y_O3).
    accelerations : dict
        ``"xC1"`` to ``"yC3"`` -> the mass-centre accelerations at s = 0 (m/s^2).
    open_form : dict
        The responses with X_O3, Y_O3 left as symbols (the form of eqs. 35-40).
    """
    responses: dict = field(default_factory=dict)
    multipliers: dict = field(default_factory=dict)
    torques: dict = field(default_factory=dict)
    accelerations: dict = field(default_factory=dict)
    open_form: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LinkKinematics:
    """Mass-centre motion of the three links in the nine generalized coordinates.

    Every list has one entry per link p = 1, 2, 3 (3x1 matrices); the partial
    velocities have one further index j over the generalized speeds q'_j.
    """
    positions: list                  # r_Cp (m), the paper's Appendix
    velocities: list                 # V_Cp (m/s)
    accelerations: list              # a_Cp (m/s^2)
    angular_velocities: list         # w_p = q'_p e_z (rad/s)
    angular_accelerations: list      # eps_p (rad/s^2)
    partial_velocities: list         # dV_Cp/dq'_j
    partial_angular_velocities: list  # dw_p/dq'_j


@dataclass(frozen=True)
class Loads:
    """Forces through and torques on the three links' mass centres (3x1 matrices)."""
    forces: list
    torques: list


def generalized_coordinates():
    """q1..q3 = th1..th3 (rad) and q4..q9 = s1..s6 (m), as functions of ``t``."""
    return [sp.Function(f"q{j}")(t) for j in range(1, N_COORDINATES + 1)]


def link_kinematics(q) -> LinkKinematics:
    """Mass-centre positions (paper's Appendix), their derivatives, partial velocities."""
    q1, q2, q3, s1, s2, s3, s4, s5, s6 = q
    speeds = [qj.diff(t) for qj in q]
    positions = [
        sp.Matrix([s1 + d1 * sp.cos(q1 + alpha1), s2 + d1 * sp.sin(q1 + alpha1), 0]),
        sp.Matrix([s1 + L1 * sp.cos(q1) + s3 + d2 * sp.cos(q2 + alpha2),
                   s2 + L1 * sp.sin(q1) + s4 + d2 * sp.sin(q2 + alpha2), 0]),
        sp.Matrix([L4 + s5 + d3 * sp.cos(q3 + alpha3), s6 + d3 * sp.sin(q3 + alpha3), 0]),
    ]
    velocities = [r.diff(t) for r in positions]
    angular = [sp.Matrix([0, 0, speeds[p]]) for p in range(3)]
    return LinkKinematics(
        positions=positions,
        velocities=velocities,
        accelerations=[v.diff(t) for v in velocities],
        angular_velocities=angular,
        angular_accelerations=[w.diff(t) for w in angular],
        partial_velocities=[[v.diff(u) for u in speeds] for v in velocities],
        partial_angular_velocities=[[w.diff(u) for u in speeds] for w in angular],
    )


def mechanism_I_loads() -> Loads:
    """Gravity through the mass centres and the joint torques M*_p (eqs. 3-6)."""
    return Loads(
        forces=[sp.Matrix([0, -mp * g, 0]) for mp in MASSES],
        torques=[sp.Matrix([0, 0, M1s - M2s]), sp.Matrix([0, 0, M2s]), sp.Matrix([0, 0, M3s])],
    )


def mechanism_II_loads(q) -> Loads:
    """The O3 force pair moved to C2 and C3 with its couple, torques M**_p (eqs. 7-12)."""
    q2, q3 = q[1], q[2]
    return Loads(
        forces=[sp.zeros(3, 1), sp.Matrix([X_O3, Y_O3, 0]), sp.Matrix([-X_O3, -Y_O3, 0])],
        torques=[
            sp.Matrix([0, 0, M1ss - M2ss]),
            sp.Matrix([0, 0, M2ss + X_O3 * (d2 * sp.sin(q2 + alpha2) - L2 * sp.sin(q2))
                       + Y_O3 * (-d2 * sp.cos(q2 + alpha2) + L2 * sp.cos(q2))]),
            sp.Matrix([0, 0, M3ss + X_O3 * (-d3 * sp.sin(q3 + alpha3) + L3 * sp.sin(q3))
                       - Y_O3 * (-d3 * sp.cos(q3 + alpha3) + L3 * sp.cos(q3))]),
        ],
    )


def _dot(a, b):
    return (a.T * b)[0, 0]


def generalized_active_forces(loads: Loads, kin: LinkKinematics) -> list:
    """Q^a_j = sum_p M_p . dw_p/dq'_j + F_p . dV_Cp/dq'_j, j = 1..9 (eqs. 19, 20)."""
    pv, pw = kin.partial_velocities, kin.partial_angular_velocities
    return [sum(_dot(loads.torques[p], pw[p][j]) + _dot(loads.forces[p], pv[p][j])
                for p in range(3))
            for j in range(N_COORDINATES)]


def generalized_inertia_forces(kin: LinkKinematics) -> list:
    """Q^in_j = -sum_p m_p a_Cp . dV_Cp/dq'_j + J_p eps_p . dw_p/dq'_j (eq. 21).

    Mechanism II is massless: its inertia forces are zero (eq. 22).
    """
    pv, pw = kin.partial_velocities, kin.partial_angular_velocities
    return [-sum(MASSES[p] * _dot(kin.accelerations[p], pv[p][j])
                 + INERTIAS[p] * _dot(kin.angular_accelerations[p], pw[p][j])
                 for p in range(3))
            for j in range(N_COORDINATES)]


def closed_constraints(q):
    """The paper's (.)_0 (eq. 14): a function that sets s = s' = s'' = 0 in an
    expression and writes th_p, th_p', th_p'' as the plain state symbols."""
    angles, rates, accelerations = (th1, th2, th3), (dth1, dth2, dth3), (ddth1, ddth2, ddth3)
    derivatives = {}
    for j in range(3):
        derivatives[q[j].diff(t, 2)] = accelerations[j]
        derivatives[q[j].diff(t)] = rates[j]
    for j in range(3, N_COORDINATES):
        derivatives[q[j].diff(t, 2)] = 0
        derivatives[q[j].diff(t)] = 0
    values = {q[j]: angles[j] for j in range(3)}
    values.update({q[j]: 0 for j in range(3, N_COORDINATES)})

    def at_zero(expr):
        return sp.expand(sp.sympify(expr).subs(derivatives).subs(values))
    return at_zero, values


def solve_joint_torques(eq15, eq17):
    """M*_2, M*_3 from eqs. (15) and M**_2, M**_3 from eqs. (17), i = 2, 3."""
    sol_I = sp.solve([eq15[1], eq15[2]], [M2s, M3s], dict=True)[0]
    sol_II = sp.solve([eq17[1], eq17[2]], [M2ss, M3ss], dict=True)[0]
    return sol_I, sol_II


def solve_O3_force(sol_I, sol_II) -> dict:
    """X_O3, Y_O3 from the passive joints O2, O4 (eqs. 1, 2): M*_p + M**_p = 0."""
    passive = [sp.expand(sol_I[M2s] + sol_II[M2ss]), sp.expand(sol_I[M3s] + sol_II[M3ss])]
    return sp.solve(passive, [X_O3, Y_O3], dict=True)[0]


def multipliers(active_I, inertia_I, active_II, at_zero):
    """lambda_r = -(Q^a + Q^in) of the s_r equation, eqs. (16) and (18), r = 1..6."""
    lam_I = [-at_zero(active_I[3 + r] + inertia_I[3 + r]) for r in range(6)]
    lam_II = [-at_zero(active_II[3 + r]) for r in range(6)]
    return lam_I, lam_II


def driving_torque(eq15, eq17, sol_I, sol_II):
    """M1 = M*_1 + M**_1 from the i = 1 equations of (15) and (17)."""
    M1_I = sp.solve(eq15[0], M1s)[0].subs(M2s, sol_I[M2s])
    M1_II = sp.solve(eq17[0], M1ss)[0].subs(M2ss, sol_II[M2ss])
    return M1_I + M1_II


def shaking_loads(kin: LinkKinematics, at_zero, closed_values):
    """F_sh = -sum m_p a_Cp and M_sh about O1, gravity excluded (the brief's definition).

    Returns the mass-centre accelerations at s = 0 (``"xC1"`` to ``"yC3"``) and
    ``[F_shx, F_shy, M_sh]``.
    """
    acc = {f"{c}C{p + 1}": at_zero(kin.accelerations[p][k])
           for p in range(3) for k, c in enumerate("xy")}
    force = [-sum(MASSES[p] * acc[f"{c}C{p + 1}"] for p in range(3)) for c in "xy"]
    r = [kin.positions[p].subs(closed_values) for p in range(3)]
    ddth = (ddth1, ddth2, ddth3)
    moment = -sum(INERTIAS[p] * ddth[p]
                  + MASSES[p] * (r[p][0] * acc[f"yC{p + 1}"] - r[p][1] * acc[f"xC{p + 1}"])
                  for p in range(3))
    return acc, [*force, moment]


def derive() -> Derivation:
    """Run the paper's Section 2 and return every expression it produces."""
    q = generalized_coordinates()
    kin = link_kinematics(q)
    active_I = generalized_active_forces(mechanism_I_loads(), kin)
    active_II = generalized_active_forces(mechanism_II_loads(q), kin)
    inertia_I = generalized_inertia_forces(kin)
    at_zero, closed_values = closed_constraints(q)

    # Eqs. (15) and (17) for i = 1, 2, 3 (Q^in of mechanism II is zero, eq. 22).
    eq15 = [at_zero(active_I[i] + inertia_I[i]) for i in range(3)]
    eq17 = [at_zero(active_II[i]) for i in range(3)]
    sol_I, sol_II = solve_joint_torques(eq15, eq17)
    o3 = solve_O3_force(sol_I, sol_II)
    lam_I, lam_II = multipliers(active_I, inertia_I, active_II, at_zero)
    M1 = driving_torque(eq15, eq17, sol_I, sol_II)
    acc, shaking = shaking_loads(kin, at_zero, closed_values)

    # Reactions (35-40): the sums of the two mechanisms' multipliers.
    react_open = [sp.sympify(lam_I[r] + lam_II[r]) for r in range(6)]
    react = [e.subs(o3) for e in react_open]
    values = [*react[:4], o3[X_O3], o3[Y_O3], *react[4:], M1.subs(o3), *shaking]
    out = Derivation()
    out.open_form = dict(zip(RESPONSES[:9], [*react_open[:4], X_O3, Y_O3, *react_open[4:], M1]))
    out.responses = dict(zip(RESPONSES, values))
    out.multipliers = {f"lambda{r + 1}*": lam_I[r] for r in range(6)}
    out.multipliers.update({f"lambda{r + 1}**": lam_II[r] for r in range(6)})
    out.torques = {M2s: sol_I[M2s], M3s: sol_I[M3s], M2ss: sol_II[M2ss], M3ss: sol_II[M3ss]}
    out.accelerations = acc
    return out
