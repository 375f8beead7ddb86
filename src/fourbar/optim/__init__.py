"""Optimisers of the paper: Cuckoo Search, Firefly Algorithm and the hybrid H-CS-FA.

Pure NumPy, vectorised over the population (one evaluator call per population),
multi-objective by the paper's Algorithm 2 rule. See ``docs/algorithms.md``.

>>> from fourbar.optim import Problem, Termination, minimize, HybridCSFA
"""
from .compare import PARETO, RULES, SCALAR, STRICT_ALL, Rule, get_rule, sanitize, update_best
from .cuckoo import CuckooSearch, levy_steps, mantegna_sigma
from .firefly import FireflyAlgorithm, attractiveness, firefly_move
from .hybrid import HybridCSFA
from .minimize import ALGORITHMS, get_algorithm, minimize
from .problem import Algorithm, History, OptimizationInterrupted, Problem, Result, State, Termination

__all__ = [
    "Problem", "Termination", "Result", "History", "State", "OptimizationInterrupted", "Algorithm",
    "CuckooSearch", "FireflyAlgorithm", "HybridCSFA", "ALGORITHMS", "get_algorithm", "minimize",
    "Rule", "RULES", "SCALAR", "STRICT_ALL", "PARETO", "get_rule", "sanitize", "update_best",
    "levy_steps", "mantegna_sigma", "attractiveness", "firefly_move",
]
