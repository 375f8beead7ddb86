"""A counter-rotor geared to the rocker: the hardware that cancels the shaking moment.

Counterweights can cancel a four-bar's shaking force but not its shaking moment. A disc
on a frame-fixed axis, driven from a gear on the rocker at ratio k (rotor speed = k x
rocker speed; k < 0: an external pair), adds -k J_r th3'' to the frame's moment and
nothing to the shaking force, its centre being still. derive/counter_rotor.py derives it
in Kane's equations (the rotor a fourth body, the gear mesh a cut); every response is the
four-bar's plus J_r and m_r times the columns of ``generated/counter_rotor.py``.

A mechanism file describes it as::

    [counter_rotor]
    ratio = -1.0            # rotor speed / rocker speed (< 0: one external gear pair)
    pitch_radius = 0.05     # m, the rocker's gear (the rotor gear's is -pitch_radius/ratio)
    direction = 0.0         # deg from +x: O4 -> the rotor's axis (at pitch_radius * (1 - 1/ratio))
    pressure_angle = 20.0   # deg, of the involute teeth
    diameter = 0.2          # m, the rotor disc (its gear's inertia counted in it)
    max_inertia = 0.1       # kg m^2, the most the rotor may have about its axis
    gear_width = 0.01       # m, face width of the rocker's gear (a solid steel blank)
    density = 7850.0        # kg/m^3, of the rotor and the gear
    inertia = 0.03          # kg m^2, optional: the rotor this machine has (simulate, draw)

The rotor is a solid disc of the given diameter whose thickness the optimiser chooses:
J_r = m_r D^2 / 8, so its mass m_r = 8 J_r / D^2 is linear in J_r and the balancing
stays one cone program. The rocker's gear is a fixed part of the rocker (a disc of
the pitch diameter, centred on O4). k > 0 would need an idler (a third gear, whose
bearing and inertia this model does not have): refused. A rotor geared to the crank
does nothing at the constant crank speed (th1'' = 0): refused too, with that reason.
"""

from __future__ import annotations

import dataclasses
import difflib
import math

import numpy as np

from .fixed_parts import FixedPart
from .io import UsageError

__all__ = [
    "CounterRotor",
    "ROTOR_RESPONSES",
    "KEYS",
    "WithCounterRotor",
    "load_counter_rotor",
    "parse_counter_rotor",
    "rotor_columns",
    "rotor_costs",
    "with_rotor",
]

#: What a rotor adds to the responses: its bearing's reaction (frame on rotor) and the
#: tangential mesh force on it (N).
ROTOR_RESPONSES = ("X_R", "Y_R", "F_t")
#: The keys of the [counter_rotor] table.
KEYS = (
    "link",
    "ratio",
    "pitch_radius",
    "direction",
    "pressure_angle",
    "diameter",
    "max_inertia",
    "gear_width",
    "density",
    "inertia",
)


