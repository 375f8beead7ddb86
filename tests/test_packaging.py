"""The wheel carries generated/ as fourbar.generated, and an install of it works on its own.

The rest of the suite imports the checkout (tests/conftest.py); this test builds a
wheel from a copy of the checkout's packaging inputs, installs it into an empty
folder and imports it from there, with nothing of the checkout on the path.
"""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
setuptools = pytest.importorskip("setuptools", reason="building the wheel needs setuptools")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    src = tmp_path_factory.mktemp("sdist")
    for name in ("pyproject.toml", "setup.py", "README.md"):
        shutil.copy2(ROOT / name, src / name)
    for name in ("src", "generated"):
        shutil.copytree(ROOT / name, src / name, ignore=shutil.ignore_patterns("__pycache__", "*.nbi", "*.nbc"))
    out = tmp_path_factory.mktemp("wheel")
    code = f"from setuptools import build_meta; print(build_meta.build_wheel({str(out)!r}))"
    r = subprocess.run([sys.executable, "-c", code], cwd=src, capture_output=True, text=True, env=_clean_env())
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return out / r.stdout.strip().splitlines()[-1]


def _clean_env():
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONNOUSERSITE"] = "1"
    return env


def test_wheel_carries_the_package_and_generated(wheel):
    names = set(zipfile.ZipFile(wheel).namelist())
    for f in (
        "fourbar/__init__.py",
        "fourbar/cli/__init__.py",
        "fourbar/cli/simulate.py",
        "fourbar/optim/__init__.py",
        "fourbar/optim/hybrid.py",
        "fourbar/linkages/fourbar/__init__.py",
        "fourbar/linkages/slider_crank/__init__.py",
        "fourbar/generated/__init__.py",
        "fourbar/generated/kernels.py",
        "fourbar/generated/equations.md",
        "fourbar/generated/manifest.json",
    ):
        assert f in names, f
    assert not any(n.startswith(("tests/", "derive/", "generated/")) for n in names)
    with zipfile.ZipFile(wheel) as z:
        assert z.read("fourbar/generated/kernels.py") == (ROOT / "generated" / "kernels.py").read_bytes()
        assert z.read("fourbar/generated/manifest.json") == (ROOT / "generated" / "manifest.json").read_bytes()


def test_installed_wheel_imports_on_its_own(wheel, tmp_path):
    target = tmp_path / "site"
    r = subprocess.run(
        [sys.executable, "-m", "pip", "install", "-q", "--no-deps", "--no-index", "--target", str(target), str(wheel)],
        capture_output=True,
        text=True,
        env=_clean_env(),
    )
    assert r.returncode == 0, r.stderr[-2000:]
    # importing is enough here: evaluating would compile the kernels afresh (slow);
    # the rest of the suite evaluates the same kernels.py, checked byte-equal above
    code = (
        "import fourbar, fourbar.generated.kernels as k, fourbar.cli, fourbar.optim; "
        "[fourbar.registry.get(n) for n in fourbar.registry.names()]; "
        "print(fourbar.__file__); print(k.__file__); print(callable(k.objectives))"
    )
    env = _clean_env()
    env["PYTHONPATH"] = str(target)
    r = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, env=env)
    assert r.returncode == 0, r.stderr[-2000:]
    init, kern, ok = r.stdout.strip().splitlines()
    assert Path(init).resolve() == (target / "fourbar" / "__init__.py").resolve()
    assert Path(kern).resolve() == (target / "fourbar" / "generated" / "kernels.py").resolve()
    assert ok == "True"
