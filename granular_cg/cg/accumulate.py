"""Additive sums of one snapshot on a grid (thesis Ch. 3): the reducible core of the engine.

For each species nu and cell, :func:`snapshot_sums` returns the kernel sums declared in
:data:`granular_cg.cg.layout.SUMS` (mass, volume, number, contacts, momentum, momentum flux,
contact stress, drag, traction), in the slots that layout gives them.

Sums are plain additions over particles and contacts, so snapshots can be processed anywhere
(other processes, a Dask cluster) and reduced by adding arrays. Contact geometry follows
docs/science.md sec. 2: n_ij = (r_i - r_j)/|r_i - r_j| with minimum images, overlap
delta = a_i + a_j - |r_ij|, contact point c_ij = r_i - (a_i - delta/2) n_ij, branch vector
b_ij = r_i - c_ij; each particle carries the stress along its own branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from granular_cg.cg.deposit import (
    GL_NODES,
    GL_WEIGHTS,
    contact_geometry,
    contacts_1d,
    contacts_nd,
    deposit_0d,
    deposit_1d,
    deposit_nd,
)
from granular_cg.cg.grid import Grid
from granular_cg.cg.kernels import Kernel
from granular_cg.cg.layout import LAYOUT, SumsLayout
from granular_cg.cg.moments import Line, Stencil, line_sums, stencil
from granular_cg.errors import InputError
from granular_cg.io.snapshot import Snapshot, TypeMap
from granular_cg.jitstart import njit


@dataclass(frozen=True)
class Setup:
    """Everything fixed across snapshots: grid, kernel, evaluation mode, species map."""

    grid: Grid
    kernel: Kernel
    type_map: TypeMap
    values: str = "point"  # "point" (cell midpoints) or "cell" (exact cell averages)
    averaging: str = "exact"  # "exact" marginals or MercuryCG's "kernel1d"
    layout: SumsLayout = LAYOUT  # the slots of the sums
    direct: bool = False  # True: always the direct loops (no cell moments)

    @property
    def n_species(self) -> int:
        return len(self.type_map.species)

    @property
    def shape(self) -> tuple[int, ...]:
        """The shape of one snapshot's sums: species, the grid's cells, the layout's slots."""
        return (self.n_species, *self.grid.n, self.layout.ncomp)

    def empty(self) -> np.ndarray:
        return np.zeros(self.shape)

    @property
    def nbytes(self) -> int:
        """The bytes of :meth:`empty`, without allocating them (the memory estimate)."""
        return 8 * math.prod(self.shape)

    @cached_property
    def stencil(self) -> Stencil | None:
        """The moments table of the one-axis fast path (None: use the direct loops)."""
        g = self.grid
        if self.direct or g.ndim != 1 or self.values != "point":
            return None
        a = g.resolved.index(True)
        if g.period[a] > 0 and abs(g.n[a] * g.h[a] - g.period[a]) > 1e-9 * g.period[a]:
            return None  # a periodic axis whose grid does not tile one period
        return stencil(self.kernel.kid_for(self.averaging), self.kernel.cutoff, float(g.h[a]))

    @property
    def line(self) -> Line:
        """The resolved axis of a one-axis grid."""
        g = self.grid
        a = g.resolved.index(True)
        return Line(a, float(g.lo[a]), float(g.h[a]), int(g.n[a]), float(g.period[a]))

    @property
    def contact_offsets(self) -> tuple[int, int, int]:
        """Slots of the contact stress (branch), drag and traction (contact point)."""
        return tuple(self.layout.start(n) for n in ("contact_stress", "drag", "traction"))


class Prepared(NamedTuple):
    """What the deposits need of one snapshot whatever the grid and kernel (one layout and
    type map): species of the particles, the contacts that carry something (indices,
    forces, species), the particle values of the layout. Made once per snapshot, on the
    read-ahead thread when there is one."""

    spec: np.ndarray
    i: np.ndarray
    j: np.ndarray
    f: np.ndarray
    si: np.ndarray
    sj: np.ndarray
    vals: np.ndarray


