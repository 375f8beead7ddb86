"""`fourbar study` on a Dask LocalCluster: files, resume after an interruption, report."""

import csv
import io
import json
import os
import shutil
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import fourbar
from fourbar.cli import main
from fourbar.experiments import study
from fourbar.io import UsageError

TINY = dict(cases=(1, 3), algorithms=("fa", "cs", "hcsfa", "nsga2"), seeds=2, evaluations=300)


def _runs(out):
    return sorted((out / "runs").rglob("seed*.json"))


@pytest.mark.slow
def test_tiny_study_on_a_local_cluster_resumes_after_an_interruption(tmp_path, monkeypatch):
    out = tmp_path / "study"
    real = study.write_run_files
    written = []

    def interrupt_after_three(path, files):
        if len(written) == 3:
            raise KeyboardInterrupt  # as Ctrl-C (or `kill`) in the middle of the study
        written.append(path)
        real(path, files)

    monkeypatch.setattr(study, "write_run_files", interrupt_after_three)
    with pytest.raises(KeyboardInterrupt):
        study.run_study(out, **TINY)
    monkeypatch.setattr(study, "write_run_files", real)
    first = _runs(out)
    assert first == sorted(written) and len(first) == 3
    stamps = {p: p.stat().st_mtime_ns for p in first}
    # a run killed while being written leaves at most a temporary file; a damaged
    # result file is not trusted
    (first[0].parent / ".seed009.json.x.tmp").write_text("{")
    damaged = first[2]
    damaged.write_text('{"case": 1')

    class Log:
        text = ""

        def write(self, s):
            Log.text += s

        def flush(self):
            pass

    results = study.run_study(out, **TINY, log=Log())  # finished runs not run again: the stamps below
    assert "2 of 16 runs already in" in Log.text
    assert len(results) == 16 and len(_runs(out)) == 16
    for p in first[:2]:
        assert p.stat().st_mtime_ns == stamps[p]  # finished runs were not run again
    assert json.loads(damaged.read_text())["evaluations"] > 0  # the damaged one was
    for case, alg, seed in results:
        on_disk = fourbar.load_result(study.run_path(out, case, alg, seed))
        assert (on_disk["case"], on_disk["algorithm"], on_disk["seed"]) == (case, alg, seed)
        assert on_disk["termination"] == {"iterations": None, "evaluations": 300}
        assert on_disk["evaluations"] <= 300 and on_disk["archive"] and not on_disk["balanced"]
    report = (out / "report.md").read_text()
    for text in (
        "## Verdict",
        "## Case 1",
        "## Case 3",
        "Mann-Whitney",
        "H-CS-FA",
        "NSGA-II",
        "best balanced reduction",
        "figures/box_case3.png",
        "figures/convergence_case1.png",
    ):
        assert text in report
    for f in ("box_case1.png", "box_case3.png", "convergence_case1.png", "convergence_case3.png"):
        assert (out / "figures" / f).stat().st_size > 0
    # 2 runs against 2: the smallest exact two-sided p is 2 / C(4, 2) = 1/3, and the report says so
    assert report.count("smallest two-sided p any test here can give is 0.33") == 2
    assert report.count("**no difference can be significant at alpha = 0.05 in this case") == 2
    # summary.csv recomputed from the run files on disk
    summary = {
        (r["case"], r["algorithm"], r["metric"]): r
        for r in csv.DictReader(io.StringIO((out / "summary.csv").read_text()))
    }
    for case, alg, _ in results:
        runs = [json.loads(study.run_path(out, case, alg, s).read_text()) for s in (1, 2)]
        for metric, values in (
            ("hypervolume", [r["hypervolume"] for r in runs]),
            ("best balanced reduction %", [r["balanced_reduction_percent"] for r in runs]),
            (
                "smallest reduction of the reported design %",
                [min(r["reduction_percent"][n] for n in r["objective_names"]) for r in runs],
            ),
        ):
            row = summary[(str(case), alg, metric)]
            assert row["runs"] == "2"
            assert [float(row[k]) for k in ("q25", "median", "q75")] == pytest.approx(
                np.percentile(values, [25, 50, 75]), rel=1e-12, abs=0
            )
    assert json.loads((out / "study.json").read_text())["settings"]["evaluations"] == 300


def test_a_folder_with_other_settings_is_refused(tmp_path):
    out = tmp_path / "s"
    out.mkdir()
    (out / "study.json").write_text(
        json.dumps(
            {
                "settings": {
                    **study.study_settings(__import__("fourbar.mechanism").mechanism.builtin("b1"), 100, False, 2000)
                }
            }
        )
    )
    with pytest.raises(UsageError, match="other settings .*evaluations 100 -> 200"):
        study.run_study(out, cases=(3,), algorithms=("cs",), seeds=1, evaluations=200)


