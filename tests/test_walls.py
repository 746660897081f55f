"""Wall contacts (LAMMPS fix wall/gran ... contacts) on a user's own deck: the weight of a
column at rest is carried by the boundary traction of the wall."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from dem_helpers import run_deck
from test_cli_manners import invoke

pytestmark = pytest.mark.lammps


@pytest.fixture(scope="module")
def column(tmp_path_factory):
    return run_deck(tmp_path_factory, "wall_column.in")


COMMON = ["--contact-columns", "lammps-pair-local", "--species-types", "1:1,2:2",
          "--boundary-types", "none", "--dt", "0.0005", "-q"]


def _weight(run: Path) -> float:
    last = sorted(run.glob("dump.*"), key=lambda p: int(p.suffix[1:]))[-1]
    return float(np.loadtxt(last, skiprows=9)[:, 3].sum())  # mass column, g = 1


def test_boundary_traction_carries_the_weight(column, tmp_path):
    out = tmp_path / "o.nc"
    res = invoke("coarse-grain", str(column / "dump.*"), "--stattype", "O", "--wall-fix",
                 "floor", "--tmin", "16", "--tmax", "17", *COMMON, "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        f = ds.isel(time=0)
        volume = np.prod(np.array(ds.attrs["range_hi"]) - np.array(ds.attrs["range_lo"]))
        carried = float(f.boundary_traction.sel(species="bulk", i="z")) * volume
        assert carried == pytest.approx(_weight(column), rel=1e-2)
    bare = tmp_path / "bare.nc"
    res = invoke("coarse-grain", str(column / "dump.*"), "--stattype", "O", "--wall-fix",
                 "none", "--tmin", "16", "--tmax", "17", *COMMON, "-o", str(bare))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(bare) as ds:  # without the wall, nothing carries the weight
        assert abs(float(ds.boundary_traction.isel(time=0).sel(species="bulk", i="z"))) < 1e-12


def test_stress_at_the_floor_is_the_weight_per_area(column, tmp_path):
    """With the wall's branches (atom centre to contact point) the normal stress reaches the
    floor: sigma_zz just above z = 0 equals the weight per unit area (lithostatic)."""
    out = tmp_path / "z.nc"
    res = invoke("coarse-grain", str(column / "dump.*"), "--stattype", "Z", "--n", "60",
                 "--z", "-1", "5", "--w", "0.25", "--wall-fix", "floor", "--tmin", "16",
                 "--tmax", "17", *COMMON, "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        s = ds.stress.isel(time=0).sel(species="bulk", i="z", j="z")
        area = 4.0 * 4.0
        near = float(s.sel(z=0.25, method="nearest"))
        assert near == pytest.approx(_weight(column) / area, rel=0.1)
