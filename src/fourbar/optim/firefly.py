"""Firefly Algorithm (Yang 2008), after Yang's reference MATLAB code ``fa_mincon.m``.

One generation (``n`` objective evaluations, one call of the evaluator):

* rank the fireflies by brightness (lower objective = brighter; several objectives:
  the comparison rule, by default the paper's Algorithm 2 "strictly smaller in every
  objective");
* every firefly ``i`` moves toward every firefly ``j`` brighter than it, in
  increasing order of dimness of ``j`` (Yang sorts the population first)::

      r = |u_i - u_j_old|                         (unit cube, Euclidean)
      β = (β0 - βmin) exp(-γ r²) + βmin
      u_i <- u_i + β (u_j_old - u_i) + α (rand(d) - 0.5)

  where ``u_i`` is the firefly's current (already partly moved) position and
  ``u_j_old`` the attractor's position at the start of the generation;
* a firefly that no other is brighter than (the brightest, or a non-dominated one)
  takes a random walk ``u_i + α (rand(d) - 0.5)`` (Yang's rule "if there is no
  brighter one, it moves randomly"; without it a multi-objective population under
  the strict rule can freeze, see ``docs/algorithms.md``);
* clip to the unit cube, evaluate the whole population, ``α <- δ α``.

``scale = |Ub - Lb|`` of Yang's code is 1 because everything runs in the unit cube.
α decays geometrically, ``α_k = α0 δ^(k-1)`` in generation ``k`` with ``δ = 0.97``
(Yang's ``alpha = alpha*delta``), which does not depend on the budget, so a run
with a larger budget repeats the shorter run exactly as its prefix.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import kernels
from .checks import integer, real
from .compare import brighter_matrix, rule_code
from .context import Context
from .problem import Algorithm

__all__ = ["FireflyAlgorithm", "attractiveness", "firefly_move", "firefly_step", "move_order", "set_firefly_parameters"]


def attractiveness(r2: ArrayLike, beta0: float = 1.0, beta_min: float = 0.2, gamma: float = 1.0) -> np.ndarray:
    """Yang's attractiveness ``β = (β0 - βmin) exp(-γ r²) + βmin``.

    Parameters
    ----------
    r2 : array_like
        Squared distances.
    beta0, beta_min, gamma : float

    Returns
    -------
    ndarray, same shape as ``r2``
    """
    return (beta0 - beta_min) * np.exp(-gamma * np.asarray(r2, dtype=np.float64)) + beta_min


def move_order(brighter: np.ndarray) -> np.ndarray:
    """Order in which attractors act: brightest first (Yang sorts by brightness).

    Parameters
    ----------
    brighter : ndarray, shape (k, k), bool
        ``brighter[i, j]``: ``j`` is brighter than ``i`` (attractors among themselves).

    Returns
    -------
    ndarray, shape (k,), int
        Attractors sorted by the number of attractors brighter than them, ties by
        index (stable). For one objective this is the ascending sort by value.
    """
    return kernels.move_order(np.asarray(brighter, dtype=np.bool_))


def _move_arguments(
    U: ArrayLike, A: ArrayLike, brighter: ArrayLike, order: ArrayLike | None
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The arrays of a firefly move, checked (the kernel reads them unchecked), and its order."""
    U = np.asarray(U, dtype=np.float64)
    A = np.asarray(A, dtype=np.float64)
    brighter = np.asarray(brighter, dtype=np.bool_)
    if (
        brighter.ndim != 2
        or U.ndim != 2
        or U.shape[0] != brighter.shape[0]
        or A.shape != (brighter.shape[1], U.shape[1])
    ):
        raise ValueError(
            f"shapes do not match: U {U.shape} (n, d), A {A.shape} (k, d), brighter {brighter.shape} (n, k)"
        )
    n, k = brighter.shape
    if order is None:
        order = move_order(brighter) if n == k else np.arange(k)
    order = np.asarray(order, dtype=np.int64)
    if order.ndim != 1 or (order.size and not (order.min() >= 0 and order.max() < k)):
        raise ValueError(f"order must hold attractor indices 0..{k - 1}")
    return U, A, brighter, order


