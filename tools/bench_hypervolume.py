"""Benchmark of the 8-9-objective hypervolume: fourbar.experiments.hvapprox against moocore.hv_approx.

    .venv/bin/python tools/bench_hypervolume.py [--fronts STUDY_DIR] [--repeats 5]

For every front, the CPU time (``time.process_time``, median of ``--repeats``) of

* ``moocore``: what ``fourbar.experiments.quality.hypervolume`` did before (moocore's
  non-dominated filter, then ``moocore.hv_approx(method="Rphi-FWE+")``);
* ``fourbar``: ``fourbar.experiments.quality.hypervolume`` now (``fourbar.experiments.hvapprox``, directions
  cached in the process);

at 2^16 directions (the reported value) and 2^13 (the convergence checkpoints), both
in the same run, with their ratio, and whether the two values are the same double
(they must be). Fronts: the Case 1-2 archives of a study folder (``--fronts``, the
``runs/case1|2/*/seed*.json`` results; at most ``--max`` of them), else synthetic
near-spherical fronts of 2000 points in 8 and 9 objectives. Also printed: the time to
generate a set of directions once (the first call of a process).
"""

import argparse
import glob
import statistics
import time
from pathlib import Path

import numpy as np
from _machine import cpu_model  # tools/ is on sys.path when a tool runs


def synthetic(rng, n, m):
    """n points near the positive orthant of a sphere in m objectives, normalised objectives
    between ~0.5 and ~1.1 like the archives' (mostly mutually non-dominated)."""
    v = np.abs(rng.standard_normal((n, m)))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    return 0.5 + 0.6 * v * (1 + 0.05 * rng.random((n, 1)))


def study_fronts(folder, most):
    from fourbar.experiments.results import load_result

    out = []
    for f in sorted(glob.glob(str(Path(folder) / "runs" / "case[12]" / "*" / "seed*.json")))[:most]:
        r = load_result(f)
        names = r["objective_names"]
        F = np.array([[a["objectives"][n] for n in names] for a in r["archive"]], dtype=np.float64)
        out.append((Path(f).relative_to(folder).as_posix(), F / np.array([r["original_objectives"][n] for n in names])))
    return out


def before(F, samples):
    """fourbar.experiments.quality.hypervolume before fourbar.experiments.hvapprox (main c8d3440), m >= 5."""
    import moocore

    r = np.full(F.shape[1], 1.1)
    P = F[np.all(np.isfinite(F), axis=1) & np.all(F < r, axis=1)]
    if len(P) == 0:
        return 0.0
    P = P[moocore.is_nondominated(P, keep_weakly=False)]
    return float(moocore.hv_approx(P, ref=r, nsamples=int(samples), method="Rphi-FWE+"))


def cpu(fn, repeats):
    ts, value = [], None
    for _ in range(repeats):
        t = time.process_time()
        value = fn()
        ts.append(time.process_time() - t)
    return statistics.median(ts), value


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fronts", help="a study folder whose Case 1-2 archives to use")
    ap.add_argument("--max", type=int, default=12, help="at most this many fronts of the folder")
    ap.add_argument("--repeats", type=int, default=5)
    a = ap.parse_args(argv)

    from fourbar.experiments import hvapprox
    from fourbar.experiments.quality import hypervolume

    print(f"# {cpu_model()}")
    for m in (8, 9):
        t = time.perf_counter()
        hvapprox.directions(m, 2**16)
        print(f"directions, {m} objectives, 2^16: generated in {time.perf_counter() - t:.2f} s (once per process)")
    if a.fronts:
        fronts = study_fronts(a.fronts, a.max)
    else:
        rng = np.random.default_rng(1)
        fronts = [(f"synthetic {m} objectives #{k}", synthetic(rng, 2000, m)) for m in (8, 9) for k in range(3)]
    hypervolume(fronts[0][1][:50])  # compile / load the kernels before timing
    print("| front | points | directions | moocore s | fourbar s | ratio | same bits |")
    print("|---|---:|---:|---:|---:|---:|---|")
    ratios = {2**16: [], 2**13: []}
    for name, F in fronts:
        for samples in (2**16, 2**13):
            t0, v0 = cpu(lambda F=F, samples=samples: before(F, samples), a.repeats)
            t1, v1 = cpu(lambda F=F, samples=samples: hypervolume(F, samples=samples), a.repeats)
            ratios[samples].append(t0 / t1)
            print(
                f"| {name} | {len(F)} | 2^{samples.bit_length() - 1} | {t0:.3f} | {t1:.3f} | {t0 / t1:.1f} | "
                f"{'yes' if v0 == v1 else f'NO ({v0!r} vs {v1!r})'} |"
            )
    for samples, r in ratios.items():
        print(
            f"2^{samples.bit_length() - 1} directions: moocore / fourbar CPU time, median over {len(r)} fronts "
            f"{statistics.median(r):.1f} (min {min(r):.1f}, max {max(r):.1f})"
        )


if __name__ == "__main__":
    main()
