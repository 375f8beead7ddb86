"""The report of a study: ``DIR/report.md``, ``DIR/summary.csv`` and ``DIR/figures/``.

Per case and algorithm, over the seeds: median and interquartile range of the
archive's hypervolume, of the best balanced reduction (max over the archive of the
smallest reduction of the case's objectives) and of each objective's reduction of
the run's reported design; box plots across seeds; median convergence curves
against evaluations; two-sided Mann-Whitney U tests (scipy.stats) of H-CS-FA against
every other algorithm, with Vargha-Delaney A12 and Holm-adjusted p-values; and a
plain verdict of which method wins where.
"""
from __future__ import annotations

import csv
import io
import math
from pathlib import Path

import numpy as np

from .cases import CASES
from .optim import ALGORITHMS
from .io import atomic_savefig, atomic_write_text

ALPHA = 0.05
ALGORITHM_NAMES = {name: cls.label for name, cls in ALGORITHMS.items()}
REFERENCE_ALGORITHM = "hcsfa"


def _metrics(case):
    """(key, label) of every per-run number compared; larger is better for all."""
    out = [("hypervolume", "hypervolume"), ("balanced", "best balanced reduction %"),
           ("worst", "smallest reduction of the reported design %")]
    out += [(f"red:{n}", f"{n} reduction %") for n in CASES[case]]
    return out


def run_metrics(r) -> dict:
    """The numbers of one result dict that the report compares."""
    red = r["reduction_percent"]
    names = r["objective_names"]
    m = {"hypervolume": r["hypervolume"],
         "balanced": r["balanced_reduction_percent"] if r["balanced_reduction_percent"] is not None else np.nan,
         "worst": min(red[n] if red[n] is not None else -np.inf for n in names)}
    m.update({f"red:{n}": red[n] for n in names})
    return m


def _q(v):
    v = np.asarray(v, dtype=np.float64)
    return np.percentile(v, [25, 50, 75]) if len(v) else np.full(3, np.nan)


def _fmt(x, digits=4):
    if x is None or not np.isfinite(x):
        return "n/a"
    return f"{x:.{digits}g}" if abs(x) < 1e-3 or abs(x) >= 1e5 else f"{x:.{digits}f}".rstrip("0").rstrip(".")


def _mqi(v, digits=4):
    lo, med, hi = _q(v)
    return f"{_fmt(med, digits)} [{_fmt(lo, digits)}, {_fmt(hi, digits)}]"


def _pfmt(p):
    if p is None or not np.isfinite(p):
        return "n/a"
    return f"{p:.2g}" if p >= 1e-4 else f"{p:.1e}"


def mann_whitney(a, b):
    """Two-sided Mann-Whitney U of samples a, b: (p, A12 = P(a > b) + P(a = b)/2)."""
    from scipy.stats import mannwhitneyu

    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    # larger is better: a run without a value (NaN) ranks last instead of vanishing
    a, b = (np.nan_to_num(v, nan=-np.inf, posinf=np.inf, neginf=-np.inf) for v in (a, b))
    if len(a) == 0 or len(b) == 0:
        return float("nan"), float("nan")
    if np.all(a == a[0]) and np.all(b == a[0]):
        return 1.0, 0.5
    res = mannwhitneyu(a, b, alternative="two-sided")
    return float(res.pvalue), float(res.statistic) / (len(a) * len(b))


def holm(pvalues):
    """Holm-Bonferroni adjusted p-values (NaN kept)."""
    p = np.asarray(pvalues, dtype=np.float64)
    out = np.full_like(p, np.nan)
    ok = np.flatnonzero(np.isfinite(p))
    order = ok[np.argsort(p[ok])]
    running = 0.0
    for k, i in enumerate(order):
        running = max(running, min(1.0, (len(order) - k) * p[i]))
        out[i] = running
    return out


def _verdict(p_adj, a12, name):
    if not np.isfinite(p_adj) or p_adj >= ALPHA:
        return "no significant difference"
    return f"H-CS-FA better than {name}" if a12 > 0.5 else f"H-CS-FA worse than {name}"


def _curve(e, v, grid):
    e, v = np.asarray(e, dtype=np.float64), np.asarray(v, dtype=np.float64)
    idx = np.searchsorted(e, grid, side="right") - 1
    out = np.where(idx >= 0, v[np.clip(idx, 0, None)], np.nan)
    return out


