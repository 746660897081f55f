"""Exact deposits on one resolved axis by cell moments, for piecewise-polynomial kernels.

On a grid with one resolved axis (stattype X, Y or Z) every field is a sum of kernel values
psi1(z_q - p) at the cell midpoints z_q = lo + (q + 1/2) h (particles, contact points: Eqs.
3.13, 3.19, 3.40 and the drag and traction sums) or of differences of its integral cdf1
(the exact branch-line integrals of the contact stress, Eq. 3.37: chi = (C(u) - C(u - b))/b,
docs/science.md sec. 2). For Lucy and Heaviside kernels psi1 is a polynomial P(|z|/R)/R on
|z| < R, so a source at p = z_c + delta (c the midpoint just below p, 0 <= delta < h) gives
cell c + K the value

    psi1(K h - delta) = sum_j S[K, j] (delta/R)^j,

a polynomial in delta with coefficients that depend on K only (the sign of z - p is fixed by
K). Summing over sources therefore needs, per cell, only the moments sum a (delta/R)^j of the
sources' amounts ``a``; the field is the discrete convolution of those moments with the
coefficient table S. The work per source drops from (2R/h) cells to (degree + 1) moments, and
the result is the same sum rearranged (exact up to rounding, ~1e-15 relative).

Cells where the cutoff |z - p| = R falls inside the cell's range of delta ("straddling"
cells, at most one on each side) are evaluated directly, and cdf1's saturated side (cdf1 = 1
for z - p >= R) is a step, added by a cumulative sum. Branch integrals always come in pairs
of end points with opposite amounts (+a at one end, -a at the other), so on a periodic axis
each pair's step is a finite interval that wraps around. Kernels without a polynomial here
(Gauss) and exact cell averages use the direct loops of :mod:`granular_cg.cg.deposit`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.polynomial import polynomial as npoly

from granular_cg.cg.deposit import contact_geometry
from granular_cg.cg.kernels import HEAVISIDE, HEAVISIDE1D, LUCY, LUCY1D, cdf1, psi1

#: psi1(z) = P(|z|/R) / R on |z| < R: coefficients of P in ascending powers, per kernel id
#: (the exact marginal of the 3D kernel, or MercuryCG's 1D kernel; kernels.psi1 in closed form)
POLYNOMIAL_1D: dict[int, tuple[float, ...]] = {
    LUCY: tuple(13.125 * c for c in (0.1, 0.0, -0.5, 0.0, 1.5, -1.6, 0.5)),
    LUCY1D: (1.25, 0.0, -7.5, 10.0, -3.75),
    HEAVISIDE: (0.75, 0.0, -0.75),
    HEAVISIDE1D: (0.5,),
}


#: branches with |n_z| below this (nearly normal to the axis) are summed cell by cell: the
#: moments would carry two opposite amounts of size 1/n_z and lose digits to their
#: cancellation
_STEEP = 0.05


class Stencil(NamedTuple):
    """Convolution table of one kernel on one grid: psi1 values and cdf1 values by offset K."""

    kid: int
    R: float
    psi_lo: int  # K of the first row of ``psi``
    psi: np.ndarray  # (rows, degree + 1): Taylor coefficients in delta/R
    psi_straddle: np.ndarray  # offsets evaluated directly
    cdf_lo: int
    cdf: np.ndarray
    cdf_straddle: np.ndarray
    ksat: int  # first offset where cdf1 = 1 throughout


def stencil(kid: int, R: float, h: float) -> Stencil | None:
    """The convolution table of kernel ``kid`` (cutoff ``R``) on cells of width ``h``; None
    when the kernel is not a polynomial on its support (use the direct loops)."""
    if kid not in POLYNOMIAL_1D:
        return None
    P = np.array(POLYNOMIAL_1D[kid])
    Q = npoly.polyint(P)  # cdf1(z) = 1/2 + sign(z) Q(|z|/R)
    kmin = int(math.floor(-R / h)) - 1
    kmax = int(math.ceil(R / h)) + 2
    psi_rows, cdf_rows, psi_k, cdf_k, psi_st, cdf_st = [], [], [], [], [], []
    ksat = kmax + 1
    for K in range(kmin, kmax + 1):
        left, right = (K - 1) * h, K * h  # z - p ranges over (left, right]
        if left >= R:
            ksat = min(ksat, K)
            continue
        if right <= -R:
            continue
        if left < -R or right >= R:
            psi_st.append(K)
            cdf_st.append(K)
            continue
        sign = 1.0 if K >= 1 else -1.0
        # |z - p| / R = sign (K h/R - eps): compose with the linear map in eps
        t = np.array([sign * K * h / R, -sign])
        psi_rows.append(_compose(P, t) / R)
        c = sign * _compose(Q, t)
        c[0] += 0.5
        cdf_rows.append(c)
        psi_k.append(K)
        cdf_k.append(K)
    if len(psi_k) < 2:  # cells as wide as the kernel: nothing to gain
        return None
    return Stencil(kid, float(R), psi_k[0], np.array(psi_rows), np.array(psi_st, np.int64),
                   cdf_k[0], np.array(cdf_rows), np.array(cdf_st, np.int64), int(ksat))


def _compose(P: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Coefficients of P(t(eps)) for a linear t (Horner in polynomial arithmetic)."""
    out = np.array([P[-1]])
    for c in P[-2::-1]:
        out = npoly.polyadd(npoly.polymul(out, t), [c])
    full = np.zeros(len(P))
    full[:len(out)] = out
    return full


