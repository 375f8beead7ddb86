"""The study's statistics against answers computed by hand (fourbar.experiments.statistics).

Every expected value here is counted or computed on paper: pairs for A12 and U,
2 / C(n + m, n) for the smallest exact two-sided p, Holm's step-down rule by hand.
"""

import itertools
import math

import numpy as np
import pytest

from fourbar.experiments.statistics import (
    compare,
    holm,
    holm_family,
    mann_whitney,
    pointwise_quartiles,
    quartiles,
    runs_needed,
    smallest_p,
    vargha_delaney_a12,
)

HIGH = [10.0, 11.0, 12.0, 13.0]
LOW = [1.0, 2.0, 3.0, 4.0]
P_SEPARATED_4_4 = 2 / math.comb(8, 4)  # both tails of the exact U distribution: 2/70


@pytest.mark.parametrize(
    "first, second, direction, a12, u",
    [
        (HIGH, LOW, +1, 1.0, 16.0),  # every pair a > b: U = n m
        (LOW, HIGH, -1, 0.0, 0.0),
    ],
)
def test_direction_of_clearly_separated_samples_both_ways(first, second, direction, a12, u):
    (c,) = holm_family([compare("hypervolume", "hcsfa", first, "cs", second)], alpha=0.05)
    assert c.direction == direction and c.a12 == a12 and c.u == u
    assert c.p == pytest.approx(P_SEPARATED_4_4, rel=1e-12)
    assert c.p_holm == pytest.approx(P_SEPARATED_4_4, rel=1e-12)  # a family of one
    assert c.significant  # 0.029 < 0.05
    assert c.outcome == ("better" if direction > 0 else "worse")
    assert (c.n, c.n_other) == (4, 4)
    assert (c.median, c.median_other) == ((np.median(first), np.median(second)))


def test_not_significant_means_no_verdict_whatever_the_direction():
    (c,) = holm_family([compare("m", "hcsfa", HIGH, "cs", LOW)], alpha=0.01)  # 0.029 > 0.01
    assert c.direction == +1 and not c.significant and c.outcome == "n.s."


def test_missing_values_rank_last():
    c = compare("m", "hcsfa", [np.nan, np.nan, np.nan], "cs", [1.0, 2.0, 3.0])
    assert c.direction == -1 and c.a12 == 0.0 and c.u == 0.0
    assert np.isnan(c.median) and c.median_other == 2.0


@pytest.mark.parametrize(
    "a, b, expected",
    [
        # a=1: no pair won; a=2: ties with 2, 2; a=3: beats 2, 2 -> (2 + 2/2) / 9
        ([1.0, 2.0, 3.0], [2.0, 2.0, 4.0], 3 / 9),
        # a=5: beats 1; a=6: beats 1, ties 6; a=7, 8: beat 1, 6 -> (6 + 1/2) / 12
        ([5.0, 6.0, 7.0, 8.0], [1.0, 6.0, 9.0], 6.5 / 12),
        ([1.0, 1.0], [1.0, 1.0, 1.0], 0.5),
    ],
)
def test_a12_counted_by_hand_and_u_is_a12_times_nm(a, b, expected):
    assert vargha_delaney_a12(a, b) == pytest.approx(expected, abs=1e-15)
    assert vargha_delaney_a12(b, a) == pytest.approx(1 - expected, abs=1e-15)
    u, _ = mann_whitney(a, b)
    assert u == pytest.approx(expected * len(a) * len(b), abs=1e-12)


def test_mann_whitney_p_of_a_small_sample_from_the_exact_distribution():
    # a = [1, 2, 4], b = [3, 5, 6]: U_a = 1 (only 4 > 3). Of the C(6, 3) = 20 equally
    # likely rank sets of a, U <= 1 for {1,2,3} (U=0) and {1,2,4} (U=1): P = 2/20,
    # two-sided p = 2 * 2/20 = 0.2.
    u, p = mann_whitney([1.0, 2.0, 4.0], [3.0, 5.0, 6.0])
    assert u == 1.0 and p == pytest.approx(0.2, rel=1e-12)
    assert mann_whitney([2.0, 2.0], [2.0, 2.0, 2.0]) == (3.0, 1.0)  # nothing to tell apart


