"""One optimisation run of a case on a mechanism, and its files.

:func:`run_optimization` runs one (case, algorithm, seed) through
:func:`fourbar.optim.minimize`, keeps the non-dominated archive of the case's
objectives (:mod:`fourbar.experiments.archive`, fed by the driver with every design evaluated),
records convergence, and returns the result as a dict; with ``out`` it writes
``result.json``, ``responses.csv`` and figures (``mechanism.png``: the original and
the optimised linkage side by side), atomically (:func:`write_run`).
``balanced=True`` minimises the largest normalised objective instead (one
objective, rule ``"scalar"``); the archive still keeps the case's objective vectors.
Ctrl-C keeps the best result found so far. See ``docs/study.md``.

The driver is the same for every linkage: what differs (design variables,
responses, kinematic facts, certificate, pictures) comes from the mechanism's
:class:`fourbar.model.LinkageModel` (``mech.model``). A result of another linkage than
:data:`fourbar.registry.DEFAULT` says so in its ``"linkage"`` field (absent: the default).
"""

from __future__ import annotations

import errno
import math
import os
import time
from pathlib import Path
from typing import cast

import numpy as np

from .. import __version__, interrupts, objective_sets, registry
from ..balancing import convex  # noqa: F401  (registers "convex")
from ..balancing.certificate import certificate
from ..balancing.errors import BalancingError
from ..io import UsageError
from ..measures import F_J_MEANING, response_measures, resultant_measures
from ..mechanism import Mechanism
from ..optim import ALGORITHMS, Termination, label, minimize
from ..progress import ProgressBar
from .archive import DEFAULT_CAP, ParetoArchive
from .cases import case_field, case_names, case_problem, case_text
from .identity import bounds_box, g_field, linkage_field, parts_field
from .quality import APPROX_SAMPLES, REFERENCE, IncrementalHypervolume, balanced_ratio, hypervolume, hypervolume_method
from .results import RunResult
from .run_files import write_run

__all__ = [
    "DEFAULT_ITERATIONS",
    "HV_CHECKPOINTS",
    "HV_CHECKPOINT_SAMPLES",
    "termination",
    "run_optimization",
    "run_settings",
    "run_identity",
    "reduction_percent",
]

DEFAULT_ITERATIONS = 500  # the paper's iter_max
#: Generations (fractions of the run) at which the archive's hypervolume is recorded.
HV_CHECKPOINTS = 10
#: Directions of the approximate hypervolume (8-9 objectives) at the checkpoints before
#: the last: 8x cheaper than the final value's APPROX_SAMPLES and within 0.3 % of it on
#: Case 1-2 archives of 1200-2000 members (docs/study.md); the last checkpoint is the
#: reported hypervolume, with all of them.
HV_CHECKPOINT_SAMPLES = 2**13


def _algorithm(name: str):
    try:
        return ALGORITHMS[name]()
    except KeyError:
        raise UsageError(f"unknown algorithm {name!r}; choose {', '.join(ALGORITHMS)}") from None


def default_iterations(algorithm: str) -> int:
    """Generations of a run without a budget: the paper's 500, or the algorithm's own."""
    return getattr(type(_algorithm(algorithm)), "default_iterations", DEFAULT_ITERATIONS)


def termination(algorithm: str, iterations=None, evaluations=None):
    """The run's :class:`fourbar.optim.Termination`, checked against the algorithm's
    initial population before anything runs (a user error, one line, otherwise)."""
    alg = _algorithm(algorithm)
    try:
        term = Termination(iterations=iterations, evaluations=evaluations)
        generations = term.max_generations(alg.initial_evaluations(), alg.evaluations_per_generation())
    except (TypeError, ValueError) as e:  # TypeError: a plugin's evaluations_per_generation() of NaN or 2.5
        raise UsageError(f"{label(algorithm)}: {e}") from None
    if generations == 0 and getattr(type(alg), "needs_a_generation", False):
        # its first evaluation is the original design: with no generation it would return that
        least = alg.initial_evaluations() + alg.evaluations_per_generation()
        budget = f"{evaluations} evaluations leave" if evaluations is not None else f"{iterations} iterations leave"
        raise UsageError(
            f"{label(algorithm)}: {budget} no generation (the original, then "
            f"{alg.evaluations_per_generation()} per start): give at least {least} evaluations or 1 iteration"
        )
    return term


