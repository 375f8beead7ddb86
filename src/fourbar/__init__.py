"""fourbar: joint reactions, driving torque and shaking loads of a planar four-bar,
and their minimisation by Cuckoo Search, Firefly and the hybrid H-CS-FA.

>>> import fourbar
>>> F = fourbar.objectives(fourbar.benchmark.ORIGINAL)
>>> F.shape
(12,)

The names below are loaded on first use (PEP 562), so ``import fourbar`` costs NumPy and
the registry only; the first evaluation loads Numba and the generated kernels.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from . import registry

if TYPE_CHECKING:  # the names as mypy and editors see them
    from .api import objectives, responses
    from .design import DESIGN_VARIABLES, RESPONSES, InfeasibleDesign
    from .experiments.cases import CaseProblem, problem
    from .experiments.results import load_result
    from .linkages.fourbar import benchmark
    from .linkages.fourbar.regressor import INERTIAL_PARAMETERS, inertial_parameters, regressor
    from .model import LinkageModel
    from .threads import get_threads, set_threads

#: Where each public name lives: (module, attribute; None for the module itself).
_LAZY = {
    "objectives": (".api", "objectives"),
    "responses": (".api", "responses"),
    "DESIGN_VARIABLES": (".design", "DESIGN_VARIABLES"),
    "RESPONSES": (".design", "RESPONSES"),
    "InfeasibleDesign": (".design", "InfeasibleDesign"),
    "CaseProblem": (".experiments.cases", "CaseProblem"),
    "problem": (".experiments.cases", "problem"),
    "load_result": (".experiments.results", "load_result"),
    "benchmark": (".linkages.fourbar.benchmark", None),
    "INERTIAL_PARAMETERS": (".linkages.fourbar.regressor", "INERTIAL_PARAMETERS"),
    "inertial_parameters": (".linkages.fourbar.regressor", "inertial_parameters"),
    "regressor": (".linkages.fourbar.regressor", "regressor"),
    "LinkageModel": (".model", "LinkageModel"),
    "set_threads": (".threads", "set_threads"),
    "get_threads": (".threads", "get_threads"),
}

__all__ = [  # written out for linters; the same names as _LAZY's, with the registry
    "registry",
    "objectives",
    "responses",
    "DESIGN_VARIABLES",
    "RESPONSES",
    "InfeasibleDesign",
    "CaseProblem",
    "problem",
    "load_result",
    "benchmark",
    "INERTIAL_PARAMETERS",
    "inertial_parameters",
    "regressor",
    "LinkageModel",
    "set_threads",
    "get_threads",
]
__version__ = "0.1.0"


def __getattr__(name: str) -> Any:
    if name not in _LAZY:
        raise AttributeError(f"module 'fourbar' has no attribute {name!r}")
    module, attr = _LAZY[name]
    value = importlib.import_module(module, __name__)
    if attr is not None:
        value = getattr(value, attr)
    globals()[name] = value  # once: later lookups do not come here
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
