"""Plain NumPy Newton--Euler reference for the offset slider-crank (docs/slider_crank.md).

A test oracle written from first principles: it imports nothing from ``derive/``
or ``fourbar``.  Each body is cut free and its three (crank, rod) or two (slider)
equations of motion are written by hand; the 8 unknown loads of a sample are the
solution of one 8x8 linear system (``numpy.linalg.solve``).

Conventions
-----------
* SI units; gravity ``g`` along -y.  ``O1 = (0, 0)``; crank 1 = O1A (``L1``,
  ``theta1 = omega t``), rod 2 = AB (``L2``, ``theta2``), slider 3 a point mass
  ``m3`` at B on the line ``y = e``, right of O1 (``cos theta2 > 0``).
* Design vector (12,): ``L1 L2 e alpha1 alpha2 m1 m2 m3 J1 J2 d1 d2``; C1 at
  ``d1, alpha1`` from O1, C2 at ``d2, alpha2`` from A.
* Responses (11,): ``X_O1 Y_O1`` ground on crank, ``X_A Y_A`` crank on rod,
  ``X_B Y_B`` slider on rod, ``N`` guide on slider along +y, ``M1`` motor on
  crank, ``F_sh = -sum m_p a_Cp``, ``M_sh = -sum (J_p theta_p'' + (r_Cp x m_p
  a_Cp)_z)`` about O1.
"""

import numpy as np

__all__ = ["RESPONSES", "B2", "kinematics", "responses", "objectives", "energy"]

RESPONSES = ("X_O1", "Y_O1", "X_A", "Y_A", "X_B", "Y_B", "N", "M1", "F_shx", "F_shy", "M_sh")

#: Benchmark B2, original design, shape (12,).
B2 = np.array([0.05, 0.20, 0.0, 0.0, 0.0, 0.098125, 0.3925, 0.5, 2.044271e-5, 1.308333e-3, 0.025, 0.10])


def _unpack(x):
    x = np.asarray(x, dtype=float)
    if x.shape != (12,):
        raise ValueError(f"design vector must have shape (12,), got {x.shape}")
    return x


def _point(base, r, phi, w, dw):
    """Position, velocity, acceleration of a point at distance r, angle phi
    (absolute) from ``base`` on a body turning at w, dw: each a (2, n) array."""
    (px, py), (vx, vy), (ax, ay) = base
    c, s = np.cos(phi), np.sin(phi)
    pos = np.array([px + r * c, py + r * s])
    vel = np.array([vx - r * s * w, vy + r * c * w])
    acc = np.array([ax - r * (s * dw + c * w**2), ay + r * (c * dw - s * w**2)])
    return pos, vel, acc


def kinematics(x, theta1, omega1):
    """Angles and point motion of the slider-crank at constant crank speed.

    Parameters
    ----------
    x : array_like, shape (12,)
    theta1 : ndarray, shape (n,)   crank angle, rad
    omega1 : float                 crank speed, rad/s

    Returns
    -------
    dict
        ``th2, dth2, ddth2`` (n,) and ``A, B, C1, C2`` each (pos, vel, acc) of
        (2, n) arrays (m, m/s, m/s^2).

    Raises
    ------
    ValueError
        If the rod cannot reach the guide with cos theta2 > 0 at some sample.
    """
    L1, L2, e, a1, a2, m1, m2, m3, J1, J2, d1, d2 = _unpack(x)
    t1 = np.asarray(theta1, dtype=float)
    w1 = float(omega1)
    sin2 = (e - L1 * np.sin(t1)) / L2  # B on y = e
    if np.any(np.abs(sin2) >= 1.0):
        raise ValueError("the rod cannot reach the guide at some crank angle")
    t2 = np.arcsin(sin2)  # cos theta2 > 0: B right of A
    w2 = -L1 * np.cos(t1) * w1 / (L2 * np.cos(t2))
    dw2 = (L1 * np.sin(t1) * w1**2 + L2 * np.sin(t2) * w2**2) / (L2 * np.cos(t2))
    zero = np.zeros((2, t1.size))
    O1 = (zero, zero, zero)
    A = _point(O1, L1, t1, w1, 0.0)
    B = _point(A, L2, t2, w2, dw2)
    C1 = _point(O1, d1, t1 + a1, w1, 0.0)
    C2 = _point(A, d2, t2 + a2, w2, dw2)
    return {"th1": t1, "th2": t2, "dth2": w2, "ddth2": dw2, "A": A, "B": B, "C1": C1, "C2": C2}


def _cross(r, f):
    return r[0] * f[1] - r[1] * f[0]


