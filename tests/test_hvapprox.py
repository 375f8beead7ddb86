"""fourbar.experiments.hvapprox: moocore's Rphi-FWE+ hypervolume recomputed, against moocore itself.

moocore.hv_approx (its C code) is an independent implementation of the same method:
the values must be the same double. The exact hypervolume (moocore.hypervolume) bounds
the method's error on small fronts; the constants are checked against their definitions.
"""

import math

import numpy as np
import pytest

from fourbar.experiments import hvapprox

moocore = pytest.importorskip("moocore")


def moocore_value(P, ref, n):
    P = np.asarray(P, dtype=np.float64)
    inside = P[np.all(np.isfinite(P), axis=1) & np.all(P < ref, axis=1)]
    if len(inside) == 0:
        return 0.0
    return moocore.hv_approx(inside, ref=ref, nsamples=n, method="Rphi-FWE+")


def front(rng, k, m, spread=0.6):
    """k points near the positive orthant of a sphere (mostly mutually non-dominated), in (0.5, 1.1+)."""
    v = np.abs(rng.standard_normal((k, m)))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return 0.5 + spread * v * (1 + 0.05 * rng.random((k, 1)))


@pytest.mark.parametrize("m", [2, 3, 5, 6, 8, 9, 12, 16])
def test_same_double_as_moocore_on_random_fronts(m):
    rng = np.random.default_rng(m)
    ref = np.full(m, 1.1)
    for k, n in [(1, 1), (3, 7), (40, 1000), (300, 2**13), (400, 2**16)]:
        for P in (front(rng, k, m), rng.random((k, m)) * 1.2):  # spherical, and uniform with dominated rows
            assert hvapprox.hv_rphi(P, ref, n) == moocore_value(P, ref, n), (m, k, n)


def test_same_double_as_moocore_on_run_archives():
    # Case 1-2 archives of real runs (8 and 9 objectives, pruned to 120 members)
    from fourbar.experiments.run import run_optimization
    from fourbar.mechanism import builtin

    for case, alg in ((1, "fa"), (2, "hcsfa")):
        r = run_optimization(builtin("b1"), case, alg, 3, evaluations=1500, archive_cap=120)
        names = r["objective_names"]
        F = np.array([[a["objectives"][n] for n in names] for a in r["archive"]])
        V = F / np.array([r["original_objectives"][n] for n in names])
        assert len(V) == 120 and r["archive_info"]["pruned"]
        ref = np.full(len(names), 1.1)
        for n in (2**13, 2**16):
            assert hvapprox.hv_rphi(V, ref, n) == moocore_value(V, ref, n)
        assert r["hypervolume"] == moocore_value(V, ref, 2**16)  # the run's reported value


def test_duplicates_ties_boundary_and_non_finite_rows():
    rng = np.random.default_rng(5)
    m, ref, n = 8, np.full(8, 1.1), 2**13
    P = front(rng, 200, m)
    P[10] = P[11]  # a duplicate
    P[20, 3] = P[21, 3]  # a tie in one objective
    P[30, 0] = 1.1  # on the box's face: outside
    base = hvapprox.hv_rphi(P, ref, n)
    assert base == moocore_value(P, ref, n)
    bad = np.vstack([P, [[np.inf] * m], [[np.nan] + [0.5] * (m - 1)], [[-np.inf] + [0.5] * (m - 1)]])
    assert hvapprox.hv_rphi(bad, ref, n) == base  # non-finite rows add nothing
    assert hvapprox.hv_rphi(P[::-1], ref, n) == base  # the order of the points does not matter
    assert hvapprox.hv_rphi(np.empty((0, m)), ref, n) == 0.0
    assert hvapprox.hv_rphi(np.full((3, m), 1.2), ref, n) == 0.0


def test_within_the_methods_error_of_the_exact_hypervolume():
    # moocore's exact algorithm on small fronts in 5 and 6 objectives; the method's error
    # with 2^16 directions is well below 1 % there (its authors' and our measurements)
    rng = np.random.default_rng(2)
    for m in (5, 6):
        ref = np.full(m, 1.1)
        for k in (1, 5, 30, 120):
            P = front(rng, k, m)
            exact = moocore.hypervolume(P, ref=ref)
            assert hvapprox.hv_rphi(P, ref, 2**16) == pytest.approx(exact, rel=5e-3)