class Convergence:
    """The run's callback: best balanced ratio per generation, hypervolume at checkpoints."""

    def __init__(self, archive: ParetoArchive):
        self.archive = archive
        self.best_ratio = math.inf
        self.evaluations, self.balanced_ratio, self.hypervolume = [], [], []
        self.seconds = 0.0  # spent here, not in the optimiser
        self.not_numbers = 0  # designs proposed with a NaN or infinite variable
        self.final: tuple[int, float] | None = None  # (rows offered to the archive, its hypervolume)
        self._hypervolume = IncrementalHypervolume()  # each checkpoint reuses the previous one's work
        self._checkpoints: tuple[int, frozenset[int]] = (-1, frozenset())  # (G, its checkpoint generations)

    def __call__(self, state):
        t0 = time.perf_counter()
        V = state.outputs.get("objectives", state.F)
        self.not_numbers += int(np.count_nonzero(~np.isfinite(state.X).all(axis=1)))
        if len(V):
            self.best_ratio = min(self.best_ratio, balanced_ratio(V))
        self.evaluations.append(int(state.evaluations))
        self.balanced_ratio.append(self.best_ratio)
        G = max(int(state.max_iterations), 1)
        if self._checkpoints[0] != G:
            self._checkpoints = (G, frozenset(round(G * k / HV_CHECKPOINTS) for k in range(HV_CHECKPOINTS + 1)))
        if state.iteration in self._checkpoints[1]:
            last = state.iteration >= int(state.max_iterations)
            hv = self._hypervolume(self.archive.F, samples=APPROX_SAMPLES if last else HV_CHECKPOINT_SAMPLES)
            self.hypervolume.append({"evaluations": int(state.evaluations), "hypervolume": hv})
            if last:
                self.final = (self.archive.offered, hv)
        self.seconds += time.perf_counter() - t0

    def record(self) -> dict:
        return {"evaluations": self.evaluations, "balanced_ratio": self.balanced_ratio, "hypervolume": self.hypervolume}


def _progress_callback(bar: ProgressBar):
    def show(state):
        if bar.total is None:  # known once the driver has sized the run
            bar.set_total(state.max_iterations)
        worst = state.best_f.max()
        bar.update(1 if state.iteration else 0, f"worst ratio {worst:.4f}" if math.isfinite(worst) else None)

    return show


def run_optimization(
    mech: Mechanism,
    case: int | tuple[str, ...],
    algorithm: str,
    seed: int,
    *,
    iterations=None,
    evaluations=None,
    out=None,
    quiet=True,
    figures=True,
    balanced=False,
    archive_cap=DEFAULT_CAP,
    start=None,
    norm="paper",
) -> RunResult:
    """Run one optimisation and (with ``out``) write its files; return the result (:class:`fourbar.experiments.results.RunResult`).

    ``start`` (16,): a design placed in the initial population instead of the original
    (inside the bounds; the reductions stay against the original).

    The original design is placed in the initial population, so under the paper's
    rule (Algorithm 2) the reported design is the original or better in every
    objective of the case; in the balanced mode it is the design with the smallest
    largest ratio F_j / F_j(original) found, and for NSGA-II the archive's balanced
    member (both at most 1, i.e. no objective worse than the original's).
    """
    started = time.perf_counter()
    model = mech.model
    case_names(case, model)
    if iterations is None and evaluations is None:
        iterations = default_iterations(algorithm)
    term = termination(algorithm, iterations, evaluations)
    if getattr(type(_algorithm(algorithm)), "balanced_only", False) and not balanced:
        raise UsageError(f"{label(algorithm)} minimises the balanced objective only: add --balanced")
    if out is not None:  # fail on an unwritable folder now, not after the run
        _check_writable(Path(out))
    problem = case_problem(mech, case, balanced=balanced, norm=norm)
    x0 = _start_design(problem, mech.original if start is None else start)
    try:
        archive = ParetoArchive(len(problem.objective_names), len(model.design_variables), archive_cap)
    except ValueError as e:
        raise UsageError(f"archive cap: {e}") from None
    convergence = Convergence(archive)
    bar = ProgressBar(
        f"{case_text(problem.case)} {label(algorithm)}{' balanced' if balanced else ''} seed {seed}",
        "gen",
        quiet=quiet,
        leave=False,
    )
    show = _progress_callback(bar)

    def callback(state):
        convergence(state)
        show(state)

    try:
        t0 = time.perf_counter()
        res = minimize(
            problem,
            algorithm,
            term,
            seed=seed,
            x0=x0,
            callback=callback,
            rule="scalar" if balanced else None,
            archive=archive,
        )
        wall = time.perf_counter() - t0  # the whole run's, archive and convergence included
        bookkeeping = res.archive_seconds + convergence.seconds
    except BalancingError as e:  # a solver failure or a box the convex problem cannot hold
        raise UsageError(f"{label(algorithm)}: {e}") from None
    finally:
        bar.close()
    if not res.feasible:  # no design to report, draw or write
        rule = mech.min_transmission_angle
        why = (
            f"turned a whole revolution with the transmission angle in [{rule:g}, {180 - rule:g}] deg"
            if rule is not None
            else "turned a whole revolution"
        )
        found = f"found no design in the bounds that {why}"
        if convergence.not_numbers == res.evaluations:  # a fault of the algorithm, not of the bounds
            found = "proposed no design that could be evaluated: each had a NaN or infinite variable"
        raise UsageError(f"{label(algorithm)} {found} ({res.evaluations} evaluations, seed {seed}); nothing written")
    with interrupts.deferred():  # a Ctrl-C now: the result and its files first, then the interrupt
        result = {
            **run_settings(
                mech, problem, algorithm, seed, {"iterations": iterations, "evaluations": evaluations}, res.rule
            ),
            "start_design": None if start is None else model.as_dict(x0),
            **_outcome(res, problem, mech),
            "evaluations": int(res.evaluations),
            "iterations": int(res.iterations),
            "wall_time_s": wall,
            "archive_time_s": bookkeeping,
            "interrupted": bool(res.interrupted),
            "feasible": bool(res.feasible),
            **_archive_fields(archive, problem, convergence.final),
            "certificate": run_certificate(res, problem, mech),
            "buildability": model.buildability(res.x, mech) if res.feasible else None,
            "convergence": convergence.record(),
            "history": _history(res, problem),
            "archive": _members(archive, problem),
        }
        if out is not None:
            write_run(Path(out), result, mech, figures=figures, started=started)
        else:
            result["run_time_s"] = time.perf_counter() - started
    if res.interrupted:
        raise KeyboardInterrupt  # after the files: the CLI reports and exits 130
    return cast(RunResult, result)


