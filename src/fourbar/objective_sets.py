"""What a run minimises: one of the paper's cases, or any of a linkage's responses and
the magnitudes of its resultant forces (``--objectives F_shx F_shy``, ``--objectives
F_sh M1``).

A magnitude's series is |F|(t_i) = sqrt(X(t_i)^2 + Y(t_i)^2) (``F_O1`` from X_O1 and
Y_O1, ``F_sh`` from F_shx and F_shy: :attr:`fourbar.model.LinkageModel.resultants`). Its
paper measure (eq. 51) is

    F_j = (1/delta) sqrt(sum_i X_i^2 + sum_i Y_i^2) = sqrt(F_X^2 + F_Y^2),

exactly, so it comes from the components' F_j; and in the regressor form (every
response is Y_j phi) it is ||[Y_X; Y_Y] phi|| / delta, a second-order cone like a
component's over the two components' rows stacked. :func:`stacked_layout` gives the
balancing layer that regressor (a component's rows padded with zeros to the same
height, which changes no norm), so the convex search, the certificate and the
counterweights treat a magnitude as exactly as a component.

The extended objective vector holds the linkage's R responses, then its M magnitudes, in
:func:`choices` order; an objective's index is its position there.

**The measure of a series** (``--norm``, :data:`NORMS`): ``paper`` is eq. 51's F_j;
``rms`` the RMS over one period, the duplicated end sample counted once,
sqrt((delta^2 F_j^2 - f(0)^2) / delta) (f(0) from a two-sample grid: t = 0 and t = T, the
same state); ``peak`` max_i |f(t_i)| (a magnitude's: max_i sqrt(X^2 + Y^2)), from each
design's series (:func:`measured`). A magnitude's RMS is sqrt(RMS_X^2 + RMS_Y^2) exactly,
its peak is not the components'.
"""

from __future__ import annotations

import dataclasses
import functools
from typing import Any

import numpy as np

from .design import closest_hint
from .errors import InfeasibleDesign
from .io import UsageError

__all__ = [
    "NORMS",
    "choices",
    "parse",
    "indices",
    "has_magnitudes",
    "component_rows",
    "extend",
    "extended_objectives",
    "stacked_layout",
    "measured",
    "period_layout",
    "norm_layout",
    "measure_function",
]

#: How a series over the revolution becomes one number (module doc).
NORMS = ("paper", "rms", "peak")


def choices(model) -> tuple[str, ...]:
    """The objectives ``model`` (a :class:`fourbar.model.LinkageModel`) can minimise: its
    responses, then its resultant magnitudes."""
    return tuple(model.responses) + tuple(model.resultants)


def parse(names, model) -> tuple[str, ...]:
    """``names`` (a sequence of str) checked: known, distinct, at least one; one-line
    :class:`fourbar.io.UsageError` naming the closest valid name otherwise."""
    names = tuple(names)
    valid = choices(model)
    if not names:
        raise UsageError(f"give at least one objective among {', '.join(valid)}")
    for n in names:
        if not isinstance(n, str) or n not in valid:
            raise UsageError(
                f"unknown objective {n!r}{closest_hint(n, valid)} (the {model.name}'s responses and "
                f"the resultant magnitudes {', '.join(model.resultants)})"
            )
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise UsageError(f"objective(s) given twice: {', '.join(twice)}")
    return names


def indices(names, model) -> np.ndarray:
    """Positions of ``names`` in :func:`choices` (the extended objective vector), shape (m,)."""
    valid = choices(model)
    return np.array([valid.index(n) for n in names], dtype=np.int64)


def has_magnitudes(idx, model) -> bool:
    """Whether the indices ``idx`` (:func:`indices`) name a magnitude (past the R responses)."""
    return bool(np.any(np.asarray(idx) >= len(model.responses)))


def component_rows(idx, model) -> tuple[tuple[int, ...], ...]:
    """Per index of ``idx`` (:func:`indices`) the responses whose series make it: (i,) for a
    response, (i_X, i_Y) for a magnitude (positions in ``model.responses``)."""
    R, pairs = len(model.responses), _pairs(model)
    return tuple((int(i),) if i < R else pairs[int(i) - R] for i in idx)


def _pairs(model) -> tuple[tuple[int, int], ...]:
    r = list(model.responses)
    return tuple((r.index(x), r.index(y)) for x, y in model.resultants.values())


def extend(F, model) -> np.ndarray:
    """F_j of the responses, (n, R) or (R,), with the magnitudes' F_j = sqrt(F_X^2 + F_Y^2)
    appended: (n, R + M) or (R + M,). A row of inf (an infeasible design) stays inf."""
    F = np.asarray(F, dtype=np.float64)
    mags = [np.hypot(F[..., i], F[..., j]) for i, j in _pairs(model)]
    return np.concatenate([F, np.stack(mags, axis=-1)], axis=-1) if mags else F


def _extended(model, X, **grid):
    return extend(model.objectives(X, **grid), model)


def extended_objectives(model):
    """``f(X, **grid)`` -> :func:`extend` of ``model.objectives(X, **grid)`` (picklable)."""
    return functools.partial(_extended, model)


def _stacked(regressor, pairs, geometry, *, derivatives=False, **grid):
    out = regressor(geometry, derivatives=derivatives, **grid)
    Y, dY = out if derivatives else (out, None)
    R, S, P = Y.shape
    Z = np.zeros((R + len(pairs), 2 * S, P))
    Z[:R, :S] = Y
    for m, (i, j) in enumerate(pairs):
        Z[R + m, :S], Z[R + m, S:] = Y[i], Y[j]
    if dY is None:
        return Z
    dZ = np.zeros((dY.shape[0], R + len(pairs), 2 * S, P))
    dZ[:, :R, :S] = dY
    for m, (i, j) in enumerate(pairs):
        dZ[:, R + m, :S], dZ[:, R + m, S:] = dY[:, i], dY[:, j]
    return Z, dZ


