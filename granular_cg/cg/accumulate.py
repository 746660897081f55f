"""Additive sums of one snapshot on a grid (thesis Ch. 3): the reducible core of the engine.

For each species nu and cell, :func:`snapshot_sums` returns the kernel sums

======================  ========================================================  =========
component               sum                                                        Eq.
======================  ========================================================  =========
``mass``                sum_i m_i psi_i                                            3.13
``volume``              sum_i (pi/6) d_i^3 psi_i                                   (nu)
``number``              sum_i psi_i
``contacts``            sum_i z_i psi_i (z_i: contacts of i, boundary included)
``momentum``            sum_i m_i v_i psi_i                                        3.19
``momentum_flux``       sum_i m_i v_i (x) v_i psi_i                                3.40
``contact_stress``      sum_i sum_j f_ij (x) b_ij chi_ij                           3.37
``drag``                sum_{i in nu} sum_{j in eta != nu} f_ij psi(r - c_ij)      3.33
``traction``            sum_{i in nu} sum_{j in boundary} f_ij psi(r - c_ij)       (IFD)
======================  ========================================================  =========

Sums are plain additions over particles and contacts, so snapshots can be processed anywhere
(other processes, a Dask cluster) and reduced by adding arrays. Contact geometry follows
SCIENCE.md section 2: n_ij = (r_i - r_j)/|r_i - r_j| with minimum images, overlap
delta = a_i + a_j - |r_ij|, contact point c_ij = r_i - (a_i - delta/2) n_ij, branch vector
b_ij = r_i - c_ij; each particle carries the stress along its own branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granular_cg.cg.deposit import GL_NODES, GL_WEIGHTS, deposit_0d, deposit_1d, deposit_nd
from granular_cg.cg.grid import Grid
from granular_cg.cg.kernels import Kernel
from granular_cg.errors import InputError
from granular_cg.io.snapshot import Snapshot, TypeMap

MASS, VOLUME, NUMBER, CONTACTS = 0, 1, 2, 3
MOMENTUM = slice(4, 7)
MOMENTUM_FLUX = slice(7, 16)
CONTACT_STRESS = slice(16, 25)
DRAG = slice(25, 28)
TRACTION = slice(28, 31)
NCOMP = 31


@dataclass(frozen=True)
class Setup:
    """Everything fixed across snapshots: grid, kernel, evaluation mode, species map."""

    grid: Grid
    kernel: Kernel
    type_map: TypeMap
    values: str = "point"  # "point" (cell midpoints) or "cell" (exact cell averages)
    averaging: str = "exact"  # "exact" marginals or MercuryCG's "kernel1d"

    @property
    def n_species(self) -> int:
        return len(self.type_map.species)

    def empty(self) -> np.ndarray:
        return np.zeros((self.n_species, *self.grid.n, NCOMP))


def snapshot_sums(snap: Snapshot, setup: Setup, out: np.ndarray | None = None) -> np.ndarray:
    """Add the kernel sums of one snapshot to ``out`` (a new zero array if None) and return it.

    ``out`` has shape (n_species, nx, ny, nz, NCOMP); averaged axes have length one and are
    not yet divided by their extent (see :func:`granular_cg.cg.fields.derive`).
    """
    sums = setup.empty() if out is None else out
    spec = _species(snap, setup.type_map)
    ncontact = np.zeros(len(snap), dtype=np.float64)
    if snap.contacts is not None and len(snap.contacts):
        _contacts(snap, spec, setup, sums, ncontact)
    vals = np.empty((len(snap), 16))
    m = snap.mass
    vals[:, MASS] = m
    vals[:, VOLUME] = (4.0 / 3.0) * np.pi * snap.radius ** 3
    vals[:, NUMBER] = 1.0
    vals[:, CONTACTS] = ncontact
    vals[:, MOMENTUM] = m[:, None] * snap.v
    vals[:, MOMENTUM_FLUX] = (m[:, None, None] * snap.v[:, :, None] * snap.v[:, None, :]
                              ).reshape(-1, 9)
    _deposit(snap.x, None, spec, vals, 0, sums, setup, snap)
    return sums


def _species(snap: Snapshot, type_map: TypeMap) -> np.ndarray:
    spec = type_map.species_index(snap.types)
    bad = spec == -2
    if bad.any():
        unknown = sorted(set(np.unique(snap.types[bad]).tolist()))
        raise InputError(
            f"atom types {unknown} are neither a species {dict(type_map.species)} nor the "
            f"boundary {list(type_map.boundary)}; pass --species-types/--boundary-types",
            path=snap.source, where=snap.where())
    return spec


def _contacts(snap: Snapshot, spec: np.ndarray, setup: Setup, sums: np.ndarray,
              ncontact: np.ndarray) -> None:
    c = snap.contacts
    i, j = _index_of(snap, c.id1), _index_of(snap, c.id2)
    f = c.force
    si, sj = spec[i], spec[j]
    keep = (si >= 0) | (sj >= 0)  # boundary-boundary contacts carry nothing
    i, j, f, si, sj = i[keep], j[keep], f[keep], si[keep], sj[keep]
    rij = snap.x[i] - snap.x[j]
    for a in range(3):
        if snap.periodic[a]:
            L = snap.box_length[a]
            rij[:, a] -= L * np.round(rij[:, a] / L)
    d = np.linalg.norm(rij, axis=1)
    if np.any(d == 0):
        raise InputError("two particles in contact at the same position", path=c.source,
                         where=snap.where())
    nrm = rij / d[:, None]
    delta = snap.radius[i] + snap.radius[j] - d
    bi = (snap.radius[i] - 0.5 * delta)[:, None] * nrm
    bj = -(snap.radius[j] - 0.5 * delta)[:, None] * nrm
    cpt = snap.x[i] - bi
    np.add.at(ncontact, i[si >= 0], 1.0)
    np.add.at(ncontact, j[sj >= 0], 1.0)
    # contact stress: each bulk particle along its own branch (Eq. 3.37)
    fb_i = (f[:, :, None] * bi[:, None, :]).reshape(-1, 9)
    fb_j = (-f[:, :, None] * bj[:, None, :]).reshape(-1, 9)
    _deposit(snap.x[i], bi, si, fb_i, CONTACT_STRESS.start, sums, setup, snap)
    _deposit(cpt + bj, bj, sj, fb_j, CONTACT_STRESS.start, sums, setup, snap)
    # interspecies drag (Eq. 3.33) and boundary traction, at the contact point
    inter = (si >= 0) & (sj >= 0) & (si != sj)
    _deposit(cpt[inter], None, si[inter], f[inter], DRAG.start, sums, setup, snap)
    _deposit(cpt[inter], None, sj[inter], -f[inter], DRAG.start, sums, setup, snap)
    wi = (si >= 0) & (sj == -1)
    wj = (sj >= 0) & (si == -1)
    _deposit(cpt[wi], None, si[wi], f[wi], TRACTION.start, sums, setup, snap)
    _deposit(cpt[wj], None, sj[wj], -f[wj], TRACTION.start, sums, setup, snap)


def _index_of(snap: Snapshot, ids: np.ndarray) -> np.ndarray:
    """Positions of contact ids in the particle arrays; InputError for unknown ids."""
    order = np.argsort(snap.ids, kind="stable")
    sorted_ids = snap.ids[order]
    pos = np.searchsorted(sorted_ids, ids)
    pos = np.clip(pos, 0, len(sorted_ids) - 1)
    found = sorted_ids[pos] == ids if len(sorted_ids) else np.zeros(len(ids), bool)
    if not found.all():
        missing = np.unique(ids[~found])[:5].tolist()
        raise InputError(f"contacts name particle ids {missing} that are not in the particle "
                         f"snapshot {snap.source}",
                         path=snap.contacts.source if snap.contacts else snap.source,
                         where=snap.where())
    return order[pos]


def _deposit(pos: np.ndarray, seg: np.ndarray | None, spec: np.ndarray, vals: np.ndarray,
             off: int, sums: np.ndarray, setup: Setup, snap: Snapshot) -> None:
    if len(spec) == 0:
        return
    g = setup.grid
    spec = np.ascontiguousarray(spec, dtype=np.int64)
    vals = np.ascontiguousarray(vals, dtype=np.float64)
    if g.ndim == 0:
        deposit_0d(spec, vals, off, sums)
        return
    pos = np.ascontiguousarray(pos, dtype=np.float64)
    seg = np.zeros_like(pos) if seg is None else np.ascontiguousarray(seg, dtype=np.float64)
    R = setup.kernel.cutoff
    if g.ndim == 1:
        a = g.resolved.index(True)
        kid = setup.kernel.kid_for(setup.averaging)
        deposit_1d(pos, seg, spec, vals, off, sums, a, g.lo[a], float(g.h[a]), g.n[a],
                   g.period[a], g.period[a] > 0, kid, R, setup.values == "cell")
        return
    deposit_nd(pos, seg, spec, vals, off, sums, np.array(g.resolved), np.array(g.lo, float),
               g.h.astype(float), np.array(g.n, np.int64), np.array(g.period, float),
               np.array([p > 0 for p in g.period]), setup.kernel.kid, R, GL_NODES, GL_WEIGHTS)
