"""Compiled loops that spread particle and contact quantities onto the grid.

Every source is a point (a particle centre, a contact point) or a straight segment (a branch
vector, for the contact stress line integral chi of Eq. 3.37) carrying ``K`` values. A source
adds ``value * weight(cell)`` to ``sums[species, i0, i1, i2, off:off+K]`` where ``weight`` is the
kernel (or its exact marginal over the averaged directions) at the cell, integrated along the
segment for segments. Averaged axes have one cell; the engine divides by their extent later.

Periodic resolved axes are handled by depositing every periodic image whose support meets the
grid range, so wrapped and unwrapped coordinates give the same fields, and kernels wider than
half the box are correct too.

Two evaluation modes along resolved axes: ``point`` (values at cell midpoints, as MercuryCG) and
``cell`` (exact cell averages; one resolved axis only), in which the sum of value times cell
volume equals the exact domain integral.
"""

from __future__ import annotations

import math

import numpy as np

from granular_cg.cg.kernels import LUCY, cdf1, icdf1, psi1, psi2, psi3
from granular_cg.jitstart import njit

#: Gauss-Legendre nodes on [0, 1] for branch-line integrals with two or three resolved axes
_GL_X, _GL_W = np.polynomial.legendre.leggauss(3)
GL_NODES = 0.5 * (_GL_X + 1.0)
GL_WEIGHTS = 0.5 * _GL_W

#: threshold of |b|/h below which the exact 1D line integral is replaced by its midpoint value
_TINY = 1e-7


@njit(cache=True)
def _span(x: float, ext_lo: float, ext_hi: float, lo: float, h: float, n: int, L: float,
          periodic: bool, buf_idx: np.ndarray, buf_x: np.ndarray,
          midpoints: bool = False) -> int:
    """Cells (index, unwrapped source coordinate) of all images of [x+ext_lo, x+ext_hi].

    Fills ``buf_idx[m]`` with cell indices and ``buf_x[m]`` with the source coordinate of the
    image that reaches that cell; returns the count. Every cell the interval touches, or with
    ``midpoints`` (point values) only those whose midpoint it holds (a margin of 1e-9 cells
    keeps the end points, where the kernel vanishes anyway).
    """
    hi = lo + n * h
    kmin, kmax = 0, 0
    if periodic:
        kmin = int(math.floor((lo - (x + ext_hi)) / L))
        kmax = int(math.ceil((hi - (x + ext_lo)) / L))
    m = 0
    for k in range(kmin, kmax + 1):
        xs = x + k * L
        a = xs + ext_lo
        b = xs + ext_hi
        if b < lo or a > hi:
            continue
        if midpoints:
            i0 = max(0, int(math.ceil((a - lo) / h - 0.5 - 1e-9)))
            i1 = min(n - 1, int(math.floor((b - lo) / h - 0.5 + 1e-9)))
        else:
            i0 = max(0, int(math.floor((a - lo) / h)))
            i1 = min(n - 1, int(math.floor((b - lo) / h)))
        for i in range(i0, i1 + 1):
            if m < buf_idx.shape[0]:
                buf_idx[m] = i
                buf_x[m] = xs
                m += 1
    return m


