"""List the mutants that survived the last `tools/mutation.sh` run, with the changed line.

Reads mutmut's verdicts (``mutants/**/*.py.meta``) and the mutated sources beside them,
so it is much faster than one ``mutmut show`` per mutant. Prints one Markdown table
row per surviving (or untested) mutant: name, original line(s), mutated line(s) and why
it survives, from ``tools/mutation_reasons.toml`` (the first entry whose ``match``, an
fnmatch pattern or a list of them, fits the mutant's name; "UNEXPLAINED" otherwise).
``--update docs/testing.md`` writes the table between the file's
``<!-- survivors -->`` and ``<!-- /survivors -->`` lines instead of printing it.

    python tools/mutation_survivors.py [--status survived,"no tests"] [--fallback DIR] [--update docs/testing.md]
"""

import argparse
import ast
import difflib
import fnmatch
import json
import sys
import tomllib
from pathlib import Path

STATUS = {0: "survived", 5: "no tests", 33: "no tests"}


def functions(path):
    """Mangled function name -> source text, for every function of a mutated file."""
    text = path.read_text()
    lines = text.splitlines()
    out = {}
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)) and "__mutmut_" in node.name:
            out[node.name] = "\n".join(lines[node.lineno - 1 : node.end_lineno])
    return out


def changed_lines(orig, mutant):
    diff = list(difflib.unified_diff(orig.splitlines()[1:], mutant.splitlines()[1:], lineterm="", n=0))
    minus = [d[1:].strip() for d in diff if d.startswith("-") and not d.startswith("---")]
    plus = [d[1:].strip() for d in diff if d.startswith("+") and not d.startswith("+++")]
    return " / ".join(minus), " / ".join(plus)


def survivors(root, wanted, fallback=None):
    """(name, verdict, original, mutated) of the mutants in ``wanted``; a mutant ``root`` has not
    checked takes its verdict from ``fallback`` (another mutants/ folder of the same sources)."""
    for meta in sorted(root.rglob("*.py.meta")):
        codes = json.loads(meta.read_text())["exit_code_by_key"]
        if fallback is not None and (fallback / meta.relative_to(root)).exists():
            old = json.loads((fallback / meta.relative_to(root)).read_text())["exit_code_by_key"]
            codes = {k: (c if c is not None else old.get(k)) for k, c in codes.items()}
        bad = {k: STATUS[c] for k, c in codes.items() if STATUS.get(c) in wanted}
        if not bad:
            continue
        funcs = functions(meta.with_suffix(""))
        for key, status in bad.items():
            mangled = key.rsplit(".", 1)[1]
            orig = funcs.get(mangled.split("__mutmut_")[0] + "__mutmut_orig", "")
            minus, plus = changed_lines(orig, funcs.get(mangled, ""))
            yield key, status, minus, plus


def load_reasons(path):
    """[(patterns, why)] from the TOML file's ``[[reason]]`` tables, in order."""
    if not Path(path).exists():
        return []
    out = []
    for entry in tomllib.loads(Path(path).read_text())["reason"]:
        match = entry["match"]
        out.append(([match] if isinstance(match, str) else list(match), entry["why"]))
    return out


def reason_for(key, reasons):
    for patterns, why in reasons:
        if any(fnmatch.fnmatchcase(key, p) for p in patterns):
            return why
    return "UNEXPLAINED"


def table(rows, reasons):
    cell = lambda s: "`" + s.replace("|", "\\|").replace("`", "'") + "`" if s else ""
    lines = ["| mutant | verdict | original | mutated | why it survives |", "|---|---|---|---|---|"]
    for key, status, minus, plus in rows:
        why = reason_for(key, reasons).replace("|", "\\|")
        lines.append(f"| `{key.replace('fourbar.', '', 1)}` | {status} | {cell(minus)} | {cell(plus)} | {why} |")
    return lines


def write_between_markers(doc, name, lines):
    """Replace what stands between ``<!-- name -->`` and ``<!-- /name -->`` in ``doc`` by ``lines``."""
    text = doc.read_text()
    start, end = f"<!-- {name} -->", f"<!-- /{name} -->"
    if start not in text or end not in text:
        sys.exit(f"{Path(sys.argv[0]).name}: {doc} has no {start} ... {end} lines")
    head, rest = text.split(start, 1)
    doc.write_text(head + start + "\n" + "\n".join(lines) + "\n" + end + rest.split(end, 1)[1])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mutants", default="mutants", help="mutmut's folder (default: mutants)")
    ap.add_argument("--status", default="survived,no tests", help="comma-separated verdicts to list")
    ap.add_argument("--fallback", help="another mutants/ folder for the mutants this one has not checked")
    ap.add_argument("--reasons", default=str(Path(__file__).with_name("mutation_reasons.toml")))
    ap.add_argument("--update", metavar="MARKDOWN", help="write the table into this file between its markers")
    args = ap.parse_args()
    rows = list(
        survivors(Path(args.mutants), set(args.status.split(",")), Path(args.fallback) if args.fallback else None)
    )
    lines = table(rows, load_reasons(args.reasons))
    unexplained = sum("UNEXPLAINED" in line for line in lines)
    if not args.update:
        print("\n".join(lines))
    else:
        write_between_markers(Path(args.update), "survivors", lines)
    print(f"{len(rows)} survivors, {unexplained} unexplained", file=sys.stderr)


if __name__ == "__main__":
    main()
