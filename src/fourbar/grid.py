"""The time grid of an evaluation: :class:`TimeGrid` (crank speed, samples, duration,
gravity), one object instead of four loose keywords, and its cached arrays.

The paper's grid (eqs. 51-56): t_i = duration * i / (samples - 1), i = 0..samples-1; by
default one revolution in 200 steps, so at 300 rpm t_i = 0.001 i s. The crank turns
counter-clockwise at constant speed from theta1(0) = 0.

A TimeGrid is also a mapping of its four fields, so ``f(x, **grid)`` passes them to the
evaluators' keywords (``rpm=, samples=, duration=, g=``).

>>> grid = TimeGrid(300.0)
>>> grid.duration, grid.omega == 10 * math.pi, dict(grid)["samples"]
(0.2, True, 201)
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

__all__ = ["G", "TimeGrid", "grid_for", "time_grid"]

G = 9.81  # m/s^2, along -y


@dataclasses.dataclass(frozen=True)
class TimeGrid(Mapping[str, Any]):
    """Where a design's responses are sampled.

    Attributes
    ----------
    rpm : float
        Crank speed, revolutions per minute (counter-clockwise).
    samples : int
        Number of instants, >= 2, from 0 to ``duration`` inclusive.
    duration : float
        Seconds; default (None) one revolution, 60 / rpm.
    g : float
        Gravity, m/s^2, along -y.
    """

    rpm: float
    samples: int = 201
    duration: float | None = None
    g: float = G

    def __post_init__(self) -> None:
        if self.duration is None:
            object.__setattr__(self, "duration", 60.0 / float(self.rpm))  # 60 / 300 is exactly 0.2

    @property
    def omega(self) -> float:
        """Crank speed in rad/s."""
        return float(self.rpm) * 2.0 * math.pi / 60.0

    def arrays(self) -> tuple:
        """(t, theta1, cos theta1, sin theta1, omega): :func:`time_grid`."""
        assert self.duration is not None  # set by __post_init__
        return time_grid(float(self.rpm), self.samples, float(self.duration))

    # the mapping of the evaluators' keywords
    def __getitem__(self, key: str) -> Any:
        if key not in _FIELDS:
            raise KeyError(key)
        return getattr(self, key)

    def __iter__(self) -> Iterator[str]:
        return iter(_FIELDS)

    def __len__(self) -> int:
        return len(_FIELDS)


_FIELDS = ("rpm", "samples", "duration", "g")


def grid_for(rpm: float, samples: int = 201, g: float = G) -> TimeGrid:
    """The paper's grid at any speed: one revolution in ``samples - 1`` steps; gravity
    ``g`` m/s^2 along -y (0 for a linkage whose plane is horizontal).

    At 300 rpm this is exactly the paper's t = 0, 0.001, ..., 0.2 s.
    """
    return TimeGrid(float(rpm), samples, g=float(g))


@functools.lru_cache(maxsize=16)
def time_grid(rpm: float, samples: int, duration: float) -> tuple:
    """(t, theta1, cos theta1, sin theta1, omega): arrays of shape (samples,), omega in rad/s.

    Cached and read-only: cos/sin of the crank angle depend on no design variable.
    """
    if not (isinstance(samples, (int, np.integer)) and samples >= 2):
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    if not (math.isfinite(rpm) and rpm > 0):
        raise ValueError(f"rpm must be a positive number, got {rpm!r}")
    if not (math.isfinite(duration) and duration > 0):
        raise ValueError(f"duration must be a positive number of seconds, got {duration!r}")
    omega = rpm * 2.0 * math.pi / 60.0
    t = np.linspace(0.0, duration, samples)
    th1 = omega * t
    arrays = (t, th1, np.cos(th1), np.sin(th1))
    for a in arrays:
        a.setflags(write=False)
    return (*arrays, omega)
