"""The certificate of a design at its lengths: D from the Newton-Euler oracle, B >= D."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from fourbar import mechanism
from fourbar.balancing.certificate import mechanism_certificate
from fourbar.balancing.errors import BalancingError
from fourbar.balancing.mass_distribution import solve_mass_distribution
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import layout_or_reference

MECH = mechanism.builtin("b1")
F0 = ne.objectives(MECH.original)
LAYOUT = layout_or_reference()
NAMES = ("F_shx", "F_shy", "M_sh")
IDX = [9, 10, 11]


def _certify(x):
    return mechanism_certificate(x, NAMES, MECH, layout=LAYOUT)


@settings(max_examples=25, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=16, max_size=16))
def test_design_percent_is_the_oracles_and_never_above_the_bound(unit):
    b = MECH.bounds
    x = b[:, 0] + np.asarray(unit) * (b[:, 1] - b[:, 0])
    c = _certify(x)
    D = 100 * (1 - np.max(ne.objectives(x)[IDX] / F0[IDX]))
    assert c["design_percent"] == pytest.approx(D, rel=1e-9, abs=1e-9)
    assert c["bound_percent"] >= c["design_percent"]
    assert c["gap_points"] == pytest.approx(c["bound_percent"] - c["design_percent"], abs=1e-12)
    assert c["geometry"] == {f"L{k + 1}": float(x[k]) for k in range(4)}


def test_original_design_has_zero_reduction_and_the_optimum_zero_gap():
    c = _certify(MECH.original)
    assert c["design_percent"] == pytest.approx(0.0, abs=1e-12)
    r = solve_mass_distribution(LAYOUT, MECH.original[:4], IDX, F0[IDX], MECH.bounds, grid=MECH.grid)
    best = _certify(r.design)
    assert best["gap_points"] < 1e-4
    assert best["bound_percent"] == pytest.approx(c["bound_percent"], abs=1e-6)  # same lengths


def test_an_unassemblable_design_has_no_certificate():
    x = MECH.original.copy()
    x[:4] = (0.1, 0.1, 0.1, 0.5)
    with pytest.raises(BalancingError, match="assembled"):
        _certify(x)


def test_the_bound_is_taken_at_the_designs_own_lengths():
    x = MECH.original.copy()
    x[:4] = (0.09, 0.36, 0.27, 0.385)  # a corner of B1's length box
    c = _certify(x)
    at_corner = solve_mass_distribution(LAYOUT, x[:4], IDX, F0[IDX], MECH.bounds, grid=MECH.grid)
    assert c["bound_percent"] == pytest.approx(100 * (1 - at_corner.bound), abs=1e-9)
    assert abs(c["bound_percent"] - _certify(MECH.original)["bound_percent"]) > 0.5
