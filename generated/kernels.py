# GENERATED FILE - do not edit by hand.
# Written by `python -m derive` from derive/ (inputs sha256 bf1ef8b6e3890951c8becd44bd3c74025be5a0f09b25ad79cd5b82ef4f649307).
# Regenerate with `python -m derive`; `python -m derive --check` tells whether it is stale.
"""Numba kernels for the four-bar's kinematics, joint reactions and shaking loads.

Inputs shared by the kernels (SI units):

- ``x``: design vector, shape (16,), order ``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3``;
  ``X``: a population of them, shape (n, 16).
- ``c1``, ``s1``: cos and sin of the crank angle at each time sample, shape (m,).
- ``omega``: crank speed (rad/s, constant); ``g``: gravity (m/s^2, along -y).

Response order: ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 F_shx F_shy M_sh`` (N, N*m).
"""
from math import atan2, cos, inf, isfinite, nan, sin, sqrt

from numba import njit, prange

INPUT_SHA256 = "bf1ef8b6e3890951c8becd44bd3c74025be5a0f09b25ad79cd5b82ef4f649307"
DESIGN_VARIABLES = ["L1", "L2", "L3", "L4", "alpha1", "alpha2", "alpha3", "m1", "m2", "m3", "J1", "J2", "J3", "d1", "d2", "d3"]
RESPONSES = ["X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh"]



@njit(cache=True)
def physical(x):
    """True when all 16 entries are finite, lengths, masses and inertias are
    positive and the mass-centre distances non-negative."""
    for k in range(16):
        if not isfinite(x[k]):
            return False
    for k in [0, 1, 2, 3, 7, 8, 9, 10, 11, 12]:
        if not x[k] > 0.0:
            return False
    for k in [13, 14, 15]:
        if not x[k] >= 0.0:
            return False
    return True