@njit(cache=True, nogil=True)
def deposit_1d(pos: np.ndarray, seg: np.ndarray, spec: np.ndarray, vals: np.ndarray, off: int,
               sums: np.ndarray, axis: int, lo: float, h: float, n: int, L: float,
               periodic: bool, kid: int, R: float, cell_mode: bool) -> None:
    """One resolved axis: exact marginal psi1, exact line integrals, optional cell averages.

    ``sums`` is the (n_species, n, NCOMP) view of the grid sums along the resolved axis.

    A segment runs from ``pos[p]`` to ``pos[p] - seg[p]``; chi(z) = int_0^1 psi1(z - z_p + s b) ds
    = (cdf1(u + b) - cdf1(u)) / b with u = z - z_p (and its cell average via icdf1).
    """
    P = pos.shape[0]
    K = vals.shape[1]
    maxb = 0.0
    for p in range(P):
        maxb = max(maxb, abs(seg[p, axis]))
    images = int((2.0 * R + maxb) / L) + 3 if periodic and L > 0 else 1
    cap = n * images + 8
    buf_idx = np.empty(cap, np.int64)
    buf_x = np.empty(cap, np.float64)
    for p in range(P):
        s = spec[p]
        if s < 0:
            continue
        x = pos[p, axis]
        b = seg[p, axis]
        ext_lo = min(0.0, -b) - R
        ext_hi = max(0.0, -b) + R
        m = _span(x, ext_lo, ext_hi, lo, h, n, L, periodic, buf_idx, buf_x)
        line = abs(b) > _TINY * h
        for q in range(m):
            i = buf_idx[q]
            e0 = lo + i * h - buf_x[q]
            e1 = e0 + h
            if not line:
                bb = -0.5 * b  # midpoint of a (near) zero-length segment
                if cell_mode:
                    wgt = (cdf1(e1 + bb, kid, R) - cdf1(e0 + bb, kid, R)) / h
                elif kid == LUCY:
                    wgt = _psi1_lucy(0.5 * (e0 + e1) + bb, R)
                else:
                    wgt = psi1(0.5 * (e0 + e1) + bb, kid, R)
            elif cell_mode:
                wgt = (icdf1(e1 + b, kid, R) - icdf1(e0 + b, kid, R)
                       - icdf1(e1, kid, R) + icdf1(e0, kid, R)) / (h * b)
            else:
                u = 0.5 * (e0 + e1)
                wgt = (cdf1(u + b, kid, R) - cdf1(u, kid, R)) / b
            if wgt == 0.0:
                continue
            for k in range(K):
                sums[s, i, off + k] += wgt * vals[p, k]


@njit(cache=True)
def _span_buffers(resolved: np.ndarray, n: np.ndarray, L: np.ndarray, periodic: np.ndarray,
                  extent: float):
    """Number of resolved axes and per-axis buffers for :func:`_span` over sources of the
    given extent (all periodic images included)."""
    nd = 0
    cap = 8
    for a in range(3):
        if resolved[a]:
            nd += 1
            per = int(extent / L[a]) + 3 if periodic[a] and L[a] > 0 else 1
            cap = max(cap, n[a] * per + 8)
    return nd, np.zeros((3, cap), np.int64), np.zeros((3, cap), np.float64)


@njit(cache=True, nogil=True)
def deposit_0d(spec: np.ndarray, vals: np.ndarray, off: int, sums: np.ndarray) -> None:
    """No resolved axis: every source counts fully (the kernel integrates to one)."""
    for p in range(spec.shape[0]):
        s = spec[p]
        if s < 0:
            continue
        for k in range(vals.shape[1]):
            sums[s, 0, 0, 0, off + k] += vals[p, k]


@njit(cache=True)
def _point_nd(x: np.ndarray, wq: float, s: int, vals_p: np.ndarray, off: int, sums: np.ndarray,
              resolved: np.ndarray, lo: np.ndarray, h: np.ndarray, n: np.ndarray, L: np.ndarray,
              periodic: np.ndarray, nd: int, kid: int, R: float,
              bi: np.ndarray, bx: np.ndarray, cnt: np.ndarray) -> None:
    """Deposit one point with weight factor ``wq`` on a grid with two or three resolved axes."""
    for a in range(3):
        if resolved[a]:
            cnt[a] = _span(x[a], -R, R, lo[a], h[a], n[a], L[a], periodic[a], bi[a], bx[a],
                           True)
        else:
            cnt[a] = 1
            bi[a, 0] = 0
            bx[a, 0] = 0.0
    K = vals_p.shape[0]
    R2 = R * R
    for q0 in range(cnt[0]):
        d0 = (lo[0] + (bi[0, q0] + 0.5) * h[0] - bx[0, q0]) if resolved[0] else 0.0
        for q1 in range(cnt[1]):
            d1 = (lo[1] + (bi[1, q1] + 0.5) * h[1] - bx[1, q1]) if resolved[1] else 0.0
            r01 = d0 * d0 + d1 * d1
            if r01 >= R2:
                continue
            for q2 in range(cnt[2]):
                d2 = (lo[2] + (bi[2, q2] + 0.5) * h[2] - bx[2, q2]) if resolved[2] else 0.0
                r2 = r01 + d2 * d2
                if r2 >= R2:
                    continue
                if nd == 3:
                    wgt = psi3(math.sqrt(r2), kid, R)
                else:
                    wgt = psi2(math.sqrt(r2), kid, R)
                wgt *= wq
                i0, i1, i2 = bi[0, q0], bi[1, q1], bi[2, q2]
                for k in range(K):
                    sums[s, i0, i1, i2, off + k] += wgt * vals_p[k]


