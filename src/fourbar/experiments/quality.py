"""Pareto quality of a run: hypervolume of its archive, and the balanced reduction.

Convention (fixed for every case, see ``docs/study.md``):

* objectives are **normalised by the original design's values**, ``F_j / F_j(original)``,
  so the original design is the point (1, ..., 1) and 0 is a perfect design;
* the **reference point is 1.1 in every objective**; a point with any normalised
  objective ``>= 1.1`` lies outside the reference box and contributes nothing (it
  is dropped before the computation);
* the hypervolume is that of the region dominated by the points inside the box
  ``[0, 1.1]^m`` (at most ``1.1^m``; the original design alone gives ``0.1^m``).

Computation, by moocore (Lopez-Ibanez et al.):

* ``m <= 4`` (case 3 has 3 objectives): exact, :func:`moocore.hypervolume`;
* ``m >= 5`` (cases 1 and 2 have 8 and 9): exact hypervolume is exponential in m
  (300 points in 9 objectives took 2 minutes), so :func:`moocore.hv_approx` with
  its deterministic ``"Rphi-FWE+"`` method and 2**16 directions is used. It is
  deterministic (same front, same value), and on two fronts of 200 points from
  this project's Case-1 runs (8 objectives) it was 0.13 % and 0.24 % above the
  exact value. The same
  directions are used for every front, so differences between fronts are more
  accurate than that. The value is computed by :mod:`fourbar.experiments.hvapprox`, which
  recomputes moocore's method bit for bit (the same double, tested against
  moocore.hv_approx) with its directions cached per process and a kernel that
  visits only the points that can matter for each direction, 4-9x less CPU;
  moocore itself above 16 objectives or where NumPy's long double is not x87's.
"""

from __future__ import annotations

import numba
import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "REFERENCE",
    "EXACT_MAX_OBJECTIVES",
    "APPROX_SAMPLES",
    "hypervolume",
    "hypervolume_method",
    "IncrementalHypervolume",
    "worst_ratios",
    "balanced_ratio",
    "balanced_reduction_percent",
]

#: Reference point in every normalised objective.
REFERENCE = 1.1
#: Largest number of objectives computed exactly.
EXACT_MAX_OBJECTIVES = 4
#: Directions of moocore.hv_approx above that.
APPROX_SAMPLES = 2**16


def hypervolume_method(n_obj: int) -> str:
    """How :func:`hypervolume` computes for ``n_obj`` objectives (for result files)."""
    if n_obj <= EXACT_MAX_OBJECTIVES:
        return "exact (moocore.hypervolume)"
    return f"approximate (moocore.hv_approx, Rphi-FWE+, {APPROX_SAMPLES} directions)"


def hypervolume(
    F: ArrayLike,
    ref: float | ArrayLike = REFERENCE,
    *,
    original: ArrayLike | None = None,
    samples: int = APPROX_SAMPLES,
) -> float:
    """Hypervolume of objective vectors ``F`` (k, m) against ``ref``, in normalised objectives.

    Parameters
    ----------
    F : array_like, shape (k, m)
        Objective vectors (minimisation): normalised, ``F_j / F_j(original)``, or,
        with ``original``, raw (N, N m). Dominated points are allowed (they add
        nothing); rows with a non-finite value or any normalised value ``>= ref``
        are ignored.
    ref : float or array_like (m,)
        Reference point in normalised objectives; default 1.1 in every objective.
    original : array_like, shape (m,), optional
        The original design's raw objective values: ``F`` is raw and is divided by
        them first. Without it ``F`` is taken as normalised (raw values cannot be
        told from normalised ones by their numbers, so pass ``original`` whenever
        ``F`` is in N or N m).
    samples : int
        Directions of the approximation (``m >= 5``); default :data:`APPROX_SAMPLES`.

    Returns
    -------
    float
        0.0 when no point lies inside the reference box.

    Raises
    ------
    ValueError
        ``F`` not 2-D; ``original`` not (m,), or not finite and positive; a finite
        negative value in ``F`` (objectives here are norms, so ``F`` cannot hold one;
        rows with a non-finite value, -inf included, are ignored as infeasible).
    """
    import moocore

    from . import hvapprox

    P, r = _inside(F, ref, original)
    m = P.shape[1]
    if len(P) == 0:
        return 0.0
    if m <= EXACT_MAX_OBJECTIVES:
        return float(moocore.hypervolume(P, ref=r))
    if m > hvapprox.MAX_OBJECTIVES or not hvapprox.AVAILABLE:
        return float(moocore.hv_approx(P, ref=r, nsamples=int(samples), method="Rphi-FWE+"))
    # moocore's method, recomputed bit for bit by a vectorised kernel with cached directions
    # (fourbar.experiments.hvapprox); dominated points add nothing to it, so they need no filter
    return hvapprox.hv_rphi(P, r, int(samples))


def _inside(F: ArrayLike, ref: float | ArrayLike, original: ArrayLike | None) -> tuple[np.ndarray, np.ndarray]:
    """The rows of ``F`` inside the reference box, normalised, (k', m), and the reference (m,);
    the checks of :func:`hypervolume`."""
    F = np.asarray(F, dtype=np.float64)
    if F.ndim != 2:
        raise ValueError(f"F must be 2-D (k, m), got shape {F.shape}")
    m = F.shape[1]
    if np.any(np.isfinite(F) & (F < 0)):  # a non-finite row (a broken evaluation) is ignored below
        raise ValueError("F has a negative value: objectives are norms (>= 0), normalised or raw")
    if original is not None:
        scale = np.asarray(original, dtype=np.float64)
        if scale.shape != (m,) or not np.all(np.isfinite(scale) & (scale > 0)):
            raise ValueError(
                f"original must be {m} finite positive values (the original design's "
                f"objectives), got {np.asarray(original).tolist()!r}"
            )
        F = F / scale
    r = np.broadcast_to(np.asarray(ref, dtype=np.float64), (m,))
    inside = np.all(np.isfinite(F), axis=1) & np.all(F < r, axis=1)
    return F[inside], r


