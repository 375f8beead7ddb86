"""``--plugin MODULE``: load a user's module that registers algorithms, for the command line.

A plugin is an importable module name (``mypkg.algorithms``) or the path of a Python
file (``./my_algorithms.py``); importing it runs its
:func:`fourbar.optim.register` calls, so ``fourbar optimize --algorithm NAME`` and
``fourbar study --algorithms NAME`` know its algorithms. ``fourbar study`` sends
each run's algorithm class to its Dask worker with the task (a plugin's classes by
value, so the workers need neither the file nor the module; they need ``fourbar``
and what the plugin itself imports).

The command line reads ``--plugin`` before it builds its parser
(:func:`plugins_in_argv`), because the ``--algorithm`` choices come from the registry.
"""

from __future__ import annotations

import importlib
import importlib.util
import sys
from collections.abc import Sequence
from pathlib import Path
from types import ModuleType

from .errors import UsageError

__all__ = ["load_plugin", "plugins_in_argv"]


def load_plugin(spec: str) -> ModuleType:
    """Import the plugin ``spec`` (module name or ``.py`` file) and return the module.

    Raises
    ------
    UsageError
        When the module or file cannot be found or raises on import (one line).
    """
    path = Path(spec)
    try:
        if spec.endswith(".py") or path.is_file():
            if not path.is_file():
                raise UsageError(f"plugin file not found: {spec}")
            name = f"fourbar_plugin_{path.stem}"
            module_spec = importlib.util.spec_from_file_location(name, path)
            if module_spec is None or module_spec.loader is None:
                raise UsageError(f"cannot load plugin file {spec}")
            module = importlib.util.module_from_spec(module_spec)
            sys.modules[name] = module  # so its classes pickle, and by value (see study)
            module_spec.loader.exec_module(module)
            return module
        return importlib.import_module(spec)
    except UsageError:
        raise
    except ModuleNotFoundError as e:
        raise UsageError(f"plugin {spec!r}: {e}") from None
    except Exception as e:  # the user's code failed on import: say where, in one line
        raise UsageError(f"plugin {spec!r} failed on import: {type(e).__name__}: {e}") from None


def plugins_in_argv(argv: Sequence[str]) -> list[str]:
    """The values of every ``--plugin X`` / ``--plugin=X`` in ``argv``, in order."""
    found, args = [], list(argv)
    for k, a in enumerate(args):
        if a == "--plugin" and k + 1 < len(args):
            found.append(args[k + 1])
        elif a.startswith("--plugin="):
            found.append(a.split("=", 1)[1])
    return found
