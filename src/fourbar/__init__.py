"""fourbar: joint reactions, driving torque and shaking loads of a planar four-bar,
and their minimisation by Cuckoo Search, Firefly and the hybrid H-CS-FA.

>>> import fourbar
>>> F = fourbar.objectives(fourbar.benchmark.ORIGINAL)
>>> F.shape
(12,)
"""
import os

# OpenMP threads that spin while waiting steal the core from the caller on a busy
# 2-core machine: a 50-design population then took 15x longer than serially.
# Passive waiting makes small parallel calls cheap; set before numba loads libgomp.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

from . import benchmark  # noqa: E402
from .design import DESIGN_VARIABLES, RESPONSES, InfeasibleDesign  # noqa: E402
from .evaluate import objectives, responses  # noqa: E402
from .regressor import INERTIAL_PARAMETERS, inertial_parameters, regressor  # noqa: E402

__all__ = ["DESIGN_VARIABLES", "INERTIAL_PARAMETERS", "RESPONSES", "InfeasibleDesign",
           "benchmark", "inertial_parameters", "objectives", "regressor", "responses"]
__version__ = "0.1.0"
