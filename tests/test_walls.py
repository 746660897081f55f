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


@pytest.fixture(scope="module")
def liggghts_column(tmp_path_factory):
    from granular_cg.dem import liggghts

    if not Path(liggghts.DEFAULT_BINARY).is_file():
        pytest.skip("LIGGGHTS is not installed (CI installs it)")
    return run_deck(tmp_path_factory, "liggghts_wall_column.in", engine="liggghts")


LIGGGHTS = ["--wall-fix", "floor:zplane=0.0", "--contact-columns", "liggghts:pos,id,force",
            "--species-types", "1:1,2:2", "--boundary-types", "none", "--dt", "0.001",
            "--tmin", "6.5", "-q"]


def test_liggghts_store_force_walls_carry_the_weight(liggghts_column, tmp_path):
    """LIGGGHTS primitive wall, store_force yes: the per-atom wall forces with the contact
    points at the atoms' feet on the plane close the weight balance and give the floor's
    lithostatic stress; a malformed wall spelling is refused, naming the forms."""
    out, prof = tmp_path / "o.nc", tmp_path / "z.nc"
    assert invoke("coarse-grain", str(liggghts_column / "dump.*"), "--stattype", "O",
                  *LIGGGHTS, "-o", str(out)).exit_code == 0
    assert invoke("coarse-grain", str(liggghts_column / "dump.*"), "--stattype", "Z",
                  "--n", "60", "--z", "-1", "5", "--w", "0.25", *LIGGGHTS,
                  "-o", str(prof)).exit_code == 0
    weight = _weight(liggghts_column)
    with xr.open_dataset(out) as ds:
        f = ds.isel(time=0)
        volume = np.prod(np.array(ds.attrs["range_hi"]) - np.array(ds.attrs["range_lo"]))
        carried = float(f.boundary_traction.sel(species="bulk", i="z")) * volume
        assert carried == pytest.approx(weight, rel=1e-2)
        assert abs(float(f.boundary_traction.sel(species="bulk", i="x"))) * volume < 1e-2
    with xr.open_dataset(prof) as ds:
        s = ds.stress.isel(time=0).sel(species="bulk", i="z", j="z")
        assert float(s.sel(z=0.25, method="nearest")) == pytest.approx(weight / 16.0, rel=0.1)
    res = invoke("coarse-grain", str(liggghts_column / "dump.*"), "--stattype", "O",
                 "--wall-fix", "floor:plane=0", *LIGGGHTS[2:], "-o", str(tmp_path / "b.nc"))
    assert res.exit_code == 2 and "ID:zplane=POS" in res.output
