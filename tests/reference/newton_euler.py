"""Plain NumPy Newton--Euler reference for the planar four-bar linkage.

This module is a test oracle. It is derived from first principles and imports
nothing from ``derive/`` or ``fourbar`` so that it can catch errors there.

Conventions (``docs/conventions.md`` of this repository)
-------------------------------------------------------
* SI units: m, kg, kg m^2, rad, s, N, N m. Gravity ``g`` acts along -y.
* ``O1 = (0, 0)``, ``O4 = (L4, 0)``; crank 1 = O1O2 (``L1``, ``theta1``),
  coupler 2 = O2O3 (``L2``, ``theta2``), rocker 3 = O4O3 (``L3``, ``theta3``);
  angles are absolute, counter-clockwise from +x.
* Mass centre ``C_p`` at distance ``d_p`` and angle ``alpha_p`` from the link
  line, measured at the base joint (O1, O2, O4 for links 1, 2, 3).
* Design vector (16,): ``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3
  d1 d2 d3`` (``J_p`` centroidal).
* Responses (12,): ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 F_shx F_shy
  M_sh``; ``(X_O1, Y_O1)`` ground on link 1, ``(X_O2, Y_O2)`` link 1 on link 2,
  ``(X_O3, Y_O3)`` link 3 on link 2, ``(X_O4, Y_O4)`` ground on link 3, ``M1``
  torque of the motor (ground) on link 1; ``F_sh = -sum m_p a_Cp``,
  ``M_sh = -sum (J_p theta_p'' + (r_Cp x m_p a_Cp)_z)`` about O1, gravity
  excluded.
* Assembly branch: O3 on the left of the directed line O2 -> O4.
"""

import numpy as np

__all__ = ["RESPONSES", "B1", "kinematics", "solve_dynamics", "responses", "objectives"]

#: Names of the 12 responses, in the project's order.
RESPONSES = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh")

#: Benchmark B1, original design (uniform steel bars, as fourbar.benchmark), shape (16,).
B1 = np.array(
    [
        0.10,
        0.40,
        0.30,
        0.35,
        0.0,
        0.0,
        0.0,
        0.19625,
        0.785,
        0.58875,
        1.635417e-4,
        1.046667e-2,
        4.415625e-3,
        0.05,
        0.20,
        0.15,
    ]
)

_NEWTON_TOL = 1e-14  # loop-closure residual, relative to the link lengths
_NEWTON_MAXIT = 50
_SINGULAR_TOL = 1e-12  # |sin(theta3 - theta2)| below this: toggle position


def _unpack(x):
    x = np.asarray(x, dtype=float)
    if x.shape != (16,):
        raise ValueError(f"design vector must have shape (16,), got {x.shape}")
    return x


def _cross(ax, ay, bx, by):
    """z component of the planar cross product a x b."""
    return ax * by - ay * bx


def _loop_residual(L1, L2, L3, L4, t1, t2, t3):
    """Loop closure O1O2 + O2O3 - O1O4 - O4O3 = 0, shape (2, n), in m."""
    rx = L1 * np.cos(t1) + L2 * np.cos(t2) - L4 - L3 * np.cos(t3)
    ry = L1 * np.sin(t1) + L2 * np.sin(t2) - L3 * np.sin(t3)
    return np.array([rx, ry])


