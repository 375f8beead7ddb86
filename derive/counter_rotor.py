"""A counter-rotor geared to the four-bar's rocker, through the same Kane's equations.

The rotor is a fourth body: a disc (inertia J_r about its axis, mass m_r on it) turning
on a frame-fixed axis at R = O4 + (r_3 + r_r) u, u = (cos beta, sin beta), driven by an
external gear pair from a gear of pitch radius r_3 fixed to the rocker. Rolling at the
pitch point gives its angle q4' = k th3', k = -r_3/r_r < 0.

The tree is cut twice: at O3 (as the four-bar) and at the gear mesh, a higher pair
whose only free component is the tangential force F_t (along t = e_z x u, on the
rotor; its opposite on the rocker). The mesh's normal push F_n u on the rotor (u away
from the rocker's gear) is no unknown: the involute flank at pressure angle alpha
carries F_n = tan(alpha) |F_t|. So n = 4 motion coordinates (th1..th3 and the rotor's
angle) have 3 passive joint equations for X_O3, Y_O3, F_t; open-constraint
coordinates s7, s8 (the rotor axis' translations) give its bearing reaction X_R, Y_R.

Every response is then exact and, at fixed motion, affine in (J_r, m_r): the four-bar's
responses plus J_r times one column and m_r times another (m_r only loads its bearing,
by gravity; F_t = J_r k^2 th3''/r_3 is linear in J_r >= 0, and so is |F_t|).
:func:`rotor_columns` extracts the columns and fails unless the remainder is zero;
generated/counter_rotor.py evaluates them per sample from the four-bar's kinematics.
"""

import sympy as sp

from . import DeriveError
from .kane import derive
from .linkages import fourbar as fb
from .symbols import J1, J2, J3, L4, alpha3, d3, g, m1, m2, m3

#: The rotor's inertia about its axis (kg m^2) and mass (kg).
J_r = sp.Symbol("J_r", positive=True)
m_r = sp.Symbol("m_r", positive=True)
#: Gear ratio (rotor speed / rocker speed, < 0 for an external pair), the rocker gear's
#: pitch radius (m), cos/sin of the direction O4 -> R, tan of the pressure angle.
k, r3 = sp.Symbol("k", negative=True), sp.Symbol("r3", positive=True)
cu, su, tpa = sp.Symbol("cu", real=True), sp.Symbol("su", real=True), sp.Symbol("tpa", positive=True)
#: The rotor gear's pitch radius (m), from rolling at the pitch point.
r_r = -r3 / k
#: The rotor's angle and its rates (its rates are k times the rocker's on the closed linkage).
th_r = sp.Symbol("th_r", real=True)

#: The rotor derivation's constants, the kernel's per-rotor inputs, in order.
ROTOR_INPUTS = (k, r3, cu, su, tpa)
#: What the rotor adds to the four-bar's responses; F_t the mesh force on the rotor.
ROTOR_RESPONSES = ("X_R", "Y_R", "F_t")

X_O3, Y_O3 = fb.X_O3, fb.Y_O3
F_t, F_n = sp.Symbol("F_t", real=True), sp.Symbol("F_n", nonnegative=True)
M4s, M4ss = sp.symbols("M4^* M4^**", real=True)


class WithRotor:
    """The four-bar's Kane's-equations inputs (:mod:`derive.linkages.fourbar`) with the
    rotor as a fourth body and the gear mesh as a second cut (one component)."""

    TITLE = "four-bar with a counter-rotor"
    POSITIONS = (*fb.POSITIONS, th_r)
    RATES = (*fb.RATES, k * fb.dth3)
    ACCELERATIONS = (*fb.ACCELERATIONS, k * fb.ddth3)
    N_OPEN = fb.N_OPEN + 2
    MASSES = (m1, m2, m3, m_r)
    INERTIAS = (J1, J2, J3, J_r)
    ROTATIONS = (0, 1, 2, 3)
    ACTUATORS_I = (*fb.ACTUATORS_I, M4s)
    ACTUATORS_II = (*fb.ACTUATORS_II, M4ss)
    CUTS = ((X_O3, Y_O3), (F_t,))
    REACTIONS = (0, 1, 2, 3, X_O3, Y_O3, 4, 5, 6, 7, F_t)
    RESPONSES = (*fb.RESPONSES[:8], *ROTOR_RESPONSES, *fb.RESPONSES[8:])

    @staticmethod
    def mass_centres(q):
        """r_Cp in q1..q12 (m): the four-bar's three, then the rotor's axis."""
        *links, s7, s8 = q[:3] + q[4:]
        reach = r3 + r_r
        return [*fb.mass_centres(links), sp.Matrix([L4 + reach * cu + s7, reach * su + s8, 0])]

    @staticmethod
    def loads_I():
        forces, torques = fb.loads_I()
        return [*forces, sp.Matrix([0, -m_r * g, 0])], [*torques, sp.Matrix([0, 0, M4s])]

    @staticmethod
    def loads_II(q):
        """The four-bar's O3 pair, and the mesh force F = F_t t + F_n u at the pitch point
        on the rotor, -F on the rocker, each moved to its body's mass centre with its couple."""
        forces, torques = fb.loads_II(q[:3] + q[4:10])
        q3 = q[2]
        Fx, Fy = -F_t * su + F_n * cu, F_t * cu + F_n * su
        # pitch point - C3 on the rocker; pitch point - R on the rotor
        ax, ay = r3 * cu - d3 * sp.cos(q3 + alpha3), r3 * su - d3 * sp.sin(q3 + alpha3)
        bx, by = -r_r * cu, -r_r * su
        forces = [*forces[:2], forces[2] - sp.Matrix([Fx, Fy, 0]), sp.Matrix([Fx, Fy, 0])]
        torques = [
            *torques[:2],
            torques[2] + sp.Matrix([0, 0, -(ax * Fy - ay * Fx)]),
            sp.Matrix([0, 0, M4ss + bx * Fy - by * Fx]),
        ]
        return forces, torques


