"""Balancing over links: the exact convex problems behind ``--algorithm convex``, the
certificate and the counterweights, written once over a linkage's
:class:`~fourbar.balancing.layout.InertialLayout` (its geometry and its links as
inertial blocks), for any linkage that declares one (``model.inertial_layout()``).

The modules, from the bottom: :mod:`~fourbar.balancing.layout` (what a linkage hands
over), :mod:`~fourbar.balancing.errors`, :mod:`~fourbar.balancing.cone_program` (the cached
cone program), :mod:`~fourbar.balancing.jmax` (its reverse-convex bound),
:mod:`~fourbar.balancing.mass_distribution` (the inner problem at fixed geometry),
:mod:`~fourbar.balancing.length_search` (the outer search), :mod:`~fourbar.balancing.certificate`,
:mod:`~fourbar.balancing.exact_front`, :mod:`~fourbar.balancing.convex` (the algorithm) and
:mod:`~fourbar.balancing.counterweights` (parts added to the real links).

Importing this package loads none of them but the layout and the errors: cvxpy, scipy
and moocore are loaded by the modules that use them, when they are used.
"""

from .errors import BalancingError, NoFeasibleMassDistribution, SolverFailure, UnassemblableLengths
from .layout import InertialLayout, InertialLink, MassBox

__all__ = [
    "BalancingError",
    "NoFeasibleMassDistribution",
    "SolverFailure",
    "UnassemblableLengths",
    "InertialLayout",
    "InertialLink",
    "MassBox",
]
