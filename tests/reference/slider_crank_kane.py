"""sympy.physics.mechanics (Kane's method, auxiliary speeds) reference for the slider-crank.

A third oracle for the slider-crank (it imports nothing from ``derive/`` or
``fourbar``), built like tests/reference/mechanics_kane.py for the four-bar and
SymPy's tutorial "Revealing noncontributing forces": auxiliary speeds give the joints
fictitious velocities, so Kane's auxiliary equations expose the reactions.

Model: q1 = theta1, q2 = theta2 (rad), q3 = x_B (m), speeds u_p = q_p'; u1 is
independent, u2 and u3 dependent through the loop closing at B. Auxiliary speeds
(m/s): w1, w2 at O1 (ground -> crank); w3, w4 at A (rod relative to crank); w5, w6
at B (rod's B relative to the slider, in the loop constraint); w7 the slider's
motion off its guide (+y, ground -> slider: its multiplier is N). Unknowns X_O1 Y_O1
X_A Y_A X_B Y_B N M1: one Kane equation and seven auxiliary ones.
"""

import functools

import numpy as np
import sympy as sp
from sympy.physics.mechanics import KanesMethod, Particle, Point, ReferenceFrame, RigidBody, dynamicsymbols, inertia

__all__ = ["RESPONSES", "build", "evaluate"]

RESPONSES = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N", "M1")


@functools.cache
def build():
    """The lambdified linear system ``A(p, s) z = b(p, s)`` of the 8 unknowns; ``p`` the
    design (12,) then g, ``s`` = (th1, th2, xB, dth1, dth2, dxB, ddth1, ddth2, ddxB)."""
    L1, L2, e = sp.symbols("ell1 ell2 ecc", real=True)
    a1, a2 = sp.symbols("alph1 alph2", real=True)
    m1, m2, m3 = sp.symbols("mass1:4", positive=True)
    J1, J2 = sp.symbols("Jc1 Jc2", positive=True)
    d1, d2 = sp.symbols("dist1 dist2", real=True)
    g = sp.symbols("grav", positive=True)
    params = (L1, L2, e, a1, a2, m1, m2, m3, J1, J2, d1, d2, g)

    q, u, w = dynamicsymbols("q1:4"), dynamicsymbols("u1:4"), dynamicsymbols("w1:8")
    t = dynamicsymbols._t
    unknowns = sp.symbols("X_O1 Y_O1 X_A Y_A X_B Y_B N M1")
    X1, Y1, X2, Y2, X3, Y3, Ng, M1 = unknowns

    N = ReferenceFrame("N")
    A1, A2 = (N.orientnew(f"A{p}", "Axis", (q[p - 1], N.z)) for p in (1, 2))
    A1.set_ang_vel(N, u[0] * N.z)
    A2.set_ang_vel(N, u[1] * N.z)

    def on_body(base, name, frame, r):
        P = base.locatenew(name, r)
        P.set_vel(N, base.vel(N) + frame.ang_vel_in(N).cross(r))
        return P

    O = Point("O")
    O.set_vel(N, 0)
    O1 = O.locatenew("O1", 0)
    O1.set_vel(N, w[0] * N.x + w[1] * N.y)
    C1 = on_body(O1, "C1", A1, d1 * (sp.cos(a1) * A1.x + sp.sin(a1) * A1.y))
    Aa = on_body(O1, "Aa", A1, L1 * A1.x)
    Ab = Aa.locatenew("Ab", 0)
    Ab.set_vel(N, Aa.vel(N) + w[2] * N.x + w[3] * N.y)
    C2 = on_body(Ab, "C2", A2, d2 * (sp.cos(a2) * A2.x + sp.sin(a2) * A2.y))
    Bb = on_body(Ab, "Bb", A2, L2 * A2.x)
    Bs = O.locatenew("Bs", q[2] * N.x + e * N.y)  # the slider's pin
    Bs.set_vel(N, u[2] * N.x + w[6] * N.y)
    rel = Bb.vel(N) - Bs.vel(N) - (w[4] * N.x + w[5] * N.y)

    bodies = [
        RigidBody("crank", C1, A1, m1, (inertia(A1, 0, 0, J1), C1)),
        RigidBody("rod", C2, A2, m2, (inertia(A2, 0, 0, J2), C2)),
        Particle("slider", Bs, m3),
    ]
    F1, F2, F3 = X1 * N.x + Y1 * N.y, X2 * N.x + Y2 * N.y, X3 * N.x + Y3 * N.y
    loads = [
        (O1, F1),
        (Ab, F2),
        (Aa, -F2),
        (Bb, F3),
        (Bs, -F3),
        (Bs, Ng * N.y),
        (A1, M1 * N.z),
        (C1, -m1 * g * N.y),
        (C2, -m2 * g * N.y),
        (Bs, -m3 * g * N.y),
    ]
    kane = KanesMethod(
        N,
        q_ind=q,
        u_ind=[u[0]],
        u_dependent=u[1:],
        kd_eqs=[q[p].diff(t) - u[p] for p in range(3)],
        velocity_constraints=[rel.dot(N.x), rel.dot(N.y)],
        u_auxiliary=w,
        constraint_solver=lambda M, r: M.adjugate() * r / M.det(),
    )
    fr, frstar = kane.kanes_equations(bodies, loads)

    state = sp.symbols("th1 th2 xB dth1 dth2 dxB ddth1 ddth2 ddxB")
    to_state = {u[p].diff(t): state[6 + p] for p in range(3)}
    to_state.update({q[p].diff(t): state[3 + p] for p in range(3)})
    zero_w = {**{wi: 0 for wi in w}, **{wi.diff(t): 0 for wi in w}}
    to_plain = {**{u[p]: state[3 + p] for p in range(3)}, **{q[p]: state[p] for p in range(3)}}
    eqs = [(e_.xreplace(to_state).xreplace(zero_w).xreplace(to_plain)) for e_ in fr + frstar]
    Amat, bvec = sp.linear_eq_to_matrix(eqs, list(unknowns))
    args = (params, state)
    return {
        "A": sp.lambdify(args, Amat, modules="numpy", cse=True),
        "b": sp.lambdify(args, bvec, modules="numpy", cse=True),
    }


def evaluate(x, state, g=9.81):
    """The 8 loads at one instant: ``x`` (12,), ``state`` (9,) consistent with the
    closure -> dict name -> float (N, N m)."""
    model = build()
    p = tuple(np.asarray(x, dtype=float)) + (float(g),)
    s = tuple(np.asarray(state, dtype=float))
    z = np.linalg.solve(np.asarray(model["A"](p, s), dtype=float), np.asarray(model["b"](p, s), dtype=float).reshape(8))
    return dict(zip(RESPONSES, z.tolist()))
