"""pytest plugin for mutation testing only: ``tools/mutation.sh`` loads it (``-p
tests.mutation_plugin`` in ``[tool.mutmut]``); the default suite never does.

mutmut sets ``MUTANT_UNDER_TEST`` in every run: ``stats`` for its run of every selected
test (which records how long each takes and which functions it reaches), a mutant's name
in the run of that mutant's tests. This plugin
- records the set-up time of every test in the stats run (mutmut records only the call);
- orders a mutant's tests fastest first and keeps only those in scope
  (:data:`MUTATION_SCOPE`, :data:`MUTATION_TESTS_OF_MODULE`);
- fails a mutant's test that runs far past its stats-run time (a mutant that never ends);
- makes hvapprox's cached directions be computed by the mutant itself;
- freezes the heap of the process mutmut forks its workers from.
(docs/testing.md says why each of these is needed.)
"""

import gc
import json
import os
import signal
from pathlib import Path

import pytest


def _under_mutmut():
    return "MUTANT_UNDER_TEST" in os.environ


_SETUP_TIMES = "mutation-setup-durations.json"  # written into mutants/ by the stats run


def pytest_runtest_logreport(report):
    """Stats run: remember each test's setup time (mutmut records only the call phase)."""
    if os.environ.get("MUTANT_UNDER_TEST") == "stats" and report.when == "setup":
        _setup_durations[report.nodeid] = report.duration


_setup_durations = {}


def pytest_sessionfinish(session):
    if not _under_mutmut():
        return
    if os.environ.get("MUTANT_UNDER_TEST") == "stats" and _setup_durations:
        Path(_SETUP_TIMES).write_text(json.dumps(_setup_durations))
    # mutmut forks one worker per mutant from this process: freezing the heap keeps each
    # worker's garbage collector off the parent's objects (a full collection of numba's and
    # scipy's objects cost more than most tests)
    gc.freeze()


def _module_fixtures(item):
    """Names of the module-scoped fixtures ``item`` uses (pytest keeps no public list)."""
    defs = getattr(getattr(item, "_fixtureinfo", None), "name2fixturedefs", {})
    return tuple(sorted(n for n, d in defs.items() if d and getattr(d[-1], "scope", "function") == "module"))


#: Under mutmut, these slow tests run only for the mutants whose names start with one of the
#: prefixes (a key is a fixture name, or a test's node id without its parameters). mutmut
#: gives a mutant every selected test that reaches its function, however indirectly; these
#: run whole studies or draw figures and reach most of the claims layer, so a surviving
#: mutant anywhere paid for them. The functions they are about keep them; the rest of the
#: layer has its own unit tests (docs/testing.md).
MUTATION_SCOPE = {
    # reproduce() of the paper's Table-3 columns (a module fixture of 10 runs)
    "table3_folder": ("fourbar.experiments.reproduce.", "fourbar.experiments.cases."),
    "tests/test_cases_and_table3.py::test_a_run_minimises_the_cases_objectives": (
        "fourbar.experiments.cases.",
        "fourbar.optim.problem.",
    ),
    # two optimisation runs, then the exact front's cone programs
    "tests/test_report.py::test_exact_front_section_with_fixed_lengths_bounds_every_archive": (
        "fourbar.experiments.report.markdown.x_exact_front_lines",
    ),
    # two optimisation runs (Case 1 and 2, 1500 evaluations): about hvapprox on real archives
    # and the run's reported hypervolume; the optimisers and the archive have their own tests
    "tests/test_hvapprox.py::test_same_double_as_moocore_on_run_archives": (
        "fourbar.experiments.quality.",
        "fourbar.experiments.hvapprox.x_smax",
        "fourbar.experiments.hvapprox.x_outward",
        "fourbar.experiments.hvapprox.x_hv_",
    ),
    # matplotlib figures
    "tests/test_report.py::test_missing_value_shows_as_n_a_and_figures_are_drawn": (
        "fourbar.experiments.report.figures.x_draw_case_figures",
        "fourbar.experiments.report.figures.x_convergence_curves",
        "fourbar.experiments.report.figures.x_step_curve",
        "fourbar.experiments.report.write.x_write_report",
        "fourbar.experiments.report.markdown.x_format",
        "fourbar.experiments.report.markdown.x_median_iqr",
        "fourbar.experiments.statistics.x_pointwise_quartiles",
        "fourbar.experiments.statistics.x_quartiles",
    ),
}
#: A mutant of optim/kernels.py runs that module as plain Python (FOURBAR_OPTIM_KERNELS=mutation,
#: 10-30 x slower than compiled): it runs the tests written for the kernels (against NumPy
#: re-statements, and the populations by hand), not every optimiser test that calls them.
#: hvapprox's functions that compute the directions it caches per process (see
#: :func:`_hvapprox_directions_computed_in_the_test`)
_DIRECTIONS_CODE = tuple(
    f"fourbar.experiments.hvapprox.x_{f}__mutmut_"
    for f in ("_to_longdouble", "_recip_phi", "_rphi_sequence", "directions", "_row_directions")
)
MUTATION_TESTS_OF_MODULE = {
    "fourbar.optim.kernels.": (
        "tests/test_optim_kernels.py",
        "tests/test_algorithms_by_hand.py",
        "tests/test_optim_contracts.py",
        "tests/test_optim_loop_costs.py",
    ),
    # hvapprox's own tests (against moocore, bit for bit) and the hypervolume's
    "fourbar.experiments.hvapprox.": ("tests/test_hvapprox.py", "tests/test_quality.py"),
    # the directions: against moocore's values in 2 to 16 objectives
    **{code: ("tests/test_hvapprox.py",) for code in _DIRECTIONS_CODE},
}