def _solve2(a11, a12, a21, a22, b1, b2):
    """Cramer's rule for a batch of 2x2 systems (elementwise arrays)."""
    det = a11 * a22 - a12 * a21
    return (b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det


def kinematics(x, theta1, omega1, alpha1_dd=0.0):
    """Positions, velocities and accelerations of coupler and rocker.

    Parameters
    ----------
    x : array_like, shape (16,)
        Design vector (only ``L1..L4`` are used), m.
    theta1 : array_like, shape (n,) or scalar
        Crank angle(s), rad.
    omega1 : array_like, shape (n,) or scalar
        Crank angular velocity, rad/s (broadcast against ``theta1``).
    alpha1_dd : array_like, shape (n,) or scalar, optional
        Crank angular acceleration, rad/s^2. Default 0.

    Returns
    -------
    dict
        ``theta1, theta2, theta3`` (rad), ``dtheta1, dtheta2, dtheta3``
        (rad/s), ``ddtheta1, ddtheta2, ddtheta3`` (rad/s^2), each an
        ndarray of shape (n,) (a 0-d theta1 gives shape (1,)).

    Raises
    ------
    ValueError
        If the linkage cannot be assembled (or is at a toggle position) at
        some sample.

    Notes
    -----
    Positions: O3 is first placed by intersecting the circle of radius L2
    about O2 with the circle of radius L3 about O4, on the left of O2 -> O4;
    the angles are then polished by Newton iteration on the loop-closure
    residual. Velocities and accelerations solve the once and twice
    differentiated loop-closure equations, which are linear in the unknown
    rates with the Jacobian ``[[-L2 s2, L3 s3], [L2 c2, -L3 c3]]``.
    """
    x = _unpack(x)
    L1, L2, L3, L4 = x[:4]
    t1 = np.atleast_1d(np.asarray(theta1, dtype=float))
    w1 = np.broadcast_to(np.asarray(omega1, dtype=float), t1.shape).copy()
    a1 = np.broadcast_to(np.asarray(alpha1_dd, dtype=float), t1.shape).copy()

    # --- geometric starting point: two-circle intersection ---------------
    o2x, o2y = L1 * np.cos(t1), L1 * np.sin(t1)
    ux, uy = L4 - o2x, -o2y
    s = np.hypot(ux, uy)  # |O2 O4|
    if np.any(s <= 0.0):
        raise ValueError("O2 coincides with O4: linkage cannot be assembled")
    ux, uy = ux / s, uy / s
    a = (L2**2 - L3**2 + s**2) / (2.0 * s)  # foot of O3 along O2->O4
    h2 = L2**2 - a**2
    bad = h2 < 0.0
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"linkage cannot be assembled at theta1={t1[i]!r} rad (|O2O4|={s[i]!r} m outside [|L2-L3|, L2+L3])"
        )
    h = np.sqrt(h2)
    # Left normal of O2->O4 is (-uy, ux): cross(u, n) = +1 > 0.
    o3x = o2x + a * ux - h * uy
    o3y = o2y + a * uy + h * ux
    t2 = np.arctan2(o3y - o2y, o3x - o2x)
    t3 = np.arctan2(o3y, o3x - L4)

    # --- Newton polish on the loop-closure residual ----------------------
    scale = L1 + L2 + L3 + L4
    for _ in range(_NEWTON_MAXIT):
        r = _loop_residual(L1, L2, L3, L4, t1, t2, t3)
        if np.max(np.abs(r)) <= _NEWTON_TOL * scale:
            break
        s2, c2, s3, c3 = np.sin(t2), np.cos(t2), np.sin(t3), np.cos(t3)
        d2, d3 = _solve2(-L2 * s2, L3 * s3, L2 * c2, -L3 * c3, -r[0], -r[1])
        t2, t3 = t2 + d2, t3 + d3
    else:  # pragma: no cover - the start is already within rounding
        raise ValueError("Newton iteration on the loop closure did not converge")

    s1, c1 = np.sin(t1), np.cos(t1)
    s2, c2, s3, c3 = np.sin(t2), np.cos(t2), np.sin(t3), np.cos(t3)
    sing = np.abs(np.sin(t3 - t2)) < _SINGULAR_TOL
    if np.any(sing):
        i = int(np.flatnonzero(sing)[0])
        raise ValueError(f"toggle position at theta1={t1[i]!r} rad: coupler and rocker are aligned, rates undefined")

    # d/dt loop closure:  L2 w2 p2 - L3 w3 p3 = -L1 w1 p1,  p_k = (-s_k, c_k)
    A11, A12, A21, A22 = -L2 * s2, L3 * s3, L2 * c2, -L3 * c3
    w2, w3 = _solve2(A11, A12, A21, A22, L1 * w1 * s1, -L1 * w1 * c1)
    # d2/dt2: same matrix; the centripetal terms -L w^2 e go to the rhs.
    b1 = L1 * a1 * s1 + L1 * w1**2 * c1 + L2 * w2**2 * c2 - L3 * w3**2 * c3
    b2 = -L1 * a1 * c1 + L1 * w1**2 * s1 + L2 * w2**2 * s2 - L3 * w3**2 * s3
    e2, e3 = _solve2(A11, A12, A21, A22, b1, b2)
    return {
        "theta1": t1,
        "theta2": t2,
        "theta3": t3,
        "dtheta1": w1,
        "dtheta2": w2,
        "dtheta3": w3,
        "ddtheta1": a1,
        "ddtheta2": e2,
        "ddtheta3": e3,
    }


