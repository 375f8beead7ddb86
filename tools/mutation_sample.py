"""Print a stratified random sample of mutmut's mutant names, one a line.

For a score in the time a developer has: ``tools/mutation.sh --sample N`` runs only
these. Each target module gives its share of the ``n`` mutants (proportional, at least
one), drawn with a fixed seed, so the same sources give the same sample. Reads the
names from ``mutants/**/*.py.meta`` (mutmut writes them when it generates the mutants).

    python tools/mutation_sample.py N [--seed S] [--mutants mutants]
"""

import argparse
import json
import random
import re
from collections import defaultdict
from pathlib import Path


def mutant_names(root):
    """Every mutant name under ``root``, by module (``fourbar.experiments.quality`` ...)."""
    by_module = defaultdict(list)
    for meta in sorted(Path(root).rglob("*.py.meta")):
        for key in json.loads(meta.read_text())["exit_code_by_key"]:
            by_module[re.sub(r"\.x.*$", "", key)].append(key)
    return by_module


def sample(by_module, n, seed):
    """About ``n`` names: each module's share rounded, at least one, drawn with ``seed``."""
    total = sum(len(v) for v in by_module.values())
    rng = random.Random(seed)
    out = []
    for module in sorted(by_module):
        names = sorted(by_module[module])
        k = min(len(names), max(1, round(n * len(names) / total)))
        out += rng.sample(names, k)
    return out


def generate(jobs=2):
    """Let mutmut write ``mutants/`` (the first steps of ``mutmut run``, no test run)."""
    from mutmut.__main__ import (
        copy_also_copy_files,
        copy_src_dir,
        create_mutants,
        setup_source_paths,
        store_lines_covered_by_tests,
    )
    from mutmut.configuration import config, get_mutants_dir
    from mutmut.mutation.trampoline import set_mutant_under_test

    set_mutant_under_test("mutant_generation")
    config()
    Path(get_mutants_dir()).mkdir(exist_ok=True)
    copy_src_dir()
    copy_also_copy_files()
    setup_source_paths()
    store_lines_covered_by_tests()
    create_mutants(jobs)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("n", type=int)
    ap.add_argument("--seed", type=int, default=2026)
    ap.add_argument("--mutants", default="mutants")
    args = ap.parse_args()
    by_module = mutant_names(args.mutants)
    if not by_module:
        generate()
        by_module = mutant_names(args.mutants)
    if not by_module:
        raise SystemExit(f"mutation_sample.py: no mutants under {args.mutants}/ (run tools/mutation.sh once)")
    print("\n".join(sample(by_module, args.n, args.seed)))


if __name__ == "__main__":
    main()
