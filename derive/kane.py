"""Kane's equations with undetermined multipliers for a cut linkage (paper, Sec. 2).

Cutting one joint of every loop leaves an open tree and splits the linkage into
mechanism I (the links with their masses, loaded by gravity and the generalized
forces M*_1..n along the n motion coordinates of the tree) and mechanism II (the
same links massless, loaded by the cut joints' force pairs and M**_1..n).  A
one-degree-of-freedom linkage with k loops cut at k pin (or slider) joints has
n = 1 + 2k motion coordinates: the driven crank q1 and 2k passive ones, whose
joints carry no actuator, M*_p + M**_p = 0, which gives the 2k cut force components.
Open-constraint coordinates s_r are the prohibited motions at the other joints (for
the four-bar the translations at O1, O2 and O4; for the slider-crank at O1, A and off
the slider's guide); with q1..qn the motion coordinates and q_{n+1}.. the s_r, the
generalized active and inertia forces (eqs. 19-22) are formed for both mechanisms,
the equations (15)-(18) are written, and only then s = s' = s'' = 0.

The steps follow the paper's Section 2 and the organisation of SymPy's
``KanesMethod``: link kinematics and partial velocities, loads, generalized active
forces, generalized inertia forces, then the solves (passive joint actions, the cut
forces, the multipliers, the driving torque) and the shaking loads.  Each is one
function and is written once; what a linkage is (coordinates, bodies, loads, the
cuts) comes from its module in :mod:`derive.linkages`, checked by
:func:`check_linkage` before anything is derived.

The result is a set of expressions in the linkage's plain state symbols: the joint
reactions, the driving torque M1 and the shaking force and moment.  Nothing here is
evaluated numerically.
"""

from dataclasses import dataclass, field

import sympy as sp

from . import DeriveError

t = sp.Symbol("t", real=True)

#: The last three responses of every linkage: the shaking force and moment.
SHAKING = ("F_shx", "F_shy", "M_sh")


@dataclass
class Derivation:
    """Intermediate and final expressions of the derivation.

    Attributes
    ----------
    responses : dict
        Name -> Expr for the responses of the linkage's ``RESPONSES`` (N or N*m),
        in the design symbols, ``g`` and the state symbols.
    multipliers : dict
        ``"lambda1*"``... (mechanism I) and ``"lambda1**"``... (mechanism II), one
        per open-constraint coordinate -> Expr (eqs. 25-34).
    torques : dict
        The solved passive joint actions (four-bar: ``M2^*, M3^*, M2^**, M3^**``),
        functions of the cut forces.
    accelerations : dict
        ``"xC1"``, ``"yC1"``, ... -> the mass-centre accelerations at s = 0 (m/s^2).
    open_form : dict
        The reactions and the driving torque with the cut forces left as symbols
        (the form of eqs. 35-40).
    """

    responses: dict = field(default_factory=dict)
    multipliers: dict = field(default_factory=dict)
    torques: dict = field(default_factory=dict)
    accelerations: dict = field(default_factory=dict)
    open_form: dict = field(default_factory=dict)


@dataclass(frozen=True)
class LinkKinematics:
    """Mass-centre motion of the bodies in the generalized coordinates.

    Every list has one entry per body p = 1, 2, ... (3x1 matrices); the partial
    velocities have one further index j over the generalized speeds q'_j.
    """

    positions: list  # r_Cp (m), the paper's Appendix
    velocities: list  # V_Cp (m/s)
    accelerations: list  # a_Cp (m/s^2)
    angular_velocities: list  # w_p = q'_p e_z (rad/s), zero for a slider
    angular_accelerations: list  # eps_p (rad/s^2)
    partial_velocities: list  # dV_Cp/dq'_j
    partial_angular_velocities: list  # dw_p/dq'_j


@dataclass(frozen=True)
class Loads:
    """Forces through and torques on the bodies' mass centres (3x1 matrices)."""

    forces: list
    torques: list


