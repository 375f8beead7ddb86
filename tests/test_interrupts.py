"""Ctrl-C at several moments of optimize, reproduce and study (issue 28): exit 130, one
line on stderr and no traceback, nothing half-written, what the README promises kept
(the best design so far, finished runs, a resumable study), and never lost.

The moments are made certain, not waited for: a plugin algorithm (or a hook imported
before the command line) writes a file when the moment has come, or sends the signal
itself from where Python swallows exceptions (a ``__del__``, as in a weakref callback).
A study is signalled as a terminal does, the whole process group (its Dask workers too).
"""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from fourbar import load_result

#: A random search that, at generation 3, either waits for the test's SIGINT (mode
#: "wait", after writing the file FOURBAR_TEST_READY) or sends SIGINT from a __del__ (mode
#: "swallow": Python prints "Exception ignored" there and goes on).
PLUGIN = textwrap.dedent("""
    import os, signal, time
    from types import SimpleNamespace
    from fourbar.optim import Algorithm, register

    class Swallowed:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)

    @register
    class Waiting(Algorithm):
        name, label = "waiting", "waiting search"

        def initial_evaluations(self):
            return 20

        def evaluations_per_generation(self):
            return 20

        def setup(self, ctx):
            U = ctx.initial_population(20)
            return SimpleNamespace(U=U, F=ctx.evaluate(U))

        def step(self, ctx, state, generation):
            if generation == 3:
                if os.environ["FOURBAR_TEST_MODE"] == "swallow":
                    Swallowed()  # dropped at once
                else:
                    open(os.environ["FOURBAR_TEST_READY"], "w").close()
                    for _ in range(6000):  # the test's SIGINT comes meanwhile (at most 60 s)
                        time.sleep(0.01)
            state.U = ctx.rng.random((20, ctx.d))
            state.F = ctx.evaluate(state.U)
""")

#: Imported before the command line: the first figure saved drops an object whose __del__
#: sends SIGINT (an interrupt Python would swallow while the run's files are written).
SWALLOW_IN_FIGURES = textwrap.dedent("""
    import signal
    import matplotlib.figure

    class Swallowed:
        def __del__(self):
            signal.raise_signal(signal.SIGINT)

    _savefig, _done = matplotlib.figure.Figure.savefig, []

    def savefig(self, *args, **kwargs):
        if not _done:
            _done.append(True)
            Swallowed()
        return _savefig(self, *args, **kwargs)

    matplotlib.figure.Figure.savefig = savefig
""")


def _start(argv, tmp_path, hook=None, **env):
    """``fourbar ARGV`` in its own process group (``hook``: a module's text imported first)."""
    if hook is None:
        cmd = [sys.executable, "-m", "fourbar.cli"]
    else:
        (tmp_path / "hook.py").write_text(hook)
        cmd = [sys.executable, "-c", f"import sys; sys.path.insert(0, {str(tmp_path)!r}); import hook; "
               "from fourbar.cli import main; sys.exit(main())"]  # fmt: skip
    return subprocess.Popen(
        [*cmd, *map(str, argv)],
        cwd=tmp_path,
        env={**os.environ, **env},
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _wait_for(proc, pattern, folder, timeout=180):
    """Until a file matching ``pattern`` exists under ``folder`` (the moment to interrupt)."""
    deadline = time.monotonic() + timeout
    while not list(Path(folder).glob(pattern)):
        if proc.poll() is not None:
            out, err = proc.communicate()
            pytest.fail(f"ended ({proc.returncode}) before {pattern} appeared: {err}")
        if time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"no {pattern} in {timeout} s")
        time.sleep(0.02)


def _finish(proc, timeout=300):
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        out, err = proc.communicate()
        pytest.fail(f"still running {timeout} s on (the interrupt lost?): {err}")
    return proc.returncode, out, err


def _interrupted(code, err, line):
    """Exit status 130 and ``line`` the only line on stderr (no traceback of any thread or process)."""
    assert code == 130, err
    assert err.strip().splitlines() == [line], err


def _nothing_half_written(folder):
    """No temporary of an atomic write left (".name.XXXX.tmp"), every JSON and NPZ whole."""
    for path in Path(folder).rglob("*"):
        assert not path.name.startswith("."), path
        if path.suffix == ".json":
            json.loads(path.read_text())
        elif path.suffix == ".npz":
            with np.load(path) as z:
                [z[k] for k in z.files]


@pytest.fixture
def plugin(tmp_path):
    path = tmp_path / "waiting.py"
    path.write_text(PLUGIN)
    return path


def _optimize(plugin, out):
    return ["optimize", "--plugin", plugin, "--case", 3, "--algorithm", "waiting", "--iterations", 10,
            "--quiet", "--out", out]  # fmt: skip


# ------------------------------------------------------------------------------------ optimize


