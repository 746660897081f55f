"""Checks of an engine's chute output against the physics the deck asks for.

These read whole text dumps (all columns, including per-atom forces that the streaming
readers of :mod:`granular_cg.io` do not carry) and are meant for small runs: tests,
benchmarks and a user's sanity check of a new engine build.

- :func:`contact_force_residual`: summing the listed contact forces per atom (+f on id1,
  -f on id2) must give each flowing particle's contact force ``f - m g``. This pins the
  sign convention (force on id1 due to id2), completeness (base contacts listed, no pair
  twice) and the normal + tangential split.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from granular_cg.errors import InputError


@dataclass
class Table:
    """One snapshot of a LAMMPS-style text dump (particles or local entries)."""

    step: int
    time: float | None
    box: np.ndarray  # (3, 2) lo, hi
    flags: list[str]
    columns: dict[str, np.ndarray]

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def vector(self, *names: str) -> np.ndarray:
        return np.stack([self.columns[n] for n in names], axis=1)


def read_table(path: str | Path) -> Table:
    """The first snapshot of a text dump; InputError naming the line if malformed."""
    path = Path(path)
    lines = path.read_text().splitlines()
    step, time_, box, flags, columns, n = None, None, None, [], None, None
    i = 0
    try:
        while i < len(lines) and columns is None:
            line = lines[i]
            if line.strip() == "ITEM: TIME":
                time_ = float(lines[i + 1])
                i += 2
            elif line.startswith("ITEM: TIMESTEP"):
                step = int(lines[i + 1].split()[0])
                i += 2
            elif line.startswith("ITEM: NUMBER OF"):
                n = int(lines[i + 1])
                i += 2
            elif line.startswith("ITEM: BOX BOUNDS"):
                flags = line.split()[3:]
                box = np.array([[float(v) for v in lines[i + k].split()[:2]] for k in (1, 2, 3)])
                i += 4
            elif line.startswith(("ITEM: ATOMS", "ITEM: ENTRIES")):
                names = line.split()[2:]
                rows = [ln.split() for ln in lines[i + 1:i + 1 + (n or 0)]]
                data = np.array(rows, dtype=float).reshape(len(rows), len(names))
                columns = {name: data[:, k] for k, name in enumerate(names)}
            else:
                i += 1
    except (ValueError, IndexError) as exc:
        raise InputError(f"malformed dump ({exc})", path=str(path), where=f"line {i + 1}") from None
    if step is None or columns is None or box is None:
        raise InputError("expected ITEM: TIMESTEP, BOX BOUNDS and ATOMS/ENTRIES sections",
                         path=str(path))
    return Table(step=step, time=time_, box=box, flags=flags, columns=columns)


def contact_force_vectors(contacts: Table, layout: dict) -> np.ndarray:
    """Total force on id1 due to id2 from a contact table and a column map
    (``{"id1", "id2", "f": [3]}`` or ``{"id1", "id2", "fn": [3], "ft": [3]}``)."""
    if "f" in layout:
        return contacts.vector(*layout["f"])
    return contacts.vector(*layout["fn"]) + contacts.vector(*layout["ft"])


@dataclass
class Residual:
    """Per-atom contact force balance of one snapshot."""

    max_abs: float  # max |sum of listed contact forces - (f - m g)| over flowing particles
    max_force: float  # max |contact force| listed (the scale of the residual)
    contacts: int
    base_contacts: int
    duplicate_pairs: int

    @property
    def relative(self) -> float:
        return self.max_abs / self.max_force if self.max_force > 0 else 0.0


def contact_force_residual(particles: Table, contacts: Table, manifest: dict) -> Residual:
    """Compare summed contact forces with ``f - m g`` for every flowing particle
    (except any touching the floor wall below the base, whose force is not listed)."""
    layout = manifest["dumps"]["contact_columns"]
    ids = particles["id"].astype(np.int64)
    order = np.argsort(ids)
    id1 = contacts[layout["id1"]].astype(np.int64)
    id2 = contacts[layout["id2"]].astype(np.int64)
    i1 = order[np.searchsorted(ids, id1, sorter=order)]
    i2 = order[np.searchsorted(ids, id2, sorter=order)]
    force = contact_force_vectors(contacts, layout)
    summed = np.zeros((len(ids), 3))
    np.add.at(summed, i1, force)
    np.add.at(summed, i2, -force)
    gravity = np.asarray(manifest["gravity"], dtype=float)
    expected = particles.vector("fx", "fy", "fz") - particles["mass"][:, None] * gravity
    boundary = np.isin(particles["type"].astype(int), manifest["boundary"]["types"])
    flowing = ~boundary
    floor = manifest["boundary"].get("floor_wall_z")
    if floor is not None:  # wall forces are not listed: leave out particles touching it
        flowing &= particles["z"] - particles["radius"] > floor
    pairs = np.sort(np.stack([id1, id2], axis=1), axis=1)
    unique = len(np.unique(pairs, axis=0)) if len(pairs) else 0
    diff = np.abs(summed[flowing] - expected[flowing])
    return Residual(max_abs=float(diff.max()) if diff.size else 0.0,
                    max_force=float(np.abs(force).max()) if force.size else 0.0,
                    contacts=len(id1), base_contacts=int((boundary[i1] | boundary[i2]).sum()),
                    duplicate_pairs=len(pairs) - unique)