def cut_forces(linkage) -> tuple:
    """The cut force components, flat: (X, Y) of each cut joint in turn."""
    return tuple(s for pair in linkage.CUTS for s in pair)


def check_linkage(linkage) -> None:
    """Fail unless the linkage module's parts fit together (the checks KanesMethod
    makes of its inputs): one generalized force per motion coordinate and
    mechanism, one passive joint equation per cut force component, every cut
    force and multiplier placed once among the reactions, and the responses laid
    out as reactions, the driving torque, then :data:`SHAKING`.

    Raises
    ------
    DeriveError
        Naming what does not fit.
    """
    n, cut = len(linkage.POSITIONS), cut_forces(linkage)
    problems = []
    if {len(x) for x in (linkage.RATES, linkage.ACCELERATIONS, linkage.ACTUATORS_I, linkage.ACTUATORS_II)} != {n}:
        problems.append(f"{n} motion coordinates need as many rates, accelerations and ACTUATORS_I/II")
    if any(len(pair) not in (1, 2) for pair in linkage.CUTS):
        problems.append("every cut has a force pair (X, Y) at a pin, or one component at a higher pair")
    if len(cut) != n - 1:
        problems.append(f"{n - 1} passive joint equations for {len(cut)} cut force components")
    if not len(linkage.MASSES) == len(linkage.INERTIAS) == len(linkage.ROTATIONS):
        problems.append("one mass, inertia and rotation per body")
    placed = [k for k in linkage.REACTIONS if isinstance(k, sp.Symbol)]
    if sorted(placed, key=str) != sorted(cut, key=str):
        problems.append("REACTIONS must place every cut force component once")
    if sorted(k for k in linkage.REACTIONS if not isinstance(k, sp.Symbol)) != list(range(linkage.N_OPEN)):
        problems.append(f"REACTIONS must place every multiplier 0..{linkage.N_OPEN - 1} once")
    if len(linkage.RESPONSES) != len(linkage.REACTIONS) + 1 + len(SHAKING) or linkage.RESPONSES[-3:] != SHAKING:
        problems.append("RESPONSES: the reactions, the driving torque, then " + " ".join(SHAKING))
    if problems:
        raise DeriveError(f"linkage {linkage.TITLE}: " + "; ".join(problems))


def n_coordinates(linkage) -> int:
    """The motion coordinates and the open-constraint ones."""
    return len(linkage.POSITIONS) + linkage.N_OPEN


def generalized_coordinates(linkage):
    """q1..qn (the motion coordinates: rad, or m for a slider) and q_{n+1}.. = s1..
    (m), as functions of ``t``."""
    return [sp.Function(f"q{j}")(t) for j in range(1, n_coordinates(linkage) + 1)]


def link_kinematics(q, linkage) -> LinkKinematics:
    """Mass-centre positions (paper's Appendix), their derivatives, partial velocities."""
    speeds = [qj.diff(t) for qj in q]
    positions = linkage.mass_centres(q)
    velocities = [r.diff(t) for r in positions]
    angular = [sp.zeros(3, 1) if k is None else sp.Matrix([0, 0, speeds[k]]) for k in linkage.ROTATIONS]
    return LinkKinematics(
        positions=positions,
        velocities=velocities,
        accelerations=[v.diff(t) for v in velocities],
        angular_velocities=angular,
        angular_accelerations=[w.diff(t) for w in angular],
        partial_velocities=[[v.diff(u) for u in speeds] for v in velocities],
        partial_angular_velocities=[[w.diff(u) for u in speeds] for w in angular],
    )


def mechanism_I_loads(linkage) -> Loads:
    """Gravity through the mass centres and the generalized forces M*_p (eqs. 3-6)."""
    return Loads(*linkage.loads_I())


def mechanism_II_loads(q, linkage) -> Loads:
    """The cut force pairs moved to the mass centres with their couples, M**_p (eqs. 7-12)."""
    return Loads(*linkage.loads_II(q))


def _dot(a, b):
    return (a.T * b)[0, 0]