def firefly_move(
    U: np.ndarray,
    A: np.ndarray,
    brighter: np.ndarray,
    noise: np.ndarray,
    alpha: float,
    beta0: float = 1.0,
    beta_min: float = 0.2,
    gamma: float = 1.0,
    order: ArrayLike | None = None,
    walk_unattracted: bool = True,
) -> np.ndarray:
    """Move fireflies ``U`` toward brighter attractors ``A`` (Yang's ``ffa_move``).

    Parameters
    ----------
    U : ndarray, shape (n, d)
        Positions that move (unit cube). Not modified.
    A : ndarray, shape (k, d)
        Attractor positions at the start of the generation (for the FA, ``A`` is a
        copy of ``U``; for H-CS-FA, the nests while ``U`` are the eggs).
    brighter : ndarray, shape (n, k), bool
        ``brighter[i, j]``: attractor ``j`` is brighter than firefly ``i``.
    noise : ndarray, shape (n, k, d)
        Uniform [0, 1) numbers; ``noise[i, j]`` is used for the move of ``i`` toward
        ``j``; ``noise[i, i]`` (needs ``k >= n``) for the random walk of a firefly
        that nothing attracts.
    alpha : float
        Randomisation (already decayed for this generation).
    beta0, beta_min, gamma : float
        Attractiveness parameters (Yang: 1, 0.2, 1).
    order : ndarray, shape (k,), int, optional
        Order of the attractors; default :func:`move_order` of ``brighter`` when it
        is square, else ``range(k)``.
    walk_unattracted : bool
        Give fireflies that no attractor is brighter than a random walk.

    Returns
    -------
    ndarray, shape (n, d)
        New positions, clipped to the unit cube.
    """
    U, A, brighter, order = _move_arguments(U, A, brighter, order)
    n, k = brighter.shape
    d = U.shape[1]
    noise = np.asarray(noise, dtype=np.float64)
    if noise.shape != (n, k, d):
        raise ValueError(f"noise must have shape {(n, k, d)}, got {noise.shape}")
    if walk_unattracted and n > k and not brighter[k:].any(axis=1).all():
        raise IndexError("the random walk of firefly i uses noise[i, i]: it needs k >= n")
    # Yang's sequential update: the position of i after moving toward j is the start of
    # its move toward the next j; a mover's moves do not depend on other movers.
    return kernels.firefly_move(
        U,
        A,
        brighter,
        noise.reshape(n * k, d),
        float(alpha),
        float(beta0),
        float(beta_min),
        float(gamma),
        order,
        bool(walk_unattracted),
        True,
    )


def firefly_step(
    U: np.ndarray,
    A: np.ndarray,
    brighter: np.ndarray,
    rng: np.random.Generator,
    alpha: float,
    beta0: float = 1.0,
    beta_min: float = 0.2,
    gamma: float = 1.0,
    order: ArrayLike | None = None,
    walk_unattracted: bool = True,
) -> np.ndarray:
    """:func:`firefly_move` with its random terms drawn from ``rng``, one ``rand(d)`` per move.

    As in Yang's ``ffa_move`` (``rand(1, nd)`` inside the double loop), each move of a
    firefly toward a brighter one, and each random walk, draws ``d`` uniforms, in the
    order the moves are made: fireflies by index, each one's attractors in ``order``
    (default as in :func:`firefly_move`), then its walk. One ``rng.random((R, d))``
    call draws them all, R the number of moves (fewer than the ``n k d`` numbers of a
    full noise array: under the strict rule most pairs do not move).

    Parameters
    ----------
    U : ndarray, shape (n, d)
    A : ndarray, shape (k, d)
    brighter : ndarray, shape (n, k), bool
    rng : numpy.random.Generator
    alpha, beta0, beta_min, gamma, order, walk_unattracted
        As in :func:`firefly_move`.

    Returns
    -------
    ndarray, shape (n, d)
        New positions, clipped to the unit cube.
    """
    U, A, brighter, order = _move_arguments(U, A, brighter, order)
    draws = rng.random((kernels.move_count(brighter, bool(walk_unattracted)), U.shape[1]))
    return kernels.firefly_move(
        U,
        A,
        brighter,
        draws,
        float(alpha),
        float(beta0),
        float(beta_min),
        float(gamma),
        order,
        bool(walk_unattracted),
        False,
    )


