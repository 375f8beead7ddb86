# GENERATED FILE - do not edit by hand.
# Written by `python -m derive` from derive/ (inputs sha256 53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69).
# Regenerate with `python -m derive`; `python -m derive --check` tells whether it is stale.
"""The paper's objective (eq. 51) for blocks of designs, vectorised across designs.

The statements are those of ``kernels.objective_row`` (same derivation, same
printing), laid out structure-of-arrays: a block of ``BLOCK`` designs keeps its
per-design constants in the columns of a table ``P`` (rows: :data:`DESIGN_ROWS`),
the loop over time samples is the outer loop and the loop over the block's
designs the inner one, so that LLVM turns the inner loop into packed vector
instructions (each lane one design).  That loop has no branch: a sample where a
design cannot be assembled takes ``sqrt`` of 1.0 instead of its negative
discriminant and counts the sample in row ``ROW_BAD``; its row becomes inf at the end.

Every design of every block, padding lanes included, runs the same machine code
(``BLOCK`` is a multiple of every vector width, so the loop has no scalar
remainder), and lanes never mix.  The designs after the last full block (all of
them when there are fewer than ``BLOCK``) go into the narrowest block of
:data:`WIDTHS` that holds them, with the same statements: a lone design costs one
design's work, not a block's.  The narrower blocks compile to narrower vectors
(or scalar code for one design) of the same per-lane operations, IEEE 754's
correctly rounded + - * / and sqrt and the same fused multiply-adds, so a design's
result does not depend on the block it is in, its width, its position there, the
population's size or the number of threads (tests/test_batch.py checks the bits
of every width).  The per-sample function is inlined at Numba's level
(``inline="always"``): called as a function, LLVM does not vectorise the loop.
Compilation options as in ``kernels`` (``contract`` only: a*b + c may become one
fused multiply-add, nothing is reassociated).

Inputs (SI units): ``X`` (n, 16) designs, order
``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3``; ``c1``, ``s1`` (m,) cos and sin of the crank
angle per sample; ``omega`` crank speed (rad/s); ``g`` gravity (m/s^2, along -y).
"""
from math import cos, inf, sin

import numpy as np
from llvmlite import ir
from numba import njit, prange, types
from numba.extending import intrinsic

from .kernels import PARALLEL_MIN_SAMPLES, physical

_JIT = {"cache": True, "error_model": "numpy", "fastmath": {"contract"}}
#: Designs per block: a multiple of 8 doubles (one AVX-512 register, two AVX2 ones).
BLOCK = 8
#: The block widths: the rest of a population after its full blocks goes into the
#: narrowest that holds it.
WIDTHS = (1, 2, 4, 8)
#: The first rows of a block's table ``P`` (shape (ROW_BAD + 1, BLOCK), one column per
#: design): the design variables, then the per-design constants of the derivation;
#: then the sums of squares of the 12 responses (ROW_SUM on), then the
#: count of samples where the design cannot be assembled (ROW_BAD).
DESIGN_ROWS = ('L1', 'L2', 'L3', 'L4', 'alpha1', 'alpha2', 'alpha3', 'm1', 'm2', 'm3', 'J1', 'J2', 'J3', 'd1', 'd2', 'd3', 'ca1', 'sa1', 'ca2', 'sa2', 'ca3', 'sa3', 'h0', 'h1', 'h2', 'h3', 'h4', 'h5', 'h6', 'h7', 'h8', 'h9', 'h10', 'h11', 'h12', 'h13', 'h14', 'h15', 'h16', 'h17', 'h18', 'h19', 'h20', 'h21', 'h22', 'h23', 'h24', 'h25', 'h26', 'h27', 'h28', 'h29', 'h30', 'h31', 'h32', 'h33', 'h34', 'h35')
ROW_SUM = 58
ROW_BAD = ROW_SUM + 12
INPUT_SHA256 = "53a4794fde98a92665f53f08d495f3400e137e52c93f54f0997144afcb0b8f69"


@intrinsic
def _llvm_sqrt(typingctx, x):
    """LLVM's ``llvm.sqrt.f64``: IEEE 754's correctly rounded square root, as libm's.

    Numba's ``math.sqrt`` calls libm's ``sqrt``, which may set errno, so LLVM
    cannot vectorise it; the intrinsic has no side effect and becomes ``vsqrtpd``.
    """
    def codegen(context, builder, signature, args):
        fn = builder.module.declare_intrinsic("llvm.sqrt", [ir.DoubleType()])
        return builder.call(fn, args)
    return types.float64(types.float64), codegen


