"""Optimisation runs on a mechanism: the paper's three cases, results on disk.

``optimize`` runs one (case, algorithm, seed) and writes ``result.json``,
``responses.csv`` and figures; ``reproduce`` runs the paper's Table 3 study.
Every file is written atomically; Ctrl-C keeps the best result found so far.

Every run keeps a non-dominated archive of the case's objectives
(:mod:`fourbar.archive`), fed with all designs evaluated in each generation, and
reports it with its hypervolume (:mod:`fourbar.quality`). ``balanced=True``
minimises the largest normalised objective instead (a Chebyshev scalarisation,
one objective, rule ``"scalar"``). ``algorithm="nsga2"`` is pymoo's NSGA-II
(:mod:`fourbar.baselines`). See ``docs/study.md``.
"""
import csv
import io
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from . import __version__
from .archive import DEFAULT_CAP, ParetoArchive
from .design import DESIGN_VARIABLES, RESPONSES, as_dict
from .evaluate import objectives, responses
from .io import UsageError, atomic_write_json, atomic_write_text, write_series_csv
from .mechanism import Mechanism, builtin, load_bounds, load_mechanism, validate

#: The paper's cases (eqs. 51-56): the responses each one minimises.
CASES = {
    1: RESPONSES[:8],
    2: RESPONSES[:9],
    3: ("F_shx", "F_shy", "M_sh"),
}
ALGORITHM_NAMES = {"fa": "FA", "cs": "CS", "hcsfa": "H-CS-FA", "nsga2": "NSGA-II"}
DEFAULT_ITERATIONS = 500  # the paper's iter_max
#: Generations (fractions of the run) at which the archive's hypervolume is recorded.
HV_CHECKPOINTS = 10


def case_problem(mech: Mechanism, case: int):
    """The case's objectives as a :class:`fourbar.optim.Problem`.

    Each objective is F_j / F_j(original), so 1 is the original design and the
    reduction in percent is 100 (1 - value).  Returns (problem, F_original (12,)).
    """
    from .optim import Problem

    names = CASES[case]
    idx = np.array([RESPONSES.index(n) for n in names])
    F0 = objectives(mech.original, **mech.grid)
    if not np.all(F0[idx] > 0):
        raise UsageError(f"{mech.name}: the original design has a zero objective in case {case}; "
                         "nothing to reduce")
    scale = F0[idx]
    grid = mech.grid

    def evaluate(X):
        return objectives(X, **grid)[:, idx] / scale

    return Problem(mech.bounds[:, 0], mech.bounds[:, 1], evaluate, len(names), DESIGN_VARIABLES), F0


class _VectorTap:
    """Evaluator of the balanced problem: max of the case's normalised objectives.

    Keeps the objective vectors of every call until :meth:`take`, so the archive of
    a balanced run is still kept on the case's objectives.
    """

    def __init__(self, vector_evaluate):
        self.vector_evaluate = vector_evaluate
        self._X, self._V = [], []

    def __call__(self, X):
        V = np.asarray(self.vector_evaluate(X), dtype=np.float64)
        self._X.append(np.array(X, dtype=np.float64))
        self._V.append(V)
        with np.errstate(invalid="ignore"):
            return V.max(axis=1)

    def take(self):
        """(X, V) of every call since the last take, stacked."""
        if not self._V:
            return None, None
        X, V = np.vstack(self._X), np.vstack(self._V)
        self._X, self._V = [], []
        return X, V


def balanced_problem(mech: Mechanism, case: int):
    """The balanced mode: minimise max_j F_j / F_j(original) over the case's objectives.

    Returns (problem with one objective, F_original (12,), tap) where ``tap.take()``
    gives the designs and objective vectors evaluated since the last take.
    """
    from .optim import Problem

    vec, F0 = case_problem(mech, case)
    tap = _VectorTap(vec.evaluate)
    return Problem(vec.lower, vec.upper, tap, 1, DESIGN_VARIABLES), F0, tap


