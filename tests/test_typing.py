"""mypy passes on src/fourbar with the configuration in pyproject.toml, and py.typed ships."""

from pathlib import Path

import pytest
from mypy import api

ROOT = Path(__file__).parents[1]


@pytest.mark.slow
def test_mypy_passes_on_src():
    out, err, status = api.run(["--config-file", str(ROOT / "pyproject.toml"), str(ROOT / "src" / "fourbar")])
    assert status == 0, out + err


def test_py_typed_is_package_data():
    assert (ROOT / "src" / "fourbar" / "py.typed").exists()
    assert '"fourbar" = ["py.typed"]' in (ROOT / "pyproject.toml").read_text()
