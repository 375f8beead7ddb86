"""One revolution as a GIF: what the linkages' animations share.

A linkage's picture moves itself (its ``move(k)`` sets its artists to frame k); this
module adds, per panel, the shaking force as an arrow at O1 and a title with the
crank angle and |F_sh|, runs the frames through matplotlib's Pillow writer (no
external program) into a temporary file renamed into place, and records what every
frame drew (each artist's data as it held it), so a GIF can be checked by its content.
"""

import os
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .io import user_file_mode

__all__ = ["Panel", "frame_count", "arrow_scale", "write_revolution"]


@dataclass
class Panel:
    """One design's view in the GIF.

    ax : matplotlib Axes, already holding the picture at frame 0
    move : callable(k) -> {gid: artist}, the picture set to frame k
    theta1 : (frames,) crank angle of each frame, rad
    F_sh : (frames, 2) shaking force of each frame, N (drawn at O1 = (0, 0))
    label : str, the title's prefix ('' for none)
    """

    ax: object
    move: Callable
    theta1: np.ndarray
    F_sh: np.ndarray
    label: str = ""


def frame_count(frames) -> int:
    """``frames`` as an int >= 2 (one revolution needs two pictures), else ValueError."""
    if isinstance(frames, bool) or not (isinstance(frames, (int, np.integer)) and frames >= 2):
        raise ValueError(f"frames must be an integer >= 2, got {frames!r}")
    return int(frames)


def arrow_scale(F_sh, length) -> float:
    """m per N so that the largest force of ``F_sh`` (k, 2) is an arrow ``length`` m long
    (0 when every force is zero or not finite: no arrow rather than a NaN one)."""
    f = np.hypot(*np.asarray(F_sh, dtype=float).reshape(-1, 2).T)
    fmax = float(np.max(f[np.isfinite(f)], initial=0.0))
    return float(length) / fmax if fmax > 0 else 0.0


def _data(artist):
    """What an artist draws: Line2D points, a circle's centre and radius, a rectangle's
    corner and size, a quiver's vector, a text."""
    if hasattr(artist, "get_xydata"):
        return np.array(artist.get_xydata(), dtype=float)
    if hasattr(artist, "set_UVC"):
        return np.array([[artist.U[0], artist.V[0]]], dtype=float)
    if hasattr(artist, "get_radius"):  # a disc (a counterweight)
        return np.array([*artist.center, artist.get_radius()], dtype=float)
    if hasattr(artist, "get_width"):  # a rectangle: its corner and its size
        return np.array([artist.get_xy(), (artist.get_width(), artist.get_height())], dtype=float)
    if hasattr(artist, "get_text"):
        return artist.get_text()
    return None


def write_revolution(path, fig, panels, scale, *, rpm, fps=24, dpi=80) -> list:
    """Write the GIF of ``panels`` (a list of :class:`Panel`, the same frame count) to ``path``.

    ``scale`` (m per N, :func:`arrow_scale`) is shared by the panels' arrows, so a
    balanced design's arrow shows how much smaller its force is; ``rpm`` goes in
    the titles.  Returns, per panel, ``{"arrow": Quiver, "title": Text, "drawn":
    [per frame {gid: data}]}`` (data as :func:`_data` reads it, m or N).
    """
    from matplotlib.animation import FuncAnimation, PillowWriter

    n = len(panels[0].theta1)
    views = []
    for p in panels:
        F = np.asarray(p.F_sh, dtype=float)
        arrow = p.ax.quiver(
            [0.0],
            [0.0],
            [scale * F[0, 0]],
            [scale * F[0, 1]],
            angles="xy",
            scale_units="xy",
            scale=1.0,
            color="C3",
            width=0.008,
            gid="shaking",
            zorder=7,
        )
        views.append({"arrow": arrow, "title": p.ax.set_title(""), "drawn": [None] * n})

    def update(k):
        changed = []
        for p, v in zip(panels, views):
            F = p.F_sh[k]
            artists = dict(p.move(k))
            v["arrow"].set_UVC([scale * F[0]], [scale * F[1]])
            head = f"{p.label}\n" if p.label else ""
            v["title"].set_text(
                f"{head}theta1 = {np.degrees(p.theta1[k]):5.1f} deg   |F_sh| = {np.hypot(*F):8.2f} N  (at {rpm:g} rpm)"
            )
            artists.update(shaking=v["arrow"], title=v["title"])
            v["drawn"][k] = {gid: _data(a) for gid, a in artists.items()}
            changed += artists.values()
        return changed

    _atomic_save(lambda: FuncAnimation(fig, update, frames=n, blit=False), Path(path), PillowWriter(fps=fps), dpi)
    return views


def _atomic_save(animation, path, writer, dpi):
    """``animation()``.save through a temporary file beside ``path``, then rename; the
    user's umask.  The animation is made once the file can be: a folder that cannot
    be written fails before there is an animation to discard."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=path.suffix)
    os.close(fd)
    try:
        animation().save(tmp, writer=writer, dpi=dpi)
        os.chmod(tmp, user_file_mode())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
