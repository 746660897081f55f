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


def _dump_with_frozen_group(path):
    rows = ["1 1 0.5 1 1 1 0.5 0 0 0", "2 1 0.5 1 2 1 0.5 0 0 0",   # frozen, type 1 as well
            "3 1 0.5 1 1 2 2.0 1 0 0", "4 2 0.5 2 2 2 2.5 1 0 0"]
    path.write_text("ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n4\nITEM: BOX BOUNDS pp pp fm\n"
                    "0 4\n0 3\n0 5\nITEM: ATOMS id type radius mass x y z vx vy vz\n"
                    + "\n".join(rows) + "\n")


@pytest.mark.parametrize("spec", ["1-2", "static", "file"])
def test_boundary_particles_by_id_or_at_rest(tmp_path, spec):
    """A frozen group that shares a type with the flow: --boundary-ids takes it out of the
    species (an id list, a file of ids, or the particles at rest)."""
    dump = tmp_path / "dump.0"
    _dump_with_frozen_group(dump)
    if spec == "file":
        (tmp_path / "ids.txt").write_text("1\n2\n")
        spec = str(tmp_path / "ids.txt")
    out = tmp_path / "o.nc"
    res = invoke("coarse-grain", str(dump), "--stattype", "O", "--boundary-types", "none",
                 "--dt", "1", "--boundary-ids", spec, "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        mass = float(ds.density.isel(time=0).sel(species="bulk")) * 4 * 3 * 5
        assert mass == pytest.approx(3.0)  # particles 3 (m 1) and 4 (m 2) only
    res = invoke("coarse-grain", str(dump), "--stattype", "O", "--boundary-types", "none",
                 "--dt", "1", "--boundary-ids", "1-x", "-q", "-o", str(tmp_path / "p.nc"))
    assert res.exit_code == 2 and "--boundary-ids" in res.output


@pytest.mark.parametrize(("axis", "expected"), [("z", (0.5, 0.0, -0.8660254)),
                                                ("y", (0.5, -0.8660254, 0.0)),
                                                ("x", (-0.8660254, 0.5, 0.0))])
def test_coarse_grain_takes_theta_with_a_normal_axis(tmp_path, axis, expected):
    run = write_run(tmp_path / "run", 1)
    out = tmp_path / f"{axis}.nc"
    res = invoke("coarse-grain", str(run[0]), "--boundary-types", "none", "--stattype", "O",
                 "--theta", "30", "--normal-axis", axis, "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        assert ds.attrs["gravity"] == pytest.approx(expected, abs=1e-7)
    res = invoke("coarse-grain", str(run[0]), "--boundary-types", "none", "--theta", "30",
                 "--gravity", "0", "0", "-1", "-o", str(tmp_path / "both.nc"))
    assert res.exit_code == 2 and "--gravity or --theta" in res.output
    assert not (tmp_path / "both.nc").exists()


def test_species_diameter_and_density_from_the_particles_without_manifest(tmp_path):
    """With no manifest, diameter(species) and intrinsic_density(species) come from the
    particles (volume-weighted mean diameter, mass over volume), so size and density ratios
    of a user's own run are known."""
    run = write_run(tmp_path / "run", 2)
    for p in run:  # species 2: one sphere of diameter 1.4 and mass 2
        p.write_text(p.read_text().replace("3 2 0.5 1 ", "3 2 0.7 2 "))
    out = tmp_path / "f.nc"
    res = invoke("coarse-grain", str(run[0].parent / "dump.*"), "--boundary-types", "none",
                 "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        d = ds["diameter"].values
        rho = ds["intrinsic_density"].values
    v1, v2 = math.pi / 6, math.pi / 6 * 1.4**3
    assert d[1:] == pytest.approx([1.0, 1.4], rel=1e-12)
    assert rho[1:] == pytest.approx([1 / v1, 2 / v2], rel=1e-12)
    assert d[0] == pytest.approx((2 * v1 * 1.0 + v2 * 1.4) / (2 * v1 + v2), rel=1e-12)
