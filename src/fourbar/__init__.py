"""fourbar: joint reactions, driving torque and shaking loads of a planar four-bar,
and their minimisation by Cuckoo Search, Firefly and the hybrid H-CS-FA.

>>> import fourbar
>>> F = fourbar.objectives(fourbar.benchmark.ORIGINAL)
>>> F.shape
(12,)
"""

from . import registry
from .api import objectives, responses
from .design import DESIGN_VARIABLES, RESPONSES, InfeasibleDesign
from .experiments.cases import CaseProblem, problem
from .experiments.results import load_result
from .linkages.fourbar import benchmark
from .linkages.fourbar.regressor import INERTIAL_PARAMETERS, inertial_parameters, regressor
from .model import LinkageModel
from .threads import get_threads, set_threads

__all__ = [
    "DESIGN_VARIABLES",
    "INERTIAL_PARAMETERS",
    "RESPONSES",
    "InfeasibleDesign",
    "LinkageModel",
    "benchmark",
    "registry",
    "inertial_parameters",
    "load_result",
    "objectives",
    "regressor",
    "responses",
    "problem",
    "CaseProblem",
    "set_threads",
    "get_threads",
]
__version__ = "0.1.0"
