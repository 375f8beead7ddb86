"""Render the kernel modules and the equations document from templates (strings only)."""

import hashlib
import json
from pathlib import Path

import jinja2
import sympy as sp
from sympy.core import random as sympy_random

from . import counter_rotor, kinematics
from .codegen import kernel_blocks, print_statements
from .kane import SHAKING, Derivation, cut_forces
from .linkages import LINKAGES, REGISTRY
from .regressor import inertial
from .regressor_codegen import pruned, regressor_statements

HERE = Path(__file__).resolve().parent
COMMAND = "python -m derive"


def input_hash() -> str:
    """sha256 over every file that determines the output: derive/**/*.py, the templates and
    the library's registry of linkages (which derive/linkages/ reads)."""
    h = hashlib.sha256()
    files = sorted(HERE.rglob("*.py")) + sorted((HERE / "templates").glob("*.j2")) + [REGISTRY]
    for f in files:
        h.update(f.relative_to(HERE.parent).as_posix().encode())
        h.update(b"\0")
        h.update(f.read_bytes())
        h.update(b"\0")
    h.update(f"sympy {sp.__version__}".encode())
    return h.hexdigest()


def _env():
    return jinja2.Environment(
        loader=jinja2.FileSystemLoader(HERE / "templates"),
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        undefined=jinja2.StrictUndefined,
    )


def header(comment: str, digest: str) -> str:
    return (
        f"{comment} GENERATED FILE - do not edit by hand.\n"
        f"{comment} Written by `{COMMAND}` from derive/ (inputs sha256 {digest}).\n"
        f"{comment} Regenerate with `{COMMAND}`; `{COMMAND} --check` tells whether it is stale."
    )


def prefix(linkage) -> str:
    """The file-name prefix of the linkage's generated files ('' for the four-bar)."""
    return linkage.NAME + "_" if linkage.NAME else ""


def render_kernels(derivation: Derivation, digest: str, linkage) -> str:
    """generated/kernels.py: the response and objective kernels."""
    blocks = kernel_blocks(derivation, linkage)
    kin_lines = [k if isinstance(k, str) else blocks["outputs"][k.name] for k in linkage.KIN_OUTPUTS]
    return (
        _env()
        .get_template("kernels.py.j2")
        .render(
            header=header("#", digest),
            input_hash=digest,
            **design_context(linkage),
            **blocks,
            title=linkage.TITLE,
            kin=kin_lines,
            kin_doc=linkage.KIN_DOC,
            design_source=linkage.DESIGN_SOURCE,
        )
    )


#: Designs per block of generated/batch.py: a multiple of every vector width (8 doubles).
BATCH_BLOCK = 8
#: The narrower blocks for the rest of a population (a lone design: one lane).
BATCH_WIDTHS = (1, 2, 4, BATCH_BLOCK)


def render_batch(derivation: Derivation, digest: str, linkage) -> str:
    """generated/batch.py: the objective kernel vectorised across blocks of designs
    (for a linkage whose ``BATCH`` is set: the four-bar)."""
    blocks = kernel_blocks(derivation, linkage)
    context = design_context(linkage)
    rows = context["design_names"] + [name for name, _ in blocks["design"]]
    return (
        _env()
        .get_template("batch.py.j2")
        .render(
            header=header("#", digest),
            input_hash=digest,
            block=BATCH_BLOCK,
            rows=rows,
            widths_tuple=repr(BATCH_WIDTHS),
            blocks=[("objective_block" if w == BATCH_BLOCK else f"objective_block{w}", w) for w in BATCH_WIDTHS],
            rows_tuple=repr(tuple(rows)),
            kernels=prefix(linkage) + "kernels",
            **context,
            **blocks,
        )
    )


def design_context(linkage) -> dict:
    """Names of the design variables and responses, and which variables must be
    positive or non-negative: read from the SymPy symbols' assumptions."""
    design, responses = linkage.DESIGN, linkage.RESPONSES
    names = [s.name for s in design]
    positive = [k for k, s in enumerate(design) if s.is_positive]
    nonnegative = [k for k, s in enumerate(design) if s.is_nonnegative and not s.is_positive]
    return {
        "n_design": len(design),
        "n_responses": len(responses),
        "design_names": names,
        "responses": list(responses),
        "positive_index": positive,
        "nonnegative_index": nonnegative,
        "design_tuple": repr(tuple(names)),
        "responses_tuple": repr(tuple(responses)),
        "positive_tuple": repr(tuple(names[k] for k in positive)),
        "nonnegative_tuple": repr(tuple(names[k] for k in nonnegative)),
    }


