"""What optimize and reproduce do with an output folder that already holds a run:
reuse the same finished run, run an interrupted one again, refuse another run unless
--force replaces it; and the time printed is the whole run's."""

import json

import pytest

from fourbar.experiments.reproduce import reproduce
from fourbar.io import UsageError
from tests.helpers import one_line_error, run_cli

RUN = ["optimize", "--case", "3", "--algorithm", "cs", "--evaluations", "1025", "--quiet"]


@pytest.fixture
def first(tmp_path, capsys):
    out = tmp_path / "run"
    code, text, _ = run_cli(capsys, *RUN, "--out", out)
    assert code == 0
    return out, text


def test_same_run_is_reused(first, capsys):
    out, _ = first
    before = (out / "result.json").read_bytes()
    code, text, _ = run_cli(capsys, *RUN, "--out", out)
    assert code == 0 and text.startswith(f"{out}/ holds this run, finished: not run again")
    assert (out / "result.json").read_bytes() == before


def test_another_run_is_refused_then_replaced_with_force(first, capsys):
    out, _ = first
    before = (out / "result.json").read_bytes()
    code, _, err = run_cli(capsys, *RUN, "--seed", 2, "--out", out)
    one_line_error(code, err, f"{out} holds another run (case 3, CS, seed 1, B1 at 300.0 rpm")
    assert (out / "result.json").read_bytes() == before  # untouched
    assert (out / "convergence.png").exists()
    # --force replaces it; a file the new run does not write does not linger
    code, text, _ = run_cli(
        capsys,
        "optimize",
        "--case",
        3,
        "--algorithm",
        "cs",
        "--iterations",
        0,
        "--quiet",
        "--seed",
        2,
        "--force",
        "--out",
        out,
    )
    assert code == 0
    r = json.loads((out / "result.json").read_text())
    assert r["seed"] == 2 and r["termination"] == {"iterations": 0, "evaluations": None}
    assert not (out / "convergence.png").exists()  # one point is no curve: not written, and the old one gone


def test_an_interrupted_same_run_runs_again(first, capsys):
    out, _ = first
    r = json.loads((out / "result.json").read_text())
    r["interrupted"] = True
    (out / "result.json").write_text(json.dumps(r))
    code, text, _ = run_cli(capsys, *RUN, "--out", out)
    assert code == 0 and "holds this run" not in text
    assert json.loads((out / "result.json").read_text())["interrupted"] is False


def test_printed_time_is_the_whole_run(first):
    out, text = first
    r = json.loads((out / "result.json").read_text())
    assert f"the whole run took {r['run_time_s']:.2f} s (the optimiser {r['wall_time_s']:.2f} s" in text
    assert r["run_time_s"] >= r["wall_time_s"]  # the whole contains the optimiser's part


def test_reproduce_reuses_refuses_and_replaces(tmp_path):
    results = reproduce(tmp_path, seed=1, iterations=0, figures=False)
    stamp = {f: (tmp_path / f / "result.json").read_bytes() for f, _ in results}
    again = reproduce(tmp_path, seed=1, iterations=0, figures=False)  # every run reused
    assert {f: (tmp_path / f / "result.json").read_bytes() for f, _ in again} == stamp
    with pytest.raises(UsageError, match="case1-fa holds another run .*seed 1.*--force to replace it"):
        reproduce(tmp_path, seed=2, iterations=0, figures=False)
    assert {f: (tmp_path / f / "result.json").read_bytes() for f, _ in again} == stamp  # nothing ran
    replaced = reproduce(tmp_path, seed=2, iterations=0, figures=False, force=True)
    assert all(r["seed"] == 2 for _, r in replaced)


def test_counterweights_do_not_overwrite_silently(first, capsys):
    out, _ = first
    code, _, err = run_cli(capsys, "optimize", "--case", 3, "--counterweights", "--out", out)
    one_line_error(code, err, "holds a result; give another --out, or --force to replace it")
    code, _, _ = run_cli(capsys, "optimize", "--case", 3, "--counterweights", "--force", "--out", out)
    assert code == 0