def loop_residual(x, theta1, theta2, theta3):
    """Loop-closure residual vector, shape (2, n), m (zero when assembled)."""
    x = _unpack(x)
    return _loop_residual(*x[:4], np.asarray(theta1, float), np.asarray(theta2, float), np.asarray(theta3, float))


def _mass_centre_kinematics(x, th, dth, ddth):
    """Mass-centre positions (from O1) and accelerations, each (3, 2, n)."""
    L1, L2, L3, L4, al1, al2, al3, m1, m2, m3, J1, J2, J3, d1, d2, d3 = x
    t1, t2, t3 = th
    w1, w2, w3 = dth
    e1, e2, e3 = ddth

    def rel(d, ang):
        return np.array([d * np.cos(ang), d * np.sin(ang)])

    def acc(r, w, e):
        # rigid rotation about a fixed-or-moving base: e z x r - w^2 r
        return np.array([-e * r[1] - w**2 * r[0], e * r[0] - w**2 * r[1]])

    r1 = rel(d1, t1 + al1)  # O1 -> C1
    o2 = rel(L1, t1)  # O1 -> O2
    r2 = rel(d2, t2 + al2)  # O2 -> C2
    r3 = rel(d3, t3 + al3)  # O4 -> C3
    o4 = np.array([L4 + 0.0 * t1, 0.0 * t1])
    aC1 = acc(r1, w1, e1)
    aC2 = acc(o2, w1, e1) + acc(r2, w2, e2)
    aC3 = acc(r3, w3, e3)
    pos = np.array([r1, o2 + r2, o4 + r3])
    return pos, np.array([aC1, aC2, aC3])


def solve_dynamics(x, th, dth, ddth, g=9.81):
    """Joint reactions, driving torque and shaking loads at given states.

    Parameters
    ----------
    x : array_like, shape (16,)
        Design vector (SI units).
    th, dth, ddth : array_like, shape (3,) or (3, n)
        ``(theta1, theta2, theta3)`` in rad, their rates in rad/s and their
        accelerations in rad/s^2. They must be kinematically consistent
        (e.g. from :func:`kinematics`); this is not checked.
    g : float, optional
        Gravitational acceleration along -y, m/s^2.

    Returns
    -------
    ndarray, shape (12,) or (12, n)
        The responses in the order of :data:`RESPONSES`; forces in N,
        torques and moments in N m.

    Notes
    -----
    Free bodies (forces on each link; F_k = (X_Ok, Y_Ok)):

    * link 1: ``F_1`` at O1, ``-F_2`` at O2, ``-m1 g y``, torque ``M1``;
    * link 2: ``F_2`` at O2, ``F_3`` at O3, ``-m2 g y``;
    * link 3: ``F_4`` at O4, ``-F_3`` at O3, ``-m3 g y``.

    Each gives sum F = m a_C and sum M_C = J theta''; the 9x9 system in
    ``(X_O1, Y_O1, X_O2, Y_O2, X_O3, Y_O3, X_O4, Y_O4, M1)`` is solved by
    :func:`numpy.linalg.solve` (batched over samples).
    """
    x = _unpack(x)
    th = np.asarray(th, dtype=float)
    scalar = th.ndim == 1
    th = th.reshape(3, -1)
    dth = np.asarray(dth, dtype=float).reshape(3, -1)
    ddth = np.asarray(ddth, dtype=float).reshape(3, -1)
    n = th.shape[1]
    L1, L2, L3, L4 = x[:4]
    m = x[7:10]
    J = x[10:13]
    t1, t2, t3 = th

    pos, aC = _mass_centre_kinematics(x, th, dth, ddth)
    P = {"O1": np.zeros((2, n)), "O2": np.array([L1 * np.cos(t1), L1 * np.sin(t1)])}
    P["O3"] = P["O2"] + np.array([L2 * np.cos(t2), L2 * np.sin(t2)])
    P["O4"] = np.array([np.full(n, L4), np.zeros(n)])

    A = np.zeros((n, 9, 9))
    b = np.zeros((n, 9))
    # (link, [(joint point, column of X, sign of the force on this link)])
    loads = [
        (0, [("O1", 0, +1.0), ("O2", 2, -1.0)]),
        (1, [("O2", 2, +1.0), ("O3", 4, +1.0)]),
        (2, [("O4", 6, +1.0), ("O3", 4, -1.0)]),
    ]
    for p, joints in loads:
        rfx, rfy, rm = 3 * p, 3 * p + 1, 3 * p + 2
        C = pos[p]
        for name, col, sgn in joints:
            A[:, rfx, col] += sgn
            A[:, rfy, col + 1] += sgn
            rx, ry = P[name] - C  # lever arm from C_p
            # (r x F)_z = rx Fy - ry Fx
            A[:, rm, col] += -sgn * ry
            A[:, rm, col + 1] += sgn * rx
        if p == 0:
            A[:, rm, 8] = 1.0  # motor torque on the crank
        b[:, rfx] = m[p] * aC[p, 0]
        b[:, rfy] = m[p] * aC[p, 1] + m[p] * g  # weight moved to the rhs
        b[:, rm] = J[p] * ddth[p]  # gravity acts at C_p: no moment
    z = np.linalg.solve(A, b[..., None])[..., 0].T  # (9, n)

    # Shaking force and moment: inertia of the moving links, gravity excluded.
    ma = m[:, None, None] * aC  # (3, 2, n)
    Fsh = -ma.sum(axis=0)
    Msh = -np.sum(J[:, None] * ddth + _cross(pos[:, 0], pos[:, 1], ma[:, 0], ma[:, 1]), axis=0)
    out = np.vstack([z, Fsh, Msh[None]])
    return out[:, 0] if scalar else out


