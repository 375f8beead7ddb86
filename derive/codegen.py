"""From the derived expressions to kernel source: substitution, CSE, printing.

Generating strings, rendering templates and writing files are separate steps
(as in PyDy's codegen), so that ``--check`` can compare without writing.

The kernel sees, per design, the 16 design variables and cos/sin of alpha_p; per
time sample, cos/sin of th1 (precomputed for the time grid, since they depend on no
design variable) and the crank speed.  The constant-speed drive of the brief
(th1'' = 0) is substituted here.  One common-subexpression elimination runs over
all sixteen outputs (two angular velocities, two angular accelerations and the
twelve responses) together; each temporary is then placed in the design block
(it depends on design variables only) or in the sample loop.
"""
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import kinematics as kin
from .symbols import (DESIGN, RESPONSES, alpha1, alpha2, alpha3, ddth1, ddth2, ddth3,
                      dth1, dth2, dth3, g, th1, th2, th3)

omega = sp.Symbol("omega", real=True)
ca1, sa1, ca2, sa2, ca3, sa3 = sp.symbols("ca1 sa1 ca2 sa2 ca3 sa3", real=True)
ALPHA_TRIG = ((alpha1, ca1, sa1), (alpha2, ca2, sa2), (alpha3, ca3, sa3))


class KernelPrinter(PythonCodePrinter):
    """Python printer for Numba: small integer powers as products, floats as literals."""

    def __init__(self):
        super().__init__({"fully_qualified_modules": False, "standard": "python3"})

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.as_base_exp()
        b = self.parenthesize(base, 100)  # always parenthesize non-atoms
        if exp.is_Integer and 2 <= exp <= 4:
            return "(" + "*".join([b] * int(exp)) + ")"
        if exp.is_Integer and -4 <= exp <= -1:
            return "(1.0/(" + "*".join([b] * int(-exp)) + "))"
        if exp == sp.Rational(1, 2):
            return f"sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"(1.0/sqrt({self._print(base)}))"
        return f"({b}**{self._print(sp.Float(exp) if not exp.is_Integer else exp)})"

    def _print_Rational(self, expr):
        return repr(float(expr.p) / float(expr.q))

    def _print_Integer(self, expr):
        return f"{int(expr)}.0" if abs(int(expr)) < 2**53 else super()._print_Integer(expr)

    def _print_Float(self, expr):
        return repr(float(expr))


def _to_kernel_symbols(expr):
    """Angles of sums -> products of cos/sin symbols; th1'' = 0; th1' = omega."""
    expr = sp.expand_trig(sp.sympify(expr))
    sub = dict(kin.TRIG)
    for a, c, s in ALPHA_TRIG:
        sub[sp.cos(a)] = c
        sub[sp.sin(a)] = s
    expr = expr.subs(sub).subs({ddth1: 0, dth1: omega})
    leftover = expr.atoms(sp.cos, sp.sin)
    if leftover:
        raise RuntimeError(f"trigonometric terms left after substitution: {leftover}")
    return expr


def kernel_blocks(derivation):
    """Assemble every statement the kernels execute.

    Parameters
    ----------
    derivation : derive.kane.Derivation

    Returns
    -------
    dict
        ``position``: list of (name, code) for the closed-form positions (with the
        name of the feasibility discriminant in ``disc``); ``design``: list of (name,
        code) evaluated once per design; ``sample``: list of (name, code) evaluated
        per time sample; ``outputs``: dict of output name -> code, for ``dth2 dth3
        ddth2 ddth3`` and the 12 responses.
    """
    pr = KernelPrinter()
    rates = kin.rates()
    vel = {dth2: _to_kernel_symbols(rates[dth2]), dth3: _to_kernel_symbols(rates[dth3])}
    acc = {k: _to_kernel_symbols(rates[k]).subs(vel) for k in (ddth2, ddth3)}
    state = {**vel, **acc}

    names = ["dth2", "dth3", "ddth2", "ddth3", *RESPONSES]
    exprs = [vel[dth2], vel[dth3], acc[ddth2], acc[ddth3]]
    exprs += [_to_kernel_symbols(derivation.responses[r]).subs(state) for r in RESPONSES]

    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical")

    design_syms = set(DESIGN) | {ca1, sa1, ca2, sa2, ca3, sa3, g}
    design_level, sample_level = [], []
    design_temps = set()
    for sym, e in temps:
        free = e.free_symbols
        if free <= design_syms | design_temps:
            design_level.append((str(sym), pr.doprint(e)))
            design_temps.add(sym)
        else:
            sample_level.append((str(sym), pr.doprint(e)))
    position = [(str(s), pr.doprint(e)) for s, e in kin.position_closed_form()]
    return {
        "position": position,
        "design": design_level,
        "sample": sample_level,
        "outputs": {n: pr.doprint(e) for n, e in zip(names, reduced)},
        "n_ops": sum(sp.count_ops(e) for _, e in temps) + sum(sp.count_ops(e) for e in reduced),
    }
