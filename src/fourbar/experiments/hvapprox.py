"""moocore's ``"Rphi-FWE+"`` hypervolume approximation, recomputed with a vectorised kernel.

:func:`moocore.hv_approx` (``method="Rphi-FWE+"``, López-Ibáñez 2026) approximates the
hypervolume of points ``P`` (k, m) against ``r`` (minimisation) by

    HV ~ c_m * mean over directions w of s(w)^m,   s(w) = max_p min_j (r_j - p_j) / w_j,

with ``c_m = S_{m-1} / (m 2^m)`` (``S_{m-1} = 2 pi^(m/2) / Gamma(m/2)``, the area of
the unit sphere in R^m) and ``n`` fixed directions on the positive orthant of the
sphere: the ``R_phi`` low-discrepancy sequence (Roberts 2018) from 0.5, mapped by
the modified Fang-Wang map. moocore recomputes the directions on every call and
visits every point for every direction. Here the directions are computed once per
process and ``m`` and cached (:func:`directions`), and for each direction only the
points that can raise s(w) are visited: with k1 the direction's largest component,
min_j (r_j - p_j) / w_j <= (r_k1 - p_k1) / w_k1, so once some point reached s, the
points with (r_k1 - p_k1) / w_k1 <= s cannot raise it; sorted by r_k1 - p_k1 they
are a suffix, cut off by a binary search (:func:`_smax_sorted`), and the others are
visited in passes of packed vector products. About a tenth of a 2000-point archive
is visited per direction; 4-9x less CPU than moocore on the study's archives
(``tools/bench_hypervolume.py``).

Same arithmetic as moocore 0.3.2's C source (``libmoocore/hvapprox.c``): the
sequence's recurrence in long double (x87 80-bit, NumPy's ``longdouble`` here), the
map in double with the C library's ``pow``, ``sin``, ``cos``; ``s(w)`` as the max of
mins of the products ``(r_j - p_j) * (1 / w_j)`` (a max and a min are exact, so the
order of the points does not matter); ``s^m`` by the same multiplications as its
``pow_uint``; the directions' sum in their order in double; ``c_m`` times the mean
in long double. So the value is moocore's bit for bit (checked on many fronts by
``tests/test_hvapprox.py``) while this module's constants (:func:`_recip_phi`,
:func:`_sphere_constant`) are derived here from their definitions, not copied.

The first ``n`` directions of a longer set are the set of ``n`` directions (the
sequence does not depend on its length), so 2^13 directions are a prefix of 2^16.
"""

from __future__ import annotations

import math
import threading
from fractions import Fraction

import numba
import numpy as np

__all__ = [
    "AVAILABLE",
    "MAX_OBJECTIVES",
    "MAX_SAMPLES",
    "samples_count",
    "directions",
    "hv_rphi",
    "smax",
    "hv_from_smax",
    "outward",
]

#: NumPy's long double is the x87 80-bit format of moocore's C on x86-64 Linux and macOS
#: (elsewhere :func:`fourbar.experiments.quality.hypervolume` calls moocore itself).
AVAILABLE = np.finfo(np.longdouble).nmant == 63
#: Largest number of objectives (the powers of :func:`_pow_sum`).
MAX_OBJECTIVES = 16
#: Most directions: moocore's ``nsamples`` is a C ``int``.
MAX_SAMPLES = 2**31 - 1

_LOCK = threading.Lock()
_CACHE: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # m -> (W (m, n) reciprocals, last u (m-1,))
# pi to 50 digits (more than the 64-bit significand of a long double needs)
_PI = Fraction(31415926535897932384626433832795028841971693993751, 10**49)


def _to_longdouble(x: Fraction) -> np.longdouble:
    """The long double nearest ``x`` > 0 (64-bit significand, ties to even)."""
    if not AVAILABLE:
        raise RuntimeError("numpy.longdouble is not the x87 80-bit format that moocore's C uses here")
    e = x.numerator.bit_length() - x.denominator.bit_length()
    if Fraction(2) ** e > x:
        e -= 1
    # x = M * 2^(e - 63), M in [2^63, 2^64)
    scaled = x / Fraction(2) ** (e - 63)
    M, rem = divmod(scaled.numerator, scaled.denominator)
    twice = 2 * rem
    if twice > scaled.denominator or (twice == scaled.denominator and M & 1):
        M += 1
    hi, lo = M >> 32, M & 0xFFFFFFFF
    return np.ldexp(np.longdouble(hi) * np.longdouble(2**32) + np.longdouble(lo), e - 63)


