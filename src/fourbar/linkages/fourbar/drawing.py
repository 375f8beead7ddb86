"""Pictures of the linkage: one design at a crank angle, designs side by side, and
an animated revolution with the shaking force drawn at O1.

Each function returns what it drew (joint and mass-centre coordinates, m; the
force arrows, N) so that a picture can be checked by its content.  The artists
carry gids (``link1 link2 link3 ground pivots joints arm1..3 C1..C3 shaking``)
for the same purpose.  matplotlib is imported lazily and draws off-screen.
"""

import math

import numpy as np

from ... import animation
from ...design import as_vector
from ...grid import G, TimeGrid
from ...io import atomic_savefig
from .assembly import positions
from .evaluate import responses

__all__ = ["draw_linkage", "linkage_figure", "comparison_figure", "animate_revolution"]

_LINKS = (("link1", "O1", "O2"), ("link2", "O2", "O3"), ("link3", "O4", "O3"))
_ARMS = (("arm1", "O1", "C1"), ("arm2", "O2", "C2"), ("arm3", "O4", "C3"))
_POINTS = ("O1", "O2", "O3", "O4", "C1", "C2", "C3")


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _extent(designs, frames=73):
    """(xmin, xmax, ymin, ymax) holding every joint and mass centre over a revolution, m."""
    th = np.linspace(0.0, 2 * np.pi, frames)
    pts = np.concatenate([positions(x, th)[k] for x in designs for k in _POINTS])
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.08 * float(np.max(hi - lo))
    return lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad


def _at(p, k):
    return {n: np.asarray(p[n][k]) for n in _POINTS}


def part_centres(x, theta1, parts) -> list:
    """Where counterweight discs sit at crank angle ``theta1`` (rad).

    ``parts`` maps a link (1, 2, 3) to its discs as :func:`fourbar.balancing.counterweights.plate_parts`
    gives them (``radius`` from the base joint, ``angle`` from the link line, ``diameter``;
    each on its arm from the joint).
    Returns a list of (link, centre (2,) in m, disc radius in m).
    """
    p = {k: np.asarray(v) for k, v in positions(x, float(theta1)).items()}
    out = []
    for (_, base, end), link in zip(_LINKS, (1, 2, 3)):
        line = p[end] - p[base]
        heading = math.atan2(line[1], line[0])
        for q in parts.get(link, parts.get(str(link), [])) if parts else []:
            t = heading + q["angle"]
            out.append((link, p[base] + q["radius"] * np.array([math.cos(t), math.sin(t)]), q["diameter"] / 2))
    return out


def draw_linkage(ax, x, theta1=0.0, *, colour="C0", names=True, parts=None) -> dict:
    """Draw design ``x`` at crank angle ``theta1`` (rad) on the matplotlib Axes ``ax``.

    Links are bars between their joints, the ground pivots O1, O4 triangles, each
    mass centre C_p a marker at its true place with a thin arm to its base joint (so
    a counterweight beyond a joint shows), and counterweight discs (``parts``, as
    :func:`part_centres` takes them) as grey circles, each on its arm from its link's
    base joint (a grey bar: part of the counterweight's mass model).

    Returns
    -------
    dict
        ``O1 O2 O3 O4 C1 C2 C3``: the drawn points, arrays of shape (2,), m;
        ``parts``: :func:`part_centres`; ``artists``: {gid: Line2D}.
    """
    p = {k: np.asarray(v) for k, v in positions(x, float(theta1)).items()}
    art = {}
    (art["ground"],) = ax.plot(*np.array([p["O1"], p["O4"]]).T, ls="--", color="0.5", lw=1, gid="ground", zorder=1)
    for gid, a, b in _LINKS:
        (art[gid],) = ax.plot(
            *np.array([p[a], p[b]]).T, color=colour, lw=5, alpha=0.8, solid_capstyle="round", gid=gid, zorder=2
        )
    for gid, a, b in _ARMS:
        (art[gid],) = ax.plot(*np.array([p[a], p[b]]).T, ls=":", color="k", lw=1, gid=gid, zorder=3)
    (art["pivots"],) = ax.plot(
        *np.array([p["O1"], p["O4"]]).T, "^", ms=12, color="0.3", ls="none", gid="pivots", zorder=4
    )
    (art["joints"],) = ax.plot(
        *np.array([p["O1"], p["O2"], p["O3"], p["O4"]]).T,
        "o",
        ms=6,
        mfc="white",
        mec="k",
        ls="none",
        gid="joints",
        zorder=5,
    )
    for k in (1, 2, 3):
        (art[f"C{k}"],) = ax.plot(
            *p[f"C{k}"], marker="o", ms=8, color="k", mfc="gold", ls="none", gid=f"C{k}", zorder=6
        )
    discs = part_centres(x, theta1, parts)
    base = {1: "O1", 2: "O2", 3: "O4"}
    for k, (link, centre, radius) in enumerate(discs):
        art[f"part{k}"] = ax.add_patch(plt_circle(centre, radius, gid=f"part{link}-{k}"))
        # the arm that carries the disc (in the mass model: docs/counterweights.md)
        (art[f"partarm{k}"],) = ax.plot(
            *np.array([p[base[link]], centre]).T,
            color="0.45",
            lw=3,
            alpha=0.8,
            solid_capstyle="butt",
            gid=f"partarm{link}-{k}",
            zorder=3,
        )
    if names:
        for n in _POINTS:
            ax.annotate(n, p[n], xytext=(5, 5), textcoords="offset points", fontsize=8)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    return {**{n: p[n] for n in _POINTS}, "parts": discs, "artists": art}


