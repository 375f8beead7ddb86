"""What the balancing layer sees of a linkage: its geometry and its links as inertial blocks.

At fixed geometry (link lengths, offsets) every response of a rigid linkage is linear
in the inertial parameters of its moving links (derive/regressor.py), so a linkage
hands balancing an :class:`InertialLayout`: where its geometry and each link's mass
numbers sit in its design vector, and the regressor ``Y(geometry)`` with
``responses = Y @ phi``. Two kinds of link:

* a link that turns (crank, coupler, rocker) has 4 parameters ``(m, u, v, I)``:
  u = m d cos(alpha), v = m d sin(alpha) (kg m), I = J + m d^2 (kg m^2, about its base
  joint), with mass m (kg), centroidal inertia J, mass centre at distance d (m) and
  angle alpha (rad) from its base joint;
* a body that only translates (a slider) has 1, its mass m: its inertia and mass
  centre enter no response.

>>> import fourbar
>>> layout = fourbar.registry.get("four-bar").inertial_layout()
>>> layout.geometry_names, [link.name for link in layout.links], layout.width
(('L1', 'L2', 'L3', 'L4'), ['crank', 'coupler', 'rocker'], 12)
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .errors import BalancingError, NoFeasibleMassDistribution

__all__ = ["InertialLink", "InertialLayout", "MassBox"]


@dataclass(frozen=True)
class InertialLink:
    """One moving link: the design-vector indices of its mass numbers.

    ``J``, ``d`` and ``alpha`` are None for a body that only translates.
    """

    name: str
    m: int
    J: int | None = None
    d: int | None = None
    alpha: int | None = None

    @property
    def turns(self) -> bool:
        return self.J is not None

    @property
    def width(self) -> int:
        """Its number of inertial parameters: 4 (m, u, v, I) or 1 (m)."""
        return 4 if self.turns else 1

    @property
    def rotation(self) -> tuple[int, int, int]:
        """The indices of (alpha, J, d) of a link that turns."""
        if self.J is None or self.d is None or self.alpha is None:
            raise ValueError(f"the {self.name} only translates: it has no alpha, J, d")
        return self.alpha, self.J, self.d


@dataclass(frozen=True)
class InertialLayout:
    """A linkage as the balancing layer sees it.

    Attributes
    ----------
    variables : tuple of str
        The linkage's design-variable names (length d).
    geometry : tuple of int
        Indices of the geometry numbers (k of them) in the design vector: what the
        length search moves, what Y depends on.
    links : tuple of InertialLink
        The moving links, in the regressor's column order.
    regressor : callable
        ``regressor(geometry (k,), *, rpm, samples, duration, g, derivatives)`` -> Y
        (R, samples, P), or (Y, dY (k, R, samples, P)) with ``derivatives=True``;
        raises :class:`fourbar.InfeasibleDesign` for geometry that cannot be assembled.
    positive : tuple of bool
        Per geometry number, whether it must be > 0 (a length; an offset need not).
    worst_transmission_angle : callable or None
        ``f(geometry (k,))`` -> the transmission angle's worst value over a revolution
        (rad), for linkages with a transmission-angle rule.
    fixed : tuple of float or None
        Inertial parameters (P,) that every design carries and no optimisation changes:
        the fixed parts on the links (a tool, a bearing; :mod:`fourbar.fixed_parts`).
        The design vector then describes the bars alone: its bounds, caps and the J
        bounds are the bars'; every response is Y (phi(x) + fixed).
    peak : bool
        The objectives are peaks, not norms: each objective's rows (2 samples) are a
        response's series over zeros or a magnitude's two components stacked
        (:func:`fourbar.objective_sets.norm_layout`), and its value is max_i |f(t_i)| or
        max_i sqrt(X(t_i)^2 + Y(t_i)^2) (:mod:`fourbar.balancing.cone_program`).
    """

    variables: tuple[str, ...]
    geometry: tuple[int, ...]
    links: tuple[InertialLink, ...]
    regressor: Callable
    positive: tuple[bool, ...]
    worst_transmission_angle: Callable | None = None
    fixed: tuple[float, ...] | None = None
    peak: bool = False

    def __post_init__(self) -> None:
        used = list(self.geometry)
        for link in self.links:
            used += [i for i in (link.m, link.J, link.d, link.alpha) if i is not None]
        if sorted(used) != list(range(len(self.variables))):
            raise ValueError("an inertial layout must place every design variable exactly once")
        if len(self.positive) != len(self.geometry):
            raise ValueError("positive needs one flag per geometry number")
        if self.fixed is not None and len(self.fixed) != self.width:
            raise ValueError(f"fixed needs one value per inertial parameter ({self.width})")

    @property
    def geometry_names(self) -> tuple[str, ...]:
        return tuple(self.variables[i] for i in self.geometry)

    @property
    def offsets(self) -> tuple[int, ...]:
        """First column of each link in phi."""
        out, k = [], 0
        for link in self.links:
            out.append(k)
            k += link.width
        return tuple(out)

    @property
    def width(self) -> int:
        """P, the number of inertial parameters."""
        return sum(link.width for link in self.links)

    def parameters(self, x) -> np.ndarray:
        """The inertial parameters phi of designs ``x`` (d,) or (n, d): (P,) or (n, P)."""
        X = np.asarray(x, dtype=np.float64)
        if X.shape[-1:] != (len(self.variables),) or X.ndim not in (1, 2):
            raise ValueError(f"x must have shape ({len(self.variables)},) or (n, {len(self.variables)}), got {X.shape}")
        phi = np.empty(X.shape[:-1] + (self.width,))
        for link, k in zip(self.links, self.offsets):
            m = X[..., link.m]
            phi[..., k] = m
            if link.turns:
                ia, iJ, id_ = link.rotation
                d, a, J = X[..., id_], X[..., ia], X[..., iJ]
                phi[..., k + 1] = m * d * np.cos(a)
                phi[..., k + 2] = m * d * np.sin(a)
                phi[..., k + 3] = J + m * d * d
        return phi

    def total(self, x) -> np.ndarray:
        """The inertial parameters designs ``x`` (d,) or (n, d) carry with the fixed parts: (P,) or (n, P)."""
        phi = self.parameters(x)
        return phi if self.fixed is None else phi + np.asarray(self.fixed)

    def design(self, geometry, phi, bounds=None) -> np.ndarray:
        """The design (d,) of ``geometry`` (k,) and inertial parameters ``phi`` (P,);
        (n, d) for ``geometry`` (n, k) and ``phi`` (n, P).

        With ``bounds`` (d, 2), every mass number is clipped into its box (this removes
        the solver's round-off, about 1e-9 relative; callers re-evaluate the design).
        """
        phi = np.asarray(phi, dtype=np.float64)
        x = np.empty(phi.shape[:-1] + (len(self.variables),))
        x[..., list(self.geometry)] = np.asarray(geometry, dtype=np.float64)
        mass = []
        for link, k in zip(self.links, self.offsets):
            m = phi[..., k]
            x[..., link.m] = m
            mass.append(link.m)
            if link.turns:
                u, v, inertia = phi[..., k + 1], phi[..., k + 2], phi[..., k + 3]
                d = np.hypot(u, v) / m
                ia, iJ, id_ = link.rotation
                x[..., ia], x[..., iJ], x[..., id_] = np.arctan2(v, u), inertia - m * d * d, d
                mass += [ia, iJ, id_]
        if bounds is not None:
            b = np.asarray(bounds, dtype=np.float64)
            x[..., mass] = np.clip(x[..., mass], b[mass, 0], b[mass, 1])
        return x

    def with_fixed(self, X) -> np.ndarray:
        """Designs ``X`` (d,) or (n, d) of the bars as the designs of the whole links (bar and
        fixed parts): same geometry, the mass numbers of phi(x) + fixed."""
        X = np.asarray(X, dtype=np.float64)
        if self.fixed is None:
            return X
        with np.errstate(invalid="ignore", divide="ignore"):  # an infeasible bar stays infeasible
            return self.design(X[..., list(self.geometry)], self.total(X))

    def with_geometry(self, x, geometry) -> np.ndarray:
        """Design ``x`` (d,) with its geometry replaced by ``geometry`` (k,)."""
        out = np.array(x, dtype=np.float64)
        out[list(self.geometry)] = geometry
        return out


@dataclass(frozen=True)
class MassBox:
    """The mass-distribution part of a design box, one entry per link (tuples of length n).

    ``m_lo, m_hi`` kg; ``J_lo, J_hi`` kg m^2 (centroidal); ``d_max`` m; ``turns`` whether
    the link turns (a translating link's J and d entries are 0 and unused).
    """

    m_lo: tuple
    m_hi: tuple
    J_lo: tuple
    J_hi: tuple
    d_max: tuple
    turns: tuple

    @classmethod
    def from_bounds(cls, layout: InertialLayout, bounds) -> MassBox:
        """From a (d, 2) box of [low, high]; refuse what the convex problem cannot represent."""
        b = np.asarray(bounds, dtype=np.float64)
        d = len(layout.variables)
        if b.shape != (d, 2) or not np.all(np.isfinite(b)):
            raise BalancingError(f"bounds must be a finite ({d}, 2) array, got shape {b.shape}")
        names = layout.variables
        turning = [link.rotation for link in layout.links if link.turns]
        for ia, _, _ in turning:
            lo, hi = b[ia]
            if lo > -math.pi + 1e-9 or hi < math.pi - 1e-9:
                raise BalancingError(
                    f"{names[ia]} bounds [{lo:g}, {hi:g}] restrict the angle: the convex balancing "
                    "problem needs alpha over the full circle [-pi, pi]"
                )
        for _, _, id_ in turning:
            if b[id_, 0] > 0:
                raise BalancingError(
                    f"{names[id_]} bounds start at {b[id_, 0]:g} m > 0: the convex balancing problem needs d_min = 0"
                )
        for key in ("m", "J", "d"):
            for link in layout.links:
                i: int | None = getattr(link, key)
                if i is None:
                    continue
                lo, hi = b[i]
                if lo > hi:
                    raise NoFeasibleMassDistribution(f"{names[i]} bounds are empty: [{lo:g}, {hi:g}]")
                if key != "d" and not lo > 0:
                    raise NoFeasibleMassDistribution(
                        f"{names[i]} bounds [{lo:g}, {hi:g}] admit non-physical values: the low bound must be positive"
                    )

        def column(key, side):
            return tuple(float(b[getattr(link, key), side]) if link.turns else 0.0 for link in layout.links)

        m = [b[link.m] for link in layout.links]
        return cls(
            tuple(float(r[0]) for r in m),
            tuple(float(r[1]) for r in m),
            column("J", 0),
            column("J", 1),
            column("d", 1),
            tuple(link.turns for link in layout.links),
        )

    def scales(self) -> np.ndarray:
        """Scale of each inertial parameter (P,): the solver works on phi / scale (order 1)."""
        s: list[float] = []
        for p, turns in enumerate(self.turns):
            if not turns:
                s.append(self.m_hi[p])
                continue
            mu = self.m_hi[p] * max(self.d_max[p], 1e-3)
            s += [self.m_hi[p], mu, mu, self.J_hi[p] + self.m_hi[p] * self.d_max[p] ** 2]
        return np.array(s)
