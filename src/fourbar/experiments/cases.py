"""The paper's three cases (eqs. 51-56) and the optimisation problem of a case.

A case names the responses whose objectives F_j it minimises: one of the paper's (1, 2,
3) or a designer's own, a tuple of names among the responses and the resultant
magnitudes (:mod:`fourbar.objective_sets`; ``--objectives F_shx F_shy``). Its problem, on a
mechanism, evaluates F_j / F_j(original) for those responses, so 1 is the original
design and the reduction in percent is 100 (1 - value); in the balanced mode it
minimises the largest of them (a Chebyshev scalarisation, one objective) and carries
the whole vector beside it as the ``"objectives"`` output, which the run's archive keeps.

>>> from fourbar.experiments.cases import CASES
>>> CASES[3]
('F_shx', 'F_shy', 'M_sh')
"""

from __future__ import annotations

import dataclasses
import os
from typing import Any

import numba
import numpy as np
from numpy.typing import ArrayLike

from .. import objective_sets, registry
from ..design import RESPONSES
from ..io import UsageError
from ..mechanism import Mechanism, builtin, load_bounds, load_mechanism, validate
from ..model import LinkageModel
from ..optim import Problem
from .quality import worst_ratios

__all__ = [
    "CASES",
    "case_names",
    "case_indices",
    "case_field",
    "case_text",
    "case_folder",
    "CaseProblem",
    "case_problem",
    "problem",
]

#: The responses each case minimises.
CASES = {
    1: RESPONSES[:8],
    2: RESPONSES[:9],
    3: ("F_shx", "F_shy", "M_sh"),
}


def _is_custom(case: Any) -> bool:
    return isinstance(case, (tuple, list))


def case_names(case: Any, linkage: Any = None) -> tuple[str, ...]:
    """Names of the case's objectives (of ``linkage``: a name or a
    :class:`fourbar.model.LinkageModel`, default the four-bar): a paper case's (1, 2, 3)
    or, for a tuple of names, those names checked (:func:`fourbar.objective_sets.parse`);
    :class:`UsageError` (a ValueError) for an unknown case or name."""
    model = registry.get(linkage)
    if _is_custom(case):
        return objective_sets.parse(case, model)
    cases = model.cases
    if isinstance(case, (bool, np.bool_)) or not isinstance(case, (int, np.integer)) or int(case) not in cases:
        raise UsageError(f"unknown case {case!r}; choose {', '.join(map(str, cases))}")
    return cases[int(case)]


def case_indices(case: Any, linkage: Any = None) -> np.ndarray:
    """Positions of the case's objectives in the extended objective vector (the linkage's
    responses, then its resultant magnitudes: :func:`fourbar.objective_sets.choices`), shape (m,)."""
    model = registry.get(linkage)
    return objective_sets.indices(case_names(case, model), model)


def case_field(case: Any) -> int | None:
    """The ``"case"`` of a result: the paper case's number, None for a designer's own
    objectives (then ``"objective_names"`` says which)."""
    return None if _is_custom(case) else int(case)


def case_folder(case: Any, names: Any = None) -> str:
    """A file-name part: "case3", or "objectives-F_sh-M1" for a designer's own (``case``
    None or a tuple of names; ``names`` the objective names when ``case`` is None)."""
    if case is None or _is_custom(case):
        return "objectives-" + "-".join(case if _is_custom(case) else (names or ()))
    return f"case{case}"


def case_text(case: Any, names: Any = None, capital: bool = False) -> str:
    """ "case 3", or "objectives F_shx, F_shy" for a designer's own (``case`` None or a
    tuple of names; ``names`` the objective names when ``case`` is None); ``capital``:
    "Case 3", "Objectives F_shx, F_shy" (a title's)."""
    if case is None or _is_custom(case):
        text = "objectives " + ", ".join(case if _is_custom(case) else (names or ()))
    else:
        text = f"case {case}"
    return text[:1].upper() + text[1:] if capital else text