def linkage_figure(path, x, theta1=0.0, title=None) -> dict:
    """Write the picture of design ``x`` at ``theta1`` (rad) to ``path`` (.png or .svg).

    Returns the drawn points as :func:`draw_linkage` does.
    """
    return comparison_figure(path, [(title or "design", x)], theta1)[0]


def plt_circle(centre, radius, gid):
    from matplotlib.patches import Circle

    return Circle(tuple(centre), radius, facecolor="0.6", edgecolor="k", alpha=0.6, zorder=4, gid=gid)


def draw_rotor(ax, x, theta1, rotor) -> dict:
    """A counter-rotor on ``ax``: the rocker gear's and the rotor gear's pitch circles
    (dashed), the rotor disc (translucent) on its axis and a spoke at its angle k th3
    (so that it turns in an animation). ``rotor``: result.json's ``counter_rotor.parts``.
    Returns {gid: artist}."""
    from matplotlib.patches import Circle

    p = positions(x, float(theta1))
    O4, R = np.asarray(p["O4"]), np.asarray(rotor["axis"])
    art = {
        "rotor": ax.add_patch(
            Circle(tuple(R), rotor["diameter"] / 2, facecolor="C4", edgecolor="k", alpha=0.25, zorder=1, gid="rotor")
        ),
        "rocker_gear": ax.add_patch(
            Circle(tuple(O4), rotor["rocker_pitch_radius"], fill=False, ls="--", ec="C4", zorder=2, gid="rocker_gear")
        ),
        "rotor_gear": ax.add_patch(
            Circle(tuple(R), rotor["rotor_pitch_radius"], fill=False, ls="--", ec="C4", zorder=2, gid="rotor_gear")
        ),
    }
    (art["rotor_spoke"],) = ax.plot(*rotor_spoke(x, theta1, rotor), color="C4", lw=2, gid="rotor_spoke", zorder=2)
    return art


def rotor_spoke(x, theta1, rotor):
    """The rotor's spoke from its axis at its angle k th3 (x, y arrays, m)."""
    p = positions(x, float(theta1))
    dx, dy = np.asarray(p["O3"]) - np.asarray(p["O4"])
    th3 = np.arctan2(dy, dx)
    R, r = np.asarray(rotor["axis"]), rotor["diameter"] / 2
    a = rotor["ratio"] * th3
    return np.array([R[0], R[0] + r * np.cos(a)]), np.array([R[1], R[1] + r * np.sin(a)])


def comparison_figure(path, designs, theta1=0.0, title=None, parts=None, rotor=None) -> list:
    """Designs side by side at the same crank angle and the same scale.

    Parameters
    ----------
    path : str or Path
        Output image (.png or .svg).
    designs : list of (label, x)
        E.g. ``[("original", x0), ("optimised", x)]``.
    theta1 : float
        Crank angle, rad.
    parts : dict, optional
        Counterweight discs of the last design (see :func:`part_centres`).
    rotor : dict, optional
        A counter-rotor of the last design (:func:`draw_rotor`).

    Returns
    -------
    list of dict, one per design, as :func:`draw_linkage` returns.
    """
    plt = _pyplot()
    vs = [as_vector(x) for _, x in designs]
    x0, x1, y0, y1 = _extent(vs)
    box = _disc_extent(vs[-1], [theta1], parts)
    if box is not None:  # the discs may reach beyond the linkage (behind a joint)
        pad = 0.05 * max(x1 - x0, y1 - y0)
        x0, x1, y0, y1 = min(x0, box[0] - pad), max(x1, box[1] + pad), min(y0, box[2] - pad), max(y1, box[3] + pad)
    if rotor is not None:
        (a, b), r = rotor["axis"], rotor["diameter"] / 2
        x0, x1, y0, y1 = min(x0, a - 1.1 * r), max(x1, a + 1.1 * r), min(y0, b - 1.1 * r), max(y1, b + 1.1 * r)
    fig, axes = plt.subplots(1, len(vs), figsize=(5.5 * len(vs), 5), squeeze=False)
    drawn = []
    for k, (ax, (label, _), v, c) in enumerate(zip(axes[0], designs, vs, ("C0", "C1", "C2", "C3"))):
        drawn.append(draw_linkage(ax, v, theta1, colour=c, parts=parts if k == len(vs) - 1 else None))
        if rotor is not None and k == len(vs) - 1:
            drawn[-1]["artists"].update(draw_rotor(ax, v, theta1, rotor))
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_title(f"{label}, theta1 = {np.degrees(theta1):.1f} deg")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    atomic_savefig(fig, path)
    plt.close(fig)
    return drawn


