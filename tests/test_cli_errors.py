"""Bad input found in review: unwritable outputs, odd mechanism files, budgets that do
not cover a population, zero iterations, an edited mechanism under an old study."""

import pytest

from fourbar import benchmark
from fourbar.cli import main
from fourbar.experiments import study
from fourbar.experiments.reproduce import reproduce
from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin


def error_line(capsys, argv, match):
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("fourbar: error:"), err
    assert match in err[0], err[0]


@pytest.mark.parametrize(
    "argv, match",
    [
        (["simulate", "--csv", "/proc/fourbar/x.csv"], "/proc/fourbar/x.csv: cannot write here"),
        (["simulate", "--plot", "/proc/fourbar/x.png"], "/proc/fourbar/x.png: cannot write here"),
        (["optimize", "--case", "3", "--out", "/proc/fourbar"], "/proc/fourbar"),
        (["reproduce", "--iterations", "1", "--out", "/proc/fourbar"], "/proc/fourbar"),
        (
            ["optimize", "--case", "3", "--evaluations", "3", "--out", "unused"],
            "budget of 3 does not cover the initial population (25)",
        ),
        (
            ["optimize", "--case", "3", "--algorithm", "nsga2", "--evaluations", "50", "--out", "unused"],
            "does not cover the initial population (100)",
        ),
        (
            ["study", "--algorithms", "nsga2", "--evaluations", "50", "--seeds", "1", "--out", "unused"],
            "does not cover the initial population (100)",
        ),
        (  # it would return the original design, searched nothing
            [
                "optimize",
                "--case",
                "3",
                "--balanced",
                "--algorithm",
                "convex",
                "--evaluations",
                "60",
                "--out",
                "unused",
            ],
            "convex: 60 evaluations leave no generation (the original, then 60 per start): give at least 61 evaluations",
        ),
    ],
)
def test_one_line_errors(capsys, argv, match):
    error_line(capsys, argv, match)


def test_motion_must_be_a_table(capsys, tmp_path):
    f = tmp_path / "m.toml"
    f.write_text("motion = 5\n[design]\n" + "\n".join(f"{k} = {v!r}" for k, v in benchmark.original().items()))
    error_line(capsys, ["simulate", "--mechanism", str(f)], "[motion] must be a table")


def test_reproduce_zero_iterations_means_zero(tmp_path):
    results = reproduce(tmp_path, seed=1, iterations=0, figures=False)
    for _, r in results:
        assert r["iterations"] == 0 and r["termination"] == {"iterations": 0, "evaluations": None}


def test_study_does_not_reuse_runs_of_an_edited_mechanism():
    mech = builtin("b1")
    st = study.study_settings(mech, 1000, False, 2000)
    r = run_optimization(mech, 3, "cs", 1, evaluations=1000)
    assert study.matches(r, 3, "cs", 1, st)
    edited = type(mech)(mech.name, mech.original * 1.01, mech.bounds, mech.bounds_name, mech.rpm)
    assert not study.matches(r, 3, "cs", 1, study.study_settings(edited, 1000, False, 2000))
