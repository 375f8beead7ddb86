"""From the derived expressions to kernel source: substitution, CSE, printing.

Generating strings, rendering templates and writing files are separate steps
(as in PyDy's codegen), so that ``--check`` can compare without writing.

The kernel sees, per design, the 16 design variables and cos/sin of alpha_p; per
time sample, cos/sin of th1 (precomputed for the time grid, since they depend on no
design variable) and the crank speed.  The constant-speed drive of the brief
(th1'' = 0) is substituted here.

The statements are laid out the way one would write them by hand, and the kernel
evaluates them in that order, each once per sample:

1. positions (closed form of :mod:`derive.kinematics`), with the feasibility check;
2. cos/sin of the mass-centre line angles phi_p = th_p + alpha_p (two products and
   a sum each: angle sums are expanded, never computed by trigonometric calls), and
   sin(th2 - th3), the determinant of every 2x2 system of the linkage, with its
   reciprocal;
3. the rates dth2, dth3, then ddth2, ddth3 (which use dth2, dth3 as variables);
4. the O3 force X_O3, Y_O3 (paper's eqs. 23-24), in the state variables;
5. the other responses in their open form (eqs. 35-40, M1, shaking loads), which
   use X_O3, Y_O3 as variables.

The response expressions are trigonometrically simplified in the link angles first
(cos^2 + sin^2 = 1 of the squared lever arms, products to angle sums).  Every
division by a design variable or by sin(th2 - th3) becomes a product with a
reciprocal computed once (per design, or per sample).  One common-subexpression
elimination runs over all the per-sample expressions together; every subexpression
that depends on design variables only is hoisted into the per-design block.
"""
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import kinematics as kin
from .kane import X_O3, Y_O3
from .symbols import (DESIGN, L1, L2, L3, L4, RESPONSES, alpha1, alpha2, alpha3, ddth1,
                      ddth2, ddth3, dth1, dth2, dth3, g, th1, th2, th3)

omega = sp.Symbol("omega", real=True)
ca1, sa1, ca2, sa2, ca3, sa3 = sp.symbols("ca1 sa1 ca2 sa2 ca3 sa3", real=True)
ALPHA_TRIG = ((alpha1, ca1, sa1), (alpha2, ca2, sa2), (alpha3, ca3, sa3))

#: phi_p = th_p + alpha_p, the angle of the line from the base joint to C_p.
phi = sp.symbols("phi1 phi2 phi3", real=True)
#: cos/sin of phi_p, per sample.
cb = sp.symbols("cb1 cb2 cb3", real=True)
sb = sp.symbols("sb1 sb2 sb3", real=True)
#: sin(th2 - th3) and its reciprocal, per sample.
s23, is23 = sp.symbols("s23 is23", real=True)

_ANGLES = ((alpha1, th1, phi[0]), (alpha2, th2, phi[1]), (alpha3, th3, phi[2]))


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
    """Angles -> cos/sin symbols of th_p and phi_p = th_p + alpha_p; th1'' = 0; th1' = omega."""
    expr = sp.sympify(expr).subs({a: p - t for a, t, p in _ANGLES})
    expr = sp.expand_trig(expr)
    sub = dict(kin.TRIG)
    for p, c, s in zip(phi, cb, sb):
        sub[sp.cos(p)] = c
        sub[sp.sin(p)] = s
    expr = expr.subs(sub).subs({ddth1: 0, dth1: omega})
    leftover = expr.atoms(sp.cos, sp.sin)
    if leftover:
        raise RuntimeError(f"trigonometric terms left after substitution: {leftover}")
    return expr


#: Denominators that become products with a reciprocal.
_S23 = kin.c3 * kin.s2 - kin.c2 * kin.s3


