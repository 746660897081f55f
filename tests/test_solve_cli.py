"""`granflow solve ...` end to end: files, names others rely on, attributes, bad input."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from granular_cg.cli.main import cli

FRICTION = {"law": "pouliquen-weinhart", "delta1": 20.8, "delta2": 32.8, "A": 3.07,
            "beta": 0.63, "gamma": 0.0, "d": 1.0}


def run(*args):
    result = CliRunner().invoke(cli, ["solve", *map(str, args)])
    return result


@pytest.fixture
def friction(tmp_path):
    p = tmp_path / "friction.json"
    p.write_text(json.dumps(FRICTION))
    return p


def test_segregation_numerical_and_analytic_on_the_same_grid(tmp_path):
    common = ["--size-ratio", 1.4, "--density-ratio", 1, "--a", 3, "--sr", 1, "--phi0", 0.5,
              "--inflow", "homogeneous", "--shear", "linear", "--alpha", 0, "--nx", 40,
              "--nz", 40, "-q"]
    r1 = run("segregation", *common, "-o", tmp_path / "num.nc", "--plot", tmp_path / "s.png")
    r2 = run("segregation", *common, "--method", "analytic", "-o", tmp_path / "ana.nc")
    assert r1.exit_code == 0, r1.output
    assert r2.exit_code == 0, r2.output
    num, ana = xr.open_dataset(tmp_path / "num.nc"), xr.open_dataset(tmp_path / "ana.nc")
    assert num["phi"].dims == ("x", "z") and ana["phi"].dims == ("x", "z")
    assert np.array_equal(num["x"], ana["x"]) and np.array_equal(num["z"], ana["z"])
    assert np.allclose(ana["phi"], num["phi_analytic"])
    assert float(np.abs(num["phi"] - ana["phi"]).mean()) < 0.02
    assert num.attrs["x_triple"] == pytest.approx((0.5 + 0.5 * 1.4 ** 3) / (1.4 ** 3 - 1))
    assert num["phi"].attrs["units"] == "1" and "long_name" in num["phi"].attrs
    assert (tmp_path / "s.png").stat().st_size > 1000


def test_segregation_unsteady_has_time(tmp_path):
    r = run("segregation", "--unsteady", "--nx", 20, "--nz", 10, "--t-end", 0.5, "--frames", 2,
            "--inflow", "graded", "--length", 1.0, "-q", "-o", tmp_path / "u.nc")
    assert r.exit_code == 0, r.output
    ds = xr.open_dataset(tmp_path / "u.nc")
    assert ds["phi"].dims == ("t", "x", "z") and ds.sizes["t"] == 3


def test_shallow_writes_h_u_froude_on_x(tmp_path, friction):
    r = run("shallow", "--froude", 3, "--bc", 0.6, "--theta", 26, "--friction", friction,
            "--nx", 101, "--steps", 800, "-o", tmp_path / "sh.nc", "--plot", tmp_path / "sh.png")
    assert r.exit_code == 0, r.output
    ds = xr.open_dataset(tmp_path / "sh.nc")
    for v in ("h", "u", "froude"):
        assert ds[v].dims == ("x",) and np.all(np.isfinite(ds[v]))
    assert ds["froude"][0] == pytest.approx(3.0)
    assert ds.attrs["regime"].startswith("supercritical smooth")
    Q = ds["h"] * ds["u"] * ds["W"]
    assert float(Q.max() - Q.min()) < 1e-9 * float(Q.mean())  # mass flux constant


def test_shallow_unsteady(tmp_path):
    r = run("shallow", "--froude", 3, "--bc", 0.8, "--unsteady", "--nx", 40, "--t-end", 60,
            "--frames", 3, "-q", "-o", tmp_path / "shu.nc")
    assert r.exit_code == 0, r.output
    ds = xr.open_dataset(tmp_path / "shu.nc")
    assert ds["h"].dims == ("t", "x") and "h_steady" in ds


def test_regimes_curves_over_froude(tmp_path, friction):
    r = run("regimes", "--friction", friction, "--n-froude", 4, "--froude-min", 0.5,
            "--froude-max", 3.0, "--n-bc", 20, "--steps", 200, "-o", tmp_path / "rg.nc",
            "--plot", tmp_path / "rg.png")
    assert r.exit_code == 0, r.output
    ds = xr.open_dataset(tmp_path / "rg.nc")
    for v in ("bc_critical", "bc_critical_inviscid", "bc_shock_inviscid",
              "bc_critical_frictional", "bc_shock_frictional"):
        assert ds[v].dims == ("froude",)
    assert ds["bc_critical_inviscid"].attrs["model"] == "inviscid"
    assert ds["bc_critical_frictional"].attrs["model"] == "frictional"
    assert ds["bc_critical"].attrs["model"] == "frictional"
    assert (tmp_path / "rg.png").exists()


@pytest.mark.parametrize("args, message", [
    (["segregation", "--phi0", 1.5], "phi0"),
    (["segregation", "--phi0", -0.1], "phi0"),
    (["segregation", "--alpha", 2], "alpha"),
    (["segregation", "--method", "analytic", "--inflow", "graded"], "analytic"),
    (["shallow", "--froude", 3, "--bc", 1.2], "Bc"),
    (["shallow", "--froude", 3, "--bc", 0.5, "--w0", -2], "width"),
    (["shallow", "--froude", -1, "--bc", 0.5], "froude"),
    (["regimes", "--w0", -1], "width"),
    (["segregation", "--species", "1:1:0.5", "--species", "1.4:1"], "SIZE:DENSITY:FRACTION"),
    (["segregation", "--species", "1:1:0.5", "--species", "1.4:x:0.5"], "1.4:x:0.5"),
    (["segregation", "--species", "1:1:0.5", "--species", "1.4:1:0.6"], "sum to 1"),
    (["segregation", "--species", "1:1:1"], "at least two"),
    (["segregation", "--species", "1:1:0.5", "--species", "1.4:1:0.5", "--unsteady"],
     "--unsteady"),
])
def test_bad_parameters_exit_2_and_write_nothing(tmp_path, args, message):
    out = tmp_path / "out.nc"
    r = run(*args, "-o", out)
    assert r.exit_code == 2
    assert message.lower() in r.output.lower()
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_bad_friction_file_is_named(tmp_path):
    bad = tmp_path / "f.json"
    bad.write_text('{"delta1": 20}')
    r = run("shallow", "--froude", 3, "--bc", 0.5, "--friction", bad, "-o", tmp_path / "o.nc")
    assert r.exit_code == 2 and "f.json" in r.output and "missing keys" in r.output


def test_branch_choice_in_the_multiple_state_region(tmp_path):
    """F0 = 2, Bc = 0.75 lies in the multiple-state region (Fig. 2.7): the smooth branch by
    default, the steady shock in the contraction with --branch shock, an error where only one
    state exists; --h-init/--u-init start the unsteady solve (a reservoir at rest)."""
    import xarray as xr

    out = {}
    for name, extra in (("smooth", []), ("shock", ["--branch", "shock"])):
        out[name] = tmp_path / f"{name}.nc"
        res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "2", "--bc", "0.75",
                                       "-o", str(out[name]), "-q", *extra])
        assert res.exit_code == 0, res.output
    with xr.open_dataset(out["smooth"]) as a, xr.open_dataset(out["shock"]) as b:
        assert a.attrs["regime"] == "supercritical smooth (i)"
        assert b.attrs["regime"] == "steady shock in the contraction (iv)"
        assert b.attrs["x_m"] < b.attrs["shock_x"] < b.attrs["x_end"]
        assert float(b.h.max()) > float(a.h.max())  # the subcritical branch behind the jump
    res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "3", "--bc", "0.9",
                                   "--branch", "shock", "-o", str(tmp_path / "x.nc"), "-q"])
    assert res.exit_code == 2 and "only the smooth branch exists" in res.output
    rest = tmp_path / "rest.nc"
    res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "2", "--bc", "0.75",
                                   "--unsteady", "--h-init", "2", "--u-init", "0", "--t-end",
                                   "1", "--frames", "2", "-o", str(rest), "-q"])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(rest) as ds:
        assert float(ds.u.isel(t=0).max()) == 0.0 and float(ds.h.isel(t=0).min()) == 2.0
        assert ds.attrs["initial_state"] == "h = 2.0, u = 0.0"
    res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "2", "--bc", "0.75",
                                   "--h-init", "2", "-o", str(tmp_path / "y.nc"), "-q"])
    assert res.exit_code == 2 and "--unsteady" in res.output


def test_choked_subcritical_inflow_keeps_its_mass_flux_by_default(tmp_path):
    """The thesis's policy (Sec. 2.2.2): F0 = 0.5, Bc = 0.5 chokes; the mass flux of the
    inflow is kept and the depth at x = 0 rises; --choke depth keeps h0 and Q drops."""
    out = {}
    for policy in ("flux", "depth"):
        out[policy] = tmp_path / f"{policy}.nc"
        res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "0.5", "--bc", "0.5",
                                       "--choke", policy, "-o", str(out[policy]), "-q"])
        assert res.exit_code == 0, res.output
    with xr.open_dataset(out["flux"]) as a, xr.open_dataset(out["depth"]) as b:
        q_in = a.attrs["h0"] * a.attrs["u0"] * a.attrs["W0"]
        assert a.attrs["mass_flux_Q"] == pytest.approx(q_in, rel=1e-9)
        assert float(a.h[0]) > a.attrs["h0"]
        assert float(b.h[0]) == pytest.approx(b.attrs["h0"], rel=1e-6)
        assert b.attrs["mass_flux_Q"] < 0.7 * q_in


def test_inflow_below_h_stop_and_froude_min_are_flagged(tmp_path, friction):
    res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "2", "--bc", "0.8",
                                   "--friction", str(friction), "--h0", "0.5", "-o",
                                   str(tmp_path / "s.nc"), "-q"])
    assert res.exit_code == 0, res.output
    assert "below h_stop" in res.output
    out = tmp_path / "r.nc"
    res = CliRunner().invoke(cli, ["solve", "regimes", "--friction", str(friction), "--n-froude",
                                   "4", "--n-bc", "4", "--steps", "100", "-o", str(out), "-q"])
    assert res.exit_code == 0, res.output
    import json as _json

    law = _json.loads(friction.read_text())
    with xr.open_dataset(out) as ds:
        assert float(ds.froude.min()) == pytest.approx(max(0.05, law["beta"] - law["gamma"]))


WEINHART = {"law": "pouliquen-weinhart", "delta1": 17.56, "delta2": 32.26, "A": 3.84,
            "beta": 0.19, "gamma": 0.045, "d": 1.0}


def test_region_iii_reports_the_bore_inviscid_and_frictional(tmp_path):
    """Inviscid F0 = 3, Bc = 0.35: the bore's constant speed and the state behind it as
    attributes. Weinhart-type law, F0 = 2, Bc = 0.6: the jump leaves the contraction, slows
    and is arrested where the steady solver puts the steady shock upstream of the
    contraction; bore_* on x_bore along its path, nan upstream of the arrest."""
    law = tmp_path / "weinhart.json"
    law.write_text(json.dumps(WEINHART))
    inv, fr = tmp_path / "inv.nc", tmp_path / "fr.nc"
    assert run("shallow", "--froude", 3, "--bc", 0.35, "-q", "-o", inv).exit_code == 0
    res = run("shallow", "--froude", 2, "--bc", 0.6, "--friction", law, "-q", "-o", fr)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(inv) as ds:
        assert ds.attrs["regime"].startswith("upstream-moving shock (iii)")
        assert ds.attrs["bore_speed"] < 0 and ds.attrs["bore_froude_behind"] < 1
        assert "x_bore" not in ds.dims
    with xr.open_dataset(fr) as ds:
        assert ds.attrs["regime"] == "steady shock upstream of the contraction (iii)"
        x_a = ds.attrs["bore_arrest_x"]
        assert x_a == pytest.approx(ds.attrs["shock_x"], abs=0.5)
        assert "arrested" in ds.attrs["bore_status"]
        S = ds["bore_speed"]
        assert ds.attrs["bore_speed"] == pytest.approx(float(S[-1])) and float(S[-1]) < 0
        assert bool(np.all(np.isnan(S.where(ds.x_bore < x_a, drop=True))))
        moving = S.where(ds.x_bore > x_a, drop=True)
        assert bool(np.all(moving < 0)) and bool(np.all(np.diff(moving) < 0))  # slowing
        time = ds["bore_time"].where(ds.x_bore > x_a, drop=True)
        assert bool(np.all(np.diff(time) < 0)) and float(time[-1]) == 0.0


def test_segregation_of_three_species(tmp_path):
    out, png = tmp_path / "s3.nc", tmp_path / "s3.png"
    r = run("segregation", "--species", "1:1:0.3", "--species", "1.4:1:0.3", "--species",
            "2:1:0.4", "--nx", 8, "--nz", 30, "--length", 3, "-q", "-o", out, "--plot", png)
    assert r.exit_code == 0, r.output
    with xr.open_dataset(out) as ds:
        assert ds["phi"].dims == ("species", "x", "z") and ds.sizes["species"] == 3
        assert np.allclose(ds["species_flux"], [[0.3], [0.3], [0.4]], atol=1e-13)
        assert list(ds["size"].values) == [1.0, 1.4, 2.0]
        top = ds["phi"].isel(x=-1, z=-1)
        assert int(np.argmax(top.values)) == 2  # the largest rises to the surface
        assert ds.attrs["species_count"] == 3
    assert png.stat().st_size > 1000
