"""A bounded, exact archive of the non-dominated designs an optimiser evaluated.

Every optimisation run (CS, FA, H-CS-FA, NSGA-II, multi-objective or balanced) keeps
one :class:`ParetoArchive` of the case's objectives, fed with all designs evaluated
in each generation (see ``docs/study.md``).

Dominance (minimisation): ``a`` dominates ``b`` when ``a_k <= b_k`` for every k and
``a_k < b_k`` for some k.

Exactness
    While the archive has never been pruned, its objective vectors are exactly the
    distinct objective vectors among all finite rows ever offered that no offered row
    dominates: no member is dominated by any evaluated design and no non-dominated
    design is lost. Rows with a non-finite value (infeasible designs) are ignored.
    Several designs with the *same* objective vector are kept once (the first one
    offered), so a re-evaluated nest does not fill the archive with copies.

Bound
    At most ``cap`` members (default :data:`DEFAULT_CAP`) between calls of
    :meth:`ParetoArchive.add` (and ``cap + 256`` during one), so the memory is
    ``O(cap * (d + m))`` floats whatever the run's length. When an insertion makes the
    archive larger than ``cap``, the members with the smallest crowding distance
    (NSGA-II's, over the archive, each objective scaled by its range there, the two
    ends of every objective infinite) are removed, in rounds of at most 2 % of the
    archive (at least one member) with the distances recomputed between rounds,
    until ``cap`` remain (one round for a generation of 50 new members on a full
    archive of 2000; one member per round on small archives). Never removed: the member with the smallest value
    of each objective and the *balanced* member (smallest largest objective; ties by
    the smallest sum, then the first offered). After a removal :attr:`pruned` is
    True: the members are still mutually non-dominated, but a later member may be
    dominated by a design that was removed. Even then the per-objective minima and
    the balanced member are those of everything evaluated (a design better in that
    respect can only be discarded by a member at least as good in it).

Cost
    The members live in preallocated rows. Once the archive has 512 members or has
    been pruned, each objective's order of the members and their values in that order
    are kept up to date (merged in place on insertion, O(size) per objective per offer),
    so a pruning round costs O(size * m) instead of m sorts, and an offer of 4 rows or
    more is compared with the members by bit sets of their ranks: the members <= a row
    in every objective are the intersection of one prefix of each order
    (:func:`_compare_sorted`, O(m (size / 64 + 64)) per row); before that, in one
    compiled, branch-free pass over the members' objective columns (O(size * m) per
    row). Both give the same answers (``tests/test_archive.py``), so the members are
    the same; ``tools/bench_archive.py`` times it against one evaluation.
"""

from __future__ import annotations

import numba
import numpy as np

from .archive_ranks import _compare_sorted
from .archive_rules import crowding_distance, nondominated_mask

__all__ = ["ParetoArchive", "DEFAULT_CAP", "nondominated_mask", "crowding_distance"]

#: Default bound on the number of members. At 25 025 evaluations the exact archives
#: of this project's runs held up to ~8000 members in 8-9 objectives; 2000 keeps a
#: run's arrays (result.npz) near 0.3 MB and cost < 0.1 % of hypervolume in those runs.
DEFAULT_CAP = 2000
_CHUNK = 256  # rows compared at once: memory O(_CHUNK * max(_CHUNK, size) * m)
_ROUND = 50  # pruning removes at most 1/_ROUND of the archive between crowding updates
_SORTED_FROM = 4  # rows of an offer from which the orders' bit sets pay (_compare_sorted)
_SORTED_SIZE = 512  # members from which the orders are kept (else from the first pruning)


@numba.njit(cache=True, nogil=True)
def _compare(AT, B, covered, beaten):  # pragma: no cover - compiled
    """covered[i]: some member <= B[i] everywhere; beaten[a]: some B row dominates member a.

    ``AT`` (m, k) holds the members' objective vectors by column, so that the loop
    over members runs on packed vector compares (no early exit, no branch). A B row
    that is covered never dominates a member of a mutually non-dominated archive (it
    would make that member dominated by another), so the two answers can be
    gathered together.
    """
    m, k = AT.shape
    le = np.empty(k, dtype=np.uint8)
    ge = np.empty(k, dtype=np.uint8)
    for i in range(B.shape[0]):
        le[:] = 1
        ge[:] = 1
        for j in range(m):
            y = B[i, j]
            row = AT[j]
            for a in range(k):
                le[a] &= row[a] <= y
                ge[a] &= row[a] >= y
        for a in range(k):
            if le[a]:
                covered[i] = True
            elif ge[a]:
                beaten[a] = True


