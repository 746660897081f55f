"""The steady depth profiles of the Table 5.1 mixtures, seeds averaged, as files of their own.

``validation/data/s1.4_r1.nc``, ``s1_r1.4.nc`` and ``s0.5_r0.6.nc`` are the fields files that
coarse-grain writes (kinetic_stress, contact_stress, volume_fraction per species and the rest)
averaged over the runs of each mixture that Table 5.1 is measured on (the reference box when
it has that mixture, else the small box), so that a reader finds the profiles of the thesis's
table by name; the per-run files stay in ``data/steady/``. A file is rewritten only when its
values change, so that regenerating the report leaves the committed data as they are.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from granular_cg.io.output import write_netcdf
from granular_cg.validation.campaign import Campaign, Run


def table_runs(c: Campaign, s: float, r: float) -> list[Run]:
    """The runs Table 5.1's entry of (s, r) is measured on (as ``experiments.table_5_1``)."""
    runs = c.select(size_ratio=s, density_ratio=r, tc=c.tc)
    boxes = {run.box for run in runs}
    box = c.reference_box if c.reference_box in boxes else c.small_box
    return [run for run in runs if run.box == box]


def averaged_profile(runs: list[Run]) -> xr.Dataset:
    """The mean of the runs' steady profiles (same grid), with the runs named."""
    parts = [run.open("steady") for run in runs]
    mean = xr.concat(parts, dim="seed").mean("seed", keep_attrs=True)
    for name in mean.variables:
        mean[name].attrs = parts[0][name].attrs
    mean.attrs.update(parts[0].attrs)
    mean.attrs.update(averaged_runs=", ".join(run.name for run in runs),
                      averaged_over=f"{len(runs)} run(s), equal weights")
    return mean


def same_values(a: xr.Dataset, b: xr.Dataset) -> bool:
    return set(a.data_vars) == set(b.data_vars) and all(
        a[n].shape == b[n].shape and np.array_equal(a[n].values, b[n].values, equal_nan=True)
        for n in a.data_vars)


def write_table_profiles(c: Campaign, table: dict[tuple[float, float], object]) -> list[Path]:
    """Write ``data/s{s}_r{r}.nc`` for every mixture of ``table`` that has runs; returns the
    files (re)written."""
    written = []
    for s, r in table:
        runs = table_runs(c, s, r)
        if not runs:
            continue
        profile = averaged_profile(runs)
        path = c.data / f"s{s:g}_r{r:g}.nc"
        if path.is_file():
            with xr.open_dataset(path) as old:
                if same_values(profile, old.load()):
                    continue
        write_netcdf(profile, path)
        written.append(path)
    return written
