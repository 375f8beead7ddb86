"""``fourbar optimize --counter-rotor``: the reported optimum re-evaluated by the independent
Newton-Euler oracle, and the rotor alone against its closed-form least-squares inertia."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

import fourbar
from fourbar.cli import main
from tests.reference import counter_rotor_newton_euler as oracle
from tests.reference import newton_euler as ne

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "b1.toml"
OMEGA = 2 * np.pi * 300 / 60
N = 201


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def _states(x):
    t = 0.2 * np.arange(N) / (N - 1)
    k = ne.kinematics(x, OMEGA * t, OMEGA)
    return [[k[f"{p}theta{i}"] for i in (1, 2, 3)] for p in ("", "d", "dd")]


def _with_gear(x, parts):
    """Link 3 with the rocker's gear (a disc on O4) composed in, by hand."""
    y = x.copy()
    m3, d3, a3, J3 = x[9], x[15], x[6], x[12]
    mg, Jg = parts["rocker_gear_mass"], parts["rocker_gear_inertia"]
    m = m3 + mg
    cx, cy = m3 * d3 * np.cos(a3) / m, m3 * d3 * np.sin(a3) / m
    y[9], y[15], y[6] = m, math.hypot(cx, cy), math.atan2(cy, cx)
    y[12] = J3 + m3 * d3**2 + Jg - m * (cx * cx + cy * cy)
    return y


def _oracle_objectives(x, rotor_parts, inertia):
    spec = {
        "Jr": inertia,
        "mr": rotor_parts["mass"],
        "k": rotor_parts["ratio"],
        "r3": rotor_parts["rocker_pitch_radius"],
        "beta": math.radians(rotor_parts["direction_deg"]),
        "alpha": math.radians(rotor_parts["pressure_angle_deg"]),
    }
    f = oracle.solve_with_rotor(_with_gear(x, rotor_parts), *_states(x), spec)
    F = np.sqrt(np.sum(f * f, axis=1)) / (N - 1)
    return dict(zip(oracle.RESPONSES, F))


@pytest.mark.slow
def test_counterweights_and_rotor_optimum_is_the_oracles(capsys, tmp_path):
    code, out, err = _run(
        capsys, "optimize", "--counterweights", "--counter-rotor", "--case", "3", "--balanced", "--out", str(tmp_path)
    )
    assert code == 0, err
    r = json.loads((tmp_path / "result.json").read_text())
    p = r["counter_rotor"]["parts"]
    assert 0 < p["inertia"] <= 0.1 * (1 + 1e-12)
    x = np.array([r["design"][n] for n in fourbar.DESIGN_VARIABLES])
    F = _oracle_objectives(x, p, p["inertia"])
    F0 = dict(zip(ne.RESPONSES, ne.objectives(ne.B1)))
    for n in ("F_shx", "F_shy", "M_sh", "M1", "X_O4"):
        assert r["reduction_percent"][n] == pytest.approx(100 * (1 - F[n] / F0[n]), abs=1e-6), n
    c = r["certificate"]
    assert c["design_percent"] == pytest.approx(min(r["case_reduction_percent"].values()), abs=1e-9)
    assert 0.0 <= c["gap_points"] <= 0.01 and c["ideal_limit_percent"] >= c["design_percent"] - 1e-6
    # a solid disc of that diameter: J = m D^2 / 8 and m = rho pi D^2 t / 4
    assert p["inertia"] == pytest.approx(p["mass"] * p["diameter"] ** 2 / 8, rel=1e-12)
    assert p["mass"] == pytest.approx(7850 * math.pi * p["diameter"] ** 2 / 4 * p["thickness"], rel=1e-12)
    assert "counter-rotor: J_r" in out and "what it costs: drive torque" in out
    head = (tmp_path / "responses.csv").read_text().splitlines()[0]
    assert "X_R [N]" in head and "F_t [N]" in head
    # parts.dxf: the rocker's gear on O4 in LINK3, the disc and its gear in ROTOR (mm)
    import ezdxf

    doc = ezdxf.readfile(tmp_path / "parts.dxf")
    radii = {
        (e.dxf.layer, round(e.dxf.radius, 6))
        for name in ("LINK3", "ROTOR")
        for e in doc.blocks[name]
        if e.dxftype() == "CIRCLE"
    }
    assert ("GEAR", round(1e3 * p["rocker_pitch_radius"], 6)) in radii and (
        "ROTOR",
        round(1e3 * p["diameter"] / 2, 6),
    ) in radii
    assert ("GEAR", round(1e3 * p["rotor_pitch_radius"], 6)) in radii
    # its mechanism.toml is the machine, rotor included: simulated, the run's objectives
    from fourbar.counter_rotor import file_rotor, machine_with_rotor
    from fourbar.mechanism import load_mechanism

    mech = load_mechanism(tmp_path / "mechanism.toml")
    model = machine_with_rotor(mech, file_rotor(tmp_path / "mechanism.toml"))
    F = model.objectives(mech.original, **mech.grid)
    for j, n in enumerate(fourbar.RESPONSES):
        assert F[j] == pytest.approx(r["objectives"][n], rel=1e-12), n


