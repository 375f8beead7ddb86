"""``fourbar reproduce``: the paper's Table 3 study on the linkage's benchmark."""

from __future__ import annotations

import sys
import time
from pathlib import Path

from .. import registry
from ..experiments.reproduce import reproduce
from .common import _output_folder, _refuse_options, _with_hardware


def run(args):
    _output_folder(args.out)
    out = Path(args.out)
    t0 = time.perf_counter()
    linkage = args.linkage or registry.DEFAULT
    _refuse_options(args, registry.get(linkage))
    try:
        results = reproduce(
            out,
            args.seed,
            iterations=args.iterations,
            evaluations=args.evaluations,
            quiet=args.quiet,
            min_transmission_angle=args.min_transmission_angle,
            force=args.force,
            linkage=linkage,
            hardware=(lambda mech: _with_hardware(mech, args, [3] if args.counter_rotor else [1, 2, 3]))
            if args.counterweights or args.counter_rotor
            else None,
        )
    except KeyboardInterrupt:
        print(f"fourbar: interrupted; finished runs are kept in {out}/ and a rerun resumes", file=sys.stderr)
        return 130
    print((out / "table3.md").read_text())
    first = results[0][1]
    print(
        f"{first['mechanism']} at {first['rpm']:g} rpm, {len(results)} runs in {out}/; this command took "
        f"{time.perf_counter() - t0:.2f} s (finished runs found there are reused, not run again)"
    )
    return 0
