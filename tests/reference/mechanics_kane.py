"""sympy.physics.mechanics (Kane's method) reference for the four-bar linkage.

A second, independent test oracle (it imports nothing from ``derive/`` or
``fourbar``). The model follows the idea of SymPy's four-bar tutorial,
section "Revealing noncontributing forces": auxiliary generalized speeds
(``u_auxiliary`` of :class:`~sympy.physics.mechanics.KanesMethod`) give the
joint points fictitious velocities so that Kane's auxiliary equations expose
the joint reactions, which otherwise do no work.

Model
-----
Generalized coordinates ``q1, q2, q3`` are the absolute link angles
``theta1..3`` (rad) with speeds ``u_p = q_p'``; ``u1`` is independent,
``u2, u3`` are dependent through the two velocity constraints closing the
loop at O3. Eight auxiliary speeds (m/s):

* ``w1, w2``: velocity of link 1's point O1 (ground -> link 1);
* ``w3, w4``: velocity of link 2's O2 relative to link 1's O2;
* ``w5, w6``: velocity of link 2's O3 relative to link 3's O3 (loop joint,
  enters through the velocity constraints, as in the tutorial);
* ``w7, w8``: velocity of link 3's point O4 (ground -> link 3).

The loads are the unknown joint forces, applied as action/reaction pairs
(``F_2`` on link 2 and ``-F_2`` on link 1 at O2, ``F_3`` on link 2 and
``-F_3`` on link 3 at O3, ``F_1`` and ``F_4`` by the ground), the motor
torque ``M1`` on link 1 and gravity. With the auxiliary speeds the joint
force pairs have nonzero partial velocities, so the 8 auxiliary equations
plus the single Kane equation for ``u1`` form a linear system for the 9
unknowns ``X_O1 .. Y_O4, M1``. ``M1`` is the generalized force that keeps
the prescribed ``theta1''`` (any value; 0 in the paper).

The symbolic model is built once (:func:`build`, cached) and the linear
system ``A z = b`` is lambdified; :func:`evaluate` solves it numerically.
"""

import functools

import numpy as np
import sympy as sp
from sympy.physics.mechanics import KanesMethod, Point, ReferenceFrame, RigidBody, dynamicsymbols, inertia

__all__ = ["RESPONSES", "build", "evaluate"]

RESPONSES = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh")


def _adjugate_solve(A, rhs):
    """Solve the (2x2) dependent-speed system as adj(A) rhs / det(A).

    SymPy's default ``'LU'`` solver pivots on a symbolic entry, here
    ``-L2 sin(q2)``, and so divides by it: the resulting expressions are 0/0
    wherever that entry vanishes (e.g. a horizontal coupler) and lose all
    accuracy near it, although the linkage is regular there. The adjugate
    form divides only by ``det = L2 L3 sin(q2 - q3)``, which vanishes only at
    true toggle positions.
    """
    return A.adjugate() * rhs / A.det()