@dataclasses.dataclass(frozen=True)
class CounterRotor:
    """The rotor and its gears (SI units; angles in degrees as in the file).

    ``ratio`` k (< 0), ``pitch_radius`` r3 of the rocker's gear (m), ``direction`` of
    the rotor's axis from O4 (deg), ``pressure_angle`` (deg), rotor disc ``diameter``
    (m), ``max_inertia`` (kg m^2), ``gear_width`` (m), ``density`` (kg/m^3); ``inertia``
    (kg m^2): the rotor the machine has (0: none; ``optimize --counter-rotor`` chooses it).
    """

    ratio: float = -1.0
    pitch_radius: float = 0.05
    direction: float = 0.0
    pressure_angle: float = 20.0
    diameter: float = 0.2
    max_inertia: float = 0.1
    gear_width: float = 0.01
    density: float = 7850.0
    inertia: float = 0.0

    @property
    def rotor_pitch_radius(self) -> float:
        """The rotor gear's pitch radius r_r = -r3 / k (m)."""
        return -self.pitch_radius / self.ratio

    def axis(self, L4: float) -> tuple[float, float]:
        """The rotor's axis R = O4 + (r3 + r_r) u (m), O4 = (L4, 0)."""
        reach, b = self.pitch_radius + self.rotor_pitch_radius, math.radians(self.direction)
        return L4 + reach * math.cos(b), reach * math.sin(b)

    def inputs(self) -> np.ndarray:
        """The kernel's ``rotor`` (5,): k, r3, cos and sin of the direction, tan of the pressure angle."""
        b, a = math.radians(self.direction), math.radians(self.pressure_angle)
        return np.array([self.ratio, self.pitch_radius, math.cos(b), math.sin(b), math.tan(a)])

    def mass(self, inertia: float) -> float:
        """m_r = 8 J_r / D^2 (kg): the disc of this diameter with inertia J_r."""
        return 8.0 * inertia / self.diameter**2

    def thickness(self, inertia: float) -> float:
        """The disc's thickness for J_r (m)."""
        return self.mass(inertia) / (self.density * math.pi * self.diameter**2 / 4.0)

    def rocker_gear(self) -> FixedPart:
        """The rocker's gear: a solid disc of the pitch diameter on O4 (link 3's frame origin)."""
        r = self.pitch_radius
        m = self.density * math.pi * r * r * self.gear_width
        return FixedPart(3, m, (0.0, 0.0), 0.5 * m * r * r, "rocker gear")

    def parts(self, inertia: float, L4: float) -> dict:
        """The rotor's and the gears' dimensions for result.json and parts.csv."""
        gear = self.rocker_gear()
        return {
            "inertia": float(inertia),
            "mass": self.mass(inertia),
            "diameter": self.diameter,
            "thickness": self.thickness(inertia),
            "ratio": self.ratio,
            "rocker_pitch_radius": self.pitch_radius,
            "rotor_pitch_radius": self.rotor_pitch_radius,
            "axis": list(self.axis(L4)),
            "direction_deg": self.direction,
            "pressure_angle_deg": self.pressure_angle,
            "rocker_gear_mass": gear.mass,
            "rocker_gear_inertia": gear.inertia,
        }

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)

    def toml(self, inertia: float) -> str:
        """The ``[counter_rotor]`` table of a machine with this rotor of inertia J_r (kg m^2)."""
        from .io import toml_number

        values = {**self.to_dict(), "inertia": float(inertia)}
        return "[counter_rotor]\nlink = 3\n" + "".join(f"{k} = {toml_number(v)}\n" for k, v in values.items())


def _positive(table, key, default, where, low=0.0, high=math.inf) -> float:
    v = table.get(key, default)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (low < v < high):
        raise UsageError(f"{where}: [counter_rotor] {key} = {v!r}: a number in ({low:g}, {high:g}) is needed")
    return float(v)


def _nonnegative(table, key, where) -> float:
    v = table.get(key, 0.0)
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not (0.0 <= v < 1e4):
        raise UsageError(f"{where}: [counter_rotor] {key} = {v!r}: a number in [0, 1e4) is needed (kg m^2)")
    return float(v)


def parse_counter_rotor(table, where: str) -> CounterRotor:
    """The :class:`CounterRotor` of a ``[counter_rotor]`` table (defaults for absent keys).

    Raises
    ------
    UsageError
        One line naming the key: unknown keys (with the closest), a link other than the
        rocker, k >= 0, a value out of range.
    """
    if not isinstance(table, dict):
        raise UsageError(f"{where}: [counter_rotor] must be a table (e.g. ratio = -1.0)")
    for key in table:
        if key not in KEYS:
            near = difflib.get_close_matches(key, KEYS, n=1)
            raise UsageError(
                f"{where}: [counter_rotor] has no key {key!r}" + (f"; did you mean {near[0]!r}?" if near else "")
            )
    link = table.get("link", 3)
    if link == 1:
        raise UsageError(
            f"{where}: [counter_rotor] link = 1: a rotor geared to the crank does nothing at constant crank "
            "speed (its inertia torque k J_r th1'' is zero); gear it to the rocker (link = 3)"
        )
    if link != 3:
        raise UsageError(f"{where}: [counter_rotor] link = {link!r}: the rotor is geared to the rocker, link 3")
    ratio = table.get("ratio", -1.0)
    if isinstance(ratio, bool) or not isinstance(ratio, (int, float)) or not -50.0 <= ratio < 0.0:
        raise UsageError(
            f"{where}: [counter_rotor] ratio = {ratio!r}: an external gear pair turns the rotor the other way, "
            "k in [-50, 0); k > 0 needs an idler gear, which this model does not have"
        )
    d = CounterRotor()
    direction = table.get("direction", d.direction)
    if isinstance(direction, bool) or not isinstance(direction, (int, float)) or not math.isfinite(direction):
        raise UsageError(f"{where}: [counter_rotor] direction = {direction!r}: an angle in degrees is needed")
    return CounterRotor(
        ratio=float(ratio),
        pitch_radius=_positive(table, "pitch_radius", d.pitch_radius, where, high=10.0),
        direction=float(direction),
        pressure_angle=_positive(table, "pressure_angle", d.pressure_angle, where, high=45.0),
        diameter=_positive(table, "diameter", d.diameter, where, high=10.0),
        max_inertia=_positive(table, "max_inertia", d.max_inertia, where, high=1e4),
        gear_width=_positive(table, "gear_width", d.gear_width, where, high=1.0),
        density=_positive(table, "density", d.density, where, low=0.16, high=22590.0),
        inertia=_nonnegative(table, "inertia", where),
    )