@pytest.mark.slow
def test_rotor_alone_takes_the_least_squares_inertia(capsys, tmp_path):
    """Alone, the rotor cannot touch the shaking force; for M_sh its best J_r is the
    projection J* = -<M_sh0, a> / <a, a>, a = -k th3'' (the oracle's series)."""
    f = tmp_path / "m.toml"
    f.write_text(
        EXAMPLE.read_text()
        + "\n[counter_rotor]\nratio = -2.0\npitch_radius = 0.06\ndirection = -60.0\nmax_inertia = 0.05\n"
    )
    code, out, err = _run(
        capsys,
        "optimize",
        "--counter-rotor",
        "--objectives",
        "M_sh",
        "--mechanism",
        str(f),
        "--out",
        str(tmp_path / "o"),
    )
    assert code == 0, err
    r = json.loads((tmp_path / "o" / "result.json").read_text())
    p = r["counter_rotor"]["parts"]
    assert r["counterweights"]["links"] == {}
    gear = _with_gear(ne.B1, p)
    th, dth, ddth = _states(ne.B1)
    M0 = ne.solve_dynamics(gear, th, dth, ddth)[11]
    a = 2.0 * ddth[2]  # -k th3''
    J = float(np.clip(-(M0 @ a) / (a @ a), 0.0, 0.05))
    assert p["inertia"] == pytest.approx(J, rel=1e-6)
    F = _oracle_objectives(ne.B1, p, p["inertia"])
    assert r["objectives"]["M_sh"] == pytest.approx(F["M_sh"], rel=1e-9)
    assert r["reduction_percent"]["F_shx"] == pytest.approx(0.0, abs=1e-9)  # its centre is still
    code, _, err = _run(capsys, "optimize", "--counter-rotor", "--case", "1", "--out", str(tmp_path / "c1"))
    assert code == 2 and "X_R, Y_R" in err and len(err.strip().splitlines()) == 1


def test_parts_csv_lists_the_gear_and_the_rotor(tmp_path, capsys):
    import csv

    code, _, err = _run(capsys, "optimize", "--counter-rotor", "--objectives", "M_sh", "--out", str(tmp_path))
    assert code == 0, err
    r = json.loads((tmp_path / "result.json").read_text())
    rows = list(csv.DictReader((tmp_path / "parts.csv").open()))
    gear, rotor = rows[-2], rows[-1]
    p = r["counter_rotor"]["parts"]
    assert gear["joint"] == "O4" and float(gear["diameter_mm"]) == pytest.approx(2e3 * p["rocker_pitch_radius"])
    # the gear: a solid steel disc of the pitch diameter and the face width
    w, d = float(gear["thickness_mm"]) / 1e3, float(gear["diameter_mm"]) / 1e3
    assert float(gear["mass_kg"]) == pytest.approx(7850 * math.pi * d * d / 4 * w, rel=1e-12)
    assert rotor["link_name"] == "frame" and float(rotor["x_mm"]) == pytest.approx(1e3 * (0.35 + 0.1))
    assert float(rotor["mass_kg"]) == pytest.approx(p["mass"], rel=1e-12)