class Line(NamedTuple):
    """The resolved axis of the grid: index, range start, cell width, cells, period."""

    axis: int
    lo: float
    h: float
    n: int
    period: float  # 0 when not periodic


@njit(cache=True, nogil=True)
def line_sums(x: np.ndarray, radius: np.ndarray, spec: np.ndarray, vals: np.ndarray,
              contacts: tuple, box: np.ndarray, periodic: np.ndarray, line: tuple,
              st: tuple, offsets: tuple, sums: np.ndarray) -> int:
    """Add the particle and contact sums of one snapshot to ``sums`` (n_species, n, ncomp).

    ``contacts`` = (ii, jj, f, si, sj): particle indices, forces on i, species of i and j;
    ``line`` = (axis, lo, h, n, period); ``st`` = the fields of a :class:`Stencil`;
    ``offsets`` = slots of the contact stress, drag and traction. Returns -1, or the index
    of the first contact whose particles coincide (nothing is added then).
    """
    ii, jj, f, si, sj = contacts
    axis, lo, h, n, L = line
    kid, R, psi_lo, Spsi, psi_st, cdf_lo, Scdf, cdf_st, ksat = st
    per = L > 0.0
    S, ncomp = sums.shape[0], sums.shape[2]
    xj, cpt, nrm, li, lj, bad = contact_geometry(x, radius, ii, jj, box, periodic)
    if bad >= 0:
        return bad
    span_psi = Spsi.shape[0] + psi_lo - 1  # last polynomial offset
    span_cdf = Scdf.shape[0] + cdf_lo - 1
    Ep = n if per else n + span_psi - psi_lo + 1
    Ec = n if per else n + span_cdf - cdf_lo + 1
    Mp = np.zeros((S, Ep, Spsi.shape[1], ncomp))
    Mc = np.zeros((S, Ec, Scdf.shape[1], 9))
    D = np.zeros((S, 2 * n + 2, 9))  # steps of cdf1's saturated side
    grid = (lo, h, n, per)
    psi_tab = (psi_lo, span_psi, Spsi, psi_st)
    cdf_tab = (cdf_lo, span_cdf, Scdf, cdf_st)
    off_cs, off_drag, off_trac = offsets
    fn = np.empty(9)
    a3 = np.empty(3)
    for k in range(ii.shape[0]):
        s_i, s_j = si[k], sj[k]
        if s_i < 0 and s_j < 0:
            continue
        nz = nrm[k, axis]
        zc = cpt[k, axis]
        zi, zjk = x[ii[k], axis], xj[k, axis]
        bi, bj = zi - zc, zjk - zc
        tiny = 1e-7 * h
        flat_i, flat_j = abs(bi) <= tiny, abs(bj) <= tiny
        inv = 1.0 / nz if nz != 0.0 else 0.0
        for a in range(3):
            for b in range(3):
                fn[3 * a + b] = f[k, a] * nrm[k, b]
        if s_i == s_j and not (flat_i or flat_j):  # one species: the contact point cancels
            _pair(Mc, D, s_i, zjk, zi, fn, inv, grid, cdf_tab, ksat, kid, R, sums, off_cs)
            continue
        if s_i >= 0:
            if flat_i:  # (near) zero length along the axis: the midpoint limit
                _point(Mp, s_i, zc + 0.5 * bi, fn, li[k], off_cs, grid, psi_tab, kid, R, sums)
            else:
                _pair(Mc, D, s_i, zc, zi, fn, inv, grid, cdf_tab, ksat, kid, R, sums, off_cs)
        if s_j >= 0:
            if flat_j:
                _point(Mp, s_j, zc + 0.5 * bj, fn, lj[k], off_cs, grid, psi_tab, kid, R, sums)
            else:
                _pair(Mc, D, s_j, zjk, zc, fn, inv, grid, cdf_tab, ksat, kid, R, sums, off_cs)
        for a in range(3):
            a3[a] = f[k, a]
        if s_i >= 0 and s_j >= 0:
            if s_i != s_j:  # drag between species (Eq. 5.7)
                _point(Mp, s_i, zc, a3, 1.0, off_drag, grid, psi_tab, kid, R, sums)
                _point(Mp, s_j, zc, a3, -1.0, off_drag, grid, psi_tab, kid, R, sums)
        elif s_i >= 0:  # boundary traction on the flowing species
            _point(Mp, s_i, zc, a3, 1.0, off_trac, grid, psi_tab, kid, R, sums)
        else:
            _point(Mp, s_j, zc, a3, -1.0, off_trac, grid, psi_tab, kid, R, sums)
    for p in range(x.shape[0]):
        if spec[p] >= 0:
            _point(Mp, spec[p], x[p, axis], vals[p], 1.0, 0, grid, psi_tab, kid, R, sums)
    _convolve(Mp, Spsi, psi_lo, span_psi, per, sums, 0)
    _convolve(Mc, Scdf, cdf_lo, span_cdf, per, sums, off_cs)
    for s in range(S):
        run = np.zeros(9)
        for t in range(2 * n + 2):
            for r in range(9):
                run[r] += D[s, t, r]
            q = t % n if per else t
            if q < n and (per or t < n):
                for r in range(9):
                    sums[s, q, off_cs + r] += run[r]
    return -1