@njit(cache=True, nogil=True)
def deposit_nd(pos: np.ndarray, seg: np.ndarray, spec: np.ndarray, vals: np.ndarray, off: int,
               sums: np.ndarray, resolved: np.ndarray, lo: np.ndarray, h: np.ndarray,
               n: np.ndarray, L: np.ndarray, periodic: np.ndarray, kid: int, R: float,
               nodes: np.ndarray, weights: np.ndarray) -> None:
    """Two or three resolved axes: psi2 or psi3 at cell midpoints; segments by Gauss-Legendre."""
    nd, bi, bx = _span_buffers(resolved, n, L, periodic, 2.0 * R)
    cnt = np.zeros(3, np.int64)
    x = np.empty(3)
    for p in range(pos.shape[0]):
        s = spec[p]
        if s < 0:
            continue
        is_line = seg[p, 0] != 0.0 or seg[p, 1] != 0.0 or seg[p, 2] != 0.0
        if not is_line:
            for a in range(3):
                x[a] = pos[p, a]
            _point_nd(x, 1.0, s, vals[p], off, sums, resolved, lo, h, n, L, periodic, nd, kid,
                      R, bi, bx, cnt)
            continue
        for g in range(nodes.shape[0]):
            for a in range(3):
                x[a] = pos[p, a] - nodes[g] * seg[p, a]
            _point_nd(x, weights[g], s, vals[p], off, sums, resolved, lo, h, n, L, periodic,
                      nd, kid, R, bi, bx, cnt)


@njit(cache=True, nogil=True)
def contact_geometry(x: np.ndarray, radius: np.ndarray, ii: np.ndarray, jj: np.ndarray,
                     box: np.ndarray, periodic: np.ndarray):
    """Branch geometry of every contact (docs/science.md sec. 2).

    Returns the image of particle j nearest to i (``xj``), the contact point ``c``, the unit
    normal ``n`` (from j to i), the branch lengths ``li = a_i - delta/2`` and
    ``lj = a_j - delta/2``, and a status (index of the first coincident pair, or -1).
    """
    M = ii.shape[0]
    xj = np.empty((M, 3))
    c = np.empty((M, 3))
    nrm = np.empty((M, 3))
    li = np.empty(M)
    lj = np.empty(M)
    bad = -1
    for k in range(M):
        i, j = ii[k], jj[k]
        d2 = 0.0
        r = np.empty(3)
        for a in range(3):
            ra = x[i, a] - x[j, a]
            if periodic[a]:
                ra -= box[a] * np.round(ra / box[a])
            r[a] = ra
            d2 += ra * ra
        d = math.sqrt(d2)
        if d == 0.0:
            if bad < 0:
                bad = k
            d = 1.0
        delta = radius[i] + radius[j] - d
        li[k] = radius[i] - 0.5 * delta
        lj[k] = radius[j] - 0.5 * delta
        for a in range(3):
            nrm[k, a] = r[a] / d
            xj[k, a] = x[i, a] - r[a]
            c[k, a] = x[i, a] - li[k] * nrm[k, a]
    return xj, c, nrm, li, lj, bad


