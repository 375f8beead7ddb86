"""Which linkage a call is about: the four-bar (default) or the offset slider-crank.

A :class:`Linkage` holds what the library needs to know of a mechanism type: its
design variables and responses, the built-in benchmark (B1 or B2) with its speed and
bounds, the responses of each case, its evaluation module, and the few things that
differ between linkages in a run (kinematic facts, the certificate, the pictures,
how the certified length search sees its designs). The run driver, the case problem,
the result files, the study and the reproduction are written once over it
(:func:`of`). Functions that take ``linkage=`` accept a name (``"four-bar"``,
``"slider-crank"``) or a Linkage.

>>> from fourbar.linkage import get, of
>>> get("slider-crank").cases[3]
('F_shx', 'F_shy', 'M_sh')
>>> of("four-bar").benchmark, len(of("four-bar").design_variables)
('B1', 16)
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from types import ModuleType, SimpleNamespace
from typing import Any

import numpy as np

from .design import as_designs, as_vector  # at import: a local import costs ~3 µs an evaluator call

__all__ = ["Linkage", "LINKAGE_NAMES", "get", "of", "slider_crank"]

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
    benchmark : str
        The built-in design's name ("B1", "B2").
    default_bounds : str
        The bounds of the built-in benchmark, and the rules a mechanism file's
        unlisted bounds follow around its design ("b1", "b2").
    units : dict
        Unit of every design variable and response.
    kinematics : tuple of str
        The series of :meth:`response_series` written to ``responses.csv`` after
        ``t`` and ``theta1`` (e.g. ``theta2 theta3``; ``theta2 xB``).
    series_units : dict
        Unit of every series of :meth:`response_series`.
    hooks : SimpleNamespace
        The functions that differ between linkages (see :func:`_four_bar`).
    """

    name: str
    design_variables: tuple
    responses: tuple
    original: np.ndarray
    rpm: float
    bounds: dict
    cases: dict
    module: ModuleType
    benchmark: str = ""
    default_bounds: str = ""
    units: Any = None
    kinematics: tuple = ()
    series_units: Any = None
    hooks: Any = None

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        return self.module.objectives(X, **grid)

    def response_series(self, x: Any, **grid: Any) -> dict:
        return self.module.responses(x, **grid)

    def as_vector(self, x: Any) -> np.ndarray:
        """One design (sequence or mapping of the names) as an array (d,): :func:`fourbar.design.as_vector`."""
        return as_vector(x, self.design_variables)

    def as_designs(self, X: Any) -> tuple[np.ndarray, bool]:
        """Designs as an array (n, d) and whether one was given: :func:`fourbar.design.as_designs`."""
        return as_designs(X, self.design_variables)

    def as_dict(self, x: Any) -> dict[str, float]:
        """Design array (d,) -> {name: float}."""
        return {n: float(v) for n, v in zip(self.design_variables, x)}

    def check_design(self, x: Any, **grid: Any) -> np.ndarray:
        """Raise :class:`fourbar.InfeasibleDesign` with the reason, else return the design (d,)."""
        self.response_series(x, **grid)
        return self.as_vector(x)

    def box(self, x: Any) -> np.ndarray:
        """Bounds (d, 2) by the :attr:`default_bounds` rules around design ``x`` (d,)."""
        return self.hooks.box(np.asarray(x, dtype=np.float64))

    def __getattr__(self, name: str) -> Any:
        # kinematic_facts, facts_line, certificate, buildability, comparison_figure,
        # responses_figure, picture_angle (rad), search_bounds, to_search, from_search, search_regressor
        hooks = self.__dict__.get("hooks")
        if hooks is not None and hasattr(hooks, name):
            return getattr(hooks, name)
        raise AttributeError(name)


def _identity(x):
    return x


def _four_bar() -> Linkage:
    from . import benchmark, evaluate
    from .assembly import facts_line, kinematic_facts
    from .design import DESIGN_VARIABLES, RESPONSES, UNITS
    from .measures import SERIES_UNITS

    def certificate(x, indices, scale, bounds, grid):
        from .certificate import certificate

        return certificate(x, indices, scale, bounds, **grid)

    def buildability(x, mech):
        from .counterweights import buildability

        return buildability(x, mech)

    def comparison_figure(path, designs, theta1, title=None):
        from .drawing import comparison_figure

        return comparison_figure(path, designs, theta1, title=title)

    hooks = SimpleNamespace(
        box=lambda x: benchmark.box(x, **benchmark.BOX_RULES["b1"]),
        kinematic_facts=kinematic_facts,
        facts_line=facts_line,
        certificate=certificate,
        buildability=buildability,
        comparison_figure=comparison_figure,
        responses_figure=_responses_figure("four-bar"),
        picture_angle=0.0,
        # the certified length search works on the four-bar's own design vector
        search_bounds=_identity,
        to_search=_identity,
        from_search=_identity,
        search_regressor=None,
    )
    return Linkage(
        "four-bar",
        DESIGN_VARIABLES,
        RESPONSES,
        benchmark.ORIGINAL,
        benchmark.RPM,
        benchmark.BOUNDS,
        {1: RESPONSES[:8], 2: RESPONSES[:9], 3: ("F_shx", "F_shy", "M_sh")},
        evaluate,
        "B1",
        "b1",
        UNITS,
        ("theta2", "theta3"),
        SERIES_UNITS,
        hooks,
    )


