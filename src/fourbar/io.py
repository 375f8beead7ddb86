"""Reading user files and writing results atomically (never a half-written file)."""

from __future__ import annotations

import csv
import io
import json
import math
import os
import tempfile
import tomllib
import warnings
from pathlib import Path
from typing import NamedTuple

import numpy as np

from . import registry
from .design import as_vector
from .errors import InputWarning as InputWarning  # re-exported (defined there: the CLI catches it without numpy)
from .errors import UsageError as UsageError
from .grid import G

#: Crank speeds accepted, rpm: beyond them the responses over- or underflow.
RPM_RANGE = (1e-3, 1e6)


def check_rpm(rpm, where: str) -> float:
    """``rpm`` as a float, or a one-line :class:`UsageError` naming ``where``."""
    lo, hi = RPM_RANGE
    if isinstance(rpm, bool) or not isinstance(rpm, (int, float)) or not (math.isfinite(rpm) and rpm > 0):
        raise UsageError(f"{where}: rpm must be a positive number, got {rpm!r}")
    if not lo <= rpm <= hi:
        raise UsageError(f"{where}: rpm must be within [{lo:g}, {hi:g}], got {rpm!r}")
    return float(rpm)


#: Gravity accepted, m/s^2 along -y: 0 (a horizontal linkage) up to 10 g.
G_RANGE = (0.0, 98.1)
#: The motion keys a design.json may hold beside the design variables.
MOTION_KEYS = ("rpm", "g")


def check_g(g, where: str) -> float:
    """Gravity ``g`` (m/s^2, along -y) as a float, or a one-line :class:`UsageError` naming ``where``."""
    lo, hi = G_RANGE
    if isinstance(g, bool) or not isinstance(g, (int, float)) or not (math.isfinite(g) and lo <= g <= hi):
        raise UsageError(
            f"{where}: g must be a number of m/s^2 within [{lo:g}, {hi:g}] "
            f"(9.81 on Earth, 0 for a linkage in a horizontal plane), got {g!r}"
        )
    return float(g)


def warn_implausible(lines, where: str) -> None:
    """Warn (:class:`InputWarning`), one warning per line of ``lines`` (a linkage's
    :meth:`~fourbar.model.LinkageModel.plausibility_warnings` of a design), about ``where``."""
    for w in lines:
        warnings.warn(f"{where}: {w}", InputWarning, stacklevel=3)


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


def _read_json(path, what: str):
    """The JSON in ``path`` (a folder: its result.json), or a one-line UsageError."""
    path = Path(path)
    if path.is_dir() and (path / "result.json").is_file():
        path = path / "result.json"
    try:
        return path, json.loads(path.read_text())
    except FileNotFoundError:
        raise UsageError(f"{what} file not found: {path}") from None
    except IsADirectoryError:
        raise UsageError(f"{path} is a folder without a result.json") from None
    except OSError as e:
        raise UsageError(f"cannot read {what} file {path}: {e.strerror}") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as e:
        raise UsageError(f"{path}: invalid JSON ({e})") from None


def is_result(data) -> bool:
    """Is this JSON object a run's result (it has ``design`` and ``original_design``)?"""
    return (
        isinstance(data, dict)
        and isinstance(data.get("design"), dict)
        and isinstance(data.get("original_design"), dict)
    )


def _vector(data, path, what, names) -> np.ndarray:
    try:
        return as_vector(data, names)
    except (ValueError, TypeError) as e:  # names or types (as_vector)
        raise UsageError(f"{path}: {what}: {e}" if what != "design" else f"{path}: {e}") from None


def _result_rpm(data, path, default) -> float:
    return check_rpm(data.get("rpm", default), str(path))


def _result_g(data, path) -> float:
    return check_g(data.get("g", G), str(path))


def _result_design(data, path, names) -> np.ndarray:
    if data.get("feasible") is False:
        raise UsageError(f"{path}: the run found no feasible design")
    return _vector(data["design"], path, "design", names)


def read_design_json(path) -> np.ndarray:
    """A design file: a JSON object mapping the 16 names to numbers -> array (16,).

    A run's ``result.json`` (or its folder) is read as its optimised design
    (:func:`read_design_source` also gives its rpm).
    """
    return read_design_source(path).design


class DesignSource(NamedTuple):
    """What :func:`read_design_source` read."""

    design: np.ndarray
    rpm: float | None
    label: str
    linkage: str = registry.DEFAULT
    parts: tuple = ()  # a result's fixed parts, as its "parts" records (fourbar.fixed_parts.parse_parts reads them)
    g: float | None = None  # m/s^2; None: the file does not say


