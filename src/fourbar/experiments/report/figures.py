"""``figures/``: box plots across seeds and median convergence curves of each case."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ...optim import label
from ..cases import case_folder, case_text
from ..statistics import pointwise_quartiles
from .records import BALANCED_REDUCTION, HYPERVOLUME, CaseAnalysis, RunGroup


def step_curve(evaluations, values, grid) -> np.ndarray:
    """The value of the last record at or before each grid point; NaN before the first.

    ``evaluations`` (k,) ascending, ``values`` (k,), ``grid`` (g,) -> (g,).
    """
    e, v = np.asarray(evaluations, dtype=np.float64), np.asarray(values, dtype=np.float64)
    idx = np.searchsorted(e, grid, side="right") - 1
    return np.where(idx >= 0, v[np.clip(idx, 0, None)], np.nan)


def convergence_curves(group: RunGroup, grid) -> dict[str, list[np.ndarray]]:
    """Per run, the archive's hypervolume and the best balanced reduction % on ``grid`` (evaluations)."""
    hypervolume, balanced = [], []
    for r in group.runs:
        conv = r["convergence"]
        hypervolume.append(
            step_curve(
                [h["evaluations"] for h in conv["hypervolume"]], [h["hypervolume"] for h in conv["hypervolume"]], grid
            )
        )
        balanced.append(
            step_curve(
                conv["evaluations"], [np.nan if x is None else 100 * (1 - x) for x in conv["balanced_ratio"]], grid
            )
        )
    return {HYPERVOLUME: hypervolume, BALANCED_REDUCTION: balanced}


def draw_case_figures(out: Path, case: CaseAnalysis, budget: int) -> dict[str, str]:
    """``figures/box_case{c}.png`` and ``figures/convergence_case{c}.png``; their file names."""
    from ...plots import bands_figure, box_plots_figure

    slug = case_folder(case.case, case.objectives)
    title = case_text(case.case, case.objectives, capital=True)
    names = {"box": f"box_{slug}.png", "convergence": f"convergence_{slug}.png"}
    labels = [label(a) for a in case.algorithms]
    box_plots_figure(
        out / "figures" / names["box"],
        [(m, [g.values[m] for g in case.groups]) for m in case.metrics],
        labels,
        title=f"{title}: across seeds (larger is better)",
    )
    grid = np.linspace(0, budget, 201)
    curves = {g.algorithm: convergence_curves(g, grid) for g in case.groups}
    panels = [
        (
            f"{heading} (median, IQR band)",
            [(label(a), *pointwise_quartiles(curves[a][metric])) for a in case.algorithms],
        )
        for metric, heading in ((HYPERVOLUME, "archive hypervolume"), (BALANCED_REDUCTION, BALANCED_REDUCTION))
    ]
    bands_figure(
        out / "figures" / names["convergence"],
        grid,
        panels,
        "objective evaluations",
        title=f"{title}: convergence",
    )
    return names
