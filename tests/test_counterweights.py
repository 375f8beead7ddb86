"""Counterweights on the real links: the exact cone program, the parts, buildability.

Expected values come from the Newton-Euler oracle (tests/reference/newton_euler.py),
from the Berkof-Lowen force-balance conditions (closed form), from the moments of
solid discs written out here, and from random counterweights; never from the code
under test.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import fourbar
from fourbar import mechanism
from fourbar.balancing.counterweights import CounterweightSpec, buildability, counterweight_spec, solve_counterweights
from fourbar.io import UsageError
from tests.reference import newton_euler as ne
from tests.reference.numeric_regressor import layout_or_reference

MECH = mechanism.builtin("b1")
CASES = {1: fourbar.RESPONSES[:8], 2: fourbar.RESPONSES[:9], 3: ("F_shx", "F_shy", "M_sh")}
F0 = ne.objectives(MECH.original)
LAYOUT = layout_or_reference()
SPEC = counterweight_spec(MECH)


def _idx(names):
    return [fourbar.RESPONSES.index(n) for n in names]


def _phi(x):
    """(m, u, v, I about the base joint) per link (3, 4), written out from the design's definition."""
    a, m, J, d = x[4:7], x[7:10], x[10:13], x[13:16]
    return np.column_stack([m, m * d * np.cos(a), m * d * np.sin(a), J + m * d**2])


def _design(phi):
    m, u, v, inertia = phi.T
    d = np.hypot(u, v) / m
    return np.concatenate([MECH.original[:4], np.arctan2(v, u), m, inertia - m * d**2, d])


def _disc_moments(parts):
    """Solid disc of mass m, centre (r, angle), diameter 2a: (m, m x, m y, m (x^2 + y^2) + m a^2 / 2);
    its arm, a uniform strip of mass A and width b from the joint to the disc's centre:
    (A, A x / 2, A y / 2, A (r^2 / 3 + b^2 / 12))."""
    out = np.zeros(4)
    for q in parts:
        x, y, a = q["radius"] * math.cos(q["angle"]), q["radius"] * math.sin(q["angle"]), q["diameter"] / 2
        out += [q["mass"], q["mass"] * x, q["mass"] * y, q["mass"] * (x * x + y * y) + q["mass"] * a * a / 2]
        A, b, r = q.get("arm_mass", 0.0), q.get("arm_width", 0.0), q["radius"]
        out += [A, A * x / 2, A * y / 2, A * (r * r / 3 + b * b / 12)]
    return out


@pytest.fixture(scope="module")
def optima():
    return {c: solve_counterweights(MECH, c, layout=LAYOUT) for c in (1, 2, 3)}


@pytest.mark.parametrize("case", [1, 2, 3])
def test_optimum_reevaluated_by_newton_euler_is_the_cone_programs_value(optima, case):
    r = optima[case]
    idx = _idx(CASES[case])
    oracle = ne.objectives(r.design)[idx] / F0[idx]
    np.testing.assert_allclose(r.values, oracle, rtol=1e-9)
    assert oracle.max() == pytest.approx(r.solver_value, abs=1e-7)  # the parts realise the inner program's optimum
    # and the branch and bound's lower bound over every pair is within its gap (0.01 points)
    assert r.bound <= oracle.max() + 1e-9 and oracle.max() - r.bound <= 1e-4
    assert r.value <= 1.0 + 1e-8  # no counterweight (the original) is feasible: never worse than it
    np.testing.assert_array_equal(r.design[:4], MECH.original[:4])


