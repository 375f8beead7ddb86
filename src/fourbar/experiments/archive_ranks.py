"""The archive's comparison of an offer with its members by the ranks of their values
(:mod:`fourbar.experiments.archive`): which rows a member covers and which members a row
beats, from each objective's order of the members, by bit sets.

It gives the same answers as the archive's brute-force pass over every member and
objective (``tests/test_archive.py``), in O(m (n / 64 + 64)) per row instead of O(m n).
"""

from __future__ import annotations

import numba
import numpy as np

_DIRECT = 48  # candidates checked one by one instead of by bit sets (:func:`_compare_sorted`)


@numba.njit(cache=True, nogil=True)
def _prefix_sets(order, n, P):  # pragma: no cover - compiled
    """P[j, t] = the bit set (W = ceil(n / 64) words) of the members ``order[j, :64 t]``,
    t = 0 .. n // 64: the members below a rank of each objective, in blocks of 64."""
    W = (n + 63) >> 6
    cur = np.empty(W, dtype=np.uint64)
    for j in range(order.shape[0]):
        cur[:] = 0
        o = order[j]
        for t in range((n >> 6) + 1):
            P[j, t, :W] = cur
            for p in range(t << 6, min(n, (t + 1) << 6)):
                a = o[p]
                cur[a >> 6] |= np.uint64(1) << np.uint64(a & 63)


@numba.njit(cache=True, nogil=True, inline="always")
def _rank(v, n, y, strict):  # pragma: no cover - compiled
    """How many of the sorted ``v[:n]`` are <= y (< y if ``strict``), a branch-free binary search."""
    if n == 0:
        return 0
    lo = 0
    size = n
    while size > 1:
        half = size >> 1
        x = v[lo + half]
        if (x < y) if strict else (x <= y):
            lo += half
        size -= half
    x = v[lo]
    return lo + (1 if ((x < y) if strict else (x <= y)) else 0)


@numba.njit(cache=True, nogil=True, inline="always")
def _sort_small(r, by, descending):  # pragma: no cover - compiled
    """``by`` = the indices of ``r`` (a few) by ascending (or descending) r, ties by index."""
    m = r.shape[0]
    for q in range(m):
        j = q
        p = q
        while p > 0 and ((r[by[p - 1]] < r[j]) if descending else (r[by[p - 1]] > r[j])):
            by[p] = by[p - 1]
            p -= 1
        by[p] = j


@numba.njit(cache=True, nogil=True, inline="always")
def _and_below(acc, P, o, j, r, keep, inside):  # pragma: no cover - compiled
    """acc &= (the members of ranks [0, r) in objective j) if ``inside``, else &= (the
    others); returns whether acc is not empty."""
    t = r >> 6
    W = acc.shape[0]
    row = P[j, t]
    k = 0
    if inside:  # the rest of the block: members of acc among them stay
        for p in range(t << 6, r):
            a = o[p]
            if (acc[a >> 6] >> np.uint64(a & 63)) & np.uint64(1):
                keep[k] = a
                k += 1
    alive = np.uint64(0)
    if inside:
        for w in range(W):
            x = acc[w] & row[w]
            acc[w] = x
            alive |= x
        for q in range(k):
            a = keep[q]
            acc[a >> 6] |= np.uint64(1) << np.uint64(a & 63)
        return alive != 0 or k > 0
    for p in range(t << 6, r):
        a = o[p]
        acc[a >> 6] &= ~(np.uint64(1) << np.uint64(a & 63))
    for w in range(W):
        x = acc[w] & ~row[w]
        acc[w] = x
        alive |= x
    return alive != 0


@numba.njit(cache=True, nogil=True)
def _compare_sorted(order, vals, F, n, B, covered, beaten):  # pragma: no cover - compiled
    """:func:`fourbar.experiments.archive._compare` from the members' per-objective orders and sorted values.

    A member a covers the row y (a <= y everywhere) only if, in every objective j, a is
    among the r_j members with a value <= y_j: a prefix of j's order, so the members
    that cover y are the intersection of m prefixes, bit sets made of the precomputed
    sets of whole blocks of 64 ranks (:func:`_prefix_sets`) and the rest of one block.
    It is taken from the smallest prefix on, and stopped when empty; a small first
    prefix is checked member by member. A row that no member covers beats the members
    in the intersection of the suffixes of the values >= y_j (no member equals it); a
    covered row beats none (a member it beat would be dominated by the one that covers
    it). The same answers as the brute force, in O(m (n / 64 + 64)) per row instead of
    O(m n)."""
    m = order.shape[0]
    W = (n + 63) >> 6
    P = np.empty((m, (n >> 6) + 1, W), dtype=np.uint64)
    _prefix_sets(order, n, P)
    acc = np.empty(W, dtype=np.uint64)
    hit = np.zeros(W, dtype=np.uint64)
    keep = np.empty(64, dtype=np.int64)
    last = np.uint64(0xFFFFFFFFFFFFFFFF)
    if n & 63:
        last = (np.uint64(1) << np.uint64(n & 63)) - np.uint64(1)
    r = np.empty(m, dtype=np.int64)
    by = np.empty(m, dtype=np.int64)
    for i in range(B.shape[0]):
        y = B[i]
        for j in range(m):  # r[j] = how many members have a value <= y_j
            r[j] = _rank(vals[j], n, y[j], False)
        _sort_small(r, by, False)
        j0 = by[0]
        cov = False
        if r[j0] == 0:
            pass
        elif r[j0] <= _DIRECT:
            for p in range(r[j0]):
                a = order[j0, p]
                le = True
                for j in range(m):
                    if F[a, j] > y[j]:
                        le = False
                        break
                if le:
                    cov = True
                    break
        else:
            o = order[j0]
            t = r[j0] >> 6
            acc[:] = P[j0, t]
            for p in range(t << 6, r[j0]):
                a = o[p]
                acc[a >> 6] |= np.uint64(1) << np.uint64(a & 63)
            cov = True
            for q in range(1, m):
                j = by[q]
                if r[j] == n:
                    break  # every member, and so are the rest (r ascending)
                if not _and_below(acc, P, order[j], j, r[j], keep, True):
                    cov = False
                    break
        if cov:
            covered[i] = True
            continue
        for j in range(m):  # r[j] = how many members have a value < y_j: the rest are >= y_j
            r[j] = _rank(vals[j], n, y[j], True)
        _sort_small(r, by, True)
        j1 = by[0]
        if r[j1] == n:
            continue
        if n - r[j1] <= _DIRECT:
            for p in range(r[j1], n):
                a = order[j1, p]
                ge = True
                for j in range(m):
                    if F[a, j] < y[j]:
                        ge = False
                        break
                if ge:
                    hit[a >> 6] |= np.uint64(1) << np.uint64(a & 63)
            continue
        o = order[j1]
        t = r[j1] >> 6
        for w in range(W):
            acc[w] = ~P[j1, t, w]
        acc[W - 1] &= last
        for p in range(t << 6, r[j1]):
            a = o[p]
            acc[a >> 6] &= ~(np.uint64(1) << np.uint64(a & 63))
        alive = True
        for q in range(1, m):
            j = by[q]
            if r[j] == 0:
                break  # every member, and so are the rest (r descending)
            if not _and_below(acc, P, order[j], j, r[j], keep, False):
                alive = False
                break
        if alive:
            for w in range(W):
                hit[w] |= acc[w]
    for a in range(n):
        if (hit[a >> 6] >> np.uint64(a & 63)) & np.uint64(1):
            beaten[a] = True
