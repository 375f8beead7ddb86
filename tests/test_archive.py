"""The non-dominated archive: exact while under its cap, bounded and still sound above it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fourbar.experiments.archive import ParetoArchive, crowding_distance, nondominated_mask
from tests.helpers import examples


def dominates(a, b):
    return bool(np.all(a <= b) and np.any(a < b))


def brute_front(F):
    """Distinct objective vectors of the finite rows that no finite row dominates."""
    F = np.asarray(F, dtype=float)
    F = F[np.all(np.isfinite(F), axis=1)]
    keep = [i for i in range(len(F)) if not any(dominates(F[j], F[i]) for j in range(len(F)))]
    return {tuple(r) for r in F[keep]}


@st.composite
def offers(draw, max_obj=4, max_rows=60):
    """Objective rows on a coarse grid (ties and duplicates are common), some infeasible,
    split into batches as the optimisers would offer them."""
    m = draw(st.integers(1, max_obj))
    n = draw(st.integers(0, max_rows))
    vals = draw(st.lists(st.lists(st.integers(0, 6), min_size=m, max_size=m), min_size=n, max_size=n))
    F = np.array(vals, dtype=float).reshape(n, m)
    bad = draw(st.lists(st.booleans(), min_size=n, max_size=n))
    for i, b in enumerate(bad):
        if b and draw(st.integers(0, 4)) == 0:
            F[i, draw(st.integers(0, m - 1))] = draw(st.sampled_from([np.inf, np.nan, -np.inf]))
    cuts = sorted(draw(st.lists(st.integers(0, n), max_size=5)))
    return F, [0, *cuts, n]


def feed(archive, F, cuts):
    X = np.arange(len(F), dtype=float)[:, None] * np.ones((1, archive.n_var))  # row id as design
    for a, b in zip(cuts[:-1], cuts[1:]):
        archive.add(X[a:b], F[a:b])


@pytest.mark.slow  # 300 hypothesis examples: 5 s
@settings(max_examples=examples(300), deadline=None)
@given(offers())
def test_uncapped_archive_is_exactly_the_front(data):
    F, cuts = data
    arch = ParetoArchive(F.shape[1], 2, cap=None)
    feed(arch, F, cuts)
    A = arch.F
    # nothing lost, nothing extra, one copy per objective vector
    assert {tuple(r) for r in A} == brute_front(F)
    assert len({tuple(r) for r in A}) == len(A)
    # no member dominated by any evaluated (finite) row
    finite = F[np.all(np.isfinite(F), axis=1)]
    for a in A:
        assert not any(dominates(f, a) for f in finite)
    # the design kept for an objective vector is the first one offered with it
    for x, a in zip(arch.X, A):
        first = np.flatnonzero(np.all(F == a, axis=1))[0]
        assert x[0] == first
    assert arch.exact and arch.discarded == 0 and arch.offered == len(F)


@settings(max_examples=examples(200), deadline=None)
@given(offers(max_rows=80), st.integers(0, 6))
def test_capped_archive_is_bounded_sound_and_keeps_the_extremes(data, extra):
    F, cuts = data
    m = F.shape[1]
    cap = m + 1 + extra
    arch = ParetoArchive(m, 2, cap=cap)
    sizes = []
    X = np.arange(len(F), dtype=float)[:, None] * np.ones((1, 2))
    exact = ParetoArchive(m, 2, cap=None)
    for a, b in zip(cuts[:-1], cuts[1:]):
        arch.add(X[a:b], F[a:b])
        exact.add(X[a:b], F[a:b])
        sizes.append(len(arch))
        if not arch.pruned:  # exact while under the cap
            assert {tuple(r) for r in arch.F} == {tuple(r) for r in exact.F}
    assert max(sizes, default=0) <= cap
    A = arch.F
    for i in range(len(A)):
        for j in range(len(A)):
            assert i == j or not dominates(A[i], A[j])
    assert arch.pruned == (arch.discarded > 0)
    finite = F[np.all(np.isfinite(F), axis=1)]
    if len(finite):
        # per-objective minima and the smallest largest objective survive pruning
        assert np.array_equal(A.min(axis=0), finite.min(axis=0))
        assert A.max(axis=1).min() == finite.max(axis=1).min()
        assert A[arch.balanced_index()].max() == finite.max(axis=1).min()
    else:
        assert len(A) == 0


def test_pruning_flags_and_keeps_the_spread():
    # 2-D front y = 1 - x, 101 points, cap 11: ends kept, spacing roughly even
    x = np.linspace(0, 1, 101)
    F = np.column_stack([x, 1 - x])
    rng = np.random.default_rng(0)
    arch = ParetoArchive(2, 1, cap=11)
    perm = rng.permutation(101)
    arch.add(x[perm][:, None], F[perm])  # the order of the offers does not matter
    assert len(arch) == 11 and arch.pruned and arch.discarded == 90 and not arch.exact
    xs = np.sort(arch.F[:, 0])
    assert xs[0] == 0.0 and xs[-1] == 1.0
    assert np.max(np.diff(xs)) < 0.35
    info = arch.info()
    assert info == {"size": 11, "cap": 11, "offered": 101, "pruned": True, "discarded": 90}


def test_large_batches_are_chunked_and_still_exact():
    rng = np.random.default_rng(3)
    F = rng.random((1500, 3))
    arch = ParetoArchive(3, 1, cap=None)
    arch.add(np.zeros((1500, 1)), F)
    assert {tuple(r) for r in arch.F} == {tuple(r) for r in F[nondominated_mask(F)]}


def test_dominated_members_leave_and_equal_vectors_are_kept_once():
    arch = ParetoArchive(2, 1, cap=None)
    assert arch.add([[0], [1]], [[1, 3], [3, 1]]) == 2
    assert arch.add([[2]], [[1, 3]]) == 0  # equal to a member: not added
    assert arch.add([[3]], [[2, 2]]) == 1  # incomparable: added
    assert arch.add([[4]], [[1, 1]]) == 1  # dominates all three
    assert arch.F.tolist() == [[1, 1]] and arch.X.tolist() == [[4]]
    assert arch.add([[5]], [[np.nan, 0]]) == 0 and len(arch) == 1


def test_crowding_distance_by_hand():
    F = np.array([[0.0, 4.0], [1.0, 3.0], [3.0, 1.0], [4.0, 0.0]])
    cd = crowding_distance(F)
    # inner points: (x_{i+1} - x_{i-1})/4 + (y_{i-1} - y_{i+1})/4
    assert np.isinf(cd[0]) and np.isinf(cd[3])
    assert cd[1] == pytest.approx(3 / 4 + 3 / 4) and cd[2] == pytest.approx(3 / 4 + 3 / 4)


def test_bad_arguments():
    with pytest.raises(ValueError, match="cap must be at least"):
        ParetoArchive(3, 2, cap=3)
    arch = ParetoArchive(2, 2)
    with pytest.raises(ValueError, match="designs but"):
        arch.add(np.zeros((2, 2)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="empty"):
        arch.balanced_index()


def _reference_archive(batches, cap):
    """The documented rule written plainly: brute-force front per offer, then pruning
    rounds of at most 2 % by NSGA-II crowding distance (protected members last, ties:
    the most recent first). Returns the members' objective vectors in archive order."""
    A = np.empty((0, batches[0].shape[1]))
    for F in batches:
        F = F[np.all(np.isfinite(F), axis=1)]
        both = np.vstack([A, F])
        keep = nondominated_mask(both)
        A = both[keep]
        if cap is not None and len(A) > cap:
            s = A.sum(axis=1)
            prot = np.zeros(len(A), dtype=bool)
            for j in range(A.shape[1]):
                prot[np.lexsort((np.arange(len(A)), s, A[:, j]))[0]] = True
            prot[np.lexsort((np.arange(len(A)), s, A.max(axis=1)))[0]] = True
            while len(A) > cap:
                excess = min(len(A) - cap, max(1, len(A) // 50))
                order = np.lexsort((-np.arange(len(A)), crowding_distance(A), prot))
                keep = np.ones(len(A), dtype=bool)
                keep[order[:excess]] = False
                A, prot = A[keep], prot[keep]
    return A


@pytest.mark.parametrize("m, cap", [(3, None), (8, None), (3, 12), (8, 120), (2, 3)])
def test_random_fronts_match_the_brute_force_rule(m, cap):
    """Random many-objective streams (continuous values, a few exact copies and
    infeasible rows): the archive holds exactly what the plain rule keeps, in order."""
    rng = np.random.default_rng(100 + m)
    batches = []
    for g in range(40):
        F = rng.random((50, m)) ** (1 + g / 10)  # the stream improves, as an optimiser's does
        F[rng.random(50) < 0.05] = np.inf
        if g:
            F[:3] = batches[-1][-3:]  # re-offered vectors
        batches.append(F)
    arch = ParetoArchive(m, 1, cap=cap)
    for F in batches:
        arch.add(np.zeros((len(F), 1)), F)
    ref = _reference_archive(batches, cap)
    np.testing.assert_array_equal(arch.F, ref)
    if cap is None:
        allF = np.vstack(batches)
        allF = allF[np.all(np.isfinite(allF), axis=1)]
        assert {tuple(r) for r in arch.F} == {tuple(r) for r in allF[nondominated_mask(allF)]}
    else:
        assert arch.pruned and len(arch) == cap


def test_protected_members_are_each_objectives_minimum_and_the_smallest_largest():
    """By hand: the minimum of each objective and the member whose largest objective is smallest."""
    a = ParetoArchive(2, 1, cap=None)
    a.add(np.zeros((5, 1)), np.array([[10.0, 0.0], [3.0, 3.0], [0.0, 10.0], [1.0, 4.0], [4.0, 1.5]]))
    assert {tuple(a.F[i]) for i in a.protected()} == {(10.0, 0.0), (0.0, 10.0), (3.0, 3.0)}
    # largest objectives 10, 10, 5, 5: the tie goes to the smaller sum, (5, 2)
    b = ParetoArchive(2, 1, cap=None)
    b.add(np.zeros((4, 1)), np.array([[0.0, 10.0], [3.0, 5.0], [5.0, 2.0], [10.0, 0.0]]))
    assert {tuple(b.F[i]) for i in b.protected()} == {(0.0, 10.0), (10.0, 0.0), (5.0, 2.0)}
    # one member is all three; an empty archive protects nothing
    c = ParetoArchive(3, 1, cap=None)
    c.add(np.zeros((1, 1)), np.array([[1.0, 2.0, 3.0]]))
    assert c.protected().tolist() == [0]
    empty = ParetoArchive(2, 1).protected()
    assert empty.shape == (0,) and empty.dtype == np.int64


def _front(rng, n, m, grid):
    """About n mutually non-dominated rows in m objectives (on a coarse grid: many ties)."""
    F = np.abs(rng.standard_normal((4 * n + 8, m)))
    F /= np.linalg.norm(F, axis=1, keepdims=True)
    if grid:
        F = np.round(F * grid) / grid
    F = F[nondominated_mask(F)]
    return np.ascontiguousarray(F[:n])


@pytest.mark.parametrize(
    "m, n, grid", [(8, 1, 0), (3, 40, 4), (8, 63, 0), (8, 64, 0), (9, 65, 0), (8, 700, 0), (5, 300, 6)]
)
def test_the_comparison_by_ranks_answers_as_the_brute_force(m, n, grid):
    # covered rows, rows that beat members, copies of members and rows on their values
    from fourbar.experiments.archive import _compare
    from fourbar.experiments.archive_ranks import _compare_sorted

    rng = np.random.default_rng(7 * n + m)
    A = _front(rng, n, m, grid)
    n = len(A)
    order = np.ascontiguousarray(np.argsort(A, axis=0, kind="stable").T)
    vals = np.ascontiguousarray(np.take_along_axis(A, order.T, axis=0).T)
    rows = [
        A[rng.integers(0, n, 30)] * (1 + 0.02 * rng.standard_normal((30, m))),
        A[rng.integers(0, n, 10)],  # copies: covered
        A[rng.integers(0, n, 20)] * (1 - 0.3 * rng.random((20, 1))),  # beat some
        A[rng.integers(0, n, 20)] * (1 + 0.3 * rng.random((20, 1))),  # covered
        np.where(rng.random((20, m)) < 0.5, A[rng.integers(0, n, 20)], A[rng.integers(0, n, 20)]),  # on their values
    ]
    B = np.ascontiguousarray(np.vstack(rows))  # each row on its own (a chunk's front is not needed)
    got = np.zeros(len(B), dtype=bool), np.zeros(n, dtype=bool)
    want = np.zeros(len(B), dtype=bool), np.zeros(n, dtype=bool)
    _compare_sorted(order, vals, A, n, B, *got)
    _compare(np.ascontiguousarray(A.T), B, *want)
    np.testing.assert_array_equal(got[0], want[0])
    np.testing.assert_array_equal(got[1], want[1])
    assert 0 < want[0].sum() < len(B) and (n < 20 or want[1].any())


@pytest.mark.parametrize("cap", [None, 150])
def test_the_kept_orders_are_the_members_sorted_and_change_no_member(cap, monkeypatch):
    # from 512 members (or the first pruning) the archive keeps each objective's order of
    # its members; the members are the same as the brute-force comparison's
    from fourbar.experiments import archive

    rng = np.random.default_rng(3)
    batches = [_front(rng, 60, 8, 0) * (1 + 0.2 * rng.random((1, 8))) ** (-g / 30) for g in range(40)]
    runs = []
    for sorted_from in (archive._SORTED_FROM, 10**9):
        monkeypatch.setattr(archive, "_SORTED_FROM", sorted_from)
        a = ParetoArchive(8, 1, cap=cap)
        for g, F in enumerate(batches):
            a.add(np.full((len(F), 1), g), F)
        runs.append(a)
        n = len(a)
        assert n >= archive._SORTED_SIZE or cap is not None
        order = np.argsort(a.F, axis=0, kind="stable").T
        np.testing.assert_array_equal(a._order[:, :n], order)
        np.testing.assert_array_equal(a._vals[:, :n], np.take_along_axis(a.F, order.T, axis=0).T)
    np.testing.assert_array_equal(runs[0].F, runs[1].F)
    np.testing.assert_array_equal(runs[0].X, runs[1].X)
    assert runs[0].info() == runs[1].info()
