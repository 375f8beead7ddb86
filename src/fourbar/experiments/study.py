"""``fourbar study``: many seeds of every (case, algorithm) at equal budgets, on Dask.

Every (case, algorithm, seed) run is one Dask task (:func:`run_task`); by default
the tasks run on a :class:`distributed.LocalCluster` of this machine (processes,
``workers`` x 1 thread, numba at 1 thread inside each task), or on an existing
cluster given by its scheduler address. The client writes each finished run to
``DIR/runs/case{c}/{algorithm}/seed{NNN}.json`` (its archive and history in
``seed{NNN}.npz`` beside it, :mod:`fourbar.experiments.results`; the worker sends the two
files' bytes, :func:`run_task_files`) as soon as it arrives, atomically,
so the workers need no shared file system and an interrupted (even killed) study
loses only the runs in flight; a rerun of the same command skips the runs already
there. ``DIR/study.json`` holds the settings that every run of the folder shares
(budget, mode, mechanism, archive cap, and the linkage when it is not the four-bar);
a command with other settings is refused. Every linkage runs through the same driver
(a slider-crank study: ``mech`` from ``builtin(linkage="slider-crank")``).
At the end ``DIR/report.md`` and ``DIR/figures/`` are written (:mod:`fourbar.experiments.report`).
See ``docs/study.md``.
"""

from __future__ import annotations

import contextlib
import json
import pickle
import signal
import sys
import tempfile
import time
import uuid
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO, cast

from .. import interrupts, registry
from ..grid import G
from ..io import UsageError, atomic_write_bytes, atomic_write_json
from ..mechanism import Mechanism, builtin
from ..optim import ALGORITHMS, label, register
from ..progress import ProgressBar
from ..threads import set_threads
from .archive import DEFAULT_CAP
from .cases import case_field, case_folder, case_names, case_text
from .identity import bounds_box, g_field, linkage_field, parts_field, same_run
from .results import RunResult, arrays_path, load_result, write_result
from .run import run_optimization, termination

#: The paper's CS budget: 25 nests + 500 generations x 50.
DEFAULT_EVALUATIONS = 25025
DEFAULT_SEEDS = 30
DEFAULT_WORKERS = 2


def run_path(out: Path, case: Any, algorithm: str, seed: int) -> Path:
    """``DIR/runs/case{c}/{algorithm}/seed{NNN}.json`` (``objectives-F_sh-M1/`` for a designer's own objectives)."""
    return Path(out) / "runs" / case_folder(case) / algorithm / f"seed{seed:03d}.json"


def run_task(spec: dict) -> RunResult:
    """One run on a worker: ``spec`` holds the mechanism and the run's settings.

    ``spec["algorithm_class"]``, if given, is the algorithm's class pickled by
    cloudpickle (by value for a user's class, see :func:`algorithm_classes`); it is
    registered under ``spec["algorithm"]`` first, so a worker runs algorithms it has
    never imported. The evaluator runs on
    one thread here: the cluster's workers are the parallelism.
    """
    if spec.get("algorithm_class") is not None:  # a user's algorithm, sent with the task
        cls = pickle.loads(spec["algorithm_class"])
        if ALGORITHMS.get(spec["algorithm"]) is not cls:
            register(cls, spec["algorithm"])
    set_threads(1)
    return run_optimization(
        spec["mechanism"],
        spec["case"],
        spec["algorithm"],
        spec["seed"],
        evaluations=spec["evaluations"],
        balanced=spec["balanced"],
        archive_cap=spec["archive_cap"],
        out=None,
        quiet=True,
        figures=False,
        norm=spec.get("norm", "paper"),
    )