def _revolution(x, rpm, frames, g):
    """Positions and shaking force at ``frames`` equal steps of one revolution."""
    s = responses(x, **TimeGrid(rpm, frames + 1, g=g))  # one revolution: the last sample is the first
    th = s["theta1"][:-1]
    p = positions(x, th)
    F = np.stack([s["F_shx"][:-1], s["F_shy"][:-1]], axis=-1)
    return th, p, F


def _disc_extent(x, th, parts):
    """(x0, x1, y0, y1) m that hold every disc of ``parts`` over the crank angles ``th``, or None."""
    boxes = [(c[0] - r, c[0] + r, c[1] - r, c[1] + r) for t in th for _, c, r in part_centres(x, t, parts)]
    if not boxes:
        return None
    b = np.array(boxes)
    return b[:, 0].min(), b[:, 1].max(), b[:, 2].min(), b[:, 3].max()


def animate_revolution(
    path, x, *, rpm=300.0, frames=72, fps=24, dpi=80, g=G, reference=None, parts=None, rotor=None
) -> dict:
    """Write a GIF of one revolution of ``x``, the shaking force an arrow at O1.

    Written by :func:`fourbar.animation.write_revolution` (Pillow, atomically).

    Parameters
    ----------
    path : str or Path
        Output ``.gif``.
    rpm : float
        Crank speed (the shaking force grows with its square).
    frames : int
        Frames per revolution, >= 2; frame k is theta1 = 2 pi k / frames.
    reference : design, optional
        The arrow's scale is set by this design's largest shaking force (e.g. the
        original, so that a balanced design's arrow shows how much smaller its force
        is); by default by ``x``'s own.
    parts : dict, optional
        Counterweight discs of ``x`` (see :func:`part_centres`), turning with their links.
    rotor : dict, optional
        A counter-rotor (:func:`draw_rotor`), its spoke turning at k times the rocker.

    Returns
    -------
    dict
        ``theta1`` (frames,) rad; ``O1 .. C3`` (frames, 2) m, the drawn points;
        ``F_sh`` (frames, 2) N, the drawn force; ``arrow_scale`` m per N (the arrow
        of frame k runs from O1 to O1 + arrow_scale * F_sh[k]); ``discs`` (frames, n, 2)
        m, the discs' centres; ``drawn``: per frame {gid: data} as the artists held it;
        ``artists`` (the last frame).
    """
    frames = animation.frame_count(frames)
    plt = _pyplot()
    v = as_vector(x)
    th, p, F = _revolution(v, rpm, frames, g)
    x0, x1, y0, y1 = _extent([v])
    Fr = F if reference is None else _revolution(as_vector(reference), rpm, frames, g)[2]
    scale = animation.arrow_scale(Fr, 0.4 * v[3])
    fig, ax = plt.subplots(figsize=(6, 5))
    art = draw_linkage(ax, v, th[0], names=False, parts=parts)["artists"]
    discs = np.array([[c for _, c, _ in part_centres(v, t, parts)] for t in th]).reshape(len(th), -1, 2)
    box = _disc_extent(v, th, parts)
    if box is not None:
        x0, x1, y0, y1 = min(x0, box[0]), max(x1, box[1]), min(y0, box[2]), max(y1, box[3])
    if rotor is not None:
        art.update(draw_rotor(ax, v, th[0], rotor))
        (a, b), r = rotor["axis"], rotor["diameter"] / 2
        x0, x1, y0, y1 = min(x0, a - 1.1 * r), max(x1, a + 1.1 * r), min(y0, b - 1.1 * r), max(y1, b + 1.1 * r)
    ax.set_xlim(min(x0, -0.45 * v[3]), max(x1, 0.45 * v[3]))
    ax.set_ylim(min(y0, -0.45 * v[3]), max(y1, 0.45 * v[3]))

    def move(k):
        q = _at(p, k)
        for gid, a, b in _LINKS + _ARMS:
            art[gid].set_data(*np.array([q[a], q[b]]).T)
        art["joints"].set_data(*np.array([q["O1"], q["O2"], q["O3"], q["O4"]]).T)
        for c in (1, 2, 3):
            art[f"C{c}"].set_data([q[f"C{c}"][0]], [q[f"C{c}"][1]])
        base = {1: "O1", 2: "O2", 3: "O4"}
        for i, (link, _, _) in enumerate(part_centres(v, th[0], parts)):
            art[f"part{i}"].center = tuple(discs[k, i])
            art[f"partarm{i}"].set_data(*np.array([q[base[link]], discs[k, i]]).T)
        if rotor is not None:
            art["rotor_spoke"].set_data(*rotor_spoke(v, th[k], rotor))
        return art

    (view,) = animation.write_revolution(
        path, fig, [animation.Panel(ax, move, th, F)], scale, rpm=rpm, fps=fps, dpi=dpi
    )
    plt.close(fig)
    return {
        "theta1": th,
        **{n: p[n] for n in _POINTS},
        "F_sh": F,
        "arrow_scale": scale,
        "discs": discs,
        "drawn": view["drawn"],
        "artists": {**art, "shaking": view["arrow"]},
    }
