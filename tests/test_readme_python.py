"""The Python examples run as written: the README's one, and the evaluator, optimiser,
scipy and pymoo blocks of docs/python.md."""

import re
from pathlib import Path

import numpy as np

ROOT = Path(__file__).parents[1]
README = ROOT / "README.md"
GUIDE = ROOT / "docs" / "python.md"


def readme_blocks():
    section = re.search(r"^## From Python\n(.*?)^## ", README.read_text(), re.S | re.M).group(1)
    return re.findall(r"```python\n(.*?)```", section, re.S)


def blocks():
    return re.findall(r"```python\n(.*?)```", GUIDE.read_text(), re.S)


def test_readme_has_one_example_and_it_runs(capsys):
    code = readme_blocks()
    assert len(code) == 1
    ns = {"__name__": "__readme__"}
    exec(compile(code[0], "README.md", "exec"), ns)
    assert ns["F"].shape == (2, 12) and capsys.readouterr().out.strip()


def test_section_has_the_examples():
    code = blocks()
    assert len(code) >= 4
    assert any("differential_evolution" in c for c in code) and any("MOEAD" in c for c in code)
    assert any("fourbar.optim import" in c and "minimize(p" in c for c in code)


def run(k):
    ns = {"__name__": "__readme__"}
    exec(compile(blocks()[k], f"docs/python.md block {k}", "exec"), ns)
    return ns


def test_evaluator_block(capsys):
    ns = run(0)
    assert ns["F"].shape == (2, 12) and capsys.readouterr().out.strip()


def test_minimize_block():
    ns = run(1)
    res, p = ns["res"], ns["p"]
    # x0 = the original (all ratios 1) and the paper's strict rule: never worse than it
    assert res.evaluations <= 2525 and np.all(res.f <= 1.0)
    np.testing.assert_array_equal(p(res.x), res.f)


def test_scipy_block():
    ns = run(2)
    r, p = ns["r"], ns["p"]
    assert r.fun == p.scipy_objective(r.x) and np.isfinite(r.fun)
    assert r.nfev <= (20 + 1) * 10 * 16  # scipy's documented budget: (maxiter + 1) * popsize * d
    # the block's count of designs (issue 26: nfev counts the vectorised calls): the columns seen
    from scipy.optimize import differential_evolution

    seen = []

    def counted(X):
        seen.append(1 if np.ndim(X) == 1 else np.shape(X)[1])
        return p.scipy_objective(X)

    again = differential_evolution(counted, p.bounds, vectorized=True, updating="deferred", maxiter=20, popsize=10,
                                   seed=1, polish=False)  # fmt: skip
    assert again.fun == r.fun and sum(seen) == 10 * len(p.bounds) * (r.nit + 1)


def test_pymoo_moead_block():
    ns = run(3)
    res, p = ns["res"], ns["p"]
    assert res.F.ndim == 2 and res.F.shape[1] == 3
    np.testing.assert_allclose(p(res.X), res.F, rtol=0, atol=0)  # pymoo saw fourbar's values
