"""``python -m derive [--check] [--out DIR]``: regenerate (or check) generated/."""

import argparse
import sys
import time
from pathlib import Path

from .render import COMMAND, input_hash

ROOT = Path(__file__).resolve().parent.parent


def recorded_hash(out: Path):
    import json

    try:
        return json.loads((out / "manifest.json").read_text())["inputs_sha256"]
    except (OSError, ValueError, KeyError):
        return None


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog=COMMAND, description=__doc__)
    ap.add_argument(
        "--check",
        action="store_true",
        help="exit 1 if generated/ does not match derive/ (fast: compares the recorded input hash); writes nothing",
    )
    ap.add_argument("--full", action="store_true", help="with --check: rerun the whole derivation and compare bytes")
    ap.add_argument("--out", type=Path, default=ROOT / "generated", help="output directory (default: generated/)")
    args = ap.parse_args(argv)

    if args.check and not args.full:
        want, have = input_hash(), recorded_hash(args.out)
        if want != have:
            print(
                f"generated/ is stale: inputs hash {want[:12]}, recorded {str(have)[:12]}; run `{COMMAND}`",
                file=sys.stderr,
            )
            return 1
        print("generated/ is up to date")
        return 0

    from . import DeriveError
    from .render import render_all

    t0 = time.perf_counter()
    try:
        files = render_all()
    except DeriveError as err:
        print(f"{COMMAND}: error: {err}", file=sys.stderr)
        return 1
    if args.check:
        stale = [n for n, text in files.items() if not (args.out / n).is_file() or (args.out / n).read_text() != text]
        if stale:
            print(f"generated/ is stale: {', '.join(stale)} differ; run `{COMMAND}`", file=sys.stderr)
            return 1
        print("generated/ is up to date (full comparison)")
        return 0
    args.out.mkdir(parents=True, exist_ok=True)
    for name, text in files.items():
        path = args.out / name
        tmp = path.with_suffix(path.suffix + ".tmp")
        tmp.write_text(text)
        tmp.replace(path)
    print(f"wrote {len(files)} files to {args.out} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