@njit(cache=True, inline="always")
def _locate(p: float, lo: float, h: float) -> tuple[int, float]:
    """Midpoint index just below p and the offset of p above it."""
    c = math.floor((p - lo) / h - 0.5)
    return int(c), p - (lo + (c + 0.5) * h)


@njit(cache=True, inline="always")
def _slot(c: int, k_hi: int, E: int, n: int, per: bool) -> int:
    """Row of the moment array for midpoint c (-1: its moments reach no cell)."""
    if per:
        return c % n
    e = c + k_hi
    return e if 0 <= e < E else -1


@njit(cache=True, inline="always")
def _source(M: np.ndarray, s: int, p: float, amount: np.ndarray, scale: float, off_m: int,
            off: int, grid: tuple, tab: tuple, kid: int, R: float, sums: np.ndarray,
            cdf: bool) -> int:
    """One source at p (psi1, or cdf1 when ``cdf``): the moments of scale * amount into
    ``M[s, row, :, off_m:]``, straddling cells directly into ``sums[s, :, off:]``; returns
    the midpoint index below p."""
    lo, h, n, per = grid
    k_lo, k_hi, coef, straddle = tab
    c, delta = _locate(p, lo, h)
    m = amount.shape[0]
    e = _slot(c, k_hi, M.shape[1], n, per)
    if e >= 0:
        eps = delta / R
        v = scale
        for j in range(coef.shape[1]):
            for r in range(m):
                M[s, e, j, off_m + r] += v * amount[r]
            v *= eps
    for t in range(straddle.shape[0]):
        q = c + straddle[t]
        u = lo + (q + 0.5) * h - p
        w = scale * (cdf1(u, kid, R) if cdf else psi1(u, kid, R))
        q = q % n if per else q
        if w != 0.0 and 0 <= q < n:
            for r in range(m):
                sums[s, q, off + r] += w * amount[r]
    return c


