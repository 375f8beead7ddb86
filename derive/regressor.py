"""The regressor form: at fixed lengths every response is linear in 12 inertial parameters.

With the mass centre of link p at distance d_p and angle alpha_p from the link line
(measured at its base joint O1, O2 or O4), the responses depend on the mass
distribution only through

    phi = (m_p, u_p, v_p, I_p),  p = 1, 2, 3,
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
symbolically.  Expressions are in the cos/sin symbols of the link angles of
:mod:`derive.kinematics` and the plain rate symbols of :mod:`derive.symbols`.
"""
import sympy as sp

from . import kinematics as kin
from .codegen import ALPHA_TRIG, DeriveError
from .kane import X_O3, Y_O3
from .symbols import J1, J2, J3, RESPONSES, alpha1, alpha2, alpha3, d1, d2, d3, m1, m2, m3

u1, u2, u3 = sp.symbols("u1 u2 u3", real=True)
v1, v2, v3 = sp.symbols("v1 v2 v3", real=True)
I1, I2, I3 = sp.symbols("I1 I2 I3", positive=True)

#: phi, in the order of the regressor's columns.
INERTIAL = (m1, u1, v1, I1, m2, u2, v2, I2, m3, u3, v3, I3)
_LINKS = ((m1, d1, alpha1, J1, u1, v1, I1), (m2, d2, alpha2, J2, u2, v2, I2),
          (m3, d3, alpha3, J3, u3, v3, I3))

#: phi as functions of the design variables (kg, kg*m, kg*m, kg*m^2).
INERTIAL_OF_DESIGN = {
    s: e for m, d, a, J, u, v, I in _LINKS
    for s, e in ((m, m), (u, m * d * sp.cos(a)), (v, m * d * sp.sin(a)), (I, J + m * d**2))}

#: Any point of phi's domain: Y is the Jacobian of the responses in phi, which does
#: not depend on phi (the responses are linear), so it is taken here, where the
#: terms that vanish only by cos^2 + sin^2 = 1 are zero term by term.
_REFERENCE_POINT = {s: 0 for s in INERTIAL}
_REFERENCE_POINT.update({m1: 1, m2: 1, m3: 1})


def in_trig_symbols(expr):
    """cos/sin of the link angles -> c_p, s_p; of alpha_p -> ca_p, sa_p (angle sums
    expanded)."""
    alpha = {}
    for a, ca, sa in ALPHA_TRIG:
        alpha[sp.cos(a)] = ca
        alpha[sp.sin(a)] = sa
    return sp.expand(sp.expand_trig(sp.sympify(expr))).subs(kin.TRIG).subs(alpha)


def in_inertial_parameters(expr):
    """A response in the design symbols -> the same response in phi.

    cos(alpha_p) = u_p/(m_p d_p), sin(alpha_p) = v_p/(m_p d_p), d_p^2 = (u_p^2 +
    v_p^2)/m_p^2 and J_p = I_p - (u_p^2 + v_p^2)/m_p; every monomial loses d_p.

    Raises
    ------
    DeriveError
        When d_p, alpha_p or J_p is left (the response would not be a function of phi).
    """
    e = in_trig_symbols(expr)
    to_phi = {}
    for (m, d, _, J, u, v, I), (_, ca, sa) in zip(_LINKS, ALPHA_TRIG):
        to_phi.update({ca: u / (m * d), sa: v / (m * d), J: I - (u**2 + v**2) / m})
    e = sp.expand(e).subs(to_phi)
    e = e.subs({d**2: (u**2 + v**2) / m**2 for m, d, _, _, u, v, _ in _LINKS})
    left = e.free_symbols & {s for m, d, a, J, *_ in _LINKS for s in (d, a, J)}
    left |= e.free_symbols & {s for _, ca, sa in ALPHA_TRIG for s in (ca, sa)}
    if left:
        raise DeriveError(f"not a function of the inertial parameters: {sorted(map(str, left))} left")
    return e


def regressor_row(expr_in_phi):
    """The 12 coefficients of phi in a response written in phi (its Jacobian)."""
    return tuple(sp.diff(expr_in_phi, s).subs(_REFERENCE_POINT) for s in INERTIAL)


def regressor(derivation) -> dict:
    """Y of every response: name -> 12 Exprs (the coefficients of :data:`INERTIAL`).

    In the symbols c_p, s_p, th_p', th_p'', the lengths and g (N per unit of each
    parameter).
    """
    return {r: regressor_row(in_inertial_parameters(derivation.responses[r])) for r in RESPONSES}


def open_regressor(derivation) -> dict:
    """Y in the open form of eqs. (35-40), for code generation.

    Returns
    -------
    dict
        ``"X_O3"``, ``"Y_O3"`` -> 12 Exprs (their rows); every other response ->
        ``(row, a, b)``, where the response's row is ``row + a * Y[X_O3] + b * Y[Y_O3]``
        (``a``, ``b``: the coefficients of X_O3, Y_O3 in its open form, which carry
        no inertial parameter).
    """
    rows = {}
    for r in RESPONSES:
        if r in (X_O3.name, Y_O3.name):
            rows[r] = regressor_row(in_inertial_parameters(derivation.responses[r]))
            continue
        e = in_inertial_parameters(derivation.open_form.get(r, derivation.responses[r]))
        a, b = sp.diff(e, X_O3), sp.diff(e, Y_O3)
        if (a.free_symbols | b.free_symbols) & set(INERTIAL):
            raise DeriveError(f"the O3 force enters {r} with an inertial coefficient")
        rows[r] = (regressor_row(e.subs({X_O3: 0, Y_O3: 0})), a, b)
    return rows
