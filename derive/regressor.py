"""The regressor form: at fixed lengths every response is linear in the inertial parameters.

With the mass centre of link p at distance d_p and angle alpha_p from the link line
(measured at its base joint: O1, O2 or O4 for the four-bar), the responses depend on
the mass distribution only through

    phi = (m_p, u_p, v_p, I_p),  p = 1, 2, ... (four-bar: 12 parameters),
    u_p = m_p d_p cos(alpha_p),  v_p = m_p d_p sin(alpha_p),  I_p = J_p + m_p d_p^2,

the mass, the first moments in the link frame and the moment of inertia about the
base joint.  The reason: Kane's generalized forces are sums of m_p a_Cp . dV_Cp/dq'_j,
J_p eps_p . dw_p/dq'_j and gravity m_p g . dV_Cp/dq'_j; a_Cp and V_Cp are affine in
d_p (cos, sin)(th_p + alpha_p), so each term is m_p times a polynomial of degree two
in d_p cos(alpha_p), d_p sin(alpha_p), and the degree-two part is m_p d_p^2 (the
squared lever arm), which joins J_p into I_p.  The joint equations are linear in the
loads, so every response f_j(t_i) = Y_j(t_i; L) . phi, with no constant term.

:func:`regressor` extracts Y from the derived responses (substitution of phi, then
the Jacobian); tests/test_regressor.py proves ``responses - Y phi == 0``
symbolically.  Expressions are in the cos/sin symbols of the link angles (the
linkage's ``TRIG``) and its plain rate symbols.

A linkage with a mass that the balancing does not change (the slider-crank's piston
m3, its ``FIXED_MASSES``) has that mass as a last column: its coefficient times the
fixed mass is the regressor's constant term.
"""

import sympy as sp

from . import DeriveError
from .codegen import alpha_trig
from .kane import cut_forces


def links(linkage):
    """(m_p, d_p, alpha_p, J_p, u_p, v_p, I_p) of every rigid link."""
    return tuple(
        (m, d, a, J, sp.Symbol(f"u{k}", real=True), sp.Symbol(f"v{k}", real=True), sp.Symbol(f"I{k}", positive=True))
        for k, (m, d, a, J) in enumerate(linkage.LINKS, 1)
    )


def inertial(linkage):
    """phi, in the order of the regressor's columns, then the fixed masses."""
    return (*(s for m, _, _, _, u, v, I in links(linkage) for s in (m, u, v, I)), *linkage.FIXED_MASSES)


def inertial_of_design(linkage):
    """phi as functions of the design variables (kg, kg*m, kg*m, kg*m^2)."""
    return {
        s: e
        for m, d, a, J, u, v, I in links(linkage)
        for s, e in ((m, m), (u, m * d * sp.cos(a)), (v, m * d * sp.sin(a)), (I, J + m * d**2))
    }


def _reference_point(linkage):
    """Any point of phi's domain: Y is the Jacobian of the responses in phi, which
    does not depend on phi (the responses are linear), so it is taken here, where
    the terms that vanish only by cos^2 + sin^2 = 1 are zero term by term."""
    point = {s: 0 for s in inertial(linkage)}
    point.update({m: 1 for m in (*(ln[0] for ln in linkage.LINKS), *linkage.FIXED_MASSES)})
    return point


def in_trig_symbols(expr, linkage):
    """cos/sin of the link angles -> c_p, s_p; of alpha_p -> ca_p, sa_p (angle sums
    expanded)."""
    alpha = {}
    for a, ca, sa in alpha_trig(linkage):
        alpha[sp.cos(a)] = ca
        alpha[sp.sin(a)] = sa
    return sp.expand(sp.expand_trig(sp.sympify(expr))).subs(linkage.TRIG).subs(alpha)


def in_inertial_parameters(expr, linkage):
    """A response in the design symbols -> the same response in phi.

    cos(alpha_p) = u_p/(m_p d_p), sin(alpha_p) = v_p/(m_p d_p), d_p^2 = (u_p^2 +
    v_p^2)/m_p^2 and J_p = I_p - (u_p^2 + v_p^2)/m_p; every monomial loses d_p.

    Raises
    ------
    DeriveError
        When d_p, alpha_p or J_p is left (the response would not be a function of phi).
    """
    e = in_trig_symbols(expr, linkage)
    rigid, trig = links(linkage), alpha_trig(linkage)
    to_phi = {}
    for (m, d, _, J, u, v, I), (_, ca, sa) in zip(rigid, trig):
        to_phi.update({ca: u / (m * d), sa: v / (m * d), J: I - (u**2 + v**2) / m})
    e = sp.expand(e).subs(to_phi)
    e = e.subs({d**2: (u**2 + v**2) / m**2 for m, d, _, _, u, v, _ in rigid})
    left = e.free_symbols & {s for m, d, a, J, *_ in rigid for s in (d, a, J)}
    left |= e.free_symbols & {s for _, ca, sa in trig for s in (ca, sa)}
    if left:
        raise DeriveError(f"not a function of the inertial parameters: {sorted(map(str, left))} left")
    return e


def regressor_row(expr_in_phi, linkage):
    """The coefficients of phi (and of the fixed masses) in a response written in
    phi (its Jacobian)."""
    point = _reference_point(linkage)
    return tuple(sp.diff(expr_in_phi, s).subs(point) for s in inertial(linkage))


def regressor(derivation, linkage) -> dict:
    """Y of every response: name -> Exprs (the coefficients of :func:`inertial`).

    In the symbols c_p, s_p, th_p', th_p'', the lengths and g (N per unit of each
    parameter).
    """
    return {
        r: regressor_row(in_inertial_parameters(derivation.responses[r], linkage), linkage) for r in linkage.RESPONSES
    }


def open_regressor(derivation, linkage) -> dict:
    """Y in the open form of eqs. (35-40), for code generation.

    Returns
    -------
    dict
        The cut forces' components (four-bar ``"X_O3"``, ``"Y_O3"``) -> their rows;
        every other response -> ``(row, coefficients)``, where the response's row is
        ``row + sum_k coefficients[k] * Y[cut_k]`` over the cut force components
        (the coefficients of the cut forces in its open form, which carry no
        inertial parameter).
    """
    cut = cut_forces(linkage)
    phi = set(inertial(linkage))
    rows = {}
    for r in linkage.RESPONSES:
        if r in {k.name for k in cut}:
            rows[r] = regressor_row(in_inertial_parameters(derivation.responses[r], linkage), linkage)
            continue
        e = in_inertial_parameters(derivation.open_form.get(r, derivation.responses[r]), linkage)
        coefficients = tuple(sp.diff(e, k) for k in cut)
        if set().union(*(c.free_symbols for c in coefficients)) & phi:
            raise DeriveError(f"the cut forces enter {r} with an inertial coefficient")
        rows[r] = (regressor_row(e.subs({k: 0 for k in cut}), linkage), coefficients)
    return rows
