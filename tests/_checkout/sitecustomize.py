"""Make ``import fourbar`` load this checkout, not an installed copy.

The tests import this module first (``tests/conftest.py``), and subprocesses that
the tests start get its folder on ``PYTHONPATH``, where Python imports it at start-up
as ``sitecustomize``. It puts ``src/`` at the front of ``sys.path`` and maps
``fourbar.generated`` to the top-level ``generated/`` folder, as ``pyproject.toml``
does for an installed package (``[tool.setuptools.package-dir]``).

Without it, ``pytest`` would test whatever ``pip install .`` copied into
site-packages last, while the staleness test of ``generated/`` reads the checkout.
"""

import importlib.abc
import importlib.util
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SRC = ROOT / "src"
GENERATED = ROOT / "generated"


class GeneratedFinder(importlib.abc.MetaPathFinder):
    """Finds ``fourbar.generated`` in ``ROOT/generated`` (its submodules then load from there)."""

    def find_spec(self, name, path=None, target=None):
        if name != "fourbar.generated":
            return None
        return importlib.util.spec_from_file_location(
            name, GENERATED / "__init__.py", submodule_search_locations=[str(GENERATED)]
        )


def use_checkout():
    """Put ``src/`` first on ``sys.path`` and the ``generated/`` finder first on ``sys.meta_path``."""
    if str(SRC) in sys.path:
        sys.path.remove(str(SRC))
    sys.path.insert(0, str(SRC))
    if not any(type(f).__name__ == "GeneratedFinder" for f in sys.meta_path):
        sys.meta_path.insert(0, GeneratedFinder())
    stale = [
        m
        for m, mod in sys.modules.items()
        if m.split(".")[0] == "fourbar" and not str(getattr(mod, "__file__", "") or "").startswith(str(ROOT))
    ]
    if stale:
        raise RuntimeError(f"fourbar was imported from outside {ROOT} before the checkout was put first: {stale}")


use_checkout()
