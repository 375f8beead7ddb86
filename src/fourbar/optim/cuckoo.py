"""Cuckoo Search (Yang & Deb 2009), after Yang's reference MATLAB code ``cuckoo_search.m``.

One generation (``2 n`` objective evaluations, in two calls of the evaluator):

1. *Lévy flights* (``get_cuckoos``): every nest lays an egg
   ``u_i + 0.01 * L_i * (u_i - best) * N(0, 1)`` with a Mantegna Lévy step ``L_i``
   (β = 1.5) per component; clipped to the box; all ``n`` eggs evaluated in one call;
   greedy replacement of nest ``i`` by egg ``i`` (``get_best_nest``).
2. *Discovery* (``empty_nests``): a fraction ``p_a`` of the components is abandoned
   and rebuilt by a biased random walk ``u + r * (u[perm1] - u[perm2])`` (one
   uniform ``r`` per generation, as in Yang's code), masked per component by
   ``rand > p_a``; clipped; all ``n`` evaluated in one call; greedy replacement.

The initial population costs ``n`` evaluations. Everything runs in the unit cube
(see ``docs/algorithms.md``).
"""

from __future__ import annotations

from math import gamma, pi, sin
from types import SimpleNamespace
from typing import Any

import numpy as np

from . import kernels
from .checks import integer, real
from .compare import Rule, rule_code
from .context import Context
from .problem import Algorithm

__all__ = ["CuckooSearch", "mantegna_sigma", "levy_steps", "lay_eggs", "discover", "greedy_replace"]


def mantegna_sigma(beta: float = 1.5) -> float:
    """Scale of the numerator Gaussian in Mantegna's algorithm.

    Parameters
    ----------
    beta : float
        Lévy index, ``0 < beta < 2``.

    Returns
    -------
    float
        ``(Γ(1+β) sin(πβ/2) / (Γ((1+β)/2) β 2^((β-1)/2)))^(1/β)`` (≈ 0.6966 for β = 1.5).
    """
    num = gamma(1.0 + beta) * sin(pi * beta / 2.0)
    den = gamma((1.0 + beta) / 2.0) * beta * 2.0 ** ((beta - 1.0) / 2.0)
    return (num / den) ** (1.0 / beta)


def levy_steps(rng: np.random.Generator, shape: tuple[int, ...], beta: float = 1.5) -> np.ndarray:
    """Draw Mantegna Lévy steps ``u / |v|^(1/β)``, ``u ~ N(0, σ²)``, ``v ~ N(0, 1)``.

    The tail is ``P(|s| > x) ~ C x^(-β)``: the power of ``|v|`` near 0 gives it.

    Parameters
    ----------
    rng : numpy.random.Generator
    shape : tuple of int
    beta : float

    Returns
    -------
    ndarray, shape ``shape``
    """
    u = rng.standard_normal(shape) * mantegna_sigma(beta)
    v = rng.standard_normal(shape)
    return u / np.abs(v) ** (1.0 / beta)


def lay_eggs(
    U: np.ndarray, best: np.ndarray, rng: np.random.Generator, beta: float = 1.5, step_scale: float = 0.01
) -> np.ndarray:
    """Yang's ``get_cuckoos``: one Lévy-flight egg per nest, clipped to the unit cube.

    Parameters
    ----------
    U : ndarray, shape (n, d)
        Nests, unit cube.
    best : ndarray, shape (d,)
        Best-so-far, unit cube. The step is proportional to ``U - best``, so the best
        nest itself stays put and far nests take big steps.
    rng : numpy.random.Generator
    beta : float
        Lévy index.
    step_scale : float
        Yang's 0.01.

    Returns
    -------
    ndarray, shape (n, d)
    """
    U = np.asarray(U, dtype=np.float64)
    best = np.asarray(best, dtype=np.float64)
    if best.shape != U.shape[1:]:
        raise ValueError(f"best must have shape ({U.shape[1]},), got {best.shape}")
    # the draws of levy_steps, then the Gaussian factor, in one call (the same stream as
    # three calls); the arithmetic in one compiled pass
    a, b, z = rng.standard_normal((3, *U.shape))
    return kernels.lay_eggs(U, best, a, b, z, mantegna_sigma(beta), float(beta), float(step_scale))