def set_firefly_parameters(
    obj: object, alpha: float, gamma: float, beta0: float, beta_min: float, alpha_decay: float
) -> None:
    """Check the firefly parameters (see :class:`FireflyAlgorithm`) and set them on ``obj``.

    Shared by the FA and H-CS-FA, so both accept exactly the same values.
    """
    values = {"alpha": alpha, "gamma": gamma, "beta0": beta0, "beta_min": beta_min, "alpha_decay": alpha_decay}
    for key, v in values.items():
        real(key, v)  # a TypeError for a non-number, a ValueError for NaN or inf
    if alpha < 0 or gamma < 0 or beta_min < 0:
        raise ValueError("alpha, gamma and beta_min must be >= 0")
    if not beta_min <= beta0:
        raise ValueError(f"beta_min ({beta_min}) must not exceed beta0 ({beta0})")
    if not 0.0 < alpha_decay <= 1.0:
        raise ValueError("alpha_decay must be in (0, 1]")
    for key, v in values.items():
        setattr(obj, key, float(v))


class FireflyAlgorithm(Algorithm):
    """Firefly Algorithm of Yang, reference-code version, in the unit cube.

    Parameters
    ----------
    n : int
        Number of fireflies (paper: 40).
    alpha : float
        Initial randomisation α0 (paper: 0.5).
    gamma : float
        Absorption coefficient γ (paper: 1), distances in the unit cube.
    beta0 : float
        Attractiveness at r = 0 (Yang: 1).
    beta_min : float
        Minimum attractiveness (Yang: 0.2; the paper's "β0 = 0.2").
    alpha_decay : float
        δ in ``α <- δ α`` per generation (Yang: 0.97).
    walk_unattracted : bool
        Random walk of fireflies that no other is brighter than (Yang's rule).

    Notes
    -----
    Evaluations: ``n`` for the initial population, then ``n`` per generation (one call).
    """

    # set by set_firefly_parameters
    alpha: float
    gamma: float
    beta0: float
    beta_min: float
    alpha_decay: float

    name = "fa"
    label = "FA"

    def __init__(
        self,
        n: int = 40,
        alpha: float = 0.5,
        gamma: float = 1.0,
        beta0: float = 1.0,
        beta_min: float = 0.2,
        alpha_decay: float = 0.97,
        walk_unattracted: bool = True,
    ):
        self.n = integer("n", n, 2)
        set_firefly_parameters(self, alpha, gamma, beta0, beta_min, alpha_decay)
        self.walk_unattracted = bool(walk_unattracted)

    def initial_evaluations(self) -> int:
        return self.n

    def evaluations_per_generation(self) -> int:
        return self.n

    def setup(self, ctx: Context) -> SimpleNamespace:
        U = ctx.initial_population(self.n)
        F = ctx.evaluate(U)
        # code: the compiled rule for the population's (n, m) float64 values, or -1 (kernels.py)
        return SimpleNamespace(U=U, F=F, code=rule_code(ctx.rule, F))

    def step(self, ctx: Context, state: Any, generation: int) -> None:
        alpha = self.alpha * self.alpha_decay ** (generation - 1)
        if state.code < 0:  # a user's rule: the NumPy path of its methods (the same draws)
            M = brighter_matrix(state.F, ctx.rule)
            U = firefly_step(
                state.U,
                state.U,
                M,
                ctx.rng,
                alpha,
                self.beta0,
                self.beta_min,
                self.gamma,
                order=move_order(M),
                walk_unattracted=self.walk_unattracted,
            )
        else:  # firefly_step on the driver's own arrays: no checks, two compiled calls
            M, order, moves = kernels.attraction(state.code, state.F, self.walk_unattracted)
            U = kernels.firefly_move(
                state.U,
                state.U,
                M,
                ctx.rng.random((moves, ctx.d)),
                alpha,
                self.beta0,
                self.beta_min,
                self.gamma,
                order,
                self.walk_unattracted,
                False,
            )
        state.U, state.F = U, ctx.evaluate(U)