class _Tracker:
    """The run's callback: archive, best balanced ratio and hypervolume checkpoints."""

    def __init__(self, n_obj, cap, tap=None):
        self.archive = ParetoArchive(n_obj, len(DESIGN_VARIABLES), cap)
        self.tap = tap
        self.best_ratio = math.inf
        self.conv_e, self.conv_r, self.hv = [], [], []
        self.seconds = 0.0  # spent here (archive, checkpoints), not in the optimiser

    def feed(self, X, V):
        self.archive.add(X, V)
        ok = np.all(np.isfinite(V), axis=1)
        if ok.any():
            self.best_ratio = min(self.best_ratio, float(V[ok].max(axis=1).min()))

    def __call__(self, state):
        t0 = time.perf_counter()
        try:
            self._record(state)
        finally:
            self.seconds += time.perf_counter() - t0

    def _record(self, state):
        from .quality import hypervolume

        if self.tap is None:
            self.feed(state.X, state.F)
        else:
            X, V = self.tap.take()
            if X is None or len(X) != len(state.X) or not np.array_equal(X, state.X):
                raise RuntimeError("balanced run: evaluated designs and recorded vectors disagree")
            self.feed(X, V)
        self.conv_e.append(int(state.evaluations))
        self.conv_r.append(self.best_ratio)
        G = max(int(state.max_iterations), 1)
        marks = {round(G * k / HV_CHECKPOINTS) for k in range(HV_CHECKPOINTS + 1)}
        if state.iteration in marks:
            self.hv.append({"evaluations": int(state.evaluations), "hypervolume": hypervolume(self.archive.F)})

    def finish(self):
        """After the run: designs evaluated after the last completed generation (Ctrl-C)."""
        t0 = time.perf_counter()
        if self.tap is not None:
            X, V = self.tap.take()
            if X is not None:
                self.feed(X, V)
        self.seconds += time.perf_counter() - t0


def reduction_percent(F, F0):
    """100 (1 - F/F0) per response; (12,) arrays in, dict by name out."""
    return {n: (100.0 * (1.0 - f / f0) if f0 > 0 else None) for n, f, f0 in zip(RESPONSES, F, F0)}


class _Progress:
    """tqdm bar over generations, quiet when asked or when stderr is not a terminal."""

    def __init__(self, label, quiet):
        self.bar = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm
            self.bar = tqdm(total=None, desc=label, unit="gen", leave=False, dynamic_ncols=True)

    def __call__(self, state):
        if self.bar is not None:
            if self.bar.total is None:  # known once the driver has sized the run
                self.bar.total = state.max_iterations
            if state.iteration:
                self.bar.update(1)
            if math.isfinite(state.best_f.max()):
                self.bar.set_postfix_str(f"worst ratio {state.best_f.max():.4f}", refresh=False)
        return False

    def close(self):
        if self.bar is not None:
            self.bar.close()


def termination(algorithm: str, iterations=None, evaluations=None):
    """The run's :class:`fourbar.optim.Termination`, checked against the algorithm's
    initial population before anything runs (a user error, one line, otherwise)."""
    from .optim import Termination, get_algorithm

    try:
        term = Termination(iterations=iterations, evaluations=evaluations)
        if algorithm == "nsga2":
            from .baselines import POP_SIZE
            term.max_generations(POP_SIZE, POP_SIZE)
        else:
            alg = get_algorithm(algorithm)
            term.max_generations(alg.initial_evaluations(), alg.evaluations_per_generation())
    except ValueError as e:
        raise UsageError(f"{ALGORITHM_NAMES.get(algorithm, algorithm)}: {e}") from None
    return term