def prepare(snap: Snapshot, setup: Setup) -> Prepared:
    """The grid-independent part of :func:`snapshot_sums`."""
    spec = _species(snap, setup.type_map)
    i, j, f, si, sj, ncontact = _contact_arrays(snap, spec)
    vals = np.ascontiguousarray(setup.layout.particle_values(snap, ncontact), np.float64)
    return Prepared(np.ascontiguousarray(spec, np.int64), i, j, f, si, sj, vals)


def snapshot_sums(snap: Snapshot, setup: Setup, out: np.ndarray | None = None,
                  prepared: Prepared | None = None) -> np.ndarray:
    """Add the kernel sums of one snapshot to ``out`` (a new zero array if None) and return it.

    ``out`` has shape (n_species, nx, ny, nz, ncomp); averaged axes have length one and are
    not yet divided by their extent (see :func:`granular_cg.cg.fields.derive`).
    ``prepared`` is :func:`prepare` of this snapshot for this setup's layout and type map.
    """
    sums = setup.empty() if out is None else out
    prep = prepare(snap, setup) if prepared is None else prepared
    if setup.stencil is not None:
        _line(snap, prep, setup, sums)
        return sums
    if len(prep.i):
        _contacts(snap, prep, setup, sums)
    _deposit(snap.x, None, prep.spec, prep.vals, 0, sums, setup, snap)
    return sums


def _line(snap: Snapshot, prep: Prepared, setup: Setup, sums: np.ndarray) -> None:
    """One resolved axis, polynomial kernel, midpoint values: particles and contacts in one
    pass by cell moments (:mod:`granular_cg.cg.moments`)."""
    bad = line_sums(np.ascontiguousarray(snap.x, np.float64),
                    np.ascontiguousarray(snap.radius, np.float64), prep.spec, prep.vals,
                    (prep.i, prep.j, prep.f, prep.si, prep.sj),
                    np.asarray(snap.box_length, dtype=np.float64), np.array(snap.periodic),
                    tuple(setup.line), tuple(setup.stencil), setup.contact_offsets,
                    _line_view(sums, setup.line.axis))
    if bad >= 0:
        _coincident(snap, prep.i, prep.j, bad)


def _contact_arrays(snap: Snapshot, spec: np.ndarray) -> tuple[np.ndarray, ...]:
    """Indices, forces and species of the contacts that carry something, and the number of
    contacts of every particle (boundary contacts included)."""
    n = len(snap)
    c = snap.contacts
    if c is None or not len(c):
        none = np.zeros(0, np.int64)
        return none, none, np.zeros((0, 3)), none, none, np.zeros(n)
    ids = np.asarray(snap.ids, np.int64)
    top = int(ids.max(initial=-1))
    if n and 0 <= int(ids.min()) and top <= 4 * n + 1024:  # ids index a table: one pass
        bad, i, j, f, si, sj, ncontact = _contact_rows(
            ids, top, np.asarray(c.id1, np.int64), np.asarray(c.id2, np.int64),
            np.asarray(spec, np.int64), np.ascontiguousarray(c.force, dtype=np.float64))
        if bad >= 0:
            index_of(snap, c.id1[bad:bad + 1])
            index_of(snap, c.id2[bad:bad + 1])  # one of the two raises
        return i, j, f, si, sj, ncontact
    i, j = index_of(snap, c.id1), index_of(snap, c.id2)
    f = np.ascontiguousarray(c.force, dtype=np.float64)
    si, sj = spec[i], spec[j]
    keep = (si >= 0) | (sj >= 0)  # boundary-boundary contacts carry nothing
    if not keep.all():
        i, j, f, si, sj = i[keep], j[keep], f[keep], si[keep], sj[keep]
    ncontact = (np.bincount(i[si >= 0], minlength=n)
                + np.bincount(j[sj >= 0], minlength=n)).astype(np.float64)
    return (i.astype(np.int64), j.astype(np.int64), f, si.astype(np.int64),
            sj.astype(np.int64), ncontact)


