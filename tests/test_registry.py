"""The algorithm registry: the guide's example algorithm runs through minimize and a whole run."""

import re
from pathlib import Path

import numpy as np
import pytest

from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin
from fourbar.optim import ALGORITHMS, Problem, Termination, minimize, register

GUIDE = Path(__file__).parents[1] / "docs" / "algorithms.md"


@pytest.fixture
def random_search():
    text = GUIDE.read_text()
    code = re.search(r"### Adding an algorithm.*?```python\n(.*?)```", text, re.S).group(1)
    namespace = {}
    exec(compile(code, str(GUIDE), "exec"), namespace)
    try:
        yield namespace["RandomSearch"]
    finally:
        ALGORITHMS.pop("rs", None)


def test_guide_example_is_short_and_registered(random_search):
    code = re.search(r"### Adding an algorithm.*?```python\n(.*?)```", GUIDE.read_text(), re.S).group(1)
    assert len(code.strip().splitlines()) < 40
    assert ALGORITHMS["rs"] is random_search


def test_registered_algorithm_runs_through_minimize_and_run_optimization(random_search):
    p = Problem([-1, -1], [1, 1], lambda X: (X**2).sum(axis=1), 1)
    res = minimize(p, "rs", Termination(evaluations=500), seed=3)
    assert res.evaluations == 500 and res.f[0] < 0.05  # P(no draw of 500 within 0.22 of 0) ~ 4e-9
    again = minimize(p, "rs", Termination(evaluations=500), seed=3)
    np.testing.assert_array_equal(res.x, again.x)
    r = run_optimization(builtin("b1"), 3, "rs", 1, evaluations=200)
    assert r["algorithm"] == "rs" and r["evaluations"] == 200 and r["archive"]
    assert min(r["reduction_percent"][n] for n in r["objective_names"]) >= 0  # x0 = the original


def test_register_refuses_what_is_not_an_algorithm():
    with pytest.raises(TypeError):
        register(object)
    with pytest.raises(ValueError, match="unknown algorithm"):
        minimize(Problem([0], [1], lambda X: X, 1), "no-such", 1)


def test_register_names_are_lower_case_identifiers_with_their_messages():
    from fourbar.optim import Algorithm

    class Walk(Algorithm):
        name = "walk"

    try:
        with pytest.raises(TypeError, match=r"^register\(\) takes a subclass of fourbar\.optim\.Algorithm$"):
            register(int)
        for bad in ["", "Walk", "two words", "1st", 3]:
            with pytest.raises(
                ValueError,
                match=r"^an algorithm's name must be a lower-case identifier, got " + re.escape(repr(bad)) + "$",
            ):
                register(Walk, bad)
        assert "walk" not in ALGORITHMS and "" not in ALGORITHMS
        assert register(Walk) is Walk and ALGORITHMS["walk"] is Walk  # its own name by default
        assert register(Walk, "walk_2") is Walk and ALGORITHMS["walk_2"] is Walk  # a given name wins
    finally:
        ALGORITHMS.pop("walk", None)
        ALGORITHMS.pop("walk_2", None)


def test_label_of_a_name_nobody_registered_is_the_name():
    from fourbar.optim.registry import label

    assert label("hcsfa") == "H-CS-FA" and label("nsga2") == "NSGA-II"
    assert label("not-registered") == "not-registered"
