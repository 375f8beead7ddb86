"""A case problem as a pymoo ``Problem``, for any pymoo algorithm (NSGA-II/III, MOEA/D, SMS-EMOA, ...).

:class:`PymooCaseProblem` evaluates the whole population in one
:func:`fourbar.objectives` call (pymoo's vectorised ``_evaluate(X, out)``), in the
user's variables (``xl``, ``xu`` are the bounds), with ``F`` = F_j / F_j(original).

Constraint, declared only when the box holds infeasible designs: a four-bar with
positive lengths assembles at every crank angle iff ``L1 + L4 <= L2 + L3`` and
``|L4 - L1| >= |L2 - L3|`` (the crank tip's distance to O4 runs over
``[|L4 - L1|, L4 + L1]`` in a revolution and must stay within ``[|L2 - L3|, L2 + L3]``).
:func:`can_be_infeasible` checks these over the box, with the positivity of the
lengths, masses and inertias; when no design of the box can fail (B1's box), the
problem has no constraint, so algorithms without constraint handling (MOEA/D) run.
Otherwise (e.g. "b1-wide") it has one inequality constraint ``G <= 0``,
``G = max(L1 + L4 - L2 - L3, |L2 - L3| - |L4 - L1|)`` in metres, and ``G = 1`` for a
design that is not physical or that the evaluator finds infeasible anyway. In both
cases an infeasible row's ``F`` is :data:`PENALTY` in every objective (pymoo's
normalisations need finite values), so an algorithm that ignores constraints only
sees very bad designs.

With a transmission-angle rule (``case_problem.min_transmission_angle``, degrees)
there is always a constraint: ``G = max(assembly, rule)``, the rule's part being
``radians(limit) - worst transmission angle`` in rad (1 where the crank cannot turn).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pymoo.core.problem import Problem

from .assembly import worst_transmission_angle
from .design import DESIGN_VARIABLES

if TYPE_CHECKING:
    from .cases import CaseProblem

__all__ = ["PymooCaseProblem", "PENALTY", "can_be_infeasible", "assembly_violation"]

#: F given to pymoo for an infeasible design (the feasible values are about 1).
PENALTY = 1e6

_L = [DESIGN_VARIABLES.index(n) for n in ("L1", "L2", "L3", "L4")]
_POSITIVE = [DESIGN_VARIABLES.index(n) for n in ("L1", "L2", "L3", "L4", "m1", "m2", "m3", "J1", "J2", "J3")]
_D = [DESIGN_VARIABLES.index(n) for n in ("d1", "d2", "d3")]


def assembly_violation(X: np.ndarray) -> np.ndarray:
    """``max(L1 + L4 - L2 - L3, |L2 - L3| - |L4 - L1|)`` of designs ``X`` (n, 16), m: shape (n,).

    ``<= 0`` iff the linkage assembles over the whole revolution.
    """
    L1, L2, L3, L4 = (X[:, k] for k in _L)
    return np.maximum(L1 + L4 - L2 - L3, np.abs(L2 - L3) - np.abs(L4 - L1))


def can_be_infeasible(bounds: np.ndarray) -> bool:
    """Does the box ``bounds`` (16, 2) hold a design that is not physical or does not assemble?

    Exact for the assembly conditions (their extremes over a box are at its corners
    or where ``|L4 - L1|`` is 0); strict, so a box touching the boundary counts as
    possibly infeasible.
    """
    lo, hi = bounds[:, 0], bounds[:, 1]
    if np.any(lo[_POSITIVE] <= 0) or np.any(lo[_D] < 0):
        return True
    (l1, h1), (l2, h2), (l3, h3), (l4, h4) = ((lo[k], hi[k]) for k in _L)
    longest = h1 + h4 - (l2 + l3)  # max of L1 + L4 - L2 - L3
    gap = 0.0 if (l4 <= h1 and l1 <= h4) else max(l4 - h1, l1 - h4)  # min of |L4 - L1|
    spread = max(abs(h2 - l3), abs(h3 - l2))  # max of |L2 - L3|
    return not (longest < 0 and spread < gap)


class PymooCaseProblem(Problem):
    """pymoo ``Problem`` of a :class:`fourbar.cases.CaseProblem` (vectorised, picklable).

    Parameters
    ----------
    case_problem : CaseProblem
        E.g. ``fourbar.problem(3)``; ``case_problem.to_pymoo()`` builds this.

    Attributes
    ----------
    case_problem : CaseProblem
    constrained : bool
        True when one inequality constraint is declared (see the module's doc).
    """

    def __init__(self, case_problem: CaseProblem):
        self.case_problem = case_problem
        # the constraint is the four-bar's assembly; another linkage's infeasible designs get PENALTY alone
        self.constrained = case_problem.mechanism.linkage == "four-bar" and (
            can_be_infeasible(case_problem.bounds) or case_problem.min_transmission_angle is not None
        )
        super().__init__(
            n_var=case_problem.d,
            n_obj=case_problem.n_obj,
            n_ieq_constr=1 if self.constrained else 0,
            xl=case_problem.lower.copy(),
            xu=case_problem.upper.copy(),
            vtype=float,
        )

    def _evaluate(self, X: np.ndarray, out: dict[str, Any], *args: Any, **kwargs: Any) -> None:
        X = np.ascontiguousarray(X, dtype=np.float64)
        F = self.case_problem.evaluate(X)
        bad = ~np.all(np.isfinite(F), axis=1)
        out["F"] = np.where(bad[:, None], PENALTY, F)
        if self.constrained:
            G = assembly_violation(X)
            limit = self.case_problem.min_transmission_angle
            if limit is not None:
                mu = worst_transmission_angle(X)
                G = np.maximum(G, np.where(np.isnan(mu), 1.0, np.radians(limit) - mu))
            out["G"] = np.where(bad, np.maximum(G, 1.0), G)[:, None]