def generalized_active_forces(loads: Loads, kin: LinkKinematics) -> list:
    """Q^a_j = sum_p M_p . dw_p/dq'_j + F_p . dV_Cp/dq'_j, every j (eqs. 19, 20)."""
    pv, pw = kin.partial_velocities, kin.partial_angular_velocities
    return [
        sum(_dot(loads.torques[p], pw[p][j]) + _dot(loads.forces[p], pv[p][j]) for p in range(len(loads.forces)))
        for j in range(len(pv[0]))
    ]


def generalized_inertia_forces(kin: LinkKinematics, linkage) -> list:
    """Q^in_j = -sum_p m_p a_Cp . dV_Cp/dq'_j + J_p eps_p . dw_p/dq'_j (eq. 21).

    Mechanism II is massless: its inertia forces are zero (eq. 22).
    """
    pv, pw = kin.partial_velocities, kin.partial_angular_velocities
    masses, inertias = linkage.MASSES, linkage.INERTIAS
    return [
        -sum(
            masses[p] * _dot(kin.accelerations[p], pv[p][j])
            + inertias[p] * _dot(kin.angular_accelerations[p], pw[p][j])
            for p in range(len(masses))
        )
        for j in range(len(pv[0]))
    ]


def closed_constraints(q, linkage):
    """The paper's (.)_0 (eq. 14): a function that sets s = s' = s'' = 0 in an
    expression and writes q_p, q_p', q_p'' (p = 1..n) as the plain state symbols."""
    n = len(linkage.POSITIONS)
    derivatives = {}
    for j in range(n):
        derivatives[q[j].diff(t, 2)] = linkage.ACCELERATIONS[j]
        derivatives[q[j].diff(t)] = linkage.RATES[j]
    for j in range(n, len(q)):
        derivatives[q[j].diff(t, 2)] = 0
        derivatives[q[j].diff(t)] = 0
    values = {q[j]: linkage.POSITIONS[j] for j in range(n)}
    values.update({q[j]: 0 for j in range(n, len(q))})

    def at_zero(expr):
        return sp.expand(sp.sympify(expr).subs(derivatives).subs(values))

    return at_zero, values


def solve_joint_torques(eq15, eq17, linkage):
    """The passive joints' actions: from eqs. (15) for mechanism I's and from eqs.
    (17) for mechanism II's, i = 2..n (four-bar: M*_2, M*_3, M**_2, M**_3)."""
    sol_I = sp.solve(list(eq15[1:]), list(linkage.ACTUATORS_I[1:]), dict=True)[0]
    sol_II = sp.solve(list(eq17[1:]), list(linkage.ACTUATORS_II[1:]), dict=True)[0]
    return sol_I, sol_II


def solve_cut_forces(sol_I, sol_II, linkage) -> dict:
    """The cut forces from the passive joints (eqs. 1, 2): M*_p + M**_p = 0 for
    p = 2..n, linear in the 2k cut force components (four-bar: X_O3, Y_O3)."""
    passive = [sp.expand(sol_I[a] + sol_II[b]) for a, b in zip(linkage.ACTUATORS_I[1:], linkage.ACTUATORS_II[1:])]
    solutions = sp.solve(passive, list(cut_forces(linkage)), dict=True)
    if len(solutions) != 1 or len(solutions[0]) != len(passive):
        raise DeriveError(f"linkage {linkage.TITLE}: the passive joints do not determine the cut forces")
    return solutions[0]


def multipliers(active_I, inertia_I, active_II, at_zero, linkage):
    """lambda_r = -(Q^a + Q^in) of the s_r equation, eqs. (16) and (18), every r."""
    n = len(linkage.POSITIONS)
    lam_I = [-at_zero(active_I[n + r] + inertia_I[n + r]) for r in range(linkage.N_OPEN)]
    lam_II = [-at_zero(active_II[n + r]) for r in range(linkage.N_OPEN)]
    return lam_I, lam_II