@njit(cache=True, nogil=True)
def contacts_1d(xi: np.ndarray, xj: np.ndarray, c: np.ndarray, nrm: np.ndarray,
                f: np.ndarray, li: np.ndarray, lj: np.ndarray, si: np.ndarray, sj: np.ndarray,
                sums: np.ndarray, axis: int, lo: float, h: float, n: int, L: float,
                periodic: bool, kid: int, R: float, cell_mode: bool, off_cs: int,
                off_drag: int, off_trac: int) -> None:
    """Contact stress, drag and traction of all contacts on a grid with one resolved axis.

    Both branches of a contact lie along n_ij, so their stresses are multiples of f (x) n:
    f_ij (x) b_ij chi_i = l_i chi_i f (x) n for particle i (branch r_i -> c) and
    f_ji (x) b_ji chi_j = l_j chi_j f (x) n for particle j (branch r_j -> c). With C = cdf1
    and coordinates u relative to c, b_i = l_i n_z, b_j = -l_j n_z, the exact line integrals
    (Eq. 3.37) give the weights l_i chi_i = (C(u) - C(u - b_i)) / n_z and
    l_j chi_j = (C(u - b_j) - C(u)) / n_z; their sum (both particles of one species) needs
    no C(u) at all.
    """
    M = xi.shape[0]
    maxb = 0.0
    for k in range(M):
        maxb = max(maxb, abs(xi[k, axis] - c[k, axis]), abs(xj[k, axis] - c[k, axis]))
    images = int((2.0 * R + 2.0 * maxb) / L) + 3 if periodic and L > 0 else 1
    cap = n * images + 8
    buf_idx = np.empty(cap, np.int64)
    buf_x = np.empty(cap, np.float64)
    buf_e = np.empty(cap, np.float64)
    w_i = np.empty(cap, np.float64)
    w_j = np.empty(cap, np.float64)
    w_c = np.empty(cap, np.float64)
    fn = np.empty(9)
    tiny = _TINY * h
    for k in range(M):
        s_i, s_j = si[k], sj[k]
        if s_i < 0 and s_j < 0:
            continue
        for a in range(3):
            for b in range(3):
                fn[3 * a + b] = f[k, a] * nrm[k, b]
        nz = nrm[k, axis]
        zc = c[k, axis]
        bi, bj = xi[k, axis] - zc, xj[k, axis] - zc
        same = s_i == s_j
        inter = s_i >= 0 and s_j >= 0 and not same
        wall = (s_i >= 0) != (s_j >= 0)
        flat_i = abs(bi) <= tiny  # (near) zero-length along the axis: midpoint limit
        flat_j = abs(bj) <= tiny
        merged = same and not (flat_i or flat_j)
        if periodic:
            m = _span(zc, min(0.0, bi, bj) - R, max(0.0, bi, bj) + R, lo, h, n, L, periodic,
                      buf_idx, buf_x)
            for q in range(m):
                buf_e[q] = lo + buf_idx[q] * h - buf_x[q]
        else:  # one image: a plain cell range
            i0 = max(0, int(math.floor((zc + min(0.0, bi, bj) - R - lo) / h)))
            m = max(0, min(n - 1, int(math.floor((zc + max(0.0, bi, bj) + R - lo) / h)))
                    - i0 + 1)
            for q in range(m):
                buf_idx[q] = i0 + q
                buf_e[q] = lo + (i0 + q) * h - zc
        # phase 1: weights of every cell (cell edges e0, e0 + h relative to the contact)
        inv = 1.0 / nz if nz != 0.0 else 0.0
        if kid == LUCY and not cell_mode and not (flat_i or flat_j):
            _lucy_weights(buf_e, m, h, R, bi, bj, inv, merged, inter or wall, w_i, w_j, w_c)
            m_generic = 0
        else:
            m_generic = m
        for q in range(m_generic):
            e0 = buf_e[q]
            e1 = e0 + h
            ci = _cum(e0, e1, bi, kid, R, h, cell_mode) if (s_i >= 0 and not flat_i) else 0.0
            cj = _cum(e0, e1, bj, kid, R, h, cell_mode) if (s_j >= 0 and not flat_j) else 0.0
            if merged:
                w_i[q] = (cj - ci) * inv
                w_j[q] = 0.0
            else:
                cc = _cum(e0, e1, 0.0, kid, R, h, cell_mode)
                w_i[q] = (li[k] * _mid(e0, e1, 0.5 * bi, kid, R, h, cell_mode) if flat_i
                          else (cc - ci) * inv)
                w_j[q] = (lj[k] * _mid(e0, e1, 0.5 * bj, kid, R, h, cell_mode) if flat_j
                          else (cj - cc) * inv)
                if same:
                    w_i[q] += w_j[q]
                    w_j[q] = 0.0
            if inter or wall:
                w_c[q] = _mid(e0, e1, 0.0, kid, R, h, cell_mode)
        # phase 2: accumulate
        if s_i >= 0:
            for q in range(m):
                w = w_i[q]
                cell = buf_idx[q]
                for r in range(9):
                    sums[s_i, cell, off_cs + r] += w * fn[r]
        if s_j >= 0 and not same:
            for q in range(m):
                w = w_j[q]
                cell = buf_idx[q]
                for r in range(9):
                    sums[s_j, cell, off_cs + r] += w * fn[r]
        if inter or wall:
            sgn = 1.0 if s_i >= 0 else -1.0
            s_w = s_i if s_i >= 0 else s_j
            for q in range(m):
                cell = buf_idx[q]
                for a in range(3):
                    fa = f[k, a] * w_c[q]
                    if inter:
                        sums[s_i, cell, off_drag + a] += fa
                        sums[s_j, cell, off_drag + a] -= fa
                    else:
                        sums[s_w, cell, off_trac + a] += sgn * fa


