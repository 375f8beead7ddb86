# GENERATED FILE - do not edit by hand.
# Written by `python -m derive` from derive/ (inputs sha256 53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69).
# Regenerate with `python -m derive`; `python -m derive --check` tells whether it is stale.
"""Numba kernels for the four-bar's kinematics, joint reactions and shaking loads.

Inputs shared by the kernels (SI units):

- ``x``: design vector, shape (16,), order ``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3``;
  ``X``: a population of them, shape (n, 16).
- ``c1``, ``s1``: cos and sin of the crank angle at each time sample, shape (m,).
- ``omega``: crank speed (rad/s, constant); ``g``: gravity (m/s^2, along -y).

Response order: ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 F_shx F_shy M_sh`` (N, N*m).

Compilation options (``_JIT``): ``error_model="numpy"`` (a division by zero gives
inf/NaN as IEEE 754 says instead of a checked Python exception) and of the fast-math
flags only ``contract``, which lets LLVM fuse a*b + c into one fused multiply-add
where the CPU has it.  No other flag is set: NaN and inf propagate as usual, no
reassociation, so the result of a design does not depend on the population it is
evaluated in nor on the number of threads, and a run repeats bit for bit on the
same machine (between CPUs with and without FMA the last bits may differ).
"""
from math import atan2, cos, inf, isfinite, nan, sin, sqrt

from numba import njit, prange

_JIT = {"cache": True, "error_model": "numpy", "fastmath": {"contract"}}
#: Populations of fewer design-samples than this (50 designs of 201 samples) are
#: evaluated on one thread by :func:`objectives`.
PARALLEL_MIN_SAMPLES = 10000

INPUT_SHA256 = "53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69"
#: The design vector, the paper's eq. (50), in its order (J_p is J_Cp).
DESIGN_VARIABLES = ('L1', 'L2', 'L3', 'L4', 'alpha1', 'alpha2', 'alpha3', 'm1', 'm2', 'm3', 'J1', 'J2', 'J3', 'd1', 'd2', 'd3')
#: The 12 responses, in the order of every vector of them.
RESPONSES = ('X_O1', 'Y_O1', 'X_O2', 'Y_O2', 'X_O3', 'Y_O3', 'X_O4', 'Y_O4', 'M1', 'F_shx', 'F_shy', 'M_sh')
#: Design variables that must be positive, and those that must be non-negative
#: (the assumptions of derive/'s SymPy symbols).
POSITIVE_VARIABLES = ('L1', 'L2', 'L3', 'L4', 'm1', 'm2', 'm3', 'J1', 'J2', 'J3')
NONNEGATIVE_VARIABLES = ('d1', 'd2', 'd3')



@njit(**_JIT)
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


