"""Result files: result.json with its archive and history in an .npz beside it; both layouts load."""

import json

import numpy as np
import pytest

import fourbar
from fourbar.experiments import identity, run
from fourbar.experiments.results import arrays_path, write_result
from fourbar.io import atomic_write_json
from fourbar.mechanism import builtin


@pytest.fixture(scope="module")
def result():
    return run.run_optimization(builtin("b1"), 1, "cs", 2, iterations=6)


def test_new_layout_round_trips_and_the_json_is_small(result, tmp_path):
    path = tmp_path / "runs" / "seed002.json"
    write_result(path, result)
    on_disk = json.loads(path.read_text())
    assert on_disk["arrays"] == "seed002.npz" and arrays_path(path).is_file()
    assert "archive" not in on_disk and "history" not in on_disk
    # what the JSON loader of strict JSON gives for the whole result (inf -> None)
    expected = json.loads(json.dumps(result, allow_nan=True).replace("Infinity", "null"))
    assert fourbar.load_result(path) == expected
    assert len(result["archive"]) > 10 and len(result["history"]) == 7
    # NumPy reads the tables directly, with their column names
    with np.load(arrays_path(path)) as z:
        names = list(z["objective_names"])
        assert names == result["objective_names"]
        F = z["archive_objectives"]
        assert F.shape == (len(result["archive"]), 8)
        assert F[3].tolist() == [result["archive"][3]["objectives"][n] for n in names]
        assert z["history_evaluations"].tolist() == [h["evaluations"] for h in result["history"]]


def test_old_layout_still_loads(result, tmp_path):
    atomic_write_json(tmp_path / "result.json", result)  # as every result was written before the .npz
    expected = json.loads((tmp_path / "result.json").read_text())
    assert fourbar.load_result(tmp_path) == expected and expected["archive"]


def test_missing_or_foreign_arrays_fail_clearly(result, tmp_path):
    path = tmp_path / "result.json"
    write_result(path, result)
    other = dict(result, objective_names=list(reversed(result["objective_names"])))
    write_result(tmp_path / "other.json", other)
    arrays_path(tmp_path / "other.json").replace(arrays_path(path))
    with pytest.raises(ValueError, match="other objectives"):
        fourbar.load_result(path)
    arrays_path(path).unlink()
    with pytest.raises(FileNotFoundError):
        fourbar.load_result(path, arrays=False)
    assert not identity.same_run({"interrupted": False}, {})  # no arrays, no archive: not a finished run


def test_convergence_lists_live_in_the_npz_and_come_back_without_the_archive(result, tmp_path):
    path = tmp_path / "result.json"
    write_result(path, result)
    on_disk = json.loads(path.read_text())
    assert set(on_disk["convergence"]) == {"hypervolume"}  # the checkpoints stay readable in the JSON
    with np.load(arrays_path(path)) as z:
        assert z["convergence_evaluations"].tolist() == result["convergence"]["evaluations"]
        assert z["convergence_balanced_ratio"].tolist() == result["convergence"]["balanced_ratio"]
    slim = fourbar.load_result(path, arrays=False)  # what a study's resume and report read
    assert slim["convergence"] == result["convergence"] and "archive" not in slim


def test_float32_archive_is_the_rounded_archive_inside_the_box(result, tmp_path):
    path = tmp_path / "seed001.json"
    write_result(path, result, archive_float32=True)
    write_result(tmp_path / "double.json", result)
    assert arrays_path(path).stat().st_size < 0.7 * arrays_path(tmp_path / "double.json").stat().st_size
    back = fourbar.load_result(path)
    expected = json.loads(json.dumps(result, allow_nan=True).replace("Infinity", "null"))
    assert {k: v for k, v in back.items() if k != "archive"} == {k: v for k, v in expected.items() if k != "archive"}
    assert len(back["archive"]) == len(result["archive"])
    for got, want in zip(back["archive"], result["archive"]):
        for n, v in want["design"].items():
            lo, hi = result["bounds_box"][n]
            # the nearest float32 (NumPy's rounding), then onto the bound if it stepped over it
            assert got["design"][n] == min(max(float(np.float32(v)), lo), hi)
            assert got["design"][n] == pytest.approx(v, rel=2**-24, abs=0)
        for n, v in want["objectives"].items():
            assert got["objectives"][n] == float(np.float32(v))
    on_bound = [(m["design"][n], result["bounds_box"][n]) for m in back["archive"] for n in m["design"]]
    assert all(lo <= v <= hi for v, (lo, hi) in on_bound)


def test_a_result_written_before_the_convergence_moved_still_loads(result, tmp_path):
    """The layout of the first .npz files: float64 archive, convergence lists in the JSON."""
    from fourbar.experiments.results import _npz_bytes, _tables
    from fourbar.io import atomic_write_bytes

    tables = _tables(result)
    old = {k: v for k, v in tables.items() if not k.startswith("convergence_")}
    atomic_write_bytes(tmp_path / "result.npz", _npz_bytes(old))
    slim = {k: v for k, v in result.items() if k not in ("archive", "history")} | {"arrays": "result.npz"}
    atomic_write_json(tmp_path / "result.json", slim)
    expected = json.loads(json.dumps(result, allow_nan=True).replace("Infinity", "null"))
    assert fourbar.load_result(tmp_path) == expected
    assert fourbar.load_result(tmp_path, arrays=False)["convergence"] == expected["convergence"]
