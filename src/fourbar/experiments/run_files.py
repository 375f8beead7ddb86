"""A run's folder: the files :func:`write_run` writes, atomically, the result last.

``result.json`` (its archive and history in ``result.npz``, :mod:`fourbar.experiments.results`),
``design.json`` and ``mechanism.toml`` (the optimised design, alone and with the run's
bounds, motion and rule), ``responses.csv`` (optimised and original) and the figures
(docs/formats.md).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..io import atomic_write_json, atomic_write_text, mechanism_toml, write_series_csv
from ..measures import series_header
from ..mechanism import Mechanism, keep_lengths
from ..optim import label
from ..plots import convergence_figure
from .cases import case_text
from .results import write_result

__all__ = ["RUN_FILES", "write_run"]

#: The files :func:`write_run` writes into a run's folder.
RUN_FILES = (
    "result.json",
    "result.npz",
    "design.json",
    "mechanism.toml",
    "responses.csv",
    "responses.png",
    "convergence.png",
    "mechanism.png",
)


def _reusable_bounds(mech: Mechanism, x: np.ndarray) -> tuple[np.ndarray, str]:
    """The bounds mechanism.toml carries for design ``x`` (d,): the run's when they hold
    ``x``; else (a counterweighted design, outside the box of the design it started from)
    the default box's rules around ``x``, its lengths kept as the run kept them, so the
    file is a valid original of the next run."""
    lo, hi = mech.bounds[:, 0], mech.bounds[:, 1]
    if np.all((lo <= x) & (x <= hi)):
        return mech.bounds, f"the run's bounds ({mech.bounds_name})"
    model = mech.model
    box = model.box(x)
    if "lengths kept" in mech.bounds_name:
        box = keep_lengths(model, x, box)[0]
    return box, f"bounds by the {model.default_bounds} rules around this design (it is outside the run's)"


def _write_design_files(out: Path, result: dict, mech: Mechanism, x: np.ndarray) -> None:
    """design.json (the optimised design, with the run's rpm and g) and mechanism.toml (it,
    with bounds that hold it, rpm, g and rule: ``fourbar optimize --mechanism`` goes on
    from there). A hardware run's (counterweights, a counter-rotor: its model has
    ``physical``) are the machine's: the links with the counterweights, the rotor's gear
    among the parts; the rotor itself and the hardware's own variables are in result.json."""
    tables = ""
    if hasattr(mech.model, "physical"):
        x, inertia = mech.model.physical(x)
        rotor, mech = mech.hardware.rotor, mech.hardware.mech
        if inertia > 0:  # the machine's rotor (and so its gear): [counter_rotor] with its inertia
            tables = rotor.toml(inertia)
    elif (result.get("counter_rotor") or {}).get("fitted"):
        from ..counter_rotor import CounterRotor

        tables = CounterRotor(**result["counter_rotor"]["spec"]).toml(result["counter_rotor"]["parts"]["inertia"])
    model = mech.model
    atomic_write_json(out / "design.json", {**model.as_dict(x), "rpm": float(mech.rpm), "g": float(mech.g)})
    case = case_text(result["case"], result["objective_names"])
    how = [case, label(result["algorithm"])] + (["balanced"] if result.get("balanced") else [])
    if result.get("seed") is not None:  # a counterweight run has none: it is exact
        how.append(f"seed {result['seed']}")
    bounds, said = _reusable_bounds(mech, x)
    comment = f"The optimised design of fourbar optimize ({', '.join(how)}) on {mech.name},\nwith {said} and the run's motion."
    atomic_write_text(
        out / "mechanism.toml",
        mechanism_toml(x, bounds, mech.rpm, mech.rule, comment, model.name, mech.parts, mech.g, tables),
    )


def write_run(out: Path, result: dict, mech: Mechanism, figures=True, started=None, model=None, extra=()):
    """result.json (its archive and history in result.npz beside it, :mod:`fourbar.experiments.results`),
    design.json and mechanism.toml (the optimised design; with the run's bounds, motion
    and rule), responses.csv (optimised and original) and figures, atomically.

    ``started`` (``time.perf_counter()`` at the run's start): ``result["run_time_s"]``
    becomes the whole run's time, files included, up to the result.json written last.
    ``model``: the optimised machine's evaluator (default ``mech.model``; e.g. one with a
    counter-rotor), whose ``extra`` series (zero in the original) follow the responses.
    """
    out.mkdir(parents=True, exist_ok=True)
    model = mech.model if model is None else model
    x = np.array([result["design"][n] for n in model.design_variables])
    s_opt = model.response_series(x, **mech.grid)
    s_orig = mech.model.response_series(mech.original, **mech.grid)
    s_orig.update({c: np.zeros_like(s_orig["t"]) for c in extra})
    cols = ["t", "theta1", *model.kinematics, *model.responses, *extra]
    series = {c: s_opt[c] for c in cols}
    series.update({f"original_{c}": s_orig[c] for c in cols[2:]})
    cols += [f"original_{c}" for c in cols[2:]]
    write_series_csv(out / "responses.csv", series, cols, header=[series_header(c, model.series_units) for c in cols])
    _write_design_files(out, result, mech, x)
    if figures:
        title = (
            f"{case_text(result['case'], result['objective_names'], capital=True)}, {label(result['algorithm'])}"
            f"{' balanced' if result.get('balanced') else ''}, seed {result['seed']}"
            f" ({mech.name}, {mech.rpm:g} rpm, bounds {result['bounds']})"
        )
        model.responses_figure(out / "responses.png", [("original", s_orig), ("optimised", s_opt)], title=title)
        model.comparison_figure(
            out / "mechanism.png", [("original", mech.original), ("optimised", x)], model.picture_angle, title=title
        )
        names = result["objective_names"]
        ev = np.array([h["evaluations"] for h in result["history"]])
        H = np.array([[h[n] for n in names] for h in result["history"]])
        if len(ev) > 1:  # a curve needs two points (not so with --iterations 0)
            convergence_figure(
                out / "convergence.png",
                ev,
                H,
                names,
                original=[result["original_objectives"][n] for n in names],
                title=title,
            )
    if started is not None:
        result["run_time_s"] = time.perf_counter() - started
    write_result(out / "result.json", result)  # last: its presence marks a finished run
