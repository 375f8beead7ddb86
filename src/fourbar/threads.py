"""Threads of the evaluator: ``set_threads``, and safe use under ``fork``.

:func:`fourbar.objectives` runs its population in parallel on numba's threading
layer. fourbar does not choose the layer (numba does: ``tbb`` if installed, else
``omp``, else ``workqueue``; ``NUMBA_THREADING_LAYER`` picks one) because each has a
fault the others lack (``tools/bench_threading.py`` times them):

* ``omp`` (GNU OpenMP on Linux, the layer numba loads from a pip install) is
  thread-safe but not fork-safe: a process forked after the parent has used it
  aborts ("fork() called from a process already using GNU OpenMP") at its first
  parallel call, and a ``multiprocessing`` pool then hangs;
* ``workqueue`` is fork-safe but not thread-safe: two Python threads evaluating at
  once abort the process ("Concurrent access has been detected");
* ``tbb`` is both, but numba cannot load the PyPI wheel's ``libtbb.so.12`` from a
  virtual environment's ``lib/`` without ``LD_LIBRARY_PATH``.

So fourbar guards the fork instead: in a process forked after the parent loaded
``omp``, :func:`run_objectives` evaluates in chunks small enough for the kernel's
serial branch (``PARALLEL_MIN_SAMPLES`` design-samples), which never enters OpenMP.
Such a process evaluates on one thread (the pool's processes are the parallelism);
with ``spawn``, ``forkserver`` or any other layer nothing changes.

``OMP_WAIT_POLICY=PASSIVE`` is set only while this process loads the threading
layer (the first parallel evaluation) and only when the user has not set it, then
removed again: GNU OpenMP reads it once, when it loads, and its default (threads
that spin while waiting) took a core from the caller between the calls of an
optimiser on a busy 2-core machine. ``os.environ`` is left as it was, so child
processes and the user's other programs see no change; other OpenMP code in this
process that shares numba's libgomp waits passively too.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

from .generated.kernels import PARALLEL_MIN_SAMPLES

__all__ = ["set_threads", "get_threads", "serial_only", "run_objectives"]

_threads: int | None = None  # set_threads(); None: numba's own setting of the thread
_serial_only = False  # forked from a process that had loaded GNU OpenMP
_layer_loaded = False
_load_lock = threading.Lock()


def set_threads(n: int | None) -> int | None:
    """Threads used by :func:`fourbar.objectives` in this process, from any Python thread.

    Parameters
    ----------
    n : int or None
        1 .. ``numba.config.NUMBA_NUM_THREADS`` (the cores numba found); ``None``
        gives the choice back to numba (``numba.set_num_threads`` of the calling
        thread, default all cores).

    Returns
    -------
    int or None
        The previous setting.

    Notes
    -----
    The setting applies to fourbar's evaluations only (numba's own is restored after
    each call), and results do not depend on it: they are bit-identical for any
    number of threads. In a process forked after its parent used GNU OpenMP the
    evaluator runs on one thread whatever the setting (see the module's doc).
    """
    global _threads
    if n is not None:
        limit = int(getattr(numba.config, "NUMBA_NUM_THREADS"))  # noqa: B009 (mypy: numba.config has no stubs for it)
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)):
            raise TypeError(f"set_threads takes an int or None, got {type(n).__name__}")
        if not 1 <= n <= limit:
            raise ValueError(f"threads must be in 1..{limit} (NUMBA_NUM_THREADS), got {n}")
        n = int(n)
    old, _threads = _threads, n
    return old


def get_threads() -> int:
    """Threads :func:`fourbar.objectives` uses for a large population now (1 in a guarded fork)."""
    if _serial_only:
        return 1
    return numba.get_num_threads() if _threads is None else _threads


def serial_only() -> bool:
    """True in a process forked after its parent loaded GNU OpenMP (see the module's doc)."""
    return _serial_only


def _after_fork_in_child() -> None:
    global _serial_only, _load_lock
    _load_lock = threading.Lock()  # a lock held by another thread at the fork stays held
    try:
        layer = numba.threading_layer()
    except ValueError:  # not loaded yet: the child loads its own
        return
    if layer == "omp":
        _serial_only = True


os.register_at_fork(after_in_child=_after_fork_in_child)


def _load_layer(call: Callable[[], Any]) -> None:
    """The first parallel call, with OpenMP's passive waiting unless the user chose."""
    global _layer_loaded
    with _load_lock:
        if _layer_loaded:
            call()
            return
        ours = "OMP_WAIT_POLICY" not in os.environ
        if ours:
            os.environ["OMP_WAIT_POLICY"] = "PASSIVE"
        try:
            call()
        finally:
            if ours:
                os.environ.pop("OMP_WAIT_POLICY", None)
            _layer_loaded = True


def run_objectives(kernel: Callable[..., None], X: np.ndarray, c1: np.ndarray, *args: Any) -> None:
    """Call the population kernel ``kernel(X, c1, ..., out)`` under the thread policy.

    Parameters
    ----------
    kernel : callable
        ``generated.batch.objectives`` (or ``generated.kernels.objectives``: same
        arguments); its last argument ``out`` (n, 12) is filled.
    X : ndarray, shape (n, 16)
    c1 : ndarray, shape (samples,)
    *args
        The kernel's remaining arguments (``s1, omega, g, out``).
    """
    if not _layer_loaded:  # numba loads the layer at the kernel's first call, of any size
        _load_layer(lambda: _run(kernel, X, c1, args))
    else:
        _run(kernel, X, c1, args)


def _run(kernel: Callable[..., None], X: np.ndarray, c1: np.ndarray, args: tuple) -> None:
    n, samples = X.shape[0], c1.shape[0]
    if n * samples < PARALLEL_MIN_SAMPLES:  # the kernel's serial branch
        kernel(X, c1, *args)
    elif _serial_only:
        step = max(1, (PARALLEL_MIN_SAMPLES - 1) // samples)
        *rest, out = args
        for k in range(0, n, step):
            kernel(X[k : k + step], c1, *rest, out[k : k + step])
    else:
        _parallel(kernel, X, c1, args)


def _parallel(kernel: Callable[..., None], X: np.ndarray, c1: np.ndarray, args: tuple) -> None:
    if _threads is None:
        kernel(X, c1, *args)
        return
    before = numba.get_num_threads()
    numba.set_num_threads(_threads)
    try:
        kernel(X, c1, *args)
    finally:
        numba.set_num_threads(before)