def derive_with_rotor():
    """Kane's equations of :class:`WithRotor`, with F_n = tan(alpha) |F_t| put in.

    Returns
    -------
    dict
        Response name (:attr:`WithRotor.RESPONSES`) -> Expr in the design, rotor and
        state symbols.

    Raises
    ------
    DeriveError
        If the mesh's normal push enters a passive joint equation (it does no work).
    """
    d = derive(WithRotor)
    if d.responses["F_t"].has(F_n) or d.responses["X_O3"].has(F_n):
        raise DeriveError("the gear's normal force entered the passive joint equations")
    push = tpa * sp.Abs(d.responses["F_t"])
    return {name: sp.sympify(e).subs(F_n, push) for name, e in d.responses.items()}


def rotor_columns(with_rotor, four_bar):
    """(A, B): response name -> the coefficient of J_r, of m_r (in the symbols of
    the four-bar's kernels: c1..s3, the rates, L1..L4, g, and the rotor's inputs).

    ``with_rotor`` from :func:`derive_with_rotor`; ``four_bar`` the four-bar's derived
    responses (zero for the rotor's own X_R, Y_R, F_t).

    Raises
    ------
    DeriveError
        Unless every response is the four-bar's plus J_r A + m_r B exactly (nothing
        else of the rotor, and nothing of the links' mass in A or B).
    """
    A, B = {}, {}
    links = {m1, m2, m3, J1, J2, J3, d3, alpha3, *fb.ALPHAS, *(ln[1] for ln in fb.LINKS)}
    for name, e in with_rotor.items():
        added = sp.expand(e - four_bar.get(name, 0))
        a, b = sp.diff(added, J_r), sp.diff(added, m_r)
        rest = sp.expand(added - J_r * a - m_r * b)
        if rest != 0 and sp.simplify(rest) != 0:
            raise DeriveError(f"{name}: the rotor's part is not J_r A + m_r B")
        for c, what in ((a, "J_r"), (b, "m_r")):
            if c.free_symbols & (links | {J_r, m_r}):
                raise DeriveError(f"{name}: the {what} column depends on {sorted(map(str, c.free_symbols & links))}")
        A[name], B[name] = _kernel_form(a), _kernel_form(b)
    return A, B


def _kernel_form(expr):
    """Angles -> the four-bar's cos/sin symbols; th1'' = 0 (the constant-speed drive)."""
    e = sp.expand(sp.expand_trig(sp.sympify(expr))).subs(fb.TRIG).subs({fb.ddth1: 0})
    if e.atoms(sp.cos, sp.sin):
        raise DeriveError(f"trigonometric terms left in a rotor column: {e.atoms(sp.cos, sp.sin)}")
    # u is a unit vector: cu^2 + su^2 = 1
    return sp.factor_terms(sp.simplify(sp.simplify(e).subs(su**2, 1 - cu**2)))


#: The kernel's per-sample inputs besides c1, s1: the four-bar's kinematics (``kin``).
KIN = ("th2", "th3", "dth2", "dth3", "ddth2", "ddth3")


def kernel_statements(A, B):
    """(statements, outputs): one common-subexpression elimination over both columns,
    as (name, code) strings; outputs[j] = (code of A_j, code of B_j) in
    :attr:`WithRotor.RESPONSES` order."""
    from .codegen import KernelPrinter

    names = WithRotor.RESPONSES
    exprs = [A[n] for n in names] + [B[n] for n in names]
    subs, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), optimizations="basic")
    printer = KernelPrinter()
    statements = [(s.name, printer.doprint(e)) for s, e in subs]
    code = [printer.doprint(e) for e in reduced]
    return statements, list(zip(code[: len(names)], code[len(names) :]))


def render(digest: str, header, env, four_bar) -> dict:
    """generated/counter_rotor.py and counter_rotor_equations.md, as text (``header``:
    :func:`derive.render.header`, ``env`` its Jinja2 environment, ``four_bar`` the
    four-bar's derived responses)."""
    with_rotor = derive_with_rotor()
    A, B = rotor_columns(with_rotor, four_bar)
    statements, outputs = kernel_statements(A, B)
    context = {
        "header": header("#", digest),
        "input_hash": digest,
        "responses": list(WithRotor.RESPONSES),
        "responses_tuple": repr(tuple(WithRotor.RESPONSES)),
        "inputs": [s.name for s in ROTOR_INPUTS],
        "statements": statements,
        "outputs": outputs,
    }
    names = {J_r: "J_r", m_r: "m_r", cu: r"\cos\beta", su: r"\sin\beta", tpa: r"\tan\alpha_p", r3: "r_3"}
    names.update({sp.Symbol(f"ddth{i}", real=True): rf"\ddot\theta_{i}" for i in (1, 2, 3)})
    latex = lambda e: sp.latex(e, symbol_names=names)  # noqa: E731
    doc = {
        "header": header("<!--", digest).replace("\n<!--", " -->\n<!--") + " -->",
        "columns": [(n, latex(A[n]), latex(B[n])) for n in WithRotor.RESPONSES],
    }
    return {
        "counter_rotor.py": env.get_template("counter_rotor.py.j2").render(**context),
        "counter_rotor_equations.md": env.get_template("counter_rotor_equations.md.j2").render(**doc),
    }
