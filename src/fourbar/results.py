"""Result files: ``result.json`` with its arrays in a compact ``.npz`` beside it.

A run's result is one JSON object (settings, outcome, convergence) plus two large
tables, the non-dominated archive and the best-so-far history. :func:`write_result`
writes the tables to ``<stem>.npz`` beside ``<stem>.json`` (NumPy's own format:
``numpy.load`` reads it, ``pandas.DataFrame(z["archive_objectives"],
columns=z["objective_names"])`` makes a table of it; no pickles) and puts its
relative name in the JSON's ``"arrays"`` field; :func:`load_result` puts the tables
back, so it returns the same dict whether the file was written this way or, as
before, with ``"archive"`` and ``"history"`` inside the JSON.

Arrays in the ``.npz`` (m objectives in ``objective_names`` order, N or N m; designs
in :data:`fourbar.DESIGN_VARIABLES` order, SI units):

``archive_design`` (k, 16), ``archive_objectives`` (k, m), ``history_evaluations``
(G+1,) int64, ``history_objectives`` (G+1, m) (inf while nothing was feasible),
``design_names`` (16,) and ``objective_names`` (m,) strings. (A slider-crank result,
``"linkage": "slider-crank"``, has its 12 design variables in place of the 16.)
"""
from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from .io import atomic_write_bytes, atomic_write_json

__all__ = ["load_result", "write_result", "arrays_path"]

ARRAY_FIELDS = ("archive", "history")


def arrays_path(json_path) -> Path:
    """The ``.npz`` beside a result's JSON file: same folder, same stem."""
    p = Path(json_path)
    return p.with_suffix(".npz")


def _tables(result: dict) -> dict:
    from .linkage import of

    DESIGN_VARIABLES = of(result.get("linkage")).design_variables  # noqa: N806  (the result's linkage's)
    names = list(result["objective_names"])
    archive = result.get("archive") or []
    history = result.get("history") or []
    def num(v):
        return np.inf if v is None else float(v)
    return {
        "archive_design": np.array([[m["design"][n] for n in DESIGN_VARIABLES] for m in archive],
                                   dtype=np.float64).reshape(len(archive), len(DESIGN_VARIABLES)),
        "archive_objectives": np.array([[num(m["objectives"][n]) for n in names] for m in archive],
                                       dtype=np.float64).reshape(len(archive), len(names)),
        "history_evaluations": np.array([h["evaluations"] for h in history], dtype=np.int64),
        "history_objectives": np.array([[num(h[n]) for n in names] for h in history],
                                       dtype=np.float64).reshape(len(history), len(names)),
        "design_names": np.array(DESIGN_VARIABLES), "objective_names": np.array(names),
    }


def _npz_bytes(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def write_result(json_path, result: dict) -> None:
    """``result`` to ``json_path`` with its archive and history in the ``.npz`` beside it.

    The ``.npz`` is written first and the JSON last, both atomically, so a JSON on
    disk always has its arrays.
    """
    json_path = Path(json_path)
    npz = arrays_path(json_path)
    atomic_write_bytes(npz, _npz_bytes(_tables(result)))
    slim = {k: v for k, v in result.items() if k not in ARRAY_FIELDS}
    slim["arrays"] = npz.name
    atomic_write_json(json_path, slim)


def _resolve(path) -> Path:
    p = Path(path)
    return p / "result.json" if p.is_dir() else p


def _fields(z, names) -> dict:
    if [str(n) for n in z["objective_names"]] != list(names):
        raise ValueError("the arrays file holds other objectives than its result")
    def val(v):
        return float(v) if np.isfinite(v) else None  # as strict JSON has it
    design_names = [str(n) for n in z["design_names"]]  # the run's linkage's
    archive = [{"design": dict(zip(design_names, map(float, x))),
                "objectives": {n: val(v) for n, v in zip(names, f)}}
               for x, f in zip(z["archive_design"], z["archive_objectives"])]
    history = [{"evaluations": int(e), **{n: val(v) for n, v in zip(names, f)}}
               for e, f in zip(z["history_evaluations"], z["history_objectives"])]
    return {"archive": archive, "history": history}


def load_result(path, arrays: bool = True) -> dict:
    """A run's result dict from ``result.json``, its folder or a study's ``seedNNN.json``.

    With ``arrays`` (default) the archive and history are read back from the
    ``.npz`` the JSON names (``"arrays"``), as lists of dicts exactly like a result
    written before that file existed, with inf and NaN as None (as in strict JSON);
    ``arrays=False`` skips reading them (the ``"arrays"`` field stays, and the file
    must exist). Raises OSError or ValueError on a missing or damaged file.
    """
    p = _resolve(path)
    result = json.loads(p.read_text())
    if not isinstance(result, dict):
        raise ValueError(f"{p}: not a result")
    name = result.get("arrays")
    if name is None:
        return result  # the old layout: everything in the JSON
    npz = p.parent / name
    if not arrays:
        if not npz.is_file():
            raise FileNotFoundError(f"{npz}: the arrays of {p} are missing")
        return result
    with np.load(npz, allow_pickle=False) as z:
        result.update(_fields(z, result["objective_names"]))
    del result["arrays"]
    return result