@njit(cache=True)
def objective_row(x, c1_, s1_, omega, g, out):
    """Paper's eq. (51) for one design: F_j = sqrt(sum_i f_j(t_i)^2) / (m - 1).

    Writes ``out`` (12,) and returns -1, or fills it with inf and returns the index
    of the first sample where the linkage cannot be assembled (m when the design
    is not physical).
    """
    m = c1_.shape[0]
    if not physical(x):
        for j in range(12):
            out[j] = inf
        return m
    L1 = x[0]
    L2 = x[1]
    L3 = x[2]
    L4 = x[3]
    alpha1 = x[4]
    alpha2 = x[5]
    alpha3 = x[6]
    m1 = x[7]
    m2 = x[8]
    m3 = x[9]
    J1 = x[10]
    J2 = x[11]
    J3 = x[12]
    d1 = x[13]
    d2 = x[14]
    d3 = x[15]
    ca1 = cos(alpha1)
    sa1 = sin(alpha1)
    ca2 = cos(alpha2)
    sa2 = sin(alpha2)
    ca3 = cos(alpha3)
    sa3 = sin(alpha3)
    x0 = (1.0/(L2))
    x6 = (1.0/(L3))
    x19 = (L1*L1)
    x43 = (1.0/(L2*L2))
    x49 = g*m3
    x53 = g*m2

    acc0 = 0.0
    acc1 = 0.0
    acc2 = 0.0
    acc3 = 0.0
    acc4 = 0.0
    acc5 = 0.0
    acc6 = 0.0
    acc7 = 0.0
    acc8 = 0.0
    acc9 = 0.0
    acc10 = 0.0
    acc11 = 0.0
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        Dx = -L1*c1 + L4
        Dy = -L1*s1
        rho2 = (Dx*Dx) + (Dy*Dy)
        K = (0.5)*((L2*L2) - (L3*L3) - rho2)/L3
        disc = -(K*K) + rho2
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            for j in range(12):
                out[j] = inf
            return i
        S = sqrt(disc)
        c3 = (Dx*K - Dy*S)/rho2
        s3 = (Dx*S + Dy*K)/rho2
        c2 = (Dx + L3*c3)/L2
        s2 = (Dy + L3*s3)/L2
        x1 = c1*s3
        x2 = c3*s1 - x1
        x3 = c2*s3
        x4 = c3*s2 - x3
        x5 = L1*omega/x4
        x7 = c1*s2 - c2*s1
        x8 = -x7
        x9 = L2*x3
        x10 = (1.0/((L2*c3*s2 - x9)))
        x11 = (omega*omega)
        x12 = L1*c1
        x13 = x11*x12
        x14 = c3*x13
        x15 = L1*s1
        x16 = x11*x15
        x17 = s3*x16
        x18 = (x2*x2)
        x20 = (1.0/(x4*x4))
        x21 = x11*x20
        x22 = x19*x21
        x23 = x18*x22
        x24 = x0*x23
        x25 = (x8*x8)
        x26 = -c2*c3*x24 + (c3*c3)*x11*x19*x20*x25*x6 - s2*s3*x24 + (s3*s3)*x11*x19*x20*x25*x6 - x14 - x17
        x27 = x10*x26
        x28 = (1.0/((L3*c3*s2 - L3*x3)))
        x29 = c1*c2
        x30 = L1*x11
        x31 = s1*s2
        x32 = -(c2*c2)*x24 + c2*c3*x11*x19*x20*x25*x6 - (s2*s2)*x24 + s2*s3*x11*x19*x20*x25*x6 - x29*x30 - x30*x31
        x33 = x28*x32
        x34 = d1*(c1*ca1 - s1*sa1)
        x35 = m1*x11
        x36 = x34*x35
        x37 = m2*x13
        x38 = c2*sa2 + ca2*s2
        x39 = d2*x38
        x40 = x27*x39
        x41 = c2*ca2 - s2*sa2
        x42 = d2*x41
        x44 = x23*x43
        x45 = x42*x44
        x46 = (1.0/((-L2*L3*c3*s2 + L3*x9)))
        x47 = L2*c2
        x48 = x46*x47
        x50 = c3*ca3 - s3*sa3
        x51 = d3*x50
        x52 = x49*x51
        x54 = x42*x53
        x55 = L3*x46
        x56 = x54*x55
        x57 = m2*x55
        x58 = x39*x57
        x59 = x42*x57
        x60 = J2*x27
        x61 = x55*x60
        x62 = J3*x33
        x63 = x46*x62
        x64 = c3*sa3 + ca3*s3
        x65 = (x64*x64)
        x66 = (d3*d3)*m3*x33
        x67 = x48*x66
        x68 = m2*x27
        x69 = (d2*d2)*x68
        x70 = (x38*x38)*x69
        x71 = c3*x55
        x72 = (x50*x50)
        x73 = (x41*x41)*x69
        x74 = -c3*s1*x30*x59 + c3*x56 + c3*x61 + x14*x58 + x47*x63 + x48*x52 + x65*x67 + x67*x72 + x70*x71 + x71*x73
        x75 = m2*x40 + m2*x45 + x37 + x74
        x76 = d1*x35*(c1*sa1 + ca1*s1)
        x77 = m2*x16
        x78 = x39*x44
        x79 = L2*s2
        x80 = x46*x79
        x81 = x66*x80
        x82 = s3*x55
        x83 = s3*x56 + s3*x61 + x1*x30*x58 - x17*x59 + x52*x80 + x63*x79 + x65*x81 + x70*x82 + x72*x81 + x73*x82
        x84 = -d2*m2*x10*x26*x41 - g*m2 + m2*x78 + x77 + x83
        x85 = d3*x64
        x86 = x33*x85
        x87 = x22*x25/(L3*L3)
        x88 = x51*x87
        x89 = x85*x87
        x90 = x29 + x31
        x91 = -x86 - x88
        x92 = -x13 - x40 - x45
        x93 = d3*x28*x32*x50 - x89
        x94 = d2*x10*x26*x41 - x16 - x78

        r = -x36 - x75
        acc0 += r * r
        r = g*m1 - x76 - x84
        acc1 += r * r
        r = -x75
        acc2 += r * r
        r = -x84
        acc3 += r * r
        r = x74
        acc4 += r * r
        r = x83
        acc5 += r * r
        r = -m3*x86 - m3*x88 + x74
        acc6 += r * r
        r = m3*x33*x51 - m3*x89 + x49 + x83
        acc7 += r * r
        r = -(L1*L1*L1)*d2*m2*x18*x21*x43*(ca2*x7 + sa2*x90) + L1*d2*x68*(ca2*x90 - sa2*x7) + g*m1*x34 + x12*x53 - x12*x83 + x15*x74 + x37*x39 - x42*x77 - x47*x83 + x54 + x60 + x70 + x73 + x74*x79
        acc8 += r * r
        r = -m2*x92 - m3*x91 + x36
        acc9 += r * r
        r = -m2*x94 - m3*x93 + x76
        acc10 += r * r
        r = -m2*(-x92*(x15 + x39) + x94*(x12 + x42)) - m3*(-x85*x91 + x93*(L4 + x51)) - x60 - x62
        acc11 += r * r
    scale = 1.0 / (m - 1)
    out[0] = sqrt(acc0) * scale
    out[1] = sqrt(acc1) * scale
    out[2] = sqrt(acc2) * scale
    out[3] = sqrt(acc3) * scale
    out[4] = sqrt(acc4) * scale
    out[5] = sqrt(acc5) * scale
    out[6] = sqrt(acc6) * scale
    out[7] = sqrt(acc7) * scale
    out[8] = sqrt(acc8) * scale
    out[9] = sqrt(acc9) * scale
    out[10] = sqrt(acc10) * scale
    out[11] = sqrt(acc11) * scale
    return -1


