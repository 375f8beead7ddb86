"""The counter-rotor's responses against an independent Newton-Euler oracle and the laws
of mechanics (expected values from them, not from the code)."""

import numpy as np
import pytest

import fourbar
from fourbar.counter_rotor import CounterRotor, parse_counter_rotor, with_rotor
from fourbar.design import InfeasibleDesign
from fourbar.io import UsageError
from tests.helpers import amplitude_error, random_designs
from tests.reference import counter_rotor_newton_euler as oracle
from tests.reference import newton_euler

G = 9.81


def _cases(n_designs=6, seed=7):
    """(design, rotor, J_r) triples: random B1-box designs that turn, random rotors."""
    rng = np.random.default_rng(seed)
    out = []
    for x in random_designs(rng, 40):
        try:
            fourbar.responses(x)
        except InfeasibleDesign:
            continue
        rotor = CounterRotor(
            ratio=float(rng.uniform(-3.0, -0.3)),
            pitch_radius=float(rng.uniform(0.02, 0.1)),
            direction=float(rng.uniform(-180, 180)),
            pressure_angle=float(rng.uniform(14.5, 25.0)),
            diameter=float(rng.uniform(0.1, 0.4)),
        )
        out.append((x, rotor, float(rng.uniform(1e-3, 0.1))))
        if len(out) == n_designs:
            break
    return out


@pytest.fixture(scope="module")
def cases():
    return _cases()


def _oracle(x, s, rotor, J):
    th = [s["theta1"], s["theta2"], s["theta3"]]
    omega = 2 * np.pi * 300 / 60
    dth = [np.full_like(s["theta1"], omega), s["omega2"], s["omega3"]]
    ddth = [np.zeros_like(s["theta1"]), s["epsilon2"], s["epsilon3"]]
    k = newton_euler.kinematics(x, s["theta1"], omega)  # the oracle's own kinematics
    th, dth, ddth = (
        [k[f"theta{i}"] for i in (1, 2, 3)],
        [k[f"dtheta{i}"] for i in (1, 2, 3)],
        [k[f"ddtheta{i}"] for i in (1, 2, 3)],
    )
    spec = {
        "Jr": J,
        "mr": rotor.mass(J),
        "k": rotor.ratio,
        "r3": rotor.pitch_radius,
        "beta": np.radians(rotor.direction),
        "alpha": np.radians(rotor.pressure_angle),
    }
    return oracle.solve_with_rotor(x, th, dth, ddth, spec, G)


def test_every_response_with_a_rotor_matches_newton_euler(cases):
    for x, rotor, J in cases:
        s = with_rotor(fourbar.responses(x), x, rotor, J, G)
        ref = _oracle(x, s, rotor, J)
        for j, name in enumerate(oracle.RESPONSES):
            assert amplitude_error(s[name], ref[j]) < 1e-9, name


def test_the_rotor_changes_the_responses_it_must(cases):
    """Not a vacuous agreement: the rotor moves M1, the O4 reaction and M_sh by much."""
    for x, rotor, J in cases:
        s0 = fourbar.responses(x)
        s = with_rotor(s0, x, rotor, J, G)
        for name in ("M1", "X_O4", "M_sh"):
            assert np.max(np.abs(s[name] - s0[name])) > 1e-3 * np.max(np.abs(s0[name])), name


def test_power_balance_includes_the_rotor_kinetic_energy(cases):
    """M1 omega = d(T + V)/dt with T the links' and 1/2 J_r (k th3')^2: the rotor's share of
    the motor's power is J_r k^2 th3' th3'' (the links' share is tests/test_physics.py's)."""
    omega = 2 * np.pi * 300 / 60
    for x, rotor, J in cases:
        s0 = fourbar.responses(x)
        s = with_rotor(s0, x, rotor, J, G)
        n = len(s["t"])
        E = 0.5 * J * (rotor.ratio * s["omega3"]) ** 2
        dt = s["t"][1] - s["t"][0]
        dE = np.gradient(E, dt, edge_order=2)
        # with 201 samples the differences are coarse: compare against the exact rate too
        exact = J * rotor.ratio**2 * s["omega3"] * s["epsilon3"]
        assert amplitude_error(dE[2:-2], exact[2:-2]) < 5e-3
        np.testing.assert_allclose((s["M1"] - s0["M1"]) * omega, exact, atol=1e-9 * np.max(np.abs(exact)))
        assert n == 201


