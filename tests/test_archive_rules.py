"""The archive's reference rules by hand: NSGA-II's crowding distance and the non-dominated
mask (fourbar.experiments.archive.crowding_distance, nondominated_mask), the definitions the archive's
pruning and its exactness are tested against."""

import numpy as np
import pytest

from fourbar.experiments.archive import crowding_distance, nondominated_mask


def _crowding_by_definition(F):
    """Deb et al.'s crowding distance written out: per objective, the rows sorted by
    (value, row), the two ends infinite, an inner row (next - previous) / range, a zero
    range counting as 1; the objectives' parts added in their order."""
    F = [list(map(float, r)) for r in F]
    k, m = len(F), len(F[0])
    total = [0.0] * k
    for j in range(m):
        order = sorted(range(k), key=lambda i: (F[i][j], i))
        span = F[order[-1]][j] - F[order[0]][j] or 1.0
        part = [0.0] * k
        part[order[0]] = part[order[-1]] = float("inf")
        for p in range(1, k - 1):
            part[order[p]] = (F[order[p + 1]][j] - F[order[p - 1]][j]) / span
        total = [t + q for t, q in zip(total, part)]
    return np.array(total)


@pytest.mark.parametrize("k", [0, 1, 2])
def test_crowding_of_two_rows_or_fewer_is_infinite(k):
    cd = crowding_distance(np.arange(3.0 * k).reshape(k, 3))
    assert cd.shape == (k,) and cd.dtype == np.float64 and np.all(cd == np.inf)


def test_crowding_of_three_rows_away_from_zero_by_hand():
    # objective 0: 10, 11, 14 (range 4); objective 1: 14, 11, 10 (range 4); the middle row
    # gets (14 - 10) / 4 from each, the ends of each objective (rows 0 and 2) are infinite
    cd = crowding_distance([[10.0, 14.0], [11.0, 11.0], [14.0, 10.0]])
    assert cd.tolist() == [np.inf, 2.0, np.inf]


def test_a_constant_objective_adds_nothing_but_its_two_ends():
    # objective 1 is 5 everywhere: range 0 counts as 1, its inner parts are 0, and its
    # ends by row order are rows 0 and 3 (already the ends of objective 0)
    F = [[0.0, 5.0], [1.0, 5.0], [3.0, 5.0], [4.0, 5.0]]
    assert crowding_distance(F).tolist() == [np.inf, 3 / 4, 3 / 4, np.inf]
    # row 4 is in the middle of objective 0 ((3 - 1) / 4) but the last of the tie in
    # objective 1 (rows 0..4 in row order), so one of that objective's two ends
    F = [[0.0, 5.0], [1.0, 5.0], [3.0, 5.0], [4.0, 5.0], [2.0, 5.0]]
    assert crowding_distance(F).tolist() == [np.inf, 2 / 4, 2 / 4, np.inf, np.inf]


def test_crowding_with_many_ties_orders_them_by_row():
    # 60 rows, objective 0 taking only 3 values: which of the tied rows are the ends and
    # the neighbours of the next value is decided by row order (a stable sort)
    rng = np.random.default_rng(7)
    F = np.column_stack([rng.integers(0, 3, 60).astype(float), rng.random(60), rng.integers(0, 2, 60)])
    np.testing.assert_array_equal(crowding_distance(F), _crowding_by_definition(F))


def test_crowding_of_float32_values_is_that_of_their_float64_values():
    # the study's archives are float32: the distances are computed in float64 all the same
    F32 = np.random.default_rng(2).random((9, 3)).astype(np.float32)
    cd = crowding_distance(F32)
    assert cd.dtype == np.float64
    np.testing.assert_array_equal(cd, _crowding_by_definition(F32.astype(np.float64)))


def test_nondominated_mask_keeps_the_first_of_equal_rows_by_hand():
    # row 2 equals row 0 (the first is kept), row 3 is dominated by row 0, row 1 by none
    F = [[1.0, 2.0], [0.0, 3.0], [1.0, 2.0], [2.0, 2.0]]
    assert nondominated_mask(F).tolist() == [True, True, False, False]
    assert nondominated_mask(F[::-1]).tolist() == [False, True, True, False]


