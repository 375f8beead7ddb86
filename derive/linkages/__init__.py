"""The linkages ``python -m derive`` derives: one module each, the method written once.

A linkage module states only what differs between mechanisms; the shared steps
(Kane's equations with open-constraint coordinates and undetermined multipliers in
:mod:`derive.kane`, rates from the loop closure in :mod:`derive.kinematics`, kernel
statements in :mod:`derive.codegen`, the regressor form in :mod:`derive.regressor`,
templates in :mod:`derive.render`) read it, for any number of loops: a linkage with
k loops is cut at k joints and has n = 1 + 2k motion coordinates
(:func:`derive.kane.check_linkage` checks that the parts fit).  A module provides:

Symbols and names
    ``NAME`` (file prefix, '' for the four-bar), ``TITLE``, ``DESIGN`` (design
    vector symbols, in order), ``RESPONSES`` (names: the reactions, the driving
    torque, then ``F_shx F_shy M_sh``), ``GEOMETRY`` (the design variables the
    regressor kernels take), ``LENGTHS`` (positive lengths that may divide),
    ``ALPHAS`` (offset angle of each rigid link's mass centre).
Coordinates
    ``POSITIONS``, ``RATES``, ``ACCELERATIONS``: the plain state symbols of the n
    motion coordinates q1..qn (q1 = th1 the crank); ``N_OPEN``: the number of
    open-constraint coordinates s1..s_N_OPEN.
Bodies and loads
    ``MASSES``, ``INERTIAS`` (0 for a point mass), ``ROTATIONS`` (index of the
    motion coordinate that is each body's angle, or None), ``mass_centres(q)``,
    ``loads_I()`` and ``loads_II(q)`` (forces through and torques on each mass
    centre of the cut mechanisms I and II), ``ACTUATORS_I``, ``ACTUATORS_II``
    (the generalized forces along q1..qn: the driver first, then the n - 1
    passive joints), ``CUTS`` (the force pair (X, Y) of each cut joint: 2k = n - 1
    components), ``REACTIONS`` (the reaction responses in order: a multiplier
    index or a cut force symbol).
Closure
    ``TRIG`` (cos/sin of the state angles -> symbols; th1's are
    :data:`derive.symbols.c1`, ``s1``, the kernels' inputs),
    ``position_closed_form()`` (assignments in evaluation order; each square root
    a statement ``S = sqrt(disc)`` of its own, one per dyad, so that the kernels
    test ``disc > 0`` before it), ``POSITION_RECIPROCALS``, ``loop_closure(*q)``
    (the residuals of every loop stacked, two per loop, in functions of time),
    ``DETERMINANTS`` (one per loop, the determinant of its 2x2 rate equations:
    (symbol or None, expr, reciprocal symbol)), ``KIN_OUTPUTS``, ``KIN_DOC``.
Regressor
    ``LINKS``: (m, d, alpha, J) of each rigid link; ``FIXED_MASSES``: masses that
    are not design variables of the balancing (their column is a constant term).
Documents
    ``DESIGN_SOURCE``, ``GEOMETRY_DOC`` (wording of the generated docstrings),
    ``BATCH`` (also an objective kernel vectorised across designs), ``DOC``: the
    equations document's wording, the TeX names of the responses, which mass
    centres it lists, TeX names of the linkage's own state symbols
    (:func:`derive.render.render_equations`, one template for every linkage).
"""

import importlib
import importlib.util
from pathlib import Path

#: The library's registry (src/fourbar/registry.py), the one list of linkages: read by path,
#: since the package it belongs to imports the kernels this derivation writes.
REGISTRY = Path(__file__).resolve().parents[2] / "src" / "fourbar" / "registry.py"
_spec = importlib.util.spec_from_file_location("_fourbar_registry", REGISTRY)
_registry = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_registry)

#: Every linkage by its user-facing name: the module of this package the registry names.
LINKAGES = {name: importlib.import_module(f"{__name__}.{module}") for name, module in _registry.LINKAGES.items()}
