"""The design vector: its 16 names, and conversion of user input into it.

The names of the design variables and of the responses, and which variables must be
positive or non-negative, come from the generated kernels (``python -m derive``
writes them from the SymPy symbols of derive/): one source of truth.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from .errors import (
    InfeasibleDesign as InfeasibleDesign,
)  # re-exported (defined there: the CLI catches it without numpy)
from .generated.kernels import (  # noqa: F401  (re-exported)
    DESIGN_VARIABLES,
    NONNEGATIVE_VARIABLES,
    POSITIVE_VARIABLES,
    RESPONSES,
)

UNITS = {
    **{n: "m" for n in ("L1", "L2", "L3", "L4", "d1", "d2", "d3")},
    **{n: "rad" for n in ("alpha1", "alpha2", "alpha3")},
    **{n: "kg" for n in ("m1", "m2", "m3")},
    **{n: "kg m^2" for n in ("J1", "J2", "J3")},
    **{n: "N" for n in RESPONSES},
    "M1": "N m",
    "M_sh": "N m",
}


def closest_hint(name: str, valid: Any) -> str:
    """ "; did you mean 'x'?" for the valid name closest to ``name`` (difflib), or the list."""
    valid = list(valid)
    # case first: "D3" is d3, not m3; then difflib over the lower-case names
    lower = {str(v).lower(): v for v in reversed(valid)}
    same = lower.get(str(name).lower())
    close = (
        [same]
        if same is not None
        else [lower[c] for c in difflib.get_close_matches(str(name).lower(), lower, n=1, cutoff=0.5)]
    )
    close = close or (valid if len(valid) == 1 else [])
    return f"; did you mean {close[0]!r}?" if close else f"; valid: {', '.join(valid)}"


#: Magnitudes beyond which a design is implausible for a linkage in SI units.
PLAUSIBLE = {"length": 10.0, "mass": 1000.0}
#: The physics of a link of length L (m), mass m (kg), inertia J (kg m^2) about its
#: centre: m at most a solid osmium cube of side L (22 590 kg/m^3; grams read as kg exceed
#: it), at least 0.01 kg per metre (a 1.3 mm steel wire; millimetres read as metres fall
#: below), and its radius of gyration sqrt(J / m) between 0.01 L and 3 L (a bar's is 0.29 L).
DENSEST = 22590.0
LIGHTEST_PER_METRE = 0.01
GYRATION = (0.01, 3.0)


def _link_physics(v: dict, skip: set) -> list[str]:
    """The physics rules of :data:`DENSEST`, :data:`LIGHTEST_PER_METRE` and :data:`GYRATION`,
    one line per link that breaks one (links whose numbers ``skip`` names are left out)."""
    out = []
    for p in (1, 2, 3):
        L, m, J = v[f"L{p}"], v[f"m{p}"], v[f"J{p}"]
        if {f"L{p}", f"m{p}", f"J{p}"} & skip or not (L > 0 and m > 0 and J > 0):
            continue  # a non-physical number is check_physical's error, not a warning
        where = f"link {p} (L{p} = {L:g} m, m{p} = {m:g} kg, J{p} = {J:g} kg m^2)"
        if m > DENSEST * L**3:
            out.append(f"{where}: heavier than a solid osmium cube {L:g} m wide; masses are in kg (grams given?)")
        elif m < LIGHTEST_PER_METRE * L:
            out.append(
                f"{where}: lighter than a 1.3 mm steel wire that long; lengths are in metres (millimetres given?)"
            )
        else:
            k = math.sqrt(J / m)
            lo, hi = GYRATION
            if not lo * L <= k <= hi * L:
                out.append(
                    f"{where}: radius of gyration sqrt(J{p}/m{p}) = {k:.3g} m is {k / L:.3g} x the length "
                    f"(a bar's is 0.29 x; plausible {lo:g}..{hi:g} x); SI units: kg, kg m^2, m (grams or mm given?)"
                )
    return out


def plausibility_warnings(x: np.ndarray) -> list[str]:
    """Warnings (one line each) for implausible magnitudes of design ``x`` (16,), SI units.

    Lengths and offsets over 10 m (millimetres read as metres?), masses over 1000 kg
    (grams?), link angles alpha_p beyond 2 pi (degrees read as radians?); then, for the
    links not flagged so, the physics of each link's length, mass and inertia
    (:func:`_link_physics`: grams and millimetres below those thresholds).
    """
    if not np.all(np.isfinite(x)):
        return []  # not a number in other units: an error, said by the caller's check
    v = dict(zip(DESIGN_VARIABLES, map(float, x)))
    out = []
    lengths = [n for n in ("L1", "L2", "L3", "L4", "d1", "d2", "d3") if abs(v[n]) > PLAUSIBLE["length"]]
    if lengths:
        out.append(
            f"{', '.join(f'{n} = {v[n]:g}' for n in lengths)} m: over {PLAUSIBLE['length']:g} m; "
            "lengths are in metres (millimetres given?)"
        )
    masses = [n for n in ("m1", "m2", "m3") if abs(v[n]) > PLAUSIBLE["mass"]]
    if masses:
        out.append(
            f"{', '.join(f'{n} = {v[n]:g}' for n in masses)} kg: over {PLAUSIBLE['mass']:g} kg; "
            "masses are in kg (grams given?)"
        )
    angles = [n for n in ("alpha1", "alpha2", "alpha3") if abs(v[n]) > 2 * math.pi]
    if angles:
        out.append(
            f"{', '.join(f'{n} = {v[n]:g}' for n in angles)}: beyond 2 pi; angles are in radians (degrees given?)"
        )
    return out + _link_physics(v, set(lengths) | set(masses))


def _number(name: str, v: Any) -> float:
    """A real number (bool, None, str, complex refused with a TypeError naming the entry)."""
    if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number, got {v!r}")
    return float(v)


def as_vector(x: Any, names: tuple = DESIGN_VARIABLES) -> np.ndarray:
    """One design as a float64 array of shape (16,), in :data:`DESIGN_VARIABLES` (``names``) order.

    The validation policy of every function that takes designs: a wrong shape, a
    missing or unknown name is a ``ValueError``, an entry that is not a real number
    (``None``, ``bool``, ``str``, complex) a ``TypeError``; both name what was
    expected. Values are not judged here: NaN, a negative mass or a linkage that
    cannot be assembled is an :class:`InfeasibleDesign` of :func:`check_physical`
    and :func:`fourbar.responses` (a row of ``inf`` in :func:`fourbar.objectives`).

    Parameters
    ----------
    x : sequence or ndarray of 16 numbers, shape (16,), or mapping name -> number
        with exactly the 16 names.
    names : tuple of str
        The design variables (default the four-bar's 16; a
        :class:`fourbar.model.LinkageModel` passes its own).

    Returns
    -------
    ndarray, shape (16,), float64
        A new array.

    Raises
    ------
    ValueError
        Wrong number of entries, missing or unknown names.
    TypeError
        An entry that is not a real number.
    """
    if isinstance(x, Mapping):
        unknown = sorted(map(str, set(x) - set(names)))
        missing = [n for n in names if n not in x]
        if unknown:
            raise ValueError(f"unknown design variable(s): {', '.join(unknown)}{closest_hint(unknown[0], names)}")
        if missing:
            raise ValueError(f"missing design variable(s): {', '.join(missing)}")
        return np.array([_number(n, x[n]) for n in names])
    if isinstance(x, (str, bytes)) or not hasattr(x, "__len__"):
        raise TypeError(
            f"a design is a sequence of {len(names)} numbers or a mapping of "
            f"the {len(names)} names, got {type(x).__name__}"
        )
    if isinstance(x, np.ndarray) and x.ndim != 1:
        raise ValueError(f"a design has shape ({len(names)},), got {x.shape}")
    if len(x) != len(names):
        raise ValueError(f"a design has {len(names)} entries, shape ({len(names)},), got {len(x)}")
    return np.array([_number(n, v) for n, v in zip(names, x)])


def as_designs(X: Any, names: tuple = DESIGN_VARIABLES) -> tuple[np.ndarray, bool]:
    """Designs as a C-contiguous float64 array of shape (n, 16), and whether one was given.

    Parameters
    ----------
    X : array_like, shape (n, 16) or (16,); a mapping (one design); or a sequence
        of mappings (n designs). Real numbers only, as in :func:`as_vector`.

    Returns
    -------
    A : ndarray, shape (n, 16), float64
    one : bool
        True when ``X`` was one design (shape (16,) or a mapping).

    Raises
    ------
    ValueError
        Any other shape, naming the expected one.
    TypeError
        Entries that are not real numbers (bool, None, str, complex, objects).
    """
    d = len(names)
    if isinstance(X, Mapping):
        return as_vector(X, names)[None, :], True
    if not isinstance(X, np.ndarray):
        if isinstance(X, (str, bytes)) or not hasattr(X, "__len__"):
            raise TypeError(f"X must be an array of shape (n, {d}) or ({d},), got {type(X).__name__}")
        if len(X) and all(isinstance(r, Mapping) for r in X):
            return np.array([as_vector(r, names) for r in X]), False
        try:
            X = np.asarray(X)
        except ValueError:  # ragged nesting
            raise ValueError(f"X must have shape (n, {d}) or ({d},); got rows of different lengths") from None
    if X.dtype.kind not in "iuf" and not (X.dtype.kind == "O" and X.ndim == 1):
        raise TypeError(
            f"X must hold real numbers, got dtype {X.dtype}"
            + (" (booleans are not designs)" if X.dtype.kind == "b" else "")
        )
    if X.ndim == 1 and X.shape[0] == d:
        return as_vector(X, names)[None, :] if X.dtype.kind == "O" else np.ascontiguousarray(X, dtype=np.float64)[
            None, :
        ], True
    if X.ndim != 2 or X.shape[1] != d:
        raise ValueError(f"X must have shape (n, {d}) or ({d},), got {X.shape}")
    return np.ascontiguousarray(X, dtype=np.float64), False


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


def as_dict(x: np.ndarray) -> dict[str, float]:
    """Design array (16,) -> {name: float}."""
    return {n: float(v) for n, v in zip(DESIGN_VARIABLES, x)}