@intrinsic
def _prefer_wide_vectors(typingctx):
    """Let LLVM vectorise the calling function with 512-bit registers where the CPU has them.

    LLVM's tuning for Intel's AVX-512 server cores prefers 256-bit vectors (the
    ``prefer-256-bit`` feature, against the clock drop of wide instructions); for
    this loop eight lanes run faster than four (``tools/bench_evaluator.py``), and
    the bits are the same at either width.  The function attribute
    ``"prefer-vector-width"="512"`` overrides the tuning for the kernel alone; it
    has no effect on a CPU without AVX-512.  llvmlite checks function attributes
    against a list of keywords that lacks LLVM's string attributes, so it is added
    to the set directly; should that ever fail, the kernel keeps LLVM's default.
    """
    def codegen(context, builder, signature, args):
        try:
            set.add(builder.function.attributes, '"prefer-vector-width"="512"')
        except (AttributeError, TypeError):
            pass
        return context.get_dummy_value()
    return types.none(), codegen


@njit(inline="always", **_JIT)
def sqrt(x):
    """Square root of a float64, IEEE 754 (see :func:`_llvm_sqrt`)."""
    return _llvm_sqrt(x)


@njit(**_JIT)
def design_column(x, omega, g, P, b):
    """The per-design constants of design ``x`` (16,) into column ``b`` of ``P``."""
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
    P[0, b] = L1
    P[1, b] = L2
    P[2, b] = L3
    P[3, b] = L4
    P[4, b] = alpha1
    P[5, b] = alpha2
    P[6, b] = alpha3
    P[7, b] = m1
    P[8, b] = m2
    P[9, b] = m3
    P[10, b] = J1
    P[11, b] = J2
    P[12, b] = J3
    P[13, b] = d1
    P[14, b] = d2
    P[15, b] = d3
    P[16, b] = ca1
    P[17, b] = sa1
    P[18, b] = ca2
    P[19, b] = sa2
    P[20, b] = ca3
    P[21, b] = sa3
    P[22, b] = h0
    P[23, b] = h1
    P[24, b] = h2
    P[25, b] = h3
    P[26, b] = h4
    P[27, b] = h5
    P[28, b] = h6
    P[29, b] = h7
    P[30, b] = h8
    P[31, b] = h9
    P[32, b] = h10
    P[33, b] = h11
    P[34, b] = h12
    P[35, b] = h13
    P[36, b] = h14
    P[37, b] = h15
    P[38, b] = h16
    P[39, b] = h17
    P[40, b] = h18
    P[41, b] = h19
    P[42, b] = h20
    P[43, b] = h21
    P[44, b] = h22
    P[45, b] = h23
    P[46, b] = h24
    P[47, b] = h25
    P[48, b] = h26
    P[49, b] = h27
    P[50, b] = h28
    P[51, b] = h29
    P[52, b] = h30
    P[53, b] = h31
    P[54, b] = h32
    P[55, b] = h33
    P[56, b] = h34
    P[57, b] = h35


