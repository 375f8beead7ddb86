"""Benchmark mechanism B1 of the brief (the paper's Table 1 is not available).

Uniform steel bars, 7850 kg/m^3, 25 mm x 10 mm section (1.9625 kg/m), mass centres
at mid-length, J = m L^2 / 12.  ``ORIGINAL`` is the design of the brief's table;
``BOUNDS`` holds the boxes "b1" (like the paper's Table 1) and "b1-wide" (like its
Table 2, expanded), each an array of shape (16, 2) of [low, high] per variable.
"""

import math

import numpy as np

from ...design import DESIGN_VARIABLES, as_dict

ORIGINAL = np.array(
    [
        0.10,
        0.40,
        0.30,
        0.35,
        0.0,
        0.0,
        0.0,
        0.19625,
        0.785,
        0.58875,
        1.635417e-4,
        1.046667e-2,
        4.415625e-3,
        0.05,
        0.20,
        0.15,
    ]
)
RPM = 300.0


#: The brief's box rules: lengths within +-``length`` of the original, alpha in
#: [-pi, pi], m_p and J_p within ``ratio`` x the original, d_p in [0, ``dmax`` L_p(original)].
BOX_RULES = {
    "b1": {"length": 0.10, "ratio": (0.5, 2.5), "dmax": 1.2},
    "b1-wide": {"length": 0.30, "ratio": (0.25, 4.0), "dmax": 1.5},
}


def _decimal(v: float) -> float:
    """``v`` to 15 significant digits: 0.9 * 0.1 is 0.09, not 0.09000000000000001
    (a change of at most a few ulp, so written boxes read as the numbers meant)."""
    return float(f"{v:.15g}")


def box(original, length, ratio, dmax) -> np.ndarray:
    """Bounds (16, 2) of [low, high] by the box rules (:data:`BOX_RULES`) around ``original`` (16,).

    The products are rounded to 15 significant digits (:func:`_decimal`); +-pi is pi.
    """
    x = dict(as_dict(original))
    rows = []
    for name in DESIGN_VARIABLES:
        v = x[name]
        if name.startswith("L"):
            rows.append((_decimal(v * (1 - length)), _decimal(v * (1 + length))))
        elif name.startswith("alpha"):
            rows.append((-math.pi, math.pi))
        elif name[0] in "mJ":
            rows.append((_decimal(v * ratio[0]), _decimal(v * ratio[1])))
        else:  # d_p: up to a multiple of the original length of link p
            rows.append((0.0, _decimal(dmax * x[f"L{name[1]}"])))
    return np.array(rows)


BOUNDS = {name: box(ORIGINAL, **rules) for name, rules in BOX_RULES.items()}


def original() -> dict:
    """The B1 original design as {name: value} (SI units)."""
    return as_dict(ORIGINAL)
