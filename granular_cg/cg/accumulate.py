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

from dataclasses import dataclass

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
from granular_cg.errors import InputError
from granular_cg.io.snapshot import Snapshot, TypeMap


@dataclass(frozen=True)
class Setup:
    """Everything fixed across snapshots: grid, kernel, evaluation mode, species map."""

    grid: Grid
    kernel: Kernel
    type_map: TypeMap
    values: str = "point"  # "point" (cell midpoints) or "cell" (exact cell averages)
    averaging: str = "exact"  # "exact" marginals or MercuryCG's "kernel1d"
    layout: SumsLayout = LAYOUT  # the slots of the sums

    @property
    def n_species(self) -> int:
        return len(self.type_map.species)

    def empty(self) -> np.ndarray:
        return np.zeros((self.n_species, *self.grid.n, self.layout.ncomp))

    @property
    def contact_offsets(self) -> tuple[int, int, int]:
        """Slots of the contact stress (branch), drag and traction (contact point)."""
        return tuple(self.layout.start(n) for n in ("contact_stress", "drag", "traction"))


def snapshot_sums(snap: Snapshot, setup: Setup, out: np.ndarray | None = None) -> np.ndarray:
    """Add the kernel sums of one snapshot to ``out`` (a new zero array if None) and return it.

    ``out`` has shape (n_species, nx, ny, nz, ncomp); averaged axes have length one and are
    not yet divided by their extent (see :func:`granular_cg.cg.fields.derive`).
    """
    sums = setup.empty() if out is None else out
    spec = _species(snap, setup.type_map)
    ncontact = np.zeros(len(snap), dtype=np.float64)
    if snap.contacts is not None and len(snap.contacts):
        _contacts(snap, spec, setup, sums, ncontact)
    vals = setup.layout.particle_values(snap, ncontact)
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
    f = np.ascontiguousarray(c.force, dtype=np.float64)
    si, sj = spec[i], spec[j]
    keep = (si >= 0) | (sj >= 0)  # boundary-boundary contacts carry nothing
    if not keep.all():
        i, j, f, si, sj = i[keep], j[keep], f[keep], si[keep], sj[keep]
    box = np.asarray(snap.box_length, dtype=np.float64)
    xj, cpt, nrm, li, lj, bad = contact_geometry(snap.x, snap.radius, i, j, box,
                                                 np.array(snap.periodic))
    if bad >= 0:
        raise InputError(f"particles {snap.ids[i[bad]]} and {snap.ids[j[bad]]} are in contact "
                         "at the same position", path=c.source, where=snap.where())
    n = len(snap)
    ncontact += np.bincount(i[si >= 0], minlength=n) + np.bincount(j[sj >= 0], minlength=n)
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


def _index_of(snap: Snapshot, ids: np.ndarray) -> np.ndarray:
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
