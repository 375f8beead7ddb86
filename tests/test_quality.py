"""Hypervolume of small fronts computed by hand, and the balanced reduction."""

import itertools

import numpy as np
import pytest

from fourbar.experiments import quality
from fourbar.experiments.quality import balanced_ratio, balanced_reduction_percent, hypervolume


def test_two_dimensional_staircase_by_hand():
    # ref (1.1, 1.1); vertical strips between the sorted x's:
    #   x in [0.2, 0.5): height 1.1 - 0.8 = 0.3 -> 0.3 * 0.3 = 0.09
    #   x in [0.5, 0.8): height 1.1 - 0.5 = 0.6 -> 0.3 * 0.6 = 0.18
    #   x in [0.8, 1.1): height 1.1 - 0.2 = 0.9 -> 0.3 * 0.9 = 0.27
    front = [[0.2, 0.8], [0.5, 0.5], [0.8, 0.2]]
    assert hypervolume(front) == pytest.approx(0.09 + 0.18 + 0.27, abs=1e-12)
    # a dominated point, a duplicate and points outside the reference box add nothing
    more = front + [[0.6, 0.6], [0.5, 0.5], [1.2, 0.0], [0.0, 1.1], [np.inf, 0.0], [np.nan, 0.1]]
    assert hypervolume(more) == pytest.approx(0.54, abs=1e-12)


def test_three_dimensional_union_of_two_boxes_by_hand():
    # A = (0.1, 0.1, 0.6): box 1.0 * 1.0 * 0.5 = 0.5
    # B = (0.6, 0.6, 0.1): box 0.5 * 0.5 * 1.0 = 0.25
    # A and B overlap in the box above (0.6, 0.6, 0.6): 0.5^3 = 0.125
    assert hypervolume([[0.1, 0.1, 0.6], [0.6, 0.6, 0.1]]) == pytest.approx(0.5 + 0.25 - 0.125, abs=1e-12)


def test_single_points_and_the_original_design():
    assert hypervolume([[0.5, 0.5, 0.5]]) == pytest.approx(0.6**3)
    for m in (1, 2, 3, 4):
        assert hypervolume(np.ones((1, m))) == pytest.approx(0.1**m)  # the original design alone
    assert hypervolume(np.empty((0, 3))) == 0.0
    assert hypervolume([[1.1, 0.0, 0.0]]) == 0.0  # on the reference box's face
    assert hypervolume([[0.5, 0.5]], ref=[1.0, 2.0]) == pytest.approx(0.5 * 1.5)


@pytest.mark.parametrize("m", [5, 8, 9])
def test_many_objectives_one_and_two_points_by_hand(m):
    # one point: a box; two points: inclusion-exclusion with the box of their componentwise max
    p = np.full(m, 0.3)
    q = np.full(m, 0.3)
    q[0], p[1] = 0.0, 0.6
    box = lambda x: float(np.prod(1.1 - x))
    assert "approximate" in quality.hypervolume_method(m)
    assert hypervolume(p[None]) == pytest.approx(box(p), rel=5e-3)
    expected = box(p) + box(q) - box(np.maximum(p, q))
    assert hypervolume(np.array([p, q])) == pytest.approx(expected, rel=5e-3)


def test_approximation_against_exact_on_random_fronts():
    import moocore

    rng = np.random.default_rng(7)
    for m in (5, 8):
        P = rng.random((40, m)) ** 0.5
        P = P / np.linalg.norm(P, axis=1, keepdims=True) * 0.9  # a concave front in the box
        exact = moocore.hypervolume(P, ref=1.1)
        assert hypervolume(P) == pytest.approx(exact, rel=5e-3)
        assert hypervolume(P[::-1]) == pytest.approx(hypervolume(P), rel=1e-12)  # order-free


def test_exact_below_five_objectives_matches_brute_force_grid():
    rng = np.random.default_rng(1)
    P = rng.random((6, 3))
    # midpoint rule on the cell grid induced by the coordinates is exact for boxes
    cuts = [np.unique(np.concatenate([P[:, k], [1.1]])) for k in range(3)]
    vol = 0.0
    for cell in itertools.product(*[range(len(c) - 1) for c in cuts]):
        lo = np.array([cuts[k][i] for k, i in enumerate(cell)])
        hi = np.array([cuts[k][i + 1] for k, i in enumerate(cell)])
        if np.any(np.all(P <= lo, axis=1)):
            vol += float(np.prod(hi - lo))
    assert quality.hypervolume_method(3).startswith("exact")
    assert hypervolume(P) == pytest.approx(vol, abs=1e-12)