def test_one_point_is_its_box():
    # one point p: the dominated region is the box prod (r_j - p_j)
    for m in (5, 8, 9):
        p = np.linspace(0.2, 0.9, m)
        box = float(np.prod(1.1 - p))
        assert hvapprox.hv_rphi(p[None, :], np.full(m, 1.1), 2**16) == pytest.approx(box, rel=5e-3)


def test_directions_are_unit_vectors_of_the_positive_orthant_and_a_prefix():
    for m in (2, 5, 8, 9):
        W = hvapprox.directions(m, 2**13)
        w = 1.0 / W
        assert W.shape == (m, 2**13) and np.all(np.isfinite(W)) and np.all(w > 0)
        np.testing.assert_allclose(np.linalg.norm(w, axis=0), 1.0, rtol=1e-13)
        longer = hvapprox.directions(m, 2**16)
        assert np.array_equal(longer[:, : 2**13], W)  # the first n of a longer set are the n-set
    with pytest.raises(ValueError):
        hvapprox.directions(1, 10)
    with pytest.raises(ValueError, match="read-only"):  # the cache is shared: no caller may write it
        W[0, 0] = 1.0


def test_without_x87_long_double_moocore_computes_it(monkeypatch):
    # where NumPy's long double is not x87's, the constants cannot be those of moocore's C:
    # refused with the reason, and quality.hypervolume calls moocore itself
    from fractions import Fraction

    from fourbar.experiments.quality import hypervolume

    rng = np.random.default_rng(5)
    P = front(rng, 30, 6, spread=0.55)
    monkeypatch.setattr(hvapprox, "AVAILABLE", False)
    with pytest.raises(
        RuntimeError, match="^numpy.longdouble is not the x87 80-bit format that moocore's C uses here$"
    ):
        hvapprox._to_longdouble(Fraction(1, 3))
    assert hypervolume(P, samples=3000) == moocore.hv_approx(P, ref=np.full(6, 1.1), nsamples=3000, method="Rphi-FWE+")


def test_constants_against_their_definitions():
    for d in range(1, 16):
        y = float(hvapprox._recip_phi(d))
        assert abs(y ** (d + 1) + y**d - 1) < 1e-15  # 1/phi_d: phi_d^(d+1) = phi_d + 1
    for m in range(2, 17):
        want = 2 * math.pi ** (m / 2) / math.gamma(m / 2) / (m * 2**m)  # S_{m-1} / (m 2^m)
        assert float(hvapprox._sphere_constant(m)) == pytest.approx(want, rel=1e-14)


def test_nearest_long_double_of_a_fraction_is_glibcs():
    # _to_longdouble rounds an exact fraction to the nearest long double, ties to even; the
    # C library's strtold (NumPy's longdouble from a string) does the same from a decimal
    # string, exact here for the dyadic fractions (the ties) and 120 digits for the others
    from decimal import Decimal, localcontext
    from fractions import Fraction

    def strtold(x):
        with localcontext() as ctx:
            ctx.prec = 120
            return np.longdouble(str(Decimal(x.numerator) / Decimal(x.denominator)))

    one = Fraction(1)
    cases = [
        one,
        Fraction(1, 3),
        Fraction(2, 3),
        Fraction(1, 10),
        Fraction(7, 5),
        Fraction(355, 113),
        Fraction(10**20, 7),
        Fraction(1, 7 * 10**20),
        Fraction(2**70),
        Fraction(1, 2**40),
        one + Fraction(1, 2**64),  # halfway between 1 and its successor: to even, 1
        one + Fraction(3, 2**64),  # halfway, odd below: up
        one + Fraction(5, 2**65),  # just above a quarter-way: down
        one + Fraction(2**64 - 1, 2**128),
    ]  # just below halfway: down
    cases += [Fraction(int(a), int(b)) for a, b in np.random.default_rng(8).integers(1, 10**15, (40, 2))]
    for x in cases:
        got = hvapprox._to_longdouble(x)
        assert got == strtold(x), x
    assert hvapprox._to_longdouble(one + Fraction(1, 2**64)) == 1
    assert hvapprox._to_longdouble(one + Fraction(3, 2**64)) == 1 + np.ldexp(np.longdouble(1), -62)


def test_smax_writes_only_its_directions():
    # with a longer cache of directions, direction hi is not part of lo .. hi-1
    rng = np.random.default_rng(12)
    m, n = 6, 3000
    hvapprox.directions(m, 2 * n)
    D = hvapprox.outward(front(rng, 50, m), np.full(m, 1.1))
    for lo in (0, 100):
        big = np.zeros(n + 1 - lo)
        hvapprox.smax(D, lo, n, big[: n - lo])
        assert big[-1] == 0.0 and np.all(big[:-1] > 0)


