"""The layering the redesign promises (docs/architecture.md), read from the source with ast:

- no import cycle among the library's modules, counting imports inside functions (those
  under ``if TYPE_CHECKING:`` never run and are left out);
- no comparison with a linkage's name outside that linkage's package and the registry:
  what differs between linkages is asked of their :class:`fourbar.model.LinkageModel`;
- no module of src/ or derive/ over 500 lines.
"""

import ast
from pathlib import Path

from fourbar import registry

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "fourbar"


def _modules():
    """Dotted name -> (path, is a package) of every module of src/fourbar."""
    out = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = list(path.relative_to(SRC).with_suffix("").parts)
        package = parts[-1] == "__init__"
        out[".".join(parts[:-1] if package else parts)] = (path, package)
    return out


def _imports(name, path, package, known):
    """The project's modules ``name`` imports, at module level or in a function."""
    here = name.split(".") if package else name.split(".")[:-1]
    found = set()

    def add(target):
        while target and target not in known:
            target = target.rpartition(".")[0]
        if target and target != name and target != "fourbar":  # the package's __init__ is not a layer
            found.add(target)

    def visit(node, type_checking=False):
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            for alias in node.names:
                add(alias.name)
        elif isinstance(node, ast.ImportFrom):
            base = ".".join(here[: len(here) - node.level + 1] + ([node.module] if node.module else []))
            base = base if node.level else (node.module or "")
            for alias in node.names:
                add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in known else base)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text()))
    return found


def _cycles(graph):
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def connect(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                connect(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            connect(v)
    return out


def test_no_import_cycle_counting_imports_in_functions():
    known = _modules()
    graph = {n: _imports(n, p, pkg, known) & set(known) for n, (p, pkg) in known.items()}
    assert _cycles(graph) == []


def test_the_cycle_finder_sees_a_cycle_through_a_function_level_import(tmp_path):
    # the check above could pass by not seeing imports: here a cycle made only by an import
    # inside a function must be found
    a = tmp_path / "a.py"
    a.write_text("from . import b\n")
    b = tmp_path / "b.py"
    b.write_text("def f():\n    from . import a\n")
    known = {"p.a": (a, False), "p.b": (b, False)}
    graph = {n: _imports(n, p, pkg, known) for n, (p, pkg) in known.items()}
    assert _cycles(graph) == [["p.a", "p.b"]]


def _name_comparisons(path):
    """(line, text) of every ``==``, ``!=``, ``in`` or ``not in`` with a linkage's name."""
    names = set(registry.names())
    hits = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Compare):
            sides = [node.left, *node.comparators]
            if any(isinstance(s, ast.Constant) and s.value in names for s in sides):
                hits.append((node.lineno, ast.unparse(node)))
    return hits


def test_no_linkage_name_is_compared_outside_its_package():
    own = {PACKAGE / "registry.py"}
    found = {
        str(p.relative_to(SRC)): _name_comparisons(p)
        for p in sorted(PACKAGE.rglob("*.py"))
        if p not in own and (PACKAGE / "linkages") not in p.parents
    }
    assert {k: v for k, v in found.items() if v} == {}


def test_the_name_check_sees_a_comparison(tmp_path):
    p = tmp_path / "m.py"
    p.write_text('def f(k):\n    return 1 if k == "slider-crank" else 2\n')
    assert _name_comparisons(p) == [(2, "k == 'slider-crank'")]


def test_no_module_over_500_lines():
    # one concept a file (generated code, tests and docs aside): a file past this is two
    root = SRC.parent
    sizes = {
        str(p.relative_to(root)): len(p.read_text().splitlines())
        for d in ("src", "derive")
        for p in (root / d).rglob("*.py")
    }
    assert sizes and {k: n for k, n in sizes.items() if n > 500} == {}