def test_balanced_ratio_and_reduction():
    F = [[0.2, 0.9], [0.5, 0.4], [np.inf, 0.0]]
    assert balanced_ratio(F) == 0.5
    assert balanced_reduction_percent(F) == pytest.approx(50.0)
    assert balanced_ratio(np.full((2, 2), np.inf)) == np.inf


def test_method_strings_of_the_result_files():
    # result.json's hypervolume_info.method: exact up to 4 objectives, approximate above
    for m in (1, 2, 3, 4):
        assert quality.hypervolume_method(m) == "exact (moocore.hypervolume)"
    for m in (5, 8, 9):
        assert quality.hypervolume_method(m) == "approximate (moocore.hv_approx, Rphi-FWE+, 65536 directions)"
    assert quality.REFERENCE == 1.1 and quality.EXACT_MAX_OBJECTIVES == 4 and quality.APPROX_SAMPLES == 2**16


def test_approximation_is_moocores_rphi_fwe_with_65536_directions():
    # docs/study.md and hypervolume_info promise exactly this computation above 4 objectives
    import moocore

    rng = np.random.default_rng(11)
    P = rng.random((30, 8)) ** 0.5
    P = P / np.linalg.norm(P, axis=1, keepdims=True) * 0.9
    want = moocore.hv_approx(P, ref=np.full(8, 1.1), nsamples=2**16, method="Rphi-FWE+")
    assert hypervolume(P) == want
    assert want != moocore.hv_approx(P, ref=np.full(8, 1.1), method="Rphi-FWE+")  # the directions matter


@pytest.mark.parametrize("m", [2, 5])
def test_minus_infinity_and_nan_rows_are_ignored(m):
    # a broken evaluation (-inf) must not win an unbounded volume
    good = np.full((1, m), 0.5)
    bad = np.vstack([np.r_[-np.inf, np.full(m - 1, 0.5)], np.r_[np.nan, np.full(m - 1, 0.1)]])
    assert hypervolume(np.vstack([good, bad])) == hypervolume(good)
    assert hypervolume(good) == pytest.approx(0.6**m, rel=5e-3)


def test_bad_shape_is_refused_with_its_shape():
    with pytest.raises(ValueError, match=r"^F must be 2-D \(k, m\), got shape \(3,\)$"):
        hypervolume([0.1, 0.2, 0.3])


def test_hypervolume_of_raw_objectives_with_the_reference_values():
    # a raw front in N and the original's values: the same as the normalised front by hand
    original = np.array([4.0, 2.0, 0.5])
    normalised = np.array([[0.5, 0.5, 0.5], [0.2, 0.9, 0.3]])
    raw = normalised * original
    assert hypervolume(raw, original=original) == pytest.approx(hypervolume(normalised), rel=1e-15)
    # the same front: 0.6^3 + the part of the second box outside the first
    assert hypervolume(normalised) == pytest.approx(0.6**3 + 0.9 * 0.2 * 0.8 - 0.6 * 0.2 * 0.6, abs=1e-12)


@pytest.mark.parametrize(
    "F, original, match",
    [
        ([[1.0, -0.1]], None, "negative"),
        ([[1.0, 1.0]], [1.0], "2 finite positive"),
        ([[1.0, 1.0]], [1.0, 0.0], "finite positive"),
        ([[1.0, 1.0]], [1.0, np.nan], "finite positive"),
    ],
)
def test_hypervolume_refuses_what_cannot_be_objectives(F, original, match):
    with pytest.raises(ValueError, match=match):
        hypervolume(F, original=original)


def test_balanced_ratio_of_no_rows_is_infinite():
    assert balanced_ratio(np.empty((0, 3))) == np.inf
    assert balanced_reduction_percent(np.empty((0, 3))) == -np.inf


def test_balanced_ratio_is_the_smallest_worst_ratio_with_any_infeasible_rows():
    from fourbar.experiments.quality import worst_ratios

    rng = np.random.default_rng(4)
    for k, m in [(1, 1), (5, 3), (40, 8), (100, 9)]:
        F = rng.random((k, m)) * 2
        F[rng.random((k, m)) < 0.05] = rng.choice([np.inf, -np.inf, np.nan])
        assert balanced_ratio(F) == worst_ratios(F).min()
        assert balanced_ratio(F.tolist()) == worst_ratios(F).min()
    assert balanced_ratio(np.array([[np.nan, 0.2], [0.7, 0.4]])) == 0.7