def _reciprocals(expr, extra=None):
    """num/den -> num * (product of reciprocal symbols); den must factor into
    numbers, lengths, sin(th2 - th3) and the symbols of ``extra`` ({sym: 1/sym})."""
    recip = {**{L: 1 / L for L in (L1, L2, L3, L4)}, _S23: is23, **(extra or {})}
    num, den = sp.fraction(sp.together(expr))
    if den == 1:
        return expr
    factor = sp.Integer(1)
    for f in sp.Mul.make_args(sp.factor(den)):
        b, p = f.as_base_exp()
        if b.is_Number:
            factor /= f
        elif b in recip:
            factor *= recip[b] ** p
        elif sp.expand(-b) in recip:
            factor *= (-recip[sp.expand(-b)]) ** p
        else:
            raise RuntimeError(f"no reciprocal for the denominator factor {b}")
    return num * factor


class _Hoister:
    """Replace every subexpression that depends on per-design symbols only by a
    per-design temporary (products and sums are regrouped to find them)."""

    def __init__(self, design_syms):
        self.design = set(design_syms)
        self.defs = {}    # expr -> symbol
        self.order = []   # (symbol, expr) in creation order
        self._names = sp.numbered_symbols("h", real=True)

    def _is_design(self, e):
        return e.free_symbols <= self.design

    def _sym(self, e):
        if e.is_Atom or (e.is_Mul and len(e.args) == 2 and e.args[0] == -1 and e.args[1].is_Atom):
            return e
        if e not in self.defs:
            s = next(self._names)
            self.defs[e] = s
            self.order.append((s, e))
        return self.defs[e]

    def __call__(self, e):
        if e.is_Atom:
            return e
        if self._is_design(e):
            return self._sym(e)
        if e.is_Add:
            # merge terms that differ only by a per-design coefficient: a*u + b*u -> (a+b)*u
            groups = {}
            for term in e.args:
                args = sp.Mul.make_args(term)
                coeff = sp.Mul(*[a for a in args if self._is_design(a)])
                rest = sp.Mul(*[a for a in args if not self._is_design(a)])
                groups.setdefault(rest, []).append(coeff)
            terms = []
            for rest, coeffs in groups.items():
                c = self._sym(sp.Add(*coeffs))
                terms.append(c if rest == 1 else c * self(rest))
            return sp.Add(*terms)
        if e.is_Mul:
            const = [a for a in e.args if self._is_design(a)]
            rest = [self(a) for a in e.args if not self._is_design(a)]
            if const:
                rest.append(self._sym(e.func(*const)))
            return e.func(*rest)
        return e.func(*[self(a) for a in e.args])


def _horner(e, design):
    """Greedy multivariate Horner scheme: in every sum, the symbol that is a factor
    of most terms (at least two) is factored out, repeatedly:
    a*u + b*u + c -> u*(a + b) + c."""
    if e.is_Atom:
        return e
    if not e.is_Add:
        return e.func(*[_horner(a, design) for a in e.args])
    terms = list(e.args)
    count = {}
    for t in terms:
        for f in set(sp.Mul.make_args(t)):
            if f.is_Symbol:
                count[f] = count.get(f, 0) + 1
    # most frequent first; per-sample symbols before per-design ones at a tie
    best = sorted((-n, f in design, str(f), f) for f, n in count.items() if n >= 2)
    if not best:
        return e.func(*[_horner(a, design) for a in terms])
    f = best[0][3]
    inner = [t / f for t in terms if f in sp.Mul.make_args(t)]
    rest = [t for t in terms if f not in sp.Mul.make_args(t)]
    return f * _horner(sp.Add(*inner), design) + _horner(sp.Add(*rest), design)