def test_frame_balance_with_the_rotor(cases):
    """Newton's third law on the frame: the shaking force is the bearings' forces (O1, O4,
    the rotor's) less the weights, and the rotor's centre being still, it is the four-bar's;
    the shaking moment gains -k J_r th3''."""
    for x, rotor, J in cases:
        s0 = fourbar.responses(x)
        s = with_rotor(s0, x, rotor, J, G)
        M = x[7:10].sum() + rotor.mass(J)
        np.testing.assert_allclose(s["F_shx"], -(s["X_O1"] + s["X_O4"] + s["X_R"]), atol=1e-10)
        np.testing.assert_allclose(s["F_shy"], -(s["Y_O1"] + s["Y_O4"] + s["Y_R"]) + G * M, atol=1e-10)
        np.testing.assert_allclose(s["F_shx"], s0["F_shx"], atol=1e-12)
        np.testing.assert_allclose(s["M_sh"], s0["M_sh"] - rotor.ratio * J * s["epsilon3"], atol=1e-10)


def test_mesh_force_loads_the_rotor_axis_along_the_line_of_action(cases):
    """The rotor's bearing carries the mesh force and the rotor's weight: |F_R + m_r g y|
    = |F_t| / cos(pressure angle), and the torque F_t r_r spins the rotor."""
    for x, rotor, J in cases:
        s = with_rotor(fourbar.responses(x), x, rotor, J, G)
        push = np.hypot(s["X_R"], s["Y_R"] - rotor.mass(J) * G)
        np.testing.assert_allclose(push, np.abs(s["F_t"]) / np.cos(np.radians(rotor.pressure_angle)), rtol=1e-10)
        np.testing.assert_allclose(
            -s["F_t"] * rotor.rotor_pitch_radius, J * rotor.ratio * s["epsilon3"], atol=1e-10 * J * 1e3
        )


def test_counter_rotor_table_errors():
    where = "m.toml"
    with pytest.raises(UsageError, match="idler"):
        parse_counter_rotor({"ratio": 1.0}, where)
    with pytest.raises(UsageError, match="constant crank"):
        parse_counter_rotor({"link": 1}, where)
    with pytest.raises(UsageError, match="did you mean 'ratio'"):
        parse_counter_rotor({"ration": -1}, where)
    with pytest.raises(UsageError, match="pitch_radius"):
        parse_counter_rotor({"pitch_radius": -0.1}, where)
    r = parse_counter_rotor({"ratio": -2, "pitch_radius": 0.04}, where)
    assert r.rotor_pitch_radius == pytest.approx(0.02)
    assert r.axis(0.35) == pytest.approx((0.35 + 0.06, 0.0))


@pytest.mark.slow
def test_the_derivation_gives_the_laws_of_a_still_centred_rotor():
    """derive/'s columns, symbolically: a rotor whose centre does not move adds nothing to
    the shaking force and -k J_r th3'' to the shaking moment; its mesh force is the rotor's
    torque over its pitch radius; the motor pays J_r k^2 th3'' th3'/th1' (power)."""
    import sympy as sp

    from derive import counter_rotor as cr
    from derive.kane import derive
    from derive.linkages import fourbar as fb

    A, B = cr.rotor_columns(cr.derive_with_rotor(), derive(fb).responses)
    assert A["F_shx"] == 0 and A["F_shy"] == 0 and B["F_shx"] == 0 and B["F_shy"] == 0
    assert sp.simplify(A["M_sh"] + cr.k * fb.ddth3) == 0
    assert sp.simplify(A["F_t"] * cr.r_r + cr.k * fb.ddth3) == 0
    assert B["Y_R"] == fb.g and all(B[n] == 0 for n in B if n != "Y_R")
    # power: M1's column times th1' equals k^2 th3' th3'' on the loop's rates
    c2, s2, c3, s3 = fb.c2, fb.s2, fb.c3, fb.s3
    L1, L3 = fb.L1, fb.L3
    rate3 = L1 * fb.dth1 * (fb.s1 * c2 - fb.c1 * s2) / (L3 * (c2 * s3 - c3 * s2))  # from the loop closure
    assert sp.simplify(A["M1"] * fb.dth1 - cr.k**2 * rate3 * fb.ddth3) == 0