class IncrementalHypervolume:
    """:func:`hypervolume` of a growing front (normalised objectives, default reference),
    reusing the previous call's work: the same double as ``hypervolume(F, samples=n)``.

    For the approximation (5-16 objectives) it keeps, per direction w, s(w) and the
    point that gives it. The next front's s(w) is the max of the old s(w) and the new
    points' values (points of the old front that are gone, because a new point
    dominates them or the archive's cap pruned them, are no larger than s(w)) unless
    the point that gave s(w) is gone and no new point reaches s(w): then s(w) is
    computed again over the whole front (the cap can lower s(w)). Directions beyond the
    previous call's are computed over the whole front. Points are matched by their
    exact objective vector (its bytes: a hash of them, sorted, then the bytes compared;
    a point not matched is taken as new, which costs time, never the value). Up to 4
    objectives (exact) each call is independent.
    """

    def __init__(self) -> None:
        self._state: tuple | None = None  # (m, row hashes sorted, their rows, rows' bytes, s (n,), arg (n,))

    def __call__(self, F: ArrayLike, samples: int = APPROX_SAMPLES) -> float:
        from . import hvapprox

        P, r = _inside(F, REFERENCE, None)
        m, n = P.shape[1], hvapprox.samples_count(samples, "samples")
        if m <= EXACT_MAX_OBJECTIVES or m > hvapprox.MAX_OBJECTIVES or not hvapprox.AVAILABLE or len(P) == 0:
            self._state = None
            return hypervolume(P, samples=n)
        D = np.ascontiguousarray(r - P)
        U = np.ascontiguousarray(P).view(np.uint64)  # the rows' bytes
        h = (U * _MIX[:m]).sum(axis=1)  # modulo 2^64
        order = np.argsort(h, kind="stable")
        hs = h[order]
        s = np.zeros(n)
        arg = np.full(n, -1, dtype=np.int64)
        old = self._state
        if old is None or old[0] != m:
            hvapprox.smax(D, 0, n, s, arg=arg)
        else:
            _, hs0, order0, U0, s0, arg0 = old
            n0 = min(len(s0), n)
            at = np.minimum(np.searchsorted(hs0, h), len(hs0) - 1)
            was = order0[at]  # the old row of the same hash, if any
            same = (hs0[at] == h) & np.all(U0[was] == U, axis=1)
            here = np.full(len(U0), -1, dtype=np.int64)  # old row -> its row now, -1 if gone
            here[was[same]] = np.flatnonzero(same)
            new_rows = np.flatnonzero(~same)
            s[:n0] = s0[:n0]
            arg[:n0] = np.where(arg0[:n0] >= 0, here[np.maximum(arg0[:n0], 0)], -1)
            gone = (arg0[:n0] >= 0) & (arg[:n0] < 0)
            grew = np.full(n0, -1, dtype=np.int64)
            hvapprox.smax(D[new_rows], 0, n0, s[:n0], arg=grew)
            won = grew >= 0
            arg[:n0][won] = new_rows[grew[won]]
            redo = np.flatnonzero(gone & ~won)
            if len(redo):
                s[redo] = 0.0
                arg[redo] = -1
                hvapprox.smax(D, 0, n0, s[:n0], arg=arg[:n0], only=redo)
            if n > n0:
                hvapprox.smax(D, n0, n, s[n0:], arg=arg[n0:])
        self._state = (m, hs, order, U, s, arg)
        return hvapprox.hv_from_smax(s, m)


#: Odd multipliers of the row hashes of :class:`IncrementalHypervolume` (fixed, any would do).
_MIX = np.random.default_rng(20261220).integers(1, 2**62, size=32, dtype=np.uint64) * np.uint64(2) + np.uint64(1)


def worst_ratios(F: ArrayLike) -> np.ndarray:
    """Largest normalised objective of each row of ``F`` (k, m): shape (k,), ``inf`` for a
    row with a non-finite value (so an infeasible design never wins a comparison)."""
    F = np.asarray(F, dtype=np.float64)
    ok = np.all(np.isfinite(F), axis=1)
    out = np.full(F.shape[0], np.inf)
    if ok.any():
        out[ok] = F[ok].max(axis=1)
    return out


@numba.njit(cache=True, nogil=True)
def _smallest_largest(F: np.ndarray) -> float:  # pragma: no cover - compiled
    """min over the rows of ``F`` with every value finite of their largest value; inf if none."""
    best = np.inf
    for i in range(F.shape[0]):
        top = -np.inf
        for j in range(F.shape[1]):
            v = F[i, j]
            if not np.isfinite(v):
                top = np.inf
                break
            if v > top:
                top = v
        if top < best:
            best = top
    return best


def balanced_ratio(F: ArrayLike) -> float:
    """Smallest largest normalised objective over the rows of ``F`` (k, m) (inf if none finite):
    ``worst_ratios(F).min()``, in one compiled pass (every generation of a run calls it)."""
    F = np.asarray(F, dtype=np.float64)
    if F.ndim != 2 or F.shape[1] == 0:
        return float(worst_ratios(F).min()) if len(F) else float("inf")
    return float(_smallest_largest(F))


def balanced_reduction_percent(F: ArrayLike) -> float:
    """Best balanced reduction: max over rows of the min reduction, 100 (1 - balanced_ratio)."""
    return 100.0 * (1.0 - balanced_ratio(F))
