"""The linkages fourbar knows: one line each.

Every linkage is a package ``fourbar.linkages.<module>`` whose ``MODEL`` is a
:class:`fourbar.model.LinkageModel`, and a module ``derive/linkages/<module>.py`` that
``python -m derive`` turns into its kernels in ``generated/``. Adding a linkage is those
two and one line of :data:`LINKAGES` (docs/architecture.md).

This module imports nothing of the project, so that ``python -m derive`` can read it by
path before the package (whose kernels it writes) can be imported; a linkage's package is
imported on first use (:func:`get`).

>>> from fourbar import registry
>>> registry.names()
('four-bar', 'slider-crank')
>>> registry.get("slider-crank").cases[3]
('F_shx', 'F_shy', 'M_sh')
"""

from __future__ import annotations

import importlib
from typing import Any

__all__ = ["DEFAULT", "LINKAGES", "get", "name_of_design", "names", "names_with", "register"]

#: name (``--linkage``, a mechanism file's ``[linkage] type``) -> module name of its package
#: under ``fourbar.linkages`` and of its derivation under ``derive.linkages``
LINKAGES: dict[str, str] = {
    "four-bar": "fourbar",
    "slider-crank": "slider_crank",
}

#: The linkage of a call, a file or a result that names none.
DEFAULT = "four-bar"

_registered: dict[str, Any] = {}  # models given to register(): no package of their own


def names() -> tuple[str, ...]:
    """Every linkage's name: the built-in ones in :data:`LINKAGES` order, then the registered."""
    return (*LINKAGES, *(n for n in _registered if n not in LINKAGES))


def register(model: Any) -> Any:
    """Make ``model`` (a :class:`fourbar.model.LinkageModel`) known by its ``name``, for this
    process: every command and function that takes a linkage then takes it. Returns it.

    Raises
    ------
    ValueError
        When the name is already taken.
    """
    if model.name in LINKAGES or model.name in _registered:
        raise ValueError(f"a linkage named {model.name!r} is already registered")
    _registered[model.name] = model
    return model


def get(linkage: Any = None) -> Any:
    """The :class:`fourbar.model.LinkageModel` of a name, of a model (itself), or of an
    object with a ``linkage`` name (a :class:`fourbar.mechanism.Mechanism`); None is
    :data:`DEFAULT`.

    Raises
    ------
    ValueError
        For an unknown name.
    """
    if hasattr(linkage, "design_variables") and hasattr(linkage, "objectives"):
        return linkage
    name = getattr(linkage, "linkage", linkage)
    if name is None:
        name = DEFAULT
    if name in _registered:
        return _registered[name]
    if name not in LINKAGES:
        raise ValueError(f"linkage must be one of {', '.join(names())}, got {name!r}")
    # the package on first use: a command about one linkage loads that one only
    return importlib.import_module(f"fourbar.linkages.{LINKAGES[name]}").MODEL


def names_with(feature: Any) -> tuple[str, ...]:
    """The linkages whose model has ``feature`` (a predicate on a model), for messages
    such as "[counterweights] is for the four-bar"."""
    return tuple(n for n in names() if feature(get(n)))


def name_of_design(keys: Any, exact: bool = True) -> str | None:
    """The linkage whose design variables are exactly ``keys`` (a design file's), or None;
    with ``exact=False`` the one sharing the most names (:data:`DEFAULT` on a tie), so a
    misspelt file is checked against the linkage it was meant for."""
    keys = set(keys)
    shared = {n: len(keys & set(get(n).design_variables)) for n in names()}
    for n in names():
        if keys == set(get(n).design_variables):
            return n
    return None if exact else max(names(), key=lambda n: (shared[n], n == DEFAULT))
