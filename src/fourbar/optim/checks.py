"""Checks of the numbers users give the optimisers (parameters, budgets, ``x0``).

Each returns the value converted (``int`` or ``float``) or raises ``TypeError`` for a
value of the wrong type (a ``bool``, a string, ``2.5`` where an integer is expected)
and ``ValueError`` for one outside its range, naming the parameter.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["integer", "real"]


def integer(name: str, v: Any, minimum: int | None = None) -> int:
    """``v`` as an int (an integral float such as ``25.0`` is accepted, ``2.5`` is not)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be an integer, got {v!r}")
    if isinstance(v, (float, np.floating)) and not (math.isfinite(v) and float(v).is_integer()):
        raise TypeError(f"{name} must be an integer, got {v!r}")
    v = int(v)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name} must be >= {minimum}, got {v}")
    return v


def real(
    name: str,
    v: Any,
    low: float = -math.inf,
    high: float = math.inf,
    *,
    low_open: bool = False,
    high_open: bool = False,
) -> float:
    """``v`` as a finite float inside ``[low, high]`` (``(`` / ``)`` with ``*_open``)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {v!r}")
    v = float(v)
    ok = math.isfinite(v) and (v > low if low_open else v >= low) and (v < high if high_open else v <= high)
    if not ok:
        interval = f"{'(' if low_open else '['}{low:g}, {high:g}{')' if high_open else ']'}"
        raise ValueError(f"{name} must be a finite number in {interval}, got {v!r}")
    return v
