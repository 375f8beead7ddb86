"""Shared test helpers: random designs in the brief's boxes, and the oracles.

First of all, the suite tests this checkout (``src/`` and ``generated/``), not an
installed copy of fourbar: see ``tests/_checkout/sitecustomize.py``. Subprocesses
started by the tests inherit ``PYTHONPATH`` with that folder first, so they import
the checkout too.
"""
import importlib.util
import os
from pathlib import Path

_CHECKOUT = Path(__file__).resolve().parent / "_checkout"
_spec = importlib.util.spec_from_file_location("_fourbar_checkout", _CHECKOUT / "sitecustomize.py")
checkout = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(checkout)  # puts src/ and generated/ first, before anything imports fourbar
os.environ["PYTHONPATH"] = os.pathsep.join(
    [str(_CHECKOUT), str(checkout.ROOT)] + [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p])

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from fourbar import benchmark  # noqa: E402


def random_designs(rng, n, box="b1"):
    """``n`` designs drawn uniformly in one of the brief's boxes, shape (n, 16)."""
    b = benchmark.BOUNDS[box]
    return b[:, 0] + rng.random((n, 16)) * (b[:, 1] - b[:, 0])


def amplitude_error(a, b):
    """max_i |a_i - b_i| / max_i |b_i| along the last axis (relative to the amplitude,
    since pointwise relative errors are meaningless at zero crossings)."""
    a, b = np.asarray(a), np.asarray(b)
    amp = np.max(np.abs(b), axis=-1)
    return np.max(np.abs(a - b), axis=-1) / np.where(amp > 0, amp, 1.0)


@pytest.fixture(scope="session")
def derivation():
    from derive.kane import derive
    return derive()


def examples(n):
    """Hypothesis examples per test: ``n``, or fewer under ``FOURBAR_HYPOTHESIS_EXAMPLES``
    (tools/mutation.sh runs each covering test once per mutant)."""
    return min(n, int(os.environ.get("FOURBAR_HYPOTHESIS_EXAMPLES", n)))


def run_cli(capsys, *argv):
    """``fourbar.cli.main(argv)`` (arguments as strings): (exit code, stdout, stderr)."""
    from fourbar.cli import main

    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(code, err, match):
    """Exit status 2 and one line on stderr that starts "fourbar: error:" and contains ``match``."""
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("fourbar: error:"), err
    assert match in lines[0], lines[0]
