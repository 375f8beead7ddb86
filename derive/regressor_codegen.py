"""Kernel statements of the regressor Y(t_i; L) and of its length derivatives dY/dL_k.

The same pipeline as the response kernels (:mod:`derive.codegen`): closed-form
positions, rates, per-design hoisting, one CSE, statements checked and printed once.
Per design the kernel sees only the lengths, gravity and the crank speed.

The rows of the cut forces (four-bar: X_O3, Y_O3) are named per-sample quantities;
every other row is printed in the open form ``row + a Y[X_O3] + b Y[Y_O3]`` of
:func:`derive.regressor.open_regressor`, one term per cut force component.  The
length derivatives are exact: the chain rule in forward mode through every
statement of the program (positions, rates, the cut force rows), dY/dL_k = dY/dL_k
(explicit) + sum_v dY/dv dv/dL_k over the statements v.
"""

import sympy as sp

from . import codegen
from .codegen import (
    SAMPLE_INPUTS,
    Hoister,
    KernelStatements,
    check_defined,
    order_statements,
    raw_position_statements,
    reciprocals,
    reduce_statements,
    to_kernel_symbols,
)
from .kane import cut_forces
from .regressor import inertial, open_regressor
from .symbols import g


def regressor_inputs(linkage):
    """Per design, given to the regressor kernels: the geometry, gravity, crank speed."""
    return (*linkage.GEOMETRY, g, codegen.omega)


def entry_symbol(response, parameter, length=None):
    """The output symbol of Y[response, parameter] (or of its derivative by ``length``)."""
    prefix = "Y" if length is None else f"dY_{length}"
    return sp.Symbol(f"{prefix}_{response}_{parameter}")


def row_statements(derivation, linkage):
    """Named rows of the cut forces (four-bar: X_O3, Y_O3) and the regressor's
    non-zero entries.

    Returns
    -------
    named : list of (Symbol, Expr)
        ``row_X_O3_<p>``, ``row_Y_O3_<p>`` in the kernel symbols.
    entries : dict
        (response index, parameter index) -> Expr of that entry (non-zero only).
    """
    rows = open_regressor(derivation, linkage)
    phi = inertial(linkage)
    cut = [k.name for k in cut_forces(linkage)]
    named, cut_rows = [], {}
    for r in cut:
        for p, e in zip(phi, rows[r]):
            e = reciprocals(to_kernel_symbols(e, linkage), linkage)
            cut_rows[r, p] = 0 if e == 0 else sp.Symbol(f"row_{r}_{p}")
            if e != 0:
                named.append((cut_rows[r, p], e))
    entries = {}
    for i, r in enumerate(linkage.RESPONSES):
        for j, p in enumerate(phi):
            if r in cut:
                e = cut_rows[r, p]
            else:
                row, coefficients = rows[r]
                e = row[j] + sp.Add(*(c * cut_rows[k, p] for k, c in zip(cut, coefficients)))
                e = reciprocals(to_kernel_symbols(e, linkage), linkage)
            if e != 0:
                entries[i, j] = e
    return named, entries


def _derivative(expr, wrt, derivatives):
    """d expr / d wrt, with ``derivatives`` = {statement symbol: its derivative}."""
    d = sp.diff(expr, wrt)
    for v in sorted(expr.free_symbols & set(derivatives), key=str):
        if derivatives[v] != 0:
            d += sp.diff(expr, v) * derivatives[v]
    return d


def differentiate(chain, wrt):
    """Forward-mode derivatives of a straight-line program by one input.

    Parameters
    ----------
    chain : list of (Symbol, Expr)
        Statements in evaluation order.
    wrt : Symbol

    Returns
    -------
    statements : list of (Symbol, Expr)
        ``d<wrt>_<name>`` for every statement whose derivative is not zero.
    derivatives : dict
        Statement symbol -> the symbol of its derivative, or 0.
    """
    derivatives, statements = {}, []
    for sym, e in chain:
        of_statement = e.is_Pow and e.base in derivatives
        if of_statement and e.exp == -1:
            d = -(sym**2) * derivatives[e.base]  # a reciprocal: d(1/x) = -(1/x)^2 dx
        elif of_statement and e.exp == sp.Rational(1, 2):
            d = derivatives[e.base] / (2 * sym)  # a square root: d sqrt(x) = dx / (2 sqrt(x))
        else:
            d = _derivative(e, wrt, derivatives)
        if d == 0:
            derivatives[sym] = 0
        else:
            derivatives[sym] = sp.Symbol(f"d{wrt}_{sym}")
            statements.append((derivatives[sym], d))
    return statements, derivatives


def regressor_statements(derivation, linkage):
    """Every statement of the regressor kernels, checked, unprinted.

    Returns
    -------
    KernelStatements
        Outputs named ``Y_<response>_<parameter>`` and ``dY_<L>_<response>_<parameter>``.
    entries : list of (response index, parameter index, output name)
    derivative_entries : list of (length index, response index, parameter index, output name)
    """
    inputs = regressor_inputs(linkage)
    responses, phi = linkage.RESPONSES, inertial(linkage)
    design_syms = set(inputs)
    hoist = Hoister(design_syms)
    raw_position = raw_position_statements(linkage)
    position = [(s, hoist(e)) for s, e in raw_position]
    rates = codegen.rate_statements(linkage)
    rows, entries = row_statements(derivation, linkage)
    chain = raw_position + rates + rows
    outputs = {entry_symbol(responses[i], phi[j]): e for (i, j), e in entries.items()}
    named = rates + rows + list(outputs.items())
    derivative_entries = []
    for k, L in enumerate(linkage.GEOMETRY):
        statements, derivatives = differentiate(chain, L)
        named += statements
        for (i, j), e in entries.items():
            d = _derivative(e, L, derivatives)
            if d != 0:
                sym = entry_symbol(responses[i], phi[j], L)
                named.append((sym, d))
                outputs[sym] = d
                derivative_entries.append((k, i, j, sym.name))
    design, sample, reduced = reduce_statements(named, hoist, design_syms, set(outputs), linkage)
    known = design_syms | {s for s, _ in design} | set(SAMPLE_INPUTS) | {s for s, _ in position}
    statements = KernelStatements(
        design=design,
        position=position,
        sample=order_statements(sample, known),
        outputs={s.name: reduced[s] for s in outputs},
    )
    check_defined(statements, inputs, SAMPLE_INPUTS)
    plain = [(i, j, entry_symbol(responses[i], phi[j]).name) for i, j in entries]
    return statements, plain, derivative_entries


def pruned(statements: KernelStatements, outputs) -> KernelStatements:
    """Only the design and sample statements that ``outputs`` (names) need."""
    kept = {n: statements.outputs[n] for n in outputs}
    needed = set().union(*(e.free_symbols for e in kept.values()))
    sample = []
    for sym, e in reversed(statements.sample):
        if sym in needed:
            sample.append((sym, e))
            needed |= e.free_symbols
    needed |= set().union(*(e.free_symbols for _, e in statements.position))
    design = []
    for sym, e in reversed(statements.design):
        if sym in needed:
            design.append((sym, e))
            needed |= e.free_symbols
    return KernelStatements(design=design[::-1], position=statements.position, sample=sample[::-1], outputs=kept)
