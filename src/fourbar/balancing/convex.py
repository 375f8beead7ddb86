"""The certified method as an algorithm of the driver: ``--algorithm convex``.

Each generation is one start of the outer search over the linkage's geometry (the
four-bar's L1..L4; :func:`fourbar.balancing.length_search.search_lengths`, L-BFGS-B with
the exact envelope gradient), with the globally optimal mass distribution at every
geometry tried (:func:`fourbar.balancing.mass_distribution.solve_mass_distribution`). The first start is the
original design's lengths, later ones are drawn uniformly in the length box by the
run's generator. Every inner solve is one *evaluation*: its optimum (or, for lengths
that cannot be assembled, an infeasible design at those lengths) is evaluated by the
case problem through :meth:`fourbar.optim.Context.evaluate`, so the budget, the
best-so-far, the archive and the history are those of every other algorithm.

The case's transmission-angle rule (``min_transmission_angle``) depends on the
lengths only: lengths that break it count as lengths that cannot be assembled
(:func:`fourbar.balancing.length_search.search_lengths`), so the search backs off them; and
the starts are lengths that meet it: the original's when they do, else (and for every
later start) uniform draws, redrawn until one meets the rule (at most
:data:`START_DRAWS` draws; without a rule the first draw is taken, as before).

It needs the balanced problem of a case (:class:`fourbar.experiments.cases.CaseProblem` with
``balanced=True``): it optimises the largest F_j / F_j(original), over the links and
geometry the case's linkage declares (``model.inertial_layout()``).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..optim import Algorithm, register
from .errors import UnassemblableLengths
from .length_search import SearchOptions, search_lengths

__all__ = ["ConvexSearch", "START_DRAWS"]

#: Most uniform draws for a start that meets the transmission-angle rule.
START_DRAWS = 1000


@register
class ConvexSearch(Algorithm):
    """Outer length search with the exact convex inner problem (see the module doc).

    Parameters
    ----------
    solves_per_start : int
        Inner solves one L-BFGS-B start may use (its budget, also its iteration limit).
    time_limit : float
        Seconds per conic solve.

    Notes
    -----
    Evaluations: 1 for the initial design (the original), then at most
    ``solves_per_start`` per generation: :meth:`evaluations_per_generation` is an upper
    bound, so an evaluation budget is never exceeded and a start that converges early
    leaves the rest of its share unused. Default run: 8 starts.
    """

    name = "convex"
    label = "convex"
    default_iterations = 8
    balanced_only = True
    #: Its initial "population" is the original design alone: a budget below one start
    #: would search nothing, so the run refuses it (fourbar.experiments.run.termination).
    needs_a_generation = True

    def __init__(self, solves_per_start: int = 60, time_limit: float = 10.0):
        if isinstance(solves_per_start, bool) or int(solves_per_start) != solves_per_start or solves_per_start < 1:
            raise ValueError(f"solves_per_start must be an integer >= 1, got {solves_per_start!r}")
        if not time_limit > 0:
            raise ValueError(f"time_limit must be > 0 s, got {time_limit!r}")
        self.solves_per_start = int(solves_per_start)
        self.time_limit = float(time_limit)

    def initial_evaluations(self):
        return 1

    def evaluations_per_generation(self):
        return self.solves_per_start

    def default_rule(self, n_obj):
        return "scalar"

    def setup(self, ctx):
        from ..experiments.cases import CaseProblem

        problem = ctx.problem
        if not (isinstance(problem, CaseProblem) and problem.balanced):
            raise ValueError(
                "the convex search minimises the balanced objective of a case: "
                "give it fourbar.experiments.cases.case_problem(mech, case, balanced=True)"
            )
        U = ctx.initial_population(1)
        return SimpleNamespace(U=U, F=ctx.evaluate(U), original=problem.to_bounds(U)[0])

    @staticmethod
    def _start(ctx, layout, original, bounds, generation):
        """Geometry (k,) to start from: the original's first, then uniform draws, meeting the rule.

        ``original`` (d,) and ``bounds`` (d, 2) of the case's linkage."""
        limit = ctx.problem.min_transmission_angle
        rows = list(layout.geometry)

        def meets(L):
            return limit is None or layout.worst_transmission_angle(L) >= np.radians(limit)

        if generation == 1 and meets(original[rows]):
            return original[rows]
        lower, width = bounds[rows, 0], bounds[rows, 1] - bounds[rows, 0]
        for _ in range(START_DRAWS):
            L = lower + ctx.rng.random(len(rows)) * width
            if meets(L):
                break
        return L

    def step(self, ctx, state, generation):
        problem = ctx.problem
        layout = problem.layout  # its regressor gives every objective's rows, magnitudes included
        bounds = np.column_stack([problem.lower, problem.upper])
        start = self._start(ctx, layout, state.original, bounds, generation)
        options = SearchOptions(
            evaluations=self.solves_per_start,
            restarts=1,
            iterations_per_start=self.solves_per_start,
            time_limit=self.time_limit,
        )
        try:
            found = search_lengths(
                layout,
                problem.indices,
                problem.scale,
                bounds,
                grid=problem.grid,
                options=options,
                original_lengths=start,
                min_transmission_angle=problem.min_transmission_angle,
            )
        except UnassemblableLengths:
            # no geometry tried assembles: L-BFGS-B stopped at its start (zero gradient), one solve
            U = problem.to_unit(layout.with_geometry(state.original, start)[None, :])
            state.U, state.F = U, ctx.evaluate(U)
            return
        designs = iter(found.designs)
        rows = []
        for tried in found.history:  # one row per inner solve, in the order they ran
            if np.isfinite(tried["value"]):
                rows.append(next(designs))
            else:  # geometry that cannot be assembled: an infeasible design there
                rows.append(layout.with_geometry(state.original, tried["lengths"]))
        U = problem.to_unit(np.array(rows))
        state.U, state.F = U, ctx.evaluate(U)
        if found.interrupted:  # the search keeps its best on Ctrl-C; the run must stop too
            raise KeyboardInterrupt
