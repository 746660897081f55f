"""A user's own LAMMPS output, not written by run-chute: no manifest, no ITEM: TIME."""

from __future__ import annotations

import json
import math

import pytest
import xarray as xr
from test_cli_manners import invoke, write_run
from test_closures_synthetic import synthetic_fields

from granular_cg.closures.fields import theta_deg


def test_dumps_without_time_or_dt_are_read_with_timestep_times(tmp_path):
    run = write_run(tmp_path / "run", 3)
    out = tmp_path / "f.nc"
    res = invoke("coarse-grain", str(run[0].parent / "dump.*"), "--boundary-types", "none",
                 "-o", str(out))
    assert res.exit_code == 0, res.output
    assert "times are timestep" in res.output
    with xr.open_dataset(out) as ds:
        assert ds["time"].values.tolist() == [0.0, 10.0, 20.0]
        assert ds.attrs["time_source"].startswith("timestep: the dumps have no ITEM: TIME")
    with_dt = tmp_path / "g.nc"
    assert invoke("coarse-grain", str(run[0].parent / "dump.*"), "--boundary-types", "none",
                  "--dt", "0.5", "-q", "-o", str(with_dt)).exit_code == 0
    with xr.open_dataset(with_dt) as ds:
        assert ds["time"].values.tolist() == [0.0, 5.0, 10.0]
        assert ds.attrs["time_source"] == "timestep x dt (dt = 0.5)"


@pytest.mark.parametrize("theta", [20.0, 26.0, 31.5])
def test_inclination_from_the_gravity_vector(theta):
    ds = synthetic_fields(theta=theta, ntimes=1)
    g = ds.attrs["gravity"]
    del ds.attrs["theta_deg"]
    ds.attrs["manifest"] = json.dumps({"species": []})
    ds.attrs["gravity"] = g
    assert theta_deg(ds) == pytest.approx(theta, abs=1e-9)
    # a y-normal chute (gravity in the x-y plane, profile along y)
    t = math.radians(theta)
    ds.attrs.update(gravity=[math.sin(t), -math.cos(t), 0.0], stattype="Y")
    assert theta_deg(ds) == pytest.approx(theta, abs=1e-9)


def test_segregation_of_fields_without_manifest_takes_theta(tmp_path):
    ds = synthetic_fields(B_contact=-0.005, B_kinetic=0.4)
    for key in ("theta_deg", "manifest", "gravity"):
        ds.attrs.pop(key)
    path = tmp_path / "s.nc"
    ds.to_netcdf(path)
    res = invoke("fit-closure", "segregation", str(path), "-o", str(tmp_path / "a.json"))
    assert res.exit_code == 2 and "pass --theta" in res.output
    res = invoke("fit-closure", "segregation", str(path), "--theta", "26",
                 "-o", str(tmp_path / "a.json"))
    assert res.exit_code == 0, res.output
    report = json.loads((tmp_path / "a.json").read_text())
    assert report["theta_deg"] == 26.0
    assert report["B_kinetic"]["1"] == pytest.approx(0.4, abs=1e-9)
