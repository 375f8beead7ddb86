"""From the derived expressions to kernel source: substitution, CSE, printing.

Generating strings, rendering templates and writing files are separate steps
(as in PyDy's codegen), so that ``--check`` can compare without writing.

The kernel sees, per design, the design variables and cos/sin of alpha_p; per
time sample, cos/sin of th1 (precomputed for the time grid, since they depend on no
design variable) and the crank speed.  The constant-speed drive of the brief
(th1'' = 0) is substituted here.

The statements are laid out the way one would write them by hand, and the kernel
evaluates them in that order, each once per sample (four-bar's names):

1. positions (the linkage's closed form), with a feasibility check before each
   square root ``S = sqrt(disc)``: one per dyad;
2. cos/sin of the mass-centre line angles phi_p = th_p + alpha_p (two products and
   a sum each: angle sums are expanded, never computed by trigonometric calls), and
   the determinant of each loop's 2x2 systems (sin(th2 - th3)) with its reciprocal;
3. the rates dth2, dth3, then ddth2, ddth3 (which use dth2, dth3 as variables);
4. the cut forces X_O3, Y_O3 (paper's eqs. 23-24), in the state variables;
5. the other responses in their open form (eqs. 35-40, M1, shaking loads), which
   use the cut forces as variables.

The response expressions are trigonometrically simplified in the link angles first
(cos^2 + sin^2 = 1 of the squared lever arms, products to angle sums).  Every
division by a design variable or by a loop's determinant becomes a product with a
reciprocal computed once (per design, or per sample).  One common-subexpression
elimination runs over all the per-sample expressions together; every subexpression
that depends on design variables only is hoisted into the per-design block.
"""

from dataclasses import dataclass

import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import DeriveError as DeriveError  # raised here, caught by __main__
from . import kinematics
from .kane import cut_forces
from .symbols import c1, g, s1

omega = sp.Symbol("omega", real=True)


def alpha_trig(linkage):
    """(alpha_p, ca_p, sa_p) per rigid link: its offset angle and the symbols of its
    cos and sin, known once per design."""
    return tuple(
        (a, sp.Symbol(f"ca{k}", real=True), sp.Symbol(f"sa{k}", real=True)) for k, a in enumerate(linkage.ALPHAS, 1)
    )


def centre_lines(linkage):
    """(th_p, phi_p, cb_p, sb_p) per rigid link: its angle, phi_p = th_p + alpha_p
    (the line from the base joint to C_p) and the symbols of cos/sin phi_p."""
    return tuple(
        (
            linkage.POSITIONS[r],
            sp.Symbol(f"phi{k}", real=True),
            sp.Symbol(f"cb{k}", real=True),
            sp.Symbol(f"sb{k}", real=True),
        )
        for k, r in enumerate((r for r in linkage.ROTATIONS if r is not None), 1)
    )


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


def to_kernel_symbols(expr, linkage):
    """Angles -> cos/sin symbols of th_p and phi_p = th_p + alpha_p; th1'' = 0; th1' = omega."""
    lines = centre_lines(linkage)
    expr = sp.sympify(expr).subs({a: p - th for a, (th, p, _, _) in zip(linkage.ALPHAS, lines)})
    expr = sp.expand_trig(expr)
    sub = dict(linkage.TRIG)
    for _, p, c, s in lines:
        sub[sp.cos(p)] = c
        sub[sp.sin(p)] = s
    expr = expr.subs(sub).subs({linkage.ACCELERATIONS[0]: 0, linkage.RATES[0]: omega})
    leftover = expr.atoms(sp.cos, sp.sin)
    if leftover:
        raise DeriveError(f"trigonometric terms left after substitution: {leftover}")
    return expr


def reciprocals(expr, linkage, extra=None):
    """num/den -> num * (product of reciprocal symbols); den must factor into
    numbers, lengths, the linkage's loop determinants (four-bar: sin(th2 - th3)) and
    the symbols of ``extra`` ({sym: 1/sym})."""
    dets = {det: inverse for _, det, inverse in linkage.DETERMINANTS}
    recip = {**{L: 1 / L for L in linkage.LENGTHS}, **dets, **(extra or {})}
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
            raise DeriveError(f"no reciprocal for the denominator factor {b}")
    return num * factor


class Hoister:
    """Replace every subexpression that depends on per-design symbols only by a
    per-design temporary (products and sums are regrouped to find them)."""

    def __init__(self, design_syms):
        self.design = set(design_syms)
        self.defs = {}  # expr -> symbol
        self.order = []  # (symbol, expr) in creation order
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


def design_inputs(linkage):
    """Per design, given to the kernel: the design vector's entries, gravity, crank speed."""
    return (*linkage.DESIGN, g, omega)


#: Per time sample, given to the kernel: cos and sin of the crank angle.
SAMPLE_INPUTS = (c1, s1)


