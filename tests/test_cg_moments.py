"""The one-axis fast path (cell moments, granular_cg.cg.moments) against the direct loops."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from cg_helpers import TWO_SPECIES, contacts, make_snapshot, random_snapshot

from granular_cg.cg.accumulate import Setup, snapshot_sums
from granular_cg.cg.grid import Grid
from granular_cg.cg.kernels import (
    GAUSS,
    HEAVISIDE,
    HEAVISIDE1D,
    LUCY,
    LUCY1D,
    Kernel,
    cdf1,
    psi1,
)
from granular_cg.cg.moments import POLYNOMIAL_1D, stencil


def _setups(snap, stattype, kernel="lucy", w=0.4, n=30, averaging="exact", ranges=None):
    grid = Grid.make(stattype, snap.box_lo, snap.box_hi, snap.periodic, n=n,
                         ranges=ranges or (None, None, None))
    fast = Setup(grid, Kernel.make(kernel, w=w), TWO_SPECIES, averaging=averaging)
    return fast, dataclasses.replace(fast, direct=True)


def _agree(snap, fast, slow, rtol=1e-11):
    assert fast.stencil is not None and slow.stencil is None
    a, b = snapshot_sums(snap, fast), snapshot_sums(snap, slow)
    scale = np.abs(b).max(axis=tuple(range(b.ndim - 1)), keepdims=True)
    scale = np.where(scale > 0, scale, 1.0)
    np.testing.assert_array_less(np.abs(a - b) / scale, rtol)
    assert np.abs(b).max() > 0


@pytest.mark.parametrize("kid", sorted(POLYNOMIAL_1D))
def test_polynomials_are_the_closed_forms(kid):
    R = 0.8
    z = np.linspace(-R, R, 41)[1:-1]
    P = np.polynomial.Polynomial(POLYNOMIAL_1D[kid])
    np.testing.assert_allclose(P(np.abs(z) / R) / R, [psi1(v, kid, R) for v in z],
                               rtol=1e-13, atol=1e-14)
    Q = P.integ()
    np.testing.assert_allclose(0.5 + np.sign(z) * Q(np.abs(z) / R),
                               [cdf1(v, kid, R) for v in z], rtol=1e-13, atol=1e-14)


def test_stencil_rows_reproduce_the_kernel_off_grid():
    R, h = 0.9, 0.07
    st = stencil(LUCY, R, h)
    for delta in (0.0, 0.013, 0.069):
        for row, coef in enumerate(st.psi):
            K = st.psi_lo + row
            got = np.polynomial.polynomial.polyval(delta / R, coef)
            assert got == pytest.approx(psi1(K * h - delta, LUCY, R), abs=1e-13)
        for row, coef in enumerate(st.cdf):
            K = st.cdf_lo + row
            got = np.polynomial.polynomial.polyval(delta / R, coef)
            assert got == pytest.approx(cdf1(K * h - delta, LUCY, R), abs=1e-13)


def test_no_stencil_for_gauss_or_cells_as_wide_as_the_kernel():
    assert stencil(GAUSS, 1.0, 0.05) is None
    assert stencil(LUCY, 0.5, 0.6) is None
    snap = random_snapshot(np.random.default_rng(0))
    fast, _ = _setups(snap, "Z", kernel="gauss")
    assert fast.stencil is None
    cell = dataclasses.replace(_setups(snap, "Z")[0], values="cell")
    assert cell.stencil is None


@pytest.mark.parametrize("stattype", ["X", "Y", "Z"])
@pytest.mark.parametrize("kernel,averaging", [("lucy", "exact"), ("lucy", "kernel1d"),
                                              ("heaviside", "exact"),
                                              ("heaviside", "kernel1d")])
def test_fast_path_equals_direct_loops(stattype, kernel, averaging):
    rng = np.random.default_rng(7)
    kid = {"lucy": (LUCY, LUCY1D), "heaviside": (HEAVISIDE, HEAVISIDE1D)}[kernel]
    assert all(k in POLYNOMIAL_1D for k in kid)
    for seed in range(3):
        snap = random_snapshot(np.random.default_rng(seed), n=60, n_contacts=80)
        fast, slow = _setups(snap, stattype, kernel=kernel, w=0.3 + 0.2 * rng.random(),
                             n=int(rng.integers(20, 60)), averaging=averaging)
        _agree(snap, fast, slow)


def test_fast_path_kernel_wider_than_the_period_and_a_sub_range():
    snap = random_snapshot(np.random.default_rng(3), n=50, n_contacts=60)
    fast, slow = _setups(snap, "X", w=3.0, n=40)  # support 12 > period 4: many images
    _agree(snap, fast, slow)
    fast, slow = _setups(snap, "Z", w=0.3, n=25, ranges=(None, None, (2.0, 3.5)))
    _agree(snap, fast, slow)  # sources below and above the range
    fast, _ = _setups(snap, "X", n=17, ranges=((0.5, 3.0), None, None))
    assert fast.stencil is None  # a periodic axis not tiled by the grid: direct loops


def test_fast_path_near_normal_and_flat_branches():
    x = [[1.0, 1.0, 2.0], [1.9, 1.0, 2.0], [1.0, 2.0, 2.0 + 1e-9], [2.0, 2.0, 2.0 + 0.02],
         [3.0, 1.0, 3.0], [3.0, 1.0, 3.9], [2.1, 1.0, 3.0 + 1e-5]]
    c = contacts([(1, 2), (1, 3), (3, 4), (5, 6), (2, 5), (5, 7)],
                 [[1.0, 0.2, -0.3], [0.5, -1.0, 0.1], [2.0, 0.3, 0.7], [0.1, 0.2, 3.0],
                  [-0.4, 0.6, 0.9], [3.0, 0.1, 0.2]])
    snap = make_snapshot(x, radius=0.5, types=[1, 2, 1, 2, 1, 3, 2], contacts=c)
    fast, slow = _setups(snap, "Z", w=0.3, n=40)
    _agree(snap, fast, slow)


def test_a_force_map_without_a_tangential_or_normal_part_is_flagged():
    """Normal-only forces (pair/local fx fy fz of a granular style) and tangential-only
    forces (p1 p2 p3 alone) give a warning naming the fix; mixed forces none."""
    from granular_cg.cg.accumulate import force_warning

    rng = np.random.default_rng(5)
    x = rng.uniform(0.5, 1.4, (30, 3))  # closer than half the periodic box
    pairs = [(k + 1, k + 2) for k in range(29)]
    n = np.array([(x[a - 1] - x[b - 1]) / np.linalg.norm(x[a - 1] - x[b - 1]) for a, b in pairs])
    t = np.cross(n, [0.3, 0.5, 0.8])
    t /= np.linalg.norm(t, axis=1)[:, None]
    for force, expect in ((2.0 * n, "along the contact normals"),
                          (0.5 * t, "perpendicular to the contact normals"),
                          (2.0 * n + 0.3 * t, None)):
        snap = make_snapshot(x, radius=0.5, types=1, contacts=contacts(pairs, force),
                             timestep=1000)
        msg = force_warning(snap)
        assert (msg is None) if expect is None else (expect in msg), msg
    # at step 0 a fresh start has no tangential history: normal-only forces are physical
    fresh = make_snapshot(x, radius=0.5, types=1, contacts=contacts(pairs, 2.0 * n))
    assert force_warning(fresh) is None