def test_holm_adjustment_by_hand():
    # sorted: 0.005, 0.01, 0.03, 0.04 (m = 4) -> 4*0.005 = 0.02; 3*0.01 = 0.03;
    # 2*0.03 = 0.06; 1*0.04 = 0.04, raised to 0.06 (adjusted p never decreases)
    p = [0.01, 0.04, 0.03, 0.005]
    np.testing.assert_allclose(holm(p), [0.03, 0.06, 0.06, 0.02], rtol=1e-12)
    # NaN stays NaN and does not count in m: m = 2 here
    np.testing.assert_allclose(holm([0.02, np.nan, 0.04]), [0.04, np.nan, 0.04], rtol=1e-12)
    np.testing.assert_array_equal(holm([0.5, 0.6]), [1.0, 1.0])  # capped at 1
    np.testing.assert_array_equal(holm([0.6, 0.7]), [1.0, 1.0])  # 2 x 0.6 = 1.2, capped at 1
    # p-values given as integers (0 and 1 are p-values): float64 out, 2 x 0 = 0, then min(1, 1 x 1)
    got = holm([1, 0])
    assert got.dtype == np.float64 and got.tolist() == [1.0, 0.0]
    # equal p-values: all m p (the first is m p, the rest are raised to it)
    np.testing.assert_allclose(holm([0.001] * 5), [0.005] * 5, rtol=1e-12)


def test_an_adjusted_p_equal_to_alpha_is_not_significant():
    """docs/study.md: significant when the adjusted p is below alpha; 2 x 0.025 = 0.05 exactly."""
    from fourbar.experiments.statistics import Comparison

    family = holm_family(
        [Comparison("m", "x", o, 5, 5, 1.0, 0.0, 25.0, p, 1.0, 1) for o, p in (("y", 0.025), ("z", 0.5))], alpha=0.05
    )
    assert [c.p_holm for c in family] == [0.05, 0.5]
    assert [c.significant for c in family] == [False, False]
    (c,) = holm_family([Comparison("m", "x", "y", 5, 5, 1.0, 0.0, 25.0, 0.0499, 1.0, 1)], alpha=0.05)
    assert c.significant and c.outcome == "better"


def test_holm_family_flags_only_adjusted_p_below_alpha():
    tests = [compare("m", "x", HIGH, "y", LOW), compare("m", "x", HIGH, "z", LOW)]
    family = holm_family(tests, alpha=0.05)
    # two tests of p = 2/70 each: both adjusted to 4/70 = 0.057 >= 0.05
    assert [c.p_holm for c in family] == pytest.approx([2 * P_SEPARATED_4_4] * 2, rel=1e-12)
    assert not any(c.significant for c in family)
    assert all(c.outcome == "n.s." and c.direction == 1 for c in family)


@pytest.mark.parametrize(
    "n, m, expected",
    [
        (3, 3, 2 / 20),  # 0.1: nothing is significant at 0.05 with 3 runs against 3
        (2, 3, 2 / 10),
        (5, 5, 2 / 252),
        (1, 1, 1.0),  # 2 / C(2, 1) = 1
        (8, 3, 2 / 165),
    ],
)
def test_smallest_attainable_p_is_two_over_n_plus_m_choose_n(n, m, expected):
    assert smallest_p(n, m) == pytest.approx(expected, rel=1e-12)


def test_no_3_vs_3_sample_beats_the_bound_even_with_ties():
    # every way of giving 3 of the ranks 1..6 to a: the smallest p is 0.1
    ps = [
        mann_whitney([float(r) for r in a], [float(r) for r in range(1, 7) if r not in a])[1]
        for a in itertools.combinations(range(1, 7), 3)
    ]
    assert min(ps) == pytest.approx(0.1, rel=1e-12)
    # ties within each sample: scipy's "auto" would give 0.047 here (normal approximation)
    assert mann_whitney([1.0, 1.0, 1.0], [2.0, 2.0, 2.0])[1] == pytest.approx(0.1, rel=1e-12)
    assert min(ps) >= smallest_p(3, 3) - 1e-15


def test_runs_needed_for_a_holm_family():
    # 33 tests: 33 * 2 / C(2n, n) < 0.05 needs C(2n, n) > 1320: C(12, 6) = 924, C(14, 7) = 3432
    assert runs_needed(33, 0.05) == 7
    # 18 tests: C(2n, n) > 720: C(10, 5) = 252, C(12, 6) = 924
    assert runs_needed(18, 0.05) == 6
    # one test: C(2n, n) > 40: C(6, 3) = 20, C(8, 4) = 70
    assert runs_needed(1, 0.05) == 4


def _separated_p_normal(n):
    """Two-sided p of n runs against n, completely separated, by the normal approximation
    with continuity correction (scipy's "asymptotic" method): U = n^2, mean n^2 / 2,
    variance n^2 (2n + 1) / 12, p = erfc(z / sqrt 2) with z = (U - mean - 1/2) / sd."""
    z = (n * n / 2 - 0.5) / math.sqrt(n * n * (2 * n + 1) / 12)
    return math.erfc(z / math.sqrt(2))


def test_runs_needed_at_the_ends_of_its_search():
    assert runs_needed(1, 0.5) == 2  # two runs each: 2 / C(4, 2) = 1/3 < 0.5
    # a bound equal to alpha is not below it: 3 x 1/3 = 1 is not < 1; three runs: 3 x 2 / C(6, 3) = 0.3
    assert runs_needed(3, 1.0) == 3
    assert runs_needed(1, 0.05, largest=3) is None and runs_needed(1, 0.05, largest=4) == 4
    # the default search ends at 100 runs: an alpha between the bounds of 100 and 101 runs
    alpha = math.sqrt(_separated_p_normal(100) * _separated_p_normal(101))
    assert runs_needed(1, alpha) is None and runs_needed(1, alpha, largest=101) == 101