def run_optimization(mech: Mechanism, case: int, algorithm: str, seed: int, *, iterations=None,
                     evaluations=None, out=None, quiet=True, figures=True, balanced=False,
                     archive_cap=DEFAULT_CAP) -> dict:
    """Run one optimisation and (with ``out``) write its files; return the result dict.

    The original design is placed in the initial population, so under the paper's
    rule (Algorithm 2) the reported design is the original or better in every
    objective of the case; in the balanced mode it is the design with the smallest
    largest ratio F_j / F_j(original) found, and for NSGA-II the archive's balanced
    member (both at most 1, i.e. no objective worse than the original's).
    """
    from .optim import Termination, minimize
    from .quality import REFERENCE, balanced_ratio, hypervolume, hypervolume_method

    if case not in CASES:
        raise UsageError(f"unknown case {case!r}; choose 1, 2 or 3")
    if algorithm not in ALGORITHM_NAMES:
        raise UsageError(f"unknown algorithm {algorithm!r}; choose {', '.join(ALGORITHM_NAMES)}")
    if iterations is None and evaluations is None:
        iterations = DEFAULT_ITERATIONS
    term = termination(algorithm, iterations, evaluations)
    if out is not None:  # fail on an unwritable folder now, not after the run
        Path(out).mkdir(parents=True, exist_ok=True)
    names = CASES[case]
    idx = np.array([RESPONSES.index(n) for n in names])
    vec_problem, F0 = case_problem(mech, case)
    scale = F0[idx]
    if balanced:
        problem, _, tap = balanced_problem(mech, case)
    else:
        problem, tap = vec_problem, None
    try:
        tracker = _Tracker(len(names), archive_cap, tap)
    except ValueError as e:
        raise UsageError(f"archive cap: {e}") from None
    label = f"case {case} {ALGORITHM_NAMES[algorithm]}{' balanced' if balanced else ''} seed {seed}"
    progress = _Progress(label, quiet)

    def callback(s):
        tracker(s)
        return progress(s)

    try:
        t0 = time.perf_counter()
        if algorithm == "nsga2":
            from .baselines import minimize_nsga2
            res = minimize_nsga2(problem, term, seed=seed, x0=mech.original, callback=callback)
        else:
            res = minimize(problem, algorithm, term, seed=seed, x0=mech.original, callback=callback,
                           rule="scalar" if balanced else None)
        tracker.finish()
        wall = time.perf_counter() - t0 - tracker.seconds
    finally:
        progress.close()

    F = objectives(res.x, **mech.grid) if res.feasible else np.full(12, np.inf)
    if balanced:  # the history's designs on the case's objectives (reporting only)
        H = np.full((len(res.history.x), len(names)), np.inf)
        ok = np.all(np.isfinite(res.history.x), axis=1)
        if ok.any():
            H[ok] = vec_problem.evaluate(res.history.x[ok])
    else:
        H = res.history.f
    hist = [{"evaluations": int(e), **{n: float(v) * F0[RESPONSES.index(n)] for n, v in zip(names, f)}}
            for e, f in zip(res.history.evaluations, H)]
    arch = tracker.archive
    AX, AV = arch.X, arch.F
    members = [{"design": as_dict(x), "objectives": {n: float(v) for n, v in zip(names, f * scale)}}
               for x, f in zip(AX, AV)]
    bal_ratio = balanced_ratio(AV)
    result = {
        "fourbar_version": __version__,
        "case": case,
        "objective_names": list(names),
        "algorithm": algorithm,
        "balanced": bool(balanced),
        "rule": res.rule,
        "seed": seed,
        "mechanism": mech.name,
        "bounds": mech.bounds_name,
        "bounds_box": {n: [float(lo), float(hi)] for n, (lo, hi) in zip(DESIGN_VARIABLES, mech.bounds)},
        "rpm": mech.rpm,
        "termination": {"iterations": iterations, "evaluations": evaluations},
        "design": as_dict(res.x),
        "original_design": as_dict(mech.original),
        "objectives": dict(zip(RESPONSES, map(float, F))),
        "original_objectives": dict(zip(RESPONSES, map(float, F0))),
        "reduction_percent": reduction_percent(F, F0),
        "evaluations": int(res.evaluations),
        "iterations": int(res.iterations),
        "wall_time_s": wall,
        "archive_time_s": tracker.seconds,
        "interrupted": bool(res.interrupted),
        "feasible": bool(res.feasible),
        "hypervolume": hypervolume(AV) if len(AV) else 0.0,
        "hypervolume_info": {"reference": REFERENCE, "objectives": "F_j / F_j(original design)",
                             "method": hypervolume_method(len(names))},
        "balanced_reduction_percent": 100.0 * (1.0 - bal_ratio) if math.isfinite(bal_ratio) else None,
        "balanced_member": members[arch.balanced_index()] if members else None,
        "archive_info": arch.info(),
        "convergence": {"evaluations": tracker.conv_e, "balanced_ratio": tracker.conv_r,
                        "hypervolume": tracker.hv},
        "history": hist,
        "archive": members,
    }
    if out is not None:
        write_run(Path(out), result, mech, figures=figures)
    if res.interrupted:
        raise KeyboardInterrupt  # after the files: the CLI reports and exits 130
    return result