def test_balanced_index_breaks_a_tie_of_the_largest_objective_by_the_sum():
    from fourbar.experiments.archive import ParetoArchive

    arch = ParetoArchive(3, 1, cap=None)
    # both have largest objective 2 and neither dominates the other; sums 3 and 2.5
    assert arch.add([[0.0], [1.0]], [[2.0, 1.0, 0.0], [0.0, 2.0, 0.5]]) == 2
    assert arch.balanced_index() == 1
    with pytest.raises(ValueError, match="^the archive is empty$"):
        ParetoArchive(3, 1).balanced_index()


def test_discarded_counts_every_pruning():
    from fourbar.experiments.archive import ParetoArchive

    arch = ParetoArchive(2, 1, cap=3)
    for i in range(7):  # the front x + y = 6: each offer after the third prunes one member
        arch.add([[i]], [[float(i), 6.0 - i]])
    assert len(arch) == 3 and arch.discarded == 4 and arch.info()["discarded"] == 4 and arch.pruned


def test_pruning_a_front_with_many_ties_follows_the_rule():
    # the 91 integer points of i + j + k = 12 (mutually non-dominated), each objective taking
    # 13 values: the order of tied members decides the crowding ends and the pruning
    from test_archive import _reference_archive

    from fourbar.experiments.archive import ParetoArchive

    pts = np.array([(i, j, 12 - i - j) for i in range(13) for j in range(13 - i)], dtype=float)
    pts = pts[np.random.default_rng(4).permutation(len(pts))]
    batches = [pts[s : s + 20] for s in range(0, len(pts), 20)]
    arch = ParetoArchive(3, 1, cap=30)
    for F in batches:
        arch.add(np.zeros((len(F), 1)), F)
    np.testing.assert_array_equal(arch.F, _reference_archive(batches, 30))


def _front(n, m, rng):
    """n points of the simplex sum = 1 in m objectives (mutually non-dominated), shuffled."""
    P = rng.random((n, m))
    return P / P.sum(axis=1, keepdims=True)


def test_a_pruned_archive_that_outgrows_its_buffers_keeps_following_the_rule():
    # cap 100: the first offer (150) grows the buffers and is pruned (the per-objective
    # orders start); the second (200 at once, two chunks) grows them again with the orders
    from test_archive import _reference_archive

    from fourbar.experiments.archive import ParetoArchive

    rng = np.random.default_rng(9)
    batches = [_front(150, 3, rng), _front(200, 3, rng), _front(40, 3, rng)]
    arch = ParetoArchive(3, 1, cap=100)
    added = [arch.add(np.zeros((len(F), 1)), F) for F in batches]
    assert added[0] == 150 and added[1] == 200  # every point of a simplex is non-dominated
    np.testing.assert_array_equal(arch.F, _reference_archive(batches, 100))


def test_archive_arguments_are_checked_with_their_messages():
    from fourbar.experiments.archive import ParetoArchive

    for n_obj, n_var in ((0, 2), (2, 0)):
        with pytest.raises(ValueError, match="^n_obj and n_var must be >= 1$"):
            ParetoArchive(n_obj, n_var)
    with pytest.raises(ValueError, match=r"^cap must be at least n_obj \+ 1 = 4, got 3$"):
        ParetoArchive(3, 2, cap=3)


def test_add_returns_every_member_it_added_across_its_chunks():
    # 700 points of the line f0 + f1 = 1 (none dominates another) in one call: all 700 enter,
    # the count includes every block of rows compared at once (archive._CHUNK is 256)
    from fourbar.experiments.archive import ParetoArchive

    t = np.linspace(0.0, 1.0, 700)
    F = np.column_stack([t, 1.0 - t])
    arch = ParetoArchive(n_var=1, n_obj=2)
    assert arch.add(t[:, None], F) == 700 and len(arch.F) == 700
    assert arch.add(t[:, None] + 1.0, F + 1.0) == 0  # all dominated now


def test_an_archive_filled_to_its_cap_has_not_pruned():
    # exactly cap members: nothing was discarded, so the result files must not say "pruned"
    from fourbar.experiments.archive import ParetoArchive

    arch = ParetoArchive(2, 1, cap=3)
    arch.add([[0.0], [1.0], [2.0]], [[0.0, 6.0], [1.0, 5.0], [2.0, 4.0]])
    assert len(arch) == 3 and not arch.pruned and arch.discarded == 0
    arch.add([[3.0]], [[3.0, 3.0]])
    assert len(arch) == 3 and arch.pruned and arch.discarded == 1
