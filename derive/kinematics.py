"""Loop-closure kinematics of the four-bar, derived symbolically.

The loop O1 -> O2 -> O3 = O1 -> O4 -> O3 reads (paper's Fig. 1, absolute angles)

    L1 e(th1) + L2 e(th2) - L3 e(th3) - L4 e_x = 0,      e(th) = (cos th, sin th).

Positions: with D = O4 - O2, |D + L3 e3| = L2 gives D.e3 = K; the branch with O3 on
the left of the directed line O2 -> O4 (the brief's assembly branch) takes the
positive root.  Everything is written with the cosines and sines of the angles as
plain symbols, so the generated kernel needs one square root per sample and no
trigonometric call.  Velocities and accelerations come from differentiating the
loop-closure equations with respect to time and solving the 2x2 linear systems.
"""

import sympy as sp

from .symbols import L1, L2, L3, L4, ddth1, ddth2, ddth3, dth1, dth2, dth3, th1, th2, th3

t = sp.Symbol("t", real=True)

#: cos and sin of the absolute link angles, as the generated code sees them.
c1, s1, c2, s2, c3, s3 = sp.symbols("c1 s1 c2 s2 c3 s3", real=True)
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


def closure_rates(closure, names, positions, rates, accelerations, trig):
    """Rates and accelerations of the coordinates q2, q3 from a loop closure.

    Differentiates ``closure(q1(t), q2(t), q3(t))`` (a 2x1 Matrix) once and twice in
    time and solves the linear systems for the rates and accelerations of q2, q3.

    Parameters
    ----------
    closure : callable
    names : the names of the functions q_p(t)
    positions, rates, accelerations : the three state symbols of each coordinate
    trig : {cos/sin of an angle: symbol}

    Returns
    -------
    dict
        ``{q2', q3', q2'', q3''}`` (their symbols) -> expr in the trig symbols,
        ``rates[0]``, ``accelerations[0]`` and the design symbols; the
        accelerations use the rates as symbols, so the code evaluates them first.
    """
    q = [sp.Function(n)(t) for n in names]
    to_state = {}
    for qj, a in zip(q, accelerations):
        to_state[qj.diff(t, 2)] = a
    for qj, v in zip(q, rates):
        to_state[qj.diff(t)] = v
    to_state.update(dict(zip(q, positions)))
    vel = closure(*q).diff(t).subs(to_state).subs(trig)
    acc = closure(*q).diff(t, 2).subs(to_state).subs(trig)
    sol_v = sp.solve(list(vel), list(rates[1:]), dict=True)[0]
    sol_a = sp.solve(list(acc), list(accelerations[1:]), dict=True)[0]
    return {
        rates[1]: sp.factor(sol_v[rates[1]]),
        rates[2]: sp.factor(sol_v[rates[2]]),
        accelerations[1]: sol_a[accelerations[1]],
        accelerations[2]: sol_a[accelerations[2]],
    }


def rates():
    """Angular velocities and accelerations of links 2 and 3.

    Differentiates the loop closure once and twice in time with th1(t), th2(t),
    th3(t) and solves the linear systems for the unknown rates.

    Returns
    -------
    dict
        ``{dth2: expr, dth3: expr, ddth2: expr, ddth3: expr}`` in the symbols
        ``c1..s3``, ``dth1``, ``ddth1`` and the lengths (rad/s, rad/s^2).
        The acceleration expressions use ``dth2``, ``dth3`` as symbols, so the
        code evaluates velocities first.
    """
    return closure_rates(
        loop_closure, ("theta1", "theta2", "theta3"), (th1, th2, th3), (dth1, dth2, dth3), (ddth1, ddth2, ddth3), TRIG
    )


def positions():
    """``{disc, c2, s2, c3, s3}`` as explicit expressions in c1, s1 and the lengths."""
    sub = {}
    for sym, e in position_closed_form():
        sub[sym] = sp.sympify(e).subs(sub)
    return {str(k): v for k, v in sub.items() if str(k) in ("disc", "c2", "s2", "c3", "s3")}