@pytest.mark.slow  # a subprocess run of 4-6 s: the default tier keeps under 3 min
def test_optimize_interrupted_in_a_generation_keeps_the_best_so_far(plugin, tmp_path):
    out, ready = tmp_path / "run", tmp_path / "ready"
    proc = _start(_optimize(plugin, out), tmp_path, FOURBAR_TEST_MODE="wait", FOURBAR_TEST_READY=ready)
    _wait_for(proc, "ready", tmp_path)
    os.killpg(proc.pid, signal.SIGINT)
    code, _, err = _finish(proc)
    _interrupted(code, err, f"fourbar: interrupted; best result so far written to {out / 'result.json'}")
    r = load_result(out / "result.json")
    assert r["interrupted"] is True and r["feasible"] is True and r["evaluations"] == 60  # 3 generations of 20
    _nothing_half_written(out)


@pytest.mark.slow  # a subprocess run: 6-7 s
def test_an_interrupt_python_swallows_in_a_del_is_not_lost(plugin, tmp_path):
    out = tmp_path / "run"
    code, _, err = _finish(_start(_optimize(plugin, out), tmp_path, FOURBAR_TEST_MODE="swallow"))
    _interrupted(code, err, f"fourbar: interrupted; best result so far written to {out / 'result.json'}")
    r = load_result(out / "result.json")
    assert r["interrupted"] is True and r["evaluations"] < 220  # stopped before the 10 generations ended
    _nothing_half_written(out)


def test_an_interrupt_swallowed_after_the_last_safe_point_still_ends_in_130(tmp_path):
    # simulate's first print drops an object whose __del__ sends SIGINT: nothing polls after it
    hook = textwrap.dedent("""
        import builtins, signal

        class Swallowed:
            def __del__(self):
                signal.raise_signal(signal.SIGINT)

        _print, _done = builtins.print, []

        def print(*args, **kwargs):
            if not _done:
                _done.append(True)
                Swallowed()
            return _print(*args, **kwargs)

        builtins.print = print
    """)
    code, out, err = _finish(_start(["simulate"], tmp_path, hook=hook))
    assert "F_shx" in out  # the command's output is all there
    _interrupted(code, err, "fourbar: interrupted")


@pytest.mark.slow  # a subprocess run of 4-6 s: the default tier keeps under 3 min
def test_an_interrupt_while_the_files_are_written_keeps_them(tmp_path):
    # the first figure saved sends SIGINT (not swallowed): the run itself had finished
    hook = textwrap.dedent("""
        import signal
        import matplotlib.figure

        _savefig, _done = matplotlib.figure.Figure.savefig, []

        def savefig(self, *args, **kwargs):
            if not _done:
                _done.append(True)
                signal.raise_signal(signal.SIGINT)
            return _savefig(self, *args, **kwargs)

        matplotlib.figure.Figure.savefig = savefig
    """)
    out = tmp_path / "run"
    argv = ["optimize", "--case", 3, "--algorithm", "cs", "--iterations", 2, "--quiet", "--out", out]
    code, _, err = _finish(_start(argv, tmp_path, hook=hook))
    _interrupted(code, err, f"fourbar: interrupted; best result so far written to {out / 'result.json'}")
    assert load_result(out / "result.json")["interrupted"] is False  # as it says: written, and whole
    assert {"responses.png", "mechanism.png", "convergence.png", "design.json"} <= {p.name for p in out.iterdir()}
    _nothing_half_written(out)


@pytest.mark.slow  # a subprocess run of 4-6 s: the default tier keeps under 3 min
def test_the_convex_search_interrupted_inside_a_cone_program(tmp_path):
    # the fifth cone program of the run sends SIGINT from inside cvxpy's solve
    hook = textwrap.dedent("""
        import signal
        import cvxpy

        _solve, _calls = cvxpy.Problem.solve, []

        def solve(self, *args, **kwargs):
            _calls.append(1)
            if len(_calls) == 5:
                signal.raise_signal(signal.SIGINT)
            return _solve(self, *args, **kwargs)

        cvxpy.Problem.solve = solve
    """)
    out = tmp_path / "run"
    argv = ["optimize", "--case", 3, "--algorithm", "convex", "--balanced", "--iterations", 3, "--quiet", "--out", out]
    code, _, err = _finish(_start(argv, tmp_path, hook=hook))
    _interrupted(code, err, f"fourbar: interrupted; best result so far written to {out / 'result.json'}")
    r = load_result(out / "result.json")
    assert r["interrupted"] is True and r["feasible"] is True
    _nothing_half_written(out)


# ----------------------------------------------------------------------------------- reproduce