@njit(**_JIT)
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
    h0 = (L2*L2) - (L3*L3)
    h1 = (0.5)/L3
    h2 = (1.0/(L2))
    h3 = -L1*omega/L2
    h4 = -L1*omega/L3
    h5 = -L1*(omega*omega)
    h6 = (1.0/(L3))
    h7 = J3*L2 + L2*(d3*d3)*m3
    h8 = J2*L3 + L3*(d2*d2)*m2
    h9 = L2*d3*g*m3
    h10 = L3*d2*g*m2
    h11 = L1*L3*d2*m2*(omega*omega)
    h12 = -1.0/(L2*L3)
    h13 = -L1*m2*(omega*omega)
    h14 = -d1*m1*(omega*omega)
    h15 = -d2*m2
    h16 = g*m1 + g*m2
    h17 = d2*m2
    h18 = g*m2
    h19 = -d3*m3
    h20 = g*m3
    h21 = d3*m3
    h22 = J2 + (d2*d2)*m2
    h23 = L1*g*m2
    h24 = d1*g*m1
    h25 = d2*g*m2
    h26 = L1*d2*m2
    h27 = L1*d2*m2*(omega*omega)
    h28 = -L1*d2*m2
    h29 = L1*(omega*omega)
    h30 = d1*m1*(omega*omega)
    h31 = (d2*d2)
    h32 = L1*d2
    h33 = L1*d2*(omega*omega)
    h34 = -L1*d2
    h35 = (0.5)*(d3*d3)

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
        K = h1*(h0 - rho2)
        disc = -(K*K) + rho2
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            for j in range(12):
                out[j] = inf
            return i
        S = sqrt(disc)
        irho2 = (1.0/(rho2))
        c3 = irho2*(Dx*K - Dy*S)
        s3 = irho2*(Dx*S + Dy*K)
        c2 = h2*(Dx + L3*c3)
        s2 = h2*(Dy + L3*s3)
        x2 = c2*c3 + s2*s3
        cb1 = c1*ca1 - s1*sa1
        sb1 = c1*sa1 + ca1*s1
        cb2 = c2*ca2 - s2*sa2
        sb2 = c2*sa2 + ca2*s2
        x6 = c1*sb2 - cb2*s1
        x18 = c1*cb2 + s1*sb2
        cb3 = c3*ca3 - s3*sa3
        sb3 = c3*sa3 + ca3*s3
        s23 = -c2*s3 + c3*s2
        is23 = (1.0/(s23))
        x8 = h12*is23
        dth2 = h3*is23*(-c1*s3 + c3*s1)
        x3 = (dth2*dth2)
        x4 = L2*x3
        x12 = sb2*x3
        x19 = x3*x6
        dth3 = h4*is23*(-c1*s2 + c2*s1)
        x0 = (dth3*dth3)
        x1 = L3*x0
        x14 = cb3*x0
        x17 = sb3*x0
        ddth2 = h2*is23*(h5*(c1*c3 + s1*s3) + x1 - x2*x4)
        x7 = cb2*h10 + ddth2*h8 + h11*x6
        x9 = cb2*x3 + ddth2*sb2
        x11 = cb2*ddth2
        ddth3 = h6*is23*(h5*(c1*c2 + s1*s2) + x1*x2 - x4)
        x5 = cb3*h9 + ddth3*h7
        x15 = ddth3*sb3 + x14
        x16 = cb3*ddth3
        x20 = x16 - x17
        X_O3 = x8*(c2*x5 + c3*x7)
        x10 = -X_O3 + c1*h13 + h15*x9
        Y_O3 = x8*(s2*x5 + s3*x7)
        x13 = -Y_O3 + h13*s1 + h15*x12 + h17*x11

        r = cb1*h14 + x10
        acc0 += r * r
        r = h14*sb1 + h16 + x13
        acc1 += r * r
        r = x10
        acc2 += r * r
        r = h18 + x13
        acc3 += r * r
        r = X_O3
        acc4 += r * r
        r = Y_O3
        acc5 += r * r
        r = X_O3 + h19*x15
        acc6 += r * r
        r = Y_O3 + h19*x17 + h20 + h21*x16
        acc7 += r * r
        r = X_O3*(L1*s1 + L2*s2) + Y_O3*(-L1*c1 - L2*c2) + c1*h23 + cb1*h24 + cb2*h25 + ddth2*(h22 + h26*x18) + h27*x6 + h28*x19
        acc8 += r * r
        r = cb1*h30 + h21*x15 + m2*(c1*h29 + d2*x9)
        acc9 += r * r
        r = h19*x20 + h30*sb1 - m2*(d2*(x11 - x12) + h5*s1)
        acc10 += r * r
        r = -J2*ddth2 - J3*ddth3 - m2*(ddth2*(h31 + h32*x18) + h33*x6 + h34*x19) - m3*(d3*x20*(L4 + cb3*d3) + h35*(ddth3*(2.0 - 2.0*(cb3*cb3)) + 2.0*sb3*x14))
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


@njit(parallel=True, **_JIT)
def objectives(X, c1_, s1_, omega, g, out):
    """Eq. (51) for a population: ``X`` (n, 16) -> ``out`` (n, 12), parallel over rows.

    A row whose design is not physical or cannot be assembled is all inf.  Below
    ``PARALLEL_MIN_SAMPLES`` design-samples the rows run serially: waking the
    thread pool costs about as much as 25 designs of 201 samples, and far more
    when another process holds the other core.
    """
    n = X.shape[0]
    if n * c1_.shape[0] < PARALLEL_MIN_SAMPLES:
        for k in range(n):
            objective_row(X[k], c1_, s1_, omega, g, out[k])
    else:
        for k in prange(n):
            objective_row(X[k], c1_, s1_, omega, g, out[k])