@njit(inline="always", **_JIT)
def sample(P, b, c1, s1, omega, g):
    """Design ``b`` of the block at one sample: (assembled, the 12 responses)."""
    L1 = P[0, b]
    L2 = P[1, b]
    L3 = P[2, b]
    L4 = P[3, b]
    alpha1 = P[4, b]
    alpha2 = P[5, b]
    alpha3 = P[6, b]
    m1 = P[7, b]
    m2 = P[8, b]
    m3 = P[9, b]
    J1 = P[10, b]
    J2 = P[11, b]
    J3 = P[12, b]
    d1 = P[13, b]
    d2 = P[14, b]
    d3 = P[15, b]
    ca1 = P[16, b]
    sa1 = P[17, b]
    ca2 = P[18, b]
    sa2 = P[19, b]
    ca3 = P[20, b]
    sa3 = P[21, b]
    h0 = P[22, b]
    h1 = P[23, b]
    h2 = P[24, b]
    h3 = P[25, b]
    h4 = P[26, b]
    h5 = P[27, b]
    h6 = P[28, b]
    h7 = P[29, b]
    h8 = P[30, b]
    h9 = P[31, b]
    h10 = P[32, b]
    h11 = P[33, b]
    h12 = P[34, b]
    h13 = P[35, b]
    h14 = P[36, b]
    h15 = P[37, b]
    h16 = P[38, b]
    h17 = P[39, b]
    h18 = P[40, b]
    h19 = P[41, b]
    h20 = P[42, b]
    h21 = P[43, b]
    h22 = P[44, b]
    h23 = P[45, b]
    h24 = P[46, b]
    h25 = P[47, b]
    h26 = P[48, b]
    h27 = P[49, b]
    h28 = P[50, b]
    h29 = P[51, b]
    h30 = P[52, b]
    h31 = P[53, b]
    h32 = P[54, b]
    h33 = P[55, b]
    h34 = P[56, b]
    h35 = P[57, b]
    Dx = -L1*c1 + L4
    Dy = -L1*s1
    rho2 = (Dx*Dx) + (Dy*Dy)
    K = h1*(h0 - rho2)
    disc = -(K*K) + rho2
    ok = disc > 0.0  # False: cannot be assembled at this sample (or NaN input)
    disc = disc if ok else 1.0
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
    return (ok,
            cb1*h14 + x10,
            h14*sb1 + h16 + x13,
            x10,
            h18 + x13,
            X_O3,
            Y_O3,
            X_O3 + h19*x15,
            Y_O3 + h19*x17 + h20 + h21*x16,
            X_O3*(L1*s1 + L2*s2) + Y_O3*(-L1*c1 - L2*c2) + c1*h23 + cb1*h24 + cb2*h25 + ddth2*(h22 + h26*x18) + h27*x6 + h28*x19,
            cb1*h30 + h21*x15 + m2*(c1*h29 + d2*x9),
            h19*x20 + h30*sb1 - m2*(d2*(x11 - x12) + h5*s1),
            -J2*ddth2 - J3*ddth3 - m2*(ddth2*(h31 + h32*x18) + h33*x6 + h34*x19) - m3*(d3*x20*(L4 + cb3*d3) + h35*(ddth3*(2.0 - 2.0*(cb3*cb3)) + 2.0*sb3*x14)))


@njit(**_JIT)
def objective_block1(X, k0, c1_, s1_, omega, g, out):
    """Eq. (51) for rows ``k0 .. k0 + 1 - 1`` of ``X`` (fewer at the end) into ``out``.

    Lanes past the end of ``X`` and lanes of designs that are not physical compute
    the block's first physical design (finite numbers in every lane) and are
    discarded; a block without a physical design is all inf without a sample.
    """
    m = c1_.shape[0]
    nb = min(1, X.shape[0] - k0)
    first = -1
    for b in range(nb):
        if physical(X[k0 + b]):
            first = b
            break
    if first < 0:
        out[k0:k0 + nb, :] = inf
        return
    # one table for the design columns, the sums and the marks: LLVM then sees that
    # its rows do not overlap (no runtime alias checks, which it refuses for a loop
    # of so few iterations)
    P = np.zeros((ROW_BAD + 1, 1))
    for b in range(1):
        if b < nb and physical(X[k0 + b]):
            design_column(X[k0 + b], omega, g, P, b)
        else:
            design_column(X[k0 + first], omega, g, P, b)
            P[ROW_BAD, b] = 1.0
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        for b in range(1):
            ok, r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11 = sample(P, b, c1, s1, omega, g)
            P[ROW_BAD, b] += 0.0 if ok else 1.0  # a load and a select: no branch
            P[ROW_SUM + 0, b] += r0 * r0
            P[ROW_SUM + 1, b] += r1 * r1
            P[ROW_SUM + 2, b] += r2 * r2
            P[ROW_SUM + 3, b] += r3 * r3
            P[ROW_SUM + 4, b] += r4 * r4
            P[ROW_SUM + 5, b] += r5 * r5
            P[ROW_SUM + 6, b] += r6 * r6
            P[ROW_SUM + 7, b] += r7 * r7
            P[ROW_SUM + 8, b] += r8 * r8
            P[ROW_SUM + 9, b] += r9 * r9
            P[ROW_SUM + 10, b] += r10 * r10
            P[ROW_SUM + 11, b] += r11 * r11
    scale = 1.0 / (m - 1)
    for b in range(nb):
        for j in range(12):
            out[k0 + b, j] = sqrt(P[ROW_SUM + j, b]) * scale if P[ROW_BAD, b] == 0.0 else inf


