"""The counterweights and the counter-rotor as the metaheuristics' design vector
(fourbar.balancing.counterweights.hardware): its objectives against the machine's own
evaluation, the exact optimum as one of its designs, and no run above the certified bound."""

import json

import numpy as np
import pytest

from fourbar.balancing.counterweights import counterweight_spec, solve_counterweights
from fourbar.balancing.counterweights.hardware import hardware_mechanism
from fourbar.cli import main
from fourbar.counter_rotor import CounterRotor
from fourbar.experiments.run import run_optimization
from fourbar.mechanism import builtin


@pytest.fixture(scope="module")
def hw():
    mech = builtin()
    return mech, hardware_mechanism(mech, counterweight_spec(mech), CounterRotor())


def _random(hm, n, seed=3):
    rng = np.random.default_rng(seed)
    B = hm.bounds
    X = B[:, 0] + rng.random((n, len(B))) * (B[:, 1] - B[:, 0])
    X[:, 0:12:4] *= 0.4  # most disc masses small enough to fit
    X[:, 1:12:4] *= 0.6
    X[rng.random(n) < 0.3, -1] = 0.0  # some without a rotor
    return X


def test_objectives_are_the_machines_own(hw):
    """The regressor product equals the kernels' responses of the physical machine (the
    links with the discs and arms, the rotor and its gear when J_r > 0)."""
    mech, hm = hw
    model = hm.model
    np.testing.assert_allclose(model.objectives(hm.original), mech.model.objectives(mech.original), rtol=1e-12)
    X = _random(hm, 30)
    F = model.objectives(X)
    checked = 0
    for x, f in zip(X, F):
        if not np.all(np.isfinite(f)):
            continue
        s = model.response_series(x, **mech.grid)
        g = np.array([s[n] for n in model.responses])
        np.testing.assert_allclose(f, np.sqrt((g * g).sum(axis=1)) / (g.shape[1] - 1), rtol=1e-11)
        checked += 1
    assert checked >= 10


def test_a_pair_beyond_its_region_is_infeasible(hw):
    mech, hm = hw
    x = hm.original.copy()
    x[8], x[9] = hm.bounds[8, 1], hm.bounds[9, 1]  # the rocker's heaviest discs at the rim
    assert np.all(np.isinf(hm.model.objectives(x)))


def test_the_exact_optimum_is_a_design_of_the_hardware(hw):
    """The cone program's pairs, written as (dm, r, phi, psi) per link and its J_r, are a
    hardware design whose objectives give the program's own value."""
    mech, hm = hw
    r = solve_counterweights(mech, 3, rotor=CounterRotor())
    x = hm.original.copy()
    for k, p in enumerate(hm.hardware.spec.links):
        made = r.parts.get(str(p))
        if not made:
            continue
        front, back = made
        x[4 * k] = front["mass"] + back["mass"]
        x[4 * k + 1] = front["radius"]
        x[4 * k + 2] = 0.5 * (front["angle"] + back["angle"])
        x[4 * k + 3] = 0.5 * abs(front["angle"] - back["angle"])
    x[-1] = r.rotor_inertia
    F = hm.model.objectives(x)
    F0 = mech.model.objectives(mech.original)
    assert float(np.max(F[9:12] / F0[9:12])) == pytest.approx(r.value, abs=1e-9)


@pytest.mark.slow
def test_no_metaheuristic_run_beats_the_certified_bound(hw):
    mech, hm = hw
    res = run_optimization(hm, 3, "cs", 2, evaluations=1525, balanced=True, figures=False)
    c = res["certificate"]
    assert c["design_percent"] <= c["bound_percent"] + 1e-9
    assert c["design_percent"] == pytest.approx(min(res["case_reduction_percent"].values()), abs=1e-9)


@pytest.mark.slow
def test_study_on_the_hardware_reports_the_exact_optimum(tmp_path):
    code = main(
        [
            "study",
            "--counterweights",
            "--counter-rotor",
            "--cases",
            "3",
            "--algorithms",
            "cs",
            "hcsfa",
            "--seeds",
            "2",
            "--evaluations",
            "1025",
            "--balanced",
            "--workers",
            "1",
            "--quiet",
            "--out",
            str(tmp_path),
        ]
    )
    assert code == 0
    report = (tmp_path / "report.md").read_text()
    assert "exact optimum of the same counterweights" in report, [ln for ln in report.splitlines() if "ertif" in ln]
    run = json.loads(next((tmp_path / "runs").rglob("seed*.json")).read_text())
    assert list(run["design"])[:4] == ["dm1", "r1", "phi1", "psi1"] and "J_r" in run["design"]
    assert run["certificate"]["bound_percent"] >= run["certificate"]["design_percent"]


def test_the_rotor_refuses_cases_1_and_2_in_a_study(tmp_path, capsys):
    code = main(["study", "--counter-rotor", "--cases", "1", "3", "--seeds", "1", "--out", str(tmp_path)])
    assert code == 2 and "Cases 1 and 2" in capsys.readouterr().err


def test_the_hardware_box_is_the_exact_programs_set_where_the_plate_caps_the_discs():
    """Small radii: a disc of M_p / 2 would be wider than R_p / 2, so the exact program caps
    the discs' mass below M_p (spec.plate_mass_cap); the hardware's box and feasibility
    keep to the same set, so no hardware design beats the certified bound."""
    mech = builtin()
    spec = counterweight_spec(mech, {"radius": [0.04, 0.1, 0.06]})
    hm = hardware_mechanism(mech, spec)
    assert hm.bounds[8, 1] == pytest.approx(spec.plate_mass_cap(2)) and spec.plate_mass_cap(2) < spec.max_mass[2]
    x = hm.original.copy()
    x[8] = 0.5 * (spec.plate_mass_cap(2) + spec.max_mass[2])  # above the cap, within M_p
    assert np.all(np.isinf(hm.model.objectives(x)))
    exact = solve_counterweights(mech, 3, spec=spec)
    F0 = mech.model.objectives(mech.original)[9:12]
    rng = np.random.default_rng(11)
    B = hm.bounds
    X = B[:, 0] + rng.random((4000, len(B))) * (B[:, 1] - B[:, 0])
    F = hm.model.objectives(X)
    ok = np.all(np.isfinite(F), axis=1)
    assert ok.sum() > 100
    assert np.min(np.max(F[ok, 9:12] / F0, axis=1)) >= exact.bound - 1e-9


@pytest.mark.slow
def test_a_peak_norm_run_is_certified_in_its_own_measure(hw):
    mech, hm = hw
    res = run_optimization(hm, ("F_sh", "M_sh"), "cs", 1, evaluations=1025, balanced=True, figures=False, norm="peak")
    c = res["certificate"]
    assert c["norm"] == "peak" and c["bound_percent"] >= c["design_percent"] - 1e-9
    assert c["design_percent"] == pytest.approx(min(res["case_reduction_percent"].values()), abs=1e-9)