@njit(cache=True, inline="always")
def _cdf_lucy(z: float, R: float) -> float:
    """cdf1 of the Lucy kernel, branch-free (vectorisable)."""
    a = min(abs(z) / R, 1.0)
    a2 = a * a
    q = 13.125 * a * (0.1 + a2 * (-1.0 / 6.0 + a2 * (0.3 + a * (-4.0 / 15.0 + a / 14.0))))
    return 0.5 + math.copysign(q, z)


@njit(cache=True, inline="always")
def _psi1_lucy(z: float, R: float) -> float:
    """psi1 of the Lucy kernel, branch-free."""
    a = min(abs(z) / R, 1.0)
    a2 = a * a
    return 13.125 / R * (0.1 + a2 * (-0.5 + a2 * (1.5 + a * (-1.6 + 0.5 * a))))


@njit(cache=True)
def _lucy_weights(e: np.ndarray, m: int, h: float, R: float, bi: float, bj: float,
                  inv: float, merged: bool, at_contact: bool, w_i: np.ndarray,
                  w_j: np.ndarray, w_c: np.ndarray) -> None:
    """Fast path of the contact weights: Lucy kernel, midpoint values, both branches
    inclined to the axis (same formulas as the generic loop)."""
    if merged:
        for q in range(m):
            u = e[q] + 0.5 * h
            w_i[q] = (_cdf_lucy(u - bj, R) - _cdf_lucy(u - bi, R)) * inv
    else:
        for q in range(m):
            u = e[q] + 0.5 * h
            cc = _cdf_lucy(u, R)
            w_i[q] = (cc - _cdf_lucy(u - bi, R)) * inv
            w_j[q] = (_cdf_lucy(u - bj, R) - cc) * inv
    if at_contact:
        for q in range(m):
            w_c[q] = _psi1_lucy(e[q] + 0.5 * h, R)


