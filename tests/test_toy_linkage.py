"""A linkage that exists only in this file, registered through the public protocol
(:class:`fourbar.LinkageModel`, :func:`fourbar.registry.register`), goes through
``simulate``, ``optimize``, the certificate and the certified convex search without any
other module knowing it: the balancing layer sees it through its
:class:`fourbar.balancing.InertialLayout` (one geometry number, one turning link).

The toy is a single crank: a bar of mass m at distance d, angle alpha from the ground pivot
O1, turning at constant speed. Its responses are closed forms, written here from
Newton's laws: the mass centre r = d (cos(theta + alpha), sin(theta + alpha)) has
a = -omega^2 r, so the ground's force on it is m a + m g y (X_O1, Y_O1), the shaking force
-m a, the torque that holds omega constant M1 = m g x_C (gravity's moment about O1), and the
shaking moment 0 (J theta'' = 0 and r x m a = 0 for a centripetal a). In the inertial
parameters u = m d cos(alpha), v = m d sin(alpha), with m x_C = u cos(omega t) - v sin(omega t)
and m y_C = u sin(omega t) + v cos(omega t), every response is linear: :func:`by_hand_regressor`.
"""

import json
import math

import numpy as np
import pytest

import fourbar
from fourbar import registry
from tests.helpers import run_cli

NAMES = ("L1", "alpha1", "m1", "J1", "d1")
RESPONSES = ("X_O1", "Y_O1", "M1", "F_shx", "F_shy", "M_sh")
ORIGINAL = np.array([0.1, 0.0, 0.2, 2e-4, 0.05])
G = 9.81


def closed_form(x, t, omega, g):
    """The six responses of design ``x`` at times ``t`` (s): Newton's laws, by hand."""
    _, alpha, m, _, d = x
    th = omega * t + alpha
    xc, yc = d * np.cos(th), d * np.sin(th)
    ax, ay = -(omega**2) * xc, -(omega**2) * yc
    return {
        "X_O1": m * ax,
        "Y_O1": m * ay + m * g,
        "M1": m * g * xc,
        "F_shx": -m * ax,
        "F_shy": -m * ay,
        "M_sh": 0.0 * t,
    }


def rules(x):
    """The toy's box around design ``x``: its length fixed, any angle, m and J within
    [0.5, 2] x, d within [0, 1.2 x]."""
    L, _, m, J, d = x
    return np.array([[L, L], [-math.pi, math.pi], [0.5 * m, 2 * m], [0.5 * J, 2 * J], [0.0, 1.2 * d]])


def by_hand_regressor(geometry, *, rpm, samples, duration, g, derivatives=False):
    """Y (6, samples, 4) over (m, u, v, I) of the closed forms above; L1 enters none (dY = 0)."""
    omega = rpm * 2 * math.pi / 60
    t = np.linspace(0.0, duration, samples)
    c, s = np.cos(omega * t), np.sin(omega * t)
    Y = np.zeros((6, samples, 4))
    mx, my = np.stack([0 * t, c, -s, 0 * t], axis=1), np.stack([0 * t, s, c, 0 * t], axis=1)  # m x_C, m y_C
    Y[0], Y[1], Y[2], Y[3], Y[4] = -(omega**2) * mx, -(omega**2) * my, g * mx, omega**2 * mx, omega**2 * my
    Y[1, :, 0] += g
    return (Y, np.zeros((1, *Y.shape))) if derivatives else Y


UNITS = {"L1": "m", "alpha1": "rad", "m1": "kg", "J1": "kg m^2", "d1": "m", "M1": "N m", "M_sh": "N m"}
UNITS.update({n: "N" for n in RESPONSES if n not in UNITS})


