#!/usr/bin/env bash
# Mutation testing of the claims layer (targets and tests: [tool.mutmut] in pyproject.toml;
# results and every surviving mutant explained: docs/testing.md).
#
#   tools/mutation.sh           run, or resume: mutmut keeps its verdicts in mutants/
#   tools/mutation.sh --fresh   start again from scratch (after editing src/ or tests/)
#   tools/mutation.sh 'fourbar.optim.hybrid.*' ...   only the mutants matching these patterns
#   tools/mutation.sh --sample 600    a stratified random sample of 600 mutants (fixed seed,
#                                     tools/mutation_sample.py)
#
# Needs `pip install -e '.[test,mutation]'` (PYTHON=... picks another interpreter).

set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-.venv/bin/python}
"$PY" -c "import mutmut" 2>/dev/null || { echo "mutation.sh: mutmut is missing; run: $PY -m pip install -e '.[test,mutation]'" >&2; exit 2; }
if [ "${1:-}" = "--fresh" ]; then rm -rf mutants; shift; fi
if [ "${1:-}" = "--sample" ]; then
    names=$(nice -n "${MUTATION_NICE:-5}" "$PY" tools/mutation_sample.py "${2:?--sample needs a number}")
    shift 2
    set -- $names "$@"
fi
# mutmut forks one worker per mutant from a process that has already run the tests:
# numba's OpenMP pool is not fork-safe, its workqueue layer is.
export NUMBA_THREADING_LAYER=workqueue
# Numba: mutmut never mutates a decorated function, so @numba.njit kernels (archive.py's,
# generated/) are not targets; their tests are the oracles'. optim/kernels.py (the generation
# step of CS, FA, H-CS-FA) is written as plain functions compiled by assignment, which mutmut
# mutates; their trampolines cannot be compiled, so here each of them runs as plain Python
# for that module's mutants and mutmut's stats run, and as a compiled copy of the original
# code for every other mutant (NUMBA_DISABLE_JIT=1 would run every kernel, generated/ too,
# as Python: far slower).
export FOURBAR_OPTIM_KERNELS=mutation
export PYTHONHASHSEED=0
# each covering test runs once per mutant: fewer hypothesis examples (the seeds of the
# strategies still vary), the default suite keeps its 200-300
export FOURBAR_HYPOTHESIS_EXAMPLES=${FOURBAR_HYPOTHESIS_EXAMPLES:-15}
# (test_run.py, whose fixture read FOURBAR_CASE3_ITERATIONS, is no longer in the selection)
# tools/mutation_run.py: mutmut's run with the selected tests collected once, not once per
# mutant (MUTATION_RUNNER=mutmut: mutmut's own workers, each a whole pytest session)
if [ "${MUTATION_RUNNER:-collected}" = mutmut ]; then run=(-m mutmut run); else run=(tools/mutation_run.py run); fi
nice -n "${MUTATION_NICE:-5}" "$PY" "${run[@]}" --max-children "${MUTATION_JOBS:-2}" "$@" || { echo "mutation.sh: mutmut run failed (see above)" >&2; exit 1; }
"$PY" -m mutmut export-cicd-stats >/dev/null
"$PY" - <<'PY'
import json
s = json.load(open("mutants/mutmut-cicd-stats.json"))
killed = s["killed"] + s.get("timeout", 0) + s.get("segfault", 0)
# a mutant that no selected test reaches counts as surviving
total = killed + s["survived"] + s.get("no_tests", 0)
print(f"mutants: {s['total']}  killed: {killed}  survived: {s['survived']}  "
      f"no tests: {s.get('no_tests', 0)}  skipped: {s.get('skipped', 0)}  suspicious: {s.get('suspicious', 0)}")
print(f"score (killed / (killed + survived + no tests)): {100 * killed / max(total, 1):.1f} %")
PY
echo "survivors: $PY -m mutmut results; one of them: $PY -m mutmut show NAME"
