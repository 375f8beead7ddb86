"""``fourbar simulate/optimize --linkage slider-crank``: B2 or a mechanism file, one run.

A slider-crank mechanism file::

    [linkage]
    type = "slider-crank"
    [design]            # the 12 names of fourbar.slider_crank.DESIGN_VARIABLES, SI units
    L1 = 0.05
    ...
    [bounds]            # optional, name = [low, high]; the rest follow the B2 rules
    [motion]
    rpm = 1500          # optional

Every algorithm of the registry runs on the case's F_j / F_j(original) (balanced: their
largest); ``convex`` is the certified method (length search over L1, L2, e with the
globally optimal crank and rod mass distribution, :mod:`fourbar.slider_balancing`).
Every feasible result carries its certificate.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import slider_crank as sc
from .io import UsageError, atomic_write_json, read_toml, write_series_csv
from .linkage import get

__all__ = ["SliderMechanism", "builtin", "load", "is_slider_file", "run", "print_summary", "reproduce",
           "TABLE_RUNS"]


@dataclass(frozen=True)
class SliderMechanism:
    """Original design (12,), bounds (12, 2), crank speed (rpm)."""
    name: str
    original: np.ndarray
    bounds: np.ndarray
    bounds_name: str
    rpm: float = sc.RPM

    @property
    def grid(self) -> dict:
        return {**sc.grid_for(self.rpm), "g": 9.81}


def builtin() -> SliderMechanism:
    return SliderMechanism("B2", sc.ORIGINAL.copy(), sc.BOUNDS["b2"].copy(), "b2")


def is_slider_file(path) -> bool:
    """Does the mechanism file say ``[linkage] type = "slider-crank"``?"""
    table = read_toml(path).get("linkage", {})
    kind = table.get("type", "four-bar") if isinstance(table, dict) else None
    if kind not in ("four-bar", "slider-crank"):
        raise UsageError(f"{path}: [linkage] type must be \"four-bar\" or \"slider-crank\", got {kind!r}")
    return kind == "slider-crank"


def _number(where, name, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise UsageError(f"{where}: {name} must be a finite number, got {v!r}")
    return float(v)


def load(path) -> SliderMechanism:
    """Read a slider-crank mechanism file; one-line messages for bad input."""
    where, data = str(path), read_toml(path)
    design = data.get("design")
    if not isinstance(design, dict) or set(design) != set(sc.DESIGN_VARIABLES):
        raise UsageError(f"{where}: [design] must give exactly the 12 variables "
                         f"{' '.join(sc.DESIGN_VARIABLES)}")
    x = np.array([_number(where, n, design[n]) for n in sc.DESIGN_VARIABLES])
    for table in ("motion", "bounds"):
        if not isinstance(data.get(table, {}), dict):
            raise UsageError(f"{where}: [{table}] must be a table")
    rpm = _number(where, "rpm", data.get("motion", {}).get("rpm", sc.RPM))
    if not rpm > 0:
        raise UsageError(f"{where}: [motion] rpm must be positive, got {rpm}")
    bounds = sc.b2_bounds(x)
    for n, pair in data.get("bounds", {}).items():
        if n not in sc.DESIGN_VARIABLES or not (isinstance(pair, list) and len(pair) == 2):
            raise UsageError(f"{where}: [bounds] {n} must be a design variable = [low, high]")
        lo, hi = (_number(where, n, v) for v in pair)
        if lo > hi:
            raise UsageError(f"{where}: bounds of {n} have low {lo} > high {hi}")
        bounds[sc.DESIGN_VARIABLES.index(n)] = (lo, hi)
    mech = SliderMechanism(Path(path).stem, x, bounds, where if "bounds" in data else "b2 (scaled)", rpm)
    try:
        sc.responses(x, **mech.grid)
    except ValueError as e:
        raise UsageError(f"{where}: original design: {e}") from None
    if np.any(x < bounds[:, 0]) or np.any(x > bounds[:, 1]):
        raise UsageError(f"{where}: the original design is outside its bounds")
    return mech


def _problem(mech, case, balanced):
    from .optim import Problem
    from .quality import worst_ratios

    names = get("slider-crank").cases[case]
    idx = np.array([sc.RESPONSES.index(n) for n in names])
    F0 = sc.objectives(mech.original, **mech.grid)
    scale = F0[idx]

    def evaluate(X):
        V = sc.objectives(X, **mech.grid)[:, idx] / scale
        return {"F": worst_ratios(V), "objectives": V} if balanced else V

    problem = Problem(mech.bounds[:, 0], mech.bounds[:, 1], evaluate, 1 if balanced else len(idx),
                      sc.DESIGN_VARIABLES)
    return problem, names, idx, F0


def _optimise(problem, names, algorithm, seed, mech, iterations, evaluations, balanced):
    """(design (12,), evaluations) by the registry's ``algorithm``."""
    from .archive import DEFAULT_CAP, ParetoArchive
    from .optim import minimize
    from .run import default_iterations, termination

    if iterations is None and evaluations is None:
        iterations = default_iterations(algorithm)
    term = termination(algorithm, iterations, evaluations)
    archive = ParetoArchive(len(names), len(sc.DESIGN_VARIABLES), DEFAULT_CAP)
    res = minimize(problem, algorithm, term, seed=seed, x0=mech.original,
                   rule="scalar" if balanced else None, archive=archive)
    x = res.x
    if algorithm == "nsga2" and len(archive):  # its reported design: the balanced member
        x = archive.X[archive.balanced_index()]
    return x, int(res.evaluations)


