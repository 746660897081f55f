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
    (["segregation", "--species", "1:1:0.5", "--species", "1.4:1"], "D:RHO:PHI"),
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


def test_regime_ii_reports_its_exit_depth_and_the_overfall_state(tmp_path):
    """F0 = 0.5, Bc = 0.95 (region ii): the steady file holds the exit depth the state needs
    and the free-overfall state of the same flux; --h-exit with that depth gives the (ii)
    profile back; --h-exit is refused for a supercritical inflow."""
    ii, held = tmp_path / "ii.nc", tmp_path / "held.nc"
    assert run("shallow", "--froude", 0.5, "--bc", 0.95, "-q", "-o", ii).exit_code == 0
    with xr.open_dataset(ii) as a:
        assert a.attrs["regime"] == "subcritical smooth (ii)"
        assert float(a.froude_overfall.max()) == pytest.approx(1.0, abs=0.01)
        assert float(a.froude[-1]) < 0.9
        h_exit = a.attrs["h_exit"]
        assert h_exit == pytest.approx(float(a.h[-1]))
        h = a.h.values
    r = run("shallow", "--froude", 0.5, "--bc", 0.95, "--h-exit", h_exit, "-q", "-o", held)
    assert r.exit_code == 0, r.output
    with xr.open_dataset(held) as b:
        assert b.attrs["regime"] == "subcritical, exit depth held"
        assert np.allclose(b.h.values, h, rtol=1e-4)  # RK4 marches, down and back up
    r = run("shallow", "--froude", 3, "--bc", 0.95, "--h-exit", 1, "-o", tmp_path / "x.nc")
    assert r.exit_code == 2 and "subcritical" in r.output


# --- segregation with diffusion, coefficient files, one frame ----------------------------

def _coefficient_file(tmp_path, **extra):
    """A coefficient file in DEM units: H = 20 d, U = 2, D(z) and q(z) varying with height."""
    z = np.linspace(0.0, 20.0, 11)
    doc = {"format": "granflow-segregation-coefficients", "version": 1, "z": z.tolist(),
           "depth": 20.0, "velocity": 2.0,
           "segregation_velocity": (0.02 * (1.2 - z / 20.0)).tolist(),
           "diffusivity": (0.004 * (1.1 - z / 20.0)).tolist(), **extra}
    p = tmp_path / "coef.json"
    p.write_text(json.dumps(doc))
    return p, z, doc


@pytest.mark.parametrize("args, message", [
    (["--diffusion", 0.04, "--depth", 20, "--peclet", 5], "--diffusion and --peclet"),
    (["--peclet", 5, "--diffusion", 0.04], "--diffusion and --peclet"),
    (["--diffusion", 0.04], "--depth"),
    (["--depth", 20], "--depth"),
    (["--peclet", 0], "--peclet must be > 0"),
    (["--peclet", 5, "--method", "analytic"], "analytic"),
    (["--peclet", 5, "--alpha", 1, "--diffusion", 0.1, "--depth", 10], "mutually exclusive"),
    (["--diffusion", 0.04, "--depth", 20, "--alpha", 1], "--peclet"),
    (["--species", "1:1:0.5", "--species", "1:1.4:0.5", "--peclet", 3, "--diffusion", 1,
      "--depth", 5], "--diffusion and --peclet"),
])
def test_segregation_diffusion_options_refused_exit_2(tmp_path, args, message):
    out = tmp_path / "out.nc"
    r = run("segregation", *args, "--nx", 4, "--nz", 10, "-q", "-o", out)
    assert r.exit_code == 2, r.output
    assert message in r.output
    assert not out.exists()


