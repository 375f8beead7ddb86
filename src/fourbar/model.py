"""What the library needs to know of a linkage: :class:`LinkageModel`.

Every linkage (``fourbar.linkages.<name>``) is one subclass and one instance, ``MODEL``,
found through :mod:`fourbar.registry`. The run driver, the case problem, the result
files, the study, the reproduction and the command line are written once over it: they
never compare a linkage's name. A subclass states its names and benchmark as class
attributes and implements the evaluation, the kinematic facts, the certificate and the
pictures; the rest has defaults here.

>>> from fourbar import registry
>>> model = registry.get("four-bar")
>>> model.benchmark, len(model.design_variables), model.cases[3]
('B1', 16, ('F_shx', 'F_shy', 'M_sh'))
"""

from __future__ import annotations

import abc
from collections.abc import Mapping
from typing import Any, ClassVar

import numpy as np

from . import plots
from .balancing.certificate import certificate
from .design import as_designs, as_vector
from .grid import G, TimeGrid, grid_for
from .registry import get

__all__ = ["LinkageModel", "Panel"]

#: One panel of ``responses.png``: (heading, responses drawn, unit of the axis).
Panel = tuple[str, tuple[str, ...], str]


class LinkageModel(abc.ABC):
    """One mechanism type.

    Attributes
    ----------
    name : str
        Its name in ``--linkage`` and in a mechanism file's ``[linkage] type``.
    design_variables, responses : tuple of str
        The design vector's names (SI units) and the responses' names, in order.
    units, series_units : mapping
        Unit of every design variable and response; of every series of
        :meth:`response_series`.
    kinematics : tuple of str
        The series written to ``responses.csv`` after ``t`` and ``theta1``.
    simulate_columns : tuple of str
        The series ``fourbar simulate --csv`` writes after ``t`` and ``theta1``, before the
        responses.
    benchmark : str
        The built-in design's name ("B1", "B2").
    original : ndarray, shape (len(design_variables),)
        The built-in design.
    rpm : float
        Its crank speed.
    bounds : mapping
        Named boxes: name -> array (d, 2) of [low, high].
    default_bounds : str
        The built-in box, whose rules a mechanism file's unlisted bounds follow around
        its design (:meth:`box`).
    cases : mapping
        Case number -> names of the responses it minimises.
    panels : tuple of Panel
        The 2 x 2 panels of ``responses.png``.
    picture_angle : float
        Crank angle (rad) of a run's ``mechanism.png``.
    file_tables : frozenset of str
        Tables a mechanism file of this linkage may have beyond ``[linkage]``,
        ``[design]``, ``[bounds]`` and ``[motion]``.
    transmission_rule : bool
        Whether it has a transmission angle that a rule (``--min-transmission-angle``)
        can bound.
    reproduce_runs : tuple
        The columns of ``fourbar reproduce``: (folder, case, algorithm, bounds).
    resultants : mapping
        Resultant forces a designer sizes pins and frames with: name -> (x component,
        y component), e.g. ``{"F_O1": ("X_O1", "Y_O1"), "F_sh": ("F_shx", "F_shy")}``;
        a run reports their peak and RMS (:func:`fourbar.measures.resultant_measures`).
    """

    name: ClassVar[str]
    design_variables: ClassVar[tuple[str, ...]]
    responses: ClassVar[tuple[str, ...]]
    units: ClassVar[Mapping[str, str]]
    series_units: ClassVar[Mapping[str, str]]
    kinematics: ClassVar[tuple[str, ...]]
    simulate_columns: ClassVar[tuple[str, ...]]
    benchmark: ClassVar[str]
    original: ClassVar[np.ndarray]
    rpm: ClassVar[float]
    bounds: ClassVar[Mapping[str, np.ndarray]]
    default_bounds: ClassVar[str]
    cases: ClassVar[Mapping[int, tuple[str, ...]]]
    panels: ClassVar[tuple[Panel, ...]]
    picture_angle: ClassVar[float] = 0.0
    file_tables: ClassVar[frozenset[str]] = frozenset()
    transmission_rule: ClassVar[bool] = False
    reproduce_runs: ClassVar[tuple[tuple[str, int, str, str], ...]]
    resultants: ClassVar[Mapping[str, tuple[str, str]]] = {}
    #: The generated kernel a command calls first, as (module, dispatcher): "series" (one
    #: design's responses: simulate, draw) and "population" (the optimisers'), for the
    #: one-line notice before Numba compiles them (:mod:`fourbar.compile_notice`).
    first_kernels: ClassVar[Mapping[str, tuple[str, str]]] = {}

    def __repr__(self) -> str:
        return f"<LinkageModel {self.name!r} ({self.benchmark})>"

    def __reduce__(self) -> Any:
        # a model pickles as its name (Dask workers, spawn pools): the registry gives it back
        return (get, (self.name,))

    # -- designs -------------------------------------------------------------------------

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

    def plausibility_warnings(self, x: np.ndarray) -> list[str]:
        """One line per number of design ``x`` (d,) that looks given in other units."""
        return []

    @abc.abstractmethod
    def box(self, x: np.ndarray) -> np.ndarray:
        """Bounds (d, 2) by the :attr:`default_bounds` rules around design ``x`` (d,)."""

    # -- evaluation ----------------------------------------------------------------------

    def grid_for(self, rpm: float, samples: int = 201, g: float = G) -> TimeGrid:
        """One revolution in ``samples - 1`` steps at ``rpm``, gravity ``g`` m/s^2 (:func:`fourbar.grid.grid_for`)."""
        return grid_for(rpm, samples, g)

    @abc.abstractmethod
    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        """F_j of designs ``X`` (n, d) or (d,): (n, R) or (R,), a row of inf where infeasible."""

    @abc.abstractmethod
    def response_series(self, x: Any, **grid: Any) -> dict:
        """Time series of one design: ``t``, ``theta1``, the kinematics and the responses, each (samples,)."""

    def constraint_violation(self, X: np.ndarray, min_transmission_angle: float | None = None) -> np.ndarray | None:
        """How far designs ``X`` (n, d) are from assembling (<= 0 where they do), shape (n,);
        None when the linkage declares no constraint to pymoo (its infeasible designs are
        penalised only)."""
        return None

    def can_be_infeasible(self, bounds: np.ndarray) -> bool:
        """Whether box ``bounds`` (d, 2) may hold a design that cannot be assembled."""
        return False

    # -- facts and results ---------------------------------------------------------------

    @abc.abstractmethod
    def kinematic_facts(self, x: np.ndarray) -> dict:
        """Facts of design ``x`` that do not depend on its masses (type, swing, ...)."""

    @abc.abstractmethod
    def facts_line(self, facts: dict) -> str:
        """:meth:`kinematic_facts` in one line."""

    def inertial_layout(self) -> Any:
        """Its geometry and links as the balancing layer sees them
        (:class:`fourbar.balancing.layout.InertialLayout`), or None when it has no regressor
        (then no convex balancing: the default :meth:`certificate` is None)."""
        return None

    def certificate(
        self, x: np.ndarray, indices: np.ndarray, scale: np.ndarray, bounds: np.ndarray, grid: dict
    ) -> dict | None:
        """How far design ``x`` is from the best balanced design at its geometry
        (docs/balancing.md): :func:`fourbar.balancing.certificate.certificate` over
        :meth:`inertial_layout`, None without one."""
        layout = self.inertial_layout()
        if layout is None:
            return None
        return self.certificate_record(certificate(layout, self.objectives, x, indices, scale, bounds, grid=grid))

    def certificate_record(self, found: dict) -> dict:
        """The certificate as this linkage's result files hold it (default: as found)."""
        return found

    def buildability(self, x: np.ndarray, mech: Any) -> dict | None:
        """Whether counterweights could build design ``x`` from ``mech``'s links; None when
        the linkage has none."""
        return None

    # -- pictures ------------------------------------------------------------------------

    @abc.abstractmethod
    def comparison_figure(self, path: Any, designs: list, theta1: float, title: str | None = None) -> Any:
        """The designs ``[(label, x)]`` side by side at crank angle ``theta1`` (rad)."""

    @abc.abstractmethod
    def animate(self, path: Any, designs: list, **options: Any) -> list[str]:
        """A GIF of one revolution of the designs ``[(label, x)]`` (``options``: ``rpm``,
        ``frames``); returns the labels of the designs it shows."""

    def responses_figure(self, path: Any, runs: list, title: str | None = None) -> dict:
        """``responses.png``: the responses of ``runs`` ``[(label, series)]`` in :attr:`panels`."""
        return plots.responses_figure(path, runs, title=title, panels=self.panels)
