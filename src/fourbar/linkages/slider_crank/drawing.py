"""Pictures of the slider-crank: designs side by side at one crank angle, and an
animated revolution with the shaking force drawn at O1.

:func:`points` gives the joints and mass centres (m) that :func:`draw` draws; artists
carry gids (``crank rod slider guide axis offset joints pivot arm1 arm2 C1 C2``) so a
picture can be checked by content.  The animation's machinery (arrow, titles, frames,
writing) is the four-bar's, :mod:`fourbar.animation`.
"""

import math

import numpy as np

from ... import animation
from ...grid import G, TimeGrid
from ...io import atomic_savefig
from . import evaluate as sc

__all__ = ["points", "draw", "figure", "animate_revolution"]

_BARS = (("crank", "O1", "A"), ("rod", "A", "B"))
_ARMS = (("arm1", "O1", "C1"), ("arm2", "A", "C2"))
_POINTS = ("O1", "A", "B", "C1", "C2")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def points(x, theta1) -> dict:
    """O1, A, B, C1, C2 (each (2,), m) of design ``x`` (12,) at crank angle ``theta1`` (rad)."""
    L1, L2, e, a1, a2 = (float(v) for v in x[:5])
    d1, d2 = float(x[10]), float(x[11])
    A = L1 * np.array([math.cos(theta1), math.sin(theta1)])
    t2 = math.asin((e - A[1]) / L2)  # B right of A, on y = e
    B = A + L2 * np.array([math.cos(t2), math.sin(t2)])
    C1 = d1 * np.array([math.cos(theta1 + a1), math.sin(theta1 + a1)])
    C2 = A + d2 * np.array([math.cos(t2 + a2), math.sin(t2 + a2)])
    return {"O1": np.zeros(2), "A": A, "B": B, "C1": C1, "C2": C2}


def _block(x):
    """Half width and half height of the slider block, m (a size that reads, not a design value)."""
    return 0.25 * float(x[0]), 0.15 * float(x[0])


def _guide(x):
    """The guide's x span: the slider's stroke (B from L2 - L1 to L1 + L2) and its block, m."""
    L1, L2 = float(x[0]), float(x[1])
    w = _block(x)[0]
    return L2 - L1 - w - 0.2 * L1, L1 + L2 + w + 0.2 * L1


def _artists(ax, x, colour):
    """The picture's artists, placed by :func:`_place`: the static ones (the guide y = e,
    the line y = 0 through O1 and the offset e between them) already in place."""
    from matplotlib.patches import Rectangle

    e = float(x[2])
    g0, g1 = _guide(x)
    art = {}
    (art["axis"],) = ax.plot([g0, g1], [0.0, 0.0], ":", color="0.6", lw=1, gid="axis", zorder=1)
    (art["guide"],) = ax.plot([g0, g1], [e, e], "k--", lw=1, gid="guide", zorder=1)
    (art["offset"],) = ax.plot([g1, g1], [0.0, e], "-", color="0.3", lw=1, marker="_", ms=8, gid="offset", zorder=1)
    label = round(1e3 * e, 2) + 0.0  # to 0.01 mm, never "-0"
    art["offset_label"] = ax.annotate(
        f"e = {label:g} mm",
        (g1, e),
        xytext=(4, 4 if e >= 0 else -12),
        textcoords="offset points",
        fontsize=8,
        gid="offset_label",
    )
    for gid, _, _ in _BARS:
        (art[gid],) = ax.plot([], [], "-", color=colour, lw=4, alpha=0.85, solid_capstyle="round", gid=gid, zorder=2)
    for gid, _, _ in _ARMS:
        (art[gid],) = ax.plot([], [], ":", color="k", lw=1, gid=gid, zorder=3)
    w, h = _block(x)
    art["slider"] = ax.add_patch(Rectangle((0.0, e - h), 2 * w, 2 * h, fc="0.8", ec="k", gid="slider", zorder=4))
    (art["pivot"],) = ax.plot([0.0], [0.0], "^", ms=12, color="0.3", ls="none", gid="pivot", zorder=4)
    (art["joints"],) = ax.plot([], [], "o", ms=6, mfc="white", mec="k", ls="none", gid="joints", zorder=5)
    for n in ("C1", "C2"):
        (art[n],) = ax.plot([], [], "o", ms=8, color="k", mfc="gold", ls="none", gid=n, zorder=6)
    return art


def _place(art, x, p):
    """Set the moving artists to the points ``p`` (:func:`points`); returns them."""
    for gid, a, b in _BARS + _ARMS:
        art[gid].set_data(*np.column_stack([p[a], p[b]]))
    art["joints"].set_data(*np.column_stack([p["O1"], p["A"], p["B"]]))
    for n in ("C1", "C2"):
        art[n].set_data([p[n][0]], [p[n][1]])
    w, h = _block(x)
    art["slider"].set_xy((p["B"][0] - w, float(x[2]) - h))  # centred on B
    return art


