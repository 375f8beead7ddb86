"""The planar four-bar linkage (the paper's), benchmark B1: its :class:`~fourbar.model.LinkageModel`.

Design vector (16, SI units): ``L1 L2 L3 L4 alpha1 alpha2 alpha3 m1 m2 m3 J1 J2 J3 d1 d2 d3``;
responses (12): ``X_O1 Y_O1 X_O2 Y_O2 X_O3 Y_O3 X_O4 Y_O4 M1 F_shx F_shy M_sh``
(docs/conventions.md).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from ...design import DESIGN_VARIABLES, RESPONSES, UNITS, plausibility_warnings
from ...measures import SERIES_UNITS
from ...model import LinkageModel, Panel
from . import assembly, drawing, evaluate
from . import benchmark as b1  # "benchmark" is the model's attribute (its name)

__all__ = ["FourBar", "MODEL"]


class FourBar(LinkageModel):
    """The four-bar of docs/conventions.md: crank O1O2, coupler O2O3, rocker O4O3, ground O1O4."""

    name = "four-bar"
    design_variables = DESIGN_VARIABLES
    responses = RESPONSES
    units = UNITS
    series_units = SERIES_UNITS
    kinematics = ("theta2", "theta3")
    simulate_columns = ("theta2", "theta3")
    benchmark = "B1"
    original = b1.ORIGINAL
    rpm = b1.RPM
    bounds = b1.BOUNDS
    default_bounds = "b1"
    cases: ClassVar[dict[int, tuple[str, ...]]] = {1: RESPONSES[:8], 2: RESPONSES[:9], 3: ("F_shx", "F_shy", "M_sh")}
    panels: ClassVar[tuple[Panel, ...]] = (
        ("Ground joints O1, O4", ("X_O1", "Y_O1", "X_O4", "Y_O4"), "force [N]"),
        ("Moving joints O2, O3", ("X_O2", "Y_O2", "X_O3", "Y_O3"), "force [N]"),
        ("Shaking force", ("F_shx", "F_shy"), "force [N]"),
        ("Shaking moment and driving torque", ("M_sh", "M1"), "moment [N m]"),
    )
    file_tables = frozenset({"constraints", "counterweights", "clearance", "bars", "counter_rotor"})
    first_kernels: ClassVar[dict[str, tuple[str, str]]] = {
        "series": ("fourbar.generated.kernels", "responses"),
        "population": ("fourbar.generated.batch", "objectives"),
    }
    resultants: ClassVar[dict[str, tuple[str, str]]] = {
        **{f"F_O{k}": (f"X_O{k}", f"Y_O{k}") for k in (1, 2, 3, 4)},
        "F_sh": ("F_shx", "F_shy"),
    }
    transmission_rule = True
    reproduce_runs = (
        *((f"case{c}-{a}", c, a, "b1") for c in (1, 2, 3) for a in ("fa", "cs", "hcsfa")),
        ("case3-hcsfa-b1-wide", 3, "hcsfa", "b1-wide"),
    )

    def box(self, x: np.ndarray) -> np.ndarray:
        return b1.box(np.asarray(x, dtype=np.float64), **b1.BOX_RULES["b1"])

    def plausibility_warnings(self, x: np.ndarray) -> list[str]:
        return plausibility_warnings(x)

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        return evaluate.objectives(X, **grid)

    def response_series(self, x: Any, **grid: Any) -> dict:
        return evaluate.responses(x, **grid)

    def constraint_violation(self, X: np.ndarray, min_transmission_angle: float | None = None) -> np.ndarray | None:
        return assembly.constraint_violation(X, min_transmission_angle)

    def can_be_infeasible(self, bounds: np.ndarray) -> bool:
        return assembly.can_be_infeasible(bounds)

    def kinematic_facts(self, x: np.ndarray) -> dict:
        return assembly.kinematic_facts(x)

    def facts_line(self, facts: dict) -> str:
        return assembly.facts_line(facts)

    def inertial_layout(self) -> Any:
        from .regressor import LAYOUT

        return LAYOUT

    def certificate_record(self, found: dict) -> dict:
        # the four-bar's result files name its geometry "lengths" and have no "best_design"
        return {
            "lengths": found["geometry"],
            **{k: found[k] for k in ("bound_percent", "design_percent", "gap_points")},
        }

    def buildability(self, x: np.ndarray, mech: Any) -> dict | None:
        from ...balancing import counterweights  # cvxpy: loaded when a run's result is written

        return counterweights.buildability(x, mech)

    def comparison_figure(
        self, path: Any, designs: list, theta1: float, title: str | None = None, parts: Any = None, rotor: Any = None
    ) -> Any:
        # parts, rotor: the last design's counterweight discs and counter-rotor, drawn
        return drawing.comparison_figure(path, designs, theta1, title=title, parts=parts, rotor=rotor)

    def animate(self, path: Any, designs: list, **options: Any) -> list[str]:
        # the last design, its shaking-force arrow to the first's scale: the balancing shows
        drawing.animate_revolution(path, designs[-1][1], reference=designs[0][1], **options)
        return [designs[-1][0]]


MODEL = FourBar()