@pytest.mark.parametrize("case", [1, 2, 3])
def test_design_is_the_original_plus_the_parts_and_the_parts_fit(optima, case):
    r = optima[case]
    added = _phi(r.design) - _phi(MECH.original)
    if case == 3:
        assert r.parts, "B1's shaking force and moment take counterweights"
    for p in (1, 2, 3):
        parts = r.parts.get(str(p), [])
        np.testing.assert_allclose(added[p - 1], _disc_moments(parts), rtol=1e-9, atol=1e-15)
        # discs and arms within the allowance; each arm B1's bar section (25 x 10 mm steel)
        # from the joint to its disc's centre, disc and arm inside the region
        assert sum(q["mass"] + q["arm_mass"] for q in parts) <= SPEC.max_mass[p - 1] * (1 + 1e-9)
        for q in parts:
            assert q["arm_length"] == q["radius"] and q["arm_width"] == pytest.approx(0.025, rel=1e-12)
            assert q["arm_mass"] == pytest.approx(7850 * 0.025 * 0.01 * q["radius"], rel=1e-12)
            assert q["radius"] + max(q["diameter"], q["arm_width"]) / 2 <= SPEC.radius[p - 1] * (1 + 1e-12)
            # a disc of the plate: its diameter follows from its mass, density and thickness
            assert q["mass"] == pytest.approx(7850 * 0.01 * math.pi * q["diameter"] ** 2 / 4, rel=1e-12)


@pytest.mark.parametrize("arm", [0.0, 7850 * 0.025 * 0.01])  # no arms; arms of B1's bar section
def test_berkof_lowen_force_balance_is_found_with_counterweights_on_links_1_and_3(arm):
    spec = CounterweightSpec(
        (1, 3), (0.5, 0.5, 0.5), (3.0, 3.0, 3.0), arm_mass_per_length=(arm,) * 3, arm_width=(0.025,) * 3
    )
    r = solve_counterweights(MECH, ("F_shx", "F_shy"), spec=spec, layout=LAYOUT)
    F = ne.objectives(r.design)[_idx(("F_shx", "F_shy"))] / F0[_idx(("F_shx", "F_shy"))]
    assert 100 * (1 - F.max()) > 100 - 1e-5
    # Berkof-Lowen with the coupler unchanged: m1 d1 e^{i a1} = m2 L1 (d2 e^{i a2} / L2 - 1),
    # m3 d3 e^{i a3} = -m2 d2 e^{i a2} L3 / L2
    L1, L2, L3 = MECH.original[:3]
    m2, d2, a2 = MECH.original[8], MECH.original[14], MECH.original[5]
    phi = _phi(r.design)
    np.testing.assert_allclose(phi[1], _phi(MECH.original)[1], rtol=1e-12, atol=1e-15)
    z2 = d2 * np.exp(1j * a2)
    assert complex(phi[0, 1], phi[0, 2]) == pytest.approx(m2 * L1 * (z2 / L2 - 1), abs=1e-6)
    assert complex(phi[2, 1], phi[2, 2]) == pytest.approx(-m2 * z2 * L3 / L2, abs=1e-6)
    # the design is the parts': discs and, with them, their arms
    for p in (1, 3):
        np.testing.assert_allclose(
            phi[p - 1] - _phi(MECH.original)[p - 1], _disc_moments(r.parts[str(p)]), rtol=1e-9, atol=1e-15
        )
        assert all(q["arm_mass"] == pytest.approx(arm * q["radius"], rel=1e-12) for q in r.parts[str(p)])


def test_default_counterweights_cannot_reach_berkof_lowen_on_the_rocker():
    # the rocker needs |du3| = m2 d2 L3/L2 + m3 d3 = 0.206 kg m from at most 0.883 kg within
    # 0.3 m; the ideal limit (any counterweight of any shape in the regions, a superset of
    # the pairs on arms) does not cancel the shaking force, so no pair of discs on arms does
    r = solve_counterweights(MECH, ("F_shx", "F_shy"), ideal=True, layout=LAYOUT)
    assert r.bound > 1e-3


@pytest.fixture(scope="module")
def ideal3():
    return solve_counterweights(MECH, 3, ideal=True, layout=LAYOUT)


def _point_pair(dphi):
    """Two point masses (mass, x, y) with the moments dphi = (dm, du, dv, dI): c +- s n (the docs' proof)."""
    dm, du, dv, dI = dphi
    if dm <= 0:
        return []
    c = np.array([du, dv]) / dm
    n = np.array([-c[1], c[0]]) / np.linalg.norm(c) if np.linalg.norm(c) > 0 else np.array([0.0, 1.0])
    s = math.sqrt(max(dI / dm - c @ c, 0.0))
    return [(dm / 2, *(c + s * n)), (dm / 2, *(c - s * n))]


