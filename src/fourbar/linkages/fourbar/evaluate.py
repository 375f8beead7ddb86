"""Evaluation of four-bar designs by the generated kernels: time series and objectives.

(:func:`fourbar.objectives` and :func:`fourbar.responses` take any linkage: :mod:`fourbar.api`.)

The time grid of the paper (eqs. 51-56): t_i = duration * i / (samples - 1),
i = 0..samples-1; with the defaults t_i = 0.001 i s, one revolution at 300 rpm.
The crank turns counter-clockwise at constant speed from theta1(0) = 0.

Feasibility does not depend on the grid: a design is evaluated only when its crank
turns a whole revolution on the branch (the closed form of
:func:`fourbar.linkages.fourbar.assembly.full_rotation`) and, if asked, when its transmission angle
stays within [min_transmission_angle, 180 deg - min_transmission_angle] throughout.
"""

import math

import numpy as np

from ...design import RESPONSES, InfeasibleDesign, as_designs, as_vector, check_physical
from ...generated import batch, kernels
from ...grid import G, time_grid
from ...threads import run_objectives
from .assembly import assembly_failure, inf_unless_full_rotation, transmission_angle_range, worst_transmission_angle


def _transmission_limit(min_transmission_angle):
    """The limit in rad, or None; ValueError unless 0 <= degrees <= 90."""
    if min_transmission_angle is None:
        return None
    d = min_transmission_angle
    if isinstance(d, bool) or not isinstance(d, (int, float, np.integer, np.floating)) or not 0.0 <= d <= 90.0:
        raise ValueError(f"min_transmission_angle must be a number of degrees in [0, 90], got {d!r}")
    return math.radians(d)


def _infeasible_reason(v, limit):
    """One line saying why design ``v`` (16,) is excluded before evaluation, or None."""
    reason = assembly_failure(v)
    if reason is None and limit is not None and not worst_transmission_angle(v) >= limit:
        lo, hi = (math.degrees(float(a)) for a in transmission_angle_range(v))
        reason = (
            f"the transmission angle must stay within [{math.degrees(limit):.6g}, "
            f"{180 - math.degrees(limit):.6g}] deg, but over the revolution it ranges "
            f"over [{lo:.6g}, {hi:.6g}] deg"
        )
    return reason


def responses(
    x,
    *,
    rpm: float | None = None,
    samples: int = 201,
    duration: float | None = None,
    g: float = G,
    min_transmission_angle=None,
) -> dict:
    """Time series of one design over the time grid.

    Parameters
    ----------
    x : sequence of 16 floats or mapping name -> float
        The design, SI units, in :data:`DESIGN_VARIABLES` order if a sequence.
    rpm : float
        Crank speed, revolutions per minute (counter-clockwise).
    samples, duration : int, float
        The time grid: ``samples`` points from 0 to ``duration`` s inclusive.
    g : float
        Gravity, m/s^2, acting along -y.
    min_transmission_angle : float, optional
        Degrees in [0, 90]: the design must keep its transmission angle within
        [this, 180 - this] over the whole revolution (exact, not at the samples).

    Returns
    -------
    dict of ndarray, each of shape (samples,)
        ``t`` (s); ``theta1 theta2 theta3`` (rad, continuous); ``omega2 omega3``
        (rad/s); ``epsilon2 epsilon3`` (rad/s^2); and the 12 :data:`RESPONSES`
        (N, N m).

    Raises
    ------
    InfeasibleDesign
        When the design is not physical, its crank cannot turn a whole revolution,
        or it breaks ``min_transmission_angle``; the message says why in one line.
    ValueError, TypeError
        For a wrong shape or an entry that is not a number
        (:func:`fourbar.design.as_vector`).
    """
    rpm, duration = 300.0 if rpm is None else rpm, 0.2 if duration is None else duration
    v = as_vector(x)
    check_physical(v)
    limit = _transmission_limit(min_transmission_angle)
    t, th1, c1, s1, omega = time_grid(float(rpm), samples, float(duration))
    out = np.empty((samples, len(RESPONSES)))
    kin = np.empty((samples, 6))
    reason = _infeasible_reason(v, limit)
    if reason is not None:
        raise InfeasibleDesign(reason)
    status = kernels.responses(v, c1, s1, omega, float(g), out, kin)
    if status >= 0:  # only within rounding of the closed form's boundary
        L1, L2, L3, L4 = v[:4]
        i = status
        reach = math.hypot(L4 - L1 * c1[i], L1 * s1[i])
        raise InfeasibleDesign(
            f"the linkage cannot be assembled at t = {t[i]:.6g} s (theta1 = "
            f"{math.degrees(th1[i]):.2f} deg): |O2O4| = {reach:.6g} m is outside "
            f"[|L2 - L3|, L2 + L3] = [{abs(L2 - L3):.6g}, {L2 + L3:.6g}] m"
        )
    result = {
        "t": np.array(t),
        "theta1": np.array(th1),
        "theta2": np.unwrap(kin[:, 0]),
        "theta3": np.unwrap(kin[:, 1]),
        "omega2": kin[:, 2],
        "omega3": kin[:, 3],
        "epsilon2": kin[:, 4],
        "epsilon3": kin[:, 5],
    }
    result.update({name: out[:, j] for j, name in enumerate(RESPONSES)})
    return result


def objectives(
    X,
    *,
    rpm: float | None = None,
    samples: int = 201,
    duration: float | None = None,
    g: float = G,
    min_transmission_angle=None,
) -> np.ndarray:
    """The paper's objective F_j (eq. 51) for a population, in one parallel kernel call.

    F_j = sqrt(sum_i f_j(t_i)^2) / (samples - 1), for the 12 :data:`RESPONSES`.
    Every design, alone or in a population, goes through the kernel vectorised
    across designs (``generated/batch.py``): its result does not depend on the
    population it is in nor on the number of threads, bit for bit.

    Parameters
    ----------
    X : array_like, shape (n, 16) or (16,), or mapping name -> float (one design)
        Designs in :data:`DESIGN_VARIABLES` order, SI units (see
        :func:`fourbar.design.as_designs`: a wrong shape is a ``ValueError``, entries
        that are not real numbers a ``TypeError``).
    min_transmission_angle : float, optional
        Degrees in [0, 90], as in :func:`responses`.

    Returns
    -------
    ndarray, shape (n, 12) (or (12,) for one design)
        N or N m; a row of ``inf`` for a design that is not physical, whose crank
        cannot turn a whole revolution, or that breaks ``min_transmission_angle``
        (never NaN).
    """
    rpm, duration = 300.0 if rpm is None else rpm, 0.2 if duration is None else duration
    A, one = as_designs(X)
    limit = _transmission_limit(min_transmission_angle)
    _, _, c1, s1, omega = time_grid(float(rpm), samples, float(duration))
    out = np.empty((A.shape[0], len(RESPONSES)))
    run_objectives(batch.objectives, A, c1, s1, omega, float(g), out)
    inf_unless_full_rotation(A, out)
    if limit is not None:
        out[~(worst_transmission_angle(A) >= limit)] = np.inf  # NaN (no rotation) compares False
    return out[0] if one else out


def check_design(x, **grid) -> np.ndarray:
    """Validate one design (raise :class:`InfeasibleDesign` with the reason) and return it (16,).

    ``grid``: keywords of :func:`responses` (``rpm samples duration g min_transmission_angle``).
    """
    responses(x, **grid)
    return as_vector(x)