@dataclass
class KernelStatements:
    """Everything one kernel executes, as (Symbol, Expr) pairs, before printing.

    Attributes
    ----------
    design : list of (Symbol, Expr)
        Evaluated once per design, from :func:`design_inputs`.
    position : list of (Symbol, Expr)
        Per sample, the closed-form positions from :data:`SAMPLE_INPUTS`; the
        kernel tests ``disc > 0`` before each ``S = sqrt(disc)`` (:meth:`roots`).
    sample : list of (Symbol, Expr)
        Per sample, the named quantities and common subexpressions.
    outputs : dict
        Output name -> Expr, printed where the kernel stores or accumulates it.
    """

    design: list
    position: list
    sample: list
    outputs: dict

    def blocks(self):
        """(block name, statements) in the order the kernel executes them; the
        outputs come last, each named by its output name."""
        return [
            ("design", self.design),
            ("position", self.position),
            ("sample", self.sample),
            ("outputs", [(sp.Symbol(n), e) for n, e in self.outputs.items()]),
        ]

    def roots(self) -> dict:
        """{S: disc} by name, for every square root of the positions, in order.

        Raises
        ------
        DeriveError
            For a square root that is not a statement ``S = sqrt(disc)`` of its own
            (the kernels could not test ``disc > 0`` before it).
        """
        roots = {}
        for sym, e in self.position:
            if e.is_Pow and e.exp == sp.Rational(1, 2) and e.base.is_Symbol:
                roots[sym.name] = e.base.name
            elif any(p.exp == sp.Rational(1, 2) for p in e.atoms(sp.Pow)):
                raise DeriveError(f"position statement {sym} takes a square root that is not a statement of its own")
        return roots


def check_defined(statements: KernelStatements, design_inputs, sample_inputs=SAMPLE_INPUTS):
    """Fail unless every free symbol of every statement is a kernel input or an
    earlier statement (the check PyDy's code generators make before printing).

    Raises
    ------
    DeriveError
        Naming the first undefined symbol and the statement that uses it.
    """
    defined = set(design_inputs)
    for block, pairs in statements.blocks():
        if block == "position":
            defined |= set(sample_inputs)
        for sym, expr in pairs:
            unknown = sorted(expr.free_symbols - defined, key=str)
            if unknown:
                raise DeriveError(
                    f"{block} statement {sym} uses {', '.join(map(str, unknown))}: "
                    "neither a kernel input nor an earlier statement"
                )
            if block != "outputs":
                defined.add(sym)


def order_statements(statements, known):
    """Order (Symbol, Expr) statements so that each comes after what it uses,
    keeping the given order where it already is.

    Raises
    ------
    DeriveError
        For a symbol that is neither in ``known`` nor defined by a statement, or
        for statements that use each other in a cycle.
    """
    targets = {s for s, _ in statements}
    for sym, expr in statements:
        unknown = sorted(expr.free_symbols - set(known) - targets, key=str)
        if unknown:
            raise DeriveError(
                f"statement {sym} uses {', '.join(map(str, unknown))}: neither a kernel input nor a statement"
            )
    pending = list(statements)
    defined = set(known)
    ordered = []
    while pending:
        for k, (sym, expr) in enumerate(pending):
            if expr.free_symbols <= defined:
                ordered.append((sym, expr))
                defined.add(sym)
                del pending[k]
                break
        else:
            raise DeriveError("cyclic statements: " + ", ".join(str(s) for s, _ in pending))
    return ordered


def alpha_statements(linkage):
    """cos and sin of the mass-centre offset angles alpha_p, once per design."""
    return [stmt for a, ca, sa in alpha_trig(linkage) for stmt in ((ca, sp.cos(a)), (sa, sp.sin(a)))]


def raw_position_statements(linkage):
    """The linkage's closed-form positions, in its order, with the divisions by
    lengths and by its ``POSITION_RECIPROCALS`` (four-bar: rho2) as products with
    reciprocals."""
    steps = linkage.position_closed_form()
    extra = {
        sym: sp.Symbol(linkage.POSITION_RECIPROCALS[sym.name], positive=True)
        for sym, _ in steps
        if sym.name in linkage.POSITION_RECIPROCALS
    }
    position = []
    for sym, e in steps:
        e = reciprocals(e, linkage, extra)
        for base, inverse in extra.items():
            if inverse in e.free_symbols and all(s != inverse for s, _ in position):
                position.append((inverse, 1 / base))
        position.append((sym, e))
    return position


def position_statements(hoist, linkage):
    """:func:`raw_position_statements` with the per-design subexpressions hoisted."""
    return [(sym, hoist(e)) for sym, e in raw_position_statements(linkage)]


def mass_centre_line_statements(linkage):
    """cos/sin of phi_p = th_p + alpha_p as angle sums of the known cos/sin."""
    pairs = []
    for (theta, _, c, s), (_, ca, sa) in zip(centre_lines(linkage), alpha_trig(linkage)):
        cos_t, sin_t = linkage.TRIG[sp.cos(theta)], linkage.TRIG[sp.sin(theta)]
        pairs += [(c, cos_t * ca - sin_t * sa), (s, sin_t * ca + cos_t * sa)]
    return pairs


