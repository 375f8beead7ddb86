"""A case problem as a pymoo ``Problem``, for any pymoo algorithm (NSGA-II/III, MOEA/D, SMS-EMOA, ...).

:class:`PymooCaseProblem` evaluates the whole population in one
:func:`fourbar.objectives` call (pymoo's vectorised ``_evaluate(X, out)``), in the
user's variables (``xl``, ``xu`` are the bounds), with ``F`` = F_j / F_j(original).

Constraint, declared only when the box holds infeasible designs: a four-bar with
positive lengths assembles at every crank angle iff ``L1 + L4 <= L2 + L3`` and
``|L4 - L1| >= |L2 - L3|`` (the crank tip's distance to O4 runs over
``[|L4 - L1|, L4 + L1]`` in a revolution and must stay within ``[|L2 - L3|, L2 + L3]``).
:func:`fourbar.linkages.fourbar.assembly.can_be_infeasible` checks these over the box, with the positivity of the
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

if TYPE_CHECKING:
    from .experiments.cases import CaseProblem

__all__ = ["PymooCaseProblem", "PENALTY"]

#: F given to pymoo for an infeasible design (the feasible values are about 1).
PENALTY = 1e6


class PymooCaseProblem(Problem):
    """pymoo ``Problem`` of a :class:`fourbar.experiments.cases.CaseProblem` (vectorised, picklable).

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
        # a linkage without a constraint of its own (LinkageModel.constraint_violation) gets PENALTY alone
        model = case_problem.mechanism.model
        probe = model.constraint_violation(case_problem.lower[None, :], case_problem.min_transmission_angle)
        self.constrained = probe is not None and (
            model.can_be_infeasible(case_problem.bounds) or case_problem.min_transmission_angle is not None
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
            G = self.case_problem.mechanism.model.constraint_violation(X, self.case_problem.min_transmission_angle)
            assert G is not None  # constrained only when the linkage has a constraint (__init__)
            out["G"] = np.where(bad, np.maximum(G, 1.0), G)[:, None]
