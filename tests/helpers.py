"""Helpers shared by the tests: random designs in the brief's boxes, error measures, the CLI.

(``tests/conftest.py`` has made ``import fourbar`` load this checkout before any test
module imports this one.)
"""

import os

import numpy as np

from fourbar import benchmark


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