@settings(max_examples=30, deadline=None)
@given(st.floats(0.0, 0.3), st.lists(st.floats(0.0, 1.0), min_size=18, max_size=18))
def test_no_random_point_masses_in_the_regions_beat_the_ideal_optimum(ideal3, share, unit):
    # per link: the optimum's two point masses scaled by (1 - share), plus two random point
    # masses of share * M_p / 2 at most each, anywhere in the disc of radius R_p
    u = np.asarray(unit).reshape(3, 2, 3)
    phi = _phi(MECH.original)
    for p in range(3):
        masses = [(m * (1 - share), x, y) for m, x, y in _point_pair(ideal3.added[p])]
        for mass, rad, ang in u[p]:
            r, t = math.sqrt(rad) * SPEC.radius[p], 2 * math.pi * ang
            masses.append((share * mass * SPEC.max_mass[p] / 2, r * math.cos(t), r * math.sin(t)))
        for m, x, y in masses:
            assert math.hypot(x, y) <= SPEC.radius[p] * (1 + 1e-9)
            phi[p] += [m, m * x, m * y, m * (x * x + y * y)]
    idx = _idx(CASES[3])
    assert np.max(ne.objectives(_design(phi))[idx] / F0[idx]) >= ideal3.bound - 1e-9


def test_ideal_limit_is_at_least_as_good_as_the_plate_parts(optima):
    for c in (1, 2, 3):
        ideal = solve_counterweights(MECH, c, ideal=True, layout=LAYOUT)
        assert ideal.bound <= optima[c].value + 1e-9


def test_weighted_mode_minimises_the_weighted_sum():
    # discs without arms (arm_mass_per_length 0): the shaking moment alone takes 1000 boxes
    # with arms and leaves a gap of 0.07 points; the weighted program is the same
    import dataclasses

    bare = dataclasses.replace(SPEC, arm_mass_per_length=(0.0,) * 3, arm_width=(0.0,) * 3)
    w = np.array([0.0, 0.0, 1.0])  # the shaking moment alone
    r = solve_counterweights(MECH, 3, balanced=False, weights=w, layout=LAYOUT, spec=bare)
    b = solve_counterweights(MECH, 3, layout=LAYOUT, spec=bare)
    idx = _idx(CASES[3])
    assert r.value == pytest.approx((ne.objectives(r.design)[idx] / F0[idx]) @ w, rel=1e-9)
    assert r.values[2] <= b.values[2] + 1e-9


# ---------------------------------------------------------------- the [counterweights] table


def test_table_defaults_are_all_links_their_lengths_and_one_and_a_half_masses():
    s = counterweight_spec(MECH, {})
    assert s.links == (1, 2, 3)
    assert s.radius == (0.10, 0.40, 0.30)
    np.testing.assert_allclose(s.max_mass, [1.5 * 0.19625, 1.5 * 0.785, 1.5 * 0.58875])
    assert (s.density, s.thickness) == (7850.0, 0.01)


def test_table_values_and_errors():
    s = counterweight_spec(MECH, {"links": [3, 1], "radius": 0.2, "max_mass": [1, 0, 2], "density": 2700})
    assert s.links == (1, 3) and s.radius == (0.2,) * 3 and s.max_mass == (1.0, 0.0, 2.0)
    with pytest.raises(UsageError, match="unknown key 'radious'.*'radius'"):
        counterweight_spec(MECH, {"radious": 0.2})
    with pytest.raises(UsageError, match="max_mass"):
        counterweight_spec(MECH, {"max_mass": [1, 2]})
    with pytest.raises(UsageError, match="links"):
        counterweight_spec(MECH, {"links": [4]})
    with pytest.raises(UsageError, match="thickness"):
        counterweight_spec(MECH, {"thickness": -1})


# ---------------------------------------------------------------- buildability


def _with_link(phi_link, p):
    phi = _phi(MECH.original)
    phi[p - 1] = phi_link
    return _design(phi)