def load_counter_rotor(path) -> CounterRotor:
    """The rotor of a mechanism file's ``[counter_rotor]`` table (the defaults without one)."""
    from .io import read_toml

    return parse_counter_rotor(read_toml(path).get("counter_rotor", {}), str(path))


def rotor_columns(series: dict, lengths, rotor: CounterRotor, g: float) -> np.ndarray:
    """The J_r and m_r columns (2, m, 15) of the responses with a rotor (generated/counter_rotor.py)
    from a four-bar's response series (``fourbar.responses``: theta1..epsilon3)."""
    from .generated import counter_rotor as kernel

    th1 = np.asarray(series["theta1"], dtype=np.float64)
    kin = np.column_stack([series[k] for k in ("theta2", "theta3", "omega2", "omega3", "epsilon2", "epsilon3")])
    out = np.empty((2, th1.size, len(kernel.RESPONSES)))
    kernel.rotor_columns(
        np.asarray(lengths[:4], dtype=np.float64), np.cos(th1), np.sin(th1), kin, float(g), rotor.inputs(), out
    )
    return out


def with_rotor(series: dict, lengths, rotor: CounterRotor, inertia: float, g: float) -> dict:
    """``series`` (a four-bar's response series) with the rotor of inertia J_r (kg m^2)
    added: its 12 responses changed, X_R, Y_R, F_t (N) added, shape (m,) each."""
    from .generated import counter_rotor as kernel

    cols = rotor_columns(series, lengths, rotor, g)
    out = dict(series)
    weights = np.array([inertia, rotor.mass(inertia)])
    added = np.tensordot(weights, cols, axes=1)  # (m, 15)
    for j, name in enumerate(kernel.RESPONSES):
        out[name] = (np.asarray(series[name]) if name in series else 0.0) + added[:, j]
    return out


def _twelve():
    """Indices of the four-bar's 12 responses among the rotor kernel's 15."""
    from .design import RESPONSES
    from .generated import counter_rotor as kernel

    return [kernel.RESPONSES.index(n) for n in RESPONSES]


class WithCounterRotor:
    """A four-bar model (``base``, with its fixed parts) with a rotor of inertia J_r added
    to every evaluation: its 12 responses and objectives the machine's with the rotor,
    :meth:`response_series` with X_R, Y_R, F_t besides; the rest is the base's."""

    def __init__(self, base, rotor: CounterRotor, inertia: float):
        self.base, self.rotor, self.inertia = base, rotor, float(inertia)

    def __getattr__(self, name):
        return getattr(self.base, name)

    def __repr__(self) -> str:
        return f"<{self.base!r} with a counter-rotor of {self.inertia:.6g} kg m^2>"

    #: The series beyond the linkage's responses (simulate and responses.csv write them).
    extra_series = ROTOR_RESPONSES

    @property
    def series_units(self) -> dict:
        return {**self.base.series_units, **{n: "N" for n in ROTOR_RESPONSES}}

    @property
    def units(self) -> dict:
        return {**self.base.units, **{n: "N" for n in ROTOR_RESPONSES}}

    def response_series(self, x, **grid) -> dict:
        s = self.base.response_series(x, **grid)
        return with_rotor(s, np.asarray(x, dtype=np.float64), self.rotor, self.inertia, grid.get("g", 9.81))

    def objectives(self, X, **grid) -> np.ndarray:
        """The paper's F_j = sqrt(sum_i f_j(t_i)^2) / (m - 1) of the 12 responses with the
        rotor, (n, 12) or (12,); a row of inf where the base's is."""
        one = np.ndim(X) == 1
        A = np.atleast_2d(np.asarray(X, dtype=np.float64))
        F = np.array(self.base.objectives(A, **grid), dtype=np.float64, ndmin=2)
        series = {k: v for k, v in grid.items() if k != "min_transmission_angle"}
        for i in np.flatnonzero(np.all(np.isfinite(F), axis=1)):
            s = self.response_series(A[i], **series)
            f = np.array([s[n] for n in self.base.responses])
            F[i] = np.sqrt(np.sum(f * f, axis=1)) / (f.shape[1] - 1)
        return F[0] if one else F


