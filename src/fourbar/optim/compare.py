"""Comparison rules between objective vectors, NaN- and inf-safe and vectorised.

Every optimiser in :mod:`fourbar.optim` minimises. It never compares objective
values with ``<`` directly; it asks a :class:`Rule`:

``better(a, b)``
    Is ``a`` strictly better than ``b``? Used to replace the best-so-far.
``accept(a, b)``
    May ``a`` replace ``b`` in the population (greedy nest replacement)?

Four rules are provided:

``"scalar"`` (:data:`SCALAR`)
    One objective, ordinary ``<``. ``accept`` is ``<=``, as in Yang's reference
    Cuckoo Search (``if fnew <= fitness(j)``), which lets nests drift on plateaus.
``"strict-all"`` (:data:`STRICT_ALL`)
    The paper's Algorithm 2: ``a`` is better than ``b`` only when *every* objective
    of ``a`` is strictly smaller than the corresponding objective of ``b``.
    ``accept`` is the same strict rule.
``"pareto"`` (:data:`PARETO`)
    Ordinary Pareto dominance (no component larger, at least one smaller). Not the
    paper's rule; offered for comparison.
``"balanced-member"`` (:data:`BALANCED_MEMBER`)
    Smaller largest objective, ties by the smaller sum: the best-so-far is the
    archive's balanced member. NSGA-II's default (it has no best of its own).

Non-finite values
-----------------
:func:`sanitize` maps NaN to ``+inf`` and makes a row with *any* non-finite entry
entirely ``+inf`` (an infeasible design: it has no meaningful objective values).
The rules also treat NaN as ``+inf`` by themselves, and a row containing a
non-finite value can never be ``better`` than anything, so an infeasible design can
never win a comparison, whatever the rule, even on un-sanitised input.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import kernels

__all__ = [
    "Rule",
    "SCALAR",
    "STRICT_ALL",
    "PARETO",
    "BALANCED_MEMBER",
    "RULES",
    "get_rule",
    "sanitize",
    "update_best",
    "brighter_matrix",
    "rule_code",
]


def sanitize(F: ArrayLike) -> np.ndarray:
    """Return objective values with every infeasible row set to ``+inf``.

    Parameters
    ----------
    F : array_like, shape (n, m)
        Objective values; may contain NaN or ``±inf``.

    Returns
    -------
    ndarray, shape (n, m), float64
        A new array: rows that contain any NaN or ``±inf`` are all ``+inf``;
        the other rows are unchanged. (``-inf`` is treated as a failure too: no
        physical objective of this project can be ``-inf``, and letting it win
        would reward a broken evaluation.)
    """
    F = np.array(F, dtype=np.float64, copy=True)
    if F.ndim != 2:
        raise ValueError(f"objective array must be 2-D (n, m), got shape {F.shape}")
    kernels.infeasible_to_inf(F)  # one compiled pass: NumPy's isfinite/all/mask cost ~10 µs a call
    return F


def _clean(a: ArrayLike) -> np.ndarray:
    """NaN -> +inf and a row with any non-finite entry -> all +inf (no copy if clean)."""
    a = np.asarray(a, dtype=np.float64)
    fin = np.isfinite(a)
    if fin.all():
        return a
    a = a.copy()
    a[~np.all(fin, axis=-1)] = np.inf
    return a


class Rule:
    """A comparison rule between objective vectors (minimisation).

    Parameters
    ----------
    name : str
        Registry name (``"scalar"``, ``"strict-all"``, ``"pareto"``).

    Notes
    -----
    ``a`` and ``b`` broadcast against each other with shapes ``(..., m)``; the
    result has the broadcast shape without the last axis.
    """

    name = "rule"

    def better(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        """Is ``a`` strictly better than ``b``? Returns bool array, shape (...)."""
        raise NotImplementedError

    def accept(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        """May ``a`` replace ``b`` in the population? Returns bool array, shape (...)."""
        return self.better(a, b)

    def __repr__(self) -> str:
        return f"<Rule {self.name!r}>"


class _Scalar(Rule):
    name = "scalar"

    def better(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        a, b = _clean(a), _clean(b)
        if a.shape[-1] != 1 or b.shape[-1] != 1:
            raise ValueError("the scalar rule needs exactly one objective")
        # inf < inf is False, so an infeasible design never counts as better.
        return a[..., 0] < b[..., 0]

    def accept(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        a, b = _clean(a), _clean(b)
        if a.shape[-1] != 1 or b.shape[-1] != 1:
            raise ValueError("the scalar rule needs exactly one objective")
        # Yang's `<=`; an infeasible trial may replace an infeasible nest (a walk
        # inside the infeasible region), but never a feasible one.
        return a[..., 0] <= b[..., 0]


class _StrictAll(Rule):
    name = "strict-all"

    def better(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        a, b = _clean(a), _clean(b)
        m = a.shape[-1]
        if m != b.shape[-1] or not 1 <= m <= 4:
            return np.all(a < b, axis=-1)
        # the same as np.all(a < b, axis=-1), component by component: fewer and
        # smaller temporaries for the few objectives of the paper's cases
        r = a[..., 0] < b[..., 0]
        for k in range(1, m):
            r &= a[..., k] < b[..., k]
        return r


class _Pareto(Rule):
    name = "pareto"

    def better(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        a, b = _clean(a), _clean(b)
        finite = np.all(np.isfinite(a), axis=-1)
        return finite & np.all(a <= b, axis=-1) & np.any(a < b, axis=-1)


class _BalancedMember(Rule):
    name = "balanced-member"

    def better(self, a: ArrayLike, b: ArrayLike) -> np.ndarray:
        a, b = _clean(a), _clean(b)
        finite = np.all(np.isfinite(a), axis=-1)
        worst_a, worst_b = a.max(axis=-1), b.max(axis=-1)
        ties = (worst_a == worst_b) & (a.sum(axis=-1) < b.sum(axis=-1))
        return finite & ((worst_a < worst_b) | ties)


SCALAR = _Scalar()
STRICT_ALL = _StrictAll()
PARETO = _Pareto()
#: Smaller largest objective, ties by the smaller sum: the archive's balanced member.
BALANCED_MEMBER = _BalancedMember()
RULES = {r.name: r for r in (SCALAR, STRICT_ALL, PARETO, BALANCED_MEMBER)}
# the rules compiled in kernels.py, by identity: a subclass of a built-in rule is a user's rule
_CODES = {id(SCALAR): 0, id(STRICT_ALL): 1, id(PARETO): 2, id(BALANCED_MEMBER): 3}


def rule_code(rule: object, *arrays: np.ndarray) -> int:
    """The compiled rule's code for ``arrays`` (kernels.py), or ``-1`` for the NumPy path.

    -1 for a rule that is not one of the four built-in objects, and unless every array
    is a 2-D float64 array with the same number of objectives (1 for the scalar rule),
    so that the NumPy methods keep their checks and messages.
    """
    code = _CODES.get(id(rule), -1)
    if code < 0:
        return -1
    m = arrays[0].shape[-1] if arrays[0].ndim else -1
    for a in arrays:
        if not (isinstance(a, np.ndarray) and a.dtype == np.float64 and a.ndim in (1, 2) and a.shape[-1] == m):
            return -1
    return -1 if code == 0 and m != 1 else code


def get_rule(rule: str | Rule | None, n_obj: int) -> Rule:
    """Resolve a rule name or object; ``None`` picks the default for ``n_obj``.

    Parameters
    ----------
    rule : None, str or Rule
        ``None``: :data:`SCALAR` for one objective, :data:`STRICT_ALL` (the paper's
        Algorithm 2) for several.
    n_obj : int
        Number of objectives.

    Returns
    -------
    Rule
    """
    if rule is None:
        return SCALAR if n_obj == 1 else STRICT_ALL
    if isinstance(rule, Rule):
        r = rule
    else:
        try:
            r = RULES[rule]
        except KeyError:
            raise ValueError(f"unknown comparison rule {rule!r}; known: {sorted(RULES)}") from None
    if r is SCALAR and n_obj != 1:
        raise ValueError("the scalar rule needs exactly one objective")
    return r


def update_best(best_f: np.ndarray, F: ArrayLike, rule: Rule) -> int:
    """Scan candidates in row order and return the index of the new best.

    This is Algorithm 2 as a pass over the rows of the new solution matrix: a row
    replaces the best when ``rule.better(row, best)``, and later rows are compared
    with the replaced best.

    Parameters
    ----------
    best_f : ndarray, shape (m,)
        Objective values of the current best (all ``+inf`` if there is none yet).
    F : ndarray, shape (n, m)
        Objective values of the candidates, in the order they were generated.
    rule : Rule

    Returns
    -------
    int
        Row index of the new best, or ``-1`` if no row beats ``best_f``.
    """
    F = np.asarray(F, dtype=np.float64)
    code = rule_code(rule, best_f, F)
    if code >= 0 and F.ndim == 2 and best_f.ndim == 1:
        return int(kernels.update_best(code, best_f[None, :], F))
    # All rules are transitive, so only rows better than the *initial* best can be
    # in the chain; the Python loop then runs over few rows.
    wins = rule.better(F, best_f[None, :])
    if not wins.any():
        return -1
    cand = np.flatnonzero(wins)
    k = cand[0]
    for i in cand[1:]:
        if rule.better(F[i], F[k]):
            k = i
    return int(k)


def brighter_matrix(F: ArrayLike, rule: Rule, G: ArrayLike | None = None) -> np.ndarray:
    """Pairwise "brighter than" relation for the firefly move.

    Parameters
    ----------
    F : ndarray, shape (n, m)
        Objective values of the fireflies that move (row ``i``).
    rule : Rule
    G : ndarray, shape (k, m), optional
        Objective values of the attractors (column ``j``); default ``F``.

    Returns
    -------
    ndarray, shape (n, k), bool
        ``M[i, j]`` is True when attractor ``j`` is strictly better (brighter) than
        firefly ``i`` under ``rule``.
    """
    F = np.asarray(F)
    G = F if G is None else np.asarray(G)
    code = rule_code(rule, F, G)
    if code >= 0 and F.ndim == 2 and G.ndim == 2:
        return kernels.brighter(code, F, G)
    return rule.better(G[None, :, :], F[:, None, :])