@njit(cache=True, inline="always")
def _cum(e0: float, e1: float, shift: float, kid: int, R: float, h: float,
         cell_mode: bool) -> float:
    """C(u - shift) at the cell midpoint, or its cell average (icdf1 difference / h)."""
    if cell_mode:
        return (icdf1(e1 - shift, kid, R) - icdf1(e0 - shift, kid, R)) / h
    return cdf1(0.5 * (e0 + e1) - shift, kid, R)


@njit(cache=True, inline="always")
def _mid(e0: float, e1: float, shift: float, kid: int, R: float, h: float,
         cell_mode: bool) -> float:
    """psi1(u - shift) at the cell midpoint, or its cell average."""
    if cell_mode:
        return (cdf1(e1 - shift, kid, R) - cdf1(e0 - shift, kid, R)) / h
    return psi1(0.5 * (e0 + e1) - shift, kid, R)


@njit(cache=True, nogil=True)
def contacts_nd(c: np.ndarray, nrm: np.ndarray, f: np.ndarray, li: np.ndarray,
                lj: np.ndarray, si: np.ndarray, sj: np.ndarray, sums: np.ndarray,
                resolved: np.ndarray, lo: np.ndarray, h: np.ndarray, n: np.ndarray,
                L: np.ndarray, periodic: np.ndarray, kid: int, R: float, nodes: np.ndarray,
                weights: np.ndarray, off_cs: int, off_drag: int, off_trac: int) -> None:
    """Contact stress, drag and traction with zero, two or three resolved axes.

    For each contact the cells within R of its two branches are visited once: branch i
    (c + b_i -> c) and branch j (c + b_j -> c) are integrated by Gauss-Legendre nodes
    (chi of Eq. 3.37), the stresses being l_i chi_i f (x) n and l_j chi_j f (x) n; the drag
    and traction use the kernel at the contact point.
    """
    maxl = 0.0
    for k in range(c.shape[0]):
        maxl = max(maxl, abs(li[k]), abs(lj[k]))
    nd, bi_, bx_ = _span_buffers(resolved, n, L, periodic, 2.0 * R + 2.0 * maxl)
    cnt = np.zeros(3, np.int64)
    NQ = nodes.shape[0]
    oi = np.zeros((NQ, 3))
    oj = np.zeros((NQ, 3))
    fn = np.empty(9)
    R2 = R * R
    kern = (resolved, nd, kid, R, kid == LUCY and nd == 3,
            105.0 / (16.0 * math.pi * R ** 3))  # the 3D Lucy factor of kernels.psi3
    for k in range(c.shape[0]):
        s_i, s_j = si[k], sj[k]
        if s_i < 0 and s_j < 0:
            continue
        same = s_i == s_j
        at_contact = (s_i >= 0) != (s_j >= 0) or (s_i >= 0 and s_j >= 0 and not same)
        for a in range(3):
            for b in range(3):
                fn[3 * a + b] = f[k, a] * nrm[k, b]
        for q in range(NQ):  # node offsets from the contact point
            for a in range(3):
                oi[q, a] = (1.0 - nodes[q]) * li[k] * nrm[k, a]
                oj[q, a] = -(1.0 - nodes[q]) * lj[k] * nrm[k, a]
        for a in range(3):
            if resolved[a]:
                ext_lo = min(0.0, li[k] * nrm[k, a], -lj[k] * nrm[k, a]) - R
                ext_hi = max(0.0, li[k] * nrm[k, a], -lj[k] * nrm[k, a]) + R
                cnt[a] = _span(c[k, a], ext_lo, ext_hi, lo[a], h[a], n[a], L[a],
                               periodic[a], bi_[a], bx_[a], True)
            else:
                cnt[a] = 1
                bi_[a, 0] = 0
                bx_[a, 0] = 0.0
        for q0 in range(cnt[0]):
            d0 = (lo[0] + (bi_[0, q0] + 0.5) * h[0] - bx_[0, q0]) if resolved[0] else 0.0
            for q1 in range(cnt[1]):
                d1 = (lo[1] + (bi_[1, q1] + 0.5) * h[1] - bx_[1, q1]) if resolved[1] else 0.0
                for q2 in range(cnt[2]):
                    d2 = ((lo[2] + (bi_[2, q2] + 0.5) * h[2] - bx_[2, q2]) if resolved[2]
                          else 0.0)
                    wi = _branch(d0, d1, d2, oi, weights, kern) if s_i >= 0 else 0.0
                    wj = _branch(d0, d1, d2, oj, weights, kern) if s_j >= 0 else 0.0
                    wi *= li[k]
                    wj *= lj[k]
                    i0, i1, i2 = bi_[0, q0], bi_[1, q1], bi_[2, q2]
                    if same:
                        wi += wj
                        wj = 0.0
                    if wi != 0.0:
                        for r in range(9):
                            sums[s_i, i0, i1, i2, off_cs + r] += wi * fn[r]
                    if wj != 0.0:
                        for r in range(9):
                            sums[s_j, i0, i1, i2, off_cs + r] += wj * fn[r]
                    if at_contact:
                        r2 = d0 * d0 + d1 * d1 + d2 * d2
                        if r2 >= R2:
                            continue
                        wc = _radial(r2, nd, kid, R)
                        for a in range(3):
                            fa = f[k, a] * wc
                            if s_i >= 0 and s_j >= 0:
                                sums[s_i, i0, i1, i2, off_drag + a] += fa
                                sums[s_j, i0, i1, i2, off_drag + a] -= fa
                            elif s_i >= 0:
                                sums[s_i, i0, i1, i2, off_trac + a] += fa
                            else:
                                sums[s_j, i0, i1, i2, off_trac + a] -= fa