def _topological(statements, known):
    """Order (symbol, expr) statements so that each comes after what it uses, keeping
    the given order where it already is."""
    pending = list(statements)
    defined = set(known)
    out = []
    while pending:
        for k, (s, e) in enumerate(pending):
            if e.free_symbols <= defined | set(known) or not (
                    e.free_symbols & {p for p, _ in pending}):
                out.append((s, e))
                defined.add(s)
                del pending[k]
                break
        else:
            raise RuntimeError("cyclic statements")
    return out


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
    design_syms = set(DESIGN) | {ca1, sa1, ca2, sa2, ca3, sa3, g, omega}
    hoist = _Hoister(design_syms)

    # 1. positions, in the order of derive.kinematics, divisions by reciprocals.
    steps = kin.position_closed_form()
    rho2 = next(s for s, _ in steps if str(s) == "rho2")
    irho2 = sp.Symbol("irho2", positive=True)
    position = []
    for sym, e in steps:
        e = hoist(_reciprocals(e, {rho2: irho2}))
        if irho2 in e.free_symbols and all(n != "irho2" for n, _ in position):
            position.append(("irho2", pr.doprint(1 / rho2)))
        position.append((str(sym), pr.doprint(e)))

    # 2.-5. named per-sample quantities, in evaluation order.
    rates = kin.rates()
    named = []
    for p, c, s, (a, ca, sa) in zip(phi, cb, sb, ALPHA_TRIG):
        t = (th1, th2, th3)[phi.index(p)]
        ct, st = kin.TRIG[sp.cos(t)], kin.TRIG[sp.sin(t)]
        named += [(c, ct * ca - st * sa), (s, st * ca + ct * sa)]
    named += [(s23, _S23), (is23, 1 / s23)]
    angles = {v: k for k, v in kin.TRIG.items()}
    for k in (dth2, dth3, ddth2, ddth3):
        num, den = sp.fraction(sp.together(rates[k]))
        num = sp.trigsimp(sp.expand(num.subs(angles)))
        named.append((k, _reciprocals(_to_kernel_symbols(num) / den)))
    for k in (X_O3, Y_O3):
        num, den = sp.fraction(sp.together(derivation.responses[str(k)]))
        num = sp.trigsimp(sp.expand(num))
        named.append((k, _reciprocals(_to_kernel_symbols(num) / _to_kernel_symbols(den))))
    others = [r for r in RESPONSES if r not in ("X_O3", "Y_O3")]
    for r in others:
        e = derivation.open_form.get(r, derivation.responses[r])  # shaking: no X_O3
        named.append((sp.Symbol(r), _to_kernel_symbols(sp.trigsimp(e))))

    names = [s for s, _ in named]
    exprs = [_horner(hoist(e), design_syms | set(hoist.defs.values())) if s != is23 else e
             for s, e in named]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical",
                            ignore=())
    design_level = list(hoist.order)
    design_temps = {s for s, _ in design_level}
    sample_stmts = []
    for sym, e in temps:
        if e.free_symbols <= design_syms | design_temps:
            design_level.append((sym, e))
            design_temps.add(sym)
        else:
            sample_stmts.append((sym, e))
    outputs = {}
    response_syms = {sp.Symbol(r) for r in others}
    for s, e in zip(names, reduced):
        if s in response_syms:
            outputs[str(s)] = e          # printed where it is accumulated / stored
        else:
            sample_stmts.append((s, e))  # a named intermediate
    position_syms = {sp.Symbol(n, real=True) for n, _ in position} | set(kin.TRIG.values())
    sample_stmts = _topological(sample_stmts, design_syms | design_temps | position_syms)
    outputs.update({str(k): k for k in (dth2, dth3, ddth2, ddth3, X_O3, Y_O3)})
    return {
        "position": position,
        "design": [(str(s), pr.doprint(e)) for s, e in design_level],
        "sample": [(str(s), pr.doprint(e)) for s, e in sample_stmts],
        "outputs": {n: pr.doprint(outputs[n]) for n in ["dth2", "dth3", "ddth2", "ddth3", *RESPONSES]},
        "n_ops": sum(sp.count_ops(e) for _, e in sample_stmts)
                 + sum(sp.count_ops(outputs[r]) for r in others),
    }