def read_design_source(path) -> DesignSource:
    """A design file or a run's ``result.json`` (or its folder).

    Returns
    -------
    DesignSource
        ``design`` (16,), SI units; ``rpm``: the run's crank speed for a result or a
        design file's ``"rpm"`` (a run's design.json has it), else None; ``g``: gravity,
        m/s^2, likewise (a result without ``"g"`` ran at 9.81); ``label``: the file's stem, or for a
        result ``"<mechanism> optimised (<path>)"``; ``linkage``: a result's
        ``"linkage"`` (absent: the four-bar), for a design file the linkage whose
        names it holds (the slider-crank's 12, else the four-bar; a misspelt file is
        read as the linkage it shares the most names with); ``parts``: a result's fixed
        parts (its design is then the bars'), empty for a design file.
    """
    path, data = _read_json(path, "design")
    if is_result(data):
        model = _result_model(data, path)
        label = f"{data.get('mechanism', 'result')} optimised ({path})"
        return DesignSource(
            _result_design(data, path, model.design_variables),
            _result_rpm(data, path, model.rpm),
            label,
            model.name,
            tuple(data.get("parts") or ()),
            _result_g(data, path),
        )
    if not isinstance(data, dict):
        names = registry.get(None).design_variables
        raise UsageError(
            f"{path}: expected a JSON object mapping the {len(names)} design variables "
            f"({' '.join(names)}) to numbers, or a run's result.json"
        )
    motion = {k: data[k] for k in MOTION_KEYS if k in data}
    data = {k: v for k, v in data.items() if k not in MOTION_KEYS}
    model = registry.get(registry.name_of_design(data, exact=False))
    x = _vector(data, path, "design", model.design_variables)
    warn_implausible(model.plausibility_warnings(x), str(path))
    rpm = check_rpm(motion["rpm"], str(path)) if "rpm" in motion else None
    g = check_g(motion["g"], str(path)) if "g" in motion else None
    return DesignSource(x, rpm, path.stem, model.name, (), g)


def _result_model(data, path):
    """The :class:`fourbar.model.LinkageModel` of a result (its ``"linkage"``, absent: the default)."""
    try:
        return registry.get(data.get("linkage"))
    except ValueError as e:
        raise UsageError(f"{path}: {e}") from None


def design_linkage(path) -> str | None:
    """The linkage of a design file or result (as :func:`read_design_source` would read
    it), without checking or warning about its values; None when it cannot be read
    (the command's own reading then says why)."""
    try:
        _, data = _read_json(path, "design")
    except UsageError:
        return None
    if is_result(data):
        return str(data.get("linkage", registry.DEFAULT))
    if not isinstance(data, dict):
        return None
    return registry.name_of_design({k: v for k, v in data.items() if k not in MOTION_KEYS})


def read_result_json(path):
    """A run's ``result.json`` (or its folder) -> (optimised design (d,), original
    design (d,), rpm, the mechanism's name, the linkage's name)."""
    path, data = _read_json(path, "result")
    if not is_result(data):
        raise UsageError(f"{path}: not a fourbar result (no 'design' and 'original_design' objects)")
    model = _result_model(data, path)
    names = model.design_variables
    return (
        _result_design(data, path, names),
        _vector(data["original_design"], path, "original_design", names),
        _result_rpm(data, path, model.rpm),
        str(data.get("mechanism", path)),
        model.name,
    )


def toml_number(v: float) -> str:
    """A float as TOML: the shortest text that reads back to the same float (``repr``)."""
    v = float(v)
    if not math.isfinite(v):
        raise ValueError(f"TOML mechanism files hold finite numbers, got {v!r}")
    return repr(v)


def mechanism_toml(
    design, bounds=None, rpm=None, constraints=None, comment="", linkage=None, parts=(), g=G, tables=""
) -> str:
    """A mechanism file's text: ``[linkage]`` (not for :data:`fourbar.registry.DEFAULT`), ``[design]``,
    ``[bounds]``, ``[motion]``, ``[constraints]``, ``[[parts]]`` (:class:`fourbar.fixed_parts.FixedPart`).

    ``design`` (d,) and ``bounds`` (d, 2) in SI units, in the linkage's design-variable
    order; ``g`` (m/s^2) written in ``[motion]`` when not 9.81; ``constraints`` a dict of numbers (e.g.
    ``{"min_transmission_angle": 40}``, degrees). Numbers are the shortest that
    round-trip (:func:`toml_number`). ``tables``: more tables' text, appended (e.g. a
    ``[counter_rotor]``).
    """
    lines = [f"# {c}" if c else "#" for c in comment.splitlines()]
    lines += ["# SI units: m, rad, kg, kg m^2; rpm; transmission angle in degrees.", ""]
    model = registry.get(linkage)
    names = model.design_variables
    if model.name != registry.DEFAULT:  # a file without [linkage] is the default's
        lines += ["[linkage]", f'type = "{model.name}"', ""]
    lines += ["[design]"]
    lines += [f"{n} = {toml_number(v)}" for n, v in zip(names, design)]
    if bounds is not None:
        lines += ["", "[bounds]", "# name = [low, high]"]
        lines += [f"{n} = [{toml_number(lo)}, {toml_number(hi)}]" for n, (lo, hi) in zip(names, bounds)]
    if rpm is not None or g != G:
        lines += ["", "[motion]"] + ([f"rpm = {toml_number(rpm)}"] if rpm is not None else [])
        lines += [f"g = {toml_number(g)}"] if g != G else []
    if constraints:
        lines += ["", "[constraints]"] + [f"{k} = {toml_number(v)}" for k, v in constraints.items()]
    for part in parts:
        lines += ["", "[[parts]]", f"link = {part.link}", f"mass = {toml_number(part.mass)}"]
        lines += [
            f"at = [{toml_number(part.at[0])}, {toml_number(part.at[1])}]",
            f"inertia = {toml_number(part.inertia)}",
        ]
        if part.name:
            lines += [f"name = {json.dumps(part.name)}"]
    if tables:
        lines += ["", tables.rstrip("\n")]
    return "\n".join(lines) + "\n"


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
