"""Numba kernels of the per-generation work of CS, FA and H-CS-FA.

A generation of 25 nests works on 25 x 16 arrays: in NumPy, each of its few dozen
array operations costs more in call overhead than in arithmetic, and together they
cost as much as the evaluations. Here every step is one compiled pass; the random
numbers are still drawn by the run's ``numpy.random.Generator`` (in the same order
as before, so a seed gives the same stream of draws), and the public functions of
``cuckoo.py``, ``firefly.py`` and ``compare.py`` call these kernels.

The comparison rules are compiled for the four built-in rules (``code`` 0 scalar,
1 strict-all, 2 pareto, 3 balanced-member, :func:`fourbar.optim.compare.rule_code`); a user's own :class:`~fourbar.optim.compare.Rule` takes the
NumPy path of its methods. As in ``compare.py``, a row with any non-finite value
counts as all ``+inf``: it is never better than anything.

Arithmetic is IEEE (no ``fastmath``): the same inputs give the same bits. Rounding
may differ from NumPy's vectorised expressions in the last place (``exp``, ``pow``,
summation order).

Each kernel is a plain function compiled by assignment (``f = _kernel(f)``) rather than
under ``@numba.njit``, so that mutation testing (``tools/mutation.sh``, docs/testing.md)
can mutate it: mutmut mutates only undecorated functions, and its mutated functions
(trampolines) cannot be compiled. Under ``FOURBAR_OPTIM_KERNELS=mutation`` (that run
only) each kernel runs as plain Python while a mutant of this module is under test (and
in mutmut's stats run, which must see the calls), and otherwise as a compiled copy of its
original code; the project itself always uses the compiled kernels.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

__all__ = [
    "to_bounds",
    "infeasible_to_inf",
    "accept_rows",
    "brighter",
    "greedy_replace",
    "move_order",
    "update_best",
    "sanitize_and_best",
    "move_count",
    "lay_eggs",
    "discover",
    "firefly_move",
    "attraction",
    "attracted_eggs",
]

_MUTATION = os.environ.get("FOURBAR_OPTIM_KERNELS") == "mutation"
_COMPILED = {"math": math, "np": np}  # the globals of the compiled copies (mutation run)


# pragma: no mutate start
# (runs at import, before mutmut activates any mutant: none of its mutants could be tested)
def _kernel(function: Callable[..., Any], **options: Any) -> Callable[..., Any]:
    """``numba.njit(cache=True, nogil=True, **options)(function)``, or the mutation run's
    dispatch between ``function`` and a compiled copy of its original (module docstring)."""
    if not _MUTATION:
        return numba.njit(cache=True, nogil=True, **options)(function)
    import inspect
    import types

    original = inspect.unwrap(function)  # mutmut's trampoline wraps the original definition
    copy = types.FunctionType(original.__code__, _COMPILED, original.__name__, original.__defaults__)
    compiled = _COMPILED[original.__name__] = numba.njit(nogil=True, **options)(copy)
    prefix = __name__ + "."

    def kernel(*args: Any) -> Any:
        mutant = os.environ.get("MUTANT_UNDER_TEST", "")
        return function(*args) if mutant == "stats" or mutant.startswith(prefix) else compiled(*args)

    kernel.__wrapped__ = function  # type: ignore[attr-defined]
    return kernel


# pragma: no mutate end


def _finite_rows(A: np.ndarray) -> np.ndarray:
    """(n,) bool: row i of A (n, m) has only finite values."""
    ok = np.ones(A.shape[0], dtype=np.bool_)
    for i in range(A.shape[0]):
        for v in A[i]:
            if not math.isfinite(v):
                ok[i] = False
                break
    return ok


_finite_rows = _kernel(_finite_rows)


def to_bounds(lower: np.ndarray, width: np.ndarray, U: np.ndarray) -> np.ndarray:
    """``lower + U * width``: U (n, d), lower and width (d,) -> (n, d), NumPy's two roundings."""
    n, d = U.shape
    out = np.empty((n, d))
    for i in range(n):
        for c in range(d):
            out[i, c] = lower[c] + U[i, c] * width[c]
    return out


to_bounds = _kernel(to_bounds)


def infeasible_to_inf(F: np.ndarray) -> None:
    """Every row of F (n, m) with a non-finite value set to all ``+inf``, in place."""
    ok = _finite_rows(F)
    for i in range(F.shape[0]):
        if not ok[i]:
            F[i, :] = np.inf


infeasible_to_inf = _kernel(infeasible_to_inf)