def _responses_figure(name: str):
    """``responses.png`` of a run: :func:`fourbar.plots.responses_figure` with the linkage's panels."""

    def draw(path, runs, title=None):
        from .plots import responses_figure

        return responses_figure(path, runs, title=title, linkage=name)

    return draw


def _slider_crank() -> Linkage:
    from . import slider_assembly
    from . import slider_crank as sc

    def certificate(x, indices, scale, bounds, grid):
        from .slider_balancing import certificate

        return certificate(x, indices, scale, bounds, grid)

    def comparison_figure(path, designs, theta1, title=None):
        from .slider_drawing import figure  # the one call of the slider's picture (H2's module)

        return figure(path, designs, theta1, title=title)

    def search_regressor(*args, **kwargs):
        from .slider_balancing import embedded_regressor

        return embedded_regressor(*args, **kwargs)

    def embedding(name):
        def call(x):
            from . import slider_balancing

            return getattr(slider_balancing, name)(x)

        return call

    r = sc.RESPONSES
    angles = {n: "rad" for n in ("theta1", "theta2")}
    hooks = SimpleNamespace(
        box=sc.b2_bounds,
        kinematic_facts=slider_assembly.kinematic_facts,
        facts_line=slider_assembly.facts_line,
        certificate=certificate,
        buildability=lambda x, mech: None,  # counterweights: the four-bar's
        comparison_figure=comparison_figure,
        responses_figure=_responses_figure("slider-crank"),
        picture_angle=1.0471975511965976,  # mechanism.png at 60 deg: at 0 the links lie on the guide
        # the length search sees a slider-crank design embedded in the four-bar's 16 slots
        search_bounds=embedding("embed_bounds"),
        to_search=embedding("embed"),
        from_search=embedding("unembed"),
        search_regressor=search_regressor,
    )
    return Linkage(
        "slider-crank",
        sc.DESIGN_VARIABLES,
        r,
        sc.ORIGINAL,
        sc.RPM,
        sc.BOUNDS,
        {1: r[:7], 2: r[:8], 3: r[8:]},
        sc,
        "B2",
        "b2",
        sc.UNITS,
        ("theta2", "xB"),
        {
            "t": "s",
            **angles,
            "xB": "m",
            "omega2": "rad/s",
            "vB": "m/s",
            "epsilon2": "rad/s^2",
            "aB": "m/s^2",
            **{n: sc.UNITS[n] for n in r},
        },
        hooks,
    )


_BUILDERS = {"four-bar": _four_bar, "slider-crank": _slider_crank}


@functools.cache
def _built(name: str) -> Linkage:
    return _BUILDERS[name]()


def of(linkage: Any) -> Linkage:
    """The Linkage of a name (None: the four-bar), a Linkage or a mechanism (its ``linkage``).

    Raises
    ------
    ValueError
        For an unknown name.
    """
    if isinstance(linkage, Linkage):
        return linkage
    name = getattr(linkage, "linkage", linkage)
    if name is None:
        name = "four-bar"
    if name not in _BUILDERS:
        raise ValueError(f"linkage must be one of {', '.join(LINKAGE_NAMES)}, got {name!r}")
    return _built(name)


def slider_crank() -> Linkage:
    """The slider-crank's Linkage (B2, bounds "b2", cases 1-3 of docs/slider_crank.md)."""
    return of("slider-crank")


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
    return of(linkage)


def name_of_design(names, exact: bool = True) -> str | None:
    """The linkage whose design variables are exactly ``names`` (a design file's keys), or
    None; with ``exact=False`` the one sharing the most names (the four-bar on a tie), so a
    misspelt file is checked against the linkage it was meant for."""
    shared = {name: len(set(names) & set(of(name).design_variables)) for name in LINKAGE_NAMES}
    for name in LINKAGE_NAMES:
        if set(names) == set(of(name).design_variables):
            return name
    return None if exact else max(LINKAGE_NAMES, key=lambda n: (shared[n], n == "four-bar"))