@numba.njit(cache=True, nogil=True)
def _chunk_front(F):  # pragma: no cover - compiled
    """:func:`nondominated_mask` of a chunk (n, m), compiled."""
    n, m = F.shape
    keep = np.ones(n, dtype=np.bool_)
    for i in range(n):
        for a in range(n):
            if a == i:
                continue
            le = True
            lt = False
            for j in range(m):
                if F[a, j] > F[i, j]:
                    le = False
                    break
                if F[a, j] < F[i, j]:
                    lt = True
            if le and (lt or a < i):  # dominated, or equal to an earlier row
                keep[i] = False
                break
    return keep


@numba.njit(cache=True, nogil=True)
def _merge_orders(order, vals, F, n_old, n):  # pragma: no cover - compiled
    """Merge members ``n_old..n-1`` into ``order[j, :n_old]`` (sorted by (F[:, j], index))
    and their values into ``vals[j, :n_old]`` (``vals[j, p] = F[order[j, p], j]``).

    In place, from the largest new value down: each new member's place among the old
    ones by a binary search (after the old ones of its value: ties by index), the old
    ones above it moved up as a block."""
    m = F.shape[1]
    for j in range(m):
        s = np.argsort(F[n_old:n, j], kind="mergesort")  # stable: ties by index
        o = order[j]
        v = vals[j]
        a = n_old  # old members [0, a) not yet moved
        t = n  # positions [t, n) written
        for q in range(n - n_old - 1, -1, -1):
            ib = n_old + s[q]
            fb = F[ib, j]
            lo, hi = 0, a  # the first old position with a value > fb
            while lo < hi:
                mid = (lo + hi) >> 1
                if v[mid] <= fb:
                    lo = mid + 1
                else:
                    hi = mid
            shift = t - a  # the new members still to place, >= 1
            for p in range(a - 1, lo - 1, -1):
                o[p + shift] = o[p]
                v[p + shift] = v[p]
            t -= a - lo + 1
            o[t] = ib
            v[t] = fb
            a = lo


@numba.njit(cache=True, nogil=True)
def _compact(keep, X, F, order, vals, n, with_order):  # pragma: no cover - compiled
    """Remove the members with ``keep`` False (rows, orders and sorted values), in place;
    return the size."""
    new = np.empty(n, dtype=np.int64)
    k = 0
    for i in range(n):
        if keep[i]:
            new[i] = k
            if k != i:
                X[k] = X[i]
                F[k] = F[i]
            k += 1
        else:
            new[i] = -1
    if with_order:
        for j in range(order.shape[0]):
            t = 0
            for p in range(n):
                q = new[order[j, p]]
                if q >= 0:
                    order[j, t] = q
                    vals[j, t] = vals[j, p]
                    t += 1
    return k


@numba.njit(cache=True, nogil=True)
def _crowding_from_orders(vals, order, n):  # pragma: no cover - compiled
    """:func:`crowding_distance` of the members from the per-objective orders and their
    sorted values, O(n m)."""
    cd = np.zeros(n)
    if n <= 2:
        cd[:] = np.inf
        return cd
    for j in range(order.shape[0]):
        o = order[j]
        v = vals[j]
        span = v[n - 1] - v[0]
        if span == 0:
            span = 1.0
        cd[o[0]] += np.inf
        cd[o[n - 1]] += np.inf
        for p in range(1, n - 1):
            cd[o[p]] += (v[p + 1] - v[p - 1]) / span
    return cd


@numba.njit(cache=True, nogil=True)
def _drop_smallest(cd, among, k, keep):  # pragma: no cover - compiled
    """keep[i] = False for the k members with ``among`` of smallest ``cd``, ties: the
    most recently added (largest index) first; returns how many it could drop.

    The order of a stable sort by distance over the members in reverse, in O(n)
    (a partition finds the k-th distance) instead of a sort.
    """
    n = cd.shape[0]
    u = 0
    for i in range(n):
        if among[i]:
            u += 1
    if u == 0 or k == 0:
        return 0
    k = min(k, u)
    keys = np.empty(u)
    t = 0
    for i in range(n):
        if among[i]:
            keys[t] = cd[i]
            t += 1
    kth = np.partition(keys, k - 1)[k - 1]
    left = k
    for i in range(n):
        if among[i] and cd[i] < kth:
            keep[i] = False
            left -= 1
    for i in range(n - 1, -1, -1):
        if left == 0:
            break
        if among[i] and cd[i] == kth:
            keep[i] = False
            left -= 1
    return k