class Crank(fourbar.LinkageModel):
    name = "toy-crank"
    design_variables = NAMES
    responses = RESPONSES
    units = UNITS
    series_units = {"t": "s", "theta1": "rad", **UNITS}
    kinematics = ()
    simulate_columns = ()
    benchmark = "T1"
    original = ORIGINAL
    rpm = 300.0
    bounds = {"t1": rules(ORIGINAL)}
    default_bounds = "t1"
    cases = {1: RESPONSES[:2], 2: RESPONSES[:3], 3: ("F_shx", "F_shy")}
    panels = (("Ground joint O1", ("X_O1", "Y_O1"), "force [N]"), ("Shaking force", ("F_shx", "F_shy"), "force [N]"))
    reproduce_runs = (("case3-cs", 3, "cs", "t1"),)

    def box(self, x):
        return rules(x)

    def grid_for(self, rpm, samples=201):
        return {"rpm": float(rpm), "samples": samples, "duration": 60.0 / float(rpm)}

    def response_series(self, x, rpm=None, samples=201, duration=None, g=G):
        x = self.as_vector(x)
        if not (x[2] > 0 and x[3] > 0 and x[4] >= 0):
            raise fourbar.InfeasibleDesign("a mass, inertia or distance is not physical")
        rpm = self.rpm if rpm is None else rpm
        omega = rpm * 2 * math.pi / 60
        t = np.linspace(0.0, 60.0 / rpm if duration is None else duration, samples)
        return {"t": t, "theta1": omega * t, **closed_form(x, t, omega, g)}

    def objectives(self, X, **grid):
        A, one = self.as_designs(X)
        out = np.full((len(A), len(RESPONSES)), np.inf)
        for k, x in enumerate(A):
            try:
                s = self.response_series(x, **grid)
            except fourbar.InfeasibleDesign:
                continue
            out[k] = [np.sqrt(np.sum(np.asarray(s[n]) ** 2)) / (len(s["t"]) - 1) for n in RESPONSES]
        return out[0] if one else out

    def kinematic_facts(self, x):
        return {"radius_m": float(x[4])}

    def facts_line(self, facts):
        return f"mass centre {facts['radius_m']:.4g} m from O1"

    def inertial_layout(self):
        from fourbar.balancing import InertialLayout, InertialLink

        crank = InertialLink("crank", m=2, J=3, d=4, alpha=1)
        return InertialLayout(NAMES, (0,), (crank,), by_hand_regressor, positive=(True,))

    def comparison_figure(self, path, designs, theta1, title=None):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots()
        for label, x in designs:
            ax.plot([0, x[0] * math.cos(theta1)], [0, x[0] * math.sin(theta1)], label=label)
        fig.savefig(path)
        plt.close(fig)
        return []

    def animate(self, path, designs, **options):
        raise NotImplementedError


@pytest.fixture
def toy(monkeypatch):
    monkeypatch.setattr(registry, "_registered", {})  # this test's registration only
    return registry.register(Crank())


def test_the_evaluator_takes_the_registered_linkage(toy):
    x = ORIGINAL * [1, 1, 1.5, 1, 0.8]
    F = fourbar.objectives(x, linkage="toy-crank")
    t = np.linspace(0, 0.2, 201)
    ref = closed_form(x, t, 10 * math.pi, G)
    np.testing.assert_allclose(F, [np.sqrt(np.sum(ref[n] ** 2)) / 200 for n in RESPONSES], rtol=1e-12)
    assert "toy-crank" in registry.names() and registry.get("toy-crank") is toy
    with pytest.raises(ValueError, match="already registered"):
        registry.register(Crank())


