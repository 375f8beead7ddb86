"""Figures: responses over a revolution (like the paper's Figs. 4-12) and convergence
(like Figs. 13-15).  matplotlib is imported lazily and drawn off-screen."""

import numpy as np

from .io import atomic_savefig


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _finish(plt, fig, path, title=None, unused_axes=()):
    """Hide the unused panels, add the title, lay out, save atomically and free the figure."""
    for ax in unused_axes:
        ax.set_visible(False)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path)
    plt.close(fig)


def responses_figure(path, runs, title=None, *, panels) -> dict:
    """Plot the responses against the crank angle, in 2 x 2 panels.

    Parameters
    ----------
    path : str or Path
        Output image (PNG).
    runs : list of (label, series)
        ``series`` as returned by :func:`fourbar.responses` (or the slider-crank's
        :func:`fourbar.linkages.slider_crank.evaluate.responses`); the first run is drawn dashed when
        several are given (the original design), the others solid.
    panels : sequence of (heading, responses, unit)
        A linkage's :attr:`~fourbar.model.LinkageModel.panels` (at most 4).

    Returns
    -------
    dict
        ``(response, label) -> (theta1 in deg, values in N or N m)``, each (samples,),
        as the plotted lines hold them.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(2, 2, figsize=(12, 8), sharex=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    drawn = {}
    for ax, (heading, names, unit) in zip(axes.flat, panels):
        for k, name in enumerate(names):
            for r, (label, s) in enumerate(runs):
                style = "--" if (len(runs) > 1 and r == 0) else "-"
                (line,) = ax.plot(
                    np.degrees(s["theta1"]),
                    s[name],
                    style,
                    color=colours[k % len(colours)],
                    lw=1.2,
                    label=f"{name} ({label})" if len(runs) > 1 else name,
                )
                drawn[name, label] = (np.array(line.get_xdata()), np.array(line.get_ydata()))
        ax.set_title(heading)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
    for ax in axes[1]:
        ax.set_xlabel("crank angle theta1 [deg]")
    _finish(plt, fig, path, title)
    return drawn


def convergence_figure(path, evaluations, history, names, original=None, title=None):
    """Best objective value per iteration for each objective of a case.

    ``evaluations`` (k,), ``history`` (k, len(names)); ``original`` (len(names),)
    draws the original design's values as horizontal lines.
    """
    plt = _pyplot()
    n = len(names)
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.2 * rows), squeeze=False)
    for j, name in enumerate(names):
        ax = axes.flat[j]
        ax.plot(evaluations, history[:, j], lw=1.4)
        if original is not None:
            ax.axhline(original[j], ls="--", color="grey", lw=1, label="original")
            ax.legend(fontsize=7)
        ax.set_title(name)
        ax.set_xlabel("evaluations")
        ax.set_yscale("log")
        shown = np.asarray(history[:, j], dtype=np.float64)
        if original is not None:
            shown = np.append(shown, original[j])
        shown = shown[np.isfinite(shown) & (shown > 0)]
        if shown.size and shown.max() <= shown.min() * (1 + 1e-12):  # a flat curve: a log axis of zero height
            ax.set_ylim(shown.min() / 2, shown.min() * 2)
        ax.grid(alpha=0.3)
    _finish(plt, fig, path, title, list(axes.flat)[n:])


def box_plots_figure(path, panels, labels, title=None, columns=4):
    """One box plot per panel, one box per label (e.g. the seeds of each algorithm).

    Parameters
    ----------
    path : str or Path
        Output image (PNG).
    panels : list of (heading, samples)
        ``samples`` holds one 1-D array per label (its finite values are drawn).
    labels : list of str
        The boxes' names, in the order of ``samples``.
    columns : int
        Panels per row when there are more than 6 panels.
    """
    plt = _pyplot()
    ncol = columns if len(panels) > 6 else max(len(panels), 1)
    nrow = -(-len(panels) // ncol)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 3.0 * nrow), squeeze=False)
    for ax, (heading, samples) in zip(axes.flat, panels):
        ax.boxplot([np.asarray(s, dtype=np.float64)[np.isfinite(s)] for s in samples], showfliers=True)
        ax.set_xticks(range(1, len(labels) + 1), labels)
        ax.set_title(heading, fontsize=9)
        ax.tick_params(axis="x", labelsize=8, rotation=30)
        ax.grid(alpha=0.3, axis="y")
    _finish(plt, fig, path, title, list(axes.flat)[len(panels) :])


def bands_figure(path, x, panels, xlabel, title=None):
    """Side by side panels of median curves with a shaded band (e.g. the IQR).

    Parameters
    ----------
    path : str or Path
        Output image (PNG).
    x : (k,) array
        Abscissa shared by every curve.
    panels : list of (heading, curves)
        ``curves`` is a list of (label, lower, median, upper), each (k,); NaN is
        not drawn.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(panels), figsize=(6 * len(panels), 4.2), squeeze=False)
    for ax, (heading, curves) in zip(axes.flat, panels):
        for label, lower, median, upper in curves:
            (line,) = ax.plot(x, median, label=label)
            ax.fill_between(x, lower, upper, color=line.get_color(), alpha=0.15)
        ax.set_title(heading)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    _finish(plt, fig, path, title)