def render_regressor(derivation: Derivation, digest: str, linkage) -> str:
    """generated/regressor.py: Y and dY/dL kernels (plain: the statements Y needs)."""
    statements, entries, derivative_entries = regressor_statements(derivation, linkage)
    plain = pruned(statements, [name for *_, name in entries])
    phi = [s.name for s in inertial(linkage)]
    responses = linkage.RESPONSES
    return (
        _env()
        .get_template("regressor.py.j2")
        .render(
            header=header("#", digest),
            input_hash=digest,
            inertial=phi,
            inertial_tuple=repr(tuple(phi)),
            n_inertial=len(phi) - len(linkage.FIXED_MASSES),
            fixed=[m.name for m in linkage.FIXED_MASSES],
            geometry=[s.name for s in linkage.GEOMETRY],
            design_source=linkage.DESIGN_SOURCE,
            geometry_doc=linkage.GEOMETRY_DOC,
            responses=list(responses),
            responses_tuple=repr(tuple(responses)),
            entries=entries,
            derivative_entries=derivative_entries,
            plain=print_statements(plain),
            full=print_statements(statements),
        )
    )


def _tidy(expr, linkage):
    """A readable form for the document: rational function with a trig-simplified
    numerator and denominator, grouped by the state rates."""
    num, den = sp.fraction(sp.together(sp.sympify(expr)))
    num = sp.collect(sp.trigsimp(sp.expand(num)), [*linkage.ACCELERATIONS, *linkage.RATES])
    return num / sp.trigsimp(den)


def render_equations(derivation: Derivation, digest: str, linkage) -> str:
    """generated/equations.md (with the linkage's prefix): the derivation in LaTeX."""
    doc = linkage.DOC
    names = _symbol_names(linkage)
    latex = lambda e: sp.latex(e, symbol_names=names)  # noqa: E731
    tex, cut = doc["tex"], [s.name for s in cut_forces(linkage)]
    acc = derivation.accelerations
    ctx = {
        "header": header("<!--", digest).replace("\n<!--", " -->\n<!--") + " -->",
        **{
            k: doc[k]
            for k in ("title", "intro", "symbols", "branch", "cut_heading", "multipliers_heading", "reactions_heading")
        },
        "design_source": linkage.DESIGN_SOURCE,
        "position": [(latex(s), latex(e)) for s, e in linkage.position_closed_form()],
        "rates": [(latex(k), latex(v)) for k, v in kinematics.rates(linkage).items()],
        "accelerations": [
            (f"\\ddot {c}_{{{point}}}", latex(sp.trigsimp(acc[f"{c}{key}"])))
            for key, point in doc["points"]
            for c in "xy"
        ],
        # "lambda12**" -> index 12, stars "**"
        "multipliers": [(k[6:].rstrip("*"), "*" * k.count("*"), latex(v)) for k, v in derivation.multipliers.items()],
        "cut": [(tex[n], latex(_tidy(derivation.responses[n], linkage))) for n in cut],
        "open_form": [
            (tex[k], latex(sp.collect(sp.trigsimp(sp.expand(v)), list(cut_forces(linkage)))))
            for k, v in derivation.open_form.items()
            if k not in cut
        ],
        "shaking": [(tex[k], latex(sp.trigsimp(derivation.responses[k]))) for k in SHAKING],
    }
    return _env().get_template("equations.md.j2").render(**ctx)


def _symbol_names(linkage) -> dict:
    """TeX names: theta_p and its rates for every motion coordinate's index p,
    J_{C_p} for every body's inertia, then the linkage's own (``DOC``)."""
    names = {
        sp.Symbol(f"{p}{i}", real=True): f"{t}_{{{i}}}"
        for i in range(1, len(linkage.POSITIONS) + 1)
        for p, t in (("th", r"\theta"), ("dth", r"\dot\theta"), ("ddth", r"\ddot\theta"))
    }
    names.update({J: f"J_{{C_{k}}}" for k, J in enumerate(linkage.INERTIAS, 1) if isinstance(J, sp.Symbol)})
    return {**names, **linkage.DOC["symbol_names"]}


def render_all() -> dict:
    """Every generated file as text: relative path -> content."""
    from .kane import derive

    # SymPy's factorisation inside trigsimp (Wang's algorithm) draws random evaluation
    # points from an unseeded generator: the output is the same, but one run took 100 s
    # and another over 10 min. A fixed seed makes the run time repeatable too.
    sympy_random.seed(0)
    digest = input_hash()
    files = {}
    for linkage in LINKAGES.values():
        d, p = derive(linkage), prefix(linkage)
        files[p + "kernels.py"] = render_kernels(d, digest, linkage)
        if linkage.BATCH:
            files[p + "batch.py"] = render_batch(d, digest, linkage)
        files[p + "regressor.py"] = render_regressor(d, digest, linkage)
        files[p + "equations.md"] = render_equations(d, digest, linkage)
        if linkage is counter_rotor.fb:  # and the four-bar with a counter-rotor geared to its rocker
            files.update(counter_rotor.render(digest, header, _env(), d.responses))
    return {
        **files,
        "__init__.py": header("#", digest) + "\n" + '"""Code generated by derive/: see kernels.py."""\n',
        "manifest.json": json.dumps({"inputs_sha256": digest, "command": COMMAND, "sympy": sp.__version__}, indent=2)
        + "\n",
    }
