"""The spatial grid of a coarse-graining: which axes are resolved, their cells and ranges.

``stattype`` names the resolved axes as in MercuryCG: ``O`` (none: everything averaged), ``X``,
``Y``, ``Z``, ``XY``, ``XZ``, ``YZ``, ``XYZ``. Averaged axes are integrated exactly over their
full extent (the kernel marginal); resolved axes are divided into ``n`` equal cells with values
at the cell midpoints (or exact cell averages, see :mod:`granular_cg.cg.deposit`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

AXES = "xyz"
STATTYPES = ("O", "X", "Y", "Z", "XY", "XZ", "YZ", "XYZ")


@dataclass(frozen=True)
class Grid:
    """Cells along resolved axes, full extent along averaged ones.

    ``lo``/``hi`` are the range of every axis (for averaged axes, the extent the field is
    averaged over); ``n`` the cell counts (1 on averaged axes); ``period`` the box length of
    periodic axes (0 where not periodic).
    """

    stattype: str
    lo: tuple[float, float, float]
    hi: tuple[float, float, float]
    n: tuple[int, int, int]
    period: tuple[float, float, float]
    #: 3, or 2 for a 2D run (discs in the x-y plane): z is then out of the plane, never
    #: resolved, and fields are per unit area (z is integrated over, not averaged)
    dimension: int = 3

    @property
    def resolved(self) -> tuple[bool, bool, bool]:
        return tuple(a.upper() in self.stattype for a in AXES)  # type: ignore[return-value]

    @property
    def resolved_names(self) -> list[str]:
        return [a for a, r in zip(AXES, self.resolved, strict=True) if r]

    @property
    def ndim(self) -> int:
        return sum(self.resolved)

    @property
    def h(self) -> np.ndarray:
        return (np.asarray(self.hi) - np.asarray(self.lo)) / np.asarray(self.n)

    @property
    def averaged_extent(self) -> float:
        """Product of the extents of the averaged axes (the divisor of the marginal sums);
        in 2D the out-of-plane z is integrated over, not averaged (fields per unit area)."""
        ext = np.asarray(self.hi) - np.asarray(self.lo)
        return float(np.prod([e for a, (e, r) in enumerate(zip(ext, self.resolved, strict=True))
                              if not r and not (self.dimension == 2 and a == 2)]))

    def midpoints(self, axis: int) -> np.ndarray:
        return self.lo[axis] + (np.arange(self.n[axis]) + 0.5) * self.h[axis]

    def coords(self) -> dict[str, np.ndarray]:
        return {AXES[a]: self.midpoints(a) for a in range(3) if self.resolved[a]}

    @classmethod
    def make(cls, stattype: str, box_lo: Sequence[float], box_hi: Sequence[float],
             periodic: Sequence[bool], n: int | None = None,
             counts: Sequence[int | None] = (None, None, None),
             ranges: Sequence[tuple[float, float] | None] = (None, None, None),
             dimension: int = 3,
             extent: Sequence[tuple[float, float] | None] = (None, None, None)) -> Grid:
        """Grid from options: ``n`` for every resolved axis unless ``counts`` says otherwise;
        ranges default to ``extent`` (where the particles' kernels reach, on a resolved
        non-periodic axis), else to the box (an averaged axis averages over the box)."""
        stattype = stattype.upper()
        if stattype not in STATTYPES:
            raise ValueError(f"unknown stattype {stattype!r}; expected one of {STATTYPES}")
        if dimension not in (2, 3):
            raise ValueError(f"dimension must be 2 or 3, got {dimension}")
        if dimension == 2 and "Z" in stattype:
            raise ValueError(f"a 2D run lies in the x-y plane: stattype {stattype} resolves "
                             "z; use O, X, Y or XY")
        lo, hi, cells, period = [], [], [], []
        for a in range(3):
            res = AXES[a].upper() in stattype
            rng = ranges[a] or (extent[a] if res and not periodic[a] else None) or (
                float(box_lo[a]), float(box_hi[a]))
            if not rng[1] > rng[0]:
                raise ValueError(f"{AXES[a]} range must have max > min, got {rng}")
            lo.append(float(rng[0]))
            hi.append(float(rng[1]))
            res = AXES[a].upper() in stattype
            c = counts[a] if counts[a] is not None else (n if n is not None else 1)
            if res and int(c) < 1:
                raise ValueError(f"number of cells along {AXES[a]} must be >= 1, got {c}")
            cells.append(int(c) if res else 1)
            period.append(float(box_hi[a]) - float(box_lo[a]) if periodic[a] else 0.0)
        return cls(stattype, tuple(lo), tuple(hi), tuple(cells), tuple(period),  # type: ignore[arg-type]
                   dimension)
