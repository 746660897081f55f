"""A disordered monolayer base: frozen spheres of the flow's mean diameter placed at random
on a plane (``run-chute --base monolayer``).

This is MercuryDPM's ``MONOLAYER_DISORDERED`` rough bottom (``Chute::createBottom``, the
``Chute`` class's default): random sequential placement of non-overlapping spheres with
their centres on one plane, until ``MAX_FAILED`` consecutive random positions in a row
overlap a sphere already placed; a flat frictional wall half a radius below the centres
(MercuryDPM: ``zMin - r/2``) catches the flowing particles that reach it through the holes.
It is a second kind of rough base beside the thesis's settled slice. Weinhart, Thornton,
Luding & Bokhove (2012, Granular Matter 14:531), whose friction law the thesis uses in Ch. 2,
fitted it on the other kind: MercuryDPM's drivers for that paper
(``Drivers/Papers/FlowRulePaper/SilbertPeriodic.h``) build a ``MULTILAYER`` bottom, the
centres in a band 1.2 diameters thick just below the top of a settled frictionless layer,
frozen, as the thesis's rough base is (docs/science.md sec. 1).

granflow places the spheres periodically in x (and in y when the chute is periodic across
the slope), where MercuryDPM keeps every centre a radius from the box's faces, which leaves
a seam of lower coverage at the periodic boundary; with flat side walls the centres keep a
radius and a gap from the walls. The centres lie at ``z = -d/2``, so that the base's top is
at ``z = 0`` as the rough base's is (docs/science.md sec. 1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # layout imports this module (the floor's height)
    from granular_cg.dem.layout import Layout
    from granular_cg.dem.params import ChuteParams

#: consecutive failed placements after which the layer counts as full (MercuryDPM's 500)
MAX_FAILED = 500


@dataclass(frozen=True)
class Monolayer:
    """The centres of a disordered monolayer and how it was made."""

    x: np.ndarray
    y: np.ndarray
    z: float
    diameter: float
    attempts: int

    @property
    def count(self) -> int:
        return int(self.x.size)

    def coverage(self, area: float) -> float:
        """Fraction of the plane covered by the spheres' equatorial discs (random
        sequential adsorption of discs jams at 0.547; Feder 1980)."""
        return self.count * math.pi * self.diameter**2 / 4.0 / area


def place(length: float, ylo: float, yhi: float, *, diameter: float = 1.0,
          periodic_y: bool = True, seed: int = 1,
          max_failed: int = MAX_FAILED) -> Monolayer:
    """Random sequential placement of discs of ``diameter`` in ``[0, length) x [ylo, yhi)``
    (periodic in x, and in y when ``periodic_y``; otherwise centres in ``[ylo, yhi]``),
    stopped after ``max_failed`` overlapping tries in a row."""
    rng = np.random.default_rng(seed)
    width = yhi - ylo
    grid = _Grid(length, width, diameter, periodic_y)
    failed = attempts = 0
    while failed < max_failed:
        x, y = rng.uniform(0.0, length), rng.uniform(0.0, width)
        attempts += 1
        if grid.free(x, y):
            grid.add(x, y)
            failed = 0
        else:
            failed += 1
    xs, ys = grid.centres()
    return Monolayer(x=xs, y=ys + ylo, z=-0.5 * diameter, diameter=diameter,
                     attempts=attempts)


class _Grid:
    """Cells at least one diameter wide: a new centre can only touch the 3 x 3 cells
    around its own."""

    def __init__(self, length: float, width: float, d: float, periodic_y: bool) -> None:
        self.length, self.width, self.d, self.periodic_y = length, width, d, periodic_y
        self.nx = max(1, int(length // d))
        self.ny = max(1, int(width // d))
        self.cells: dict[tuple[int, int], list[tuple[float, float]]] = {}
        self.order: list[tuple[float, float]] = []

    def _cell(self, x: float, y: float) -> tuple[int, int]:
        return (min(int(x / self.length * self.nx), self.nx - 1),
                min(int(y / self.width * self.ny), self.ny - 1))

    def free(self, x: float, y: float) -> bool:
        """No centre already placed closer than a diameter (minimum image)."""
        i, j = self._cell(x, y)
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                jj = j + dj
                if not self.periodic_y and not 0 <= jj < self.ny:
                    continue
                for (px, py) in self.cells.get(((i + di) % self.nx, jj % self.ny), ()):
                    dx = _wrap(x - px, self.length)
                    dy = _wrap(y - py, self.width) if self.periodic_y else y - py
                    if dx * dx + dy * dy < self.d * self.d:
                        return False
        return True

    def add(self, x: float, y: float) -> None:
        self.cells.setdefault(self._cell(x, y), []).append((x, y))
        self.order.append((x, y))

    def centres(self) -> tuple[np.ndarray, np.ndarray]:
        xy = np.array(self.order, dtype=float).reshape(-1, 2)
        return xy[:, 0], xy[:, 1]


def _wrap(delta: float, period: float) -> float:
    return delta - period * round(delta / period)


def deck_lines(layer: Monolayer, base_type: int) -> str:
    """``create_atoms single`` lines, one per sphere (LAMMPS and LIGGGHTS syntax)."""
    return "\n".join(f"create_atoms    {base_type} single {float(x)!r} {float(y)!r} "
                     f"{float(layer.z)!r} units box"
                     for x, y in zip(layer.x, layer.y, strict=True))


def floor_height(diameter: float = 1.0) -> float:
    """The flat wall under the monolayer: half a radius below its centres (MercuryDPM)."""
    return -0.5 * diameter - 0.25 * diameter


def chute_monolayer(p: ChuteParams, layout: Layout) -> Monolayer:
    """The monolayer of a chute: its base's y range, periodic unless walled, and the base's
    seed (the rough base's insertion seed, the first of the derived seeds)."""
    from granular_cg.dem.params import derived_seeds

    return _placed(float(p.length), layout.base_ylo, layout.base_yhi, p.side_walls == "none",
                   derived_seeds(p.seed, 1)[0])


@lru_cache(maxsize=8)
def _placed(length: float, ylo: float, yhi: float, periodic_y: bool, seed: int) -> Monolayer:
    """One placement per chute (cached: the deck and the manifest ask for the same one)."""
    return place(length, ylo, yhi, periodic_y=periodic_y, seed=seed)


def base_placeholders(p: ChuteParams, layout: Layout, ctx: dict) -> dict[str, object]:
    """The placeholders of ``base.monolayer.tmpl`` (both engines'); the other bases need
    none."""
    if p.base != "monolayer":
        return {}
    layer = chute_monolayer(p, layout)
    return {"monolayer_atoms": deck_lines(layer, int(ctx["base_type"])),
            "monolayer_count": layer.count, "monolayer_diameter": layer.diameter,
            "monolayer_z": layer.z, "monolayer_max_failed": MAX_FAILED}