@njit(cache=True, inline="always")
def _point(M: np.ndarray, s: int, p: float, amount: np.ndarray, scale: float, off: int,
           grid: tuple, tab: tuple, kid: int, R: float, sums: np.ndarray) -> None:
    """A psi1 source at p."""
    _source(M, s, p, amount, scale, off, off, grid, tab, kid, R, sums, False)


@njit(cache=True, inline="always")
def _pair(M: np.ndarray, D: np.ndarray, s: int, p_plus: float, p_minus: float,
          amount: np.ndarray, scale: float, grid: tuple, tab: tuple, ksat: int, kid: int,
          R: float, sums: np.ndarray, off: int) -> None:
    """scale * amount * (cdf1(z - p_plus) - cdf1(z - p_minus)): moments, straddling cells
    directly, and the saturated side as a step between the two end points."""
    n, per = grid[2], grid[3]
    if abs(scale) > 1.0 / _STEEP:  # scale = 1/n_z: nearly normal to the axis, direct sum
        _pair_direct(s, p_plus, p_minus, amount, scale, grid, kid, R, sums, off)
        return
    t_plus = _end(M, s, p_plus, amount, scale, grid, tab, ksat, kid, R, sums, off)
    t_minus = _end(M, s, p_minus, amount, -scale, grid, tab, ksat, kid, R, sums, off)
    if per:  # a finite interval between the two steps, wrapped into [0, 2n)
        shift = (min(t_plus, t_minus) // n) * n
        t_plus = min(t_plus - shift, 2 * n + 1)
        t_minus = min(t_minus - shift, 2 * n + 1)
    else:
        t_plus = min(max(t_plus, 0), n)
        t_minus = min(max(t_minus, 0), n)
    for r in range(amount.shape[0]):
        D[s, t_plus, r] += scale * amount[r]
        D[s, t_minus, r] -= scale * amount[r]


@njit(cache=True)
def _pair_direct(s: int, p_plus: float, p_minus: float, amount: np.ndarray, scale: float,
                 grid: tuple, kid: int, R: float, sums: np.ndarray, off: int) -> None:
    """The pair cell by cell (difference first, then the large factor ``scale``): for short
    projections, where the moments would add two large opposite amounts."""
    lo, h, n, per = grid
    a = min(p_plus, p_minus) - R
    b = max(p_plus, p_minus) + R
    q0 = int(math.floor((a - lo) / h - 0.5))
    q1 = int(math.ceil((b - lo) / h - 0.5))
    for q in range(q0, q1 + 1):
        if not per and (q < 0 or q >= n):
            continue
        z = lo + (q + 0.5) * h
        w = scale * (cdf1(z - p_plus, kid, R) - cdf1(z - p_minus, kid, R))
        if w != 0.0:
            qq = q % n if per else q
            for r in range(amount.shape[0]):
                sums[s, qq, off + r] += w * amount[r]


@njit(cache=True, inline="always")
def _end(M: np.ndarray, s: int, p: float, amount: np.ndarray, scale: float, grid: tuple,
         tab: tuple, ksat: int, kid: int, R: float, sums: np.ndarray, off: int) -> int:
    """One end point of a cdf1 pair; returns the first cell of its saturated side."""
    return _source(M, s, p, amount, scale, 0, off, grid, tab, kid, R, sums, True) + ksat


@njit(cache=True)
def _convolve(M: np.ndarray, coef: np.ndarray, k_lo: int, k_hi: int, per: bool,
              sums: np.ndarray, off: int) -> None:
    """sums[s, q, off + r] += sum_K sum_j coef[K, j] M[s, row(q - K), j, r]."""
    S, n = sums.shape[0], sums.shape[1]
    E, d, m = M.shape[1], M.shape[2], M.shape[3]
    acc = np.empty(m)
    for s in range(S):
        for q in range(n):
            acc[:] = 0.0
            for row in range(coef.shape[0]):
                K = k_lo + row
                e = _slot(q - K, k_hi, E, n, per)
                if e < 0:
                    continue
                for j in range(d):
                    cj = coef[row, j]
                    for r in range(m):
                        acc[r] += cj * M[s, e, j, r]
            for r in range(m):
                sums[s, q, off + r] += acc[r]
