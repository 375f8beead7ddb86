"""The paper's three cases (eqs. 51-56) and the optimisation problem of a case.

A case names the responses whose objectives F_j it minimises. Its problem, on a
mechanism, evaluates F_j / F_j(original) for those responses, so 1 is the original
design and the reduction in percent is 100 (1 - value); in the balanced mode it
minimises the largest of them (a Chebyshev scalarisation, one objective) and carries
the whole vector beside it as the ``"objectives"`` output, which the run's archive keeps.

>>> from fourbar.cases import CASES
>>> CASES[3]
('F_shx', 'F_shy', 'M_sh')
"""
from __future__ import annotations

import numpy as np

from .design import DESIGN_VARIABLES, RESPONSES
from .evaluate import objectives
from .io import UsageError
from .mechanism import Mechanism
from .optim import Problem
from .quality import worst_ratios

__all__ = ["CASES", "case_names", "case_indices", "CaseProblem", "case_problem"]

#: The responses each case minimises.
CASES = {
    1: RESPONSES[:8],
    2: RESPONSES[:9],
    3: ("F_shx", "F_shy", "M_sh"),
}


def case_names(case: int) -> tuple[str, ...]:
    """Names of the case's objectives; :class:`UsageError` (a ValueError) for an unknown case."""
    try:
        return CASES[case]
    except (KeyError, TypeError):
        raise UsageError(f"unknown case {case!r}; choose {', '.join(map(str, CASES))}") from None


def case_indices(case: int) -> np.ndarray:
    """Positions of the case's objectives in :data:`fourbar.RESPONSES`, shape (m,)."""
    return np.array([RESPONSES.index(n) for n in case_names(case)])


class CaseProblem(Problem):
    """The objectives of ``case`` on ``mech``, normalised by the original design's.

    Parameters
    ----------
    mech : Mechanism
        Original design, bounds and crank speed.
    case : int
        1, 2 or 3.
    balanced : bool
        Minimise the largest normalised objective (one objective) instead of the
        vector of them.

    Attributes
    ----------
    case, balanced
    objective_names : tuple of str
        The case's objectives (m of them). (``names`` are the design variables'.)
    indices : ndarray, shape (m,)
        Their positions in :data:`fourbar.RESPONSES`.
    original_objectives : ndarray, shape (12,)
        F_j of the original design, N or N m.
    scale : ndarray, shape (m,)
        ``original_objectives[indices]``: the normalisation.
    grid : dict
        Time grid of :func:`fourbar.objectives` (``mech.grid``).
    """

    def __init__(self, mech: Mechanism, case: int, balanced: bool = False):
        self.case, self.balanced = case, bool(balanced)
        self.objective_names = case_names(case)
        self.indices = case_indices(case)
        self.grid = dict(mech.grid)
        self.original_objectives = objectives(mech.original, **self.grid)
        self.scale = self.original_objectives[self.indices]
        if not np.all(self.scale > 0):
            raise UsageError(f"{mech.name}: the original design has a zero objective in case {case}; "
                             "nothing to reduce")
        n_obj = 1 if self.balanced else len(self.objective_names)
        super().__init__(mech.bounds[:, 0], mech.bounds[:, 1], self._evaluate_case, n_obj, DESIGN_VARIABLES)

    def normalised(self, X):
        """F_j / F_j(original) of the case's objectives for designs ``X`` (n, 16): shape (n, m)."""
        return objectives(X, **self.grid)[:, self.indices] / self.scale

    def _evaluate_case(self, X):
        V = self.normalised(X)
        if not self.balanced:
            return V
        return {"F": worst_ratios(V), "objectives": V}


def case_problem(mech: Mechanism, case: int, *, balanced: bool = False) -> CaseProblem:
    """The :class:`CaseProblem` of ``case`` on ``mech`` (see there)."""
    return CaseProblem(mech, case, balanced)