def _solve(x, k, g):
    """The 8 loads per sample: X_O1 Y_O1 X_A Y_A X_B Y_B N M1, shape (8, n)."""
    L1, L2, e, a1, a2, m1, m2, m3, J1, J2, d1, d2 = _unpack(x)
    (A, _, _), (B, _, aB), (C1, _, aC1), (C2, _, aC2) = k["A"], k["B"], k["C1"], k["C2"]
    n = A.shape[1]
    rO1 = -C1  # O1 - C1
    rA1 = A - C1  # A - C1
    rA2 = A - C2
    rB2 = B - C2
    out = np.empty((8, n))
    for i in range(n):
        M = np.zeros((8, 8))
        b = np.zeros(8)
        # crank: forces (X_O1, Y_O1) at O1, -(X_A, Y_A) at A, torque M1
        M[0, [0, 2]] = 1.0, -1.0
        b[0] = m1 * aC1[0, i]
        M[1, [1, 3]] = 1.0, -1.0
        b[1] = m1 * aC1[1, i] + m1 * g
        M[2, 0], M[2, 1] = -rO1[1, i], rO1[0, i]
        M[2, 2], M[2, 3] = rA1[1, i], -rA1[0, i]
        M[2, 7] = 1.0
        b[2] = 0.0  # J1 * ddtheta1 = 0
        # rod: (X_A, Y_A) at A, (X_B, Y_B) at B
        M[3, [2, 4]] = 1.0, 1.0
        b[3] = m2 * aC2[0, i]
        M[4, [3, 5]] = 1.0, 1.0
        b[4] = m2 * aC2[1, i] + m2 * g
        M[5, 2], M[5, 3] = -rA2[1, i], rA2[0, i]
        M[5, 4], M[5, 5] = -rB2[1, i], rB2[0, i]
        b[5] = J2 * k["ddth2"][i]
        # slider: -(X_B, Y_B) from the rod, N from the guide
        M[6, 4] = -1.0
        b[6] = m3 * aB[0, i]
        M[7, 5], M[7, 6] = -1.0, 1.0
        b[7] = m3 * aB[1, i] + m3 * g
        out[:, i] = np.linalg.solve(M, b)
    return out


def responses(x, rpm=1500.0, samples=201, duration=None, g=9.81):
    """Responses over the constant-speed grid (default: one revolution, 200 intervals).

    Returns
    -------
    dict
        ``t`` (s), ``theta1, theta2`` (rad), ``xB`` (m) and the 11 responses of
        :data:`RESPONSES` (N or N m), each shape (samples,).
    """
    x = _unpack(x)
    omega = rpm * 2.0 * np.pi / 60.0
    if duration is None:
        duration = 2.0 * np.pi / omega
    t = duration * np.arange(samples) / (samples - 1)
    k = kinematics(x, omega * t, omega)
    loads = _solve(x, k, g)
    m1, m2, m3, J2 = x[5], x[6], x[7], x[9]
    acc = [k["C1"][2], k["C2"][2], k["B"][2]]
    pos = [k["C1"][0], k["C2"][0], k["B"][0]]
    masses = (m1, m2, m3)
    fsh = -sum(m * a for m, a in zip(masses, acc))
    msh = -(J2 * k["ddth2"] + sum(m * _cross(r, a) for m, r, a in zip(masses, pos, acc)))
    out = {"t": t, "theta1": k["th1"], "theta2": k["th2"], "xB": k["B"][0][0]}
    out.update(zip(RESPONSES, [*loads, fsh[0], fsh[1], msh]))
    return out


def objectives(x, rpm=1500.0, samples=201, g=9.81):
    """F_j = sqrt(sum_i f_j(t_i)^2) / (samples - 1), shape (11,)."""
    r = responses(x, rpm=rpm, samples=samples, g=g)
    return np.sqrt(np.sum(np.array([r[n] for n in RESPONSES]) ** 2, axis=1)) / (samples - 1)


def energy(x, theta1, omega1, g=9.81):
    """Kinetic plus potential energy T + V (J) at crank angles ``theta1`` (n,)."""
    x = _unpack(x)
    k = kinematics(x, theta1, omega1)
    m1, m2, m3, J1, J2 = x[5], x[6], x[7], x[8], x[9]
    T = 0.5 * (
        m1 * np.sum(k["C1"][1] ** 2, axis=0)
        + J1 * omega1**2
        + m2 * np.sum(k["C2"][1] ** 2, axis=0)
        + J2 * k["dth2"] ** 2
        + m3 * np.sum(k["B"][1] ** 2, axis=0)
    )
    V = g * (m1 * k["C1"][0][1] + m2 * k["C2"][0][1] + m3 * k["B"][0][1])
    return T + V