@functools.cache
def build():
    """Build the Kane model and lambdify it (cached; a few seconds).

    Returns
    -------
    dict
        ``"A"``: callable ``(p, s) -> ndarray (9, 9)``, ``"b"``: callable
        ``(p, s) -> ndarray (9,)`` for the unknowns ``(X_O1, Y_O1, X_O2, Y_O2,
        X_O3, Y_O3, X_O4, Y_O4, M1)``; ``"shaking"``: callable ``(p, s) ->
        (3,)`` giving ``F_shx, F_shy, M_sh``; ``"constraints"``: callable
        ``(p, s) -> (2,)`` giving the velocity-constraint residual (m/s).
        ``p`` is the design vector (16,) followed by ``g``; ``s`` is
        ``(theta1..3, dtheta1..3, ddtheta1..3)``, shape (9,).
    """
    # Our own symbols (independent of derive/symbols.py).
    L1, L2, L3, L4 = sp.symbols("ell1:5", positive=True)
    a1, a2, a3 = sp.symbols("alph1:4", real=True)
    m1, m2, m3 = sp.symbols("mass1:4", positive=True)
    J1, J2, J3 = sp.symbols("Jc1:4", positive=True)
    d1, d2, d3 = sp.symbols("dist1:4", nonnegative=True)
    g = sp.symbols("grav", positive=True)
    params = (L1, L2, L3, L4, a1, a2, a3, m1, m2, m3, J1, J2, J3, d1, d2, d3, g)

    q = dynamicsymbols("q1:4")
    u = dynamicsymbols("u1:4")
    w = dynamicsymbols("w1:9")
    t = dynamicsymbols._t
    unknowns = sp.symbols("X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1")
    X1, Y1, X2, Y2, X3, Y3, X4, Y4, M1 = unknowns

    N = ReferenceFrame("N")
    A = [N.orientnew(f"A{p + 1}", "Axis", (q[p], N.z)) for p in range(3)]
    for p in range(3):
        A[p].set_ang_vel(N, u[p] * N.z)

    def on_body(base, name, frame, r):
        """Point fixed on ``frame`` at ``r`` from ``base`` (velocity by
        rigid-body kinematics from the base point's velocity)."""
        P = base.locatenew(name, r)
        P.set_vel(N, base.vel(N) + frame.ang_vel_in(N).cross(r))
        return P

    O = Point("O")  # fixed origin = ground's O1
    O.set_vel(N, 0)
    # Link 1: O1 carries the auxiliary velocity w1, w2.
    O1 = O.locatenew("O1", 0)
    O1.set_vel(N, w[0] * N.x + w[1] * N.y)
    C1 = on_body(O1, "C1", A[0], d1 * (sp.cos(a1) * A[0].x + sp.sin(a1) * A[0].y))
    O2a = on_body(O1, "O2a", A[0], L1 * A[0].x)
    # Link 2: its O2 moves relative to link 1's O2 with w3, w4.
    O2b = O2a.locatenew("O2b", 0)
    O2b.set_vel(N, O2a.vel(N) + w[2] * N.x + w[3] * N.y)
    C2 = on_body(O2b, "C2", A[1], d2 * (sp.cos(a2) * A[1].x + sp.sin(a2) * A[1].y))
    O3b = on_body(O2b, "O3b", A[1], L2 * A[1].x)
    # Link 3: O4 carries w7, w8.
    O4 = O.locatenew("O4", L4 * N.x)
    O4.set_vel(N, w[6] * N.x + w[7] * N.y)
    C3 = on_body(O4, "C3", A[2], d3 * (sp.cos(a3) * A[2].x + sp.sin(a3) * A[2].y))
    O3c = on_body(O4, "O3c", A[2], L3 * A[2].x)

    # Loop closure in velocity form; w5, w6 = v(O3 of 2) - v(O3 of 3).
    rel = O3b.vel(N) - O3c.vel(N) - (w[4] * N.x + w[5] * N.y)
    vel_con = [rel.dot(N.x), rel.dot(N.y)]

    bodies = [
        RigidBody(f"link{p + 1}", C, A[p], mp, (inertia(A[p], 0, 0, Jp), C))
        for p, (C, mp, Jp) in enumerate(((C1, m1, J1), (C2, m2, J2), (C3, m3, J3)))
    ]
    F1 = X1 * N.x + Y1 * N.y
    F2 = X2 * N.x + Y2 * N.y
    F3 = X3 * N.x + Y3 * N.y
    F4 = X4 * N.x + Y4 * N.y
    loads = [
        (O1, F1),  # ground on link 1
        (O2b, F2),
        (O2a, -F2),  # link 1 on link 2, and reaction
        (O3b, F3),
        (O3c, -F3),  # link 3 on link 2, and reaction
        (O4, F4),  # ground on link 3
        (A[0], M1 * N.z),  # motor torque on the crank
        (C1, -m1 * g * N.y),
        (C2, -m2 * g * N.y),
        (C3, -m3 * g * N.y),
    ]

    kane = KanesMethod(
        N,
        q_ind=q,
        u_ind=[u[0]],
        u_dependent=u[1:],
        kd_eqs=[q[p].diff(t) - u[p] for p in range(3)],
        velocity_constraints=vel_con,
        u_auxiliary=w,
        constraint_solver=_adjugate_solve,
    )
    fr, frstar = kane.kanes_equations(bodies, loads)
    eqs = fr + frstar  # 1 Kane equation + 8 auxiliary ones

    # Replace the time functions by plain state symbols.
    th = sp.symbols("th1:4")
    dth = sp.symbols("dth1:4")
    ddth = sp.symbols("ddth1:4")
    state = th + dth + ddth
    to_state = {}
    for p in range(3):
        to_state[u[p].diff(t)] = ddth[p]
        to_state[q[p].diff(t)] = dth[p]
    zero_w = {wi: 0 for wi in w}
    zero_w.update({wi.diff(t): 0 for wi in w})
    to_plain = {**{u[p]: dth[p] for p in range(3)}, **{q[p]: th[p] for p in range(3)}}

    def plain(expr):
        return expr.xreplace(to_state).xreplace(zero_w).xreplace(to_plain)

    eqs = sp.Matrix([plain(e) for e in eqs])
    Amat, bvec = sp.linear_eq_to_matrix(list(eqs), list(unknowns))

    # Shaking force and moment from the model's own accelerations.
    Fsh = sp.S(0) * N.x
    Msh = sp.S(0)
    for body, Jp, upd in zip(bodies, (J1, J2, J3), u):
        acc = body.masscenter.acc(N)
        ma = body.mass * acc
        Fsh -= ma
        r = body.masscenter.pos_from(O)
        Msh -= Jp * upd.diff(t) + r.cross(ma).dot(N.z)
    shaking = [plain(Fsh.dot(N.x)), plain(Fsh.dot(N.y)), plain(Msh)]
    con = [plain(c) for c in vel_con]

    args = (params, state)
    return {
        "A": sp.lambdify(args, Amat, modules="numpy", cse=True),
        "b": sp.lambdify(args, bvec, modules="numpy", cse=True),
        "shaking": sp.lambdify(args, shaking, modules="numpy", cse=True),
        "constraints": sp.lambdify(args, con, modules="numpy", cse=True),
        "unknowns": tuple(str(z) for z in unknowns),
    }


