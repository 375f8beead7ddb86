"""The one place where tests import the orchestration layer (runs, cases, Table 3).

After issue 8 these live in ``fourbar.experiments.cases`` (case definitions and the case problem),
``fourbar.experiments.run`` (one run) and ``fourbar.experiments.reproduce`` (Table 3); a later move changes
only this file.
"""

from fourbar.experiments import cases
from fourbar.experiments.cases import CASES, case_problem
from fourbar.experiments.reproduce import reproduce, reproduce_runs, table3
from fourbar.experiments.run import HV_CHECKPOINTS, run_optimization
from fourbar.io import UsageError
from fourbar.mechanism import builtin

#: The module whose ``objectives`` the case problem calls (tests wrap it with monkeypatch).
EVALUATION_MODULE = cases

__all__ = [
    "CASES",
    "case_problem",
    "reproduce",
    "reproduce_runs",
    "run_optimization",
    "table3",
    "UsageError",
    "builtin",
    "EVALUATION_MODULE",
    "HV_CHECKPOINTS",
]