def run(mech: SliderMechanism, case: int, algorithm: str, seed: int, *, iterations=None,
        evaluations=None, balanced=False, out=None) -> dict:
    """One optimisation of the slider-crank; with ``out``, result.json and responses.csv."""
    from .mass_distribution import BalancingError
    from .slider_balancing import certificate, search_geometry

    if case not in (1, 2, 3):
        raise UsageError(f"unknown case {case!r}; choose 1, 2, 3")
    problem, names, idx, F0 = _problem(mech, case, balanced)
    t0 = time.perf_counter()
    if algorithm == "convex":
        if not balanced:
            raise UsageError("convex minimises the balanced objective only: add --balanced")
        budget = evaluations if evaluations is not None else 60 * (iterations or 8) + 1
        try:
            x, _, found = search_geometry(idx, F0[idx], mech.bounds, mech.grid, original=mech.original,
                                          seed=seed, evaluations=budget, restarts=iterations or 8)
        except BalancingError as e:
            raise UsageError(f"convex: {e}") from None
        used = int(found.evaluations)
    else:
        x, used = _optimise(problem, names, algorithm, seed, mech, iterations, evaluations, balanced)
    wall = time.perf_counter() - t0
    F = sc.objectives(x, **mech.grid)
    try:
        cert = certificate(x, idx, F0[idx], mech.bounds, mech.grid) if np.all(np.isfinite(F)) else None
    except BalancingError as e:
        cert = {"error": str(e)}
    result = {"linkage": "slider-crank", "case": case, "objective_names": list(names),
              "algorithm": algorithm, "balanced": bool(balanced), "seed": seed,
              "mechanism": mech.name, "bounds": mech.bounds_name, "rpm": mech.rpm,
              "evaluations": used, "wall_time_s": wall,
              "design": dict(zip(sc.DESIGN_VARIABLES, map(float, x))),
              "original_design": dict(zip(sc.DESIGN_VARIABLES, map(float, mech.original))),
              "objectives": dict(zip(sc.RESPONSES, map(float, F))),
              "original_objectives": dict(zip(sc.RESPONSES, map(float, F0))),
              "reduction_percent": {n: 100.0 * (1.0 - f / f0) if f0 > 0 else None
                                    for n, f, f0 in zip(sc.RESPONSES, F, F0)},
              "certificate": cert}
    if out is not None:
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        if np.all(np.isfinite(F)):
            s = sc.responses(x, **mech.grid)
            cols = ["t", "theta1", "theta2", "xB", *sc.RESPONSES]
            write_series_csv(out / "responses.csv", s, cols)
        atomic_write_json(out / "result.json", result)
    return result


