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

``archive_design`` (k, 16), ``archive_objectives`` (k, m) (float64, or float32 when
written with ``archive_float32``, as a study writes them), ``history_evaluations``
(G+1,) int64, ``history_objectives`` (G+1, m) (inf while nothing was feasible),
``convergence_evaluations`` (G+1,) int64 and ``convergence_balanced_ratio`` (G+1,)
(the per-generation lists of the JSON's ``"convergence"``; its hypervolume
checkpoints stay in the JSON), ``design_names`` (16,) and ``objective_names`` (m,)
strings. (A slider-crank result, ``"linkage": "slider-crank"``, has its 12 design
variables in place of the 16.) Files written before the convergence lists moved here
hold them in the JSON, and their archives in float64; both load the same way.
"""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any, TypedDict, cast

import numpy as np

from .. import registry
from ..io import atomic_write_bytes, atomic_write_json

__all__ = ["RunResult", "load_result", "write_result", "arrays_path"]


class ArchiveInfo(TypedDict):
    """The archive of a run: its size, its cap, how many designs were offered to it,
    whether it was pruned to the cap, how many it discarded."""

    size: int
    cap: int | None
    offered: int
    pruned: bool
    discarded: int


class RunResult(TypedDict, total=False):
    """A run's result, as :func:`fourbar.experiments.run.run_optimization` returns it and
    :func:`load_result` reads it (``result.json``; docs/formats.md says every field).

    Designs and per-response values are mappings by name (the linkage's design variables,
    SI units; its responses, N or N m); ``linkage`` is absent for the default linkage.
    A counterweights run (:mod:`fourbar.balancing.counterweights`) has ``weights`` and
    ``counterweights`` and no bounds, termination, archive or history.
    """

    # what was asked
    fourbar_version: str
    linkage: str
    case: int
    objective_names: list[str]
    algorithm: str
    balanced: bool
    rule: str
    seed: int
    mechanism: str
    bounds: str
    bounds_box: dict[str, list[float]]
    rpm: float
    min_transmission_angle: float | None
    termination: dict[str, int | None]
    start_design: dict[str, float] | None
    parts: list[dict[str, Any]]
    resultants: dict[str, dict[str, Any]] | None
    original_resultants: dict[str, dict[str, Any]]
    weights: list[float]
    # what it found
    design: dict[str, float]
    original_design: dict[str, float]
    objectives: dict[str, float]
    original_objectives: dict[str, float]
    reduction_percent: dict[str, float | None]
    case_reduction_percent: dict[str, float | None]  # the run's own objectives' (absent before Dec 20)
    kinematics: dict[str, Any]
    original_kinematics: dict[str, Any]
    measures: dict[str, dict[str, Any]] | None
    original_measures: dict[str, dict[str, Any]]
    measures_info: str
    evaluations: int
    iterations: int
    interrupted: bool
    feasible: bool
    # its archive and convergence
    hypervolume: float
    hypervolume_info: dict[str, Any]
    balanced_reduction_percent: float
    balanced_member: dict[str, Any] | None
    archive_info: ArchiveInfo
    convergence: dict[str, list[Any]]
    archive: list[dict[str, Any]]
    history: list[dict[str, Any]]
    arrays: str
    # its certificate and whether counterweights could build it
    certificate: dict[str, Any] | None
    buildability: dict[str, Any] | None
    counterweights: dict[str, Any]
    # times, s
    wall_time_s: float
    archive_time_s: float
    run_time_s: float


ARRAY_FIELDS = ("archive", "history")
#: The per-generation lists of ``result["convergence"]`` kept in the ``.npz``.
CONVERGENCE_LISTS = ("evaluations", "balanced_ratio")


def arrays_path(json_path) -> Path:
    """The ``.npz`` beside a result's JSON file: same folder, same stem."""
    p = Path(json_path)
    return p.with_suffix(".npz")


def _tables(result: dict, archive_dtype=np.float64) -> dict:
    # the result's own design variables (a hardware run's: the counterweights'), else its linkage's
    DESIGN_VARIABLES = (
        list(result["design"]) if result.get("design") else registry.get(result.get("linkage")).design_variables
    )  # noqa: N806
    names = list(result["objective_names"])
    archive = result.get("archive") or []
    history = result.get("history") or []

    def num(v):
        return np.inf if v is None else float(v)

    conv = result.get("convergence") or {}
    lists = {}
    if all(k in conv for k in CONVERGENCE_LISTS):
        lists = {
            "convergence_evaluations": np.array(conv["evaluations"], dtype=np.int64),
            "convergence_balanced_ratio": np.array([num(v) for v in conv["balanced_ratio"]], dtype=np.float64),
        }
    return {
        **lists,
        # rounded to the nearest float32 when asked (from the float64 values)
        "archive_design": np.array([[m["design"][n] for n in DESIGN_VARIABLES] for m in archive], dtype=np.float64)
        .reshape(len(archive), len(DESIGN_VARIABLES))
        .astype(archive_dtype),
        "archive_objectives": np.array([[num(m["objectives"][n]) for n in names] for m in archive], dtype=np.float64)
        .reshape(len(archive), len(names))
        .astype(archive_dtype),
        "history_evaluations": np.array([h["evaluations"] for h in history], dtype=np.int64),
        "history_objectives": np.array([[num(h[n]) for n in names] for h in history], dtype=np.float64).reshape(
            len(history), len(names)
        ),
        "design_names": np.array(DESIGN_VARIABLES),
        "objective_names": np.array(names),
    }