@njit(cache=True, nogil=True)
def _contact_rows(ids: np.ndarray, top: int, id1: np.ndarray, id2: np.ndarray,
                  spec: np.ndarray, force: np.ndarray) -> tuple:
    """:func:`_contact_arrays` in one pass when the particle ids index a table (0 <= id <=
    top): (first contact with an unknown id or -1, i, j, f, si, sj, contacts per particle)."""
    lut = np.full(top + 1, -1, np.int64)
    for p in range(ids.shape[0]):
        lut[ids[p]] = p
    m = id1.shape[0]
    i = np.empty(m, np.int64)
    j = np.empty(m, np.int64)
    f = np.empty((m, 3))
    si = np.empty(m, np.int64)
    sj = np.empty(m, np.int64)
    ncontact = np.zeros(ids.shape[0])
    kept = 0
    for k in range(m):
        a, b = id1[k], id2[k]
        if a < 0 or a > top or b < 0 or b > top or lut[a] < 0 or lut[b] < 0:
            return k, i[:0], j[:0], f[:0], si[:0], sj[:0], ncontact
        pa, pb = lut[a], lut[b]
        sa, sb = spec[pa], spec[pb]
        if sa < 0 and sb < 0:  # boundary-boundary contacts carry nothing
            continue
        i[kept], j[kept], si[kept], sj[kept] = pa, pb, sa, sb
        for r in range(3):
            f[kept, r] = force[k, r]
        if sa >= 0:
            ncontact[pa] += 1.0
        if sb >= 0:
            ncontact[pb] += 1.0
        kept += 1
    return -1, i[:kept], j[:kept], f[:kept], si[:kept], sj[:kept], ncontact


def _coincident(snap: Snapshot, i: np.ndarray, j: np.ndarray, bad: int) -> None:
    raise InputError(f"particles {snap.ids[i[bad]]} and {snap.ids[j[bad]]} are in contact "
                     "at the same position", path=snap.contacts.source, where=snap.where())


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


def _contacts(snap: Snapshot, prep: Prepared, setup: Setup, sums: np.ndarray) -> None:
    i, j, f, si, sj = prep.i, prep.j, prep.f, prep.si, prep.sj
    box = np.asarray(snap.box_length, dtype=np.float64)
    xj, cpt, nrm, li, lj, bad = contact_geometry(snap.x, snap.radius, i, j, box,
                                                 np.array(snap.periodic))
    if bad >= 0:
        _coincident(snap, i, j, bad)
    g = setup.grid
    if g.ndim == 1:
        a = g.resolved.index(True)
        contacts_1d(snap.x[i], xj, cpt, nrm, f, li, lj, si, sj, _line_view(sums, a), a, g.lo[a],
                    float(g.h[a]), g.n[a], g.period[a], g.period[a] > 0,
                    setup.kernel.kid_for(setup.averaging), setup.kernel.cutoff,
                    setup.values == "cell", *setup.contact_offsets)
        return
    contacts_nd(cpt, nrm, f, li, lj, si, sj, sums, np.array(g.resolved),
                np.array(g.lo, float), g.h.astype(float), np.array(g.n, np.int64),
                np.array(g.period, float), np.array([p > 0 for p in g.period]),
                setup.kernel.kid, setup.kernel.cutoff, GL_NODES, GL_WEIGHTS,
                *setup.contact_offsets)


