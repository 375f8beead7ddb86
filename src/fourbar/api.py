"""The evaluator of any linkage: :func:`objectives` and :func:`responses` (``fourbar.objectives``,
``fourbar.responses``), through the linkage's :class:`~fourbar.model.LinkageModel`.

>>> import fourbar
>>> fourbar.objectives(fourbar.benchmark.ORIGINAL).shape, fourbar.objectives(
...     fourbar.registry.get("slider-crank").original, linkage="slider-crank").shape
((12,), (11,))
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from . import registry
from .errors import InputWarning
from .grid import G

__all__ = ["objectives", "responses"]


def _grid(
    model: Any, rpm: float | None, samples: int, duration: float | None, g: float, min_transmission_angle: float | None
) -> dict:
    grid = {"rpm": rpm, "samples": samples, "duration": duration, "g": g}
    if min_transmission_angle is not None:
        if not model.transmission_rule:
            raise ValueError(f"the transmission-angle rule is for linkages with one; the {model.name} has none")
        grid["min_transmission_angle"] = min_transmission_angle
    return grid


def objectives(
    X: Any,
    *,
    rpm: float | None = None,
    samples: int = 201,
    duration: float | None = None,
    g: float = G,
    min_transmission_angle: float | None = None,
    linkage: Any = None,
) -> np.ndarray:
    """The paper's objective F_j (eq. 51) of designs of a linkage, in one kernel call.

    F_j = sqrt(sum_i f_j(t_i)^2) / (samples - 1) for each of the linkage's responses.

    Parameters
    ----------
    X : array_like, shape (n, d) or (d,), or mapping name -> float (one design)
        Designs in the linkage's design-variable order, SI units (d = 16 for the four-bar,
        12 for the slider-crank).
    rpm : float, optional
        Crank speed in revolutions per minute (default the linkage's benchmark's: 300, 1500).
    samples, duration : int, float
        The time grid: ``samples`` points from 0 to ``duration`` s inclusive (default one
        revolution in 200 steps at the benchmark's speed).
    g : float
        Gravity, m/s^2, along -y.
    min_transmission_angle : float, optional
        Degrees in [0, 90]: infeasible unless the transmission angle stays within
        [this, 180 - this] over the revolution (the four-bar's rule).
    linkage : str or LinkageModel, optional
        Default :data:`fourbar.registry.DEFAULT`, the four-bar.

    Returns
    -------
    ndarray, shape (n, R) (or (R,) for one design)
        N or N m, the linkage's responses in order; a row of ``inf`` for a design that
        is not physical or cannot turn a whole revolution (never NaN). A design with a
        NaN or infinite entry is such a design, and a :class:`fourbar.errors.InputWarning`
        says how many there were and names the first (an optimiser's NaN is otherwise
        easy to take for an unassemblable design).
    """
    model = registry.get(linkage)
    F = model.objectives(X, **_grid(model, rpm, samples, duration, g, min_transmission_angle))
    _warn_not_numbers(X, model)
    return F


def _warn_not_numbers(X: Any, model: Any) -> None:
    A = model.as_designs(X)[0]
    bad = ~np.all(np.isfinite(A), axis=1)
    if bad.any():
        i = int(np.argmax(bad))
        names = [n for n, v in zip(model.design_variables, A[i]) if not np.isfinite(v)]
        warnings.warn(
            f"{int(bad.sum())} of {len(A)} designs have NaN or infinite entries (the first, row {i}: "
            f"{', '.join(names)}); their objectives are inf",
            InputWarning,
            stacklevel=3,
        )


def responses(
    x: Any,
    *,
    rpm: float | None = None,
    samples: int = 201,
    duration: float | None = None,
    g: float = G,
    min_transmission_angle: float | None = None,
    linkage: Any = None,
) -> dict:
    """Time series of one design of a linkage over the time grid.

    Parameters are those of :func:`objectives`, for one design ``x`` (d,).

    Returns
    -------
    dict of ndarray, each of shape (samples,)
        ``t`` (s), ``theta1`` (rad), the linkage's kinematics (e.g. ``theta2 theta3``,
        their rates) and its responses (N, N m).

    Raises
    ------
    InfeasibleDesign
        When the design cannot be evaluated; the message says why in one line.
    """
    model = registry.get(linkage)
    return model.response_series(x, **_grid(model, rpm, samples, duration, g, min_transmission_angle))
