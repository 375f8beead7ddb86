"""The one place where tests import the orchestration layer (runs, cases, Table 3).

After issue 8 these live in ``fourbar.cases`` (case definitions and the case problem),
``fourbar.run`` (one run) and ``fourbar.reproduce`` (Table 3); a later move changes
only this file.
"""

from fourbar import cases
from fourbar.cases import CASES, case_problem
from fourbar.io import UsageError
from fourbar.mechanism import builtin
from fourbar.reproduce import reproduce, reproduce_runs, table3
from fourbar.run import HV_CHECKPOINTS, run_optimization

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
