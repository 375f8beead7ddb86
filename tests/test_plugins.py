"""A user's algorithm, registered in their own file, runs through `fourbar optimize` and `fourbar study`."""

import json
import subprocess
import sys
import textwrap

import pytest

import fourbar

PLUGIN = textwrap.dedent("""
    import numpy as np
    from types import SimpleNamespace
    from fourbar.optim import Algorithm, register

    @register
    class UserRandomSearch(Algorithm):
        name, label = "userrs", "user random search"

        def __init__(self, n=20):
            self.n = int(n)

        def initial_evaluations(self):
            return self.n

        def evaluations_per_generation(self):
            return self.n

        def setup(self, ctx):
            U = ctx.initial_population(self.n)
            return SimpleNamespace(U=U, F=ctx.evaluate(U))

        def step(self, ctx, state, generation):
            U = ctx.rng.random((self.n, ctx.d))
            state.U, state.F = U, ctx.evaluate(U)
""")


def fourbar_cli(*argv, cwd, timeout=600):
    return subprocess.run(
        [sys.executable, "-m", "fourbar.cli", *argv], capture_output=True, text=True, cwd=cwd, timeout=timeout
    )


@pytest.fixture
def plugin(tmp_path):
    # outside any importable package, in another folder than the run's: loaded by path
    (tmp_path / "plug").mkdir()
    path = tmp_path / "plug" / "my_algorithms.py"
    path.write_text(PLUGIN)
    return path


@pytest.mark.slow  # a subprocess run: 6 s
def test_user_algorithm_through_optimize(plugin, tmp_path):
    p = fourbar_cli(
        "optimize",
        "--plugin",
        str(plugin),
        "--case",
        "3",
        "--algorithm",
        "userrs",
        "--evaluations",
        "200",
        "--quiet",
        "--out",
        str(tmp_path / "run"),
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    r = fourbar.load_result(tmp_path / "run" / "result.json")  # the archive is in the .npz beside it
    assert r["algorithm"] == "userrs" and r["evaluations"] == 200 and r["archive"] and r["hypervolume"] > 0
    assert "user random search" in p.stdout


@pytest.mark.slow  # a Dask cluster: 9 s
def test_user_algorithm_through_study_on_dask_workers(plugin, tmp_path):
    out = tmp_path / "study"
    p = fourbar_cli(
        "study",
        "--plugin",
        str(plugin),
        "--cases",
        "3",
        "--algorithms",
        "userrs",
        "cs",
        "--seeds",
        "2",
        "--evaluations",
        "200",
        "--workers",
        "1",
        "--quiet",
        "--out",
        str(out),
        cwd=tmp_path,
    )
    assert p.returncode == 0, p.stderr
    for seed in (1, 2):
        r = json.loads((out / "runs" / "case3" / "userrs" / f"seed{seed:03d}.json").read_text())
        assert r["algorithm"] == "userrs" and r["evaluations"] == 200 and r["seed"] == seed
    assert (out / "report.md").exists()


@pytest.mark.parametrize(
    "spec, match", [("missing.py", "plugin file not found"), ("no_such_module_xyz", "No module named")]
)
def test_bad_plugin_is_one_line(tmp_path, spec, match):
    p = fourbar_cli("optimize", "--plugin", spec, "--case", "3", "--out", str(tmp_path / "o"), cwd=tmp_path)
    assert p.returncode == 2 and match in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_unknown_algorithm_without_the_plugin(tmp_path):
    p = fourbar_cli("optimize", "--case", "3", "--algorithm", "userrs", "--out", str(tmp_path / "o"), cwd=tmp_path)
    assert p.returncode == 2 and "invalid choice" in p.stderr