def _clear_hvapprox_directions():
    # imported here: this plugin loads before tests/conftest.py puts the checkout on sys.path
    from fourbar.experiments import hvapprox

    with hvapprox._LOCK:
        hvapprox._CACHE.clear()
        hvapprox._ROWS.clear()


@pytest.fixture(autouse=True)
def _hvapprox_directions_computed_in_the_test(request):
    """Under mutmut's stats run: empty hvapprox's caches of directions before each of its
    tests, so that mutmut sees every one of them reach the code that computes them (else
    only the first test per number of objectives would, and a mutant of that code would
    get only that test). See also :func:`pytest_collection_modifyitems`."""
    if (
        os.environ.get("MUTANT_UNDER_TEST") == "stats"
        and request.node.nodeid.split("::")[0] in MUTATION_TESTS_OF_MODULE["fourbar.experiments.hvapprox."]
    ):
        _clear_hvapprox_directions()
    yield


def _in_mutation_scope(item, mutant):
    for module, files in MUTATION_TESTS_OF_MODULE.items():
        if mutant.startswith(module) and item.nodeid.split("::")[0] not in files:
            return False
    keys = [item.nodeid.split("[")[0], *getattr(item, "fixturenames", ())]
    return all(mutant.startswith(MUTATION_SCOPE[k]) for k in keys if k in MUTATION_SCOPE)


#: Under mutmut, a test of a mutant fails when it runs longer than this many times its time in
#: mutmut's stats run plus the constant (s): a mutant that never ends (``while not stopped or
#: ...``) is then killed by its first test within seconds, where mutmut's own timeout, over the
#: estimate of all the mutant's tests, held a worker for minutes (2.5 min for minimize 96, 107)
_LIMIT_FACTOR, _LIMIT_CONSTANT = 5.0, 10.0
_test_limits: dict[str, float] = {}


class MutantTooSlow(Exception):
    """A test of a mutant ran past its limit (see :data:`_LIMIT_FACTOR`)."""


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_call(item):
    limit = _test_limits.get(item.nodeid)
    if limit is None:  # not under mutmut's mutant runs
        yield
        return

    def too_slow(signum, frame):
        raise MutantTooSlow(f"{item.nodeid} ran past {limit:.0f} s under {os.environ.get('MUTANT_UNDER_TEST')}")

    previous = signal.signal(signal.SIGALRM, too_slow)
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def pytest_collection_modifyitems(config, items):
    """In a mutant's run (which stops at its first failure, -x), the fastest tests first.

    Tests that share a module-scoped fixture stay together, placed by the fixture's set-up
    time plus their fastest test, so the fixture is built once per mutant. Tests outside
    :data:`MUTATION_SCOPE` for the mutant are left out.
    """
    mutant = os.environ.get("MUTANT_UNDER_TEST", "")
    if mutant in ("", "stats", "fail", "list_all_tests", "mutant_generation") or not Path("mutmut-stats.json").exists():
        return
    if mutant.startswith(_DIRECTIONS_CODE):
        # mutmut forks this worker from a process that has run the tests: its cached
        # directions were computed by the original code, so this mutant's would never run
        # (182 mutants of hvapprox survived so in round 4). Computed again here, once per
        # number of objectives, by the mutant.
        _clear_hvapprox_directions()
    kept = [it for it in items if _in_mutation_scope(it, mutant)]
    if len(kept) < len(items):
        config.hook.pytest_deselected(items=[it for it in items if it not in kept])
        items[:] = kept
    calls = json.loads(Path("mutmut-stats.json").read_text()).get("duration_by_test", {})
    setups = json.loads(Path(_SETUP_TIMES).read_text()) if Path(_SETUP_TIMES).exists() else {}
    cost = {it.nodeid: calls.get(it.nodeid, 1.0) for it in items}
    _test_limits.update((nodeid, _LIMIT_FACTOR * c + _LIMIT_CONSTANT) for nodeid, c in cost.items())
    groups = {}
    for it in items:
        shared = _module_fixtures(it)
        groups.setdefault((it.module.__name__, shared) if shared else (it.nodeid,), []).append(it)

    def group_cost(members):
        return min(cost[m.nodeid] for m in members) + max(setups.get(m.nodeid, 0.0) for m in members)

    ordered = sorted(groups.values(), key=group_cost)
    items[:] = [m for g in ordered for m in sorted(g, key=lambda m: cost[m.nodeid])]
