"""The design vector: its 16 names, and conversion of user input into it.

The names of the design variables and of the responses, and which variables must be
positive or non-negative, come from the generated kernels (``python -m derive``
writes them from the SymPy symbols of derive/): one source of truth.
"""
import math
from collections.abc import Mapping

import numpy as np

from .generated.kernels import (  # noqa: F401  (re-exported)
    DESIGN_VARIABLES, NONNEGATIVE_VARIABLES, POSITIVE_VARIABLES, RESPONSES,
)

UNITS = {**{n: "m" for n in ("L1", "L2", "L3", "L4", "d1", "d2", "d3")},
         **{n: "rad" for n in ("alpha1", "alpha2", "alpha3")},
         **{n: "kg" for n in ("m1", "m2", "m3")},
         **{n: "kg m^2" for n in ("J1", "J2", "J3")},
         **{n: "N" for n in RESPONSES}, "M1": "N m", "M_sh": "N m"}


class InfeasibleDesign(ValueError):
    """A design that is not physical or cannot be assembled over the revolution."""


def as_vector(x) -> np.ndarray:
    """One design as a float64 array of shape (16,), in :data:`DESIGN_VARIABLES` order.

    Parameters
    ----------
    x : sequence of 16 numbers, or mapping name -> number with exactly the 16 names.

    Raises
    ------
    InfeasibleDesign
        For a missing, unknown or non-numeric entry.
    """
    if isinstance(x, Mapping):
        unknown = sorted(set(x) - set(DESIGN_VARIABLES))
        missing = [n for n in DESIGN_VARIABLES if n not in x]
        if unknown:
            raise InfeasibleDesign(f"unknown design variable(s): {', '.join(map(str, unknown))}")
        if missing:
            raise InfeasibleDesign(f"missing design variable(s): {', '.join(missing)}")
        values = [x[n] for n in DESIGN_VARIABLES]
    else:
        values = list(x)
        if len(values) != len(DESIGN_VARIABLES):
            raise InfeasibleDesign(f"a design has {len(DESIGN_VARIABLES)} entries, got {len(values)}")
    out = np.empty(len(DESIGN_VARIABLES))
    for k, (name, v) in enumerate(zip(DESIGN_VARIABLES, values)):
        if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)):
            raise InfeasibleDesign(f"{name} must be a number, got {v!r}")
        out[k] = float(v)
    return out


def check_physical(x: np.ndarray) -> None:
    """Raise :class:`InfeasibleDesign` naming the first non-physical entry of ``x`` (16,)."""
    for name, v in zip(DESIGN_VARIABLES, x):
        if not math.isfinite(v):
            raise InfeasibleDesign(f"{name} = {v} is not a finite number")
    for name in POSITIVE_VARIABLES:
        v = x[DESIGN_VARIABLES.index(name)]
        if not v > 0:
            raise InfeasibleDesign(f"{name} = {v} {UNITS[name]} must be positive")
    for name in NONNEGATIVE_VARIABLES:
        v = x[DESIGN_VARIABLES.index(name)]
        if not v >= 0:
            raise InfeasibleDesign(f"{name} = {v} {UNITS[name]} must be non-negative")


def as_dict(x) -> dict:
    """Design array (16,) -> {name: float}."""
    return {n: float(v) for n, v in zip(DESIGN_VARIABLES, x)}
