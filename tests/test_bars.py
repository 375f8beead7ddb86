"""Links given as bars of a section and a material (``[bars]``, issue 24 item 1).

Expected values: a uniform rectangular bar of length L, width w, thickness t, density rho
from its base joint has m = rho w t L, its centre at L/2 on the link line and
J = m (L^2 + w^2) / 12 about it (written out in tests/test_fixed_parts.py's ``bar``).
"""

from pathlib import Path

import numpy as np
import pytest

from fourbar.balancing.counterweights import load_counterweights
from fourbar.io import UsageError
from fourbar.mechanism import load_mechanism
from tests.test_fixed_parts import LENGTHS, bars

EXAMPLE = Path(__file__).parents[1] / "examples" / "crank_rocker_tool.toml"
LENGTHS_TOML = "[design]\n" + "".join(f"L{k} = {v}\n" for k, v in enumerate(LENGTHS, 1))


def _file(tmp_path, text):
    path = tmp_path / "m.toml"
    path.write_text(text)
    return path


def test_bars_give_the_links_of_their_section(tmp_path):
    mech = load_mechanism(_file(tmp_path, LENGTHS_TOML + "[bars]\nwidth = 0.030\nthickness = 0.008\n"))
    np.testing.assert_allclose(mech.original, bars(), rtol=1e-14, atol=0)
    # the example file is the designer: these bars, with a tool as a fixed part
    np.testing.assert_allclose(load_mechanism(EXAMPLE).original, bars(), rtol=1e-14, atol=0)


def test_some_links_bars_the_others_as_numbers(tmp_path):
    x = bars()
    crank = "".join(f"{n} = {float(v)!r}\n" for n, v in zip(("alpha1", "m1", "J1", "d1"), x[[4, 7, 10, 13]]))
    text = LENGTHS_TOML + crank + "[bars]\nlinks = [2, 3]\nwidth = [1, 0.030, 0.030]\nthickness = 0.008\n"
    np.testing.assert_allclose(load_mechanism(_file(tmp_path, text)).original, x, rtol=1e-14, atol=0)


@pytest.mark.parametrize(
    "table, message",
    [
        ("width = 0.03\nthickness = 0.008\n[design2]\n", "unknown table"),
        ("widht = 0.03\nthickness = 0.008\n", "unknown key 'widht'"),
        ("thickness = 0.008\n", "needs width"),
        ("width = 30\nthickness = 8\n", "width of link 1 = 30 m is not below its length"),
        ("width = -0.03\nthickness = 0.008\n", "positive number"),
        ("width = 0.03\nthickness = 0.008\nlinks = [4]\n", "links must be"),
    ],
)
def test_bad_bars_are_one_line_errors(tmp_path, table, message):
    with pytest.raises(UsageError, match=message):
        load_mechanism(_file(tmp_path, LENGTHS_TOML + "[bars]\n" + table))


def test_a_bar_given_twice_is_refused(tmp_path):
    with pytest.raises(UsageError, match=r"link 1 is a bar of \[bars\].*gives m1"):
        load_mechanism(_file(tmp_path, LENGTHS_TOML + "m1 = 0.15\n[bars]\nwidth = 0.03\nthickness = 0.008\n"))


def test_the_slider_crank_has_no_bars(tmp_path):
    text = '[linkage]\ntype = "slider-crank"\n[design]\nL1 = 0.1\n[bars]\nwidth = 0.03\nthickness = 0.008\n'
    with pytest.raises(UsageError, match=r"\[bars\] is for the four-bar"):
        load_mechanism(_file(tmp_path, text))


def test_counterweight_arms_take_the_bars_section():
    spec = load_counterweights(EXAMPLE, load_mechanism(EXAMPLE))
    for p in spec.links:
        assert spec.arm_mass_per_length[p - 1] == pytest.approx(7850 * 0.030 * 0.008, rel=1e-14)
        assert spec.arm_width[p - 1] == 0.030


@pytest.mark.slow  # a branch and bound: 3 s
def test_counterweights_on_the_bars_alone_are_certified_within_the_ideal_limit(tmp_path):
    # the designer's bars without the tool, counterweights on links 1 and 3: the ideal
    # program's tie-break failed in Clarabel on it (Dec 20), which failed the whole run;
    # the pairs on arms are one of the ideal set's distributions, so their bound is below it
    from fourbar.balancing.counterweights import solve_counterweights

    text = LENGTHS_TOML + "[bars]\nwidth = 0.030\nthickness = 0.008\n"
    text += "[counterweights]\nlinks = [1, 3]\nmax_mass = [0.3, 0.6]\nradius = [0.08, 0.2]\n"
    path = _file(tmp_path, text)
    mech = load_mechanism(path)
    spec = load_counterweights(path, mech)
    ideal = solve_counterweights(mech, 3, spec=spec, ideal=True)
    pairs = solve_counterweights(mech, 3, spec=spec)
    assert ideal.bound <= pairs.bound + 1e-9 and pairs.bound <= pairs.value <= pairs.bound + 1e-4 + 1e-12
    assert pairs.value < 1.0  # the counterweights do reduce the shaking force and moment
