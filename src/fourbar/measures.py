"""Figures a designer sizes parts with, beside the paper's objective: the peak and
the RMS of each response over the revolution, with units.

The paper's F_j = sqrt(sum_i f_j(t_i)^2) / (samples - 1) (eq. 51) is neither: on the
default grid (201 samples, one revolution) F_j = RMS_j * sqrt(201) / 200, about
RMS_j / 14.1, so ``F_shx = 2.62 N`` stands for a shaking force of about 37 N RMS.

>>> import fourbar
>>> m = response_measures(fourbar.responses(fourbar.benchmark.ORIGINAL))
>>> sorted(m["F_shx"])
['F_j', 'peak', 'rms', 'unit']
>>> column("F_shx"), column("M_sh", "peak")
('F_shx [N]', 'M_sh peak [N m]')
"""

import numpy as np

from .design import RESPONSES, UNITS

__all__ = ["F_J_MEANING", "SERIES_UNITS", "response_measures", "resultant_measures", "column", "series_header"]

#: Units of every time series of :func:`fourbar.responses`.
SERIES_UNITS = {
    "t": "s",
    "theta1": "rad",
    "theta2": "rad",
    "theta3": "rad",
    "omega2": "rad/s",
    "omega3": "rad/s",
    "epsilon2": "rad/s^2",
    "epsilon3": "rad/s^2",
    **{n: UNITS[n] for n in RESPONSES},
}

#: One line saying what F_j is, for outputs that show it.
F_J_MEANING = (
    "F_j = sqrt(sum of f_j(t_i)^2 over the samples) / (samples - 1), the paper's "
    "eq. 51; about RMS / 14.1 on 201 samples"
)


def response_measures(series: dict, names=RESPONSES, units=UNITS) -> dict:
    """F_j, peak and RMS of each response of one design over its time grid.

    Parameters
    ----------
    series : dict
        As :func:`fourbar.responses` returns: ``t`` (s) and each name, arrays of
        shape (samples,).
    names : sequence of str
        Responses to measure (default the 12 :data:`RESPONSES`).
    units : dict
        Unit of each name (default the four-bar's; a linkage's ``units``).

    Returns
    -------
    dict
        name -> {``F_j``: eq. 51; ``peak``: max |f| over the samples; ``rms``:
        sqrt(1/T integral f^2 dt), trapezoidal over the grid (T = its duration; on a
        whole revolution this is the RMS over one period, the duplicated end sample
        counted once); ``unit``: ``N`` or ``N m``}, plain floats.
    """
    t = np.asarray(series["t"], dtype=np.float64)
    T = t[-1] - t[0]
    out = {}
    for n in names:
        f = np.asarray(series[n], dtype=np.float64)
        f2 = f * f
        rms = np.sqrt(np.sum((f2[1:] + f2[:-1]) * np.diff(t)) / (2.0 * T))
        out[n] = {
            "F_j": float(np.sqrt(np.sum(f2)) / (f.size - 1)),
            "peak": float(np.max(np.abs(f))),
            "rms": float(rms),
            "unit": units[n],
        }
    return out


def resultant_measures(series: dict, pairs) -> dict:
    """F_j, peak and RMS of resultant force magnitudes |F|(t) = sqrt(X(t)^2 + Y(t)^2).

    Parameters
    ----------
    series : dict
        As :func:`fourbar.responses` returns (``t`` and the components, (samples,) each).
    pairs : mapping
        Name of a resultant -> the names of its x and y components, e.g. ``{"F_O1":
        ("X_O1", "Y_O1"), "F_sh": ("F_shx", "F_shy")}`` (a model's ``resultants``).

    Returns
    -------
    dict
        name -> {``F_j``, ``peak``, ``rms``, ``unit``: "N"} as :func:`response_measures`
        gives for a response: the bearing load a pin is sized with, and the shaking
        force's magnitude.
    """
    magnitudes = {
        name: np.hypot(np.asarray(series[x], dtype=np.float64), np.asarray(series[y], dtype=np.float64))
        for name, (x, y) in pairs.items()
    }
    return response_measures({"t": series["t"], **magnitudes}, tuple(pairs), dict.fromkeys(pairs, "N"))


def column(name: str, measure: str = "") -> str:
    """A column header with its unit: ``column("F_shx") == "F_shx [N]"``; with a measure,
    ``column("F_shx", "rms") == "F_shx rms [N]"``."""
    return f"{name} {measure} [{UNITS[name]}]" if measure else f"{name} [{UNITS[name]}]"


def series_header(name: str, units=SERIES_UNITS) -> str:
    """CSV header of a time series: ``F_shx [N]``, ``t [s]``, ``original_theta2 [rad]``
    (``units``: of every series, default the four-bar's; a linkage's ``series_units``)."""
    base = name.removeprefix("original_")
    return f"{name} [{units[base]}]"