def _compare(code: int, A: np.ndarray, i: int, a_ok: bool, B: np.ndarray, j: int, b_ok: bool, accept: bool) -> bool:
    """``rule.better(A[i], B[j])`` (or ``rule.accept`` when ``accept``); ``*_ok``: the rows are finite."""
    if not a_ok:
        # an infeasible row is all +inf: only the scalar rule's accept (<=) lets it
        # replace another infeasible row
        return code == 0 and accept and not b_ok
    if not b_ok:
        return True
    m = A.shape[1]
    if code == 0:
        return A[i, 0] <= B[j, 0] if accept else A[i, 0] < B[j, 0]
    if code == 1:
        for c in range(m):
            if not A[i, c] < B[j, c]:
                return False
        return True
    if code == 2:
        some = False
        for c in range(m):
            if A[i, c] > B[j, c]:
                return False
            if A[i, c] < B[j, c]:
                some = True
        return some
    wa, wb, sa, sb = A[i, 0], B[j, 0], 0.0, 0.0
    for c in range(m):
        wa, wb = max(wa, A[i, c]), max(wb, B[j, c])
        sa += A[i, c]
        sb += B[j, c]
    return wa < wb or (wa == wb and sa < sb)


_compare = _kernel(_compare, inline="always")


def accept_rows(code: int, A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``accept(A[i], B[i])`` for every row: A, B (n, m) -> (n,) bool."""
    a_ok, b_ok = _finite_rows(A), _finite_rows(B)
    out = np.empty(A.shape[0], dtype=np.bool_)
    for i in range(A.shape[0]):
        out[i] = _compare(code, A, i, a_ok[i], B, i, b_ok[i], True)
    return out


accept_rows = _kernel(accept_rows)


def brighter(code: int, F: np.ndarray, G: np.ndarray) -> np.ndarray:
    """``M[i, j] = better(G[j], F[i])``: F (n, m) movers, G (k, m) attractors -> (n, k) bool."""
    n, k = F.shape[0], G.shape[0]
    f_ok, g_ok = _finite_rows(F), _finite_rows(G)
    M = np.empty((n, k), dtype=np.bool_)
    for i in range(n):
        for j in range(k):
            M[i, j] = _compare(code, G, j, g_ok[j], F, i, f_ok[i], False)
    return M


brighter = _kernel(brighter)


def greedy_replace(code: int, U: np.ndarray, F: np.ndarray, U_new: np.ndarray, F_new: np.ndarray) -> np.ndarray:
    """Rows i with ``accept(F_new[i], F[i])`` copied into U (n, d) and F (n, m) in place -> (n,) bool."""
    n = U.shape[0]
    ok = accept_rows(code, F_new, F)
    for i in range(n):
        if ok[i]:
            U[i] = U_new[i]
            F[i] = F_new[i]
    return ok


greedy_replace = _kernel(greedy_replace)


def move_order(M: np.ndarray) -> np.ndarray:
    """Rows of M (k, k') sorted by their number of True entries, ties by index (stable) -> (k,).

    A stable insertion sort (k is a population size).
    """
    k = M.shape[0]
    count = np.zeros(k, dtype=np.int64)
    for i in range(k):
        for j in range(M.shape[1]):
            count[i] += M[i, j]
    order = np.arange(k)
    for a in range(1, k):
        v = order[a]
        b = a - 1
        while b >= 0 and count[order[b]] > count[v]:
            order[b + 1] = order[b]
            b -= 1
        order[b + 1] = v
    return order


move_order = _kernel(move_order)


def update_best(code: int, best_f: np.ndarray, F: np.ndarray) -> int:
    """Algorithm 2 as a sequential pass: the row index of the new best, ``-1`` if none.

    best_f (1, m), F (n, m); row i replaces the best when ``better(F[i], best)``, and
    later rows are compared with the replaced best.
    """
    ok = _finite_rows(F)
    b_ok = _finite_rows(best_f)[0]
    k = -1
    for i in range(F.shape[0]):
        if k < 0:
            if _compare(code, F, i, ok[i], best_f, 0, b_ok, False):
                k = i
        elif _compare(code, F, i, ok[i], F, k, ok[k], False):
            k = i
    return k


update_best = _kernel(update_best)


def sanitize_and_best(code: int, best_f: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, int]:
    """``sanitize(F)`` (a new array, infeasible rows all ``+inf``) and :func:`update_best` of it.

    best_f (1, m), F (n, m) -> ((n, m), the row index of the new best or ``-1``): the
    driver's work after every evaluator call, in one compiled call.
    """
    G = np.empty(F.shape)
    for i in range(F.shape[0]):
        for c in range(F.shape[1]):
            G[i, c] = F[i, c]
    infeasible_to_inf(G)
    return G, update_best(code, best_f, G)


sanitize_and_best = _kernel(sanitize_and_best)


def _clip01(x: float) -> float:
    # as np.clip: NaN stays NaN (an infeasible design, never a corner of the cube)
    if x < 0.0:
        return 0.0
    if x > 1.0:
        return 1.0
    return x


_clip01 = _kernel(_clip01)


def lay_eggs(
    U: np.ndarray,
    best: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    z: np.ndarray,
    sigma: float,
    beta: float,
    step_scale: float,
) -> np.ndarray:
    """Lévy-flight eggs ``clip(U + step_scale * L * (U - best) * z)``, ``L = sigma a / |b|^(1/beta)``.

    U, a, b, z (n, d) (a, b, z standard normal draws), best (d,) -> (n, d).
    """
    n, d = U.shape
    out = np.empty((n, d))
    p = 1.0 / beta
    for i in range(n):
        for c in range(d):
            L = (a[i, c] * sigma) / abs(b[i, c]) ** p
            step = step_scale * L * (U[i, c] - best[c])
            out[i, c] = _clip01(U[i, c] + step * z[i, c])
    return out


lay_eggs = _kernel(lay_eggs)


def discover(U: np.ndarray, keep_draw: np.ndarray, pa: float, r: float, p1: np.ndarray, p2: np.ndarray) -> np.ndarray:
    """Biased walk ``clip(U + r (U[p1] - U[p2]) * (keep_draw > pa))``.

    U, keep_draw (n, d) (uniform draws), r a uniform draw, p1, p2 (n,) permutations -> (n, d).
    """
    n, d = U.shape
    out = np.empty((n, d))
    for i in range(n):
        for c in range(d):
            step = r * (U[p1[i], c] - U[p2[i], c])
            out[i, c] = _clip01(U[i, c] + step * (1.0 if keep_draw[i, c] > pa else 0.0))
    return out


discover = _kernel(discover)


def move_count(M: np.ndarray, walk_unattracted: bool) -> int:
    """Moves of a firefly step: True entries of M (n, k), plus the rows without one if they walk."""
    count = 0
    for i in range(M.shape[0]):
        row = 0
        for j in range(M.shape[1]):
            row += M[i, j]
        count += row if row or not walk_unattracted else 1
    return count


move_count = _kernel(move_count)


def firefly_move(
    U: np.ndarray,
    A: np.ndarray,
    M: np.ndarray,
    noise: np.ndarray,
    alpha: float,
    beta0: float,
    beta_min: float,
    gamma: float,
    order: np.ndarray,
    walk_unattracted: bool,
    dense: bool,
) -> np.ndarray:
    """Yang's sequential firefly move of every mover (see :func:`fourbar.optim.firefly_move`).

    U (n, d) movers, A (k, d) attractors, M (n, k) bool, order (t,) int -> (n, d),
    clipped to the unit cube. ``noise`` (R, d) uniform draws: with ``dense``, row
    ``i k + j`` is the move of i toward j (and ``i k + i`` its walk: the (n, k, d)
    array reshaped); otherwise the rows are taken in the order of the moves (movers
    by index, each one's attractors in ``order``, then its walk), R = :func:`move_count`.
    """
    n, d = U.shape
    k = A.shape[0]
    out = np.empty((n, d))
    e = np.empty(d)
    row = 0
    for i in range(n):
        e[:] = U[i]
        moved = False
        for t in range(order.shape[0]):
            j = order[t]
            if not M[i, j]:
                continue
            moved = True
            r2 = 0.0
            for c in range(d):
                diff = A[j, c] - e[c]
                r2 += diff * diff
            beta = (beta0 - beta_min) * math.exp(-gamma * r2) + beta_min
            q = i * k + j if dense else row
            row += 1
            for c in range(d):
                e[c] = e[c] + (beta * (A[j, c] - e[c]) + alpha * (noise[q, c] - 0.5))
        if not moved and walk_unattracted:
            q = i * k + i if dense else row
            row += 1
            for c in range(d):
                e[c] += alpha * (noise[q, c] - 0.5)
        for c in range(d):
            out[i, c] = _clip01(e[c])
    return out


firefly_move = _kernel(firefly_move)


def attraction(code: int, F: np.ndarray, walk_unattracted: bool) -> tuple[np.ndarray, np.ndarray, int]:
    """The FA bookkeeping of a generation from the population's values F (n, m), in one call.

    Returns ``M = brighter(code, F, F)`` (n, n) bool, ``move_order(M)`` (n,) int and
    ``move_count(M, walk_unattracted)``, the rows of uniforms the moves draw.
    """
    M = brighter(code, F, F)
    return M, move_order(M), move_count(M, walk_unattracted)


attraction = _kernel(attraction)


def attracted_eggs(
    U: np.ndarray,
    best: np.ndarray,
    a: np.ndarray,
    b: np.ndarray,
    z: np.ndarray,
    sigma: float,
    beta: float,
    step_scale: float,
    M: np.ndarray,
    order: np.ndarray,
    noise: np.ndarray,
    alpha: float,
    beta0: float,
    beta_min: float,
    gamma: float,
) -> np.ndarray:
    """H-CS-FA's eggs: :func:`lay_eggs`, then :func:`firefly_move` of them toward the nests U, in one call.

    U, a, b, z (n, d), best (d,), M (n, n) bool, order (n,) int, noise (R, d) uniform
    draws in the order of the moves (the unattracted walk): -> (n, d), in the unit cube.
    """
    eggs = lay_eggs(U, best, a, b, z, sigma, beta, step_scale)
    return firefly_move(eggs, U, M, noise, alpha, beta0, beta_min, gamma, order, True, False)


attracted_eggs = _kernel(attracted_eggs)