def test_quartiles_and_pointwise_quartiles():
    # numpy's linear rule on 1, 2, 3, 4, 10: positions 1 and 3 of 0..4
    assert quartiles([10.0, 1.0, 3.0, 2.0, 4.0]) == (2.0, 3.0, 4.0)
    assert all(math.isnan(q) for q in quartiles([1.0, np.nan, 2.0]))
    assert all(math.isnan(q) for q in quartiles([]))
    lo, med, hi = pointwise_quartiles([[1.0, np.nan], [3.0, np.nan], [5.0, 2.0]])
    np.testing.assert_array_equal(lo, [2.0, 2.0])
    np.testing.assert_array_equal(med, [3.0, 2.0])
    np.testing.assert_array_equal(hi, [4.0, 2.0])


def test_a_comparison_with_an_empty_sample_has_no_direction():
    """docstrings: A12 and the test are NaN when a sample is empty; the direction is then 0."""
    c = compare("m", "x", [], "y", [1.0, 2.0])
    assert c.direction == 0 and math.isnan(c.a12) and math.isnan(c.p) and (c.n, c.n_other) == (0, 2)
    assert c.outcome == "n.s."


def test_one_run_against_others_and_an_empty_sample_by_hand():
    import warnings

    from fourbar.experiments.statistics import vargha_delaney_a12

    # A12 = P(a > b) + ties / 2 over all pairs: 3 beats both of 1, 2; 1.5 beats 1 and loses to 2
    assert vargha_delaney_a12([3.0], [1.0, 2.0]) == 1.0
    assert vargha_delaney_a12([1.0, 2.0], [1.5]) == 0.5
    assert vargha_delaney_a12([2.0], [2.0]) == 0.5
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # NaN by the rule, not by a division 0 / 0
        assert math.isnan(vargha_delaney_a12([], [1.0, 2.0])) and math.isnan(vargha_delaney_a12([1.0], []))
        u, p = mann_whitney([], [1.0, 2.0])
        assert math.isnan(u) and math.isnan(p)
        u, p = mann_whitney([1.0, 2.0], [])
        assert math.isnan(u) and math.isnan(p)


def test_kruskal_wallis_is_the_rank_formula_and_chi_square():
    from scipy.stats import chi2

    from fourbar.experiments.statistics import kruskal_wallis

    rng = np.random.default_rng(5)
    samples = [rng.normal(mu, 1.0, n) for mu, n in ((0.0, 7), (0.8, 9), (1.5, 6))]
    values = np.concatenate(samples)
    ranks = np.argsort(np.argsort(values)) + 1.0  # no ties in continuous draws
    N, start, total = len(values), 0, 0.0
    for s in samples:
        R = ranks[start : start + len(s)].sum()
        total += R * R / len(s)
        start += len(s)
    H = 12.0 / (N * (N + 1)) * total - 3 * (N + 1)
    got = kruskal_wallis(samples)
    assert got[0] == pytest.approx(H, rel=1e-12)
    assert got[1] == pytest.approx(chi2.sf(H, df=2), rel=1e-12)
    assert kruskal_wallis([[1.0, 1.0], [1.0, 1.0]]) == (0.0, 1.0)
    # a run without a value ranks last, as in the pairwise tests
    h_nan, _ = kruskal_wallis([[np.nan, np.nan, np.nan], [1.0, 2.0, 3.0]])
    h_low, _ = kruskal_wallis([[-10.0, -10.0, -10.0], [1.0, 2.0, 3.0]])
    assert h_nan == pytest.approx(h_low, rel=1e-12)


def test_the_a12_interval_covers_the_true_effect_and_repeats_bit_for_bit():
    from math import erf, sqrt

    from fourbar.experiments.statistics import a12_interval, vargha_delaney_a12

    rng = np.random.default_rng(11)
    delta = 0.7
    true = 0.5 * (1 + erf(delta / sqrt(2) / sqrt(2)))  # P(X > Y), X ~ N(delta, 1), Y ~ N(0, 1)
    covered = 0
    for _ in range(60):
        a, b = rng.normal(delta, 1.0, 20), rng.normal(0.0, 1.0, 20)
        lo, hi = a12_interval(a, b)
        assert lo <= vargha_delaney_a12(a, b) <= hi
        covered += lo <= true <= hi
        assert a12_interval(a, b) == (lo, hi)  # seeded: the same interval again
    assert covered >= 50  # a 95 % interval: 57 of 60 expected, 50 is 4 standard errors below
    assert a12_interval([1.0, 2.0], [3.0, 4.0]) == (0.0, 0.0)
