"""Coarse-graining real DEM output from `granflow run-chute` (LAMMPS, tiny systems)."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner

from granular_cg.cg.engine import CoarseGrain, coarse_grain
from granular_cg.cg.kernels import Kernel
from granular_cg.cg.timeavg import TimeSpec
from granular_cg.cli.main import cli
from granular_cg.io.stream import open_source

pytestmark = pytest.mark.lammps


def run_chute(out, *args):
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "--length", "6",
                                      "--width", "4", "--tc", "0.05", "-q", *args])
    assert result.exit_code == 0, result.output
    return out


@pytest.fixture(scope="module")
def falling_run(tmp_path_factory):
    """Particles inserted and falling onto the base, dumped every 5 steps."""
    return run_chute(tmp_path_factory.mktemp("fall") / "run", "--height", "4",
                     "--t-end", "1.0", "--dump-every", "0.005")


@pytest.fixture(scope="module")
def flowing_run(tmp_path_factory):
    """A tiny chute flowing for 80 time units, dumped every 0.2."""
    return run_chute(tmp_path_factory.mktemp("flow") / "run", "--length", "8",
                     "--height", "8", "--t-end", "80", "--dump-every", "0.2")


def test_mass_balance_per_snapshot(falling_run):
    """d_t rho + d_z p_z = 0 (Eq. 3.20) without any ensemble averaging.

    Cell-averaged density and point momentum at the cell faces make the discrete identity
    d_t <rho>_k = -(p_z(z_k+1/2) - p_z(z_k-1/2))/h exact in space; what remains is the
    central time difference between snapshots 10 steps apart.
    """
    src = open_source(str(falling_run / "dump.*"))
    zr, n = (-1.0, 15.0), 64
    h = (zr[1] - zr[0]) / n
    kern = Kernel.make("lucy", w=0.5)
    rho = coarse_grain(src, CoarseGrain(kern, "Z", n=n, values="cell", ranges=(None, None, zr)))
    faces = (None, None, (zr[0] - h / 2, zr[1] + h / 2))
    mom = coarse_grain(src, CoarseGrain(kern, "Z", n=n + 1, ranges=faces))
    t = rho.time.values
    for lab in ("bulk", "1", "2"):
        r = rho.density.sel(species=lab).values
        pz = mom.momentum_density.sel(species=lab, i="z").values
        drdt = (r[2:] - r[:-2]) / (t[2:] - t[:-2])[:, None]
        div = (pz[1:-1, 1:] - pz[1:-1, :-1]) / h
        res = drdt + div
        assert np.linalg.norm(res) < np.linalg.norm(drdt) / 100
        assert np.linalg.norm(res) < np.linalg.norm(div) / 100


def test_lithostatic_balance(flowing_run):
    """sigma_zz = int_z^top rho g cos(theta), sigma_xz = -int_z^top rho g sin(theta)."""
    src = open_source(str(flowing_run / "dump.*"))
    ds = coarse_grain(src, CoarseGrain(Kernel.make("lucy", w=0.5), "Z", n=60,
                                       time=TimeSpec.from_options(40, 80, None, None)))
    bulk = ds.isel(time=0).sel(species="bulk")
    z, rho = bulk.z.values, bulk.density.values
    dz = z[1] - z[0]
    above = (np.cumsum(rho[::-1])[::-1] - 0.5 * rho) * dz
    theta = np.radians(ds.attrs["theta_deg"])
    szz = bulk.stress.sel(i="z", j="z").values
    sxz = bulk.stress.sel(i="x", j="z").values
    height = rho.sum() * dz / rho.max()  # flow height from the mass hold-up
    core = (z > 1.0) & (z < 0.75 * height)  # a kernel width from base and surface
    assert core.sum() > 5
    np.testing.assert_allclose(szz[core], above[core] * np.cos(theta), rtol=0.05)
    np.testing.assert_allclose(sxz[core], -above[core] * np.sin(theta), rtol=0.05)
    assert np.all(sxz[core] < 0)
    # the base carries the weight: boundary traction integrates to minus the weight
    tz = ds.boundary_traction.sel(species="bulk", i="z").isel(time=0).values.sum() * dz
    weight = rho.sum() * dz * np.cos(theta)
    assert tz == pytest.approx(weight, rel=0.05)


def test_cli_on_run(flowing_run, tmp_path):
    import xarray as xr

    out = tmp_path / "steady.nc"
    result = CliRunner().invoke(cli, ["coarse-grain", str(flowing_run / "dump.*"),
                                      "--stattype", "Z", "--n", "40", "--tmin", "70",
                                      "--tmax", "80", "-o", str(out), "-q", "--json"])
    assert result.exit_code == 0, result.output
    ds = xr.open_dataset(out)
    assert list(ds.species.values) == ["bulk", "1", "2"]
    assert ds.attrs["kernel"] == "lucy" and ds.attrs["stattype"] == "Z"
    assert ds.sizes["time"] == 1 and ds.attrs["n_snapshots_used"] == 51
    assert float(ds.velocity.sel(species="bulk", i="x").mean()) > 0
    assert "intrinsic_density" in ds.coords and "diameter" in ds.coords
    assert ds.intrinsic_density.sel(species="1") == pytest.approx(6 / np.pi)
    assert '"label": "1"' in ds.attrs["manifest"]
