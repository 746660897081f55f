"""The engine's fast paths against their plain definitions: the cells a point-value source
reaches, and the sparse time weights (numpy only) against dense matrices."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granular_cg.cg.deposit import _span
from granular_cg.cg.timeavg import TimeSpec, Weights, frame_times, weight_matrix


def _midpoint_cells(x, ext_lo, ext_hi, lo, h, n, L, periodic):
    """Every (cell, image) whose midpoint lies in [x + ext_lo, x + ext_hi] (brute force)."""
    images = range(-3, 4) if periodic else [0]
    out = set()
    for k in images:
        xs = x + k * L
        for i in range(n):
            mid = lo + (i + 0.5) * h
            if xs + ext_lo - 1e-12 <= mid <= xs + ext_hi + 1e-12:
                out.add((i, xs))
    return out


@pytest.mark.parametrize("periodic", [False, True])
def test_span_midpoints_are_the_cells_whose_midpoints_the_interval_holds(periodic):
    rng = np.random.default_rng(3)
    lo, n, L = -1.5, 11, 13.5
    h = L / n
    bi = np.zeros(64, np.int64)
    bx = np.zeros(64)
    for _ in range(300):
        x = rng.uniform(lo - 1, lo + L + 1)
        ext_lo, ext_hi = -rng.uniform(0.1, 3.0), rng.uniform(0.1, 3.0)
        m = _span(x, ext_lo, ext_hi, lo, h, n, L, periodic, bi, bx, True)
        got = {(int(bi[q]), float(bx[q])) for q in range(m)}
        want = _midpoint_cells(x, ext_lo, ext_hi, lo, h, n, L, periodic)
        assert {(i, round(s, 9)) for i, s in got} == {(i, round(s, 9)) for i, s in want}
        # every cell the interval touches is a superset (the cell-average mode)
        m_all = _span(x, ext_lo, ext_hi, lo, h, n, L, periodic, bi, bx, False)
        assert m_all >= m


def _dense(spec, times, frames):
    """W[k, s] from the definitions of Sec. 3.3 (rows normalised), for the modes tested."""
    W = np.zeros((len(frames), len(times)))
    for k, T in enumerate(frames):
        if spec.mode == "each":
            W[k, k] = 1.0
        elif spec.mode == "window":
            W[k] = (times >= spec.tmin) & (times <= spec.tmax)
        else:
            W[k] = np.abs(times - T) <= spec.wt + 1e-9
        W[k] /= max(W[k].sum(), 1e-300)
    return W


@pytest.mark.parametrize("spec", [TimeSpec(), TimeSpec(mode="window", tmin=2.0, tmax=6.5),
                                  TimeSpec(mode="moving", wt=1.5)])
def test_weights_match_their_dense_definition(spec):
    times = np.arange(0.0, 10.0, 0.5)
    frames = frame_times(spec, times)
    W = weight_matrix(spec, times, frames)
    np.testing.assert_allclose(W.toarray(), _dense(spec, times, frames), rtol=0, atol=1e-15)
    cols = np.array([3, 0, 7])
    np.testing.assert_array_equal(W[:, cols].toarray(), W.toarray()[:, cols])
    np.testing.assert_array_equal(W[:, 2:9].toarray(), W.toarray()[:, 2:9])
    dense = W.toarray()
    last = [max((s for s in range(dense.shape[1]) if dense[k, s]), default=-1)
            for k in range(dense.shape[0])]
    np.testing.assert_array_equal(W.last_column(), last)


def test_weights_sum_repeated_positions_and_refuse_row_selection():
    W = Weights.from_triplets(np.array([0.25, 0.5, 0.25]), np.array([1, 1, 0]),
                              np.array([2, 2, 0]), (2, 3))
    np.testing.assert_array_equal(W.toarray(), [[0.25, 0, 0], [0, 0, 0.75]])
    assert math.isclose(W.toarray().sum(), 1.0)
    with pytest.raises(IndexError):
        W[0, :]
