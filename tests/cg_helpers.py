"""Synthetic snapshots and an in-memory source for the coarse-graining tests."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granular_cg.io.snapshot import Contacts, Snapshot, TypeMap

TWO_SPECIES = TypeMap({"1": (1,), "2": (2,)}, boundary=(3,))


def make_snapshot(x, v=None, radius=0.5, mass=None, types=1, box=((0, 0, 0), (4, 3, 5)),
                  periodic=(True, True, False), contacts=None, timestep=0, time=0.0):
    x = np.atleast_2d(np.asarray(x, float))
    n = len(x)
    radius = np.broadcast_to(np.asarray(radius, float), (n,)).copy()
    mass = (np.pi / 6 * (2 * radius) ** 3 * 6 / np.pi if mass is None
            else np.broadcast_to(np.asarray(mass, float), (n,)).copy())
    v = np.zeros((n, 3)) if v is None else np.atleast_2d(np.asarray(v, float))
    return Snapshot(timestep=timestep, time=time, box_lo=np.asarray(box[0], float),
                    box_hi=np.asarray(box[1], float), periodic=tuple(periodic),
                    ids=np.arange(1, n + 1, dtype=np.int64),
                    types=np.broadcast_to(np.asarray(types, np.int64), (n,)).copy(),
                    x=x, v=v, radius=radius, mass=mass, contacts=contacts,
                    source="synthetic", index=timestep)


def contacts(pairs, forces):
    pairs = np.asarray(pairs, np.int64).reshape(-1, 2)
    return Contacts(pairs[:, 0], pairs[:, 1], np.asarray(forces, float).reshape(-1, 3),
                    source="synthetic-contacts")


@dataclass
class Ref:
    index: int
    timestep: int
    time: float
    path: str = "synthetic"


class ListSource:
    """A source over snapshots held in memory (tests only)."""

    def __init__(self, snaps, type_map=TWO_SPECIES, gravity=None, manifest=None):
        self.snaps = list(snaps)
        self.type_map = type_map
        self.gravity = gravity
        self.manifest = manifest
        self.dt = None
        self.refs = [Ref(k, s.timestep, s.time) for k, s in enumerate(self.snaps)]

    def read(self, ref):
        return self.snaps[ref.index]

    def __iter__(self):
        return iter(self.snaps)

    def __len__(self):
        return len(self.snaps)


def random_snapshot(rng, n=40, box=((0, 0, 0), (4, 3, 5)), time=0.0, timestep=0,
                    n_contacts=30, boundary_frac=0.2):
    lo, hi = np.asarray(box[0], float), np.asarray(box[1], float)
    x = lo + rng.random((n, 3)) * (hi - lo)
    x[:, 2] = lo[2] + 1.0 + rng.random(n) * (hi[2] - lo[2] - 2.0)
    v = rng.normal(size=(n, 3))
    radius = rng.uniform(0.3, 0.6, n)
    types = rng.choice([1, 2, 3], size=n, p=[0.4, 0.4, 0.2] if boundary_frac else [0.5, 0.5, 0])
    pairs = set()
    while len(pairs) < min(n_contacts, n * (n - 1) // 2):
        i, j = rng.choice(n, 2, replace=False)
        if (j + 1, i + 1) not in pairs:
            pairs.add((i + 1, j + 1))
    pairs = np.array(sorted(pairs))
    c = contacts(pairs, rng.normal(size=(len(pairs), 3)))
    return make_snapshot(x, v, radius, rng.uniform(0.5, 2.0, n), types, box, contacts=c,
                         time=time, timestep=timestep)
