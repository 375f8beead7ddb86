"""Which linkage a call is about: the four-bar (default) or the offset slider-crank.

A :class:`Linkage` holds what the library needs to know of a mechanism type: its
design variables and responses, the built-in benchmark (B1 or B2) with its speed and
bounds, the responses of each case, and its evaluation module.  Functions that take
``linkage=`` accept a name (``"four-bar"``, ``"slider-crank"``) or a Linkage.

>>> from fourbar.linkage import get
>>> get("slider-crank").cases[3]
('F_shx', 'F_shy', 'M_sh')
"""
from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType
from typing import Any

import numpy as np

__all__ = ["Linkage", "LINKAGE_NAMES", "get", "slider_crank"]

LINKAGE_NAMES = ("four-bar", "slider-crank")


@dataclass(frozen=True)
class Linkage:
    """One mechanism type.

    Attributes
    ----------
    name : str
    design_variables, responses : tuple of str
    original : ndarray, shape (len(design_variables),)
        The built-in benchmark's design (SI units).
    rpm : float
        Its crank speed.
    bounds : dict
        Bounds name -> array (len(design_variables), 2) of [low, high].
    cases : dict
        Case number -> names of the responses it minimises.
    module : module
        ``objectives(X, rpm=, samples=, duration=, g=)`` and ``responses(x, ...)``.
    """
    name: str
    design_variables: tuple
    responses: tuple
    original: np.ndarray
    rpm: float
    bounds: dict
    cases: dict
    module: ModuleType

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        return self.module.objectives(X, **grid)

    def response_series(self, x: Any, **grid: Any) -> dict:
        return self.module.responses(x, **grid)


def _slider_crank() -> Linkage:
    from . import slider_crank as sc
    r = sc.RESPONSES
    return Linkage("slider-crank", sc.DESIGN_VARIABLES, r, sc.ORIGINAL, sc.RPM, sc.BOUNDS,
                   {1: r[:7], 2: r[:8], 3: r[8:]}, sc)


def slider_crank() -> Linkage:
    """The slider-crank's Linkage (B2, bounds "b2", cases 1-3 of docs/slider_crank.md)."""
    return _slider_crank()


def get(linkage: Any) -> Linkage | None:
    """The Linkage of a name or a Linkage; None for the four-bar (its own code paths).

    Raises
    ------
    ValueError
        For an unknown name.
    """
    if isinstance(linkage, Linkage):
        return None if linkage.name == "four-bar" else linkage
    if linkage is None or linkage == "four-bar":
        return None
    if linkage == "slider-crank":
        return _slider_crank()
    raise ValueError(f"linkage must be one of {', '.join(LINKAGE_NAMES)}, got {linkage!r}")
