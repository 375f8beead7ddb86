"""Buildable balancing: counterweights added to the real links, the exact optimum, the parts.

Each link p keeps its own body (its inertial parameters phi0_p of the original design)
and receives a non-negative mass distribution inside a disc of radius R_p about its
base joint (O1, O2, O4) of mass at most M_p. In the moments (dm, du, dv, dI) of the
added mass (kg, kg m, kg m, kg m^2; u, v along and across the link line, I about the
base joint) every such distribution lies in

    IDEAL_p = {0 <= dm <= M_p,  (du^2 + dv^2) / dm <= dI <= R_p^2 dm}

and every point of IDEAL_p is the moment vector of one (the set is the convex hull of
the point masses (1, x, |x|^2), |x| <= R_p, scaled by dm; docs/counterweights.md).
The responses are linear in phi = phi0 + dphi at fixed lengths (:mod:`fourbar.regressor`),
so the best counterweights of a case over these sets are a second-order cone program
with no relaxation: the solver's optimum is the global one (the ideal limit).

The parts: a counterweight is a *pair* of identical solid discs cut from a plate of
density rho and thickness t (areal density sigma = rho t), one on each face of the link,
each on its own arm (a strip of lambda kg/m and width b) from the base joint to the
disc's centre, both arms as long (r). With disc mass dm the pair adds
dm + 2 lambda r, a first moment (dm + lambda r) c with |c| <= r, and
dm r^2 + dm^2 / (4 pi sigma) + 2 lambda r^3 / 3 + lambda b^2 r / 6 (:mod:`.parts`), and fits
when r + max(a, b/2) <= R_p. That set is not convex; :func:`solve_counterweights` finds
the best pairs by a branch and bound over the disc masses and arm lengths
(:mod:`.branch_and_bound`, the relaxation of :mod:`.pair_region`, the gap reported),
``ideal=False``, the default: what you can make; or the optimum over IDEAL (the limit of
any counterweight in the regions).

The modules: :mod:`~fourbar.counterweights.spec` (the ``[counterweights]`` table),
:mod:`~fourbar.counterweights.cone_program` (the exact optimum),
:mod:`~fourbar.counterweights.parts` (the discs and arms), :mod:`~fourbar.counterweights.pair_region`
and :mod:`~fourbar.counterweights.branch_and_bound` (the certified best pairs),
:mod:`~fourbar.counterweights.clearance`, :mod:`~fourbar.counterweights.workshop` (parts.csv,
parts.dxf), :mod:`~fourbar.counterweights.buildable`
(:func:`buildability` of any design) and :mod:`~fourbar.counterweights.run` (the result
dict, its files, the summary and the command).
"""

from .buildable import buildability
from .cone_program import CounterweightResult, solve_counterweights
from .parts import parts_moments, plate_parts
from .run import cli_counterweights, run_counterweights, summary_lines
from .spec import PLATE_THICKNESS, STEEL_DENSITY, CounterweightSpec, counterweight_spec, load_counterweights

__all__ = [
    "CounterweightSpec",
    "CounterweightResult",
    "counterweight_spec",
    "load_counterweights",
    "solve_counterweights",
    "plate_parts",
    "parts_moments",
    "buildability",
    "run_counterweights",
    "summary_lines",
    "cli_counterweights",
    "STEEL_DENSITY",
    "PLATE_THICKNESS",
]