def test_buildability_of_the_original_and_of_hand_made_designs():
    b = buildability(MECH.original, MECH)
    assert b["buildable"] and all(not v["parts"] for v in b["links"].values())
    phi3 = _phi(MECH.original)[2]
    # lighter rocker
    b = buildability(_with_link(phi3 * [0.5, 0.5, 0.5, 0.5], 3), MECH)
    assert not b["buildable"] and "lighter" in b["links"]["3"]["reason"]
    # a point mass of 0.2 kg at 0.1 m behind O4: reachable, but only by an ideal distribution
    point = phi3 + [0.2, -0.02, 0.0, 0.2 * 0.01]
    b = buildability(_with_link(point, 3), MECH)
    assert b["links"]["3"]["buildable"] and b["links"]["3"]["plate_reason"] and not b["links"]["3"]["parts"]
    # the same mass and mass centre with less inertia than the point mass gives
    b = buildability(_with_link(point - [0, 0, 0, 1e-4], 3), MECH)
    assert "inertia below" in b["links"]["3"]["reason"]
    # 0.1 kg at 0.5 m (rms), beyond R3 = 0.3 m
    b = buildability(_with_link(phi3 + [0.1, 0.0, 0.0, 0.1 * 0.25], 3), MECH)
    assert "outside the region" in b["links"]["3"]["reason"]
    # a change of length
    x = MECH.original.copy()
    x[2] *= 1.05
    link = buildability(x, MECH)["links"]["3"]
    assert link["why"] == ["length"] and "length" in link["reason"]


def test_buildability_of_a_disc_pair_gives_parts_that_rebuild_it():
    m, a = 0.3, math.sqrt(0.15 / (math.pi * 78.5))  # two discs of 0.15 kg of 10 mm steel
    arm = 7850 * 0.025 * 0.01 * 0.12  # each on an arm of B1's bar section, 0.12 m long
    parts = [
        {
            "mass": 0.15,
            "radius": 0.12,
            "angle": math.pi + s * 0.2,
            "diameter": 2 * a,
            "arm_mass": arm,
            "arm_width": 0.025,
        }
        for s in (1, -1)
    ]
    x = _with_link(_phi(MECH.original)[2] + _disc_moments(parts), 3)
    link = buildability(x, MECH)["links"]["3"]
    assert link["buildable"] and link["plate_reason"] is None
    np.testing.assert_allclose(_disc_moments(link["parts"]), _disc_moments(parts), rtol=1e-9, atol=1e-12)
    assert sum(q["mass"] for q in link["parts"]) == pytest.approx(m)
    assert [q["radius"] for q in link["parts"]] == pytest.approx([0.12, 0.12], rel=1e-9)


def test_table3_row_says_which_links_are_not_buildable_and_why():
    from fourbar.experiments.reproduce import table3

    lighter = MECH.original.copy()
    lighter[9] *= 0.5  # m3 halved, J3 and d3 kept
    base = {
        "case": 3,
        "algorithm": "cs",
        "bounds": "b1",
        "objective_names": list(CASES[3]),
        "reduction_percent": {n: 0.0 for n in fourbar.RESPONSES},
        "evaluations": 1,
        "wall_time_s": 0.0,
    }
    results = [
        ("a", {**base, "buildability": buildability(MECH.original, MECH)}),
        ("b", {**base, "buildability": buildability(lighter, MECH)}),
        ("c", base),
    ]
    md, csv_text = table3(results)
    row = next(line for line in md.splitlines() if line.startswith("| buildable by counterweights"))
    assert row == "| buildable by counterweights | yes | no (3: lighter) | n/a |"
    assert "buildable by counterweights,yes,no (3: lighter),n/a" in csv_text