def _regressor(x, rotor, geometry, *, derivatives=False, **grid):
    """The rotor's J_r column of the 12 responses at ``x``'s motion: (12, samples, 1)."""
    from .linkages.fourbar.evaluate import responses

    if derivatives:
        raise NotImplementedError("the rotor's column has no length derivatives (the lengths are kept)")
    v = np.array(x, dtype=np.float64)
    v[:4] = geometry
    cols = rotor_columns(responses(v, **grid), v, rotor, grid.get("g", 9.81))
    J = cols[0] + cols[1] * (8.0 / rotor.diameter**2)  # m_r = 8 J_r / D^2
    return J[:, _twelve()].T[:, :, None]


def rotor_layout(layout, x, rotor: CounterRotor):
    """``layout`` whose regressor is the rotor's J_r column at ``x``'s motion (so that
    :func:`fourbar.objective_sets.norm_layout` stacks it as it stacks the links' rows)."""
    import functools

    return dataclasses.replace(layout, regressor=functools.partial(_regressor, np.asarray(x, dtype=np.float64), rotor))


def rotor_costs(series: dict, original: dict, rotor: CounterRotor) -> dict:
    """What the rotor costs, from the machine's series with it and the original's: the
    drive torque's peak and RMS (N m), the peak bearing loads at O4 and at the rotor's
    axis and the peak mesh force (N), the rotor's peak speed (rpm)."""

    def peak(s, x, y):
        return float(np.max(np.hypot(s[x], s[y])))

    def rms(f):
        f = np.asarray(f)[:-1]  # one period: the last sample is the first's state
        return float(np.sqrt(np.mean(f * f)))

    return {
        "M1_peak": float(np.max(np.abs(series["M1"]))),
        "M1_rms": rms(series["M1"]),
        "original_M1_peak": float(np.max(np.abs(original["M1"]))),
        "original_M1_rms": rms(original["M1"]),
        "O4_peak": peak(series, "X_O4", "Y_O4"),
        "original_O4_peak": peak(original, "X_O4", "Y_O4"),
        "R_peak": peak(series, "X_R", "Y_R"),
        "mesh_force_peak": float(np.max(np.abs(series["F_t"]))) / math.cos(math.radians(rotor.pressure_angle)),
        "rotor_speed_peak_rpm": float(np.max(np.abs(rotor.ratio * np.asarray(series["omega3"]))))
        * 60.0
        / (2 * math.pi),
    }


def machine_with_rotor(mech, rotor: CounterRotor, inertia: float | None = None):
    """The model of ``mech`` with ``rotor`` fitted (its gear a part of the rocker) at J_r =
    ``inertia`` (default the table's ``inertia``)."""
    J = rotor.inertia if inertia is None else float(inertia)
    geared = dataclasses.replace(mech, parts=(*mech.parts, rotor.rocker_gear()))
    return WithCounterRotor(geared.model, rotor, J)


def file_rotor(path) -> CounterRotor | None:
    """The rotor a mechanism file's machine has (``[counter_rotor]`` with ``inertia`` > 0), else None."""
    from .io import read_toml

    data = read_toml(path)
    if "counter_rotor" not in data:
        return None
    rotor = parse_counter_rotor(data["counter_rotor"], str(path))
    return rotor if rotor.inertia > 0 else None