def rate_statements(linkage):
    """Each loop's determinant of the rate equations (four-bar: sin(th2 - th3)) and
    its reciprocal, then the rates and accelerations of q2..qn (the accelerations
    use the rates as variables)."""
    rates = kinematics.rates(linkage)
    pairs = []
    for det_sym, det, inverse in linkage.DETERMINANTS:
        pairs += [(inverse, 1 / det)] if det_sym is None else [(det_sym, det), (inverse, 1 / det_sym)]
    angles = {v: k for k, v in linkage.TRIG.items()}
    for k in (*linkage.RATES[1:], *linkage.ACCELERATIONS[1:]):
        num, den = sp.fraction(sp.together(rates[k]))
        num = sp.trigsimp(sp.expand(num.subs(angles)))
        pairs.append((k, reciprocals(to_kernel_symbols(num, linkage) / den, linkage)))
    return pairs


def response_statements(derivation, linkage):
    """The cut forces (four-bar: X_O3, Y_O3, eqs. 23-24), then the other responses in
    their open form (eqs. 35-40, M1, shaking loads), which use the cut forces as
    variables."""
    pairs = []
    cut = cut_forces(linkage)
    cut_names = [k.name for k in cut]
    for k in cut:
        num, den = sp.fraction(sp.together(derivation.responses[k.name]))
        num = sp.trigsimp(sp.expand(num))
        pairs.append((k, reciprocals(to_kernel_symbols(num, linkage) / to_kernel_symbols(den, linkage), linkage)))
    for r in linkage.RESPONSES:
        if r not in cut_names:
            e = derivation.open_form.get(r, derivation.responses[r])  # shaking: no cut force
            pairs.append((sp.Symbol(r), to_kernel_symbols(sp.trigsimp(e), linkage)))
    return pairs


def reduce_statements(named, hoist, design_syms, outputs, linkage):
    """One CSE over all named per-sample quantities, after hoisting and Horner.

    Parameters
    ----------
    named : list of (Symbol, Expr)
        Per-sample quantities in evaluation order.
    hoist : Hoister
        Collects the per-design subexpressions (its ``order`` becomes the design block).
    design_syms : set of Symbol
        Everything known once per design.
    outputs : set of Symbol
        The quantities of ``named`` that are outputs (printed where they are stored).

    Returns
    -------
    design, sample : list of (Symbol, Expr)
        Per-design and per-sample statements (the sample block not yet ordered).
    reduced_outputs : dict
        Output Symbol -> Expr in the statements' symbols.
    """
    inverses = {inverse for *_, inverse in linkage.DETERMINANTS}
    exprs = [_horner(hoist(e), design_syms | set(hoist.defs.values())) if s not in inverses else e for s, e in named]
    temps, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("x"), order="canonical", ignore=())
    design = list(hoist.order)
    design_temps = {s for s, _ in design}
    sample = []
    for sym, e in temps:
        if e.free_symbols <= design_syms | design_temps:
            design.append((sym, e))
            design_temps.add(sym)
        else:
            sample.append((sym, e))
    reduced_outputs = {}
    for s, e in zip((s for s, _ in named), reduced):
        if s in outputs:
            reduced_outputs[s] = e
        else:
            sample.append((s, e))  # a named intermediate
    return design, sample, reduced_outputs


def kernel_statements(derivation, linkage) -> KernelStatements:
    """Every statement of the response and objective kernels, checked, unprinted."""
    inputs = design_inputs(linkage)
    design_syms = set(inputs) | {s for _, ca, sa in alpha_trig(linkage) for s in (ca, sa)}
    hoist = Hoister(design_syms)
    position = position_statements(hoist, linkage)
    responses = response_statements(derivation, linkage)
    named = mass_centre_line_statements(linkage) + rate_statements(linkage) + responses
    cut = cut_forces(linkage)
    response_syms = {s for s, _ in responses if s not in cut}
    design, sample, outputs = reduce_statements(named, hoist, design_syms, response_syms, linkage)
    known = design_syms | {s for s, _ in design} | set(SAMPLE_INPUTS) | {s for s, _ in position}
    sample = order_statements(sample, known)
    by_name = {s.name: e for s, e in outputs.items()}
    state = (*linkage.RATES[1:], *linkage.ACCELERATIONS[1:])
    by_name.update({k.name: k for k in (*state, *cut)})
    statements = KernelStatements(
        design=alpha_statements(linkage) + design,
        position=position,
        sample=sample,
        outputs={n: by_name[n] for n in [*(k.name for k in state), *linkage.RESPONSES]},
    )
    check_defined(statements, inputs)
    return statements


def print_statements(statements: KernelStatements) -> dict:
    """The one printing step: every block as (name, code) strings for the templates."""
    printer = KernelPrinter()
    code = lambda pairs: [(s.name, printer.doprint(e)) for s, e in pairs]  # noqa: E731
    return {
        "design": code(statements.design),
        "position": code(statements.position),
        "roots": statements.roots(),
        "sample": code(statements.sample),
        "outputs": {n: printer.doprint(e) for n, e in statements.outputs.items()},
    }


def kernel_blocks(derivation, linkage) -> dict:
    """Printed statements of the kernels (see :func:`print_statements`)."""
    return print_statements(kernel_statements(derivation, linkage))