def force_warning(snap: Snapshot) -> str | None:
    """A warning when the contact forces of a snapshot are all along the contact normals
    (a map of ``compute pair/local fx fy fz``, which for the granular pair styles holds only
    the normal force) or all across them (only the tangential p1 p2 p3): the contact stress
    is then wrong. None when forces have both parts, or too few contacts to tell, or at
    step 0, where a fresh start (read_data, create_atoms) has no tangential history yet and
    every contact force is along its normal whatever the map."""
    c = snap.contacts
    if c is None or len(c) < 10 or snap.timestep == 0:
        return None
    _, _, _, nrm, bad = contact_frames(snap)
    f = np.asarray(c.force, dtype=np.float64)
    mag = np.linalg.norm(f, axis=1)
    use = mag > 0
    if bad >= 0 or use.sum() < 10:
        return None
    along = np.abs(np.einsum("ka,ka->k", f[use], nrm[use])) / mag[use]
    where = f"contacts of {c.source or snap.source}"
    if np.all(along > 1 - 1e-9):
        return (f"the {where} are all along the contact normals (no tangential part): for "
                "pair styles gran/* and granular, 'compute pair/local fx fy fz' gives only the "
                "normal force; map the tangential p1 p2 p3 too (--contact-columns "
                "lammps-pair-local, or fn=...,ft=...), or the stress lacks friction")
    if np.all(along < 1e-9):
        return (f"the {where} are all perpendicular to the contact normals (tangential "
                "only): the normal force is missing from the map (--contact-columns "
                "'...,fn=fx:fy:fz,ft=p1:p2:p3'); the contact stress would be far too small")
    return None


def contact_frames(snap: Snapshot) -> tuple[np.ndarray, ...]:
    """(i, j, xj, n, bad) of every contact of ``snap``: particle positions, the nearest image
    of j, the unit normal from j to i, and the first coincident pair (-1: none)."""
    c = snap.contacts
    i, j = index_of(snap, c.id1).astype(np.int64), index_of(snap, c.id2).astype(np.int64)
    xj, _, nrm, _, _, bad = contact_geometry(np.ascontiguousarray(snap.x, np.float64),
                                             np.ascontiguousarray(snap.radius, np.float64),
                                             i, j, np.asarray(snap.box_length, np.float64),
                                             np.array(snap.periodic))
    return i, j, xj, nrm, bad


def index_of(snap: Snapshot, ids: np.ndarray) -> np.ndarray:
    """Positions of contact ids in the particle arrays; InputError for unknown ids."""
    top = int(snap.ids.max(initial=-1))
    if len(snap) and 0 <= int(snap.ids.min()) and top <= 4 * len(snap) + 1024:
        lut = np.full(top + 1, -1, dtype=np.int64)
        lut[snap.ids] = np.arange(len(snap))
        inside = (ids >= 0) & (ids <= top)
        pos = np.where(inside, lut[np.clip(ids, 0, top)], -1)
        found = pos >= 0
    else:
        order = np.argsort(snap.ids, kind="stable")
        sorted_ids = snap.ids[order]
        k = np.clip(np.searchsorted(sorted_ids, ids), 0, max(len(sorted_ids) - 1, 0))
        found = sorted_ids[k] == ids if len(sorted_ids) else np.zeros(len(ids), bool)
        pos = order[k] if len(sorted_ids) else k
    if not found.all():
        missing = np.unique(ids[~found])[:5].tolist()
        raise InputError(f"contacts name particle ids {missing} that are not in the particle "
                         f"snapshot {snap.source}",
                         path=snap.contacts.source if snap.contacts else snap.source,
                         where=snap.where())
    return pos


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
        deposit_1d(pos, seg, spec, vals, off, _line_view(sums, a), a, g.lo[a], float(g.h[a]),
                   g.n[a],
                   g.period[a], g.period[a] > 0, kid, R, setup.values == "cell")
        return
    deposit_nd(pos, seg, spec, vals, off, sums, np.array(g.resolved), np.array(g.lo, float),
               g.h.astype(float), np.array(g.n, np.int64), np.array(g.period, float),
               np.array([p > 0 for p in g.period]), setup.kernel.kid, R, GL_NODES, GL_WEIGHTS)


def _line_view(sums: np.ndarray, axis: int) -> np.ndarray:
    """(n_species, n, ncomp) view of sums whose only resolved axis is ``axis``."""
    view = sums.reshape(sums.shape[0], sums.shape[1 + axis], sums.shape[-1])
    assert np.shares_memory(view, sums)
    return view
