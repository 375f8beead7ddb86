"""Optimisers: Cuckoo Search, Firefly Algorithm, the hybrid H-CS-FA and pymoo's NSGA-II.

Vectorised over the population (one evaluator call per population), multi-objective
by the paper's Algorithm 2 rule, all driven by one loop, :func:`minimize`. See
``docs/algorithms.md``.

>>> from fourbar.optim import Problem, Termination, minimize, HybridCSFA
"""

from .compare import BALANCED_MEMBER, PARETO, RULES, SCALAR, STRICT_ALL, Rule, get_rule, sanitize, update_best
from .context import Context
from .cuckoo import CuckooSearch, levy_steps, mantegna_sigma
from .firefly import FireflyAlgorithm, attractiveness, firefly_move
from .hybrid import HybridCSFA
from .minimize import minimize
from .nsga2 import NSGA2
from .problem import Algorithm, History, OptimizationInterrupted, Problem, Result, State, Termination
from .registry import ALGORITHMS, get_algorithm, label, register

__all__ = [
    "Problem",
    "Termination",
    "Result",
    "History",
    "State",
    "OptimizationInterrupted",
    "Algorithm",
    "Context",
    "CuckooSearch",
    "FireflyAlgorithm",
    "HybridCSFA",
    "NSGA2",
    "ALGORITHMS",
    "get_algorithm",
    "register",
    "label",
    "minimize",
    "Rule",
    "RULES",
    "SCALAR",
    "STRICT_ALL",
    "PARETO",
    "BALANCED_MEMBER",
    "get_rule",
    "sanitize",
    "update_best",
    "levy_steps",
    "mantegna_sigma",
    "attractiveness",
    "firefly_move",
]