@njit(cache=True, parallel=True)
def objectives(X, c1_, s1_, omega, g, out):
    """Eq. (51) for a population: ``X`` (n, 16) -> ``out`` (n, 12), parallel over rows.

    A row whose design is not physical or cannot be assembled is all inf.
    """
    for k in prange(X.shape[0]):
        objective_row(X[k], c1_, s1_, omega, g, out[k])


@njit(cache=True)
def responses(x, c1_, s1_, omega, g, out, kin):
    """Time series of one design.

    Writes ``out`` (m, 12), the responses per sample, and ``kin`` (m, 6): th2, th3
    (rad, in (-pi, pi]), dth2, dth3 (rad/s), ddth2, ddth3 (rad/s^2).  Returns -1, or
    the index of the first sample where the linkage cannot be assembled (m when the
    design is not physical); rows from there on are NaN.
    """
    m = c1_.shape[0]
    if not physical(x):
        out[:, :] = nan
        kin[:, :] = nan
        return m
    L1 = x[0]
    L2 = x[1]
    L3 = x[2]
    L4 = x[3]
    alpha1 = x[4]
    alpha2 = x[5]
    alpha3 = x[6]
    m1 = x[7]
    m2 = x[8]
    m3 = x[9]
    J1 = x[10]
    J2 = x[11]
    J3 = x[12]
    d1 = x[13]
    d2 = x[14]
    d3 = x[15]
    ca1 = cos(alpha1)
    sa1 = sin(alpha1)
    ca2 = cos(alpha2)
    sa2 = sin(alpha2)
    ca3 = cos(alpha3)
    sa3 = sin(alpha3)
    x0 = (1.0/(L2))
    x6 = (1.0/(L3))
    x19 = (L1*L1)
    x43 = (1.0/(L2*L2))
    x49 = g*m3
    x53 = g*m2

    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        Dx = -L1*c1 + L4
        Dy = -L1*s1
        rho2 = (Dx*Dx) + (Dy*Dy)
        K = (0.5)*((L2*L2) - (L3*L3) - rho2)/L3
        disc = -(K*K) + rho2
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            out[i:, :] = nan
            kin[i:, :] = nan
            return i
        S = sqrt(disc)
        c3 = (Dx*K - Dy*S)/rho2
        s3 = (Dx*S + Dy*K)/rho2
        c2 = (Dx + L3*c3)/L2
        s2 = (Dy + L3*s3)/L2
        x1 = c1*s3
        x2 = c3*s1 - x1
        x3 = c2*s3
        x4 = c3*s2 - x3
        x5 = L1*omega/x4
        x7 = c1*s2 - c2*s1
        x8 = -x7
        x9 = L2*x3
        x10 = (1.0/((L2*c3*s2 - x9)))
        x11 = (omega*omega)
        x12 = L1*c1
        x13 = x11*x12
        x14 = c3*x13
        x15 = L1*s1
        x16 = x11*x15
        x17 = s3*x16
        x18 = (x2*x2)
        x20 = (1.0/(x4*x4))
        x21 = x11*x20
        x22 = x19*x21
        x23 = x18*x22
        x24 = x0*x23
        x25 = (x8*x8)
        x26 = -c2*c3*x24 + (c3*c3)*x11*x19*x20*x25*x6 - s2*s3*x24 + (s3*s3)*x11*x19*x20*x25*x6 - x14 - x17
        x27 = x10*x26
        x28 = (1.0/((L3*c3*s2 - L3*x3)))
        x29 = c1*c2
        x30 = L1*x11
        x31 = s1*s2
        x32 = -(c2*c2)*x24 + c2*c3*x11*x19*x20*x25*x6 - (s2*s2)*x24 + s2*s3*x11*x19*x20*x25*x6 - x29*x30 - x30*x31
        x33 = x28*x32
        x34 = d1*(c1*ca1 - s1*sa1)
        x35 = m1*x11
        x36 = x34*x35
        x37 = m2*x13
        x38 = c2*sa2 + ca2*s2
        x39 = d2*x38
        x40 = x27*x39
        x41 = c2*ca2 - s2*sa2
        x42 = d2*x41
        x44 = x23*x43
        x45 = x42*x44
        x46 = (1.0/((-L2*L3*c3*s2 + L3*x9)))
        x47 = L2*c2
        x48 = x46*x47
        x50 = c3*ca3 - s3*sa3
        x51 = d3*x50
        x52 = x49*x51
        x54 = x42*x53
        x55 = L3*x46
        x56 = x54*x55
        x57 = m2*x55
        x58 = x39*x57
        x59 = x42*x57
        x60 = J2*x27
        x61 = x55*x60
        x62 = J3*x33
        x63 = x46*x62
        x64 = c3*sa3 + ca3*s3
        x65 = (x64*x64)
        x66 = (d3*d3)*m3*x33
        x67 = x48*x66
        x68 = m2*x27
        x69 = (d2*d2)*x68
        x70 = (x38*x38)*x69
        x71 = c3*x55
        x72 = (x50*x50)
        x73 = (x41*x41)*x69
        x74 = -c3*s1*x30*x59 + c3*x56 + c3*x61 + x14*x58 + x47*x63 + x48*x52 + x65*x67 + x67*x72 + x70*x71 + x71*x73
        x75 = m2*x40 + m2*x45 + x37 + x74
        x76 = d1*x35*(c1*sa1 + ca1*s1)
        x77 = m2*x16
        x78 = x39*x44
        x79 = L2*s2
        x80 = x46*x79
        x81 = x66*x80
        x82 = s3*x55
        x83 = s3*x56 + s3*x61 + x1*x30*x58 - x17*x59 + x52*x80 + x63*x79 + x65*x81 + x70*x82 + x72*x81 + x73*x82
        x84 = -d2*m2*x10*x26*x41 - g*m2 + m2*x78 + x77 + x83
        x85 = d3*x64
        x86 = x33*x85
        x87 = x22*x25/(L3*L3)
        x88 = x51*x87
        x89 = x85*x87
        x90 = x29 + x31
        x91 = -x86 - x88
        x92 = -x13 - x40 - x45
        x93 = d3*x28*x32*x50 - x89
        x94 = d2*x10*x26*x41 - x16 - x78

        out[i, 0] = -x36 - x75
        out[i, 1] = g*m1 - x76 - x84
        out[i, 2] = -x75
        out[i, 3] = -x84
        out[i, 4] = x74
        out[i, 5] = x83
        out[i, 6] = -m3*x86 - m3*x88 + x74
        out[i, 7] = m3*x33*x51 - m3*x89 + x49 + x83
        out[i, 8] = -(L1*L1*L1)*d2*m2*x18*x21*x43*(ca2*x7 + sa2*x90) + L1*d2*x68*(ca2*x90 - sa2*x7) + g*m1*x34 + x12*x53 - x12*x83 + x15*x74 + x37*x39 - x42*x77 - x47*x83 + x54 + x60 + x70 + x73 + x74*x79
        out[i, 9] = -m2*x92 - m3*x91 + x36
        out[i, 10] = -m2*x94 - m3*x93 + x76
        out[i, 11] = -m2*(-x92*(x15 + x39) + x94*(x12 + x42)) - m3*(-x85*x91 + x93*(L4 + x51)) - x60 - x62
        kin[i, 0] = atan2(s2, c2)
        kin[i, 1] = atan2(s3, c3)
        kin[i, 2] = -x0*x2*x5
        kin[i, 3] = -x5*x6*x8
        kin[i, 4] = x27
        kin[i, 5] = x33
    return -1