def print_summary(r, out) -> None:
    mode = ", balanced (min max F_j/F_j0)" if r["balanced"] else ""
    print(f"slider-crank, case {r['case']}, {r['algorithm']}{mode}, seed {r['seed']}: "
          f"{r['evaluations']} evaluations in {r['wall_time_s']:.2f} s")
    print(f"{r['mechanism']} at {r['rpm']:g} rpm, bounds {r['bounds']}")
    print(f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s} unit")
    for n in sc.RESPONSES:
        mark = "*" if n in r["objective_names"] else " "
        red = r["reduction_percent"][n]
        red = f"{'n/a':>12s}" if red is None else f"{red:12.3f}"
        print(f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} {red}{mark} "
              f"{sc.UNITS[n]}")
    worst = min(r["reduction_percent"][n] for n in r["objective_names"])
    print(f"(* minimised in case {r['case']}) smallest reduction of the design: {worst:.3f} %")
    cert = r.get("certificate") or {}
    if "gap_points" in cert:
        print(f"certificate: at its geometry no crank and rod mass distribution within the bounds "
              f"reduces every objective by more than {cert['bound_percent']:.3f} %; this design "
              f"{cert['design_percent']:.3f} %, {cert['gap_points']:.3f} points below")
    elif "error" in cert:
        print(f"certificate: none ({cert['error']})")
    if out is not None:
        print(f"results in {out}/")


#: The runs of :func:`reproduce`: the paper's Table 3 layout, and the certified method.
TABLE_RUNS = [(c, a, False) for c in (1, 2, 3) for a in ("fa", "cs", "hcsfa")] + [(3, "convex", True)]


def reproduce(out, seed=1, *, iterations=None, evaluations=None) -> str:
    """Table 3 for B2: cases 1-3 by FA, CS, H-CS-FA (and case 3 balanced by convex);
    each run in ``out/case{c}/{alg}[-balanced]/``, kept when its result.json exists
    (a rerun resumes). Writes and returns ``out/table.md``."""
    import json

    from .io import atomic_write_text

    out, mech, results = Path(out), builtin(), []
    for case, alg, balanced in TABLE_RUNS:
        d = out / f"case{case}" / (alg + ("-balanced" if balanced else ""))
        if (d / "result.json").is_file():
            results.append(json.loads((d / "result.json").read_text()))
            continue
        results.append(run(mech, case, alg, seed, balanced=balanced, out=d, iterations=iterations,
                           evaluations=evaluations))
    head = [f"case {r['case']} {r['algorithm']}{' bal.' if r['balanced'] else ''}" for r in results]
    lines = ["# Slider-crank B2: reduction of each F_j in percent (* minimised)", "",
             "| response | " + " | ".join(head) + " |", "|---" * (len(head) + 1) + "|"]
    for n in sc.RESPONSES:
        cells = [f"{r['reduction_percent'][n]:.2f}{'*' if n in r['objective_names'] else ''}" for r in results]
        lines.append(f"| {n} | " + " | ".join(cells) + " |")
    for key, label in (("bound_percent", "certified bound %"), ("gap_points", "gap, points")):
        cells = [f"{(r['certificate'] or {}).get(key, math.nan):.3f}" for r in results]
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    lines.append("| evaluations | " + " | ".join(str(r["evaluations"]) for r in results) + " |")
    text = "\n".join(lines) + "\n"
    atomic_write_text(out / "table.md", text)
    return text