def _check_writable(out: Path) -> None:
    """Fail now, not after the run, on an output folder that cannot be made or written to;
    :func:`write_run` makes it, so a run that fails leaves no empty folder behind."""
    base = out
    while not base.exists() and base.parent != base:
        base = base.parent
    if not base.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, os.strerror(errno.ENOTDIR), str(base))
    if not os.access(base, os.W_OK | os.X_OK):
        raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), str(base))


def _start_design(problem, x) -> np.ndarray:
    """The start design (d,), checked: a real design inside the bounds (one line otherwise)."""
    x = np.asarray(x, dtype=np.float64)
    if x.shape != (problem.d,):
        raise UsageError(f"start design: {x.size} variables, but a {problem.model.name} design has {problem.d}")
    for k, name in enumerate(problem.names):
        if not problem.lower[k] <= x[k] <= problem.upper[k]:
            raise UsageError(
                f"start design: {name} = {x[k]:g} is outside its bounds [{problem.lower[k]:g}, {problem.upper[k]:g}]"
            )
    return problem.check_designs(x)[0]


def run_certificate(res, problem, mech) -> dict | None:
    """How far the reported design is from the best mass distribution at its lengths
    (:meth:`fourbar.LinkageModel.certificate`); None without a feasible design. A box the
    convex problem cannot represent gives ``{"error": reason}`` instead."""
    if not res.feasible:
        return None
    bounds = np.column_stack([problem.lower, problem.upper])
    try:
        if getattr(mech, "hardware", None) is not None:  # counterweights (and a rotor): their exact optimum
            return mech.model.certificate(res.x, problem.indices, problem.scale, bounds, problem.grid, problem.norm)
        if problem.magnitudes or problem.norm != "paper":  # the generic certificate over the layout's rows
            if problem.layout is None:
                return None
            found = certificate(
                problem.layout, problem.all_objectives, res.x, problem.indices, problem.scale, bounds, grid=problem.grid
            )
            return mech.model.certificate_record(found)
        return mech.model.certificate(res.x, problem.indices, problem.scale, bounds, problem.grid)
    except BalancingError as e:
        return {"error": str(e)}


def run_settings(mech: Mechanism, problem, algorithm: str, seed: int, termination_args: dict, rule: str) -> dict:
    """The fields of a result that describe the run asked for (not its outcome)."""
    return {
        "fourbar_version": __version__,
        **linkage_field(mech),
        "case": case_field(problem.case),
        "objective_names": list(problem.objective_names),
        "algorithm": algorithm,
        "balanced": problem.balanced,
        "rule": rule,
        "seed": seed,
        "mechanism": mech.name,
        "bounds": mech.bounds_name,
        "bounds_box": bounds_box(mech),
        "rpm": mech.rpm,
        "min_transmission_angle": mech.min_transmission_angle,
        "termination": dict(termination_args),
        **parts_field(mech),
        **g_field(mech),
        **({"norm": problem.norm} if problem.norm != "paper" else {}),
    }


