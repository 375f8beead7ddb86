"""The generated Numba kernels against the SymPy expressions they were printed from,
and against the independent Newton-Euler solve; generated/ must not be stale."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import fourbar
from derive import kinematics
from derive.linkages import fourbar as linkage
from derive.symbols import DESIGN, RESPONSES, STATE, ddth1, dth1, g
from tests.helpers import amplitude_error, random_designs
from tests.reference import newton_euler

ROOT = Path(__file__).resolve().parent.parent


@pytest.fixture(scope="module")
def sympy_chain(derivation):
    """The whole chain lambdified with NumPy: positions, rates, responses."""
    pos = linkage.positions()
    f_pos = sp.lambdify([DESIGN, linkage.c1, linkage.s1], [pos[k] for k in ("c2", "s2", "c3", "s3")])
    rates = kinematics.rates(linkage)
    syms = [linkage.c1, linkage.s1, linkage.c2, linkage.s2, linkage.c3, linkage.s3]
    f_vel = sp.lambdify([DESIGN, syms, dth1], [rates[s] for s in STATE[4:6]])
    f_acc = sp.lambdify([DESIGN, syms, dth1, ddth1, STATE[4], STATE[5]], [rates[s] for s in STATE[7:9]])
    f_dyn = sp.lambdify([DESIGN, STATE, g], [derivation.responses[r] for r in RESPONSES])

    def run(x, t1, w1, gg=9.81):
        c1, s1 = np.cos(t1), np.sin(t1)
        c2, s2, c3, s3 = f_pos(x, c1, s1)
        cs = [c1, s1, c2, s2, c3, s3]
        w2, w3 = f_vel(x, cs, w1)
        e2, e3 = f_acc(x, cs, w1, 0.0, w2, w3)
        th2, th3 = np.arctan2(s2, c2), np.arctan2(s3, c3)
        z = np.zeros_like(t1)
        out = f_dyn(x, [t1, th2, th3, w1 + z, w2, w3, z, e2, e3], gg)
        return np.array([np.broadcast_to(o, t1.shape) for o in out]), np.array([w2, w3, e2, e3])

    return run


def test_kernels_match_lambdified_sympy(sympy_chain):
    rng = np.random.default_rng(12)
    worst = 0.0
    checked = 0
    for box in ("b1", "b1-wide"):
        for x in random_designs(rng, 10, box):
            try:
                got = fourbar.responses(x)
            except fourbar.InfeasibleDesign:
                continue
            checked += 1
            want, rates = sympy_chain(x, got["theta1"], 10 * np.pi)
            have = np.array([got[r] for r in RESPONSES])
            worst = max(
                worst,
                amplitude_error(have, want).max(),
                amplitude_error(np.array([got[k] for k in ("omega2", "omega3", "epsilon2", "epsilon3")]), rates).max(),
            )
    assert checked >= 15  # most of the 20 designs assemble; skipping them all must fail
    assert worst < 1e-12


def test_responses_match_newton_euler_reference():
    rng = np.random.default_rng(2026)
    checked = rejected = 0
    for box in ("b1", "b1-wide"):
        for x in random_designs(rng, 15, box):
            try:
                ref = newton_euler.responses(x)
            except ValueError:
                # the reference cannot assemble it: the library must reject it too
                with pytest.raises(fourbar.InfeasibleDesign, match="cannot be assembled"):
                    fourbar.responses(x)
                assert np.all(np.isinf(fourbar.objectives(x)))
                rejected += 1
                continue
            got = fourbar.responses(x)
            for k in ("theta2", "theta3"):
                np.testing.assert_allclose(np.cos(got[k]), np.cos(ref[k]), atol=1e-12)
                np.testing.assert_allclose(np.sin(got[k]), np.sin(ref[k]), atol=1e-12)
            err = amplitude_error(np.array([got[r] for r in RESPONSES]), np.array([ref[r] for r in RESPONSES]))
            assert err.max() < 1e-9, dict(zip(RESPONSES, err))
            F = fourbar.objectives(x)
            np.testing.assert_allclose(F, newton_euler.objectives(x), rtol=1e-9)
            checked += 1
    assert checked >= 15 and rejected >= 1  # b1-wide has unassemblable corners


def test_objectives_population_equals_row_by_row():
    rng = np.random.default_rng(4)
    X = random_designs(rng, 64, "b1-wide")
    F = fourbar.objectives(X)
    assert F.shape == (64, 12)
    for x, f in zip(X, F):
        assert np.array_equal(fourbar.objectives(x), f)
    assert not np.isnan(F).any()


def test_generated_is_not_stale_quick():
    r = subprocess.run([sys.executable, "-m", "derive", "--check"], cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


@pytest.mark.slow
def test_generated_is_byte_identical_on_regeneration(tmp_path):
    # A different hash seed too: the output must not depend on set ordering.
    env = dict(os.environ, PYTHONHASHSEED="12345")
    r = subprocess.run(
        [sys.executable, "-m", "derive", "--out", str(tmp_path)], cwd=ROOT, capture_output=True, text=True, env=env
    )
    assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted(
        p.name for p in (ROOT / "generated").iterdir() if p.is_file() and not p.name.endswith((".nbi", ".nbc"))
    )
    for name in names:
        assert (tmp_path / name).read_bytes() == (ROOT / "generated" / name).read_bytes(), name


def test_check_detects_stale_output(tmp_path):
    import shutil

    out = tmp_path / "gen"
    shutil.copytree(ROOT / "generated", out, ignore=shutil.ignore_patterns("__pycache__"))
    (out / "manifest.json").write_text('{"inputs_sha256": "0"}')
    r = subprocess.run(
        [sys.executable, "-m", "derive", "--check", "--out", str(out)], cwd=ROOT, capture_output=True, text=True
    )
    assert r.returncode == 1 and "stale" in r.stderr
    before = (out / "manifest.json").read_text()
    assert before == '{"inputs_sha256": "0"}'  # --check never rewrites


def _derivation_with(expr_of_response):
    """A stand-in derivation whose responses are ``expr_of_response(name)``."""
    from derive.kane import Derivation

    responses = {r: expr_of_response(r) for r in RESPONSES}
    return Derivation(responses=responses, open_form={})


def test_derive_fails_naming_a_symbol_the_kernel_does_not_define(monkeypatch, tmp_path, capsys):
    """An expression with a symbol that is neither a kernel input nor a statement
    must stop `python -m derive` with the symbol's name, before anything is written
    (it would otherwise surface as a NameError when Numba compiles the kernel)."""
    import derive.kane
    from derive.__main__ import main

    m1, zeta = DESIGN[7], sp.Symbol("zeta_unknown", real=True)
    fake = _derivation_with(lambda r: zeta * m1 if r == "M_sh" else m1 * g)
    monkeypatch.setattr(derive.kane, "derive", lambda linkage: fake)
    out = tmp_path / "gen"
    assert main(["--out", str(out)]) == 1
    err = capsys.readouterr().err
    assert "zeta_unknown" in err and "M_sh" in err, err
    assert not out.exists()


def test_statement_order_rejects_unknown_symbols_and_cycles():
    from derive.codegen import DeriveError, order_statements

    a, b, c, u = sp.symbols("a b c u_unknown")
    assert order_statements([(b, a + c), (c, 2 * a)], {a}) == [(c, 2 * a), (b, a + c)]
    with pytest.raises(DeriveError, match="u_unknown"):
        order_statements([(b, a + u)], {a})
    with pytest.raises(DeriveError, match="cyclic"):
        order_statements([(b, c + a), (c, b)], {a})