def test_smax_with_a_lower_bound_is_the_running_max():
    # s over a set A, then updated with set B from that start = s over A and B together
    rng = np.random.default_rng(9)
    m, ref = 8, np.full(8, 1.1)
    A, B = front(rng, 150, m), front(rng, 80, m)
    DA, DB = hvapprox.outward(A, ref), hvapprox.outward(B, ref)
    both = hvapprox.smax(np.vstack([DA, DB]), 100, 5000)
    assert np.array_equal(hvapprox.smax(DB, 100, 5000, hvapprox.smax(DA, 100, 5000)), both)
    # and each s is the brute-force max over the points of min_j (r_j - p_j) / w_j
    W = hvapprox.directions(m, 5000)[:, 100:5000]
    brute = np.max(np.min(np.vstack([DA, DB])[:, :, None] * W[None, :, :], axis=1), axis=0)
    assert np.array_equal(both, brute)


def test_bad_arguments():
    with pytest.raises(ValueError, match=r"^nsamples must be an integer in \[1, 2\^31\), got 0$"):
        hvapprox.hv_rphi(np.ones((2, 8)), 1.1, 0)
    with pytest.raises(ValueError, match=r"^P must be 2-D \(k, m\), got shape \(8,\)$"):
        hvapprox.hv_rphi(np.ones(8), 1.1, 10)
    with pytest.raises(ValueError, match=r"^hv_rphi needs 2 <= m <= 16 objectives, got 17$"):
        hvapprox.hv_rphi(np.ones((2, 17)), 1.1, 10)
    with pytest.raises(ValueError, match=r"^hv_rphi needs 2 <= m <= 16 objectives, got 1$"):
        hvapprox.hv_rphi(np.ones((2, 1)), 1.1, 10)
    with pytest.raises(ValueError, match=r"^hv_from_smax needs 2 <= m <= 16 and n >= 1, got m = 17, n = 3$"):
        hvapprox.hv_from_smax(np.ones(3), 17)
    with pytest.raises(ValueError, match=r"^hv_from_smax needs 2 <= m <= 16 and n >= 1, got m = 5, n = 0$"):
        hvapprox.hv_from_smax(np.ones(0), 5)
    with pytest.raises(ValueError, match=r"^directions need m >= 2 and n >= 1, got m = 3, n = 0$"):
        hvapprox.directions(3, 0)


def test_samples_count_at_its_bounds():
    # moocore's nsamples is a C int: 1 .. 2^31 - 1 directions
    assert hvapprox.samples_count(1) == 1 and hvapprox.samples_count(3.0) == 3
    assert hvapprox.samples_count(2**31 - 1) == 2**31 - 1
    for bad in (0, -5, 2**31, 2.5):
        with pytest.raises(ValueError, match=r"^spam must be an integer in \[1, 2\^31\), got "):
            hvapprox.samples_count(bad, "spam")
    with pytest.raises(ValueError, match="^nsamples must"):
        hvapprox.samples_count(0)


def test_incremental_checkpoints_are_the_hypervolume_of_each_front():
    # a front that gains points, loses dominated ones and, as under the archive's cap,
    # loses non-dominated ones (among them the points that gave s(w), and a duplicated
    # one): every call must be the same double as hypervolume() of that front, while the
    # number of directions grows and shrinks (2^13 as the checkpoints, 2^16 at the end)
    # and the number of objectives changes on the same object (4 and 16 are the edges of
    # the approximation; 17 goes to moocore)
    from fourbar.experiments.quality import IncrementalHypervolume, hypervolume

    rng = np.random.default_rng(4)
    sizes = [2**13, 2**13, 2**16, 2**16, 2**13, 2**16, 2**16, 2**10]
    inc = IncrementalHypervolume()
    for m in (3, 8, 9, 4, 8, 16, 17):
        F = front(rng, 60, m, spread=0.5)
        F = np.vstack([F, F[[np.argmin(F.max(axis=1))]]])  # a duplicate of a point that matters
        for step, n in enumerate(sizes if m <= 9 else sizes[-3:]):
            assert inc(F, samples=n) == hypervolume(F, samples=n), (m, step)
            keep = rng.random(len(F)) > 0.3  # the cap (or domination) removes a third
            best = np.flatnonzero(np.all(F == F[np.argmin(F.max(axis=1))], axis=1))
            keep[best] = step % 2 == 1  # sometimes the point that matters, with its duplicate
            F = np.vstack([F[keep], front(rng, 40, m, spread=0.45), [[np.inf] * m]])
        assert inc(F[:0], samples=2**13) == 0.0
    with pytest.raises(ValueError, match="^samples must be an integer"):
        inc(F, samples=0)


