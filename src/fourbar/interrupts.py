"""Ctrl-C that is never lost and never lands where it breaks things.

Python turns SIGINT into a KeyboardInterrupt wherever the main thread happens to be. That
goes wrong in two kinds of places: in a weakref callback, a ``__del__`` or an atexit hook,
Python prints "Exception ignored" and carries on (the interrupt is lost); and in code an
exception must not tear apart (Dask's client calls, a cone program's solve) it leaves
tracebacks from other threads, or a half-done solve, behind.

* :func:`install` (the command line does it): every SIGINT is recorded before it is
  raised, so :func:`check` at a safe point (between generations, between runs) raises it
  again when the first one was swallowed, and the command can end in 130 when it was
  swallowed after its last safe point (:func:`received`).
* :class:`deferred`: inside the block SIGINT (and the other signals named) is only
  recorded; the block polls it (:meth:`deferred.check`), and at its end a signal that
  came is handed to the handler that was there before.
* :func:`sigint_blocked`: SIGINT blocked in this thread for the block, so the threads and
  processes started inside inherit the mask (a terminal's Ctrl-C signals the whole
  process group: the Dask workers must leave it to the client).

Outside the main thread (where signal handlers cannot be set) all of this does nothing.
"""

from __future__ import annotations

import os
import signal
import sys
import threading

__all__ = ["install", "uninstall", "received", "check", "deferred", "sigint_blocked"]

_received = False  # a SIGINT came since install()
_python_unraisablehook = sys.unraisablehook


def _main_thread() -> bool:
    return threading.current_thread() is threading.main_thread()


def _record_and_raise(signum, frame):
    global _received
    _received = True
    raise KeyboardInterrupt


def _drop_swallowed_interrupts(unraisable):
    """A KeyboardInterrupt Python cannot raise (in a callback, ``__del__``, atexit) was
    recorded by :func:`_record_and_raise`: no traceback for it."""
    if not (_received and issubclass(unraisable.exc_type, KeyboardInterrupt)):
        _python_unraisablehook(unraisable)


def _late(signum, frame):
    """After the command: exit 130 at once, rather than in the middle of an atexit hook."""
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    os.write(2, b"fourbar: interrupted\n")
    os._exit(130)


def install():
    """Record every SIGINT, then raise KeyboardInterrupt as Python does; returns what
    :func:`uninstall` needs (None outside the main thread)."""
    global _received
    _received = False
    if not _main_thread():
        return None
    previous = signal.signal(signal.SIGINT, _record_and_raise), sys.unraisablehook
    sys.unraisablehook = _drop_swallowed_interrupts
    return previous


def uninstall(previous, late: bool = False) -> None:
    """Undo :func:`install`; ``late=True`` (the process's own command line, which is about
    to exit) instead makes a later SIGINT exit 130 at once."""
    global _received
    if previous is None or not _main_thread():
        return
    if late:
        signal.signal(signal.SIGINT, _late)
        return
    signal.signal(signal.SIGINT, previous[0])
    sys.unraisablehook = previous[1]
    _received = False


def received() -> bool:
    """Has a SIGINT come since :func:`install` (raised, or swallowed where Python ignores exceptions)?"""
    return _received


def check() -> None:
    """A safe point: raise KeyboardInterrupt if a SIGINT came since :func:`install`."""
    if _received:
        raise KeyboardInterrupt


class deferred:  # noqa: N801  (a context manager, used as a function)
    """``with deferred() as d:`` the signals (default SIGINT) are only recorded inside;
    ``d.check()`` raises KeyboardInterrupt if one came; at the end of the block a signal
    that came (and was not raised by ``d.check()``) goes to the handler of before."""

    def __init__(self, *signums: int):
        self.signums = signums or (signal.SIGINT,)
        self.got: list[int] = []
        self.old: dict = {}

    @property
    def pending(self) -> bool:
        return bool(self.got)

    def check(self) -> None:
        if self.got:
            raise KeyboardInterrupt

    def _record(self, signum, frame):
        self.got.append(signum)

    def __enter__(self):
        if _main_thread():
            self.old = {s: signal.signal(s, self._record) for s in self.signums}
        return self

    def __exit__(self, exc_type, exc, tb):
        for s, handler in self.old.items():
            signal.signal(s, handler)
        if exc_type is not None and issubclass(exc_type, KeyboardInterrupt):
            return False  # the interrupt is on its way already
        for s in dict.fromkeys(self.got):
            handler = self.old.get(s)
            if handler is signal.SIG_IGN:
                continue
            if callable(handler):
                handler(s, None)
            else:  # SIG_DFL (or a handler not set from Python): the signal's own action
                signal.raise_signal(s)
        return False


class sigint_blocked:  # noqa: N801
    """SIGINT blocked in this thread inside the block (POSIX); one that came is delivered at its end."""

    def __enter__(self):
        self.old = None
        if _main_thread() and hasattr(signal, "pthread_sigmask"):
            from multiprocessing import resource_tracker

            # it unblocks SIGINT in the thread that first starts it (Dask's IO loop, whose
            # threads start the workers): started here, before the mask
            resource_tracker.ensure_running()
            self.old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        return self

    def __exit__(self, exc_type, exc, tb):
        if self.old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, self.old)
        return False
