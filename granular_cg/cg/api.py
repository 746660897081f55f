"""Python entry point of the coarse-graining engine: files in, ``xarray.Dataset`` out."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import xarray as xr

from granular_cg.cg.engine import CoarseGrain, coarse_grain
from granular_cg.cg.kernels import Kernel
from granular_cg.cg.timeavg import TimeSpec


def coarse_grain_files(paths: Sequence[str] | str, *, kernel: str = "lucy",
                       w: float | None = 0.5, cutoff: float | None = None,
                       stattype: str = "Z", n: int | None = None,
                       counts: Sequence[int | None] = (None, None, None),
                       ranges: Sequence[tuple[float, float] | None] = (None, None, None),
                       values: str = "point", averaging: str = "exact",
                       tmin: float | None = None, tmax: float | None = None,
                       wt: float | None = None, t_out: float | None = None,
                       time_kernel: str = "heaviside",
                       gravity: Sequence[float] | None = None, jobs: int = 1,
                       **source_options: Any) -> xr.Dataset:
    """Coarse-grain dump files (or glob patterns) as ``granflow coarse-grain`` does.

    ``source_options`` go to :func:`granular_cg.io.stream.open_source` (``contacts``,
    ``contact_columns``, ``manifest``, ``dt``, ``species_types``, ``boundary_types``,
    ``format``). Example::

        ds = coarse_grain_files("runs/s1.4/dump.*", w=0.4, stattype="Z", n=200,
                                tmin=600, tmax=800)
        ds.stress.sel(species="bulk", i="z", j="z")
    """
    from granular_cg.io.stream import open_source

    source = open_source(paths, **source_options)
    kern = Kernel.make(kernel, w=None if cutoff is not None else w, cutoff=cutoff)
    cg = CoarseGrain(kern, stattype.upper(), n=n, counts=counts, ranges=ranges, values=values,
                     averaging=averaging, gravity=gravity,
                     time=TimeSpec.from_options(tmin, tmax, wt, t_out, time_kernel))
    return coarse_grain(source, cg, jobs=jobs)