@pytest.mark.slow
def test_room_enough_balances_force_and_moment_completely(tmp_path):
    """Berkof (1973): an in-line four-bar can be balanced for force and moment together, the
    force by counterweights on crank and rocker, the moment by the coupler's inertia and a
    counter-rotating inertia geared to the rocker. With room (6 x the links' mass) the
    program finds it; the oracle sees F_sh and M_sh vanish over the revolution."""
    from fourbar.balancing.counterweights import counterweight_spec, run_counterweights
    from fourbar.counter_rotor import CounterRotor
    from fourbar.mechanism import builtin

    mech = builtin("b1")
    table = {"radius": [0.2, 0.4, 0.4], "max_mass": [6.0 * float(m) for m in mech.original[7:10]]}
    r = run_counterweights(mech, 3, spec=counterweight_spec(mech, table), rotor=CounterRotor())
    p = r["counter_rotor"]["parts"]
    x = np.array([r["design"][n] for n in fourbar.DESIGN_VARIABLES])
    F = _oracle_objectives(x, p, p["inertia"])
    F0 = dict(zip(ne.RESPONSES, ne.objectives(ne.B1)))
    for n in ("F_shx", "F_shy", "M_sh"):
        assert F[n] < 1e-5 * F0[n], n  # 99.999 % or better
    assert r["certificate"]["design_percent"] > 99.999


def test_a_rotor_that_does_not_pay_is_left_out_with_its_gear(capsys, tmp_path):
    """The drive torque only grows with rotor inertia, and the gear alone adds mass to the
    rocker: for M1 alone the answer is the original machine, rotor and gear left out."""
    code, out, err = _run(capsys, "optimize", "--counter-rotor", "--objectives", "M1", "--out", str(tmp_path))
    assert code == 0, err
    r = json.loads((tmp_path / "result.json").read_text())
    assert r["counter_rotor"]["fitted"] is False and r["counter_rotor"]["parts"]["inertia"] == 0.0
    assert r["objectives"]["M1"] == pytest.approx(r["original_objectives"]["M1"], rel=1e-12)
    assert "not fitted" in out and "rocker gear" not in (tmp_path / "parts.csv").read_text()


@pytest.mark.slow
def test_the_animation_turns_the_rotor_at_k_times_the_rocker(tmp_path):
    from fourbar.linkages.fourbar.drawing import animate_revolution

    rotor = {
        "axis": [0.45, 0.0],
        "diameter": 0.2,
        "ratio": -2.0,
        "rocker_pitch_radius": 0.05,
        "rotor_pitch_radius": 0.025,
    }
    out = animate_revolution(tmp_path / "a.gif", ne.B1, frames=8, rotor=rotor)
    th3 = ne.kinematics(ne.B1, out["theta1"], OMEGA)["theta3"]  # the oracle's rocker angle
    for k, frame in enumerate(out["drawn"]):
        (x0, y0), (x1, y1) = frame["rotor_spoke"]  # its points
        angle = math.atan2(y1 - y0, x1 - x0)
        assert math.cos(angle - (-2.0) * th3[k]) == pytest.approx(1.0, abs=1e-9)


def test_a_file_with_a_rotor_is_simulated_with_it_and_not_optimised_without_it(capsys, tmp_path):
    f = tmp_path / "m.toml"
    f.write_text(EXAMPLE.read_text() + "\n[counter_rotor]\ninertia = 0.02\n")
    code, out, err = _run(capsys, "simulate", "--mechanism", str(f))
    assert code == 0, err
    assert "counter-rotor: J_r 0.02 kg m^2" in out and "\nX_R " in out and "\nF_t " in out
    # F_t's peak is J_r k^2 max|th3''| / r3 (the rotor's torque over the pitch radius; k = -1, r3 = 0.05 m)
    th3 = ne.kinematics(ne.B1, OMEGA * 0.2 * np.arange(N) / (N - 1), OMEGA)["ddtheta3"]
    peak = float(next(line.split()[2] for line in out.splitlines() if line.startswith("F_t ")))
    assert peak == pytest.approx(0.02 * np.max(np.abs(th3)) / 0.05, rel=1e-5)
    code, _, err = _run(capsys, "optimize", "--case", "3", "--mechanism", str(f), "--out", str(tmp_path / "o"))
    assert code == 2 and "this machine has a counter-rotor" in err