def _recip_phi(d: int) -> np.longdouble:
    """1 / phi_d, phi_d the positive root of x^(d+1) = x + 1 (Roberts' R_d sequence):
    the root y in (0, 1) of y^(d+1) + y^d = 1, by bisection to 2^-100."""
    lo, hi = Fraction(0), Fraction(1)
    for _ in range(100):
        mid = (lo + hi) / 2
        if mid ** (d + 1) + mid**d < 1:
            lo = mid
        else:
            hi = mid
    return _to_longdouble((lo + hi) / 2)


def _sphere_constant(m: int) -> np.longdouble:
    """c_m = S_{m-1} / (m 2^m), S_{m-1} = 2 pi^(m/2) / Gamma(m/2), as a long double.

    pi^(m/2) / Gamma(m/2) = pi^h / (h-1)! for m = 2h, and pi^h 4^h h! / (2h)! for
    m = 2h + 1 (Gamma(h + 1/2) = (2h)! sqrt(pi) / (4^h h!))."""
    h = m // 2
    if m % 2 == 0:
        ratio = _PI**h / math.factorial(h - 1)
    else:
        ratio = _PI**h * 4**h * math.factorial(h) / math.factorial(2 * h)
    return _to_longdouble(2 * ratio / (m * 2**m))


def _rphi_sequence(m: int, n: int, u: np.ndarray | None) -> tuple[np.ndarray, np.ndarray]:
    """The next ``n`` points (n, m-1) of the R_phi sequence after ``u`` (the seed 0.5 if
    None), moocore's recurrence u <- double(frac(u + alpha)) in long double, and the last."""
    d = m - 1
    r = _recip_phi(d)
    alpha = np.empty(d, dtype=np.longdouble)
    alpha[0] = r
    for k in range(1, d):
        alpha[k] = alpha[k - 1] * r  # moocore's product, not a power
    cur = np.full(d, 0.5) if u is None else u.copy()
    out = np.empty((n, d))
    s = np.empty(d, dtype=np.longdouble)
    t = np.empty(d, dtype=np.longdouble)
    for j in range(n):  # sequential: each step rounds to double
        np.add(cur, alpha, out=s)
        np.trunc(s, out=t)
        np.subtract(s, t, out=s)
        cur = s.astype(np.float64)
        out[j] = cur
    return out, cur


