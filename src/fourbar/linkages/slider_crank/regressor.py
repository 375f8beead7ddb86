"""The slider-crank as the balancing layer sees it: geometry L1, L2, e and three links.

The crank and the rod turn (``m, u, v, I`` each); the slider only translates, so only
its mass m3 enters the responses (its inertia and mass centre do not). The regressor's
columns are ``m1 u1 v1 I1 m2 u2 v2 I2 m3`` (the generated kernels', derive/regressor.py).
"""

from __future__ import annotations

import numpy as np

from ...balancing.layout import InertialLayout, InertialLink
from ...design import InfeasibleDesign
from ...generated import slider_crank_regressor as kernels
from ...grid import time_grid
from .evaluate import DESIGN_VARIABLES, RESPONSES

__all__ = ["LAYOUT", "regressor"]


def regressor(geometry, *, rpm, samples, duration, g, derivatives=False):
    """Y (11, samples, 9), and with ``derivatives`` dY (3, 11, samples, 9) per m of L1, L2, e.

    Raises InfeasibleDesign when the rod cannot reach the guide (L2 <= L1 + |e|).
    """
    L = np.ascontiguousarray(geometry, dtype=np.float64)
    if not L[1] > L[0] + abs(L[2]):
        raise InfeasibleDesign(
            f"the rod cannot reach the guide: L2 = {L[1]:.6g} m <= L1 + |e| = {L[0] + abs(L[2]):.6g} m"
        )
    _, _, c1, s1, omega = time_grid(float(rpm), int(samples), float(duration))
    Y = np.zeros((len(RESPONSES), int(samples), len(kernels.INERTIAL_PARAMETERS)))
    if not derivatives:
        kernels.regressor(L, c1, s1, omega, float(g), Y)
        return Y
    dY = np.zeros((3, *Y.shape))
    kernels.regressor_derivatives(L, c1, s1, omega, float(g), Y, dY)
    return Y, dY


def _index(name: str) -> int:
    return DESIGN_VARIABLES.index(name)


LAYOUT = InertialLayout(
    DESIGN_VARIABLES,
    geometry=(_index("L1"), _index("L2"), _index("e")),
    links=(
        InertialLink("crank", *(_index(f"{n}1") for n in ("m", "J", "d", "alpha"))),
        InertialLink("rod", *(_index(f"{n}2") for n in ("m", "J", "d", "alpha"))),
        InertialLink("slider", _index("m3")),
    ),
    regressor=regressor,
    positive=(True, True, False),
)
