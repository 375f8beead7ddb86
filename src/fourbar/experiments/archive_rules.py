"""The archive's reference rules (:mod:`fourbar.experiments.archive`): the non-dominated mask and NSGA-II's
crowding distance, written plainly in NumPy. The archive's compiled kernels follow the same
rules, and its exactness and pruning are tested against these.
"""

from __future__ import annotations

import numpy as np

__all__ = ["nondominated_mask", "crowding_distance"]


def nondominated_mask(F):
    """Rows of ``F`` (n, m) that no row dominates, first of equal rows only (brute force).

    A reference implementation for small sets; the archive uses the same rule.
    """
    F = np.asarray(F, dtype=np.float64)
    le = np.all(F[:, None, :] <= F[None, :, :], axis=2)  # le[j, i]: F_j <= F_i everywhere
    eq = le & le.T
    dom = le & ~eq
    n = len(F)
    earlier_equal = eq & (np.arange(n)[:, None] < np.arange(n)[None, :])
    return ~(dom.any(axis=0) | earlier_equal.any(axis=0))


def crowding_distance(F):
    """NSGA-II crowding distance of each row of ``F`` (k, m); ends of each objective inf.

    Each objective is scaled by its range over the rows (a zero range counts as 1);
    the objectives' contributions are added in their order (0, 1, ..., m-1), the
    order the archive's incremental pruning adds them in, so both agree bit for bit.
    Ties in an objective are ordered by row (a stable sort).
    """
    F = np.asarray(F, dtype=np.float64)
    k, m = F.shape
    if k <= 2:
        return np.full(k, np.inf)
    order = np.argsort(F, axis=0, kind="stable")
    Fs = np.take_along_axis(F, order, axis=0)
    span = Fs[-1] - Fs[0]
    span[span == 0] = 1.0
    contrib = np.empty((k, m))
    contrib[0] = contrib[-1] = np.inf
    contrib[1:-1] = (Fs[2:] - Fs[:-2]) / span
    cd = np.empty((k, m))
    np.put_along_axis(cd, order, contrib, axis=0)
    total = cd[:, 0].copy()
    for j in range(1, m):
        total += cd[:, j]
    return total
