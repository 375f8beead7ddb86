"""Plain NumPy Newton--Euler reference for the four-bar with a counter-rotor.

A test oracle written from first principles: it imports nothing from ``derive/`` or
``fourbar`` (the four-bar's kinematics come from the other oracle, :mod:`.newton_euler`).

The rotor (inertia ``Jr`` about its axis, mass ``mr``) turns on a frame-fixed axis at
``R = O4 + (r3 + rr) u``, ``u = (cos beta, sin beta)``, meshing at the pitch point
``P = O4 + r3 u`` with a gear of pitch radius ``r3`` fixed to the rocker; external pair,
``rr = -r3 / k`` with the ratio ``k < 0`` (rotor speed ``k theta3'``). The mesh force on
the rotor is ``F = Ft t + Fn u`` (``t = (-u_y, u_x)``), on the rocker ``-F``; the tooth
contact pushes the gears apart along the line of action: ``Fn = tan(alpha_p) |Ft|``.

Free bodies (as :func:`.newton_euler.solve_dynamics`, plus):

* link 3: ``F_O4`` at O4, ``-F_O3`` at O3, ``-F`` at P, weight;
* rotor: ``F_R`` at R, ``F`` at P, weight ``-mr g y``; its centre does not move:
  ``F_R + F - mr g y = 0``, ``((P - R) x F)_z = Jr k theta3''``.

Unknowns (12): ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 X_R Y_R Ft``. ``|Ft|`` makes
the system piecewise linear: it is solved for ``Fn = +tan(alpha) Ft`` and for ``-tan(alpha)
Ft`` and the solution whose sign agrees is kept (both agree when Ft = 0).
"""

import numpy as np

from .newton_euler import _mass_centre_kinematics, _unpack

#: The responses with a rotor, in the project's order.
RESPONSES = (
    "X_O1",
    "Y_O1",
    "X_O2",
    "Y_O2",
    "X_O3",
    "Y_O3",
    "X_O4",
    "Y_O4",
    "X_R",
    "Y_R",
    "F_t",
    "M1",
    "F_shx",
    "F_shy",
    "M_sh",
)


def solve_with_rotor(x, th, dth, ddth, rotor, g=9.81):
    """The 15 responses of :data:`RESPONSES` at given states, shape (15, n).

    Parameters
    ----------
    x : array_like (16,)
        Four-bar design vector (SI units).
    th, dth, ddth : array_like (3, n)
        Link angles (rad), rates (rad/s), accelerations (rad/s^2), consistent.
    rotor : dict
        ``Jr`` kg m^2, ``mr`` kg, ``k`` (< 0), ``r3`` m, ``beta`` rad, ``alpha`` rad.
    """
    x = _unpack(x)
    th, dth, ddth = (np.asarray(a, dtype=float).reshape(3, -1) for a in (th, dth, ddth))
    n = th.shape[1]
    L1, L2, L3, L4 = x[:4]
    m, J = x[7:10], x[10:13]
    Jr, mr, k, r3 = rotor["Jr"], rotor["mr"], rotor["k"], rotor["r3"]
    rr = -r3 / k
    ux, uy = np.cos(rotor["beta"]), np.sin(rotor["beta"])
    tx, ty = -uy, ux
    tan_a = np.tan(rotor["alpha"])
    t1, t2, t3 = th
    pos, aC = _mass_centre_kinematics(x, th, dth, ddth)
    O2 = np.array([L1 * np.cos(t1), L1 * np.sin(t1)])
    O3 = O2 + np.array([L2 * np.cos(t2), L2 * np.sin(t2)])
    O4 = np.array([np.full(n, L4), np.zeros(n)])
    P = O4 + r3 * np.array([ux, uy])[:, None]
    R = O4 + (r3 + rr) * np.array([ux, uy])[:, None]

    def system(sign):
        A, b = np.zeros((n, 12, 12)), np.zeros((n, 12))
        # the mesh force as a column: F = Ft (t + sign tan_a u)
        fx, fy = tx + sign * tan_a * ux, ty + sign * tan_a * uy
        bodies = [
            (pos[0], [(np.zeros((2, n)), (0, 1), 1.0), (O2, (2, 3), -1.0)]),
            (pos[1], [(O2, (2, 3), 1.0), (O3, (4, 5), 1.0)]),
            (pos[2], [(O4, (6, 7), 1.0), (O3, (4, 5), -1.0)]),
        ]
        for p, (C, joints) in enumerate(bodies):
            rows = 3 * p, 3 * p + 1, 3 * p + 2
            for point, (cx, cy), sgn in joints:
                rx, ry = point - C
                A[:, rows[0], cx] += sgn
                A[:, rows[1], cy] += sgn
                A[:, rows[2], cx] += -sgn * ry
                A[:, rows[2], cy] += sgn * rx
            b[:, rows[0]] = m[p] * aC[p, 0]
            b[:, rows[1]] = m[p] * aC[p, 1] + m[p] * g
            b[:, rows[2]] = J[p] * ddth[p]
        A[:, 2, 8] = 1.0  # the motor's torque on the crank
        # -F on the rocker at P
        rx, ry = P - pos[2]
        A[:, 6, 11] -= fx
        A[:, 7, 11] -= fy
        A[:, 8, 11] -= rx * fy - ry * fx
        # the rotor: F_R + F = mr g y; (P - R) x F = Jr k th3''
        A[:, 9, 9] = A[:, 10, 10] = 1.0
        A[:, 9, 11], A[:, 10, 11] = fx, fy
        b[:, 10] = mr * g
        px, py = P - R
        A[:, 11, 11] = px * fy - py * fx
        b[:, 11] = Jr * k * ddth[2]
        return np.linalg.solve(A, b[..., None])[..., 0]

    z = system(1.0)
    other = system(-1.0)
    wrong = z[:, 11] < 0  # Fn = +tan_a Ft needs Ft >= 0
    z[wrong] = other[wrong]
    # the shaking loads: the links' inertia and the rotor's spin (its centre is fixed)
    ma = m[:, None, None] * aC
    Fsh = -ma.sum(axis=0)
    cross = pos[:, 0] * ma[:, 1] - pos[:, 1] * ma[:, 0]
    Msh = -np.sum(J[:, None] * ddth + cross, axis=0) - Jr * k * ddth[2]
    order = [0, 1, 2, 3, 4, 5, 6, 7, 9, 10, 11, 8]
    return np.vstack([z[:, order].T, Fsh, Msh[None]])