def driving_torque(eq15, eq17, sol_I, sol_II, linkage):
    """M1 = M*_1 + M**_1 from the i = 1 equations of (15) and (17), with the solved
    actions of whichever passive joints the crank's equation involves (four-bar: M_2)."""
    M1_I = sp.solve(eq15[0], linkage.ACTUATORS_I[0])[0].subs(sol_I)
    M1_II = sp.solve(eq17[0], linkage.ACTUATORS_II[0])[0].subs(sol_II)
    return M1_I + M1_II


def shaking_loads(kin: LinkKinematics, at_zero, closed_values, linkage):
    """F_sh = -sum m_p a_Cp and M_sh about O1, gravity excluded (the brief's definition).

    Returns the mass-centre accelerations at s = 0 (``"xC1"``, ``"yC1"``, ...) and
    ``[F_shx, F_shy, M_sh]``.
    """
    masses, inertias, n = linkage.MASSES, linkage.INERTIAS, len(linkage.MASSES)
    acc = {f"{c}C{p + 1}": at_zero(kin.accelerations[p][k]) for p in range(n) for k, c in enumerate("xy")}
    force = [-sum(masses[p] * acc[f"{c}C{p + 1}"] for p in range(n)) for c in "xy"]
    r = [kin.positions[p].subs(closed_values) for p in range(n)]
    ddth = [0 if k is None else linkage.ACCELERATIONS[k] for k in linkage.ROTATIONS]
    moment = -sum(
        inertias[p] * ddth[p] + masses[p] * (r[p][0] * acc[f"yC{p + 1}"] - r[p][1] * acc[f"xC{p + 1}"])
        for p in range(n)
    )
    return acc, [*force, moment]


def derive(linkage) -> Derivation:
    """Run the paper's Section 2 on ``linkage`` and return every expression it produces."""
    check_linkage(linkage)
    q = generalized_coordinates(linkage)
    kin = link_kinematics(q, linkage)
    active_I = generalized_active_forces(mechanism_I_loads(linkage), kin)
    active_II = generalized_active_forces(mechanism_II_loads(q, linkage), kin)
    inertia_I = generalized_inertia_forces(kin, linkage)
    at_zero, closed_values = closed_constraints(q, linkage)

    # Eqs. (15) and (17) for i = 1..n (Q^in of mechanism II is zero, eq. 22).
    n = len(linkage.POSITIONS)
    eq15 = [at_zero(active_I[i] + inertia_I[i]) for i in range(n)]
    eq17 = [at_zero(active_II[i]) for i in range(n)]
    sol_I, sol_II = solve_joint_torques(eq15, eq17, linkage)
    cut = solve_cut_forces(sol_I, sol_II, linkage)
    lam_I, lam_II = multipliers(active_I, inertia_I, active_II, at_zero, linkage)
    M1 = driving_torque(eq15, eq17, sol_I, sol_II, linkage)
    acc, shaking = shaking_loads(kin, at_zero, closed_values, linkage)

    # Reactions (35-40): the sums of the two mechanisms' multipliers, and the cut forces;
    # the driving torque follows them in RESPONSES (check_linkage).
    react_open = [sp.sympify(lam_I[r] + lam_II[r]) for r in range(linkage.N_OPEN)]
    layout = [k if isinstance(k, sp.Symbol) else react_open[k] for k in linkage.REACTIONS]
    values = [sp.sympify(e).subs(cut) for e in layout]
    names = linkage.RESPONSES
    out = Derivation()
    out.open_form = dict(zip(names[: len(layout) + 1], [*layout, M1]))
    out.responses = dict(zip(names, [*values, M1.subs(cut), *shaking]))
    out.multipliers = {f"lambda{r + 1}*": lam_I[r] for r in range(linkage.N_OPEN)}
    out.multipliers.update({f"lambda{r + 1}**": lam_II[r] for r in range(linkage.N_OPEN)})
    out.torques = {**{a: sol_I[a] for a in linkage.ACTUATORS_I[1:]}, **{a: sol_II[a] for a in linkage.ACTUATORS_II[1:]}}
    out.accelerations = acc
    return out
