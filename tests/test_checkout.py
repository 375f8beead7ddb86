"""The suite tests the checkout it lives in, in process and in subprocesses."""

import subprocess
import sys
from pathlib import Path

import fourbar
import fourbar.generated.kernels as kernels

ROOT = Path(__file__).resolve().parents[1]


def test_fourbar_and_generated_come_from_this_checkout():
    assert Path(fourbar.__file__).resolve() == ROOT / "src" / "fourbar" / "__init__.py"
    assert Path(kernels.__file__).resolve() == ROOT / "generated" / "kernels.py"


def test_subprocesses_import_the_checkout_too():
    code = "import fourbar, fourbar.generated.kernels as k; print(fourbar.__file__); print(k.__file__)"
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd="/")
    assert r.returncode == 0, r.stderr
    paths = [Path(p).resolve() for p in r.stdout.split()]
    assert paths == [ROOT / "src" / "fourbar" / "__init__.py", ROOT / "generated" / "kernels.py"]
