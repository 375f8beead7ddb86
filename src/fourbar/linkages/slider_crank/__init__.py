"""The offset slider-crank, benchmark B2 (docs/slider_crank.md): its :class:`~fourbar.model.LinkageModel`.

Design vector (12, SI units): ``L1 L2 e alpha1 alpha2 m1 m2 m3 J1 J2 d1 d2``;
responses (11): ``X_O1 Y_O1 X_A Y_A X_B Y_B N M1 F_shx F_shy M_sh``.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ...model import LinkageModel, Panel
from . import assembly, drawing
from . import evaluate as sc

__all__ = ["SliderCrank", "MODEL"]

_R = sc.RESPONSES


class SliderCrank(LinkageModel):
    """Crank O1A, connecting rod AB, the slider a point mass at B on the line y = e."""

    name = "slider-crank"
    design_variables = sc.DESIGN_VARIABLES
    responses = _R
    units = sc.UNITS
    series_units = sc.SERIES_UNITS
    kinematics = ("theta2", "xB")
    simulate_columns = ("theta2", "xB", "omega2", "vB", "epsilon2", "aB")
    benchmark = "B2"
    original = sc.ORIGINAL
    rpm = sc.RPM
    bounds = sc.BOUNDS
    default_bounds = "b2"
    cases: ClassVar[dict[int, tuple[str, ...]]] = {1: _R[:7], 2: _R[:8], 3: _R[8:]}
    panels: ClassVar[tuple[Panel, ...]] = (
        ("Ground: joint O1 and the guide's force N", ("X_O1", "Y_O1", "N"), "force [N]"),
        ("Moving joints A, B", ("X_A", "Y_A", "X_B", "Y_B"), "force [N]"),
        ("Shaking force", ("F_shx", "F_shy"), "force [N]"),
        ("Shaking moment and driving torque", ("M_sh", "M1"), "moment [N m]"),
    )
    picture_angle = 1.0471975511965976  # mechanism.png at 60 deg: at 0 the links lie on the guide
    first_kernels: ClassVar[dict[str, tuple[str, str]]] = {
        "series": ("fourbar.generated.slider_crank_kernels", "responses"),
        "population": ("fourbar.generated.slider_crank_kernels", "objectives"),
    }
    resultants: ClassVar[dict[str, tuple[str, str]]] = {
        "F_O1": ("X_O1", "Y_O1"),
        "F_A": ("X_A", "Y_A"),
        "F_B": ("X_B", "Y_B"),
        "F_sh": ("F_shx", "F_shy"),
    }
    reproduce_runs = (
        *((f"case{c}-{a}", c, a, "b2") for c in (1, 2, 3) for a in ("fa", "cs", "hcsfa")),
        ("case3-convex", 3, "convex", "b2"),
    )

    def box(self, x: np.ndarray) -> np.ndarray:
        return sc.b2_bounds(np.asarray(x, dtype=np.float64))

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        return sc.objectives(X, **grid)

    def response_series(self, x: Any, **grid: Any) -> dict:
        return sc.responses(x, **grid)

    def kinematic_facts(self, x: np.ndarray) -> dict:
        return assembly.kinematic_facts(x)

    def facts_line(self, facts: dict) -> str:
        return assembly.facts_line(facts)

    def inertial_layout(self) -> Any:
        from .regressor import LAYOUT

        return LAYOUT

    def comparison_figure(self, path: Any, designs: list, theta1: float, title: str | None = None) -> Any:
        return drawing.figure(path, designs, theta1, title=title)

    def animate(self, path: Any, designs: list, **options: Any) -> list[str]:
        drawing.animate_revolution(path, designs, **options)  # side by side
        return [label for label, _ in designs]


MODEL = SliderCrank()
