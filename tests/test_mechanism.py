"""Mechanism files: the shipped example, defaults, and the scaled B1 box."""

from pathlib import Path

import numpy as np
import pytest

from fourbar import benchmark
from fourbar.io import UsageError, read_design_json
from fourbar.mechanism import builtin, load_bounds, load_mechanism

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def test_example_mechanism_is_b1():
    m = load_mechanism(EXAMPLES / "b1.toml")
    assert np.array_equal(m.original, benchmark.ORIGINAL)
    assert np.array_equal(m.bounds, benchmark.BOUNDS["b1"])
    assert m.rpm == 300.0 and dict(m.grid) == {"rpm": 300.0, "samples": 201, "duration": 0.2, "g": 9.81}
    assert np.array_equal(read_design_json(EXAMPLES / "b1_design.json"), benchmark.ORIGINAL)


def test_unlisted_bounds_follow_b1_rules_scaled_to_the_design(tmp_path):
    x = benchmark.original()
    x.update(L1=0.2, L2=0.8, L3=0.6, L4=0.7, m2=1.57, d2=0.4)  # B1 at twice the size
    f = tmp_path / "big.toml"
    f.write_text(
        "[design]\n"
        + "\n".join(f"{k} = {v!r}" for k, v in x.items())
        + "\n[bounds]\nm1 = [0.1, 0.3]\n[motion]\nrpm = 120\n"
    )
    m = load_mechanism(f, free_lengths=True)
    assert m.rpm == 120 and m.grid["duration"] == pytest.approx(0.5)
    b = dict(zip(["L1", "L2", "alpha1", "m1", "m2", "d2"], m.bounds[[0, 1, 4, 7, 8, 14]]))
    np.testing.assert_allclose(b["L1"], [0.18, 0.22])
    np.testing.assert_allclose(b["L2"], [0.72, 0.88])
    np.testing.assert_allclose(b["alpha1"], [-np.pi, np.pi])
    np.testing.assert_allclose(b["m1"], [0.1, 0.3])  # given
    np.testing.assert_allclose(b["m2"], [0.785, 3.925])  # 0.5 .. 2.5 x 1.57
    np.testing.assert_allclose(b["d2"], [0.0, 0.96])  # 0 .. 1.2 x L2


def test_a_users_design_keeps_its_lengths_unless_bounds_or_free_lengths_free_them(tmp_path):
    # issue 24: the default box of a design of one's own keeps the kinematics chosen; the
    # masses follow the B1 rules as before; B1's own design (examples/b1.toml) keeps B1's box
    x = benchmark.original()
    x.update(L1=0.2, L2=0.8, L3=0.6, L4=0.7, m2=1.57, d2=0.4)
    f = tmp_path / "big.toml"
    f.write_text("[design]\n" + "\n".join(f"{k} = {v!r}" for k, v in x.items()) + "\n[bounds]\nL3 = [0.55, 0.65]\n")
    m = load_mechanism(f)
    np.testing.assert_array_equal(m.bounds[[0, 1, 3]], [[0.2, 0.2], [0.8, 0.8], [0.7, 0.7]])
    np.testing.assert_array_equal(m.bounds[2], [0.55, 0.65])  # listed: as given
    np.testing.assert_allclose(m.bounds[8], [0.785, 3.925])  # m2: 0.5 .. 2.5 x 1.57, as before
    assert np.array_equal(load_mechanism(EXAMPLES / "b1_counterweights.toml").bounds, benchmark.BOUNDS["b1"])


def test_builtin_boxes_and_bad_names():
    assert builtin("b1-wide").bounds_name == "b1-wide"
    with pytest.raises(UsageError, match="bounds b2 are the slider-crank's; the four-bar's are b1 / b1-wide"):
        load_bounds("b2")
    with pytest.raises(UsageError, match="file not found"):
        load_bounds("b3")


def test_the_command_line_keeps_a_users_lengths_and_frees_them_when_asked(tmp_path, capsys):
    import json

    from tests.helpers import run_cli

    x = benchmark.original()
    x.update(L1=0.11, L4=0.36)
    f = tmp_path / "mine.json"
    f.write_text(json.dumps(x))
    for free, box in (((), [0.11, 0.11]), (("--free-lengths",), [0.099, 0.121])):
        out = tmp_path / f"run{len(free)}"
        argv = ("optimize", "--design", f, "--case", "3", "--algorithm", "cs", "--evaluations", 60, "--quiet")
        code, text, err = run_cli(capsys, *argv, *free, "--out", out)
        assert code == 0, err
        r = json.loads((out / "result.json").read_text())
        np.testing.assert_allclose(r["bounds_box"]["L1"], box)
        assert ("lengths kept" in r["bounds"]) == (not free)
