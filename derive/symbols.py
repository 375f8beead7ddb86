"""The four-bar's symbols, and the crank's that every linkage shares.

Parameters are the 16 design variables of the paper's eq. (50) plus gravity ``g``.
The kinematic state of the three links at one instant is written with plain symbols
(angle, angular velocity, angular acceleration), so that the dynamics can be derived
once and evaluated at any state the loop-closure block provides.  Every linkage's
crank angle th1 enters the kernels through ``c1``, ``s1``, its cos and sin.

Units: m, rad, kg, kg*m^2, m/s^2; rad/s and rad/s^2 for the state rates.
"""

import sympy as sp

L1, L2, L3, L4 = sp.symbols("L1 L2 L3 L4", positive=True)
alpha1, alpha2, alpha3 = sp.symbols("alpha1 alpha2 alpha3", real=True)
m1, m2, m3 = sp.symbols("m1 m2 m3", positive=True)
J1, J2, J3 = sp.symbols("J1 J2 J3", positive=True)
d1, d2, d3 = sp.symbols("d1 d2 d3", nonnegative=True)
g = sp.symbols("g", positive=True)

#: The design vector in the paper's order (eq. 50); ``J_p`` is J_Cp.
DESIGN = (L1, L2, L3, L4, alpha1, alpha2, alpha3, m1, m2, m3, J1, J2, J3, d1, d2, d3)

#: Kinematic state: absolute angles theta_p, their first and second time derivatives.
th1, th2, th3 = sp.symbols("th1 th2 th3", real=True)
dth1, dth2, dth3 = sp.symbols("dth1 dth2 dth3", real=True)
ddth1, ddth2, ddth3 = sp.symbols("ddth1 ddth2 ddth3", real=True)
STATE = (th1, th2, th3, dth1, dth2, dth3, ddth1, ddth2, ddth3)

#: cos and sin of the crank angle th1 of every linkage: the kernels' per-sample inputs.
c1, s1 = sp.symbols("c1 s1", real=True)

#: Names of the 12 responses, in the order of the brief.
RESPONSES = ("X_O1", "Y_O1", "X_O2", "Y_O2", "X_O3", "Y_O3", "X_O4", "Y_O4", "M1", "F_shx", "F_shy", "M_sh")
