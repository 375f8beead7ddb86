"""fourbar in process pools (fork and spawn), concurrent.futures and threads, without hangs.

Each case runs in a fresh interpreter with a timeout, so a hung pool fails the test
instead of blocking the suite; before the fork guard (fourbar.threads) the fork cases
died with "fork() called from a process already using GNU OpenMP" and hung.
"""

import subprocess
import sys
from pathlib import Path

import pytest

SCRIPT = Path(__file__).with_name("parallel_script.py")
TIMEOUT = 240  # s; a healthy run takes a few seconds (more on a loaded machine)


def run(mode):
    try:
        p = subprocess.run(
            [sys.executable, str(SCRIPT), mode], capture_output=True, text=True, timeout=TIMEOUT, cwd=SCRIPT.parents[1]
        )
    except subprocess.TimeoutExpired:
        pytest.fail(f"{mode}: no answer in {TIMEOUT} s (a hung pool)")
    assert p.returncode == 0, p.stderr[-2000:]
    return p.stdout.split()


@pytest.mark.parametrize("mode", ["fork", "executor-fork"])
def test_fork_pool_after_the_parent_evaluated(mode):
    out = run(mode)
    assert out[0] == "ok"
    # the guard is on exactly when the parent had loaded OpenMP (GNU's, on Linux)
    assert out[1] == ("serial-guard" if out[2] == "omp" else "threads")


@pytest.mark.parametrize(
    "mode",
    [
        pytest.param("spawn", marks=pytest.mark.slow),  # 4-5 s each: a fresh interpreter per worker
        pytest.param("executor-spawn", marks=pytest.mark.slow),
        "threads",
    ],
)
def test_spawn_pools_and_threads(mode):
    out = run(mode)
    assert out[0] == "ok" and out[1] == "threads"


def test_set_threads_applies_to_fourbar_only_and_keeps_the_bits():
    import numba
    import numpy as np

    import fourbar
    from tests.helpers import random_designs

    X = random_designs(np.random.default_rng(5), 300, "b1")
    want = fourbar.objectives(X)
    before = numba.get_num_threads()
    old = fourbar.set_threads(1)
    try:
        assert fourbar.get_threads() == 1
        np.testing.assert_array_equal(fourbar.objectives(X), want)
        assert numba.get_num_threads() == before  # numba's own setting is restored after the call
    finally:
        fourbar.set_threads(old)
    with pytest.raises(ValueError, match="NUMBA_NUM_THREADS"):
        fourbar.set_threads(numba.config.NUMBA_NUM_THREADS + 1)
    with pytest.raises(TypeError):
        fourbar.set_threads(1.5)


def test_import_leaves_the_environment_alone():
    code = (
        "import os; before = dict(os.environ); import fourbar; "
        "fourbar.objectives(fourbar.benchmark.BOUNDS['b1'][:, [0]].T.repeat(100, 0)); "
        "print(dict(os.environ) == before)"
    )
    env = {k: v for k, v in __import__("os").environ.items() if k != "OMP_WAIT_POLICY"}
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=TIMEOUT, env=env)
    assert p.stdout.strip() == "True", p.stderr[-2000:]
