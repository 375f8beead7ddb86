"""Which instructions the hot loop of the objective kernels compiles to (Numba's ``inspect_asm``).

    .venv/bin/python tools/inspect_vectorisation.py [--no-avx512] [--json] [--asm FILE]

Compiles ``generated/batch.py``'s ``objective_block`` (the kernel vectorised across
designs) and, for contrast, ``generated/kernels.py``'s ``objective_row`` (one design
at a time) in a fresh Numba cache (Numba does not disassemble cached code), finds
each one's hot loop in the assembly -- the innermost loop with the most
floating-point instructions: the body of the loop over the time samples -- and counts its floating-point instructions by kind
(fused multiply-add, multiply, add/subtract, divide, square root) and by
register: ``zmm`` (8 doubles, AVX-512), ``ymm`` (4, AVX2), packed ``xmm`` (2) or
scalar (``...sd``, one double).

``--no-avx512`` compiles for this CPU with its AVX-512 features switched off
(``NUMBA_CPU_FEATURES``), as for a CPU that has AVX2 only.  ``--asm FILE`` writes the
batch kernel's whole assembly to FILE.
"""

import argparse
import collections
import json
import os
import re
import sys
import tempfile
from pathlib import Path

KINDS = (
    ("fma", re.compile(r"vf(n?)m(add|sub)\d{3}")),
    ("mul", re.compile(r"vmul")),
    ("add/sub", re.compile(r"v(add|sub)")),
    ("div", re.compile(r"vdiv")),
    ("sqrt", re.compile(r"vsqrt")),
)
_LABEL = re.compile(r"^(\.LBB\w+):")
_JUMP = re.compile(r"^\s+j\w+\s+(\.LBB\w+)")
_INSN = re.compile(r"^\s+(v\w+)\s+(.*)")


def hot_loop(asm: str) -> list:
    """Lines of the innermost loop (a label and a later jump back to it, with no
    other loop inside) with the most floating-point instructions; [] if none."""
    lines = asm.splitlines()
    labels = {}
    loops = []
    for k, line in enumerate(lines):
        m = _LABEL.match(line)
        if m:
            labels[m.group(1)] = k
        m = _JUMP.match(line)
        if m and m.group(1) in labels:  # a jump back: a loop from the label to here
            loops.append((labels[m.group(1)], k))
    loops = [(a, b) for a, b in loops if not any(a <= c and d <= b and (c, d) != (a, b) for c, d in loops)]
    if not loops:
        return []
    a, b = max(loops, key=lambda ab: sum(sum(c.values()) for c in count(lines[ab[0] : ab[1] + 1]).values()))
    return lines[a : b + 1]


def count(lines) -> dict:
    """{kind: {"zmm"|"ymm"|"xmm"|"scalar": n}} for the floating-point instructions of ``lines``."""
    out = {kind: collections.Counter() for kind, _ in KINDS}
    for line in lines:
        m = _INSN.match(line)
        if not m:
            continue
        op, args = m.groups()
        kind = next((k for k, rx in KINDS if rx.match(op)), None)
        if kind is None or not op.endswith(("pd", "sd")):
            continue
        reg = "scalar" if op.endswith("sd") else "zmm" if "zmm" in args else "ymm" if "ymm" in args else "xmm"
        out[kind][reg] += 1
    return {k: dict(v) for k, v in out.items()}


def _without_avx512() -> str:
    import llvmlite.binding as ll

    ll.initialize_native_target()
    feats = ll.get_host_cpu_features()
    return ",".join(("-" if k.startswith("avx512") else "+" if v else "-") + k for k, v in feats.items())


def inspect(asm_file=None) -> dict:
    """Compile both kernels now and count their hot loops' instructions (see module doc)."""
    import numpy as np

    root = Path(__file__).resolve().parent.parent
    sys.path.insert(0, str(root / "src"))
    from fourbar.generated import batch, kernels
    from fourbar.grid import G, time_grid
    from fourbar.linkages.fourbar.benchmark import ORIGINAL

    _, _, c1, s1, omega = time_grid(300.0, 201, 0.2)
    X = np.tile(ORIGINAL, (batch.BLOCK, 1))
    out = np.empty((batch.BLOCK, 12))
    batch.objective_block(X, 0, c1, s1, omega, G, out)
    kernels.objective_row(X[0], c1, s1, omega, G, out[0])
    asm_batch = batch.objective_block.inspect_asm(batch.objective_block.signatures[0])
    asm_row = kernels.objective_row.inspect_asm(kernels.objective_row.signatures[0])
    if asm_file:
        Path(asm_file).write_text(asm_batch)
    import numba

    loop_b, loop_r = hot_loop(asm_batch), hot_loop(asm_row)
    return {
        "cpu": numba.config.CPU_NAME or "host",
        "features": os.environ.get("NUMBA_CPU_FEATURES", "host"),
        "block": batch.BLOCK,
        "batch": {"lines": len(loop_b), "counts": count(loop_b)},
        "scalar": {"lines": len(loop_r), "counts": count(loop_r)},
    }


def _table(result) -> str:
    regs = ("zmm", "ymm", "xmm", "scalar")
    rows = ["| hot loop | kind | " + " | ".join(regs) + " |", "|---|---|" + "---:|" * len(regs)]
    for name, label in (
        ("batch", f"batch.objective_block (block of {result['block']} designs)"),
        ("scalar", "kernels.objective_row (one design)"),
    ):
        for kind, _ in KINDS:
            c = result[name]["counts"][kind]
            rows.append(f"| {label} | {kind} | " + " | ".join(str(c.get(r, 0)) for r in regs) + " |")
    return "\n".join(rows)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--no-avx512", action="store_true", help="compile as for a CPU with AVX2 only")
    ap.add_argument("--json", action="store_true", help="print the counts as JSON")
    ap.add_argument("--asm", help="write the batch kernel's assembly to this file")
    args = ap.parse_args(argv)
    if "numba" in sys.modules:
        sys.exit("run inspect_vectorisation.py as a program: it must set up Numba's cache and CPU first")
    with tempfile.TemporaryDirectory() as cache:
        os.environ["NUMBA_CACHE_DIR"] = cache  # cached code cannot be disassembled
        if args.no_avx512:
            os.environ["NUMBA_CPU_FEATURES"] = _without_avx512()
        result = inspect(args.asm)
    if args.json:
        print(json.dumps(result, indent=1))
        return
    b, s = result["batch"], result["scalar"]
    print(
        f"CPU {result['cpu']}{' without AVX-512' if args.no_avx512 else ''}; hot loops: "
        f"batch {b['lines']} lines, scalar {s['lines']} lines of assembly"
    )
    print()
    print(_table(result))
    packed = sum(n for c in b["counts"].values() for r, n in c.items() if r != "scalar")
    scalar = sum(c.get("scalar", 0) for c in b["counts"].values())
    print()
    print(f"batch hot loop: {packed} packed and {scalar} scalar floating-point instructions")


if __name__ == "__main__":
    main()