def discover(U: np.ndarray, pa: float, rng: np.random.Generator) -> np.ndarray:
    """Yang's ``empty_nests``: rebuild a fraction ``pa`` of the components by a biased walk.

    Parameters
    ----------
    U : ndarray, shape (n, d)
        Nests, unit cube.
    pa : float
        Discovery rate.
    rng : numpy.random.Generator

    Returns
    -------
    ndarray, shape (n, d)
        ``U + r * (U[perm1] - U[perm2]) * (rand(n, d) > pa)``, clipped, with one
        uniform ``r`` for the whole generation (Yang's ``rand`` without arguments).
    """
    U = np.asarray(U, dtype=np.float64)
    n = U.shape[0]
    # keep (n, d), then r: one call, the same stream as two
    draws = rng.random(U.size + 1)
    p1 = rng.permutation(n)
    return kernels.discover(U, draws[:-1].reshape(U.shape), float(pa), float(draws[-1]), p1, rng.permutation(n))


def greedy_replace(U: np.ndarray, F: np.ndarray, U_new: np.ndarray, F_new: np.ndarray, rule: Rule) -> np.ndarray:
    """Replace nest ``i`` by trial ``i`` where ``rule.accept(F_new[i], F[i])`` (in place).

    Parameters
    ----------
    U, U_new : ndarray, shape (n, d)
    F, F_new : ndarray, shape (n, m)
    rule : Rule

    Returns
    -------
    ndarray, shape (n,), bool
        Which nests were replaced.
    """
    code = rule_code(rule, F, F_new)
    if (
        code >= 0
        and F.ndim == 2
        and F.shape == F_new.shape
        and U.shape == U_new.shape
        and U.shape[0] == F.shape[0]
        and U.dtype == U_new.dtype == np.float64
    ):
        return kernels.greedy_replace(code, U, F, U_new, F_new)
    ok = rule.accept(F_new, F)
    np.copyto(U, U_new, where=ok[:, None])
    np.copyto(F, F_new, where=ok[:, None])
    return ok


class CuckooSearch(Algorithm):
    """Cuckoo Search of Yang & Deb, reference-code version.

    Parameters
    ----------
    n : int
        Number of nests (paper: 25).
    pa : float
        Discovery rate of alien eggs (paper: 0.25).
    beta : float
        Lévy index of the Mantegna steps (Yang: 1.5).
    step_scale : float
        Factor of the Lévy step (Yang: 0.01).

    Notes
    -----
    Evaluations: ``n`` for the initial nests, then ``2 n`` per generation (two calls
    of the evaluator with ``n`` rows each).
    """

    name = "cs"
    label = "CS"

    def __init__(self, n: int = 25, pa: float = 0.25, beta: float = 1.5, step_scale: float = 0.01):
        self.n = integer("n", n, 2)
        self.pa = real("pa", pa, 0.0, 1.0)
        self.beta = real("beta", beta, 0.0, 2.0, low_open=True, high_open=True)
        self.step_scale = real("step_scale", step_scale, 0.0, low_open=True)

    def initial_evaluations(self) -> int:
        return self.n

    def evaluations_per_generation(self) -> int:
        return 2 * self.n

    def setup(self, ctx: Context) -> SimpleNamespace:
        U = ctx.initial_population(self.n)
        F = ctx.evaluate(U)
        # code: the compiled rule for the population's (n, m) float64 values, or -1 (kernels.py)
        return SimpleNamespace(U=U, F=F, code=rule_code(ctx.rule, F))

    def step(self, ctx: Context, state: Any, generation: int) -> None:
        self._replace(state, self.new_eggs(ctx, state, generation), ctx)
        self._replace(state, discover(state.U, self.pa, ctx.rng), ctx)

    def new_eggs(self, ctx: Context, state: Any, generation: int) -> np.ndarray:
        """The generation's eggs (n, d), before they are evaluated: the Lévy flights in CS.

        The hook through which H-CS-FA adds its firefly attraction.
        """
        return lay_eggs(state.U, ctx.best_u, ctx.rng, self.beta, self.step_scale)

    @staticmethod
    def _replace(state: Any, trial: np.ndarray, ctx: Context) -> None:
        """Evaluate ``trial`` (n, d) and replace the nests it beats (greedy, the run's rule)."""
        F_trial = ctx.evaluate(trial)
        if state.code >= 0:  # the arrays fit (the driver's own): no checks
            kernels.greedy_replace(state.code, state.U, state.F, trial, F_trial)
        else:
            greedy_replace(state.U, state.F, trial, F_trial, ctx.rule)