def responses(x, rpm=300.0, samples=201, duration=0.2, g=9.81):
    """Responses over the constant-speed time grid.

    Parameters
    ----------
    x : array_like, shape (16,)
        Design vector (SI units).
    rpm : float, optional
        Crank speed, rev/min (counter-clockwise); ``omega = rpm 2 pi / 60``.
    samples : int, optional
        Number of time samples ``n``; ``t_i = duration i / (n - 1)``.
    duration : float, optional
        Time span, s.
    g : float, optional
        Gravity, m/s^2.

    Returns
    -------
    dict
        ``t`` (s), ``theta1, theta2, theta3`` (rad) and the 12 responses of
        :data:`RESPONSES` (N or N m), each an ndarray of shape (n,).

    Raises
    ------
    ValueError
        If the linkage cannot be assembled at some sample.
    """
    omega = rpm * 2.0 * np.pi / 60.0
    t = duration * np.arange(samples) / (samples - 1)
    k = kinematics(x, omega * t, omega, 0.0)
    th = np.array([k["theta1"], k["theta2"], k["theta3"]])
    dth = np.array([k["dtheta1"], k["dtheta2"], k["dtheta3"]])
    ddth = np.array([k["ddtheta1"], k["ddtheta2"], k["ddtheta3"]])
    f = solve_dynamics(x, th, dth, ddth, g=g)
    out = {"t": t, "theta1": th[0], "theta2": th[1], "theta3": th[2]}
    out.update(zip(RESPONSES, f))
    return out


def objectives(x, rpm=300.0, samples=201, duration=0.2, g=9.81):
    """RMS-type objectives of the paper, eqs. 51--56.

    ``F_j = (1/delta) sqrt(sum_{i=0..delta} f_j(t_i)^2)``, ``delta = samples - 1``.

    Parameters
    ----------
    x : array_like, shape (16,)
        Design vector (SI units).
    rpm, samples, duration, g
        As in :func:`responses`.

    Returns
    -------
    ndarray, shape (12,)
        One value per response of :data:`RESPONSES` (N or N m).
    """
    r = responses(x, rpm=rpm, samples=samples, duration=duration, g=g)
    f = np.array([r[name] for name in RESPONSES])
    delta = samples - 1
    return np.sqrt(np.sum(f**2, axis=1)) / delta
