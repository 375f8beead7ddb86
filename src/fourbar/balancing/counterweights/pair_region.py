"""What the pairs of discs on arms make over a box of (disc mass, arm length): the convex
relaxation the branch and bound solves, exact when the box is a point.

Per link p a pair of disc mass dm in [m_lo, m_hi] on arms of length r in [r_lo, r_hi]
adds (:mod:`.parts`)

    M = dm + 2 lambda r,   |U| <= dm r + lambda r^2,
    I = dm r^2 + dm^2 / k + 2 lambda r^3 / 3 + lambda b^2 r / 6,   k = 4 pi sigma,
    r + a(dm) <= R_p,  a(dm) = sqrt(dm / (2 pi sigma)),

which is not convex (the products dm r and dm r^2, the equality on I, the concave a).
Over the box each non-convex term is enclosed: q = r^2 between r^2 and its secant; dm r
under its two McCormick planes (W); P = dm q between its four McCormick planes; dm^2 and
r^3 between themselves and their secants; a(dm) above its chord. Every pair in the box
satisfies the enclosures, so the program's optimum is a lower bound for the box; on a
box of one point (m_lo = m_hi, r_lo = r_hi) every enclosure is an equality and the
program is exactly the pairs of that mass and length, so its optimum is a design made
of parts (an upper bound). One compiled cvxpy problem: the box and the coefficients
derived from it are one Parameter (:meth:`PairRegion.set_box`).
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["PairRegion"]


class PairRegion:
    """The enclosures of the module doc for the links ``spec.links``, as cvxpy constraints
    on the added moments ``moments[p] = (M, u, v, I)`` (expressions) of link p (0-based)."""

    _COEFFICIENTS = (
        "m_lo", "m_hi", "r_lo", "r_hi", "q_s", "q_c", "w1", "w2", "w3", "w4", "rlo2", "rhi2",
        "plo1", "plo2", "pup1", "pup2", "msq_s", "msq_c", "cube_s", "cube_c", "fit_slope", "fit_rhs",
    )  # fmt: skip

    def __init__(self, cp, spec, moments):
        self.spec = spec
        n = 3
        self.dm, self.r = cp.Variable(n, nonneg=True), cp.Variable(n, nonneg=True)
        q, s1, s2 = cp.Variable(n), cp.Variable(n), cp.Variable(n)
        # one Parameter for every coefficient: cvxpy checks each Parameter's value when it is
        # set, and a box of 20 Parameters cost more than its solve
        self.coefficients = cp.Parameter((len(self._COEFFICIENTS), n))
        row = {name: i for i, name in enumerate(self._COEFFICIENTS)}
        k = 4 * math.pi * spec.sigma
        dm, r = self.dm, self.r
        out = []
        for p in spec.links:
            p0 = p - 1
            lam, b = spec.arm_mass_per_length[p0], spec.arm_width[p0]
            M, u, v, inertia = moments[p0]
            uv = cp.hstack([u, v])

            def coef(name, p0=p0):
                return self.coefficients[row[name], p0]

            m_, r_, q_, d1, d2 = dm[p0], r[p0], q[p0], s1[p0], s2[p0]
            out += [
                m_ >= coef("m_lo"),
                m_ <= coef("m_hi"),
                r_ >= coef("r_lo"),
                r_ <= coef("r_hi"),
                M == m_ + 2 * lam * r_,
                M <= spec.max_mass[p0],
                # q = r^2 between itself and its secant
                cp.square(r_) <= q_,
                q_ <= coef("q_s") * r_ - coef("q_c"),
                # s1 = dm r, s2 = dm r^2: the moment cone of the discs' distance in [r_lo, r_hi]
                # (the convex hull of dm (1, r, r^2), exact for any dm) ...
                cp.quad_over_lin(d1, m_) <= d2,
                d1 >= cp.multiply(coef("r_lo"), m_),
                d1 <= cp.multiply(coef("r_hi"), m_),
                d2 <= coef("q_s") * d1 - coef("q_c") * m_,
                # ... and McCormick's planes tying them to the arms' r and q
                d1 >= coef("m_lo") * r_ + coef("r_lo") * m_ - coef("w3"),
                d1 >= coef("m_hi") * r_ + coef("r_hi") * m_ - coef("w4"),
                d1 <= coef("m_hi") * r_ + coef("r_lo") * m_ - coef("w1"),
                d1 <= coef("m_lo") * r_ + coef("r_hi") * m_ - coef("w2"),
                d2 >= coef("m_lo") * q_ + coef("rlo2") * m_ - coef("plo1"),
                d2 >= coef("m_hi") * q_ + coef("rhi2") * m_ - coef("plo2"),
                d2 <= coef("m_hi") * q_ + coef("rlo2") * m_ - coef("pup1"),
                d2 <= coef("m_lo") * q_ + coef("rhi2") * m_ - coef("pup2"),
                cp.norm(uv) <= d1 + lam * q_,
                inertia >= d2 + cp.square(m_) / k + (2 * lam / 3) * cp.power(r_, 3) + (lam * b * b / 6) * r_,
                inertia
                <= d2
                + (coef("msq_s") * m_ - coef("msq_c")) / k
                + (2 * lam / 3) * (coef("cube_s") * r_ - coef("cube_c"))
                + (lam * b * b / 6) * r_,
                # valid for any mass distribution (Cauchy-Schwarz): tightens the boxes
                cp.quad_over_lin(uv, M) <= inertia,
                r_ + coef("fit_slope") * m_ <= coef("fit_rhs"),
            ]
        self.constraints = out

    def root(self) -> tuple[np.ndarray, ...]:
        """The whole box (m_lo, m_hi, r_lo, r_hi), each (3,): disc masses up to the plate
        cap (:meth:`~.spec.CounterweightSpec.plate_mass_cap`), arms up to R_p - b_p / 2;
        links without counterweights a point at 0."""
        s = self.spec
        on = np.array([p + 1 in s.links for p in range(3)])
        m_hi = np.where(on, [s.plate_mass_cap(p) for p in range(3)], 0.0)
        r_hi = np.where(on, [max(s.radius[p] - s.arm_width[p] / 2, 0.0) for p in range(3)], 0.0)
        return np.zeros(3), m_hi, np.zeros(3), r_hi

    def set_box(self, m_lo, m_hi, r_lo, r_hi) -> None:
        """Set the box (kg, kg, m, m; each (3,)) and the coefficients derived from it."""
        s = self.spec
        m_lo, m_hi, r_lo, r_hi = (np.asarray(a, dtype=np.float64) for a in (m_lo, m_hi, r_lo, r_hi))
        two_pi_sigma = 2 * math.pi * s.sigma
        a_lo, a_hi = np.sqrt(m_lo / two_pi_sigma), np.sqrt(m_hi / two_pi_sigma)
        width = m_hi - m_lo
        slope = np.where(width > 0, (a_hi - a_lo) / np.where(width > 0, width, 1.0), 0.0)
        values = {
            "m_lo": m_lo,
            "m_hi": m_hi,
            "r_lo": r_lo,
            "r_hi": r_hi,
            "q_s": r_lo + r_hi,
            "q_c": r_lo * r_hi,
            "w1": m_hi * r_lo,
            "w2": m_lo * r_hi,
            "w3": m_lo * r_lo,
            "w4": m_hi * r_hi,
            "rlo2": r_lo**2,
            "rhi2": r_hi**2,
            "plo1": m_lo * r_lo**2,
            "plo2": m_hi * r_hi**2,
            "pup1": m_hi * r_lo**2,
            "pup2": m_lo * r_hi**2,
            "msq_s": m_lo + m_hi,
            "msq_c": m_lo * m_hi,
            "cube_s": r_lo**2 + r_lo * r_hi + r_hi**2,
            "cube_c": r_lo * r_hi * (r_lo + r_hi),
            # r + a(dm) <= R with a above its chord a_lo + slope (dm - m_lo)
            "fit_slope": slope,
            "fit_rhs": np.asarray(s.radius, dtype=np.float64) - a_lo + slope * m_lo,
        }
        self.coefficients.value = np.array([values[name] for name in self._COEFFICIENTS])

    def point(self, dm, r) -> tuple[np.ndarray, ...]:
        """The box of one point at disc masses ``dm`` and arm lengths ``r`` (3,), each arm
        shortened where the disc would not fit (r <= R_p - max(a, b_p / 2))."""
        s = self.spec
        dm = np.clip(np.asarray(dm, dtype=np.float64), 0.0, None)
        a = np.sqrt(dm / (2 * math.pi * s.sigma))
        reach = np.asarray(s.radius) - np.maximum(a, np.asarray(s.arm_width) / 2)
        r = np.clip(np.minimum(np.asarray(r, dtype=np.float64), reach), 0.0, None)
        # within the caps by 1e-8 (relative): Clarabel failed the one-point programs of
        # relaxed solutions on the mass cap (B1 Case 3: 2 of 99 boxes' designs lost)
        lam = np.asarray(s.arm_mass_per_length)
        cap = np.minimum(np.asarray(s.max_mass) - 2 * lam * r, [s.plate_mass_cap(p) for p in range(3)])
        dm = np.clip(np.minimum(dm, cap * (1 - 1e-8)), 0.0, None)
        return dm, dm.copy(), r, r.copy()

    def values(self) -> tuple[np.ndarray, np.ndarray]:
        """The solution's disc masses and arm lengths (3,), kg and m."""
        return np.asarray(self.dm.value, dtype=np.float64), np.asarray(self.r.value, dtype=np.float64)