def write_run(out: Path, result: dict, mech: Mechanism, figures=True):
    """result.json, responses.csv (optimised and original) and figures, atomically."""
    out.mkdir(parents=True, exist_ok=True)
    x = np.array([result["design"][n] for n in DESIGN_VARIABLES])
    s_opt = responses(x, **mech.grid)
    s_orig = responses(mech.original, **mech.grid)
    cols = ["t", "theta1", "theta2", "theta3", *RESPONSES]
    series = {c: s_opt[c] for c in cols}
    series.update({f"original_{c}": s_orig[c] for c in cols[2:]})
    write_series_csv(out / "responses.csv", series, cols + [f"original_{c}" for c in cols[2:]])
    if figures:
        from .plots import convergence_figure, responses_figure
        title = (f"Case {result['case']}, {ALGORITHM_NAMES[result['algorithm']]}"
                 f"{' balanced' if result.get('balanced') else ''}, seed {result['seed']}"
                 f" ({mech.name}, bounds {result['bounds']})")
        responses_figure(out / "responses.png", [("original", s_orig), ("optimised", s_opt)], title=title)
        names = result["objective_names"]
        ev = np.array([h["evaluations"] for h in result["history"]])
        H = np.array([[h[n] for n in names] for h in result["history"]])
        if len(ev) > 1:  # a curve needs two points (not so with --iterations 0)
            convergence_figure(out / "convergence.png", ev, H, names,
                               original=[result["original_objectives"][n] for n in names], title=title)
    atomic_write_json(out / "result.json", result)  # last: its presence marks a finished run


# ---------------------------------------------------------------- reproduce (Table 3)

def reproduce_runs():
    """The paper's Table 3 columns: (folder, case, algorithm, bounds)."""
    runs = [(f"case{c}-{a}", c, a, "b1") for c in (1, 2, 3) for a in ("fa", "cs", "hcsfa")]
    runs.append(("case3-hcsfa-b1-wide", 3, "hcsfa", "b1-wide"))
    return runs


def _load_finished(path: Path, want: dict):
    try:
        r = json.loads((path / "result.json").read_text())
    except (OSError, ValueError):
        return None
    same = all(r.get(k) == v for k, v in want.items())
    return r if same and not r.get("interrupted") else None


def reproduce(out: Path, seed: int, iterations=None, evaluations=None, quiet=True, figures=True):
    """Run the 10 runs of Table 3 (skipping finished ones) and write table3.md/.csv."""
    out.mkdir(parents=True, exist_ok=True)
    results = []
    for folder, case, alg, bounds in reproduce_runs():
        mech = builtin(bounds)
        term = {"iterations": DEFAULT_ITERATIONS if iterations is None and evaluations is None
                else iterations, "evaluations": evaluations}
        done = _load_finished(out / folder, {"case": case, "algorithm": alg, "seed": seed,
                                             "bounds": bounds, "termination": term})
        if done is None:
            if not quiet:
                print(f"running {folder} ...", file=sys.stderr, flush=True)
            done = run_optimization(mech, case, alg, seed, iterations=term["iterations"],
                                    evaluations=evaluations, out=out / folder, quiet=quiet,
                                    figures=figures)
        results.append((folder, done))
    md, table_csv = table3(results)
    atomic_write_text(out / "table3.md", md)
    atomic_write_text(out / "table3.csv", table_csv)
    return results


def table3(results):
    """Percentage reductions, laid out like the paper's Table 3 (rows: the 12 quantities)."""
    head = [f"Case {r['case']} {ALGORITHM_NAMES[r['algorithm']]}" + (" (wide)" if r["bounds"] == "b1-wide" else "")
            for _, r in results]
    lines = ["# Percentage decrease relative to the original design (B1)", "",
             "Bold: the quantities the run's case minimises. Runs by `fourbar reproduce`.", "",
             "| quantity | " + " | ".join(head) + " |",
             "|---|" + "---|" * len(results)]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["quantity", *[f"{f}" for f, _ in results]])
    for name in RESPONSES:
        cells, row = [], [name]
        for _, r in results:
            v = r["reduction_percent"][name]
            txt = "n/a" if v is None else f"{v:.3f}"
            cells.append(f"**{txt}**" if name in r["objective_names"] else txt)
            row.append("" if v is None else repr(v))
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
        w.writerow(row)
    lines.append("| evaluations | " + " | ".join(str(r["evaluations"]) for _, r in results) + " |")
    lines.append("| wall time [s] | " + " | ".join(f"{r['wall_time_s']:.2f}" for _, r in results) + " |")
    w.writerow(["evaluations", *[r["evaluations"] for _, r in results]])
    return "\n".join(lines) + "\n", buf.getvalue()


# ---------------------------------------------------------------- CLI glue