def _median_band(curves):
    C = np.array(curves, dtype=np.float64)
    with np.errstate(all="ignore"), _quiet_nan_warnings():
        return np.nanpercentile(C, 25, axis=0), np.nanmedian(C, axis=0), np.nanpercentile(C, 75, axis=0)


class _quiet_nan_warnings:
    def __enter__(self):
        import warnings
        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore", RuntimeWarning)

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def _figures(out: Path, case, algs, by_alg, budget):
    from .plots import _pyplot

    plt = _pyplot()
    figs = {}
    metrics = _metrics(case)
    ncol = 4 if len(metrics) > 6 else len(metrics)
    nrow = math.ceil(len(metrics) / ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 3.0 * nrow), squeeze=False)
    labels = [ALGORITHM_NAMES[a] for a in algs]
    for ax, (key, label) in zip(axes.flat, metrics):
        data = [[m[key] for m in by_alg[a]["metrics"] if m[key] is not None and np.isfinite(m[key])] for a in algs]
        ax.boxplot(data, showfliers=True)
        ax.set_xticks(range(1, len(labels) + 1), labels)
        ax.set_title(label, fontsize=9)
        ax.tick_params(axis="x", labelsize=8, rotation=30)
        ax.grid(alpha=0.3, axis="y")
    for ax in list(axes.flat)[len(metrics):]:
        ax.set_visible(False)
    fig.suptitle(f"Case {case}: across seeds (larger is better)")
    fig.tight_layout()
    path = out / "figures" / f"box_case{case}.png"
    atomic_savefig(fig, path)
    plt.close(fig)
    figs["box"] = path

    grid = np.linspace(0, budget, 201)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(12, 4.2))
    for a in algs:
        runs = by_alg[a]["runs"]
        bal = [_curve(r["convergence"]["evaluations"],
                      [100 * (1 - x) if x is not None else np.nan for x in r["convergence"]["balanced_ratio"]], grid)
               for r in runs]
        hv = [_curve([h["evaluations"] for h in r["convergence"]["hypervolume"]],
                     [h["hypervolume"] for h in r["convergence"]["hypervolume"]], grid) for r in runs]
        for ax, curves in ((a1, hv), (a2, bal)):
            lo, med, hi = _median_band(curves)
            (line,) = ax.plot(grid, med, label=ALGORITHM_NAMES[a])
            ax.fill_between(grid, lo, hi, color=line.get_color(), alpha=0.15)
    a1.set_title("archive hypervolume (median, IQR band)")
    a2.set_title("best balanced reduction % (median, IQR band)")
    for ax in (a1, a2):
        ax.set_xlabel("objective evaluations")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Case {case}: convergence")
    fig.tight_layout()
    path = out / "figures" / f"convergence_case{case}.png"
    atomic_savefig(fig, path)
    plt.close(fig)
    figs["convergence"] = path
    return figs