def _extent(designs, margin=0.0, frames=73):
    """(xmin, xmax, ymin, ymax), m: every joint, mass centre, block and guide over a
    revolution of every design, padded; at least ``margin`` around O1 (the arrow)."""
    pts = [points(x, th) for x in designs for th in np.linspace(0.0, 2 * np.pi, frames)]
    xy = np.array([q[n] for q in pts for n in _POINTS])
    for x in designs:
        w, h = _block(x)
        xy = np.vstack([xy, [[_guide(x)[0], x[2] - h], [_guide(x)[1], x[2] + h]]])
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    pad = 0.06 * float(np.max(hi - lo))
    return (min(lo[0] - pad, -margin), max(hi[0] + pad, margin), min(lo[1] - pad, -margin), max(hi[1] + pad, margin))


def draw(ax, x, theta1=0.0, colour="C0") -> dict:
    """Crank, rod, slider block, guide (with its offset e) and mass centres on ``ax``.

    Returns :func:`points` and ``artists``: {gid: artist}.
    """
    x = np.asarray(x, dtype=float)
    p = points(x, theta1)
    art = _place(_artists(ax, x, colour), x, p)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return {**p, "artists": art}


def figure(path, designs, theta1=0.0, title=None) -> list:
    """``designs`` [(label, x)] side by side at one scale; returns each :func:`draw`."""
    plt = _pyplot()
    vs = [np.asarray(x, dtype=float) for _, x in designs]
    x0, x1, y0, y1 = _extent(vs)
    fig, axes = plt.subplots(1, len(designs), figsize=(5.5 * len(designs), 3.5), squeeze=False)
    drawn = []
    for ax, (label, _), v, c in zip(axes[0], designs, vs, ("C0", "C1", "C2")):
        drawn.append(draw(ax, v, theta1, c))
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_title(f"{label}, theta1 = {math.degrees(theta1):.1f} deg")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path)
    plt.close(fig)
    return drawn


def animate_revolution(path, designs, *, rpm=None, frames=72, fps=24, dpi=80, g=None) -> dict:
    """Write a GIF of one revolution of ``designs`` side by side, the shaking force an
    arrow at O1 of each.

    Parameters
    ----------
    path : str or Path
        Output ``.gif``.
    designs : list of (label, x)
        ``x`` (12,); e.g. ``[("original", x0), ("optimised", x)]``.  Every arrow has
        the first design's scale (its largest force is 0.3 (L1 + L2) long), so a
        balanced design's arrow shows how much smaller its force is.
    rpm : float
        Crank speed (default B2's 1500 rpm).
    frames : int
        Frames per revolution, >= 2; frame k is theta1 = 2 pi k / frames.

    Returns
    -------
    dict
        ``theta1`` (frames,) rad; ``arrow_scale`` m per N; ``panels``, one per design:
        ``label``, ``O1 A B C1 C2`` (frames, 2) m, ``F_sh`` (frames, 2) N and
        ``drawn`` (per frame {gid: data} as the artists held it, m, the arrow in m).
    """

    frames = animation.frame_count(frames)
    rpm = sc.RPM if rpm is None else float(rpm)
    plt = _pyplot()
    vs = [np.asarray(x, dtype=float) for _, x in designs]
    grid = TimeGrid(rpm, frames + 1, g=G if g is None else g)  # one revolution: the last sample is the first
    series = [sc.responses(v, **grid) for v in vs]
    th = series[0]["theta1"][:-1]
    F = [np.stack([s["F_shx"][:-1], s["F_shy"][:-1]], axis=-1) for s in series]
    reach = float(vs[0][0] + vs[0][1])
    scale = animation.arrow_scale(F[0], 0.3 * reach)
    x0, x1, y0, y1 = _extent(vs, margin=0.32 * reach)
    fig, axes = plt.subplots(1, len(vs), figsize=(5.5 * len(vs), 4.2), squeeze=False)
    panels, motion = [], []
    for ax, (label, _), v, Fv, c in zip(axes[0], designs, vs, F, ("C0", "C1", "C2")):
        path_points = [points(v, t) for t in th]
        art = draw(ax, v, th[0], c)["artists"]
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)

        def move(k, art=art, v=v, q=path_points):
            return _place(art, v, q[k])

        panels.append(animation.Panel(ax, move, th, Fv, label if len(vs) > 1 else ""))
        motion.append({"label": label, **{n: np.array([q[n] for q in path_points]) for n in _POINTS}, "F_sh": Fv})
    fig.tight_layout()
    views = animation.write_revolution(path, fig, panels, scale, rpm=rpm, fps=fps, dpi=dpi)
    plt.close(fig)
    for m, v in zip(motion, views):
        m["drawn"] = v["drawn"]
    return {"theta1": th, "arrow_scale": scale, "panels": motion}
