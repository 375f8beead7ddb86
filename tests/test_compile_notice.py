"""The first command on a fresh cache says it is compiling (issue 27): Numba's own cache
index is read, so the notice appears exactly when Numba will compile."""

import importlib
import sys

import numpy as np

import fourbar
from fourbar import compile_notice


def test_the_cache_test_is_numbas_own(tmp_path, monkeypatch):
    # a fresh module with one cached kernel: not compiled before its first call, compiled after
    (tmp_path / "tiny_kernel.py").write_text(
        "from numba import njit\n\n@njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n"
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    module = importlib.import_module("tiny_kernel")
    try:
        assert compile_notice._cached("tiny_kernel", "twice") is False
        assert module.twice(1.5) == 3.0
        assert compile_notice._cached("tiny_kernel", "twice") is True
        assert compile_notice._cached("tiny_kernel", "no_such_kernel") is None  # cannot tell: silent
    finally:
        sys.modules.pop("tiny_kernel", None)


def test_the_notice_follows_the_kernel_the_command_needs(monkeypatch):
    fourbar.responses(fourbar.benchmark.ORIGINAL)  # compiled (or loaded) in this process: cached
    fourbar.objectives(np.array([fourbar.benchmark.ORIGINAL] * 30))
    assert compile_notice.notice("simulate", "four-bar") is None
    assert compile_notice.notice("optimize", None) is None
    seen = []

    def cold(module, name):
        seen.append((module, name))
        return False

    monkeypatch.setattr(compile_notice, "_cached", cold)
    assert "compiling the Numba kernels" in compile_notice.notice("draw", "four-bar")
    assert "compiling" in compile_notice.notice("study", "slider-crank")
    assert seen == [
        ("fourbar.generated.kernels", "responses"),
        ("fourbar.generated.slider_crank_kernels", "objectives"),
    ]
    assert compile_notice.notice("no-such-command", None) is None
