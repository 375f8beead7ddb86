"""The one place where tests import the orchestration layer (runs, cases, Table 3).

Issue 8 splits ``fourbar.experiments`` (case definitions and the case problem; a run;
``reproduce``/``table3``; argparse in ``cli.py``). Tests import these names from here,
so that move changes only this file.
"""
from fourbar import experiments
from fourbar.experiments import CASES, case_problem, reproduce, reproduce_runs, run_optimization, table3
from fourbar.io import UsageError
from fourbar.mechanism import builtin

#: The module whose ``objectives`` the case problem calls (tests wrap it with monkeypatch).
EVALUATION_MODULE = experiments
#: Generations at which a run records its archive's hypervolume.
HV_CHECKPOINTS = experiments.HV_CHECKPOINTS

__all__ = ["CASES", "case_problem", "reproduce", "reproduce_runs", "run_optimization", "table3", "UsageError",
           "builtin", "EVALUATION_MODULE", "HV_CHECKPOINTS"]
