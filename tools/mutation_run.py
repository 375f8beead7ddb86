"""``mutmut run``, with the tests collected once instead of once per mutant.

tools/mutation.sh runs this in place of ``python -m mutmut run`` (same arguments). mutmut
forks one worker per mutant from its main process, and each worker calls ``pytest.main``:
configuration, plugin registration and the collection of every selected test file, about
0.25 s of a median worker's 0.35 s (profiled over 40 mutants of round 5's run 2, whose
tests took 0.05 s). Here the main process collects the selected tests once, right before
the first fork, into a pytest session that is configured and never finished; a worker then
runs its mutant's tests through that session's own ``pytest_runtest_protocol``, in the
order and scope tests/mutation_plugin.py gives them, stopping at the first failure as ``-x``
does. mutmut's scheduling, timeouts, verdicts and result files are its own; only the
worker's test call changes. Each worker is a fork of the collected, never-run session, so
fixtures and module state start fresh for every mutant, as before.

It uses two pytest internals (``_pytest.config._prepareconfig`` and
``Config._do_configure``, stable since pytest 7) and mutmut's runner classes (pinned below
4 in pyproject.toml).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import sys
import tempfile
from pathlib import Path

from _pytest.outcomes import Exit
from mutmut import __main__ as mutmut_main
from mutmut.configuration import config as mutmut_config
from mutmut.configuration import get_mutants_dir
from mutmut.runners.harness import BadTestExecutionCommandsException, PytestRunner
from mutmut.utils.file_utils import change_cwd
from mutmut.workers import isolation
from mutmut.workers.isolation import ForkRunner, ProcessIsolation


class CollectedOnceRunner(PytestRunner):
    """A :class:`PytestRunner` whose mutant runs reuse one collected session."""

    def __init__(self) -> None:
        super().__init__()
        self._session = None
        self._items: dict[str, object] = {}

    def collect(self) -> None:
        """Configure pytest and collect the selected tests, in mutmut's main process."""
        from _pytest.config import _prepareconfig
        from _pytest.main import Session

        # --capture=sys: a worker's captured output stays in its own memory (the default,
        # fd capture, would share one temporary file among the parent and every worker)
        args = (
            ["--rootdir=.", "--tb=native", "-x", "-q", "-p", "no:randomly", "-p", "no:random-order", "--capture=sys"]
            + self._pytest_add_cli_args_test_selection
            + self._pytest_add_cli_args
        )
        # pytest's terminal writer and capture keep the streams they find here: a worker
        # must write to nowhere (as mutmut's own workers do), not into mutmut's display
        quiet = open(os.devnull, "w")
        with change_cwd(get_mutants_dir()), contextlib.redirect_stdout(quiet), contextlib.redirect_stderr(quiet):
            config = _prepareconfig(args)
            session = Session.from_config(config)
            config._do_configure()
            config.hook.pytest_sessionstart(session=session)
            config.hook.pytest_collection(session=session)
        if session.testsfailed or not session.items:
            raise SystemExit(
                f"mutation_run.py: collecting the selected tests failed ({session.testsfailed} "
                f"errors, {len(session.items)} tests): run pytest on them to see why"
            )
        self._session = session
        self._items = {item.nodeid: item for item in session.items}

    def run_tests(self, *, mutant_name: str | None, tests) -> int:
        """In a forked worker: run ``tests`` (node ids) under the active mutant.

        Returns pytest's exit code for the same run: 1 when a test failed, 5 when none was
        left to run, 0 otherwise.
        """
        session = self._session
        if session is None:  # not collected (mutmut called this outside its mutant loop)
            return super().run_tests(mutant_name=mutant_name, tests=tests)
        missing = [t for t in tests if t not in self._items]
        if missing:
            raise BadTestExecutionCommandsException(missing)
        config = session.config
        items = [self._items[t] for t in tests]
        with change_cwd(get_mutants_dir()):
            config.hook.pytest_collection_modifyitems(session=session, config=config, items=items)
            session.items = items
            session.testscollected = len(items)
            if not items:
                return 5
            # tmp_path: a folder of this worker's own, removed at its end (pytest's numbered
            # folders are cleaned up at a session's finish, which a worker never reaches)
            factory = config._tmp_path_factory
            basetemp = Path(tempfile.mkdtemp(prefix=f"mutant-{os.getpid()}-"))
            factory._given_basetemp, factory._basetemp = basetemp, None
            try:
                for i, item in enumerate(items):
                    nextitem = items[i + 1] if i + 1 < len(items) else None
                    config.hook.pytest_runtest_protocol(item=item, nextitem=nextitem)
                    if session.shouldfail or session.shouldstop:
                        break
            # what pytest.main returns for these (a mutant may raise KeyboardInterrupt)
            except KeyboardInterrupt:
                return 2
            except Exit as stop:
                return 2 if stop.returncode is None else int(stop.returncode)
            except Exception:
                return 3
            finally:
                shutil.rmtree(basetemp, ignore_errors=True)
        return 1 if session.testsfailed else 0


def _runner(max_workers: int = 1):
    if mutmut_config().process_isolation != ProcessIsolation.FORK:
        return isolation.get_mutant_runner(max_workers)
    test_runner = CollectedOnceRunner()
    runner = ForkRunner(max_workers=max_workers, test_runner=test_runner, debug=mutmut_config().debug)
    startup = runner.startup

    def collect_then_startup() -> None:
        test_runner.collect()
        startup()  # gc.freeze(): the collected session is then frozen with the rest

    runner.startup = collect_then_startup
    return runner


if __name__ == "__main__":
    mutmut_main.get_mutant_runner = _runner
    sys.argv = ["mutmut", *sys.argv[1:]]
    mutmut_main.cli()