def run_task_files(spec: dict) -> dict[str, bytes]:
    """:func:`run_task`, its result as the bytes of its two files: ``{"npz": ..., "json": ...}``,
    what :func:`write_result` writes for ``seed{NNN}.json`` (archive in float32).

    The worker writes them (into a temporary folder), so the client only stores bytes:
    a result's archive of up to 2000 members as dicts cost the client more to unpickle
    (~80 ms) and convert to arrays again than the worker to write it (docs/study.md)."""
    r = run_task(spec)
    with tempfile.TemporaryDirectory(prefix="fourbar-run-") as tmp:
        path = Path(tmp) / f"seed{spec['seed']:03d}.json"
        write_result(path, cast(dict, r), archive_float32=True)  # half the size (docs/study.md)
        return {"npz": arrays_path(path).read_bytes(), "json": path.read_bytes()}


def write_run_files(path: Path, files: Mapping[str, bytes]) -> None:
    """A run's files from :func:`run_task_files` at ``path`` (its ``.npz`` beside it), each
    atomically, the ``.npz`` first: a JSON on disk always has its arrays."""
    atomic_write_bytes(arrays_path(path), files["npz"])
    atomic_write_bytes(path, files["json"])


def study_settings(mech: Mechanism, evaluations: int, balanced: bool, archive_cap: int, norm: str = "paper") -> dict:
    """The settings every run of a study shares (``study.json``; a study folder with others is refused)."""
    return {
        "evaluations": int(evaluations),
        "balanced": bool(balanced),
        "mechanism": mech.name,
        "bounds": mech.bounds_name,
        "rpm": float(mech.rpm),
        "archive_cap": int(archive_cap),
        "min_transmission_angle": mech.min_transmission_angle,
        # the numbers, not only the file names: an edited mechanism file is another study
        "original_design": mech.model.as_dict(mech.original),
        "bounds_box": bounds_box(mech),
        **linkage_field(mech),
        **parts_field(mech),
        **g_field(mech),
        **({"norm": norm} if norm != "paper" else {}),
    }


def matches(result: Mapping[str, Any], case: int, algorithm: str, seed: int, settings: dict) -> bool:
    """Is ``result`` the finished run (case, algorithm, seed) of a study with ``settings``?"""
    want = {
        "linkage": registry.DEFAULT,
        "parts": [],
        "g": G,
        "norm": "paper",
        **settings,
        "case": case_field(case),
        **({"objective_names": list(case)} if isinstance(case, tuple) else {}),
        "algorithm": algorithm,
        "seed": seed,
        "termination": {"iterations": None, "evaluations": settings["evaluations"]},
    }
    return same_run(result, want, settings["archive_cap"])


def load_run(out: Path, case: int, algorithm: str, seed: int, settings: dict) -> RunResult | None:
    """A finished run of this study from disk, or None (missing, unreadable or other settings)."""
    try:
        r = load_result(run_path(out, case, algorithm, seed), arrays=False)
    except (OSError, ValueError, KeyError):
        return None
    return r if matches(r, case, algorithm, seed, settings) else None


def _check_settings(out: Path, settings: dict) -> None:
    path = out / "study.json"
    if path.exists():
        try:
            old = json.loads(path.read_text())
        except ValueError:
            old = None
        if isinstance(old, dict) and old.get("settings") not in (None, settings):
            diff = ", ".join(
                f"{k} changed" if isinstance(v, dict) else f"{k} {old['settings'].get(k)!r} -> {v!r}"
                for k, v in settings.items()
                if old["settings"].get(k) != v
            )
            raise UsageError(f"{out} holds a study with other settings ({diff}); use another --out")
    atomic_write_json(path, {"settings": settings})


def _client(scheduler: str | None, workers: int) -> tuple[Any, Any]:
    """(client, cluster or None) for an address or a new LocalCluster on 127.0.0.1."""
    import logging

    from dask.distributed import Client, LocalCluster

    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError, ValueError) as e:  # ValueError: a malformed address
            raise UsageError(f"cannot reach the Dask scheduler at {scheduler}: {e}") from None
    import dask

    # the workers' statistical profiler samples every task's stack every 10 ms (~1 % of a
    # study's CPU); nothing of ours reads it
    with dask.config.set({"distributed.worker.profile.enabled": False}):
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address="127.0.0.1:0",
            worker_dashboard_address="127.0.0.1:0",
            silence_logs=logging.CRITICAL,  # a failed run is one line of ours, not Dask's log with its traceback
        )
    return Client(cluster), cluster


