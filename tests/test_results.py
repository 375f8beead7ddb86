"""Result files: result.json with its archive and history in an .npz beside it; both layouts load."""
import json

import numpy as np
import pytest

import fourbar
from fourbar import run
from fourbar.io import atomic_write_json
from fourbar.mechanism import builtin
from fourbar.results import arrays_path, write_result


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
    assert not run.same_run({"interrupted": False}, {})  # no arrays, no archive: not a finished run
