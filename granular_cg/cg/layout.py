"""The sums layout: every additive sum of the engine declared once (thesis Ch. 3).

Each :class:`Sum` has a name, a size (1 scalar, 3 vector, 9 tensor, row-major) and a kind,
which says how the engine deposits it:

- ``particle``: a value per particle at its centre, ``sum_i value_i psi(r - r_i)``; the
  entry carries the function computing the value from the snapshot;
- ``branch``: a value per contact side, line-integrated along the particle's branch vector
  (``chi_ij``, Eq. 3.37);
- ``contact_point``: a value per contact, deposited at the contact point c_ij (Eq. 3.33).

The slots of the sums array, the offsets handed to the compiled kernels, the additive fields
of :func:`granular_cg.cg.fields.derive` and their NetCDF names all come from :data:`SUMS`.
Adding a particle field is one entry here (with its value function and the name and
attributes of the field it gives); branch and contact-point sums also need their deposit in
:mod:`granular_cg.cg.deposit`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from granular_cg.io.snapshot import Snapshot

PARTICLE, BRANCH, CONTACT_POINT = "particle", "branch", "contact_point"
KINDS = (PARTICLE, BRANCH, CONTACT_POINT)

#: value per particle from the snapshot and its contact count
ParticleValue = Callable[[Snapshot, np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Sum:
    """One additive sum: ``size`` components of kind ``kind``."""

    name: str
    size: int
    kind: str
    definition: str
    equation: str = ""
    field: str | None = None  # the additive field it is written as (None: used by others)
    value: ParticleValue | None = None  # particle kind: the per-particle value


# per-particle values (module-level functions, so that a layout pickles to worker processes)
def mass(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    return snap.mass


def volume(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    return (4.0 / 3.0) * np.pi * snap.radius ** 3


def area(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    """Disc area pi r^2: the 'volume' of a particle of a 2D run."""
    return np.pi * snap.radius ** 2


def one(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    return np.ones(len(snap))


def contact_count(_: Snapshot, ncontact: np.ndarray) -> np.ndarray:
    return ncontact


def momentum(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    return snap.mass[:, None] * snap.v


def momentum_flux(snap: Snapshot, _: np.ndarray) -> np.ndarray:
    return (snap.mass[:, None, None] * snap.v[:, :, None] * snap.v[:, None, :]).reshape(-1, 9)


SUMS: tuple[Sum, ...] = (
    Sum("mass", 1, PARTICLE, "sum_i m_i psi_i", "3.13", "density", mass),
    Sum("volume", 1, PARTICLE, "sum_i (pi/6) d_i^3 psi_i", "", "volume_fraction", volume),
    Sum("number", 1, PARTICLE, "sum_i psi_i", "", "number_density", one),
    Sum("contacts", 1, PARTICLE, "sum_i z_i psi_i (z_i: contacts of i, boundary included)",
        "", None, contact_count),
    Sum("momentum", 3, PARTICLE, "sum_i m_i v_i psi_i", "3.19", "momentum_density", momentum),
    Sum("momentum_flux", 9, PARTICLE, "sum_i m_i v_i (x) v_i psi_i", "3.40", "momentum_flux",
        momentum_flux),
    Sum("contact_stress", 9, BRANCH, "sum_i sum_j f_ij (x) b_ij chi_ij", "3.37",
        "contact_stress"),
    Sum("drag", 3, CONTACT_POINT, "sum_{i in nu} sum_{j in eta != nu} f_ij psi(r - c_ij)",
        "3.33", "drag"),
    Sum("traction", 3, CONTACT_POINT, "sum_{i in nu} sum_{j in boundary} f_ij psi(r - c_ij)",
        "", "boundary_traction"),
)


class SumsLayout:
    """Offsets of the sums in the last axis of the sums array, in declaration order.

    Particle sums come first and contiguously (one deposit pass fills them all).
    """

    def __init__(self, sums: tuple[Sum, ...]) -> None:
        kinds = [s.kind for s in sums]
        if any(k not in KINDS for k in kinds):
            raise ValueError(f"unknown sum kind in {kinds}; expected {KINDS}")
        if kinds != sorted(kinds, key=KINDS.index):
            raise ValueError("declare particle sums first, then branch, then contact-point")
        if len({s.name for s in sums}) != len(sums):
            raise ValueError("two sums share a name")
        self.sums = sums
        self._slices: dict[str, slice] = {}
        start = 0
        for s in sums:
            self._slices[s.name] = slice(start, start + s.size)
            start += s.size
        self.ncomp = start
        self.n_particle = sum(s.size for s in sums if s.kind == PARTICLE)

    def __getitem__(self, name: str) -> slice:
        return self._slices[name]

    def start(self, name: str) -> int:
        return self._slices[name].start

    def index(self, name: str) -> int:
        """The slot of a scalar sum."""
        sl = self._slices[name]
        if sl.stop - sl.start != 1:
            raise ValueError(f"{name} is not a scalar sum")
        return sl.start

    def of_kind(self, kind: str) -> list[Sum]:
        return [s for s in self.sums if s.kind == kind]

    def particle_values(self, snap: Snapshot, ncontact: np.ndarray) -> np.ndarray:
        """(N, n_particle) values of every particle sum, in layout order."""
        vals = np.empty((len(snap), self.n_particle))
        for s in self.of_kind(PARTICLE):
            sl = self[s.name]
            vals[:, sl] = np.asarray(s.value(snap, ncontact)).reshape(len(snap),
                                                                      sl.stop - sl.start)
        return vals  # a snapshot without particles (a pour's first) has no rows


LAYOUT = SumsLayout(SUMS)
NCOMP = LAYOUT.ncomp

#: the sums of a 2D run (LAMMPS 'dimension 2': discs in the x-y plane): the volume sum holds
#: disc areas, so volume_fraction is the area fraction
LAYOUT_2D = SumsLayout(tuple(
    Sum(s.name, s.size, s.kind, "sum_i pi r_i^2 psi_i (2D: disc areas)", s.equation, s.field,
        area) if s.name == "volume" else s for s in SUMS))