def test_incremental_checkpoints_with_colliding_row_hashes_give_the_same_value(monkeypatch):
    # rows are matched by a hash of their bytes, then the bytes: with every hash equal
    # (multipliers 0) a row is matched only where the bytes agree, else taken as new
    from fourbar.experiments import quality

    monkeypatch.setattr(quality, "_MIX", np.zeros(32, dtype=np.uint64))
    rng = np.random.default_rng(8)
    F = front(rng, 80, 8, spread=0.5)
    inc = quality.IncrementalHypervolume()
    for step in range(4):
        assert inc(F, samples=2**12) == quality.hypervolume(F, samples=2**12), step
        F = np.vstack([F[rng.random(len(F)) > 0.3][::-1], front(rng, 30, 8, spread=0.45)])


def test_incremental_checkpoints_redo_only_the_directions_whose_point_left(monkeypatch):
    # the work IncrementalHypervolume promises to reuse, against a brute-force account:
    # for the directions it had, only the new points are scanned, and a direction is
    # scanned over the whole front again exactly when the point that gave its s(w) has
    # left and no new point exceeds s(w); directions beyond the previous call's are new
    from fourbar.experiments.quality import REFERENCE, IncrementalHypervolume

    m, n0, n1 = 6, 2**11, 2**12
    W = hvapprox.directions(m, n1)
    calls = []
    real = hvapprox.smax

    def spy(D, lo, hi, s=None, *, arg=None, only=None):
        D = np.asarray(D)
        dirs = np.arange(lo, hi) if only is None else np.sort(np.asarray(only))
        if len(D) and len(dirs):  # a call that visits no (point, direction) pair does no work
            calls.append(({row.tobytes() for row in D}, list(dirs)))
        return real(D, lo, hi, s, arg=arg, only=only)

    monkeypatch.setattr(hvapprox, "smax", spy)

    def values(P, n):  # min_j (r_j - p_j) / w_j, (k, n)
        return np.min((REFERENCE - P)[:, :, None] * W[None, :, :n], axis=1)

    def rows(P):
        return {row.tobytes() for row in REFERENCE - P}

    rng = np.random.default_rng(21)
    F1 = front(rng, 80, m, spread=0.5)
    inc = IncrementalHypervolume()
    inc(F1, samples=n0)
    assert calls == [(rows(F1), list(range(n0)))]  # the first call scans everything once

    V1 = values(F1, n0)
    s1, giver = V1.max(axis=0), np.argmax(V1, axis=0)
    keep = rng.random(len(F1)) > 0.4
    keep[np.bincount(giver).argmax()] = False  # the point that gave the most s(w) leaves
    keep[0] = True
    new = front(rng, 30, m, spread=0.48)
    F2 = np.vstack([new[:10], F1[keep], new[10:]])  # the kept points move to other rows
    redo = np.flatnonzero(~keep[giver] & ~(values(new, n0).max(axis=0) > s1))
    assert 0 < len(redo) < n0  # the account is not trivial

    calls.clear()
    inc(F2, samples=n0)
    assert calls == [(rows(new), list(range(n0))), (rows(F2), list(redo))]

    calls.clear()
    inc(F2, samples=n1)  # the same front with more directions: only the new directions
    assert calls == [(rows(F2), list(range(n0, n1)))]

    one = IncrementalHypervolume()  # a front of one point: the same, nothing done the second time
    one(F1[:1], samples=n0)
    calls.clear()
    one(F1[:1], samples=n0)
    assert calls == []


def test_above_sixteen_objectives_moocore_computes_it():
    # no x87 power table beyond 16 objectives: moocore's own hv_approx, with the samples asked
    from fourbar.experiments.quality import hypervolume

    rng = np.random.default_rng(17)
    P = front(rng, 25, 17, spread=0.55)
    want = moocore.hv_approx(P, ref=np.full(17, 1.1), nsamples=1000, method="Rphi-FWE+")
    assert hypervolume(P, samples=1000) == want
    assert want != moocore.hv_approx(P, ref=np.full(17, 1.1), nsamples=2000, method="Rphi-FWE+")
