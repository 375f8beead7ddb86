"""Reading user files and writing results atomically (never a half-written file)."""
import csv
import io
import json
import math
import os
import tempfile
import tomllib
from pathlib import Path

import numpy as np

from .design import DESIGN_VARIABLES, as_vector


class UsageError(ValueError):
    """Bad user input: the CLI prints the message on one line and exits non-zero."""


def user_file_mode() -> int:
    """The mode a new file gets from ``open()`` under the user's umask (e.g. 0o644)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def _temporary(path: Path, suffix: str):
    """A temporary file beside ``path``; an error names ``path``, not the temporary.

    mkstemp makes it 0600; it gets the mode of an ordinary new file instead, so the
    renamed output is readable as the user's umask says.
    """
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=suffix)
        os.fchmod(fd, user_file_mode())
        return fd, tmp
    except OSError as e:
        raise OSError(e.errno, f"cannot write here ({e.strerror})", str(path)) from None


def atomic_write_text(path, text: str) -> None:
    """Write ``text`` (UTF-8, newlines as given) to ``path`` atomically (:func:`atomic_write_bytes`)."""
    atomic_write_bytes(path, text.encode("utf-8"))


def atomic_write_bytes(path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and rename."""
    path = Path(path)
    fd, tmp = _temporary(path, ".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _finite_or_none(o):
    if isinstance(o, float) and not math.isfinite(o):
        return None
    if isinstance(o, dict):
        return {k: _finite_or_none(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite_or_none(v) for v in o]
    return o


def atomic_write_json(path, obj) -> None:
    """JSON with inf/NaN written as null (strict JSON), atomically."""
    atomic_write_text(path, json.dumps(_finite_or_none(obj), indent=2) + "\n")


def atomic_savefig(fig, path) -> None:
    """Save a matplotlib figure atomically (PNG unless the suffix says otherwise)."""
    path = Path(path)
    fd, tmp = _temporary(path, path.suffix)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_series_csv(path, series: dict, columns, header=None) -> None:
    """Columns of equal-length arrays to CSV (full float precision), atomically.

    ``header``: the first row (default the column names), e.g. with units.
    """
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(columns if header is None else header)
    for row in np.column_stack([series[c] for c in columns]):
        w.writerow([repr(float(v)) for v in row])
    atomic_write_text(path, buf.getvalue())


def read_design_json(path) -> np.ndarray:
    """A design file: a JSON object mapping the 16 names to numbers -> array (16,)."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise UsageError(f"design file not found: {path}") from None
    except OSError as e:
        raise UsageError(f"cannot read design file {path}: {e.strerror}") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise UsageError(f"{path}: invalid JSON ({e.msg} at line {e.lineno})") from None
    if not isinstance(data, dict):
        raise UsageError(f"{path}: expected a JSON object mapping the 16 design variables "
                         f"({' '.join(DESIGN_VARIABLES)}) to numbers")
    try:
        return as_vector(data)
    except (ValueError, TypeError) as e:  # names or types (as_vector)
        raise UsageError(f"{path}: {e}") from None


def read_result_json(path):
    """A run's ``result.json`` -> (optimised design (16,), original design (16,), rpm)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except FileNotFoundError:
        raise UsageError(f"result file not found: {path}") from None
    except IsADirectoryError:
        raise UsageError(f"{path} is a folder; give the result.json in it") from None
    except OSError as e:
        raise UsageError(f"cannot read result file {path}: {e.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise UsageError(f"{path}: invalid JSON ({e})") from None
    if not (isinstance(data, dict) and isinstance(data.get("design"), dict)
            and isinstance(data.get("original_design"), dict)):
        raise UsageError(f"{path}: not a fourbar result (no 'design' and 'original_design' objects)")
    rpm = data.get("rpm", 300.0)
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not (math.isfinite(rpm) and rpm > 0):
        raise UsageError(f"{path}: rpm must be a positive number, got {rpm!r}")
    try:
        return as_vector(data["design"]), as_vector(data["original_design"]), float(rpm)
    except InfeasibleDesign as e:
        raise UsageError(f"{path}: {e}") from None


def read_toml(path) -> dict:
    path = Path(path)
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise UsageError(f"file not found: {path}") from None
    except OSError as e:
        raise UsageError(f"cannot read {path}: {e.strerror}") from None
    except tomllib.TOMLDecodeError as e:
        raise UsageError(f"{path}: invalid TOML ({e})") from None