@njit(cache=True, inline="always")
def _branch(d0: float, d1: float, d2: float, o: np.ndarray, weights: np.ndarray,
            kern: tuple) -> float:
    """Gauss-Legendre sum of the kernel along one branch (nodes at offsets ``o`` from the
    contact point) at the cell midpoint ``d`` from it: chi of Eq. 3.37 over l.
    ``kern`` = (resolved, nd, kid, R, lucy3, norm3); with all three axes resolved and the
    Lucy kernel (``lucy3``) psi3 of Eq. 3.16 is inlined, without the kernel and axis
    dispatch in the innermost loop (the same arithmetic)."""
    resolved, nd, kid, R, lucy3, norm3 = kern
    w = 0.0
    R2 = R * R
    for q in range(weights.shape[0]):
        if lucy3:
            e0, e1, e2 = d0 - o[q, 0], d1 - o[q, 1], d2 - o[q, 2]
            r2 = e0 * e0 + e1 * e1 + e2 * e2
            if r2 < R2:
                a = math.sqrt(r2) / R
                w += weights[q] * (norm3 * (((-3.0 * a + 8.0) * a - 6.0) * a * a + 1.0))
            continue
        r2 = _dist2(d0, d1, d2, o[q], resolved)
        if r2 < R2:
            w += weights[q] * _radial(r2, nd, kid, R)
    return w


@njit(cache=True, inline="always")
def _dist2(d0: float, d1: float, d2: float, o: np.ndarray, resolved: np.ndarray) -> float:
    r2 = 0.0
    if resolved[0]:
        r2 += (d0 - o[0]) ** 2
    if resolved[1]:
        r2 += (d1 - o[1]) ** 2
    if resolved[2]:
        r2 += (d2 - o[2]) ** 2
    return r2


@njit(cache=True, inline="always")
def _radial(r2: float, nd: int, kid: int, R: float) -> float:
    """The kernel marginal with ``nd`` resolved axes (nd = 0: everything averaged)."""
    if nd == 0:
        return 1.0
    if nd == 3:
        return psi3(math.sqrt(r2), kid, R)
    return psi2(math.sqrt(r2), kid, R)