def default_reference(algorithms: Sequence[str]) -> str:
    """The algorithm a study's tests compare the others with: H-CS-FA (the paper's) when it
    runs, else the first one listed."""
    return "hcsfa" if "hcsfa" in algorithms else algorithms[0]


def run_study(
    out: str | Path,
    cases: Sequence[Any] = (1, 2, 3),
    algorithms: Sequence[str] = ("fa", "cs", "hcsfa", "nsga2"),
    seeds: int | Sequence[int] = DEFAULT_SEEDS,
    evaluations: int = DEFAULT_EVALUATIONS,
    *,
    mech: Mechanism | None = None,
    balanced: bool = False,
    archive_cap: int = DEFAULT_CAP,
    scheduler: str | None = None,
    workers: int = DEFAULT_WORKERS,
    quiet: bool = True,
    report: bool = True,
    log: TextIO | None = None,
    reference: str | None = None,
    norm: str = "paper",
) -> dict[tuple[int, str, int], RunResult]:
    """Run (or finish) a study and write its report; return {(case, alg, seed): result}
    (each as ``load_result(path, arrays=False)`` reads it: without the archive and history
    tables, which are in the run's ``.npz``).

    ``seeds`` is a number n (seeds 1..n) or a sequence of seeds. Runs already in
    ``out`` with the same settings are not run again. Failed tasks are reported on
    ``log`` and left out; the function then raises :class:`UsageError` after the
    other runs and the report are written. ``reference``: the algorithm the report tests
    against each other one (default :func:`default_reference`). ``norm``: how each
    series becomes one number (:data:`fourbar.objective_sets.NORMS`; every algorithm, convex included).
    """
    out = Path(out)
    mech = mech or builtin("b1")
    cases = [tuple(case_names(c, mech.linkage)) if isinstance(c, (tuple, list)) else c for c in cases]
    for c in cases:
        case_names(c, mech.linkage)
    reference = default_reference(algorithms) if reference is None else reference
    if reference not in algorithms:
        raise UsageError(f"the reference algorithm {reference!r} is not among the study's ({', '.join(algorithms)})")
    seed_list = list(range(1, seeds + 1)) if isinstance(seeds, int) else list(seeds)
    if not seed_list:
        raise UsageError("no seeds")
    for a in algorithms:  # an unknown name or a budget below a population fails here, not in every task
        termination(a, evaluations=evaluations)
    settings = study_settings(mech, evaluations, balanced, archive_cap, norm)
    made = not out.exists()
    out.mkdir(parents=True, exist_ok=True)
    _check_settings(out, settings)

    # seed-major order, so a study stopped early has every algorithm on the first seeds
    grid = [(c, a, s) for s in seed_list for c in cases for a in algorithms]
    results, todo = {}, []
    for key in grid:
        r = load_run(out, *key, settings)
        if r is None:
            todo.append(key)
        else:
            results[key] = r
    failures: list[tuple[tuple[int, str, int], str]] = []
    if log is not None and results:
        print(f"{len(results)} of {len(grid)} runs already in {out}; running {len(todo)}", file=log, flush=True)
    if todo:
        # Ctrl-C (and `kill`) only recorded while Dask runs, and polled: raised inside a
        # client call it leaves tracebacks from Dask's threads
        try:
            with interrupts.deferred(signal.SIGINT, signal.SIGTERM) as stop:
                _run_tasks(
                    out, mech, settings, todo, results, failures, len(grid), scheduler, workers, quiet, log, stop
                )
            if failures and not results:  # nothing to report
                (c, a, s), why = failures[0]
                raise UsageError(
                    f"all {len(failures)} run(s) failed (e.g. {case_text(c)} {a} seed {s}: {why}); no report written"
                )
        except UsageError:  # e.g. no scheduler there: a folder made for nothing is not left behind
            if made and not results:
                (out / "study.json").unlink(missing_ok=True)
                with contextlib.suppress(OSError):
                    out.rmdir()
            raise
    if report:
        from .report import write_report

        write_report(out, [results[k] for k in grid if k in results], settings, reference=reference)
    if failures:
        raise UsageError(
            f"{len(failures)} run(s) failed (e.g. {case_text(failures[0][0][0])} "
            f"{failures[0][0][1]} seed {failures[0][0][2]}: {failures[0][1]}); rerun to retry"
        )
    return results


