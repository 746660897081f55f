"""Engine-neutral geometry of the chute deck: base settling, slicing, insertion regions.

The rough base follows the thesis's settle-slice-freeze procedure (docs/science.md sec. 1) with
a thinner settled layer: diameter-1 particles settle under gravity normal to a flat floor
into a static layer about ``BASE_LAYER`` thick; the layer top ``z_top`` is estimated from
the layer's centre of mass (``z_top = 2 z_cm``); the slice of centres in
``[z_top - 2.7, z_top - 1.0]`` (the thesis keeps ``[9.3, 11]`` of a ~12-thick layer, i.e.
the same depths below the top) is kept, frozen and translated so that its top is at
``z = 0``. A flat frictional wall below the base stops leaks. The flow then occupies
``z > 0``. While the base settles, contacts are frictionless (no spin is left in the
frozen particles) and damped harder (restitution ``SETTLE_RESTITUTION``) so that the layer
comes to rest whatever the chute's restitution; frictionless settling packs randomly and
densely, and the frozen slice is as rough as the particles it is made of.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from granular_cg.dem.params import ChuteParams

#: thickness of the settled layer the base slice is cut from (mean diameters)
BASE_LAYER = 6.0
#: depths below the settled layer's top between which base centres are kept (thesis: 1.0-2.7)
SLICE_DEPTH = (1.0, 2.7)
#: packing fraction assumed when sizing the settled layer
SETTLED_PACKING = 0.6
#: excluded-volume fraction at which particles are inserted at random (no overlaps)
INSERT_FRACTION = 0.2
BASE_DIAMETER = 1.0
#: restitution used while the base settles (same stiffness as the chute, no friction):
#: stronger damping brings the layer to rest quickly whatever the chute's restitution
SETTLE_RESTITUTION = 0.5


@dataclass(frozen=True)
class Layout:
    """Numbers the deck templates need, all in reduced units."""

    base_settle_count: int
    base_insert_lo: float
    base_insert_hi: float
    slice_lo_depth: float
    slice_hi_depth: float
    floor_z: float
    box_zlo: float
    box_zhi: float
    flow_insert_lo: float
    flow_insert_hi: float
    overlap: float
    skin: float
    settle_steps: int
    halt_ke: float

    def to_dict(self) -> dict:
        return asdict(self)


def chute_layout(p: ChuteParams) -> Layout:
    """Box heights and insertion regions for ``p`` (see the module docstring)."""
    species = p.flowing_species()
    area = p.length * p.width
    d_max = max([s.diameter for s in species] + [BASE_DIAMETER])
    unit_volume = math.pi / 6.0
    n_settle = int(round(SETTLED_PACKING * area * BASE_LAYER / unit_volume))
    base_lo = 0.5 * BASE_DIAMETER
    base_hi = base_lo + n_settle * unit_volume / (area * INSERT_FRACTION)
    n_flow = sum(s.count for s in species)
    flow_lo = 0.5 * BASE_DIAMETER + 0.5 * d_max + 0.05
    flow_hi = flow_lo + n_flow * unit_volume * d_max**3 / (area * INSERT_FRACTION)
    slice_thickness = SLICE_DEPTH[1] - SLICE_DEPTH[0]
    floor = -(slice_thickness + 0.5 * BASE_DIAMETER) - 0.05
    settle_time = 2.0 * math.sqrt(2.0 * base_hi) + 20.0
    return Layout(
        base_settle_count=n_settle, base_insert_lo=base_lo, base_insert_hi=base_hi,
        slice_lo_depth=SLICE_DEPTH[1], slice_hi_depth=SLICE_DEPTH[0],
        floor_z=floor, box_zlo=floor - 0.5, box_zhi=max(base_hi, flow_hi) + 1.0,
        flow_insert_lo=flow_lo, flow_insert_hi=flow_hi, overlap=d_max,
        skin=0.1 * d_max, settle_steps=p.steps(settle_time), halt_ke=1e-6)
