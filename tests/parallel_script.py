"""Run by tests/test_parallel.py in a fresh interpreter: ``python parallel_script.py MODE``.

The parent evaluates first (so numba's threading layer is loaded before any pool is
made: the situation that hung fork pools), then MODE's pool evaluates chunks of 100
designs of a case problem (above the kernel's serial threshold of 50) and the script
checks them against the parent's values bit for bit and prints "ok".
"""

import multiprocessing as mp
import sys
from concurrent.futures import ProcessPoolExecutor, ThreadPoolExecutor

import numpy as np

import fourbar


def designs():
    b = fourbar.benchmark.BOUNDS["b1-wide"]  # some infeasible rows too
    return b[:, 0] + np.random.default_rng(7).random((400, 16)) * (b[:, 1] - b[:, 0])


def evaluate(args):
    problem, X = args
    return problem(X), fourbar.threads.serial_only()


def main(mode):
    problem = fourbar.problem(1, bounds="b1-wide")
    X = designs()
    want = problem(X)  # the parent uses the threads
    chunks = [(problem, X[k : k + 100]) for k in range(0, len(X), 100)]
    if mode in ("fork", "spawn", "forkserver"):
        with mp.get_context(mode).Pool(2) as pool:
            got = pool.map(evaluate, chunks)
    elif mode == "executor-fork":
        with ProcessPoolExecutor(2, mp_context=mp.get_context("fork")) as ex:
            got = list(ex.map(evaluate, chunks))
    elif mode == "executor-spawn":
        with ProcessPoolExecutor(2, mp_context=mp.get_context("spawn")) as ex:
            got = list(ex.map(evaluate, chunks))
    elif mode == "threads":
        with ThreadPoolExecutor(4) as ex:
            got = list(ex.map(evaluate, chunks * 3))
    else:
        sys.exit(f"unknown mode {mode}")
    F = np.vstack([g[0] for g in got])
    np.testing.assert_array_equal(F, np.vstack([want] * (3 if mode == "threads" else 1)))
    assert np.isinf(F).any() and np.isfinite(F).any()
    guarded = {g[1] for g in got}
    import numba

    print("ok", "serial-guard" if guarded == {True} else "threads", numba.threading_layer())


if __name__ == "__main__":
    main(sys.argv[1])
