"""The regressor form: at fixed lengths, every response is linear in 12 inertial parameters.

For link p = 1, 2, 3 with mass m_p, centroidal inertia J_p and mass centre at d_p,
alpha_p from its base joint (O1, O2, O4):

    phi = (m_p, u_p, v_p, I_p),   u_p = m_p d_p cos(alpha_p),   v_p = m_p d_p sin(alpha_p),
    I_p = J_p + m_p d_p^2 (the moment of inertia about the base joint),

and every response at every sample is f_r(t_i) = Y[r, i, :] @ phi, with Y a function of
the lengths L1..L4, the crank speed and g only (derive/regressor.py gives the reason
and the derivation; docs/derivation.md a summary).  The generated kernels evaluate Y
and its exact length derivatives dY/dL_k.

>>> import numpy as np, fourbar
>>> x = fourbar.benchmark.ORIGINAL
>>> Y = fourbar.regressor(x[:4])
>>> Y.shape
(12, 201, 12)
>>> r = fourbar.responses(x)
>>> bool(np.allclose(Y[0] @ fourbar.inertial_parameters(x), r["X_O1"], rtol=1e-12, atol=1e-12))
True
"""

import math

import numpy as np

from ...balancing.layout import InertialLayout, InertialLink
from ...design import DESIGN_VARIABLES, RESPONSES, UNITS, InfeasibleDesign
from ...generated import regressor as kernels
from ...grid import G, time_grid
from .assembly import worst_transmission_angle

#: The regressor's columns, in order: m_p (kg), u_p, v_p (kg m), I_p (kg m^2).
INERTIAL_PARAMETERS = kernels.INERTIAL_PARAMETERS

_LENGTHS = ("L1", "L2", "L3", "L4")


def inertial_parameters(x) -> np.ndarray:
    """The 12 inertial parameters of one design or of a population.

    Parameters
    ----------
    x : array_like, shape (16,) or (n, 16)
        Designs in :data:`fourbar.DESIGN_VARIABLES` order, SI units.

    Returns
    -------
    ndarray, shape (12,) or (n, 12)
        ``m1 u1 v1 I1 m2 u2 v2 I2 m3 u3 v3 I3`` (:data:`INERTIAL_PARAMETERS`):
        kg, kg m, kg m, kg m^2.
    """
    return LAYOUT.parameters(x)


def _checked_lengths(lengths) -> np.ndarray:
    L = np.asarray(lengths, dtype=np.float64)
    if L.shape != (4,):
        raise ValueError(f"lengths must have shape (4,) (L1 L2 L3 L4), got {np.shape(lengths)}")
    for name, v in zip(_LENGTHS, L):
        if not (math.isfinite(v) and v > 0):
            raise InfeasibleDesign(f"{name} = {v} {UNITS[name]} must be a positive number")
    return np.ascontiguousarray(L)


def _not_assembled(L, t, th1, c1, s1, i) -> InfeasibleDesign:
    L1, L2, L3, L4 = L
    reach = math.hypot(L4 - L1 * c1[i], L1 * s1[i])
    return InfeasibleDesign(
        f"the linkage cannot be assembled at t = {t[i]:.6g} s (theta1 = "
        f"{math.degrees(th1[i]):.2f} deg): |O2O4| = {reach:.6g} m is outside "
        f"[|L2 - L3|, L2 + L3] = [{abs(L2 - L3):.6g}, {L2 + L3:.6g}] m"
    )


def regressor(
    lengths, *, rpm: float = 300.0, samples: int = 201, duration: float = 0.2, g: float = G, derivatives: bool = False
):
    """The regressor Y(t_i; L) over the time grid, and optionally dY/dL_k.

    Parameters
    ----------
    lengths : array_like, shape (4,)
        L1 L2 L3 L4, m.
    rpm, samples, duration : float, int, float
        Crank speed (rev/min, counter-clockwise) and the time grid, as for
        :func:`fourbar.responses` (:func:`fourbar.grid.time_grid`).
    g : float
        Gravity, m/s^2, along -y.
    derivatives : bool
        Also return the exact derivatives with respect to the four lengths.

    Returns
    -------
    Y : ndarray, shape (12, samples, 12)
        ``Y[r, i, j]``: response ``r`` (:data:`fourbar.RESPONSES` order) at sample
        ``i`` per unit of parameter ``j`` (:data:`INERTIAL_PARAMETERS` order), so that
        ``Y[r] @ inertial_parameters(x)`` is the time series of response ``r``.
    dY : ndarray, shape (4, 12, samples, 12)
        Only with ``derivatives=True``: ``dY[k] = dY/dL_k`` (per m).

    Raises
    ------
    ValueError
        For ``lengths`` of another shape, or a bad time grid.
    InfeasibleDesign
        For a length that is not a positive number, or lengths that cannot be
        assembled at some sample.
    """
    L = _checked_lengths(lengths)
    t, th1, c1, s1, omega = time_grid(float(rpm), samples, float(duration))
    shape = (len(RESPONSES), samples, len(INERTIAL_PARAMETERS))
    Y = np.zeros(shape)
    if derivatives:
        dY = np.zeros((4, *shape))
        status = kernels.regressor_derivatives(L, c1, s1, omega, float(g), Y, dY)
    else:
        status = kernels.regressor(L, c1, s1, omega, float(g), Y)
    if status >= 0:
        raise _not_assembled(L, t, th1, c1, s1, status)
    return (Y, dY) if derivatives else Y


def _lengths_transmission_angle(lengths) -> float:
    """The worst transmission angle (rad) of lengths L1..L4 (it depends on nothing else)."""
    return worst_transmission_angle(np.concatenate([np.asarray(lengths, dtype=np.float64), np.zeros(12)]))


def _link(p: int, name: str) -> InertialLink:
    return InertialLink(name, *(DESIGN_VARIABLES.index(f"{n}{p}") for n in ("m", "J", "d", "alpha")))


#: The four-bar as the balancing layer sees it: L1..L4 and the crank, coupler and rocker.
LAYOUT = InertialLayout(
    DESIGN_VARIABLES,
    geometry=tuple(DESIGN_VARIABLES.index(n) for n in _LENGTHS),
    links=(_link(1, "crank"), _link(2, "coupler"), _link(3, "rocker")),
    regressor=regressor,
    positive=(True, True, True, True),
    worst_transmission_angle=_lengths_transmission_angle,
)