@numba.njit(cache=True, nogil=True)
def _scaled_columns(F: np.ndarray, columns: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """``F[:, columns] / scale``: F (n, k), columns (m,) int, scale (m,) -> a new array (n, m).

    The NumPy selection and division bit for bit, in one compiled pass: inside an
    optimiser's loop, right after the kernel, those two operations cost about 25 µs a call.
    """
    V = np.empty((F.shape[0], columns.shape[0]))
    for i in range(F.shape[0]):
        for k in range(columns.shape[0]):
            V[i, k] = F[i, columns[k]] / scale[k]
    return V


class CaseProblem(Problem):
    """The objectives of ``case`` on ``mech``, normalised by the original design's.

    Parameters
    ----------
    mech : Mechanism
        Original design, bounds and crank speed; its linkage (``mech.model``) gives the
        design variables, responses and cases (the four-bar's are written below).
    case : int or tuple of str
        1, 2 or 3, or a designer's own objectives: names among the responses and the
        resultant magnitudes ``F_O1``..``F_O4``, ``F_sh`` (:mod:`fourbar.objective_sets`).
    norm : str
        How a series becomes one number (:data:`fourbar.objective_sets.NORMS`): "paper"
        (F_j, eq. 51; the default), "rms" or "peak".
    balanced : bool
        Minimise the largest normalised objective (one objective) instead of the
        vector of them.

    Attributes
    ----------
    case, balanced
    mechanism : Mechanism
        The mechanism (original design, bounds, rpm).
    objective_names : tuple of str
        The case's objectives (m of them). (``names`` are the design variables'.)
    original_design : ndarray, shape (16,)
        ``mechanism.original``, SI units; its objectives are all 1.
    bounds : ndarray, shape (16, 2)
        ``[low, high]`` of each design variable (``lower``, ``upper`` as columns).
    indices : ndarray, shape (m,)
        Their positions in the extended objective vector: :data:`fourbar.RESPONSES`,
        then the magnitudes (:func:`fourbar.objective_sets.choices`).
    original_objectives : ndarray, shape (12,), or (17,) with a magnitude among the objectives
        F_j of the original design, N or N m (the extended vector when a magnitude is asked).
    scale : ndarray, shape (m,)
        ``original_objectives[indices]``: the normalisation.
    grid : dict
        Time grid of :func:`fourbar.objectives` (``mech.grid``).
    min_transmission_angle : float or None
        The mechanism's rule, degrees: a design whose transmission angle leaves
        [this, 180 - this] over the revolution is infeasible (a row of ``inf``).
        ``original_objectives`` are computed without it (the original may break it).
    """

    def __init__(self, mech: Mechanism, case: int, balanced: bool = False, norm: str = "paper"):
        if norm not in objective_sets.NORMS:
            raise UsageError(f"unknown norm {norm!r}; choose {' | '.join(objective_sets.NORMS)}")
        self.norm = norm
        self.objective_names = case_names(case, mech.linkage)
        validate(mech)  # the original inside its bounds, among the rest
        self.case = self.objective_names if _is_custom(case) else int(case)
        self.balanced = bool(balanced)
        self.mechanism = mech
        self.indices = case_indices(case, mech.linkage)
        self.magnitudes = objective_sets.has_magnitudes(self.indices, self.model)
        self.grid = dict(mech.grid)
        self.min_transmission_angle = mech.min_transmission_angle
        self.original_objectives = self._objectives(mech.original, **self.grid)  # the rule does not apply
        self.scale = self.original_objectives[self.indices]
        if not np.all(self.scale > 0):
            raise UsageError(
                f"{mech.name}: the original design has a zero objective in {case_text(self.case)}; nothing to reduce"
            )
        n_obj = 1 if self.balanced else len(self.objective_names)
        super().__init__(mech.bounds[:, 0], mech.bounds[:, 1], self._evaluate_case, n_obj, self.model.design_variables)

    def _objectives(self, X: np.ndarray, **grid: Any) -> np.ndarray:
        """The measure :attr:`norm` of every response of designs (n, d) or (d,): the
        linkage's evaluator for the paper's F_j (with the magnitudes appended when one is
        an objective), :func:`fourbar.objective_sets.measured` for the RMS or the peak."""
        if self.norm == "paper":
            F = self.model.objectives(X, **grid)
            return objective_sets.extend(F, self.model) if self.magnitudes else F
        rule = {k: grid.pop(k) for k in ("min_transmission_angle",) if k in grid}
        one = np.ndim(X) == 1
        M = objective_sets.measured(self.model, X, self.norm, self.magnitudes, grid, rule)
        return M[0] if one else M

    @property
    def model(self) -> LinkageModel:
        """The mechanism's :class:`fourbar.model.LinkageModel`."""
        return self.mechanism.model

    @property
    def layout(self) -> Any:
        """The linkage's :class:`fourbar.balancing.layout.InertialLayout` (None without one),
        its regressor giving the rows of the extended objectives when a magnitude is asked
        (:func:`fourbar.objective_sets.stacked_layout`) and those of one period with
        ``norm="rms"`` (:func:`~fourbar.objective_sets.period_layout`): what :attr:`indices`
        index; with ``norm="peak"`` the stacked rows marked ``peak`` (each objective the
        largest of its rows, :func:`~fourbar.objective_sets.norm_layout`)."""
        layout = self.model.inertial_layout()
        if self.norm == "paper" and not self.magnitudes:
            return layout
        return objective_sets.norm_layout(layout, self.model, self.norm, self.magnitudes)

    def all_objectives(self, X: Any, **grid: Any) -> np.ndarray:
        """F_j of designs ``X`` (n, d) or (d,) in the vector :attr:`indices` index (N, N m)."""
        return self._objectives(X, **grid)

    @property
    def original_design(self) -> np.ndarray:
        """The mechanism's original design (d,), SI units: the one every objective is normalised by."""
        return self.mechanism.original.copy()

    @property
    def bounds(self) -> np.ndarray:
        """The design box (d, 2): [low, high] per design variable, SI units."""
        return np.column_stack([self.lower, self.upper])

    def normalised(self, X: ArrayLike) -> np.ndarray:
        """F_j / F_j(original) of the case's objectives for designs ``X`` (n, 16): shape (n, m).

        ``inf`` in every column of a design that is not physical, cannot be assembled or
        breaks the mechanism's transmission-angle rule.
        """
        # as_designs gives (n, d), one design too
        return _scaled_columns(
            self._objectives(self.model.as_designs(X)[0], **self.grid, **self.mechanism.rule),
            self.indices,
            self.scale,
        )

    def __call__(self, X: ArrayLike) -> np.ndarray:
        """The problem's values ``F`` for designs ``X`` (n, d): shape (n, n_obj); for one
        design (d,) or a mapping of names, shape (n_obj,) (as :func:`fourbar.objectives`).

        The normalised objectives F_j / F_j(original) in :attr:`objective_names` order,
        or for a balanced problem their largest (n_obj = 1: its one value is the largest
        of the :attr:`objective_names`' ratios); rows of ``inf`` for infeasible designs.
        """
        A, one = self.model.as_designs(X)
        F = self.evaluate(A)
        return F[0] if one else F

    def scipy_objective(self, x: ArrayLike) -> float | np.ndarray:
        """The balanced problem's value in scipy's conventions (``scipy.optimize``).

        Parameters
        ----------
        x : array_like, shape (16,) or (16, S)
            One design, or ``S`` designs as columns (what ``differential_evolution``
            passes with ``vectorized=True``).

        Returns
        -------
        float or ndarray, shape (S,)
            The largest F_j / F_j(original) of the case; ``inf`` for an infeasible
            design (scipy's derivative-free methods handle it; do not polish with a
            gradient method across the infeasible region).

        Raises
        ------
        ValueError
            For a problem of several objectives (``balanced=False``): scipy minimises
            one number.
        """
        if self.n_obj != 1:
            raise ValueError(
                f"scipy minimises one objective; {case_text(self.case)} has {self.n_obj}: "
                "use fourbar.problem(case, balanced=True)"
            )
        A = np.asarray(x)
        if A.ndim == 2 and A.shape[0] == self.d:
            return self.evaluate(self.model.as_designs(A.T)[0])[:, 0]
        if A.ndim == 1:
            return float(self.evaluate(self.model.as_designs(A)[0])[0, 0])
        raise ValueError(f"x must have shape ({self.d},) or ({self.d}, S), got {A.shape}")

    def to_pymoo(self) -> Any:
        """This problem as a pymoo ``Problem`` (see :class:`fourbar.pymoo_adapter.PymooCaseProblem`)."""
        from ..pymoo_adapter import PymooCaseProblem

        return PymooCaseProblem(self)

    def _evaluate_case(self, X: np.ndarray) -> np.ndarray | dict[str, np.ndarray]:
        V = self.normalised(X)
        if not self.balanced:
            return V
        return {"F": worst_ratios(V), "objectives": V}

    def __repr__(self) -> str:
        mode = ", balanced" if self.balanced else ""
        rule = (
            "" if self.min_transmission_angle is None else f", min_transmission_angle={self.min_transmission_angle:g}"
        )
        return (
            f"CaseProblem(case={self.case!r}{mode}, mechanism={self.mechanism.name!r}, "
            f"bounds={self.mechanism.bounds_name!r}, rpm={self.mechanism.rpm:g}{rule}, "
            f"objectives={list(self.objective_names)})"
        )


def case_problem(mech: Mechanism, case: Any, *, balanced: bool = False, norm: str = "paper") -> CaseProblem:
    """The :class:`CaseProblem` of ``case`` on ``mech`` (see there)."""
    return CaseProblem(mech, case, balanced, norm)


def problem(
    case: int,
    *,
    bounds: str | os.PathLike | None = None,
    mechanism: Mechanism | str | os.PathLike | None = None,
    balanced: bool = False,
    rpm: float | None = None,
    min_transmission_angle: float | None = None,
    linkage: str | None = None,
) -> CaseProblem:
    """The paper's optimisation problem of ``case``, ready for fourbar, scipy and pymoo.

    Parameters
    ----------
    case : int
        1 (the 8 reaction components), 2 (the reactions and M1) or 3 (F_shx, F_shy,
        M_sh); anything else is a ``ValueError``.
    bounds : str or path, optional
        ``"b1"``, ``"b1-wide"`` or a TOML file with a ``[bounds]`` table. Default: the
        mechanism's own bounds (``"b1"`` for the built-in benchmark B1).
    mechanism : Mechanism, str or path, optional
        A :class:`fourbar.mechanism.Mechanism` or a mechanism TOML file; default B1.
    balanced : bool
        Minimise the largest F_j / F_j(original) (one objective) instead of the vector.
    rpm : float, optional
        Crank speed (default the mechanism's, 300 for B1); the grid is one
        revolution in 200 steps.
    min_transmission_angle : float, optional
        Degrees in [0, 90]: designs whose transmission angle leaves [this, 180 - this]
        anywhere in the revolution are infeasible (default the mechanism's
        ``[constraints]``, none for B1). F_j(original) is computed without it.
    linkage : str, optional
        ``"slider-crank"``: without ``mechanism``, B2 with the bounds "b2" (or
        ``bounds``); its designs have the 12 variables of
        :data:`fourbar.linkages.slider_crank.evaluate.DESIGN_VARIABLES`. A mechanism file says its own.

    Returns
    -------
    CaseProblem
        Picklable. ``names`` (the 16 design variables), ``objective_names``,
        ``original_design`` (16,), ``original_objectives`` (12,), ``bounds`` (16, 2),
        ``n_obj``; calling it on designs (n, 16) gives F_j / F_j(original) (n, n_obj),
        1 at the original design, ``inf`` rows for infeasible designs. Use it with
        :func:`fourbar.optim.minimize`, with scipy through :meth:`CaseProblem.scipy_objective`
        (balanced problems) and with pymoo through :meth:`CaseProblem.to_pymoo`.

    Examples
    --------
    >>> import fourbar
    >>> p = fourbar.problem(3)
    >>> p.objective_names, p.n_obj, p.bounds.shape
    (('F_shx', 'F_shy', 'M_sh'), 3, (16, 2))
    >>> p(p.original_design).tolist()
    [[1.0, 1.0, 1.0]]
    """
    if mechanism is None:
        mech = builtin(bounds, linkage)
    else:
        mech = mechanism if isinstance(mechanism, Mechanism) else load_mechanism(mechanism)
        if linkage is not None and linkage != mech.linkage:
            raise UsageError(f"{mech.name} is a {mech.linkage}, not a {linkage}")
        if bounds is not None:
            box, name = load_bounds(bounds, mech.linkage, base=mech.bounds)  # a partial file: the rest around it
            mech = dataclasses.replace(mech, bounds=box, bounds_name=name)
    if rpm is not None:
        if isinstance(rpm, bool) or not isinstance(rpm, (int, float, np.integer, np.floating)):
            raise TypeError(f"rpm must be a number, got {rpm!r}")
        mech = dataclasses.replace(mech, rpm=float(rpm))
    if min_transmission_angle is not None:
        mech = dataclasses.replace(mech, min_transmission_angle=min_transmission_angle)
    return CaseProblem(mech, case, balanced)