@pytest.mark.slow  # a branch and bound, then 4000 random pairs and a local search: 5 s
def test_no_pair_on_arms_in_the_regions_beats_the_certified_bound():
    """B1 Case 3, the default table: random pairs of identical plate discs, each on its
    own arm of B1's bar section from the joint (both arms as long, the discs anywhere on
    that circle, disc and arm inside R_p, discs and arms within M_p), then a local search
    from the best, never beat the branch and bound's lower bound; and the reported parts
    are one such pair."""
    r = solve_counterweights(MECH, 3, layout=LAYOUT)
    assert 100 * (1 - r.value) > 13.0 and r.value - r.bound <= 1e-4
    sigma, lam, b = SPEC.sigma, 7850 * 0.025 * 0.01, 0.025
    rng = np.random.default_rng(2024)
    phi0 = _phi(MECH.original)

    def parts_of(pr):
        """(dm, r, angle 1, angle 2) -> the two discs on their arms (the dicts of result.json)."""
        dm, rad, t1, t2 = pr
        a = math.sqrt(max(dm, 0.0) / 2 / (math.pi * sigma))
        return [
            {"mass": dm / 2, "radius": rad, "angle": t, "diameter": 2 * a, "arm_mass": lam * rad, "arm_width": b}
            for t in (t1, t2)
        ]

    def designs(pairs):
        """pairs (n, 3, 4): per link (disc mass, arm length, angle 1, angle 2) -> designs (n, 16)."""
        return np.array([_design(phi0 + np.array([_disc_moments(parts_of(pr[p])) for p in range(3)])) for pr in pairs])

    def inside(trial):
        ok = np.ones(len(trial), bool)
        for p in range(3):
            dm, rad = trial[:, p, 0], trial[:, p, 1]
            a = np.sqrt(np.clip(dm, 0, None) / 2 / (math.pi * sigma))
            ok &= (dm >= 0) & (rad >= 0) & (dm + 2 * lam * rad <= SPEC.max_mass[p])
            ok &= rad + np.maximum(a, b / 2) <= SPEC.radius[p]
        return ok

    def draw(n):
        pairs = np.zeros((n, 3, 4))
        for p in range(3):
            pairs[:, p, 0] = SPEC.max_mass[p] * rng.random(n)
            pairs[:, p, 1] = SPEC.radius[p] * rng.random(n)
            pairs[:, p, 2:] = 2 * math.pi * rng.random((n, 2))
        return pairs[inside(pairs)]

    def worst(X):
        return (fourbar.objectives(X)[:, _idx(CASES[3])] / F0[_idx(CASES[3])]).max(axis=1)

    def local(best, best_value):
        """Random moves that keep every pair inside, smaller and smaller, kept when better."""
        scale = np.array([[SPEC.max_mass[p], SPEC.radius[p], 1.0, 1.0] for p in range(3)])
        for step in np.geomspace(0.1, 1e-4, 14):
            for _ in range(4):
                trial = best + step * rng.standard_normal((200, 3, 4)) * scale
                trial = trial[inside(trial)]
                if len(trial):
                    v = worst(designs(trial))
                    if v.min() < best_value:
                        best_value, best = float(v.min()), trial[int(np.argmin(v))]
        return best, best_value

    pairs = draw(4000)
    values = worst(designs(pairs))
    starts = [(pairs[int(np.argmin(values))], float(values.min()))]
    reported = np.zeros((3, 4))
    for p, parts in r.parts.items():
        q1, q2 = parts
        assert q1["radius"] == q2["radius"] and q1["arm_mass"] == pytest.approx(lam * q1["radius"], rel=1e-12)
        reported[int(p) - 1] = [q1["mass"] + q2["mass"], q1["radius"], q1["angle"], q2["angle"]]
    assert inside(reported[None] * [1, 1 - 1e-12, 1, 1])[0]
    starts.append((reported, float(worst(designs(reported[None]))[0])))
    assert starts[1][1] == pytest.approx(r.value, abs=1e-9)
    best, best_value = min((local(*s) for s in starts), key=lambda bv: bv[1])
    oracle = (ne.objectives(designs(best[None])[0])[_idx(CASES[3])] / F0[_idx(CASES[3])]).max()
    assert oracle == pytest.approx(best_value, rel=1e-9)
    assert best_value >= r.bound - 1e-9  # no pair found beats the certified bound


