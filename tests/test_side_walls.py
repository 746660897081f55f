"""run-chute --side-walls flat (thesis Sec. 6.3.2): wall forces dumped and coarse-grained."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from dem_helpers import cli_run
from test_cli_manners import invoke

pytestmark = pytest.mark.lammps


@pytest.fixture(scope="module")
def walled(tmp_path_factory):
    return cli_run(tmp_path_factory, "walled", "run-chute", "--side-walls", "flat",
                   "--length", "6", "--width", "5", "--height", "4", "--tc", "0.05",
                   "--t-end", "30", "--dump-every", "1")


def _downslope(walled, tmp_path, *extra):
    out = tmp_path / f"o{len(extra)}.nc"
    res = invoke("coarse-grain", str(walled / "dump.*"), "--stattype", "O", "--tmin", "20",
                 "--tmax", "30", "-q", "-o", str(out), *extra)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        f = ds.isel(time=0)
        V = np.prod(np.array(ds.attrs["range_hi"]) - np.array(ds.attrs["range_lo"]))
        weight = float(f.density.sel(species="bulk")) * V * np.asarray(ds.attrs["gravity"])
        return weight, f.boundary_traction.sel(species="bulk").values * V


def test_walls_take_part_of_the_downslope_weight(walled, tmp_path):
    manifest = json.loads((walled / "manifest.json").read_text())
    assert manifest["dumps"]["wall_fixes"] == ["side"]
    assert manifest["side_walls"]["kind"] == "flat"
    weight, with_walls = _downslope(walled, tmp_path)
    _, base_only = _downslope(walled, tmp_path, "--wall-fix", "none")
    # base and walls together hold the flow up and back (a nearly steady flow)
    assert with_walls[0] == pytest.approx(-weight[0], rel=0.15)
    assert with_walls[2] == pytest.approx(-weight[2], rel=0.15)
    assert abs(with_walls[0] + weight[0]) < abs(base_only[0] + weight[0])


def test_velocity_falls_towards_the_walls(walled, tmp_path):
    out = tmp_path / "yz.nc"
    res = invoke("coarse-grain", str(walled / "dump.*"), "--stattype", "YZ", "--ny", "5",
                 "--nz", "6", "--z", "0", "6", "--tmin", "10", "--tmax", "30", "-q", "-o",
                 str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        u = ds.velocity.isel(time=0).sel(species="bulk", i="x").sel(z=[1.5, 2.5, 3.5]).mean("z")
        u = u.values
        assert 0.5 * (u[0] + u[-1]) < u[2]
