"""Pictures of the slider-crank: designs side by side at one crank angle.

:func:`points` gives the joints and mass centres (m) that :func:`draw` draws; artists
carry gids (``crank rod slider guide C1 C2``) so a picture can be checked by content.
"""
import math

import numpy as np

from .io import atomic_savefig

__all__ = ["points", "draw", "figure"]


def points(x, theta1) -> dict:
    """O1, A, B, C1, C2 (each (2,), m) of design ``x`` (12,) at crank angle ``theta1`` (rad)."""
    L1, L2, e, a1, a2 = (float(v) for v in x[:5])
    d1, d2 = float(x[10]), float(x[11])
    A = L1 * np.array([math.cos(theta1), math.sin(theta1)])
    t2 = math.asin((e - A[1]) / L2)                   # B right of A, on y = e
    B = A + L2 * np.array([math.cos(t2), math.sin(t2)])
    C1 = d1 * np.array([math.cos(theta1 + a1), math.sin(theta1 + a1)])
    C2 = A + d2 * np.array([math.cos(t2 + a2), math.sin(t2 + a2)])
    return {"O1": np.zeros(2), "A": A, "B": B, "C1": C1, "C2": C2}


def draw(ax, x, theta1=0.0, colour="C0") -> dict:
    """Crank, rod, slider block, guide and mass centres on ``ax``; returns :func:`points`."""
    from matplotlib.patches import Rectangle

    p = points(x, theta1)
    L1, L2, e = (float(v) for v in x[:3])
    ax.plot([L2 - L1 - 0.2 * L1, L1 + L2 + 0.2 * L1], [e, e], "k--", lw=1, gid="guide")
    for gid, a, b in (("crank", "O1", "A"), ("rod", "A", "B")):
        ax.plot(*np.column_stack([p[a], p[b]]), "-", color=colour, lw=4, solid_capstyle="round", gid=gid)
    w, h = 0.25 * L1, 0.15 * L1
    ax.add_patch(Rectangle((p["B"][0] - w, e - h), 2 * w, 2 * h, fc="0.8", ec="k", gid="slider"))
    for n in ("C1", "C2"):
        ax.plot(*p[n], "o", mfc="w", mec=colour, ms=7, gid=n)
    ax.plot(0, 0, "k^", ms=10, gid="pivot")
    ax.set_aspect("equal")
    return p


def figure(path, designs, theta1=0.0, title=None) -> list:
    """``designs`` [(label, x)] side by side at one scale; returns each :func:`points`."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(designs), figsize=(5.5 * len(designs), 3.5), squeeze=False)
    reach = max(float(x[0] + x[1]) for _, x in designs)
    drawn = []
    for ax, (label, x), c in zip(axes[0], designs, ("C0", "C1", "C2")):
        drawn.append(draw(ax, np.asarray(x, dtype=float), theta1, c))
        ax.set_xlim(-0.3 * reach, 1.3 * reach)
        ax.set_ylim(-0.45 * reach, 0.45 * reach)
        ax.set_title(f"{label}, theta1 = {math.degrees(theta1):.1f} deg")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path)
    plt.close(fig)
    return drawn