@pytest.mark.parametrize(
    "argv, match",
    [
        (["study", "--cases", "4", "--out", "x"], "invalid choice"),
        (["study", "--algorithms", "pso", "--out", "x"], "invalid choice"),
        (["study", "--seeds", "0", "--out", "x"], "must be a positive integer"),
        (["study", "--evaluations", "ten", "--out", "x"], "invalid int value"),
        (["study", "--cases", "3"], "required: --out"),
    ],
)
def test_study_usage_errors(capsys, argv, match):
    code = main(argv)
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and match in err[0], err


# ---------------------------------------------------------------- slow: real processes


def _fourbar(*args):
    return [sys.executable, "-m", "fourbar.cli", *args]


@pytest.mark.slow
def test_killed_study_resumes(tmp_path):
    """SIGKILL of `fourbar study` in the middle; the rerun finishes the rest only."""
    out = tmp_path / "study"
    argv = _fourbar(
        "study",
        "--cases",
        "3",
        "--algorithms",
        "cs",
        "fa",
        "--seeds",
        "12",
        "--evaluations",
        "6000",
        "--out",
        str(out),
        "--quiet",
    )
    proc = subprocess.Popen(argv, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.time() + 120
    while len(_runs(out)) < 4 and time.time() < deadline:
        time.sleep(0.2)
    os.killpg(proc.pid, signal.SIGKILL)  # the client, its cluster and its workers
    proc.wait()
    before = {p: p.stat().st_mtime_ns for p in _runs(out)}
    assert 4 <= len(before) < 24
    for p in before:
        json.loads(p.read_text())  # every file there is complete
    r = subprocess.run(argv, capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"{len(before)} of 24 runs already in" in r.stderr
    assert len(_runs(out)) == 24
    assert all(p.stat().st_mtime_ns == t for p, t in before.items())


@pytest.mark.slow
def test_study_on_a_separately_started_dask_cluster(tmp_path):
    dask = shutil.which("dask", path=os.path.dirname(sys.executable))
    if dask is None:
        pytest.skip("no dask command next to this Python")
    port = 18786
    sched = subprocess.Popen(
        [dask, "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    worker = subprocess.Popen(
        [
            dask,
            "worker",
            f"tcp://127.0.0.1:{port}",
            "--nworkers",
            "2",
            "--nthreads",
            "1",
            "--host",
            "127.0.0.1",
            "--no-dashboard",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        out = tmp_path / "ext"
        r = subprocess.run(
            _fourbar(
                "study",
                "--cases",
                "3",
                "--algorithms",
                "hcsfa",
                "nsga2",
                "--seeds",
                "2",
                "--evaluations",
                "500",
                "--scheduler",
                f"tcp://127.0.0.1:{port}",
                "--out",
                str(out),
                "--quiet",
            ),
            capture_output=True,
            text=True,
            timeout=180,
        )
        assert r.returncode == 0, r.stderr
        assert len(_runs(out)) == 4 and (out / "report.md").exists()
    finally:
        for p in (worker, sched):
            p.terminate()
            p.wait(timeout=30)


def test_a_workers_run_files_are_what_write_result_writes(tmp_path):
    # a study's worker sends the bytes of the run's two files; the client stores them as they are
    from fourbar.experiments.results import load_result, write_result
    from fourbar.mechanism import builtin

    spec = {
        "mechanism": builtin("b1"),
        "case": 3,
        "algorithm": "cs",
        "algorithm_class": None,
        "seed": 1,
        "evaluations": 125,
        "balanced": False,
        "archive_cap": 2000,
        "norm": "paper",
    }
    files = study.run_task_files(spec)
    sent = tmp_path / "sent" / "seed001.json"
    study.write_run_files(sent, files)
    direct = tmp_path / "direct" / "seed001.json"
    write_result(direct, study.run_task(spec), archive_float32=True)
    assert json.loads(sent.read_text())["arrays"] == "seed001.npz"
    runs = [load_result(p) for p in (sent, direct)]
    for r in runs:
        for k in ("wall_time_s", "archive_time_s", "run_time_s"):
            r.pop(k)
    assert runs[0] == runs[1] and len(runs[0]["archive"]) > 0
    with np.load(sent.with_suffix(".npz")) as a, np.load(direct.with_suffix(".npz")) as b:
        assert a.files == b.files and all(np.array_equal(a[k], b[k]) and a[k].dtype == b[k].dtype for k in a.files)
        assert a["archive_objectives"].dtype == np.float32