def write_report(out, results, settings=None, figures=True) -> str:
    """Write ``out/report.md``, ``out/summary.csv`` and figures from a study's results."""
    out = Path(out)
    settings = settings or {}
    cases = sorted({r["case"] for r in results})
    order = list(ALGORITHM_NAMES)
    lines = []
    verdict = []
    overall = {}  # other algorithm -> {"better": [...], "worse": [...], "n": int}
    best_of = {}  # metric label -> [(case, algorithm)]
    summary = io.StringIO()
    w = csv.writer(summary, lineterminator="\n")
    w.writerow(["case", "algorithm", "metric", "runs", "q25", "median", "q75"])
    budget = settings.get("evaluations") or max((r["evaluations"] for r in results), default=1)
    balanced = settings.get("balanced", any(r.get("balanced") for r in results))

    lines += ["# Study: CS, FA, H-CS-FA and NSGA-II at equal budgets", ""]
    seeds = sorted({r["seed"] for r in results})
    lines += [
        f"- Mechanism {settings.get('mechanism', results[0]['mechanism'] if results else '?')}, "
        f"bounds {settings.get('bounds', results[0]['bounds'] if results else '?')}; "
        f"{len(results)} runs, seeds {seeds[0] if seeds else '-'}..{seeds[-1] if seeds else '-'} "
        f"({len(seeds)} seeds); budget {budget} objective evaluations per run (never exceeded; "
        "the evaluations each algorithm actually used are in the tables).",
        f"- Mode: {'**balanced** (each run minimises max_j F_j/F_j(original), one objective)' if balanced else 'multi-objective (the paper rule, Algorithm 2, for CS/FA/H-CS-FA; Pareto ranking for NSGA-II)'}.",
        "- Reported design: CS/FA/H-CS-FA: their best-so-far "
        + ("(the smallest max ratio)" if balanced else "under Algorithm 2 (strict improvement in every objective)")
        + "; NSGA-II: the balanced member of everything it evaluated (smallest largest normalised objective).",
        "- Hypervolume: of each run's non-dominated archive, objectives divided by the original design's, "
        "reference point 1.1 in every objective (points outside contribute nothing); exact in 3 objectives, "
        "moocore's deterministic approximation in 8-9 (docs/study.md).",
        "- Best balanced reduction: max over the archive of the smallest reduction of the case's objectives, "
        "i.e. 100 (1 - min over designs of max_j F_j/F_j(original)).",
        f"- Tests: two-sided Mann-Whitney U (scipy.stats), H-CS-FA against each algorithm; A12 = P(H-CS-FA > other) "
        f"(+ ties/2; 0.5 = no tendency); verdicts at alpha = {ALPHA} on Holm-adjusted p-values (all tests of a case).",
        "- Cells are median [25th percentile, 75th percentile] over the seeds; larger is better everywhere.",
        "",
    ]
    body = []
    for case in cases:
        rs = [r for r in results if r["case"] == case]
        algs = [a for a in order if any(r["algorithm"] == a for r in rs)]
        by_alg = {a: {"runs": [r for r in rs if r["algorithm"] == a]} for a in algs}
        for a in algs:
            by_alg[a]["metrics"] = [run_metrics(r) for r in by_alg[a]["runs"]]
        metrics = _metrics(case)
        names = CASES[case]
        body += [f"## Case {case}: {', '.join(names)}", ""]
        body += ["| algorithm | runs | evaluations | hypervolume | best balanced reduction % | "
                 "smallest reduction of reported design % | archive size | pruned runs | wall time [s] |",
                 "|---|---|---|---|---|---|---|---|---|"]
        for a in algs:
            M, R = by_alg[a]["metrics"], by_alg[a]["runs"]
            evs = sorted({r["evaluations"] for r in R})
            body.append(
                f"| {ALGORITHM_NAMES[a]} | {len(R)} | {', '.join(map(str, evs))} | "
                f"{_mqi([m['hypervolume'] for m in M])} | {_mqi([m['balanced'] for m in M])} | "
                f"{_mqi([m['worst'] for m in M])} | {_fmt(float(np.median([r['archive_info']['size'] for r in R])))} | "
                f"{sum(bool(r['archive_info']['pruned']) for r in R)} | "
                f"{_fmt(float(np.median([r['wall_time_s'] for r in R])), 3)} |")
            for key, _ in metrics:
                lo, med, hi = _q([m[key] for m in M if m[key] is not None])
                w.writerow([case, a, key, len(M), repr(lo), repr(med), repr(hi)])
        body += ["", "Reduction (%) of each objective by the run's reported design:", "",
                 "| algorithm | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
        for a in algs:
            M = by_alg[a]["metrics"]
            body.append(f"| {ALGORITHM_NAMES[a]} | " + " | ".join(_mqi([m[f'red:{n}'] for m in M], 3) for n in names) + " |")
        body.append("")

        # H-CS-FA against each other algorithm
        ref = REFERENCE_ALGORITHM
        others = [a for a in algs if a != ref]
        tests = {}
        if ref in algs and others:
            raw = []
            for key, _ in metrics:
                for o in others:
                    p, a12 = mann_whitney([m[key] for m in by_alg[ref]["metrics"]],
                                          [m[key] for m in by_alg[o]["metrics"]])
                    tests[(key, o)] = [p, a12, None]
                    raw.append((key, o))
            adj = holm([tests[k][0] for k in raw])
            for k, pa in zip(raw, adj):
                tests[k][2] = pa
            body += ["Mann-Whitney U, H-CS-FA against each algorithm (p, Holm-adjusted p, A12):", "",
                     "| metric | " + " | ".join(f"vs {ALGORITHM_NAMES[o]}" for o in others) + " |",
                     "|---|" + "---|" * len(others)]
            for key, label in metrics:
                cells = []
                for o in others:
                    p, a12, pa = tests[(key, o)]
                    v = _verdict(pa, a12, ALGORITHM_NAMES[o])
                    tag = "better" if "better" in v else ("worse" if "worse" in v else "n.s.")
                    cells.append(f"p={_pfmt(p)}, p_Holm={_pfmt(pa)}, A12={_fmt(a12, 2)}: **{tag}**")
                body.append(f"| {label} | " + " | ".join(cells) + " |")
            body.append("")

        if figures:
            figs = _figures(out, case, algs, by_alg, budget)
            body += [f"![box plots, case {case}](figures/{figs['box'].name})", "",
                     f"![convergence, case {case}](figures/{figs['convergence'].name})", ""]

        # plain verdict for the case
        verdict.append(f"**Case {case}** ({', '.join(names)}):")
        for key, label in metrics[:3]:
            meds = {a: _q([m[key] for m in by_alg[a]["metrics"]])[1] for a in algs}
            best = max(algs, key=lambda a: (meds[a] if np.isfinite(meds[a]) else -np.inf))
            best_of.setdefault(label, []).append((case, best))
            if ref in algs:
                for o in others:
                    v = _verdict(tests[(key, o)][2], tests[(key, o)][1], "")
                    d = overall.setdefault(o, {"better": [], "worse": [], "n": 0})
                    d["n"] += 1
                    if "better" in v:
                        d["better"].append(f"case {case} {label}")
                    elif "worse" in v:
                        d["worse"].append(f"case {case} {label}")
            txt = f"- {label}: highest median {ALGORITHM_NAMES[best]} ({_fmt(meds[best])})"
            if ref in algs and others:
                parts = []
                for o in others:
                    p, a12, pa = tests[(key, o)]
                    v = _verdict(pa, a12, ALGORITHM_NAMES[o])
                    parts.append(f"{v.replace('H-CS-FA ', '')} (p_Holm={_pfmt(pa)})" if "than" in v
                                 else f"not distinguishable from {ALGORITHM_NAMES[o]} (p_Holm={_pfmt(pa)})")
                txt += f"; H-CS-FA (median {_fmt(meds[ref])}) is " + ", ".join(parts)
            verdict.append(txt + ".")
        if ref in algs and others:
            objs = [k for k, _ in metrics[3:]]
            wins = {o: sum("better" in _verdict(tests[(k, o)][2], tests[(k, o)][1], "") for k in objs) for o in others}
            losses = {o: sum("worse" in _verdict(tests[(k, o)][2], tests[(k, o)][1], "") for k in objs) for o in others}
            verdict.append("- single objectives of the reported design: H-CS-FA significantly better / worse in "
                           + "; ".join(f"{wins[o]} / {losses[o]} of {len(objs)} against {ALGORITHM_NAMES[o]}"
                                       for o in others) + ".")
        verdict.append("")

    short = []
    for label, pairs in best_of.items():
        winners = {}
        for c, a in pairs:
            winners.setdefault(ALGORITHM_NAMES[a], []).append(str(c))
        short.append(f"- Highest median {label}: " + "; ".join(
            f"{a} in case{'s' if len(cs) > 1 else ''} {', '.join(cs)}" for a, cs in winners.items()) + ".")
    for o, d in overall.items():
        short.append(
            f"- H-CS-FA against {ALGORITHM_NAMES[o]} on these three measures ({d['n']} case x measure comparisons): "
            f"significantly better in {len(d['better'])}{' (' + '; '.join(d['better']) + ')' if d['better'] else ''}, "
            f"significantly worse in {len(d['worse'])}{' (' + '; '.join(d['worse']) + ')' if d['worse'] else ''}, "
            f"no significant difference in {d['n'] - len(d['better']) - len(d['worse'])}.")
    if short:
        short = ["**In short** (hypervolume, best balanced reduction, smallest reduction of the reported design; "
                 f"Holm-adjusted p < {ALPHA}):", ""] + short + [""]
    lines += ["## Verdict", ""] + short + verdict + body
    text = "\n".join(lines).rstrip() + "\n"
    atomic_write_text(out / "report.md", text)
    atomic_write_text(out / "summary.csv", summary.getvalue())
    return text