def _npz_bytes(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    return buf.getvalue()


def write_result(json_path, result: dict, archive_float32: bool = False) -> None:
    """``result`` to ``json_path`` with its archive, history and per-generation
    convergence lists in the ``.npz`` beside it.

    ``archive_float32``: the archive's designs and objectives are stored rounded to
    float32 (relative error <= 2**-24 = 6e-8, half the size; a study's archives,
    whose hypervolume is computed in the run from the float64 values); the rest
    stays float64. The ``.npz`` is written first and the JSON last, both atomically,
    so a JSON on disk always has its arrays.
    """
    json_path = Path(json_path)
    npz = arrays_path(json_path)
    tables = _tables(result, np.float32 if archive_float32 else np.float64)
    atomic_write_bytes(npz, _npz_bytes(tables))
    slim = {k: v for k, v in result.items() if k not in ARRAY_FIELDS}
    if "convergence_evaluations" in tables:
        slim["convergence"] = {k: v for k, v in result["convergence"].items() if k not in CONVERGENCE_LISTS}
    slim["arrays"] = npz.name
    atomic_write_json(json_path, slim)


def _resolve(path) -> Path:
    p = Path(path)
    return p / "result.json" if p.is_dir() else p


def _val(v):
    return float(v) if np.isfinite(v) else None  # as strict JSON has it


def _fields(z, names, bounds_box=None) -> dict:
    if [str(n) for n in z["objective_names"]] != list(names):
        raise ValueError("the arrays file holds other objectives than its result")
    val = _val
    design_names = [str(n) for n in z["design_names"]]  # the run's linkage's
    X = np.asarray(z["archive_design"], dtype=np.float64)
    if z["archive_design"].dtype != np.float64 and bounds_box and len(X):
        # float32 rounding may step a design on its bound just outside: back onto it
        box = np.array([bounds_box[n] for n in design_names], dtype=np.float64)
        X = np.clip(X, box[:, 0], box[:, 1])
    archive = [
        {"design": dict(zip(design_names, map(float, x))), "objectives": {n: val(v) for n, v in zip(names, f)}}
        for x, f in zip(X, z["archive_objectives"])
    ]
    history = [
        {"evaluations": int(e), **{n: val(v) for n, v in zip(names, f)}}
        for e, f in zip(z["history_evaluations"], z["history_objectives"])
    ]
    return {"archive": archive, "history": history}


def load_result(path, arrays: bool = True) -> RunResult:
    """A run's result dict from ``result.json``, its folder or a study's ``seedNNN.json``.

    With ``arrays`` (default) the archive and history are read back from the
    ``.npz`` the JSON names (``"arrays"``), as lists of dicts exactly like a result
    written before that file existed, with inf and NaN as None (as in strict JSON);
    ``arrays=False`` skips reading them (the ``"arrays"`` field stays, and the file
    must exist); the convergence lists are put back either way (they are small). An
    archive stored in float32 comes back as those values (as float), its designs
    clipped into the result's ``bounds_box``. Raises OSError or ValueError on a
    missing or damaged file.
    """
    p = _resolve(path)
    result = json.loads(p.read_text())
    if not isinstance(result, dict):
        raise ValueError(f"{p}: not a result")
    name = result.get("arrays")
    if name is None:
        return cast(RunResult, result)  # the old layout: everything in the JSON
    npz = p.parent / name
    if not npz.is_file():
        raise FileNotFoundError(f"{npz}: the arrays of {p} are missing")
    with np.load(npz, allow_pickle=False) as z:
        if "convergence_evaluations" in z.files:
            result["convergence"] = {
                "evaluations": [int(e) for e in z["convergence_evaluations"]],
                "balanced_ratio": [_val(v) for v in z["convergence_balanced_ratio"]],
                **(result.get("convergence") or {}),
            }
        if not arrays:
            return cast(RunResult, result)
        result.update(_fields(z, result["objective_names"], result.get("bounds_box")))
    del result["arrays"]
    return cast(RunResult, result)