def evaluate(x, th, dth, ddth, g=9.81):
    """The 12 responses at one instant from the Kane model.

    Parameters
    ----------
    x : array_like, shape (16,)
        Design vector ``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1
        d2 d3`` (SI units).
    th, dth, ddth : array_like, shape (3,)
        Absolute angles ``theta1..3`` (rad), rates (rad/s), accelerations
        (rad/s^2); must satisfy the loop closure and its derivatives.
    g : float, optional
        Gravity along -y, m/s^2.

    Returns
    -------
    dict
        Response name (see :data:`RESPONSES`) -> float; N or N m.
    """
    model = build()
    p = tuple(np.asarray(x, dtype=float)) + (float(g),)
    s = tuple(np.concatenate([np.asarray(v, dtype=float).reshape(3) for v in (th, dth, ddth)]))
    A = np.asarray(model["A"](p, s), dtype=float)
    b = np.asarray(model["b"](p, s), dtype=float).reshape(9)
    z = np.linalg.solve(A, b)
    sh = np.asarray(model["shaking"](p, s), dtype=float).reshape(3)
    return dict(zip(RESPONSES, np.concatenate([z, sh]).tolist()))


def velocity_constraint_residual(x, th, dth):
    """Residual of the model's velocity constraints, shape (2,), m/s."""
    model = build()
    p = tuple(np.asarray(x, dtype=float)) + (0.0,)
    s = tuple(np.concatenate([np.asarray(th, float).reshape(3), np.asarray(dth, float).reshape(3), np.zeros(3)]))
    return np.asarray(model["constraints"](p, s), dtype=float).reshape(2)