def _mechanism_from_args(args) -> Mechanism:
    if args.mechanism:
        mech = load_mechanism(args.mechanism)
        if args.bounds:
            box, name = load_bounds(args.bounds)
            mech = Mechanism(mech.name, mech.original, box, name, mech.rpm)
            validate(mech)
        return mech
    return builtin(args.bounds or "b1")


def cmd_optimize(args):
    mech = _mechanism_from_args(args)
    out = Path(args.out)
    try:
        r = run_optimization(mech, args.case, args.algorithm, args.seed, iterations=args.iterations,
                             evaluations=args.evaluations, out=out, quiet=args.quiet,
                             balanced=args.balanced, archive_cap=args.archive_cap)
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; best result so far written to {out / 'result.json'}", file=sys.stderr)
        return 130
    mode = ", balanced (min max F_j/F_j0)" if r["balanced"] else ""
    print(f"case {r['case']}, {ALGORITHM_NAMES[r['algorithm']]}{mode}, seed {r['seed']}: "
          f"{r['evaluations']} evaluations in {r['wall_time_s']:.2f} s")
    print(f"{'response':8s} {'original':>12s} {'optimised':>12s} {'reduction %':>12s}")
    for n in RESPONSES:
        mark = "*" if n in r["objective_names"] else " "
        red = r["reduction_percent"][n]
        print(f"{n:8s} {r['original_objectives'][n]:12.6g} {r['objectives'][n]:12.6g} "
              f"{'n/a' if red is None else f'{red:12.3f}'}{mark}")
    a = r["archive_info"]
    worst = min(r["reduction_percent"][n] for n in r["objective_names"])
    print(f"(* minimised in case {r['case']}) smallest reduction of the design: {worst:.3f} %")
    print(f"archive: {a['size']} non-dominated designs{' (pruned to the cap)' if a['pruned'] else ''}, "
          f"hypervolume {r['hypervolume']:.6g} (ref 1.1), "
          f"best balanced reduction {r['balanced_reduction_percent']:.3f} %")
    print(f"results in {out}/")
    return 0


def cmd_reproduce(args):
    out = Path(args.out)
    try:
        reproduce(out, args.seed, iterations=args.iterations, evaluations=args.evaluations,
                  quiet=args.quiet)
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; finished runs are kept in {out}/ and a rerun resumes", file=sys.stderr)
        return 130
    print((out / "table3.md").read_text())
    return 0


def positive_int(text):
    import argparse
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"invalid int value: {text!r}") from None
    if v < 1:
        raise argparse.ArgumentTypeError(f"must be a positive integer, got {text!r}")
    return v


def add_commands(sub, positive_float):
    def budget(p):
        g = p.add_mutually_exclusive_group()
        g.add_argument("--iterations", type=int, help=f"generations (default {DEFAULT_ITERATIONS}, the paper's)")
        g.add_argument("--evaluations", type=int, help="budget of objective evaluations instead")

    o = sub.add_parser("optimize", help="minimise the objectives of one case")
    o.add_argument("--case", type=int, choices=sorted(CASES), required=True)
    o.add_argument("--algorithm", choices=list(ALGORITHM_NAMES), default="hcsfa",
                   help="fa | cs | hcsfa (default) | nsga2 (pymoo's NSGA-II)")
    o.add_argument("--seed", type=int, default=1)
    budget(o)
    o.add_argument("--balanced", action="store_true",
                   help="minimise the largest F_j/F_j(original) of the case (one objective)")
    o.add_argument("--archive-cap", type=positive_int, default=DEFAULT_CAP, metavar="N",
                   help=f"most non-dominated designs kept (default {DEFAULT_CAP})")
    o.add_argument("--bounds", help="b1 | b1-wide | FILE.toml with a [bounds] table (default b1)")
    o.add_argument("--mechanism", metavar="FILE.toml", help="your own mechanism: [design], [bounds], [motion]")
    o.add_argument("--out", required=True, metavar="DIR")
    o.add_argument("--quiet", action="store_true", help="no progress bar")
    o.set_defaults(func=cmd_optimize)

    r = sub.add_parser("reproduce", help="the paper's Table 3 study on B1 (10 runs)")
    r.add_argument("--seed", type=int, default=1)
    budget(r)
    r.add_argument("--out", required=True, metavar="DIR")
    r.add_argument("--quiet", action="store_true")
    r.set_defaults(func=cmd_reproduce)
