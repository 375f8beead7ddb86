"""The one-time compilation of the kernels: a command that is about to wait for it says so.

Numba compiles each generated kernel on its first call and keeps the machine code in its
cache (``generated/__pycache__``, or ``NUMBA_CACHE_DIR``); later processes load it in
about a second. The first command after an install (or after ``python -m derive``)
compiles instead, half a minute for ``simulate`` and minutes for ``optimize`` or
``reproduce`` on 2 cores, which without a word looks like a hang. :func:`notice` reads
Numba's cache index of the kernels every command uses (the same freshness test Numba
makes: its version and the source's stamp) and gives the line to print, or None.
"""

from __future__ import annotations

import importlib

from . import registry

#: Which of a linkage's ``first_kernels`` (:attr:`fourbar.model.LinkageModel.first_kernels`)
#: each command waits for first: a simulation or a picture the series kernel, an
#: optimisation the population's.
KERNEL_OF_COMMAND = {
    "simulate": "series",
    "draw": "series",
    "optimize": "population",
    "reproduce": "population",
    "study": "population",
}


def _cached(module: str, name: str) -> bool | None:
    """Whether Numba's cache holds a compiled version of ``module.name`` for this source
    (None when that cannot be told: no cache, or Numba's internals changed)."""
    try:
        dispatcher = getattr(importlib.import_module(module), name)
        index = dispatcher._cache._cache_file._load_index()  # Numba's own freshness test
    except Exception:  # noqa: BLE001  (an internal API: say nothing rather than fail a command)
        return None
    return bool(index)


def notice(command: str, linkage: str | None) -> str | None:
    """The line to print before ``command`` on ``linkage`` (a registry name) when the
    kernel it calls first is not compiled for this machine yet, else None."""
    kind = KERNEL_OF_COMMAND.get(command)
    kernel = registry.get(linkage).first_kernels.get(kind) if kind else None
    if kernel is None or _cached(*kernel) is not False:
        return None
    return (
        "fourbar: compiling the Numba kernels for this machine, once (about half a minute for "
        "simulate, a few minutes for optimize or reproduce on 2 cores); later commands load them "
        "from the cache in about a second"
    )
