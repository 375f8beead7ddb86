"""A study's tests against any algorithm (issue 26): ``--reference ALG``, and without H-CS-FA
the first algorithm listed, instead of "Tests: none".

Five seeds each, every FA run above every CS run in every metric: the exact two-sided
Mann-Whitney p of completely separated samples of 5 and 5 is 2 / C(10, 5) = 2/252, and A12
(FA > CS) is 1 (by the definitions, not by the code under test).
"""

import math

import pytest

from fourbar.experiments.report import analyse, write_report
from fourbar.experiments.study import default_reference
from tests.helpers import one_line_error, run_cli
from tests.test_report import fake_run


def _runs():
    fa = [fake_run("fa", s, 0.5 + 0.01 * s, 60.0 + s, [60.0 + s] * 3) for s in range(1, 6)]
    cs = [fake_run("cs", s, 0.1 + 0.01 * s, 20.0 + s, [20.0 + s] * 3) for s in range(1, 6)]
    return fa + cs


def test_without_hcsfa_the_first_algorithm_listed_is_the_reference():
    assert default_reference(["fa", "cs"]) == "fa"
    assert default_reference(["cs", "hcsfa", "fa"]) == "hcsfa"  # the paper's, as before


@pytest.mark.parametrize("reference, other, a12", [("fa", "cs", 1.0), ("cs", "fa", 0.0)])
def test_the_tests_compare_the_reference_with_each_other_algorithm(tmp_path, reference, other, a12):
    study = analyse(_runs(), reference=reference)
    (comparisons,) = [c.comparisons for c in study.cases]
    assert comparisons and all(t.algorithm == reference and t.other == other for t in comparisons)
    for t in comparisons:
        assert t.p == pytest.approx(2 / math.comb(10, 5), rel=1e-12)
        assert t.a12 == pytest.approx(a12)
    text = write_report(tmp_path, _runs(), figures=False, reference=reference)
    assert "Tests: none" not in text and f"{reference.upper()} against each algorithm" in text


def test_a_reference_that_is_not_in_the_study_is_one_line(capsys, tmp_path):
    argv = ("study", "--algorithms", "fa", "cs", "--reference", "hcsfa", "--seeds", "2", "--evaluations", "100")
    code, _, err = run_cli(capsys, *argv, "--out", tmp_path / "s")
    one_line_error(code, err, "the reference algorithm 'hcsfa' is not among the study's (fa, cs)")
    assert not (tmp_path / "s").exists()
