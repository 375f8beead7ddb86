"""The objective kernel vectorised across designs (generated/batch.py).

Oracle: the Newton-Euler solve of tests/reference/newton_euler.py (values, and
which designs cannot be assembled at a sample of the grid).  Repeatability: a
design's bits must not depend on the block it is evaluated in, its width (the
narrow blocks for the rest of a population), its lane there,
the population around it (the serial and the parallel branch of the kernel) nor
on the thread count; those tests compare the kernel with itself under a change
that must not matter, never with values it produced as the expected ones.
"""

import subprocess
import sys
from pathlib import Path

import numba
import numpy as np
import pytest

import fourbar
from fourbar.generated import batch
from fourbar.grid import G, time_grid
from tests.helpers import random_designs
from tests.reference import newton_euler

ROOT = Path(__file__).resolve().parent.parent
GRID = time_grid(300.0, 201, 0.2)


def kernel(X, g=G):
    """The raw kernel (no closed-form feasibility mask of fourbar.objectives), (n, 12)."""
    X = np.ascontiguousarray(X, dtype=float)
    _, _, c1, s1, omega = GRID
    out = np.full((len(X), 12), np.nan)
    batch.objectives(X, c1, s1, omega, g, out)
    return out


@pytest.fixture(scope="module")
def probes():
    """Designs of every kind: feasible B1 and B1-wide ones, some that cannot be
    assembled, and rows that are not physical (NaN, a negative mass, a zero length)."""
    rng = np.random.default_rng(141)
    X = np.vstack([fourbar.benchmark.ORIGINAL, random_designs(rng, 9, "b1"), random_designs(rng, 10, "b1-wide")])
    bad = X[:3].copy()
    bad[0, 4] = np.nan
    bad[1, 8] = -0.1
    bad[2, 2] = 0.0
    return np.vstack([X[:5], bad[:1], X[5:12], bad[1:], X[12:]])


NOT_PHYSICAL = (5, 13, 14)  # the rows of ``bad`` among the probes


def test_kernel_follows_the_newton_euler_oracle(probes):
    rng = np.random.default_rng(142)
    X = np.vstack([probes, random_designs(rng, 40, "b1-wide")])
    F = kernel(X)
    assert np.all(np.isinf(F[list(NOT_PHYSICAL)]))
    feasible = infeasible = 0
    for k, (x, f) in enumerate(zip(X, F)):
        if k in NOT_PHYSICAL:
            continue
        try:
            ref = newton_euler.objectives(x)
        except ValueError:  # not assembled at a sample of the grid
            assert np.all(np.isinf(f)), x
            infeasible += 1
            continue
        np.testing.assert_allclose(f, ref, rtol=1e-9)
        feasible += 1
    assert feasible >= 30 and infeasible >= 3  # b1-wide has unassemblable corners


def test_kernel_follows_the_oracle_at_another_gravity(probes):
    F = kernel(probes[:5], g=1.62)
    for x, f in zip(probes[:5], F):
        np.testing.assert_allclose(f, newton_euler.objectives(x, g=1.62), rtol=1e-9)


def test_a_design_has_the_same_bits_in_any_block_and_lane(probes):
    """Each probe alone, then among other designs at offsets that put it in every lane
    of a block, in populations below and above the parallel threshold."""
    rng = np.random.default_rng(143)
    alone = np.vstack([kernel(x[None, :]) for x in probes])
    assert np.isinf(alone).any() and np.isfinite(alone).any()
    big = batch.PARALLEL_MIN_SAMPLES // 201 + 2 * batch.BLOCK
    for offset, after in [(0, 0), (1, 2), (3, 0), (batch.BLOCK - 1, 5), (batch.BLOCK + 2, 1), (17, big)]:
        X = np.vstack([random_designs(rng, offset, "b1-wide"), probes, random_designs(rng, after, "b1-wide")])
        np.testing.assert_array_equal(kernel(X)[offset : offset + len(probes)], alone)
    # through the library: each probe alone and in the population
    F = fourbar.objectives(probes)
    for x, f in zip(probes, F):
        np.testing.assert_array_equal(fourbar.objectives(x), f)


def test_every_block_width_gives_the_same_bits(probes):
    """The narrow blocks (the rest of a population after its full blocks, a lone
    design) against the full block, design by design: the same bits, inf where inf."""
    rng = np.random.default_rng(145)
    X = np.ascontiguousarray(np.vstack([probes, random_designs(rng, 500, "b1-wide"), random_designs(rng, 300, "b1")]))
    _, _, c1, s1, omega = GRID
    full = np.full((len(X), 12), np.nan)
    for k0 in range(0, len(X), batch.BLOCK):
        batch.objective_block(X, k0, c1, s1, omega, G, full)
    assert np.isinf(full).any() and np.isfinite(full).any() and not np.isnan(full).any()
    assert batch.WIDTHS[-1] == batch.BLOCK and len(batch.WIDTHS) > 1
    for w in batch.WIDTHS[:-1]:
        narrow = np.full_like(full, np.nan)
        for k0 in range(0, len(X), w):
            getattr(batch, f"objective_block{w}")(X, k0, c1, s1, omega, G, narrow)
        np.testing.assert_array_equal(narrow, full, err_msg=f"{w} lanes")


def test_a_design_has_the_same_bits_on_one_and_two_threads(probes):
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("numba was started with one thread (NUMBA_NUM_THREADS=1)")
    rng = np.random.default_rng(144)
    X = np.vstack([random_designs(rng, 300, "b1-wide"), probes])  # the parallel branch
    saved = numba.get_num_threads()
    try:
        out = {}
        for threads in (1, 2):
            numba.set_num_threads(threads)
            out[threads] = kernel(X)
    finally:
        numba.set_num_threads(saved)
    np.testing.assert_array_equal(out[1], out[2])
    np.testing.assert_array_equal(out[1][300:], np.vstack([kernel(x[None, :]) for x in probes]))


def test_empty_population():
    assert kernel(np.empty((0, 16))).shape == (0, 12)


def _cpu_flags():
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return set()
    return set(next((l.split(":", 1)[1].split() for l in text.splitlines() if l.startswith("flags")), []))


@pytest.mark.skipif(
    "avx2" not in _cpu_flags() or "fma" not in _cpu_flags(), reason="needs an x86 CPU with AVX2 and FMA"
)
@pytest.mark.slow  # compiles and disassembles the kernels: 7 s
def test_the_hot_loop_is_packed_vector_code():
    """The disassembly of the batch kernel's sample loop: packed FMA, division and
    square root (tools/inspect_vectorisation.py), and no scalar arithmetic."""
    # the environment as conftest leaves it: its PYTHONPATH maps the checkout's src/ and
    # generated/ (src/ alone has no fourbar.generated when the package is not installed editable)
    r = subprocess.run(
        [sys.executable, str(ROOT / "tools" / "inspect_vectorisation.py"), "--json"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    import json

    counts = json.loads(r.stdout)["batch"]["counts"]
    wide = "zmm" if "avx512f" in _cpu_flags() else "ymm"
    for kind in ("fma", "mul", "div", "sqrt"):
        assert counts[kind].get(wide, 0) >= 1, (kind, counts)
        assert counts[kind].get("scalar", 0) == 0, (kind, counts)
    assert counts["fma"][wide] >= 50