@njit(**_JIT)
def objective_block2(X, k0, c1_, s1_, omega, g, out):
    """Eq. (51) for rows ``k0 .. k0 + 2 - 1`` of ``X`` (fewer at the end) into ``out``.

    Lanes past the end of ``X`` and lanes of designs that are not physical compute
    the block's first physical design (finite numbers in every lane) and are
    discarded; a block without a physical design is all inf without a sample.
    """
    m = c1_.shape[0]
    nb = min(2, X.shape[0] - k0)
    first = -1
    for b in range(nb):
        if physical(X[k0 + b]):
            first = b
            break
    if first < 0:
        out[k0:k0 + nb, :] = inf
        return
    # one table for the design columns, the sums and the marks: LLVM then sees that
    # its rows do not overlap (no runtime alias checks, which it refuses for a loop
    # of so few iterations)
    P = np.zeros((ROW_BAD + 1, 2))
    for b in range(2):
        if b < nb and physical(X[k0 + b]):
            design_column(X[k0 + b], omega, g, P, b)
        else:
            design_column(X[k0 + first], omega, g, P, b)
            P[ROW_BAD, b] = 1.0
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        for b in range(2):
            ok, r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11 = sample(P, b, c1, s1, omega, g)
            P[ROW_BAD, b] += 0.0 if ok else 1.0  # a load and a select: no branch
            P[ROW_SUM + 0, b] += r0 * r0
            P[ROW_SUM + 1, b] += r1 * r1
            P[ROW_SUM + 2, b] += r2 * r2
            P[ROW_SUM + 3, b] += r3 * r3
            P[ROW_SUM + 4, b] += r4 * r4
            P[ROW_SUM + 5, b] += r5 * r5
            P[ROW_SUM + 6, b] += r6 * r6
            P[ROW_SUM + 7, b] += r7 * r7
            P[ROW_SUM + 8, b] += r8 * r8
            P[ROW_SUM + 9, b] += r9 * r9
            P[ROW_SUM + 10, b] += r10 * r10
            P[ROW_SUM + 11, b] += r11 * r11
    scale = 1.0 / (m - 1)
    for b in range(nb):
        for j in range(12):
            out[k0 + b, j] = sqrt(P[ROW_SUM + j, b]) * scale if P[ROW_BAD, b] == 0.0 else inf


@njit(**_JIT)
def objective_block4(X, k0, c1_, s1_, omega, g, out):
    """Eq. (51) for rows ``k0 .. k0 + 4 - 1`` of ``X`` (fewer at the end) into ``out``.

    Lanes past the end of ``X`` and lanes of designs that are not physical compute
    the block's first physical design (finite numbers in every lane) and are
    discarded; a block without a physical design is all inf without a sample.
    """
    m = c1_.shape[0]
    nb = min(4, X.shape[0] - k0)
    first = -1
    for b in range(nb):
        if physical(X[k0 + b]):
            first = b
            break
    if first < 0:
        out[k0:k0 + nb, :] = inf
        return
    # one table for the design columns, the sums and the marks: LLVM then sees that
    # its rows do not overlap (no runtime alias checks, which it refuses for a loop
    # of so few iterations)
    P = np.zeros((ROW_BAD + 1, 4))
    for b in range(4):
        if b < nb and physical(X[k0 + b]):
            design_column(X[k0 + b], omega, g, P, b)
        else:
            design_column(X[k0 + first], omega, g, P, b)
            P[ROW_BAD, b] = 1.0
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        for b in range(4):
            ok, r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11 = sample(P, b, c1, s1, omega, g)
            P[ROW_BAD, b] += 0.0 if ok else 1.0  # a load and a select: no branch
            P[ROW_SUM + 0, b] += r0 * r0
            P[ROW_SUM + 1, b] += r1 * r1
            P[ROW_SUM + 2, b] += r2 * r2
            P[ROW_SUM + 3, b] += r3 * r3
            P[ROW_SUM + 4, b] += r4 * r4
            P[ROW_SUM + 5, b] += r5 * r5
            P[ROW_SUM + 6, b] += r6 * r6
            P[ROW_SUM + 7, b] += r7 * r7
            P[ROW_SUM + 8, b] += r8 * r8
            P[ROW_SUM + 9, b] += r9 * r9
            P[ROW_SUM + 10, b] += r10 * r10
            P[ROW_SUM + 11, b] += r11 * r11
    scale = 1.0 / (m - 1)
    for b in range(nb):
        for j in range(12):
            out[k0 + b, j] = sqrt(P[ROW_SUM + j, b]) * scale if P[ROW_BAD, b] == 0.0 else inf