def test_simulate_optimize_and_the_certificate_of_the_registered_linkage(toy, capsys, tmp_path):
    code, out, err = run_cli(capsys, "simulate", "--linkage", "toy-crank", "--csv", tmp_path / "s.csv")
    assert code == 0, err
    assert "T1 original at 300 rpm" in out and "mass centre 0.05 m from O1" in out
    rows = (tmp_path / "s.csv").read_text().splitlines()
    assert rows[0].split(",") == ["t [s]", "theta1 [rad]", *(f"{n} [{UNITS[n]}]" for n in RESPONSES)]
    # F_shx of T1: the force m d omega^2 cos(omega t) over the grid, F_j by eq. 51
    line = next(l for l in out.splitlines() if l.startswith("F_shx"))
    m, d, w = 0.2, 0.05, 10 * math.pi
    t = np.linspace(0, 0.2, 201)
    assert float(line.split()[1]) == pytest.approx(np.sqrt(np.sum((m * d * w**2 * np.cos(w * t)) ** 2)) / 200, rel=1e-5)

    run = tmp_path / "run"
    argv = ("optimize", "--linkage", "toy-crank", "--case", "3", "--algorithm", "cs", "--evaluations", 300)
    code, out, err = run_cli(capsys, *argv, "--seed", 4, "--out", run, "--quiet")
    assert code == 0, err
    r = json.loads((run / "result.json").read_text())
    assert r["linkage"] == "toy-crank" and r["objective_names"] == ["F_shx", "F_shy"]
    x = np.array([r["design"][n] for n in NAMES])
    # the reported objectives are the closed form's of the reported design, normalised by the original's
    F0 = Crank().objectives(ORIGINAL)
    for j, n in enumerate(RESPONSES[3:5], start=3):
        assert r["objectives"][n] == pytest.approx(Crank().objectives(x)[j], rel=1e-12)
        assert r["reduction_percent"][n] == pytest.approx(100 * (1 - r["objectives"][n] / F0[j]), rel=1e-9)
    # the certificate: the shaking force is m d omega^2, its least over the box at the least
    # m d, which is 0 (d may be 0): a bound of 100 %
    assert r["certificate"]["bound_percent"] == pytest.approx(100.0)
    assert r["certificate"]["geometry"] == {"L1": 0.1}
    assert r["certificate"]["design_percent"] == pytest.approx(100 * (1 - x[2] * x[4] / (0.2 * 0.05)))
    assert "certificate: at its lengths" in out
    for name in ("responses.csv", "responses.png", "mechanism.png", "mechanism.toml", "design.json"):
        assert (run / name).is_file(), name
    assert 'type = "toy-crank"' in (run / "mechanism.toml").read_text()
    # and the run folder reads back as the toy's: an identical run is reused
    code, out, err = run_cli(capsys, *argv, "--seed", 4, "--out", run, "--quiet")
    assert code == 0 and "not run again" in out, err


def test_the_convex_search_balances_the_registered_linkage(toy, capsys, tmp_path):
    # F_shx, F_shy are m d omega^2 (cos, sin): d = 0 in the box cancels both, a reduction
    # of 100 %; the case's largest ratio is what the balanced search minimises
    run = tmp_path / "convex"
    argv = ("optimize", "--linkage", "toy-crank", "--case", "3", "--balanced", "--algorithm", "convex")
    code, out, err = run_cli(capsys, *argv, "--iterations", 2, "--out", run, "--quiet")
    assert code == 0, err
    r = json.loads((run / "result.json").read_text())
    x = np.array([r["design"][n] for n in NAMES])
    assert x[2] * x[4] < 1e-6 * ORIGINAL[2] * ORIGINAL[4]  # the mass centre at O1
    for n in ("F_shx", "F_shy"):
        assert r["reduction_percent"][n] == pytest.approx(100.0, abs=1e-4)
    assert r["certificate"]["gap_points"] == pytest.approx(0.0, abs=1e-4)


def test_the_by_hand_regressor_is_the_closed_form(toy):
    # the layout's parameters of a design times Y: the closed forms' series, sample by sample
    x = ORIGINAL * [1, 1, 1.5, 1, 0.8] + [0, 0.7, 0, 0, 0]
    layout = toy.inertial_layout()
    Y = by_hand_regressor(x[:1], rpm=300.0, samples=201, duration=0.2, g=G)
    ref = closed_form(x, np.linspace(0, 0.2, 201), 10 * math.pi, G)
    for j, n in enumerate(RESPONSES):
        np.testing.assert_allclose(Y[j] @ layout.parameters(x), ref[n], rtol=1e-12, atol=1e-12)
