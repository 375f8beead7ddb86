"""The counterweights (and a counter-rotor) as a design vector, for the metaheuristics.

``fourbar study --counterweights [--counter-rotor]`` and ``fourbar reproduce`` run FA, CS,
H-CS-FA, NSGA-II... on the hardware a designer adds, not on the paper's 16 numbers, so
that they can be compared with the exact answer of the cone program
(:func:`.cone_program.solve_counterweights`, the certificate of every such run). Per link
p that may carry counterweights, four variables describe its pair of discs on arms
(:mod:`.parts`):

    dm_p   kg   the two discs' mass, in [0, M'_p] (the plate cap: M_p, or less where a disc of
                M_p / 2 would be wider than R_p / 2)
    r_p    m    the arms' length (the discs' centres from the joint), in [0, R_p - b_p / 2]
    phi_p  rad  the direction of the pair's mass centre from the link line, in [-pi, pi]
    psi_p  rad  half the angle between the two discs, in [0, pi/2]

and ``J_r`` (kg m^2, in [0, max_inertia]) the counter-rotor's inertia; J_r > 0 fits the
rotor and the rocker's gear, J_r = 0 neither (as the exact answer compares them). A
design whose discs and arms weigh more than M_p or reach beyond R_p is infeasible (its
objectives inf): the same set as the exact program's (:mod:`.pair_region`). The original design is all zeros: the machine as it is.

The objectives are exact at the mechanism's fixed lengths: every response is the
regressor's Y(t) phi plus J_r times the rotor's column (derive/), so a population is
evaluated by one product, the same numbers as the kernels to rounding.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Any

import numpy as np

from ...fixed_parts import parts_parameters
from ...model import LinkageModel
from .parts import pair_moments
from .spec import CounterweightSpec

__all__ = ["Hardware", "HardwareModel", "hardware_mechanism", "hardware_model"]

#: Names and units of one link's four variables.
_PAIR = (("dm", "kg"), ("r", "m"), ("phi", "rad"), ("psi", "rad"))


@dataclasses.dataclass(frozen=True, eq=False)  # hashed by identity: the key of its model's caches
class Hardware:
    """What a hardware mechanism adds to ``mech`` (the physical mechanism): the
    counterweights of ``spec`` and, if given, the counter-rotor ``rotor``."""

    mech: Any
    spec: CounterweightSpec
    rotor: Any = None

    def model(self) -> HardwareModel:
        """Its model (one per :class:`Hardware`)."""
        return hardware_model(self)

    @property
    def names(self) -> tuple[str, ...]:
        out = tuple(f"{n}{p}" for p in self.spec.links for n, _ in _PAIR)
        return out + (("J_r",) if self.rotor is not None else ())

    @property
    def units(self) -> dict[str, str]:
        out = {f"{n}{p}": u for p in self.spec.links for n, u in _PAIR}
        return {**out, **({"J_r": "kg m^2"} if self.rotor is not None else {})}

    def box(self) -> np.ndarray:
        """The bounds (d, 2) of the variables above."""
        rows = []
        for p in self.spec.links:
            q = p - 1
            top = max(self.spec.radius[q] - self.spec.arm_width[q] / 2, 0.0)  # the exact program's box
            rows += [(0.0, self.spec.plate_mass_cap(q)), (0.0, top), (-math.pi, math.pi), (0.0, math.pi / 2)]
        if self.rotor is not None:
            rows.append((0.0, float(self.rotor.max_inertia)))
        return np.array(rows, dtype=np.float64)


def hardware_mechanism(mech, spec: CounterweightSpec, rotor=None):
    """``mech`` as the mechanism of its hardware: original all zeros, the box of
    :meth:`Hardware.box`, the model :class:`HardwareModel`."""
    from ...mechanism import Mechanism

    hw = Hardware(mech, spec, rotor)
    box = hw.box()
    what = "counterweights" + (" and a counter-rotor" if rotor is not None else "")
    return Mechanism(
        mech.name,
        np.zeros(len(box)),
        box,
        f"{what} ({mech.bounds_name})",
        mech.rpm,
        None,
        mech.linkage,
        mech.parts,
        mech.g,
        hw,
    )


#: What the hardware model shares with the linkage's model unchanged.
_SHARED = (
    "name",
    "responses",
    "series_units",
    "kinematics",
    "simulate_columns",
    "benchmark",
    "rpm",
    "cases",
    "panels",
    "picture_angle",
    "file_tables",
    "resultants",
    "first_kernels",
)


class HardwareModel(LinkageModel):
    """The four-bar whose design vector is the hardware added to a mechanism (module doc)."""

    transmission_rule = False

    def __init__(self, hardware: Hardware):
        self.hardware = hw = hardware
        self.base = base = hw.mech.model  # the links with the mechanism's fixed parts
        for attr in _SHARED:
            setattr(self, attr, getattr(base, attr))
        own = {  # what differs from the linkage's model (class attributes there: set per instance)
            "design_variables": hw.names,
            "units": {**base.units, **hw.units},
            "original": np.zeros(len(hw.names)),
            "bounds": {"counterweights": hw.box()},
            "default_bounds": "counterweights",
            "reproduce_runs": tuple(
                (f"case{c}-{a}", c, a, "counterweights")
                for c in ((3,) if hw.rotor is not None else (1, 2, 3))
                for a in ("fa", "cs", "hcsfa")
            ),
        }
        for attr, value in own.items():
            setattr(self, attr, value)
        self._layout = base.inertial_layout()
        x0 = np.asarray(hw.mech.original, dtype=np.float64)
        self._x0, self._geometry = x0, x0[list(self._layout.geometry)]
        self._phi0 = self._layout.parameters(x0)  # the bars'; the fixed parts are layout.fixed
        self._gear = None
        if hw.rotor is not None:
            self._gear = parts_parameters((hw.rotor.rocker_gear(),), self._layout)

    def __repr__(self) -> str:
        return f"<LinkageModel {self.name!r} ({self.benchmark}): its {', '.join(self.hardware.names)}>"

    def __reduce__(self) -> Any:
        return (HardwareModel, (self.hardware,))

    # -- from the hardware to the machine --------------------------------------------------

    def added(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(dphi (n, 12) of the pairs, J_r (n,), feasible (n,) bool) of designs ``X`` (n, d)."""
        spec, n = self.hardware.spec, len(X)
        dphi, ok = np.zeros((n, 12)), np.all(np.isfinite(X), axis=1)
        for k, p in enumerate(spec.links):
            q = p - 1
            lam, b = spec.arm_mass_per_length[q], spec.arm_width[q]
            for i in np.flatnonzero(ok):
                dm, r, phi, psi = X[i, 4 * k : 4 * k + 4]
                a = math.sqrt(max(dm, 0.0) / (2 * math.pi * spec.sigma))
                # the exact program's region (pair_region.PairRegion): discs within the plate
                # cap, discs and arms within M_p, r + max(a, b/2) <= R_p
                over = dm > spec.plate_mass_cap(q) * (1 + 1e-12) or dm + 2 * lam * r > spec.max_mass[q] * (1 + 1e-12)
                if over or r + max(a, b / 2) > spec.radius[q] * (1 + 1e-12):
                    ok[i] = False
                    continue
                c = r * math.cos(psi) * np.array([math.cos(phi), math.sin(phi)])
                dphi[i, 4 * q : 4 * q + 4] = pair_moments(spec, q, dm, r, c) if (dm > 0 or r > 0) else 0.0
        J = X[:, -1].copy() if self.hardware.rotor is not None else np.zeros(n)
        return dphi, J, ok

    def physical(self, x) -> tuple[np.ndarray, float]:
        """The machine of hardware design ``x`` (d,): its bars' design (16,) with the
        counterweights, and J_r (kg m^2; 0: no rotor, no gear)."""
        dphi, J, _ = self.added(np.atleast_2d(np.asarray(x, dtype=np.float64)))
        return self._layout.design(self._geometry, self._phi0 + dphi[0]), float(J[0])

    def machine(self, inertia: float):
        """The model that evaluates a physical design: the links, with the rotor and its gear when J_r > 0."""
        rotor, mech = self.hardware.rotor, self.hardware.mech
        if rotor is None or not inertia > 0:
            return self.base
        from ...counter_rotor import WithCounterRotor

        geared = dataclasses.replace(mech, parts=(*mech.parts, rotor.rocker_gear())).model
        return WithCounterRotor(geared, rotor, inertia)

    def pair_parts(self, x) -> dict:
        """Per link "1".."3": the two discs on arms of design ``x`` (d,) (:func:`.parts.disc_arm_parts`)."""
        from .parts import disc_arm_parts

        spec, out = self.hardware.spec, {}
        for k, p in enumerate(spec.links):
            dm, r, phi, psi = (float(v) for v in x[4 * k : 4 * k + 4])
            if dm > 0 or r > 0:
                lam = spec.arm_mass_per_length[p - 1]
                c = r * math.cos(psi) * np.array([math.cos(phi), math.sin(phi)])
                out[str(p)] = disc_arm_parts(spec, p, dm, r, (dm + lam * r) * c)
        return out

    # -- evaluation ------------------------------------------------------------------------

    def _rows(self, rpm, samples, duration, g) -> tuple[np.ndarray, np.ndarray]:
        return _rows(self.hardware, rpm, samples, duration, g)

    def rows(self, rpm, samples, duration, g) -> tuple[np.ndarray, np.ndarray]:
        """Y (12, S, 12) at the mechanism's lengths and the rotor's J_r column (12, S)."""
        grid = {"rpm": rpm, "samples": samples, "duration": duration, "g": g}
        Y = self._layout.regressor(self._geometry, derivatives=False, **grid)
        column = np.zeros(Y.shape[:2])
        if self.hardware.rotor is not None:
            from ...counter_rotor import rotor_layout

            column = rotor_layout(self._layout, self._x0, self.hardware.rotor).regressor(
                self._geometry, derivatives=False, **grid
            )[:, :, 0]
        return Y, column

    def objectives(self, X: Any, **grid: Any) -> np.ndarray:
        """F_j (the paper's, eq. 51) of the 12 responses of hardware designs ``X`` (n, d) or
        (d,): (n, 12) or (12,), a row of inf for one that does not fit its region."""
        A, one = self.as_designs(X)
        g = self.base.grid_for(grid.get("rpm", self.rpm), grid.get("samples", 201), grid.get("g", 9.81))
        duration = grid.get("duration") or g.duration
        Y, column = self._rows(float(g.rpm), int(g.samples), float(duration), float(g.g))
        dphi, J, ok = self.added(A)
        phi = self._layout.total(self._x0)[None, :] + dphi
        if self._gear is not None:
            phi = phi + (J > 0)[:, None] * self._gear[None, :]
        f = np.einsum("rsp,np->nrs", Y, phi) + J[:, None, None] * column[None]
        F = np.sqrt(np.einsum("nrs,nrs->nr", f, f)) / (Y.shape[1] - 1)
        F[~ok] = np.inf
        return F[0] if one else F

    def response_series(self, x: Any, **grid: Any) -> dict:
        x16, J = self.physical(self.as_vector(x))
        grid = {k: v for k, v in grid.items() if k != "min_transmission_angle"}
        return self.machine(J).response_series(x16, **grid)

    def check_design(self, x: Any, **grid: Any) -> np.ndarray:
        v = self.as_vector(x)
        if not np.all(np.isfinite(self.objectives(v, **grid))):
            from ...design import InfeasibleDesign

            raise InfeasibleDesign("its counterweights do not fit their regions (mass or radius)")
        return v

    def box(self, x: np.ndarray) -> np.ndarray:
        return self.hardware.box()

    def grid_for(self, rpm: float, samples: int = 201, g: float = 9.81) -> Any:
        return self.base.grid_for(rpm, samples, g)

    # -- facts, results, pictures ----------------------------------------------------------

    def kinematic_facts(self, x: np.ndarray) -> dict:
        return self.base.kinematic_facts(self._x0)  # the hardware moves no length

    def facts_line(self, facts: dict) -> str:
        return self.base.facts_line(facts)

    def certificate(self, x, indices, scale, bounds, grid, norm="paper") -> dict | None:
        """The exact answer of the run's objectives (balanced: the largest ratio, in the
        measure ``norm``), by the cone program over the same hardware
        (:func:`.cone_program.solve_counterweights`), and how far design ``x`` is from it:
        ``gap_points`` < 0 would say the bound is wrong (it is not clipped)."""
        from ... import objective_sets

        names = tuple(objective_sets.choices(self)[i] for i in indices)
        exact = _exact(self.hardware, names, norm)
        F = objective_sets.measured(self, np.asarray(x)[None, :], norm, True, dict(grid))[0]
        design = 100.0 * (1.0 - float(np.max(F[list(indices)] / scale)))
        bound = 100.0 * (1.0 - exact["bound"])
        return {
            "kind": "the exact optimum of the same hardware: the counterweights' cone program "
            "(branch and bound over the pairs)" + (" with the rotor's inertia" if self.hardware.rotor else ""),
            "bound_percent": bound,
            "design_percent": design,
            "gap_points": bound - design,
            "exact_design_percent": 100.0 * (1.0 - exact["value"]),
            **({"norm": norm} if norm != "paper" else {}),
        }

    def buildability(self, x: np.ndarray, mech: Any) -> dict | None:
        """Buildable by construction: the design is the parts (:meth:`pair_parts`)."""
        return {"buildable": True, "links": {}, "by_construction": True}

    def comparison_figure(self, path, designs, theta1, title=None, **options) -> Any:
        from ...linkages.fourbar.drawing import comparison_figure

        last = designs[-1][1]
        x16, J = self.physical(last)
        rotor = None
        if J > 0:
            rotor = self.hardware.rotor.parts(J, float(self._x0[3]))
        whole = self.machine(J).inertial_layout().with_fixed
        drawn = [(label, whole(self.physical(x)[0])) for label, x in designs]
        return comparison_figure(path, drawn, theta1, title=title, parts=self.pair_parts(last), rotor=rotor)

    def animate(self, path, designs, **options) -> list[str]:
        whole = [(label, self.physical(x)[0]) for label, x in designs]
        return self.base.animate(path, whole, **options)

    def responses_figure(self, path, runs, title=None) -> dict:
        return self.base.responses_figure(path, runs, title=title)


@functools.lru_cache(maxsize=16)
def hardware_model(hardware: Hardware) -> HardwareModel:
    """The model of ``hardware`` (one per :class:`Hardware`: ``Mechanism.model`` asks often)."""
    return HardwareModel(hardware)


@functools.lru_cache(maxsize=16)
def _rows(hardware: Hardware, rpm, samples, duration, g):
    return hardware_model(hardware).rows(rpm, samples, duration, g)


@functools.lru_cache(maxsize=16)
def _exact(hardware: Hardware, names: tuple, norm: str = "paper") -> dict:
    """The cone program's balanced optimum of ``names`` on ``hardware`` in the measure
    ``norm`` (cached: a study asks it once per case)."""
    from .cone_program import solve_counterweights

    r = solve_counterweights(hardware.mech, names, spec=hardware.spec, rotor=hardware.rotor, norm=norm)
    return {"value": r.value, "bound": r.bound}