@njit(**_JIT)
def objective_block(X, k0, c1_, s1_, omega, g, out):
    """Eq. (51) for rows ``k0 .. k0 + 8 - 1`` of ``X`` (fewer at the end) into ``out``.

    Lanes past the end of ``X`` and lanes of designs that are not physical compute
    the block's first physical design (finite numbers in every lane) and are
    discarded; a block without a physical design is all inf without a sample.
    """
    _prefer_wide_vectors()
    m = c1_.shape[0]
    nb = min(8, X.shape[0] - k0)
    first = -1
    for b in range(nb):
        if physical(X[k0 + b]):
            first = b
            break
    if first < 0:
        out[k0:k0 + nb, :] = inf
        return
    # one table for the design columns, the sums and the marks: LLVM then sees that
    # its rows do not overlap (no runtime alias checks, which it refuses for a loop
    # of so few iterations)
    P = np.zeros((ROW_BAD + 1, 8))
    for b in range(8):
        if b < nb and physical(X[k0 + b]):
            design_column(X[k0 + b], omega, g, P, b)
        else:
            design_column(X[k0 + first], omega, g, P, b)
            P[ROW_BAD, b] = 1.0
    for i in range(m):
        c1 = c1_[i]
        s1 = s1_[i]
        for b in range(8):
            ok, r0, r1, r2, r3, r4, r5, r6, r7, r8, r9, r10, r11 = sample(P, b, c1, s1, omega, g)
            P[ROW_BAD, b] += 0.0 if ok else 1.0  # a load and a select: no branch
            P[ROW_SUM + 0, b] += r0 * r0
            P[ROW_SUM + 1, b] += r1 * r1
            P[ROW_SUM + 2, b] += r2 * r2
            P[ROW_SUM + 3, b] += r3 * r3
            P[ROW_SUM + 4, b] += r4 * r4
            P[ROW_SUM + 5, b] += r5 * r5
            P[ROW_SUM + 6, b] += r6 * r6
            P[ROW_SUM + 7, b] += r7 * r7
            P[ROW_SUM + 8, b] += r8 * r8
            P[ROW_SUM + 9, b] += r9 * r9
            P[ROW_SUM + 10, b] += r10 * r10
            P[ROW_SUM + 11, b] += r11 * r11
    scale = 1.0 / (m - 1)
    for b in range(nb):
        for j in range(12):
            out[k0 + b, j] = sqrt(P[ROW_SUM + j, b]) * scale if P[ROW_BAD, b] == 0.0 else inf


@njit(**_JIT)
def rest_block(X, k0, c1_, s1_, omega, g, out):
    """Rows ``k0 ..`` (fewer than ``BLOCK``) in the narrowest block of :data:`WIDTHS` that holds them."""
    r = X.shape[0] - k0
    if r <= 1:
        objective_block1(X, k0, c1_, s1_, omega, g, out)
    elif r <= 2:
        objective_block2(X, k0, c1_, s1_, omega, g, out)
    elif r <= 4:
        objective_block4(X, k0, c1_, s1_, omega, g, out)
    elif r <= 8:
        objective_block(X, k0, c1_, s1_, omega, g, out)


@njit(parallel=True, **_JIT)
def objectives(X, c1_, s1_, omega, g, out):
    """Eq. (51) for a population: ``X`` (n, 16) -> ``out`` (n, 12), parallel over blocks.

    Full blocks of ``BLOCK`` designs, then the rest in a narrower block
    (:func:`rest_block`).  A row whose design is not physical or cannot be
    assembled at a sample is all inf.  Below ``PARALLEL_MIN_SAMPLES``
    design-samples the blocks run serially (as in ``kernels.objectives``).
    """
    nblocks = (X.shape[0] + BLOCK - 1) // BLOCK
    full = X.shape[0] // BLOCK
    if X.shape[0] * c1_.shape[0] < PARALLEL_MIN_SAMPLES:
        for q in range(nblocks):
            if q < full:
                objective_block(X, q * BLOCK, c1_, s1_, omega, g, out)
            else:
                rest_block(X, q * BLOCK, c1_, s1_, omega, g, out)
    else:
        for q in prange(nblocks):
            if q < full:
                objective_block(X, q * BLOCK, c1_, s1_, omega, g, out)
            else:
                rest_block(X, q * BLOCK, c1_, s1_, omega, g, out)
