"""A numerical regressor of the four-bar: Y(L) with responses(x)[r] == Y[r] @ phi(x).

Independent of the symbolic regressor of ``derive/`` (issue 10, item 1): at fixed
lengths every response is exactly linear in the 12 inertial parameters

    phi = (m1, u1, v1, I1, m2, u2, v2, I2, m3, u3, v3, I3),
    u_p = m_p d_p cos(alpha_p), v_p = m_p d_p sin(alpha_p), I_p = J_p + m_p d_p^2,

with no constant term, so the columns of Y are the responses of 12 designs that
differ from a base design by one unit step in one parameter, minus the base's.
The base (m = 1 kg, u = v = 0, I = 2 kg m^2 on every link) keeps every stepped
design physical (m > 0, J > 0, d >= 0). Length derivatives by central differences.

Shapes: Y (12 responses, samples, 12 parameters); dY (4, 12, samples, 12).
"""

import numpy as np

RESPONSES = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh")
_BASE = np.tile([1.0, 0.0, 0.0, 2.0], 3)
#: Relative step of the central differences in L_k (truncation ~1e-10, rounding ~1e-11).
_STEP = 1e-5


def inertial_parameters(x):
    """phi (12,) of a design x (16,) in the paper's order (SI units)."""
    x = np.asarray(x, dtype=float)
    a, m, J, d = x[4:7], x[7:10], x[10:13], x[13:16]
    phi = np.column_stack([m, m * d * np.cos(a), m * d * np.sin(a), J + m * d * d])
    return phi.ravel()


def design_of(lengths, phi):
    """The 16 design variables of lengths (4,) and inertial parameters phi (12,)."""
    m, u, v, inertia = np.asarray(phi, dtype=float).reshape(3, 4).T
    d = np.hypot(u, v) / m
    return np.concatenate([lengths, np.arctan2(v, u), m, inertia - m * d * d, d])


def _series(x, responses, grid):
    r = responses(x, **grid)
    return np.array([r[name] for name in RESPONSES])


def _kernel_responses():
    """fourbar's generated kernel called directly (8x faster than fourbar.responses)."""
    import fourbar
    from fourbar.generated import kernels
    from fourbar.grid import time_grid

    def responses(x, *, rpm, samples, duration, g):
        _, _, c1, s1, omega = time_grid(float(rpm), samples, float(duration))
        out, kin = np.empty((samples, len(RESPONSES))), np.empty((samples, 6))
        if kernels.responses(np.asarray(x, dtype=float), c1, s1, omega, float(g), out, kin) >= 0:
            raise fourbar.InfeasibleDesign(f"lengths {list(x[:4])} cannot be assembled")
        return dict(zip(RESPONSES, out.T))

    return responses


def regressor(lengths, *, rpm=300.0, samples=201, duration=0.2, g=9.81, derivatives=False, responses=None):
    """Y (12, samples, 12) at ``lengths`` (4,), m; with ``derivatives`` also dY/dL (4, 12, samples, 12).

    ``responses`` is the evaluator (default: fourbar's generated kernel, called
    directly; ``fourbar.responses`` or the Newton-Euler oracle's ``responses`` also
    fit). Raises what it raises for lengths that cannot be assembled.
    """
    if responses is None:
        responses = _kernel_responses()
    grid = {"rpm": rpm, "samples": samples, "duration": duration, "g": g}
    L = np.asarray(lengths, dtype=float)

    def at(L):
        base = _series(design_of(L, _BASE), responses, grid)
        Y = np.empty((len(RESPONSES), samples, 12))
        for k in range(12):
            phi = _BASE.copy()
            phi[k] += 1.0
            Y[:, :, k] = _series(design_of(L, phi), responses, grid) - base
        return Y

    Y = at(L)
    if not derivatives:
        return Y
    dY = np.empty((4,) + Y.shape)
    for k in range(4):
        h = _STEP * L[k]
        e = np.zeros(4)
        e[k] = h
        dY[k] = (at(L + e) - at(L - e)) / (2 * h)
    return Y, dY


def library_or_reference():
    """``fourbar.regressor`` once it exists (the production path), else :func:`regressor`."""
    import fourbar

    return getattr(fourbar, "regressor", None) or regressor


def layout_or_reference():
    """The four-bar's :class:`fourbar.balancing.InertialLayout`, with the regressor of
    :func:`library_or_reference`."""
    import dataclasses

    import fourbar

    layout = fourbar.registry.get("four-bar").inertial_layout()
    return dataclasses.replace(layout, regressor=library_or_reference())
