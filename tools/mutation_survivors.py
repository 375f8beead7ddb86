"""List the mutants that survived the last `tools/mutation.sh` run, with the changed line.

Reads mutmut's verdicts (``mutants/**/*.py.meta``) and the mutated sources beside them,
so it is much faster than one ``mutmut show`` per mutant. Prints one Markdown table
row per surviving (or untested) mutant: name, original line(s), mutated line(s); the
"why" column is left for docs/testing.md.

    python tools/mutation_survivors.py [--status survived,"no tests"] > survivors.md
"""
import argparse
import ast
import difflib
import json
from pathlib import Path

STATUS = {0: "survived", 5: "no tests", 33: "no tests"}


def functions(path):
    """Mangled function name -> source text, for every function of a mutated file."""
    text = path.read_text()
    lines = text.splitlines()
    out = {}
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and "__mutmut_" in node.name:
            out[node.name] = "\n".join(lines[node.lineno - 1:node.end_lineno])
    return out


def changed_lines(orig, mutant):
    diff = list(difflib.unified_diff(orig.splitlines()[1:], mutant.splitlines()[1:], lineterm="", n=0))
    minus = [d[1:].strip() for d in diff if d.startswith("-") and not d.startswith("---")]
    plus = [d[1:].strip() for d in diff if d.startswith("+") and not d.startswith("+++")]
    return " / ".join(minus), " / ".join(plus)


def survivors(root, wanted):
    for meta in sorted(root.rglob("*.py.meta")):
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        bad = {k: STATUS[c] for k, c in codes.items() if STATUS.get(c) in wanted}
        if not bad:
            continue
        funcs = functions(meta.with_suffix(""))
        for key, status in bad.items():
            mangled = key.rsplit(".", 1)[1]
            orig = funcs.get(mangled.split("__mutmut_")[0] + "__mutmut_orig", "")
            minus, plus = changed_lines(orig, funcs.get(mangled, ""))
            yield key, status, minus, plus


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mutants", default="mutants", help="mutmut's folder (default: mutants)")
    ap.add_argument("--status", default="survived,no tests", help="comma-separated verdicts to list")
    args = ap.parse_args()
    wanted = set(args.status.split(","))
    print("| mutant | verdict | original | mutated |")
    print("|---|---|---|---|")
    for key, status, minus, plus in survivors(Path(args.mutants), wanted):
        cell = lambda s: "`" + s.replace("|", "\\|").replace("`", "'") + "`" if s else ""
        print(f"| `{key.replace('fourbar.', '', 1)}` | {status} | {cell(minus)} | {cell(plus)} |")


if __name__ == "__main__":
    main()
