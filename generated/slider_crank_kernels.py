# GENERATED FILE - do not edit by hand.
# Written by `python -m derive` from derive/ (inputs sha256 53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69).
# Regenerate with `python -m derive`; `python -m derive --check` tells whether it is stale.
"""Numba kernels for the offset slider-crank's kinematics, joint reactions and shaking loads.

Inputs shared by the kernels (SI units):

- ``x``: design vector, shape (12,), order ``L1 L2 e alpha1 alpha2 m1 m2 m3 J1 J2 d1 d2``;
  ``X``: a population of them, shape (n, 12).
- ``c1``, ``s1``: cos and sin of the crank angle at each time sample, shape (m,).
- ``omega``: crank speed (rad/s, constant); ``g``: gravity (m/s^2, along -y).

Response order: ``X_O1 Y_O1 X_A Y_A X_B Y_B N M1 F_shx F_shy M_sh`` (N, N*m).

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
#: The design vector, docs/slider_crank.md, in its order (J_p is J_Cp).
DESIGN_VARIABLES = ('L1', 'L2', 'e', 'alpha1', 'alpha2', 'm1', 'm2', 'm3', 'J1', 'J2', 'd1', 'd2')
#: The 11 responses, in the order of every vector of them.
RESPONSES = ('X_O1', 'Y_O1', 'X_A', 'Y_A', 'X_B', 'Y_B', 'N', 'M1', 'F_shx', 'F_shy', 'M_sh')
#: Design variables that must be positive, and those that must be non-negative
#: (the assumptions of derive/'s SymPy symbols).
POSITIVE_VARIABLES = ('L1', 'L2', 'm1', 'm2', 'm3', 'J1', 'J2')
NONNEGATIVE_VARIABLES = ('d1', 'd2')



@njit(**_JIT)
def physical(x):
    """True when all 12 entries are finite, lengths, masses and inertias are
    positive and the mass-centre distances non-negative."""
    for k in range(12):
        if not isfinite(x[k]):
            return False
    for k in [0, 1, 5, 6, 7, 8, 9]:
        if not x[k] > 0.0:
            return False
    for k in [10, 11]:
        if not x[k] >= 0.0:
            return False
    return True


@njit(**_JIT)
def objective_row(x, c1_, s1_, omega, g, out):
    """Paper's eq. (51) for one design: F_j = sqrt(sum_i f_j(t_i)^2) / (m - 1).

    Writes ``out`` (11,) and returns -1, or fills it with inf and returns the index
    of the first sample where the linkage cannot be assembled (m when the design
    is not physical).
    """
    m = c1_.shape[0]
    if not physical(x):
        for j in range(11):
            out[j] = inf
        return m
    L1 = x[0]
    L2 = x[1]
    e = x[2]
    alpha1 = x[3]
    alpha2 = x[4]
    m1 = x[5]
    m2 = x[6]
    m3 = x[7]
    J1 = x[8]
    J2 = x[9]
    d1 = x[10]
    d2 = x[11]
    ca1 = cos(alpha1)
    sa1 = sin(alpha1)
    ca2 = cos(alpha2)
    sa2 = sin(alpha2)
    h0 = (L2*L2)
    h1 = (1.0/(L2))
    h2 = -L1*omega/L2
    h3 = -L1*omega
    h4 = L1*(omega*omega)
    h5 = -L1*(omega*omega)
    h6 = J2 + (d2*d2)*m2
    h7 = d2*g*m2
    h8 = -L2*m3
    h9 = L1*d2*m2*(omega*omega)
    h10 = -L1*m2*(omega*omega)
    h11 = -d1*m1*(omega*omega)
    h12 = -d2*m2
    h13 = g*m1 + g*m2
    h14 = d2*m2
    h15 = g*m2
    h16 = g*m3
    h17 = L1*g*m2
    h18 = d1*g*m1
    h19 = L1*d2*m2
    h20 = -L1*d2*m2
    h21 = d1*m1*(omega*omega)
    h22 = (d2*d2)
    h23 = L1*d2
    h24 = L1*d2*(omega*omega)
    h25 = -L1*d2
    h26 = e*m3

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
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        h = -L1*s1 + e
        disc = -(h*h) + h0
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            for j in range(11):
                out[j] = inf
            return i
        S = sqrt(disc)
        s2 = h*h1
        c2 = S*h1
        xB = L1*c1 + S
        cb1 = c1*ca1 - s1*sa1
        sb1 = c1*sa1 + ca1*s1
        cb2 = c2*ca2 - s2*sa2
        sb2 = c2*sa2 + ca2*s2
        x4 = c1*sb2 - cb2*s1
        x5 = cb2*h7 + h9*x4
        x11 = c1*cb2 + s1*sb2
        ic2 = (1.0/(c2))
        x2 = h1*ic2
        dth2 = c1*h2*ic2
        x0 = (dth2*dth2)
        x1 = L2*x0
        x9 = sb2*x0
        x12 = x0*x4
        dxB = h3*ic2*(-c1*s2 + c2*s1)
        ddth2 = x2*(h4*s1 + s2*x1)
        x6 = cb2*x0 + ddth2*sb2
        x8 = cb2*ddth2
        ddxB = ic2*(h5*(c1*c2 + s1*s2) - x1)
        x3 = -ddxB*m3
        X_B = x3
        x7 = -X_B + c1*h10 + h12*x6
        Y_B = x2*(ddth2*h6 + ddxB*h8*s2 + x5)
        x10 = -Y_B + h10*s1 + h12*x9 + h14*x8

        r = cb1*h11 + x7
        acc0 += r * r
        r = h11*sb1 + h13 + x10
        acc1 += r * r
        r = x7
        acc2 += r * r
        r = h15 + x10
        acc3 += r * r
        r = X_B
        acc4 += r * r
        r = Y_B
        acc5 += r * r
        r = Y_B + h16
        acc6 += r * r
        r = X_B*(L1*s1 + L2*s2) + Y_B*(-L1*c1 - L2*c2) + c1*h17 + cb1*h18 + ddth2*(h19*x11 + h6) + h20*x12 + x5
        acc7 += r * r
        r = cb1*h21 + m2*(c1*h4 + d2*x6) + x3
        acc8 += r * r
        r = h21*sb1 - m2*(d2*(x8 - x9) + h5*s1)
        acc9 += r * r
        r = -J2*ddth2 + ddxB*h26 - m2*(ddth2*(h22 + h23*x11) + h24*x4 + h25*x12)
        acc10 += r * r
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
    return -1


@njit(parallel=True, **_JIT)
def objectives(X, c1_, s1_, omega, g, out):
    """Eq. (51) for a population: ``X`` (n, 12) -> ``out`` (n, 11), parallel over rows.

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

    Writes ``out`` (m, 11), the responses per sample, and ``kin`` (m, 6): th2 (rad),
    x_B (m), dth2 (rad/s), dx_B (m/s), ddth2 (rad/s^2), ddx_B (m/s^2).  Returns -1, or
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
    e = x[2]
    alpha1 = x[3]
    alpha2 = x[4]
    m1 = x[5]
    m2 = x[6]
    m3 = x[7]
    J1 = x[8]
    J2 = x[9]
    d1 = x[10]
    d2 = x[11]
    ca1 = cos(alpha1)
    sa1 = sin(alpha1)
    ca2 = cos(alpha2)
    sa2 = sin(alpha2)
    h0 = (L2*L2)
    h1 = (1.0/(L2))
    h2 = -L1*omega/L2
    h3 = -L1*omega
    h4 = L1*(omega*omega)
    h5 = -L1*(omega*omega)
    h6 = J2 + (d2*d2)*m2
    h7 = d2*g*m2
    h8 = -L2*m3
    h9 = L1*d2*m2*(omega*omega)
    h10 = -L1*m2*(omega*omega)
    h11 = -d1*m1*(omega*omega)
    h12 = -d2*m2
    h13 = g*m1 + g*m2
    h14 = d2*m2
    h15 = g*m2
    h16 = g*m3
    h17 = L1*g*m2
    h18 = d1*g*m1
    h19 = L1*d2*m2
    h20 = -L1*d2*m2
    h21 = d1*m1*(omega*omega)
    h22 = (d2*d2)
    h23 = L1*d2
    h24 = L1*d2*(omega*omega)
    h25 = -L1*d2
    h26 = e*m3

    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        h = -L1*s1 + e
        disc = -(h*h) + h0
        if not disc > 0.0:  # cannot be assembled at this sample (or NaN input)
            out[i:, :] = nan
            kin[i:, :] = nan
            return i
        S = sqrt(disc)
        s2 = h*h1
        c2 = S*h1
        xB = L1*c1 + S
        cb1 = c1*ca1 - s1*sa1
        sb1 = c1*sa1 + ca1*s1
        cb2 = c2*ca2 - s2*sa2
        sb2 = c2*sa2 + ca2*s2
        x4 = c1*sb2 - cb2*s1
        x5 = cb2*h7 + h9*x4
        x11 = c1*cb2 + s1*sb2
        ic2 = (1.0/(c2))
        x2 = h1*ic2
        dth2 = c1*h2*ic2
        x0 = (dth2*dth2)
        x1 = L2*x0
        x9 = sb2*x0
        x12 = x0*x4
        dxB = h3*ic2*(-c1*s2 + c2*s1)
        ddth2 = x2*(h4*s1 + s2*x1)
        x6 = cb2*x0 + ddth2*sb2
        x8 = cb2*ddth2
        ddxB = ic2*(h5*(c1*c2 + s1*s2) - x1)
        x3 = -ddxB*m3
        X_B = x3
        x7 = -X_B + c1*h10 + h12*x6
        Y_B = x2*(ddth2*h6 + ddxB*h8*s2 + x5)
        x10 = -Y_B + h10*s1 + h12*x9 + h14*x8

        out[i, 0] = cb1*h11 + x7
        out[i, 1] = h11*sb1 + h13 + x10
        out[i, 2] = x7
        out[i, 3] = h15 + x10
        out[i, 4] = X_B
        out[i, 5] = Y_B
        out[i, 6] = Y_B + h16
        out[i, 7] = X_B*(L1*s1 + L2*s2) + Y_B*(-L1*c1 - L2*c2) + c1*h17 + cb1*h18 + ddth2*(h19*x11 + h6) + h20*x12 + x5
        out[i, 8] = cb1*h21 + m2*(c1*h4 + d2*x6) + x3
        out[i, 9] = h21*sb1 - m2*(d2*(x8 - x9) + h5*s1)
        out[i, 10] = -J2*ddth2 + ddxB*h26 - m2*(ddth2*(h22 + h23*x11) + h24*x4 + h25*x12)
        kin[i, 0] = atan2(s2, c2)
        kin[i, 1] = xB
        kin[i, 2] = dth2
        kin[i, 3] = dxB
        kin[i, 4] = ddth2
        kin[i, 5] = ddxB
    return -1