def test_segregation_coefficient_file_sets_s_and_d_per_height(tmp_path):
    """The file's q(z) and D(z) (DEM units) are scaled by L/(H U) and L/(H^2 U) (Eq. 4.8)
    with --aspect L/H and interpolated to the cell centres; --sr and --peclet are refused
    beside it, and a bad file is named."""
    path, z, doc = _coefficient_file(tmp_path)
    out = tmp_path / "c.nc"
    r = run("segregation", "--coefficients", path, "--aspect", 5, "--nx", 4, "--nz", 20,
            "--length", 1, "-q", "-o", out)
    assert r.exit_code == 0, r.output
    with xr.open_dataset(out) as ds:
        zc = ds["z"].values
        q = np.interp(zc * 20.0, z, doc["segregation_velocity"])
        D = np.interp(zc * 20.0, z, doc["diffusivity"])
        assert np.allclose(ds["segregation_rate"].values, q * 5.0 / 2.0, rtol=1e-12)
        assert np.allclose(ds["diffusivity"].values, D * 5.0 / (20.0 * 2.0), rtol=1e-12)
        assert np.allclose(ds["peclet"].values, q * 20.0 * (1.4 ** 3 - 1) / D, rtol=1e-12)
        assert ds.attrs["diffusion"] == "file"
        assert np.max(np.abs(ds["species1_flux"].values - 0.5)) < 1e-13
    r = run("segregation", "--coefficients", path, "--sr", 2, "-q", "-o", tmp_path / "x.nc")
    assert r.exit_code == 2 and "--sr" in r.output
    r = run("segregation", "--coefficients", path, "--peclet", 2, "-q", "-o", tmp_path / "x.nc")
    assert r.exit_code == 2 and "mutually exclusive" in r.output
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({**doc, "diffusivity": [1.0, 2.0]}))
    r = run("segregation", "--coefficients", bad, "-q", "-o", tmp_path / "x.nc")
    assert r.exit_code == 2 and "bad.json" in r.output and "one value" in r.output
    linear, _, _ = _coefficient_file(tmp_path, closure="linear")
    r = run("segregation", "--coefficients", linear, "--closure", "stress-fraction", "-q",
            "-o", tmp_path / "x.nc")
    assert r.exit_code == 2 and "'linear'" in r.output


@pytest.mark.parametrize("s, r", [(1.0, 1.4), (1.4, 2.0), (0.5, 0.6)])
def test_species_and_bidisperse_options_agree_with_diffusion(tmp_path, s, r):
    """`--species 1:1:0.5 --species s:r:0.5 --peclet 4` and `--size-ratio s --density-ratio r
    --peclet 4` (one mixture, unequal densities): the same outlet profile to 5e-3, the two
    schemes' difference at 30 cells (2.8e-3 for (0.5, 0.6), 8.5e-4 at 60 cells); with the
    thesis's barycentric flux in one of them the profiles differ by the factor
    (phi + (1 - phi) r)/r in the flux, up to 1/r."""
    common = ["--peclet", 4, "--nx", 4, "--nz", 30, "--length", 4, "-q"]
    r1 = run("segregation", "--size-ratio", s, "--density-ratio", r, "--limiter", "minmod",
             *common, "-o", tmp_path / "b.nc")
    r2 = run("segregation", "--species", "1:1:0.5", "--species", f"{s}:{r}:0.5", *common,
             "-o", tmp_path / "s.nc")
    assert r1.exit_code == 0 and r2.exit_code == 0, r1.output + r2.output
    with xr.open_dataset(tmp_path / "b.nc") as b, xr.open_dataset(tmp_path / "s.nc") as sp:
        bi, species = b["phi"].values[-1], sp["phi"].values[0, -1]
        assert np.ptp(bi) > 0.3
        assert np.max(np.abs(bi - species)) < 5e-3


def test_stress_fraction_closure_warns_what_it_cannot_do(tmp_path):
    """--closure stress-fraction says that the Table 5.1 values fail and that the kinetic
    stress carries about 1 % of the pressure; with the kinetic B^1 = 0.40 at (1.4, 1) it
    also says that species 1 goes up where the pressure scaling sends it down."""
    r = run("segregation", "--closure", "stress-fraction", "--size-ratio", 1.4, "--B1", 0.4,
            "--nx", 4, "--nz", 10, "-q", "-o", tmp_path / "sf.nc")
    assert r.exit_code == 0, r.output
    assert "Table 5.1" in r.output and "1 % of the pressure" in r.output
    assert "sends species 1 up" in r.output
    quiet = run("segregation", "--nx", 4, "--nz", 10, "-q", "-o", tmp_path / "ps.nc")
    assert "warning" not in quiet.output
    r = run("segregation", "--closure", "stress-fraction", "--size-ratio", 1.4, "--B1",
            -0.005, "--nx", 4, "--nz", 10, "-q", "-o", tmp_path / "sf2.nc")
    assert "Table 5.1" in r.output and "sends species 1" not in r.output


def test_segregation_help_names_the_diffusion_model():
    r = CliRunner().invoke(cli, ["solve", "segregation", "--help"])
    text = " ".join(r.output.split())
    for phrase in ("Gray & Chugunov", "Peclet", "--diffusion", "volume-averaged",
                   "D0 d^2 |du/dz|", "Sec. 4.3.2", "1 %"):
        assert phrase in text, phrase