@njit(**_JIT)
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
    h0 = (L2*L2) - (L3*L3)
    h1 = (0.5)/L3
    h2 = (1.0/(L2))
    h3 = -L1*omega/L2
    h4 = -L1*omega/L3
    h5 = -L1*(omega*omega)
    h6 = (1.0/(L3))
    h7 = J3*L2 + L2*(d3*d3)*m3
    h8 = J2*L3 + L3*(d2*d2)*m2
    h9 = L2*d3*g*m3
    h10 = L3*d2*g*m2
    h11 = L1*L3*d2*m2*(omega*omega)
    h12 = -1.0/(L2*L3)
    h13 = -L1*m2*(omega*omega)
    h14 = -d1*m1*(omega*omega)
    h15 = -d2*m2
    h16 = g*m1 + g*m2
    h17 = d2*m2
    h18 = g*m2
    h19 = -d3*m3
    h20 = g*m3
    h21 = d3*m3
    h22 = J2 + (d2*d2)*m2
    h23 = L1*g*m2
    h24 = d1*g*m1
    h25 = d2*g*m2
    h26 = L1*d2*m2
    h27 = L1*d2*m2*(omega*omega)
    h28 = -L1*d2*m2
    h29 = L1*(omega*omega)
    h30 = d1*m1*(omega*omega)
    h31 = (d2*d2)
    h32 = L1*d2
    h33 = L1*d2*(omega*omega)
    h34 = -L1*d2
    h35 = (0.5)*(d3*d3)

    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        Dx = -L1*c1 + L4
        Dy = -L1*s1
        rho2 = (Dx*Dx) + (Dy*Dy)
        K = h1*(h0 - rho2)
        disc = -(K*K) + rho2
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            out[i:, :] = nan
            kin[i:, :] = nan
            return i
        S = sqrt(disc)
        irho2 = (1.0/(rho2))
        c3 = irho2*(Dx*K - Dy*S)
        s3 = irho2*(Dx*S + Dy*K)
        c2 = h2*(Dx + L3*c3)
        s2 = h2*(Dy + L3*s3)
        x2 = c2*c3 + s2*s3
        cb1 = c1*ca1 - s1*sa1
        sb1 = c1*sa1 + ca1*s1
        cb2 = c2*ca2 - s2*sa2
        sb2 = c2*sa2 + ca2*s2
        x6 = c1*sb2 - cb2*s1
        x18 = c1*cb2 + s1*sb2
        cb3 = c3*ca3 - s3*sa3
        sb3 = c3*sa3 + ca3*s3
        s23 = -c2*s3 + c3*s2
        is23 = (1.0/(s23))
        x8 = h12*is23
        dth2 = h3*is23*(-c1*s3 + c3*s1)
        x3 = (dth2*dth2)
        x4 = L2*x3
        x12 = sb2*x3
        x19 = x3*x6
        dth3 = h4*is23*(-c1*s2 + c2*s1)
        x0 = (dth3*dth3)
        x1 = L3*x0
        x14 = cb3*x0
        x17 = sb3*x0
        ddth2 = h2*is23*(h5*(c1*c3 + s1*s3) + x1 - x2*x4)
        x7 = cb2*h10 + ddth2*h8 + h11*x6
        x9 = cb2*x3 + ddth2*sb2
        x11 = cb2*ddth2
        ddth3 = h6*is23*(h5*(c1*c2 + s1*s2) + x1*x2 - x4)
        x5 = cb3*h9 + ddth3*h7
        x15 = ddth3*sb3 + x14
        x16 = cb3*ddth3
        x20 = x16 - x17
        X_O3 = x8*(c2*x5 + c3*x7)
        x10 = -X_O3 + c1*h13 + h15*x9
        Y_O3 = x8*(s2*x5 + s3*x7)
        x13 = -Y_O3 + h13*s1 + h15*x12 + h17*x11

        out[i, 0] = cb1*h14 + x10
        out[i, 1] = h14*sb1 + h16 + x13
        out[i, 2] = x10
        out[i, 3] = h18 + x13
        out[i, 4] = X_O3
        out[i, 5] = Y_O3
        out[i, 6] = X_O3 + h19*x15
        out[i, 7] = Y_O3 + h19*x17 + h20 + h21*x16
        out[i, 8] = X_O3*(L1*s1 + L2*s2) + Y_O3*(-L1*c1 - L2*c2) + c1*h23 + cb1*h24 + cb2*h25 + ddth2*(h22 + h26*x18) + h27*x6 + h28*x19
        out[i, 9] = cb1*h30 + h21*x15 + m2*(c1*h29 + d2*x9)
        out[i, 10] = h19*x20 + h30*sb1 - m2*(d2*(x11 - x12) + h5*s1)
        out[i, 11] = -J2*ddth2 - J3*ddth3 - m2*(ddth2*(h31 + h32*x18) + h33*x6 + h34*x19) - m3*(d3*x20*(L4 + cb3*d3) + h35*(ddth3*(2.0 - 2.0*(cb3*cb3)) + 2.0*sb3*x14))
        kin[i, 0] = atan2(s2, c2)
        kin[i, 1] = atan2(s3, c3)
        kin[i, 2] = dth2
        kin[i, 3] = dth3
        kin[i, 4] = ddth2
        kin[i, 5] = ddth3
    return -1
