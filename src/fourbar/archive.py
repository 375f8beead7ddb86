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
"""
from __future__ import annotations

import numba
import numpy as np

__all__ = ["ParetoArchive", "DEFAULT_CAP", "nondominated_mask", "crowding_distance"]

#: Default bound on the number of members. At 25 025 evaluations the exact archives
#: of this project's runs held up to ~8000 members in 8-9 objectives; 2000 keeps a
#: result.json under ~2.5 MB and cost < 0.1 % of hypervolume in those runs.
DEFAULT_CAP = 2000
_CHUNK = 256  # rows compared at once: memory O(_CHUNK * max(_CHUNK, size) * m)
_ROUND = 50  # pruning removes at most 1/_ROUND of the archive between crowding updates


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

    Each objective is scaled by its range over the rows (a zero range counts as 1).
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
    return cd.sum(axis=1)


@numba.njit(cache=True, nogil=True)
def _compare(A, B, covered, beaten):  # pragma: no cover - compiled
    """covered[i]: some A row <= B[i] everywhere; beaten[a]: some B row dominates A[a].

    One pass with early exit. A B row that is covered never dominates a member of a
    mutually non-dominated A (it would make that member dominated by another), so
    the two answers can be gathered together.
    """
    k, m = A.shape
    for i in range(B.shape[0]):
        for a in range(k):
            le = True
            ge = True
            for j in range(m):
                x = A[a, j]
                y = B[i, j]
                if x > y:
                    le = False
                elif x < y:
                    ge = False
                if not (le or ge):
                    break
            if le:
                covered[i] = True
            elif ge:
                beaten[a] = True


def _lexmin(primary, secondary):
    """Index of the smallest ``primary``, ties by ``secondary``, then the first."""
    return int(np.lexsort((np.arange(len(primary)), secondary, primary))[0])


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
        self._X = np.empty((0, self.n_var))
        self._F = np.empty((0, self.n_obj))
        self.offered = 0
        self.pruned = False
        self.discarded = 0

    def __len__(self):
        return len(self._F)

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
        X, F = X[ok], F[ok]
        added = 0
        for s in range(0, len(F), _CHUNK):
            added += self._add_chunk(X[s:s + _CHUNK], F[s:s + _CHUNK])
        return added

    def _add_chunk(self, X, F) -> int:
        if len(F) == 0:
            return 0
        keep = nondominated_mask(F)
        X, F = X[keep], F[keep]
        A = self._F
        if len(A):
            # a new row dominated by or equal to a member is not added, and a
            # member dominated by a new row leaves
            covered = np.zeros(len(F), dtype=np.bool_)
            beaten = np.zeros(len(A), dtype=np.bool_)
            _compare(np.ascontiguousarray(A), np.ascontiguousarray(F), covered, beaten)
            X, F = X[~covered], F[~covered]
            if len(F) == 0:
                return 0
            if beaten.any():
                self._X, self._F = self._X[~beaten], self._F[~beaten]
        self._X = np.vstack([self._X, X])
        self._F = np.vstack([self._F, F])
        if self.cap is not None and len(self._F) > self.cap:
            self._prune()
        return len(F)

    def protected(self):
        """Indices never pruned: the minimum of each objective and the balanced member."""
        F = self._F
        if len(F) == 0:
            return np.empty(0, dtype=np.int64)
        s = F.sum(axis=1)
        idx = {_lexmin(F[:, j], s) for j in range(self.n_obj)}
        idx.add(_lexmin(F.max(axis=1), s))
        return np.array(sorted(idx), dtype=np.int64)

    def _prune(self):
        prot = np.zeros(len(self._F), dtype=bool)
        prot[self.protected()] = True
        while len(self._F) > self.cap:
            excess = min(len(self._F) - self.cap, max(1, len(self._F) // _ROUND))
            cd = crowding_distance(self._F)
            # unprotected first, smallest distance first; ties: the most recently added first
            order = np.lexsort((-np.arange(len(cd)), cd, prot))
            keep = np.ones(len(cd), dtype=bool)
            keep[order[:excess]] = False
            self._X, self._F, prot = self._X[keep], self._F[keep], prot[keep]
            self.discarded += excess
        self.pruned = True

    def balanced_index(self) -> int:
        """Index of the balanced member: smallest largest objective (ties: sum, then first)."""
        if len(self._F) == 0:
            raise ValueError("the archive is empty")
        return _lexmin(self._F.max(axis=1), self._F.sum(axis=1))

    def info(self) -> dict:
        """Size, cap and pruning state, for result files."""
        return {"size": len(self), "cap": self.cap, "offered": self.offered,
                "pruned": self.pruned, "discarded": self.discarded}
