"""Hybrid Cuckoo Search and Firefly Algorithm (H-CS-FA), reconstructed.

The paper (Section 3.1) says only that H-CS-FA "is based on the CS algorithm which
incorporates a part of the FA" and that a new solution becomes the best only when all
its objectives are smaller than the best's (Algorithm 2); Algorithms 1 and 2 are
images missing from the text. This is the project's reconstruction (reasons in
``docs/algorithms.md``). One generation, ``2 n`` evaluations in two calls:

1. Lévy-flight eggs, exactly as in CS: ``e_i = u_i + 0.01 L (u_i - best) N(0, 1)``.
2. FA attraction of the eggs: egg ``i`` moves toward every *nest* ``j`` brighter than
   its own nest ``i`` (brightness known from the nests' objective values, so no extra
   evaluation), brightest first, with Yang's move
   ``e_i <- e_i + β(r)(u_j - e_i) + α (rand - 0.5)``, ``r = |e_i - u_j|``; an egg
   whose nest has no brighter nest (the best nest, whose Lévy step is zero) takes
   the FA random walk ``e_i + α (rand - 0.5)`` instead, a local search around the
   best. α decays by δ per generation as in the FA. Clip, evaluate all eggs (one
   call), greedy replacement of nest ``i`` by egg ``i`` under the comparison rule.
3. Discovery of a fraction ``p_a``, exactly as in CS; evaluate (one call); greedy.

The best-so-far is updated by Algorithm 2 after every call.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import kernels
from .compare import brighter_matrix
from .context import Context
from .cuckoo import CuckooSearch, mantegna_sigma
from .firefly import firefly_step, move_order, set_firefly_parameters

__all__ = ["HybridCSFA"]


class HybridCSFA(CuckooSearch):
    """H-CS-FA: Cuckoo Search backbone with a Firefly attraction of the new eggs.

    Parameters
    ----------
    n : int
        Number of nests (paper: 25).
    pa : float
        Discovery rate (paper: 0.25).
    alpha : float
        Initial FA randomisation α0 (paper: 0.5).
    gamma : float
        FA absorption coefficient (paper: 1), unit-cube distances.
    beta0 : float
        FA attractiveness at r = 0 (Yang: 1).
    beta_min : float
        FA minimum attractiveness (Yang: 0.2; the paper's "β0 = 0.2").
    alpha_decay : float
        δ of ``α <- δ α`` per generation (Yang: 0.97).
    beta : float
        Lévy index (1.5).
    step_scale : float
        Lévy step factor (0.01).

    Notes
    -----
    Evaluations: ``n`` for the initial nests, then ``2 n`` per generation (two calls),
    the same as CS, so CS and H-CS-FA compare at equal budgets generation by generation.
    """

    # set by set_firefly_parameters
    alpha: float
    gamma: float
    beta0: float
    beta_min: float
    alpha_decay: float

    name = "hcsfa"
    label = "H-CS-FA"

    def __init__(
        self,
        n: int = 25,
        pa: float = 0.25,
        alpha: float = 0.5,
        gamma: float = 1.0,
        beta0: float = 1.0,
        beta_min: float = 0.2,
        alpha_decay: float = 0.97,
        beta: float = 1.5,
        step_scale: float = 0.01,
    ):
        # the CS backbone: nests, discovery, Levy steps, evaluation counts, set-up, step
        super().__init__(n=n, pa=pa, beta=beta, step_scale=step_scale)
        set_firefly_parameters(self, alpha, gamma, beta0, beta_min, alpha_decay)

    def new_eggs(self, ctx: Context, state: Any, generation: int) -> np.ndarray:
        """Lévy-flight eggs, then their firefly attraction toward the nests brighter than their own."""
        alpha = self.alpha * self.alpha_decay ** (generation - 1)
        if state.code < 0:  # a user's rule: the NumPy path of its methods (the same draws)
            eggs = super().new_eggs(ctx, state, generation)
            # Brightness of the nests, known without evaluating: M[i, j] = nest j brighter than nest i.
            M = brighter_matrix(state.F, ctx.rule)
            return firefly_step(
                eggs,
                state.U,
                M,
                ctx.rng,
                alpha,
                self.beta0,
                self.beta_min,
                self.gamma,
                order=move_order(M),
                walk_unattracted=True,
            )
        # the same steps in two compiled calls: brightness, order and number of moves; then,
        # with lay_eggs' Gaussian draws and firefly_step's uniforms, in that order, the eggs
        M, order, moves = kernels.attraction(state.code, state.F, True)
        a, b, z = ctx.rng.standard_normal((3, *state.U.shape))
        noise = ctx.rng.random((moves, ctx.d))
        return kernels.attracted_eggs(
            state.U,
            ctx.best_u,
            a,
            b,
            z,
            mantegna_sigma(self.beta),
            self.beta,
            self.step_scale,
            M,
            order,
            noise,
            alpha,
            self.beta0,
            self.beta_min,
            self.gamma,
        )