@pytest.mark.slow  # a subprocess run of 4-6 s: the default tier keeps under 3 min
def test_reproduce_does_not_lose_an_interrupt_swallowed_in_its_first_run(tmp_path):
    out = tmp_path / "table3"
    argv = ["reproduce", "--iterations", 1, "--quiet", "--out", out]
    code, _, err = _finish(_start(argv, tmp_path, hook=SWALLOW_IN_FIGURES))
    _interrupted(code, err, f"fourbar: interrupted; finished runs are kept in {out}/ and a rerun resumes")
    (first,) = [p.parent for p in out.glob("*/result.json")]  # the run whose files it came in, and no other
    assert load_result(first / "result.json")["interrupted"] is False
    assert not (out / "table3.md").exists()
    _nothing_half_written(out)


@pytest.mark.slow
def test_reproduce_interrupted_after_its_first_run_resumes(tmp_path):
    out = tmp_path / "table3"
    argv = ["reproduce", "--iterations", 1, "--quiet", "--out", out]
    proc = _start(argv, tmp_path)
    _wait_for(proc, "*/result.json", out)
    os.killpg(proc.pid, signal.SIGINT)
    code, _, err = _finish(proc)
    _interrupted(code, err, f"fourbar: interrupted; finished runs are kept in {out}/ and a rerun resumes")
    assert not (out / "table3.md").exists()
    _nothing_half_written(out)
    finished = {p.parent.name: p.stat().st_mtime_ns for p in out.glob("*/result.json")
                if not load_result(p)["interrupted"]}  # fmt: skip
    assert finished
    code, stdout, err = _finish(_start(argv, tmp_path))  # the rerun reuses them and does the rest
    assert code == 0, err
    assert (out / "table3.md").exists() and len(list(out.glob("*/result.json"))) == 10
    assert all((out / name / "result.json").stat().st_mtime_ns == t for name, t in finished.items())


# --------------------------------------------------------------------------------------- study


def _study(out, *extra):
    return ["study", "--cases", 3, "--algorithms", "cs", "--seeds", 3, "--evaluations", 1000, "--workers", 1,
            "--quiet", "--out", out, *extra]  # fmt: skip


#: Imported before the command line: the file FOURBAR_TEST_READY once Dask has started a
#: worker process (which then still imports its modules).
WORKER_STARTED = textwrap.dedent("""
    import multiprocessing.process, os

    _start = multiprocessing.process.BaseProcess.start

    def start(self):
        _start(self)
        if "Dask Worker" in str(self.name):
            open(os.environ["FOURBAR_TEST_READY"], "w").close()

    multiprocessing.process.BaseProcess.start = start
""")


@pytest.mark.slow  # three subprocess studies of 2.5-4 s
@pytest.mark.parametrize(
    "moment, hook",
    [
        ("study/study.json", None),  # written just before the Dask cluster starts
        ("ready", WORKER_STARTED),  # while the cluster starts: its worker process is importing
        ("study/runs/case3/cs/seed001.json", None),  # the first run is in, the second running on the worker
    ],
    ids=["before the cluster", "while the cluster starts", "in a run"],
)
def test_study_interrupted_from_the_terminal(tmp_path, moment, hook):
    out = tmp_path / "study"
    proc = _start(_study(out), tmp_path, hook=hook, FOURBAR_TEST_READY=tmp_path / "ready")
    _wait_for(proc, moment, tmp_path)
    os.killpg(proc.pid, signal.SIGINT)  # a terminal's Ctrl-C: this process and its Dask workers
    code, _, err = _finish(proc)
    _interrupted(code, err, f"fourbar: interrupted; finished runs are kept in {out}/runs and a rerun resumes")
    assert not (out / "report.md").exists()
    _nothing_half_written(out)


@pytest.mark.slow
def test_study_interrupted_in_a_run_resumes(tmp_path):
    out = tmp_path / "study"
    proc = _start(_study(out), tmp_path)
    _wait_for(proc, "runs/case3/cs/seed001.json", out)
    os.killpg(proc.pid, signal.SIGINT)
    code, _, err = _finish(proc)
    assert code == 130, err
    kept = {p.name: p.stat().st_mtime_ns for p in (out / "runs").rglob("*.json")}
    assert "seed001.json" in kept
    code, _, err = _finish(_start(_study(out), tmp_path))
    assert code == 0, err
    assert err.strip().splitlines()[0].startswith(f"{len(kept)} of 3 runs already in {out}; running")
    assert (out / "report.md").exists() and len(list((out / "runs").rglob("*.json"))) == 3
    assert all((out / "runs" / "case3" / "cs" / n).stat().st_mtime_ns == t for n, t in kept.items())


def test_a_late_interrupt_in_an_atexit_hook_ends_in_130_without_a_traceback(tmp_path):
    hook = textwrap.dedent("""
        import atexit, signal
        atexit.register(signal.raise_signal, signal.SIGINT)  # while the interpreter shuts down
    """)
    code, out, err = _finish(_start(["simulate"], tmp_path, hook=hook))
    assert "F_shx" in out  # the command's own output is all there
    _interrupted(code, err, "fourbar: interrupted")
