"""Statistics of a study: two-sample comparisons across seeds and their correction.

Every measure compared here is "larger is better". A run without a value (NaN)
ranks below every run with one, so a failing algorithm cannot look better by
losing its bad runs.

* :func:`mann_whitney`: two-sided Mann-Whitney U (``scipy.stats.mannwhitneyu``);
  the exact null distribution whenever a sample has at most 8 values (scipy's own
  threshold), the normal approximation otherwise.
* :func:`vargha_delaney_a12`: the effect size A12 = P(a > b) + P(a = b) / 2, and
  :func:`a12_interval` its percentile-bootstrap confidence interval (seeded: the same
  runs give the same interval, bit for bit).
* :func:`kruskal_wallis`: the omnibus test across every algorithm of a case and measure
  (``scipy.stats.kruskal``): whether any differs, before the pairwise tests say which.
* :func:`holm`: Holm-Bonferroni adjusted p-values of a family of tests.
* :func:`smallest_p`: the smallest two-sided p a test of samples of these sizes can
  give at all: with 3 runs against 3 it is 2 / C(6, 3) = 0.1, so no difference can
  be significant at 0.05 whatever the data.
* :class:`Comparison`: one test as a record (sizes, medians, U, p, Holm-adjusted p,
  A12, direction, significance); :func:`compare` and :func:`holm_family` make them.

scipy is imported when a test is computed, not when this module is imported.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from dataclasses import dataclass

import numpy as np

#: scipy's threshold: its exact distribution of U is used when a sample is this small.
EXACT_MAX_SIZE = 8


def _ranked(values) -> np.ndarray:
    """(n,) float64 with NaN as -inf: a missing value ranks last."""
    v = np.asarray(values, dtype=np.float64)
    return np.where(np.isnan(v), -np.inf, v)


def quartiles(values) -> tuple[float, float, float]:
    """(25th percentile, median, 75th percentile) of (n,) values, numpy's linear rule.

    NaN in all three when there is no value or any value is not finite: a summary
    of the runs that happen to have a value would hide the others.
    """
    v = np.asarray(values, dtype=np.float64)
    if len(v) == 0 or not np.all(np.isfinite(v)):
        return (math.nan, math.nan, math.nan)
    lo, med, hi = np.percentile(v, [25, 50, 75])
    return (float(lo), float(med), float(hi))


def vargha_delaney_a12(a, b) -> float:
    """A12 = P(a > b) + P(a = b) / 2 over all pairs of the samples; 0.5: no tendency.

    ``a`` (n,), ``b`` (m,); NaN ranks last. NaN when a sample is empty.
    """
    a, b = _ranked(a), _ranked(b)
    if len(a) == 0 or len(b) == 0:
        return math.nan
    greater = np.sum(a[:, None] > b[None, :])
    ties = np.sum(a[:, None] == b[None, :])
    return float((greater + 0.5 * ties) / (len(a) * len(b)))


#: Resamples and seed of :func:`a12_interval`.
BOOTSTRAP_RESAMPLES = 2000
BOOTSTRAP_SEED = 20261220


def a12_interval(a, b, level: float = 0.95, resamples: int = BOOTSTRAP_RESAMPLES) -> tuple[float, float]:
    """Percentile-bootstrap ``level`` interval of :func:`vargha_delaney_a12` of ``a`` (n,)
    against ``b`` (m,): both samples resampled with replacement, independently,
    ``resamples`` times from a fixed seed. (nan, nan) when a sample is empty."""
    a, b = _ranked(a), _ranked(b)
    if len(a) == 0 or len(b) == 0:
        return math.nan, math.nan
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    A = a[rng.integers(0, len(a), size=(resamples, len(a)))]
    B = b[rng.integers(0, len(b), size=(resamples, len(b)))]
    greater = (A[:, :, None] > B[:, None, :]).sum(axis=(1, 2))
    ties = (A[:, :, None] == B[:, None, :]).sum(axis=(1, 2))
    values = (greater + 0.5 * ties) / (len(a) * len(b))
    lo, hi = np.percentile(values, [50 * (1 - level), 50 * (1 + level)])
    return float(lo), float(hi)


def kruskal_wallis(samples) -> tuple[float, float]:
    """Kruskal-Wallis H test of two or more samples (each (n_k,)): (H, p). NaN ranks last;
    samples that are all one value give (0, 1); fewer than two non-empty samples (nan, nan)."""
    from scipy.stats import kruskal

    groups = [_ranked(s) for s in samples if len(s)]
    if len(groups) < 2:
        return math.nan, math.nan
    values = np.concatenate(groups)
    if np.all(values == values[0]):
        return 0.0, 1.0
    ranks_ok = [np.where(np.isinf(g), np.min(values[np.isfinite(values)], initial=0.0) - 1.0, g) for g in groups]
    res = kruskal(*ranks_ok)
    return float(res.statistic), float(res.pvalue)


def mann_whitney(a, b) -> tuple[float, float]:
    """Two-sided Mann-Whitney U test of samples ``a`` (n,) and ``b`` (m,): (U, p).

    U is scipy's statistic of ``a``: the pairs with a > b, plus half the ties.
    NaN ranks last. The exact method is used whenever a sample has at most
    :data:`EXACT_MAX_SIZE` values, ties or not: scipy's ``"auto"`` would switch to
    the normal approximation on ties, which gives p = 0.047 for 3 tied runs against
    3, below :func:`smallest_p`'s bound of 0.1. Identical samples give p = 1.
    (nan, nan) when a sample is empty.
    """
    from scipy.stats import mannwhitneyu

    a, b = _ranked(a), _ranked(b)
    if len(a) == 0 or len(b) == 0:
        return math.nan, math.nan
    if np.all(a == a[0]) and np.all(b == a[0]):
        return 0.5 * len(a) * len(b), 1.0
    method = "exact" if min(len(a), len(b)) <= EXACT_MAX_SIZE else "asymptotic"
    res = mannwhitneyu(a, b, alternative="two-sided", method=method)
    return float(res.statistic), float(res.pvalue)


def smallest_p(n: int, m: int) -> float:
    """The smallest two-sided p that :func:`mann_whitney` can give for sizes n and m.

    That of completely separated samples: 2 / C(n + m, n) (at most 1) where the
    exact method applies, whatever the ties; the normal approximation's value
    for untied samples otherwise (samples of more than 8 values each, where this
    bound is far below any usual alpha). NaN when a sample is empty.
    """
    if n < 1 or m < 1:
        return math.nan
    return mann_whitney(np.arange(n, dtype=np.float64) + m, np.arange(m, dtype=np.float64))[1]


def holm(pvalues) -> np.ndarray:
    """Holm-Bonferroni adjusted p-values, (k,) in, (k,) out, in the input's order.

    With the m finite p-values sorted, p_(1) <= ... <= p_(m), the adjusted
    p_(i) is max over j <= i of min(1, (m - j + 1) p_(j)). NaN stays NaN and does
    not count in m.
    """
    p = np.asarray(pvalues, dtype=np.float64)
    out = np.full_like(p, np.nan)
    finite = np.flatnonzero(np.isfinite(p))
    order = finite[np.argsort(p[finite], kind="stable")]
    running = 0.0
    for k, i in enumerate(order):
        running = max(running, min(1.0, (len(order) - k) * p[i]))
        out[i] = running
    return out


def runs_needed(tests: int, alpha: float, largest: int = 100) -> int | None:
    """The fewest runs per algorithm (equal sizes) with which the smallest Holm-adjusted p
    of a family of ``tests`` tests, ``tests`` x :func:`smallest_p` (n, n), is below alpha.

    None when not reached at ``largest`` runs.
    """
    for n in range(2, largest + 1):
        if tests * smallest_p(n, n) < alpha:
            return n
    return None


@dataclass(frozen=True)
class Comparison:
    """One two-sided Mann-Whitney U test of ``algorithm`` against ``other`` on ``metric``.

    Larger is better. ``direction`` is the sign of A12 - 1/2: +1 when the runs of
    ``algorithm`` tend to be larger (better) than those of ``other``, -1 when
    smaller, 0 when neither. ``p_holm`` is the Holm-adjusted p within the family the
    test belongs to (NaN until :func:`holm_family` sets it); ``significant`` is
    ``p_holm < alpha``.
    """

    metric: str
    algorithm: str
    other: str
    n: int
    n_other: int
    median: float
    median_other: float
    u: float
    p: float
    a12: float
    direction: int
    p_holm: float = math.nan
    significant: bool = False
    a12_low: float = math.nan
    a12_high: float = math.nan

    @property
    def outcome(self) -> str:
        """ "better" or "worse" (``algorithm`` than ``other``) when significant, else "n.s."."""
        if not self.significant or self.direction == 0:
            return "n.s."
        return "better" if self.direction > 0 else "worse"


def compare(metric: str, algorithm: str, values, other: str, other_values) -> Comparison:
    """Test ``values`` (n,) of ``algorithm`` against ``other_values`` (m,) of ``other``."""
    u, p = mann_whitney(values, other_values)
    a12 = vargha_delaney_a12(values, other_values)
    a12_low, a12_high = a12_interval(values, other_values)
    direction = 0 if not np.isfinite(a12) else int(np.sign(a12 - 0.5))
    return Comparison(
        metric=metric,
        algorithm=algorithm,
        other=other,
        n=len(values),
        n_other=len(other_values),
        median=quartiles(values)[1],
        median_other=quartiles(other_values)[1],
        u=u,
        p=p,
        a12=a12,
        direction=direction,
        a12_low=a12_low,
        a12_high=a12_high,
    )


def holm_family(comparisons, alpha: float) -> list[Comparison]:
    """The comparisons of one family with ``p_holm`` and ``significant`` set (same order)."""
    comparisons = list(comparisons)
    adjusted = holm([c.p for c in comparisons])
    return [
        dataclasses.replace(c, p_holm=float(pa), significant=bool(np.isfinite(pa) and pa < alpha))
        for c, pa in zip(comparisons, adjusted)
    ]


def pointwise_quartiles(curves) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(25th percentile, median, 75th percentile) at each point of (k, g) curves, NaN ignored.

    Three (g,) arrays; NaN where no curve has a value (without a warning).
    """
    C = np.asarray(curves, dtype=np.float64)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # "All-NaN slice": the NaN is the answer
        lo, med, hi = np.nanpercentile(C, [25, 50, 75], axis=0)
    return lo, med, hi
