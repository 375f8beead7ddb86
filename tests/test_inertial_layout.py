"""Each linkage's InertialLayout: its regressor times its parameters is its evaluator's
series, its design() inverts parameters(), and dY is the derivative of Y.

The evaluator (``model.response_series``, the generated kernels of the full equations)
is what the layout must agree with; the derivative is checked by central differences.
"""

import dataclasses

import numpy as np
import pytest

from fourbar import registry
from fourbar.balancing import InertialLayout, InertialLink

LINKAGES = [n for n in registry.names() if registry.get(n).inertial_layout() is not None]


def _designs(model, n, seed):
    box = model.box(model.original)
    rng = np.random.default_rng(seed)
    X = box[:, 0] + rng.random((n, len(box))) * (box[:, 1] - box[:, 0])
    return [x for x in X if np.all(np.isfinite(model.objectives(x)))]


@pytest.mark.parametrize("linkage", LINKAGES)
def test_regressor_times_parameters_is_the_evaluators_series(linkage):
    model = registry.get(linkage)
    layout, grid = model.inertial_layout(), dict(model.grid_for(model.rpm))
    designs = _designs(model, 6, 3)
    assert designs
    for x in designs:
        Y = layout.regressor(x[list(layout.geometry)], derivatives=False, **grid)
        series = model.response_series(x, **grid)
        for r, name in enumerate(model.responses):
            scale = np.max(np.abs(series[name])) + 1e-9
            np.testing.assert_allclose(Y[r] @ layout.parameters(x), series[name], rtol=0, atol=1e-9 * scale)


@pytest.mark.parametrize("linkage", LINKAGES)
def test_design_inverts_parameters(linkage):
    model = registry.get(linkage)
    layout = model.inertial_layout()
    for x in _designs(model, 6, 4):
        back = layout.design(x[list(layout.geometry)], layout.parameters(x))
        np.testing.assert_allclose(back, x, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("linkage", LINKAGES)
def test_geometry_derivatives_are_central_differences(linkage):
    model = registry.get(linkage)
    layout, grid = model.inertial_layout(), dict(model.grid_for(model.rpm))
    x = _designs(model, 4, 5)[0]
    L = x[list(layout.geometry)]
    _, dY = layout.regressor(L, derivatives=True, **grid)
    for k in range(len(L)):
        h = 1e-6 * max(abs(L[k]), 1e-2)
        e = np.zeros(len(L))
        e[k] = h
        fd = (layout.regressor(L + e, **grid) - layout.regressor(L - e, **grid)) / (2 * h)
        np.testing.assert_allclose(dY[k], fd, rtol=1e-5, atol=1e-5 * np.max(np.abs(fd)))


def test_a_layout_must_place_every_variable_once():
    good = InertialLayout(("L", "m"), (0,), (InertialLink("slider", 1),), regressor=None, positive=(True,))
    assert good.width == 1 and good.offsets == (0,)
    with pytest.raises(ValueError, match="exactly once"):
        dataclasses.replace(good, links=(InertialLink("slider", 0),))
    with pytest.raises(ValueError, match="exactly once"):
        InertialLayout(("L", "m", "x"), (0,), (InertialLink("slider", 1),), regressor=None, positive=(True,))