def run_identity(
    mech: Mechanism,
    case: int | tuple[str, ...],
    algorithm: str,
    seed: int,
    *,
    iterations=None,
    evaluations=None,
    balanced=False,
    start=None,
    norm="paper",
) -> dict:
    """The :data:`IDENTITY` fields a run with these arguments will have (for :func:`same_run`)."""
    if iterations is None and evaluations is None:
        iterations = default_iterations(algorithm)
    model = mech.model
    return {
        "case": case_field(case),
        "objective_names": list(case_names(case, model)),
        "algorithm": algorithm,
        "balanced": bool(balanced),
        "seed": seed,
        "mechanism": mech.name,
        "bounds": mech.bounds_name,
        "bounds_box": bounds_box(mech),
        "rpm": mech.rpm,
        "min_transmission_angle": mech.min_transmission_angle,
        "termination": {"iterations": iterations, "evaluations": evaluations},
        "original_design": model.as_dict(mech.original),
        "start_design": None if start is None else model.as_dict(start),
        "linkage": mech.linkage,
        "parts": [p.to_dict() for p in mech.parts],
        "g": float(mech.g),
        "norm": norm,
    }


def reduction_percent(F, F0, names=None) -> dict:
    """100 (1 - F/F0) per response; (12,) arrays in, dict by name out (None where F0 = 0).

    ``names``: the responses (default the four-bar's :data:`fourbar.RESPONSES`)."""
    names = registry.get(None).responses if names is None else names
    return {n: (100.0 * (1.0 - f / f0) if f0 > 0 else None) for n, f, f0 in zip(names, F, F0)}


def case_reductions(every: dict, names) -> dict:
    """The reductions (percent) of the run's own objectives ``names`` alone, from ``every``
    (:func:`reduction_percent` of all the quantities): what min() of a balanced run means."""
    return {n: every[n] for n in names}


def _outcome(res, problem, mech) -> dict:
    model = mech.model
    # the responses, then the resultant magnitudes when one is an objective (objective_sets)
    names = objective_sets.choices(model) if problem.magnitudes else model.responses
    F0 = problem.original_objectives
    F = problem.all_objectives(res.x, **mech.grid) if res.feasible else np.full(len(names), np.inf)

    def measures(x):
        return response_measures(model.response_series(x, **mech.grid), model.responses, model.units)

    def resultants(x):
        return resultant_measures(model.response_series(x, **mech.grid), model.resultants)

    every = reduction_percent(F, F0, names)
    return {
        "design": model.as_dict(res.x),
        "original_design": model.as_dict(mech.original),
        "objectives": dict(zip(names, map(float, F))),
        "original_objectives": dict(zip(names, map(float, F0))),
        "reduction_percent": every,
        "case_reduction_percent": case_reductions(every, problem.objective_names),
        "kinematics": model.kinematic_facts(res.x),
        "original_kinematics": model.kinematic_facts(mech.original),
        "measures": measures(res.x) if res.feasible else None,
        "original_measures": measures(mech.original),
        "measures_info": F_J_MEANING + "; peak = max |f| over the samples, rms over one revolution",
        "resultants": resultants(res.x) if res.feasible else None,
        "original_resultants": resultants(mech.original),
    }


def _history(res, problem) -> list:
    """Best-so-far per generation on the case's objectives, N or N m."""
    normalised = res.history.outputs.get("objectives", []) if problem.balanced else res.history.f
    if problem.balanced and not len(normalised):  # nothing feasible was ever found
        normalised = np.full((len(res.history.evaluations), len(problem.objective_names)), np.inf)
    return [
        {"evaluations": int(e), **{n: float(v) * s for n, v, s in zip(problem.objective_names, f, problem.scale)}}
        for e, f in zip(res.history.evaluations, normalised)
    ]


def _members(archive, problem) -> list:
    as_dict = problem.model.as_dict
    return [
        {"design": as_dict(x), "objectives": {n: float(v) for n, v in zip(problem.objective_names, f * problem.scale)}}
        for x, f in zip(archive.X, archive.F)
    ]


def _archive_fields(archive, problem, known: tuple[int, float] | None = None) -> dict:
    """The archive's fields of a result; ``known``: (rows offered, hypervolume) of its last checkpoint."""
    ratio = balanced_ratio(archive.F)
    members = len(archive)
    balanced_member = None
    if members:
        k = archive.balanced_index()
        balanced_member = {
            "design": problem.model.as_dict(archive.X[k]),
            "objectives": {n: float(v) for n, v in zip(problem.objective_names, archive.F[k] * problem.scale)},
        }
    if known is not None and known[0] == archive.offered:  # nothing offered since the last checkpoint
        hv = known[1]
    else:
        hv = hypervolume(archive.F) if members else 0.0
    return {
        "hypervolume": hv,
        "hypervolume_info": {
            "reference": REFERENCE,
            "objectives": "F_j / F_j(original design)",
            "method": hypervolume_method(len(problem.objective_names)),
        },
        "balanced_reduction_percent": 100.0 * (1.0 - ratio) if math.isfinite(ratio) else None,
        "balanced_member": balanced_member,
        "archive_info": archive.info(),
    }