def test_without_arms_the_pairs_are_the_discs_alone():
    """arm_mass_per_length = 0: the pairs of discs of before the arms (B1 Case 3: 22.02 %,
    against 13.6 % with arms of B1's bar section: the arms' mass costs that much)."""
    import dataclasses

    bare = dataclasses.replace(SPEC, arm_mass_per_length=(0.0,) * 3, arm_width=(0.0,) * 3)
    r = solve_counterweights(MECH, 3, spec=bare, layout=LAYOUT)
    assert r.value - r.bound <= 1e-4 and 100 * (1 - r.value) > 22.0
    for parts in r.parts.values():
        assert all(q["arm_mass"] == 0 for q in parts)
    phi = _phi(MECH.original) + np.array([_disc_moments(r.parts.get(str(p), [])) for p in (1, 2, 3)])
    v = ne.objectives(_design(phi))[_idx(CASES[3])] / F0[_idx(CASES[3])]
    assert v.max() == pytest.approx(r.value, abs=1e-9)


def _oracle_peaks(x, names):
    """max over the samples of |f| (a magnitude's of sqrt(X^2 + Y^2)), by the Newton-Euler oracle."""
    s = ne.responses(x)
    pairs = {"F_sh": ("F_shx", "F_shy"), **{f"F_O{i}": (f"X_O{i}", f"Y_O{i}") for i in range(1, 5)}}
    return np.array(
        [np.max(np.hypot(*(s[c] for c in pairs[n]))) if n in pairs else np.max(np.abs(s[n])) for n in names]
    )


@pytest.mark.parametrize("case", [pytest.param(("F_shx", "F_shy", "M_sh"), marks=pytest.mark.slow), ("F_sh", "M1")])
def test_peak_optimum_is_its_oracle_peaks_and_no_paper_optimum_has_lower_peaks(case):
    # the peak optimum over IDEAL is the least max of peak ratios over IDEAL: the F_j
    # optimum (also in IDEAL) cannot have a lower one, and random point masses neither
    r = solve_counterweights(MECH, case, ideal=True, norm="peak", layout=LAYOUT)
    p0 = _oracle_peaks(MECH.original, case)
    assert r.values == pytest.approx(_oracle_peaks(r.design, case) / p0, rel=1e-9)
    assert r.bound <= r.value + 1e-9 and r.value == pytest.approx(r.bound, abs=1e-7)
    paper = solve_counterweights(MECH, case, ideal=True, norm="paper", layout=LAYOUT)
    assert np.max(_oracle_peaks(paper.design, case) / p0) >= r.bound - 1e-9
    rng = np.random.default_rng(7)
    for _ in range(8):
        phi = _phi(MECH.original)
        for p in range(3):
            for m, x, y in _point_pair(r.added[p]):
                k = rng.uniform(0.9, 1.0)
                phi[p] += [k * m, k * m * x, k * m * y, k * m * (x * x + y * y)]
        assert np.max(_oracle_peaks(_design(phi), case) / p0) >= r.bound - 1e-9


@pytest.mark.slow
def test_peak_plate_pairs_are_certified_and_rebuilt_by_their_discs():
    case = ("F_shx", "F_shy", "M_sh")
    r = solve_counterweights(MECH, case, norm="peak", layout=LAYOUT)
    ideal = solve_counterweights(MECH, case, ideal=True, norm="peak", layout=LAYOUT)
    phi = _phi(MECH.original) + np.array([_disc_moments(r.parts.get(str(p), [])) for p in (1, 2, 3)])
    v = _oracle_peaks(_design(phi), case) / _oracle_peaks(MECH.original, case)
    assert v == pytest.approx(r.values, rel=1e-7)
    assert ideal.bound - 1e-9 <= r.bound <= r.value <= r.bound + 1e-4 + 1e-9


@pytest.mark.slow  # three branch and bounds of up to 1000 boxes: 40 s
def test_a_solve_depends_on_its_data_only_not_on_what_ran_before():
    # the cached programs are re-solved from scratch (no warm start from the last answer):
    # with warm starts, F_sh with M1 gave 0.7858 % after F_shx with F_shy and 0.7904 %
    # without it (Dec 20), in the same process
    first = solve_counterweights(MECH, ("F_sh", "M1"), layout=LAYOUT)
    solve_counterweights(MECH, ("F_shx", "F_shy"), layout=LAYOUT)
    again = solve_counterweights(MECH, ("F_sh", "M1"), layout=LAYOUT)
    np.testing.assert_array_equal(first.design, again.design)
    assert (first.value, first.bound, first.boxes) == (again.value, again.bound, again.boxes)
