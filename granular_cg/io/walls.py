"""Particle-wall contacts (LAMMPS ``fix wall/gran ... contacts``) as boundary contacts.

``fix ID group wall/gran ... contacts`` gives each atom a per-atom array of 8 columns,
dumped as ``f_ID[1]`` ... ``f_ID[8]``: 1 when the atom touches the wall, the force on the
atom (columns 2-4), the contact point (5-7) and the atom's radius (8). A wall contact is a
contact with the boundary at that point: the atom carries the stress along its branch from
its centre to the contact point, and the force enters the boundary traction (Weinhart et
al. 2012, "From discrete particles to continuum fields near a boundary").

So that every deposit path treats it as a bulk-boundary contact, each wall contact becomes
a virtual boundary particle (type :data:`~granular_cg.io.snapshot.WALL_TYPE`, the atom's
radius) placed at the atom's mirror image through the contact point, and a contact between
the two: the contact point computed from that pair is the wall's contact point exactly.
Virtual particles are boundary: they add nothing to the particle sums.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io.snapshot import WALL_TYPE, Contacts, Snapshot

_PLANES = {"xplane": 0, "yplane": 1, "zplane": 2}


@dataclass(frozen=True)
class WallFix:
    """Where a dump holds the wall contacts of one wall fix.

    ``ID`` (LAMMPS ``fix ID ... wall/gran ... contacts``): the 7 columns ``f_ID[1..7]``
    (flag, force on the atom, contact point). ``ID:zplane=POS`` (LIGGGHTS ``fix ID ...
    wall/gran ... primitive type T zplane POS store_force yes``, likewise ``xplane``,
    ``yplane``): the wall's force on each atom, ``f_force_ID[1..3]``; a plane touches an
    atom at the atom's foot on the plane, so that is the contact point, and atoms with a
    nonzero force are the ones touching.
    """

    fix: str
    axis: int | None = None  # the plane's normal axis (LIGGGHTS store_force), else None
    position: float = 0.0

    @classmethod
    def parse(cls, spec: str) -> WallFix:
        fix, _, plane = spec.partition(":")
        if not plane:
            return cls(fix)
        kind, _, pos = plane.partition("=")
        try:
            return cls(fix, _PLANES[kind], float(pos))
        except (KeyError, ValueError):
            raise InputError(f"--wall-fix {spec!r}: expected ID (LAMMPS 'contacts') or "
                             "ID:xplane=POS, ID:yplane=POS, ID:zplane=POS (LIGGGHTS "
                             "'store_force yes' on a primitive plane)") from None

    def columns(self) -> list[str]:
        if self.axis is None:
            return wall_columns(self.fix)
        return [f"f_force_{self.fix}[{k}]" for k in range(1, 4)]

    def rows(self, table: np.ndarray, x: np.ndarray) -> np.ndarray:
        """(N, 7) flag, force, contact point of every atom from its ``columns()`` values."""
        if self.axis is None:
            return table
        point = x.copy()
        point[:, self.axis] = self.position
        touching = np.any(table != 0.0, axis=1).astype(float)
        return np.column_stack([touching, table, point])


def wall_columns(fix: str) -> list[str]:
    """The dump column names of ``fix wall/gran ... contacts`` with fix ID ``fix``."""
    return [f"f_{fix}[{k}]" for k in range(1, 8)]


def with_walls(snap: Snapshot, walls: list[np.ndarray], *, path: str, where: str) -> Snapshot:
    """``snap`` with the wall contacts of ``walls`` (per fix: an (N, 7) array of the columns
    flag, fx, fy, fz, cx, cy, cz) added as virtual boundary particles and contacts."""
    rows = [w[w[:, 0] > 0.5] if len(w) else w for w in walls]
    atoms = [np.flatnonzero(w[:, 0] > 0.5) for w in walls]
    if not any(len(a) for a in atoms):
        return snap
    idx = np.concatenate(atoms)
    data = np.concatenate(rows)
    force, point = data[:, 1:4], data[:, 4:7]
    if not np.all(np.isfinite(data)):
        raise InputError("non-finite wall force or contact point", path=path, where=where)
    x = snap.x[idx]
    if np.any(np.linalg.norm(x - point, axis=1) <= 0.0):
        raise InputError("a wall contact point coincides with its atom's centre", path=path,
                         where=where)
    n = len(idx)
    first = int(snap.ids.max(initial=0)) + 1
    vids = np.arange(first, first + n, dtype=np.int64)
    walls_c = Contacts(snap.ids[idx], vids, force, source=path)
    contacts = walls_c if snap.contacts is None else Contacts(
        np.concatenate([snap.contacts.id1, walls_c.id1]),
        np.concatenate([snap.contacts.id2, walls_c.id2]),
        np.concatenate([snap.contacts.force, walls_c.force]), source=snap.contacts.source)
    return replace(snap, ids=np.concatenate([snap.ids, vids]),
                   types=np.concatenate([snap.types, np.full(n, WALL_TYPE, np.int64)]),
                   x=np.concatenate([snap.x, 2.0 * point - x]),
                   v=np.concatenate([snap.v, np.zeros((n, 3))]),
                   radius=np.concatenate([snap.radius, snap.radius[idx]]),
                   mass=np.concatenate([snap.mass, snap.mass[idx]]), contacts=contacts)