def stacked_layout(layout, model) -> Any:
    """``layout`` (an :class:`fourbar.balancing.layout.InertialLayout` of ``model``) whose
    regressor gives the extended objectives' rows: (R + M, 2 samples, P), a component's
    rows over zeros, a magnitude's two components' rows stacked (and its derivatives
    likewise). ||row phi|| / delta is then every objective's F_j."""
    return dataclasses.replace(layout, regressor=functools.partial(_stacked, layout.regressor, _pairs(model)))


def _rms(model, A, grid, rule) -> np.ndarray:
    """RMS over one period of every response of designs ``A`` (n, d): (n, R), inf where infeasible."""
    F = np.asarray(model.objectives(A, **grid, **rule), dtype=np.float64)
    ends = {**dict(grid), "samples": 2}  # t = 0 and t = T: the same state twice
    F2 = np.asarray(model.objectives(A, **ends), dtype=np.float64)
    delta = int(grid["samples"]) - 1
    out = np.full_like(F, np.inf)
    ok = np.all(np.isfinite(F), axis=1) & np.all(np.isfinite(F2), axis=1)
    out[ok] = np.sqrt(np.maximum(delta * delta * F[ok] ** 2 - 0.5 * F2[ok] ** 2, 0.0) / delta)
    return out


def _peaks(model, A, grid, rule, pairs) -> np.ndarray:
    """max |f| of every response (and magnitude) of designs ``A`` (n, d): (n, R + M), inf where infeasible."""
    feasible = np.all(np.isfinite(np.asarray(model.objectives(A, **grid, **rule))), axis=1)
    R = len(model.responses)
    out = np.full((len(A), R + len(pairs)), np.inf)
    for k in np.flatnonzero(feasible):
        try:
            s = model.response_series(A[k], **grid)
        except InfeasibleDesign:
            continue
        f = np.array([np.asarray(s[n], dtype=np.float64) for n in model.responses])
        out[k, :R] = np.max(np.abs(f), axis=1)
        for m, (i, j) in enumerate(pairs):
            out[k, R + m] = np.max(np.hypot(f[i], f[j]))
    return out


def measured(model, X, norm: str, magnitudes: bool, grid, rule=None) -> np.ndarray:
    """Every response's measure ``norm`` (:data:`NORMS`) for designs ``X`` (n, d): (n, R), or
    (n, R + M) with the magnitudes when ``magnitudes``; a row of inf for a design that is not
    physical, cannot be assembled or breaks ``rule`` (the keywords of the transmission rule)."""
    rule = rule or {}
    A = np.atleast_2d(np.asarray(X, dtype=np.float64))
    if norm == "paper":
        F = np.asarray(model.objectives(A, **grid, **rule), dtype=np.float64)
        return extend(F, model) if magnitudes else F
    if norm == "rms":
        F = _rms(model, A, grid, rule)
        return extend(F, model) if magnitudes else F
    if norm == "peak":
        P = _peaks(model, A, grid, rule, _pairs(model))
        return P if magnitudes else P[:, : len(model.responses)]
    raise UsageError(f"unknown norm {norm!r}; choose {' | '.join(NORMS)}")


def _period(regressor, geometry, *, derivatives=False, **grid):
    out = regressor(geometry, derivatives=derivatives, **grid)
    Y, dY = out if derivatives else (out, None)
    root = np.sqrt(Y.shape[1] - 1.0)  # delta; the callers divide every norm by delta
    Z = Y[:, :-1] * root
    return Z if dY is None else (Z, dY[:, :, :-1] * root)


def period_layout(layout) -> Any:
    """``layout`` whose regressor gives the RMS's rows: the samples of one period (the end
    sample, the start's state, left out) times sqrt(delta), so that the balancing layer's
    ||rows phi|| / delta is every response's RMS over one period, exactly (its derivatives
    likewise). Compose with :func:`stacked_layout` for magnitudes (this one first)."""
    return dataclasses.replace(layout, regressor=functools.partial(_period, layout.regressor))


def norm_layout(layout, model, norm: str, magnitudes: bool) -> Any:
    """The layout whose rows give the measure ``norm`` of the objectives :func:`indices`
    index: the paper's F_j or the RMS (norms of the rows), or the peak (the rows stacked
    as :func:`stacked_layout`'s, each objective's value their largest absolute value or
    two-component magnitude: ``layout.peak``)."""
    if layout is None:
        return None
    if norm == "peak":
        return dataclasses.replace(stacked_layout(layout, model), peak=True)
    if norm == "rms":
        layout = period_layout(layout)
    return stacked_layout(layout, model) if magnitudes else layout


def _measure(model, norm, magnitudes, X, **grid):
    one = np.ndim(X) == 1
    rule = {k: grid.pop(k) for k in ("min_transmission_angle",) if k in grid}
    M = measured(model, X, norm, magnitudes, grid, rule)
    return M[0] if one else M


def measure_function(model, norm: str, magnitudes: bool):
    """``f(X, **grid)`` -> :func:`measured` of designs ``X`` (n, d) -> (n, .), or (d,) -> (.,) (picklable)."""
    return functools.partial(_measure, model, norm, magnitudes)
