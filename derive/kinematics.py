"""Rates and accelerations from a linkage's loop closure, written once.

A linkage module gives its loop closure as residuals, two per loop (the x and y
components of the vector loop), in functions of time of its motion coordinates
(``loop_closure``), and the cos/sin symbols of its angles (``TRIG``).  Differentiating
the residuals once and twice in time gives equations linear in the rates and in the
accelerations of q2..qn, with q1 = th1 the crank's, known: one square system of 2k
equations for a linkage of k loops.  Its determinant is the product of the loops'
(each a 2x2 block: the linkage's ``DETERMINANTS``), so that the solution divides only
by them and by lengths.
"""

import sympy as sp

t = sp.Symbol("t", real=True)


def closure_rates(closure, positions, rates, accelerations, trig):
    """Rates and accelerations of the coordinates q2..qn from a loop closure.

    Differentiates ``closure(q1(t), ..., qn(t))`` (a 2k x 1 Matrix) once and twice
    in time and solves the linear systems for the rates and accelerations of q2..qn.

    Parameters
    ----------
    closure : callable
    positions, rates, accelerations : the n state symbols of each kind
    trig : {cos/sin of an angle: symbol}

    Returns
    -------
    dict
        ``{q2', ..., qn', q2'', ..., qn''}`` (their symbols) -> expr in the trig
        symbols, ``rates[0]``, ``accelerations[0]`` and the design symbols; the
        accelerations use the rates as symbols, so the code evaluates them first.
    """
    q = [sp.Function(f"q{j}")(t) for j in range(1, len(positions) + 1)]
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
    return {**{v: sp.factor(sol_v[v]) for v in rates[1:]}, **{a: sol_a[a] for a in accelerations[1:]}}


def rates(linkage):
    """The rates and accelerations of ``linkage``'s q2..qn (:func:`closure_rates`).

    Returns
    -------
    dict
        Four-bar: ``{dth2: expr, dth3: expr, ddth2: expr, ddth3: expr}`` in the
        symbols ``c1..s3``, ``dth1``, ``ddth1`` and the lengths (rad/s, rad/s^2).
    """
    return closure_rates(linkage.loop_closure, linkage.POSITIONS, linkage.RATES, linkage.ACCELERATIONS, linkage.TRIG)
