# GENERATED FILE - do not edit by hand.
# Written by `python -m derive` from derive/ (inputs sha256 53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69).
# Regenerate with `python -m derive`; `python -m derive --check` tells whether it is stale.
"""The counter-rotor's columns: what a rotor geared to the rocker adds to every response.

A disc of inertia J_r (kg m^2) and mass m_r (kg) on a frame-fixed axis, driven from a
gear of pitch radius r3 on the rocker by an external pair at ratio k < 0 (rotor speed
= k th3'), its axis at O4 + (r3 - r3/k) (cu, su), pressure angle alpha_p
(derive/counter_rotor.py). With it, response ``j`` at sample ``i`` is the four-bar's
plus ``J_r * out[0, i, j] + m_r * out[1, i, j]``, exactly (the rotor's own X_R, Y_R,
F_t have no four-bar part). Response order ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 X_R Y_R F_t M1 F_shx F_shy M_sh``; F_t is the
tangential mesh force on the rotor (N).

Inputs (SI units): ``lengths`` (4,) = L1..L4 (m); ``c1_``, ``s1_`` (m,): cos and sin of
the crank angle per sample; ``kin`` (m, 6): th2, th3 (rad), dth2, dth3 (rad/s), ddth2,
ddth3 (rad/s^2) per sample, as the four-bar's ``responses`` kernel writes them; ``g``
(m/s^2, along -y); ``rotor`` (5,) = k, r3, cu, su, tpa (k, r3 m, cos and sin of the
direction O4 -> rotor axis, tan of the pressure angle). Writes ``out`` (2, m, 15).
The crank turns at constant speed (th1'' = 0).
"""
from math import cos, sin

from numba import njit

_JIT = {"cache": True, "error_model": "numpy", "fastmath": {"contract"}}

INPUT_SHA256 = "53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69"
#: The responses with a rotor, in order.
RESPONSES = ('X_O1', 'Y_O1', 'X_O2', 'Y_O2', 'X_O3', 'Y_O3', 'X_O4', 'Y_O4', 'X_R', 'Y_R', 'F_t', 'M1', 'F_shx', 'F_shy', 'M_sh')


@njit(**_JIT)
def rotor_columns(lengths, c1_, s1_, kin, g, rotor, out):
    """The J_r and m_r columns of every response at every sample (see the module doc)."""
    L1 = lengths[0]
    L2 = lengths[1]
    L3 = lengths[2]
    L4 = lengths[3]
    k = rotor[0]
    r3 = rotor[1]
    cu = rotor[2]
    su = rotor[3]
    tpa = rotor[4]
    for i in range(c1_.shape[0]):
        c1 = c1_[i]
        s1 = s1_[i]
        c2 = cos(kin[i, 0])
        s2 = sin(kin[i, 0])
        c3 = cos(kin[i, 1])
        s3 = sin(kin[i, 1])
        dth2 = kin[i, 2]
        dth3 = kin[i, 3]
        ddth2 = kin[i, 4]
        ddth3 = kin[i, 5]
        x0 = (k*k)
        x1 = c2*s3 - c3*s2
        x2 = 1.0/(L3*x1)
        x3 = ddth3*x0*x2
        x4 = c2*x3
        x5 = -x4
        x6 = s2*x3
        x7 = -x6
        x8 = ddth3*r3
        x9 = tpa*abs(ddth3)
        x10 = cu*x9 - ddth3*su
        x11 = L3*x1
        x12 = x0/r3
        x13 = x12*x2
        x14 = cu*ddth3 + su*x9
        out[0, i, 0] = x5
        out[1, i, 0] = 0.0
        out[0, i, 1] = x7
        out[1, i, 1] = 0.0
        out[0, i, 2] = x5
        out[1, i, 2] = 0.0
        out[0, i, 3] = x7
        out[1, i, 3] = 0.0
        out[0, i, 4] = x4
        out[1, i, 4] = 0.0
        out[0, i, 5] = x6
        out[1, i, 5] = 0.0
        out[0, i, 6] = x13*(c2*x8 + x10*x11)
        out[1, i, 6] = 0.0
        out[0, i, 7] = x13*(s2*x8 + x11*x14)
        out[1, i, 7] = 0.0
        out[0, i, 8] = -x10*x12
        out[1, i, 8] = 0.0
        out[0, i, 9] = -x12*x14
        out[1, i, 9] = g
        out[0, i, 10] = ddth3*x12
        out[1, i, 10] = 0.0
        out[0, i, 11] = -L1*x3*(c1*s2 - c2*s1)
        out[1, i, 11] = 0.0
        out[0, i, 12] = 0.0
        out[1, i, 12] = 0.0
        out[0, i, 13] = 0.0
        out[1, i, 13] = 0.0
        out[0, i, 14] = -ddth3*k
        out[1, i, 14] = 0.0