@numba.njit(cache=True, nogil=True)
def _prune_rounds(X, F, order, vals, prot, n, cap, rounds):  # pragma: no cover - compiled
    """Remove members down to ``cap``, in rounds (see the module's Bound); return the size."""
    while n > cap:
        excess = min(n - cap, max(1, n // rounds))
        cd = _crowding_from_orders(vals, order, n)
        # unprotected first, smallest distance first; ties: the most recently added first
        keep = np.ones(n, dtype=np.bool_)
        done = _drop_smallest(cd, ~prot[:n], excess, keep)
        if done < excess:
            _drop_smallest(cd, prot[:n].copy(), excess - done, keep)
        t = 0
        for i in range(n):
            if keep[i]:
                prot[t] = prot[i]
                t += 1
        n = _compact(keep, X, F, order, vals, n, True)
    return n


@numba.njit(cache=True, nogil=True)
def _protected(F, s):  # pragma: no cover - compiled
    """Mask of the minimum of each objective and of the largest objective (ties: ``s``, then first)."""
    n, m = F.shape
    mask = np.zeros(n, dtype=np.bool_)
    worst = np.empty(n)
    for i in range(n):
        worst[i] = F[i].max()
    for j in range(m + 1):
        col = worst if j == m else F[:, j]
        b = 0
        for i in range(1, n):
            if col[i] < col[b] or (col[i] == col[b] and s[i] < s[b]):
                b = i
        mask[b] = True
    return mask


@numba.njit(cache=True, nogil=True)
def _protected_untied(F):  # pragma: no cover - compiled
    """:func:`_protected` without the sums, in one pass over the rows: the mask, and
    whether some column's minimum is tied (then the sums decide: call :func:`_protected`)."""
    n, m = F.shape
    best = np.empty(m + 1)
    arg = np.zeros(m + 1, dtype=np.int64)
    tied = np.zeros(m + 1, dtype=np.bool_)
    for i in range(n):
        worst = F[i, 0]
        for j in range(m):
            v = F[i, j]
            worst = v if v > worst else worst
            if i == 0 or v < best[j]:
                best[j] = v
                arg[j] = i
                tied[j] = False
            elif v == best[j]:
                tied[j] = True
        if i == 0 or worst < best[m]:
            best[m] = worst
            arg[m] = i
            tied[m] = False
        elif worst == best[m]:
            tied[m] = True
    mask = np.zeros(n, dtype=np.bool_)
    for j in range(m + 1):
        mask[arg[j]] = True
    return mask, tied.any()


def _protected_mask(F):
    """:func:`_protected` of ``F`` (n >= 1, m) with its tie-breaking sums, which only
    ties need: the one-pass kernel first (the row sums cost more than it)."""
    mask, tied = _protected_untied(F)
    return _protected(F, F.sum(axis=1)) if tied else mask


def _lexmin(primary, secondary):
    """Index of the smallest ``primary``, ties by ``secondary``, then the first."""
    tied = np.flatnonzero(primary == primary.min())
    return int(tied[np.argmin(secondary[tied])])


class ParetoArchive:
    """Non-dominated designs among all rows offered with :meth:`add`.

    Parameters
    ----------
    n_obj : int
        Number of objectives m.
    n_var : int
        Number of design variables d.
    cap : int or None
        Largest number of members (``>= n_obj + 1``); ``None`` for no bound (the
        archive is then always exact). Default :data:`DEFAULT_CAP`.

    Attributes
    ----------
    offered : int
        Rows offered so far (finite or not).
    pruned : bool
        True once a member was removed to respect ``cap``.
    discarded : int
        Members removed to respect ``cap``.
    """

    def __init__(self, n_obj: int, n_var: int, cap: int | None = DEFAULT_CAP):
        self.n_obj = int(n_obj)
        self.n_var = int(n_var)
        if self.n_obj < 1 or self.n_var < 1:
            raise ValueError("n_obj and n_var must be >= 1")
        if cap is not None and int(cap) < self.n_obj + 1:
            raise ValueError(f"cap must be at least n_obj + 1 = {self.n_obj + 1}, got {cap}")
        self.cap = None if cap is None else int(cap)
        # members are rows [0, n) of preallocated buffers, in the order they were added
        self._n = 0
        self._Xb = np.empty((64, self.n_var))
        self._Fb = np.empty((64, self.n_obj))
        # per objective, the members sorted by (value, row), and their values in that
        # order: kept up to date once the archive has _SORTED_SIZE members or was pruned,
        # so pruning costs O(size * m) instead of m sorts, and an offer is compared with
        # the members by bit sets of their ranks (_compare_sorted)
        self._order = None
        self._vals = None
        self.offered = 0
        self.pruned = False
        self.discarded = 0

    def __len__(self):
        return self._n

    @property
    def _X(self):
        return self._Xb[: self._n]

    @property
    def _F(self):
        return self._Fb[: self._n]

    @property
    def X(self):
        """Members' designs, shape (k, d) (a copy)."""
        return self._X.copy()

    @property
    def F(self):
        """Members' objective vectors, shape (k, m) (a copy)."""
        return self._F.copy()

    @property
    def exact(self) -> bool:
        """True while no member was ever removed to respect the cap."""
        return not self.pruned

    def add(self, X, F) -> int:
        """Offer designs ``X`` (n, d) with objective vectors ``F`` (n, m); return members added.

        Rows are treated in order (of equal objective vectors the first is kept);
        rows with a non-finite value are ignored.
        """
        X = np.asarray(X, dtype=np.float64).reshape(-1, self.n_var)
        F = np.asarray(F, dtype=np.float64).reshape(-1, self.n_obj)
        if len(X) != len(F):
            raise ValueError(f"{len(X)} designs but {len(F)} objective vectors")
        self.offered += len(F)
        ok = np.all(np.isfinite(F), axis=1)
        if not ok.all():
            X, F = X[ok], F[ok]
        added = 0
        for s in range(0, len(F), _CHUNK):
            added += self._add_chunk(np.ascontiguousarray(X[s : s + _CHUNK]), np.ascontiguousarray(F[s : s + _CHUNK]))
        return added

    def _add_chunk(self, X, F) -> int:
        if len(F) == 0:
            return 0
        keep = _chunk_front(F)
        X, F = X[keep], F[keep]
        if self._n:
            if self._order is None and self._n >= _SORTED_SIZE:
                self._sort()
            # a new row dominated by or equal to a member is not added, and a
            # member dominated by a new row leaves
            covered = np.zeros(len(F), dtype=np.bool_)
            beaten = np.zeros(self._n, dtype=np.bool_)
            if self._order is not None and len(F) >= _SORTED_FROM:  # the same answers, from the orders
                _compare_sorted(self._order, self._vals, self._Fb, self._n, F, covered, beaten)
            else:
                _compare(np.ascontiguousarray(self._Fb[: self._n].T), F, covered, beaten)
            X, F = X[~covered], F[~covered]
            if len(F) == 0:
                return 0
            if beaten.any():
                self._remove(~beaten)
        self._append(X, F)
        if self.cap is not None and self._n > self.cap:
            self._prune()
        return len(F)

    def _append(self, X, F):
        n0, n = self._n, self._n + len(F)
        if n > len(self._Fb):
            size = max(n, 2 * len(self._Fb))
            self._Xb = np.concatenate([self._Xb[:n0], np.empty((size - n0, self.n_var))])
            self._Fb = np.concatenate([self._Fb[:n0], np.empty((size - n0, self.n_obj))])
            if self._order is not None:
                grow = size - self._order.shape[1]
                self._order = np.concatenate([self._order, np.empty((self.n_obj, grow), dtype=np.int64)], axis=1)
                self._vals = np.concatenate([self._vals, np.empty((self.n_obj, grow))], axis=1)
        self._Xb[n0:n] = X
        self._Fb[n0:n] = F
        self._n = n
        if self._order is not None:
            _merge_orders(self._order, self._vals, self._Fb, n0, n)

    def _remove(self, keep):
        with_order = self._order is not None
        order = self._order if with_order else np.empty((0, 0), dtype=np.int64)
        vals = self._vals if with_order else np.empty((0, 0))
        self._n = _compact(keep, self._Xb, self._Fb, order, vals, self._n, with_order)

    def protected(self):
        """Indices never pruned: the minimum of each objective and the balanced member."""
        F = self._F
        if len(F) == 0:
            return np.empty(0, dtype=np.int64)
        return np.flatnonzero(_protected_mask(np.ascontiguousarray(F)))

    def _sort(self):
        """Each objective's order of the members and their sorted values, from now on kept
        up to date (merged on insertion, compacted on removal)."""
        order = np.empty((self.n_obj, len(self._Fb)), dtype=np.int64)
        order[:, : self._n] = np.argsort(self._F, axis=0, kind="stable").T
        vals = np.empty((self.n_obj, len(self._Fb)))
        vals[:, : self._n] = np.take_along_axis(self._F, order[:, : self._n].T, axis=0).T
        self._order, self._vals = order, vals

    def _prune(self):
        if self._order is None:
            self._sort()
        prot = _protected_mask(self._F)
        n = _prune_rounds(self._Xb, self._Fb, self._order, self._vals, prot, self._n, self.cap, _ROUND)
        self.discarded += self._n - n
        self._n = n
        self.pruned = True

    def balanced_index(self) -> int:
        """Index of the balanced member: smallest largest objective (ties: sum, then first)."""
        if len(self._F) == 0:
            raise ValueError("the archive is empty")
        return _lexmin(self._F.max(axis=1), self._F.sum(axis=1))

    def info(self) -> dict:
        """Size, cap and pruning state, for result files."""
        return {
            "size": len(self),
            "cap": self.cap,
            "offered": self.offered,
            "pruned": self.pruned,
            "discarded": self.discarded,
        }