def algorithm_classes(names: Iterable[str]) -> dict[str, bytes | None]:
    """name -> the registered class pickled for the workers (None for fourbar's own).

    A user's class is pickled by value (``cloudpickle.register_pickle_by_value`` of
    its module), so the workers need not import its module or file. (Dask itself
    would pickle a class in a spec by reference.)
    """
    import cloudpickle

    out: dict[str, bytes | None] = {}
    for a in names:
        cls = ALGORITHMS[a]
        if cls.__module__.startswith("fourbar."):
            out[a] = None  # every worker has it
            continue
        module = sys.modules.get(cls.__module__)
        if module is not None and cls.__module__ != "__main__":
            cloudpickle.register_pickle_by_value(module)
        out[a] = cloudpickle.dumps(cls)
    return out


def _completed(done: Any, futures: dict, stop: interrupts.deferred) -> Iterator[Any]:
    """The futures of ``done`` (a ``dask.distributed.as_completed``) as they finish, while
    ``futures`` (popped by the caller) holds any; every 50 ms a Ctrl-C is polled (``stop``)."""
    while futures:
        stop.check()
        batch = done.next_batch(block=False)
        if not batch:
            time.sleep(0.05)
        yield from batch


def _run_tasks(
    out: Path,
    mech: Mechanism,
    settings: dict,
    todo: list[tuple[int, str, int]],
    results: dict,
    failures: list[tuple[tuple[int, str, int], str]],
    total: int,
    scheduler: str | None,
    workers: int,
    quiet: bool,
    log: TextIO | None,
    stop: interrupts.deferred,
) -> None:
    from dask.distributed import as_completed

    with interrupts.sigint_blocked():  # inherited by the cluster's processes: a terminal's Ctrl-C is left to us
        client, cluster = _client(scheduler, workers)
    bar = ProgressBar("study", "run", total=total, initial=total - len(todo), quiet=quiet)
    futures = {}
    classes = algorithm_classes({a for _, a, _ in todo})
    try:
        stop.check()  # a Ctrl-C while the cluster started: nothing submitted
        for key in todo:
            c, a, s = key
            spec = {
                "mechanism": mech,
                "case": c,
                "algorithm": a,
                "algorithm_class": classes[a],
                "seed": s,
                "evaluations": settings["evaluations"],
                "balanced": settings["balanced"],
                "archive_cap": settings["archive_cap"],
                "norm": settings.get("norm", "paper"),
            }
            tag = f"fourbar-{'bal-' if settings['balanced'] else ''}{case_folder(c)}-{a}-seed{s}"
            futures[client.submit(run_task_files, spec, key=f"{tag}-{uuid.uuid4().hex[:8]}", pure=False)] = key
        for fut in _completed(as_completed(futures), futures, stop):
            key = futures.pop(fut)
            c, a, s = key
            try:
                files = fut.result()
            except Exception as e:  # a failed task: report it, keep the others
                failures.append((key, f"{type(e).__name__}: {e}"))
                if log is not None:
                    print(
                        f"fourbar: run {case_text(c)} {a} seed {s} failed: {type(e).__name__}: {e}",
                        file=log,
                        flush=True,
                    )
                bar.update()
                continue
            path = run_path(out, c, a, s)
            write_run_files(path, files)
            results[key] = load_result(path, arrays=False)  # as a resumed study has it
            bar.update(1, f"{case_text(c)} {label(a)} seed {s}")
    finally:
        bar.close()
        if futures:
            client.cancel(list(futures))
        client.close()
        if cluster is not None:
            cluster.close()
