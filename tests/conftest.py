"""The suite's set-up: it tests this checkout, and shares the derivation.

The suite tests this checkout (``src/`` and ``generated/``), not an
installed copy of fourbar: see ``tests/_checkout/sitecustomize.py``. Subprocesses
started by the tests inherit ``PYTHONPATH`` with that folder first, so they import
the checkout too.

Helpers shared by the tests are in ``tests/helpers.py``; the mutation-testing hooks in
``tests/mutation_plugin.py``, which only ``tools/mutation.sh`` loads.
"""

import importlib.util
import os
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent / "_checkout"
_spec = importlib.util.spec_from_file_location("_fourbar_checkout", _CHECKOUT / "sitecustomize.py")
checkout = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(checkout)  # puts src/ and generated/ first, before anything imports fourbar
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(_CHECKOUT), str(checkout.ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
)

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def derivation():
    from derive.kane import derive
    from derive.linkages import fourbar

    return derive(fourbar)
