"""``fourbar study``: many seeds of each (case, algorithm) at equal budgets, on Dask."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

from ..experiments.study import run_study
from .common import _mechanism_from_args, _output_folder, _refuse_fixed_box, _with_hardware


def _sigterm_as_interrupt(signum, frame):
    raise KeyboardInterrupt


def run(args):
    _output_folder(args.out)
    out = Path(args.out)
    cases = args.cases if args.objectives is None else [tuple(args.objectives)]
    mech = _with_hardware(_mechanism_from_args(args), args, cases)
    _refuse_fixed_box(mech)
    old = signal.signal(signal.SIGTERM, _sigterm_as_interrupt)  # `kill` stops cleanly too
    try:
        run_study(
            out,
            cases=cases,
            algorithms=args.algorithms,
            seeds=args.seeds,
            evaluations=args.evaluations,
            mech=mech,
            balanced=args.balanced,
            archive_cap=args.archive_cap,
            scheduler=args.scheduler,
            workers=args.workers,
            quiet=args.quiet,
            log=sys.stderr,
            reference=args.reference,
            norm=args.norm,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; finished runs are kept in {out}/runs and a rerun resumes", file=sys.stderr)
        return 130
    finally:
        signal.signal(signal.SIGTERM, old)
    print(f"wrote {out / 'report.md'}")
    return 0
