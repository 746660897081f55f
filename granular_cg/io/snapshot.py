"""The unit of streaming: one snapshot of particles and (optionally) their contacts.

Readers in :mod:`granular_cg.io` yield :class:`Snapshot` objects one at a time; the
coarse-graining engine consumes them one at a time. Nothing holds more than one.

Conventions (shared by every reader and the engine):

- positions ``x`` are in the chute frame (x downslope, y cross-slope, z normal to the base),
  wrapped or unwrapped: the engine applies minimum images across periodic faces itself;
- ``Contacts`` lists each contact once, with ``force`` the *total* (normal + tangential)
  force on particle ``id1`` due to particle ``id2``; the engine applies ``-force`` to ``id2``;
- ``types`` are the engine's atom types; which are species and which are the boundary is
  told by a :class:`TypeMap`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Contacts:
    """Contacts of one snapshot: each pair once, total force on ``id1`` due to ``id2``."""

    id1: np.ndarray  # (M,) int64
    id2: np.ndarray  # (M,) int64
    force: np.ndarray  # (M, 3) float64
    source: str = ""

    def __len__(self) -> int:
        return int(self.id1.shape[0])


#: atom type of the virtual particles that stand for walls (see granular_cg.io.walls)
WALL_TYPE = -1


@dataclass
class Snapshot:
    """Particles of one snapshot (arrays of equal length N) and their contacts."""

    timestep: int
    time: float
    box_lo: np.ndarray  # (3,)
    box_hi: np.ndarray  # (3,)
    periodic: tuple[bool, bool, bool]
    ids: np.ndarray  # (N,) int64
    types: np.ndarray  # (N,) int64
    x: np.ndarray  # (N, 3) positions
    v: np.ndarray  # (N, 3) velocities
    radius: np.ndarray  # (N,)
    mass: np.ndarray  # (N,)
    contacts: Contacts | None = None
    source: str = ""  # file the particles came from
    index: int = 0  # position of this snapshot within its file (0-based)

    def __len__(self) -> int:
        return int(self.ids.shape[0])

    @property
    def box_length(self) -> np.ndarray:
        return self.box_hi - self.box_lo

    def where(self) -> str:
        """Human-readable location for error messages."""
        return f"snapshot {self.index} (timestep {self.timestep})"


@dataclass
class TypeMap:
    """Which atom types form which species, and which are the boundary (frozen base, walls).

    ``species`` maps a species label (``"1"``, ``"2"``, ...) to its atom types, in order.
    ``intrinsic_density`` (optional) maps the label to the material density rho_p, used
    for volume fractions; without it the volume fraction is computed from particle volumes.
    """

    species: dict[str, tuple[int, ...]]
    boundary: tuple[int, ...] = ()
    intrinsic_density: dict[str, float] = field(default_factory=dict)

    @property
    def labels(self) -> list[str]:
        return list(self.species)

    def species_index(self, types: np.ndarray) -> np.ndarray:
        """Per-particle species index 0..n-1, ``-1`` for boundary, ``-2`` for unknown types."""
        lut_size = int(max([0, *[t for ts in self.species.values() for t in ts],
                            *self.boundary, int(types.max(initial=0))])) + 1
        lut = np.full(lut_size, -2, dtype=np.int64)
        for k, ts in enumerate(self.species.values()):
            lut[list(ts)] = k
        if self.boundary:
            lut[list(self.boundary)] = -1
        out = lut[np.clip(types, 0, None)]
        out[types == WALL_TYPE] = -1  # the contact points of wall contacts: boundary
        return out