@numba.njit(cache=True, nogil=True)
def _fang_wang_plus(U, W):  # pragma: no cover - compiled
    """Reciprocal direction components W (m, n) of the sequence points U (n, m-1):
    moocore's fang_wang_efficient_mapping_plus, then 1 / w_j."""
    n = U.shape[0]
    dim = W.shape[0]
    w = np.empty(dim)
    half_pi = 1.57079632679489661923
    for j in range(n):
        u = U[j]
        product = 1.0
        for i in range(dim // 2 - 1):
            l = dim - 2 * i - 2  # noqa: E741 - moocore's name
            tmp = math.pow(u[l - 1], 1.0 / l)
            dl = math.sqrt(1.0 - tmp * tmp) * product
            product *= tmp
            a = half_pi * u[l]
            w[2 * i] = dl * math.sin(a)
            w[2 * i + 1] = dl * math.cos(a)
        if dim % 2 == 0:
            a = half_pi * u[0]
        else:
            w[dim - 3] = product * u[0]
            product *= math.sqrt(1 - u[0] * u[0])
            a = half_pi * u[1]
        w[dim - 2] = product * math.sin(a)
        w[dim - 1] = product * math.cos(a)
        for k in range(dim):
            W[k, j] = 1.0 / w[k]


def directions(m: int, n: int) -> np.ndarray:
    """Reciprocal components 1 / w_j of the first ``n`` Rphi-FWE+ directions in ``m``
    objectives: shape (m, n), read-only, cached per process (extended when a longer
    set is asked for; the first ``n`` of it are the same)."""
    m, n = int(m), int(n)
    if m < 2 or n < 1:
        raise ValueError(f"directions need m >= 2 and n >= 1, got m = {m}, n = {n}")
    with _LOCK:
        W, last = _CACHE.get(m, (np.empty((m, 0)), None))
        if W.shape[1] < n:
            U, last = _rphi_sequence(m, n - W.shape[1], last)
            more = np.empty((m, len(U)))
            _fang_wang_plus(U, more)
            W = np.ascontiguousarray(np.concatenate([W, more], axis=1))
            W.setflags(write=False)
            _CACHE[m] = (W, last)
    return W[:, :n]


@numba.njit(cache=True, nogil=True, inline="always")
def _mins_max(C, w, a, b, seg, best, at):  # pragma: no cover - compiled
    """(max(best, max over t in [a, b) of min_k C[k, t] * w[k]), the t of it or ``at`` if
    none is larger than ``best``); C (m, n) by column.

    Packed: each component's products over the points [a, b) in one vectorised
    loop (no branch, no reduction), then the max over them (exact in any order)."""
    m = C.shape[0]
    n = b - a
    sg = seg[:n]
    row = C[0, a:b]
    w0 = w[0]
    for t in range(n):
        sg[t] = row[t] * w0
    for k in range(1, m):
        wk = w[k]
        row = C[k, a:b]
        for t in range(n):
            x = row[t] * wk
            sg[t] = x if x < sg[t] else sg[t]
    for t in range(n):
        if sg[t] > best:
            best = sg[t]
            at = a + t
    return best, at


@numba.njit(cache=True, nogil=True, inline="always")
def _cut(c1, w1, best, lo, hi):  # pragma: no cover - compiled
    """The first t in [lo, hi) with c1[t] * w1 <= best (c1 descending), hi if none."""
    while lo < hi:
        mid = (lo + hi) // 2
        if c1[mid] * w1 <= best:
            hi = mid
        else:
            lo = mid + 1
    return lo


_HEAD, _CHUNK = 32, 128  # points of the first pass, then of each further pass (tools/bench_hypervolume.py)


@numba.njit(cache=True, nogil=True)
def _smax_sorted(DT, OT, Wr, k1s, dirs, lo, s, arg, seg):  # pragma: no cover - compiled
    """s[j - lo] = max(s[j - lo], max over the points of min_k p_k * Wr[j, k]) for j in
    ``dirs``, and arg[j - lo] = the point (row of D) of it where it grew.

    ``DT`` (m, m, n): for each component c, the points' columns (m, n) with the points
    sorted by p_c, largest first; ``OT[c]`` (n,): their rows. For a direction, k1 =
    ``k1s[j]`` is its largest component (smallest reciprocal): a point p has
    min_k p_k Wr[j, k] <= p_k1 Wr[j, k1], so only the points with p_k1 Wr[j, k1] >
    (the best so far) can raise it, and they are a prefix of the order by p_k1. The
    prefix is visited in passes of packed products; after each pass the best is
    larger and the prefix is cut again (a binary search). The points skipped cannot
    change the max, so it is the brute-force max bit for bit."""
    n = DT.shape[2]
    for jj in range(dirs.shape[0]):
        j = dirs[jj]
        w = Wr[j]
        k1 = k1s[j]
        w1 = w[k1]
        C = DT[k1]
        c1 = C[k1]
        best = s[j - lo]
        at = -1
        end = _cut(c1, w1, best, 0, n)
        a = 0
        size = _HEAD
        while a < end:
            b = min(end, a + size)
            best, at = _mins_max(C, w, a, b, seg, best, at)
            a = b
            end = _cut(c1, w1, best, a, end)
            size = _CHUNK
        s[j - lo] = best
        if at >= 0:
            arg[j - lo] = OT[k1, at]


def outward(P, ref) -> np.ndarray:
    """``r - p`` of the rows of ``P`` (k, m) that lie strictly inside the box (all
    ``r_j - p_j > 0``), shape (k', m); rows with a non-finite value are dropped."""
    P = np.asarray(P, dtype=np.float64)
    D = np.asarray(ref, dtype=np.float64) - P
    keep = np.all(D > 0, axis=1) & np.all(np.isfinite(D), axis=1)
    return D[keep]


def smax(
    D: np.ndarray,
    lo: int,
    hi: int,
    s: np.ndarray | None = None,
    *,
    arg: np.ndarray | None = None,
    only: np.ndarray | None = None,
) -> np.ndarray:
    """s(w) = max over the rows p of ``D`` (k, m) (``r - p``, all > 0) of min_j p_j / w_j
    for the directions ``lo .. hi-1`` of :func:`directions`; shape (hi - lo,).

    With ``s`` (hi - lo,): start from it (a lower bound, e.g. the values over fewer
    points), and update it in place: the result is max(s, the points' values). With
    ``arg`` (hi - lo,) int: set to the row of ``D`` where a value grew (left alone
    elsewhere). With ``only``: just those directions (indices in lo .. hi-1)."""
    D = np.asarray(D, dtype=np.float64)
    k, m = D.shape
    if s is None:
        s = np.zeros(hi - lo)
    if arg is None:
        arg = np.empty(hi - lo, dtype=np.int64)
    if k == 0 or hi <= lo:
        return s
    Wr, k1s, by_k1 = _row_directions(m, hi)
    if only is None:
        dirs = by_k1[(by_k1 >= lo) & (by_k1 < hi)]
    else:
        dirs = np.asarray(only, dtype=np.int64)
        dirs = dirs[np.argsort(k1s[dirs], kind="stable")]
    order = np.argsort(-D, axis=0, kind="stable")  # (k, m): the rows by each component, largest first
    OT = np.ascontiguousarray(order.T)
    DT = np.ascontiguousarray(D[OT].transpose(0, 2, 1))  # (m, m, k)
    _smax_sorted(DT, OT, Wr, k1s, dirs, lo, s, arg, np.empty(k))
    return s


def _row_directions(m: int, n: int):
    """(Wr (N, m), k1 (N,), the directions grouped by k1) for N >= n directions, cached."""
    with _LOCK:
        cached = _ROWS.get(m)
    if cached is None or cached[0].shape[0] < n:
        W = directions(m, n)
        Wr = np.ascontiguousarray(W.T)
        k1s = np.argmin(Wr, axis=1)
        by_k1 = np.argsort(k1s, kind="stable")  # a component's points stay hot in cache
        cached = (Wr, k1s, by_k1)
        with _LOCK:
            _ROWS[m] = cached
    return cached


_ROWS: dict[int, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


@numba.njit(cache=True, nogil=True)
def _pow_sum(s, m):  # pragma: no cover - compiled
    """sum over j, in order, of s[j]^m with moocore's pow_uint multiplications (m <= 16)."""
    total = 0.0
    for j in range(s.shape[0]):
        b = s[j]
        if m == 2:
            p = b * b
        elif m == 3:
            p = b * b * b
        elif m == 4:
            b2 = b * b
            p = b2 * b2
        elif m == 5:
            b2 = b * b
            p = b2 * b2 * b
        elif m == 6:
            b2 = b * b
            p = b2 * b2 * b2
        elif m == 7:
            b2 = b * b
            p = b2 * b2 * b2 * b
        elif m == 8:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4
        elif m == 9:
            b3 = b * b * b
            p = b3 * b3 * b3
        elif m == 10:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4 * b2
        elif m == 11:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4 * b2 * b
        elif m == 12:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4 * b4
        elif m == 13:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4 * b4 * b
        elif m == 14:
            b2 = b * b
            b4 = b2 * b2
            p = b4 * b4 * b4 * b2
        elif m == 15:
            b2 = b * b
            b5 = b2 * b2 * b
            p = b5 * b5 * b5
        else:
            b2 = b * b
            b4 = b2 * b2
            b8 = b4 * b4
            p = b8 * b8
        total += p
    return total


def hv_from_smax(s: np.ndarray, m: int) -> float:
    """The approximation from the directions' s(w) (n,): c_m times the mean of s^m, as moocore
    (sum in double, the mean and c_m in long double, rounded to double)."""
    n = len(s)
    if not 2 <= int(m) <= MAX_OBJECTIVES or n == 0:
        raise ValueError(f"hv_from_smax needs 2 <= m <= {MAX_OBJECTIVES} and n >= 1, got m = {m}, n = {n}")
    total = np.longdouble(_pow_sum(np.ascontiguousarray(s, dtype=np.float64), int(m)))
    return float(_sphere_constant(int(m)) * (total / np.longdouble(n)))


def samples_count(nsamples, name: str = "nsamples") -> int:
    """``nsamples`` as an ``int``, refused (ValueError naming ``name``) unless it is an
    integer in [1, :data:`MAX_SAMPLES`]."""
    n = int(nsamples)
    if n != nsamples or not 1 <= n <= MAX_SAMPLES:
        raise ValueError(f"{name} must be an integer in [1, 2^31), got {nsamples!r}")
    return n


def hv_rphi(P, ref, nsamples: int) -> float:
    """moocore.hv_approx(P, ref=ref, nsamples=nsamples, method="Rphi-FWE+"), minimisation.

    ``P`` (k, m), ``ref`` (m,) or a scalar; rows outside the box (any p_j >= r_j) or
    non-finite add nothing; 0.0 when none is inside. 2 <= m <= :data:`MAX_OBJECTIVES`.
    """
    P = np.asarray(P, dtype=np.float64)
    if P.ndim != 2:
        raise ValueError(f"P must be 2-D (k, m), got shape {P.shape}")
    m = P.shape[1]
    if not 2 <= m <= MAX_OBJECTIVES:
        raise ValueError(f"hv_rphi needs 2 <= m <= {MAX_OBJECTIVES} objectives, got {m}")
    ref = np.broadcast_to(np.asarray(ref, dtype=np.float64), (m,))
    n = samples_count(nsamples)
    D = outward(P, ref)
    if len(D) == 0:
        return 0.0
    return hv_from_smax(smax(D, 0, n), m)
