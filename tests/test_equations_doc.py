"""The derived equations as documents: generated/equations.md (four-bar) and
generated/slider_crank_equations.md, written by one render function from one template.

The slider-crank's document is checked against the slider's own Newton law (a point
mass m3 on a frictionless guide y = e: along the guide -X_B = m3 x_B'', across it
N - Y_B - m3 g = 0), not against the derivation that printed it; the documents must
carry the current inputs hash (not stale) and be linked from the docs."""

import re
from pathlib import Path

import sympy as sp

from derive.render import input_hash

ROOT = Path(__file__).resolve().parent.parent
FOUR, SLIDER = ROOT / "generated" / "equations.md", ROOT / "generated" / "slider_crank_equations.md"


def _equations(path):
    """{lhs: rhs} of the document's display equations ($$ lhs = rhs $$)."""
    eqs = {}
    for line in path.read_text().splitlines():
        m = re.fullmatch(r"\$\$ (.+?) = (.+) \$\$", line)
        if m:
            eqs[m.group(1)] = m.group(2)
    return eqs


def _latex(expr):
    names = {sp.Symbol("ddxB", real=True): r"\ddot x_{B}"}
    return sp.latex(expr, symbol_names=names)


def test_both_documents_carry_the_current_inputs_hash():
    digest = input_hash()
    for f in (FOUR, SLIDER):
        assert f"(inputs sha256 {digest})" in f.read_text().splitlines()[1], f"{f.name} is stale"


def test_one_template_same_sections_in_the_same_order():
    def headings(f):
        return [line for line in f.read_text().splitlines() if line.startswith("## ")]

    four, slider = headings(FOUR), headings(SLIDER)
    assert len(four) == len(slider) == 6
    for k in (0, 1, 5):  # kinematics, mass-centre accelerations, shaking loads: worded alike
        assert four[k] == slider[k]


def test_the_slider_crank_document_obeys_the_sliders_newton_law():
    eq = _equations(SLIDER)
    m3, g = sp.Symbol("m3", positive=True), sp.Symbol("g", positive=True)
    ddxB, YB = sp.Symbol("ddxB", real=True), sp.Symbol("Y_B", real=True)
    assert eq["X_{B}"] == _latex(-m3 * ddxB)  # along the guide: -X_B = m3 x_B''
    assert eq["N"] == _latex(YB + m3 * g)  # across it: N - Y_B - m3 g = m3 * 0
    # the closure on the guide: B = A + L2 e(theta2) at height e, x_B = L1 c1 + L2 c2
    L1, e = sp.Symbol("L1", positive=True), sp.Symbol("e", real=True)
    s1, c1 = sp.Symbol("s1", real=True), sp.Symbol("c1", real=True)
    assert eq["h"] == _latex(e - L1 * s1) and eq["s_{2}"] == r"\frac{h}{L_{2}}"
    assert eq["x_{B}"] == _latex(L1 * c1 + sp.Symbol("S", real=True)) and eq["c_{2}"] == r"\frac{S}{L_{2}}"
    assert "X_{O_4}" not in eq and "X_{O_1}" in eq and "M_1" in eq


def test_the_documents_are_linked_from_the_docs():
    for doc, target in (
        (ROOT / "docs" / "slider_crank.md", "../generated/slider_crank_equations.md"),
        (ROOT / "README.md", "generated/slider_crank_equations.md"),
    ):
        assert f"]({target})" in doc.read_text(), doc.name
        assert (doc.parent / target).resolve() == SLIDER.resolve() and SLIDER.is_file()
