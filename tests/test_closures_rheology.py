"""mu(I) rheology (GDR MiDi 2004; Jop et al. 2006): fitted back from synthetic steady flows
made with a known law, the Bagnold solution it implies, and the command on real profiles."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from test_cli_manners import invoke

from granular_cg.closures import rheology as rh

LAW = {"mu_s": 0.38, "mu_2": 0.64, "i0": 0.28}
PHI = (0.60, 0.20)  # phi_max, b
RHO_P = 6.0 / math.pi


def bagnold_profile(theta: float, h: float, *, n: int = 200, slip: float = 0.0) -> xr.Dataset:
    """The steady uniform flow of the law above: mu = tan(theta) everywhere, I constant,
    sigma_zz = phi rho_p g cos(theta) (h - z), u the Bagnold profile (module docstring)."""
    tan = math.tan(math.radians(theta))
    inertial = rh.inertial_number(tan, LAW["mu_s"], LAW["mu_2"], LAW["i0"])
    phi = PHI[0] - PHI[1] * inertial
    gn = math.cos(math.radians(theta))
    z = np.linspace(-1.0, h + 2.0, n)
    inside = (z >= 0) & (z <= h)
    depth = np.clip(h - z, 0.0, None)
    u = np.where(z >= 0, slip + 2 / 3 * inertial * math.sqrt(phi * gn)
                 * (h ** 1.5 - depth ** 1.5), 0.0)
    szz = np.where(inside, phi * RHO_P * gn * depth, 0.0)
    stress = np.zeros((1, n, 3, 3))
    stress[0, :, 2, 2] = szz
    stress[0, :, 0, 2] = stress[0, :, 2, 0] = -tan * szz
    vel = np.zeros((1, n, 3))
    vel[0, :, 0] = u
    vf = np.where(inside, phi, 0.0)
    g = [math.sin(math.radians(theta)), 0.0, -gn]
    return xr.Dataset(
        {"volume_fraction": (("species", "z"), vf[None]),
         "density": (("species", "z"), RHO_P * vf[None]),
         "velocity": (("species", "z", "i"), vel),
         "momentum_density": (("species", "z", "i"), RHO_P * vf[None, :, None] * vel),
         "stress": (("species", "z", "i", "j"), stress)},
        coords={"species": ["bulk"], "z": z, "i": list("xyz"), "j": list("xyz")},
        attrs={"gravity": g, "source": f"theta{theta}_h{h}"})


def test_the_law_is_fitted_back_from_flows_it_made():
    points = [q for theta in (22.0, 24.0, 26.0, 28.0, 30.0)
              for q in rh.local_points(bagnold_profile(theta, 20.0), rho_p=RHO_P)]
    fit = rh.fit_rheology(points)
    assert fit.mu_s == pytest.approx(LAW["mu_s"], rel=1e-3)
    assert fit.mu_2 == pytest.approx(LAW["mu_2"], rel=1e-2)
    assert fit.I0 == pytest.approx(LAW["i0"], rel=1e-2)
    assert (fit.phi_max, fit.b) == pytest.approx(PHI, rel=1e-3)
    assert fit.n_flows == 5 and set(fit.correlation) >= {"mu_2,I0", "phi_max,b"}
    # the layers near the base and the surface are left out (stated rule)
    assert min(q.z for q in points) >= rh.EXCLUDE and max(q.z for q in points) <= 20 - 2


def test_the_bagnold_mean_velocity_is_the_profile_average():
    prof = bagnold_profile(26.0, 16.0, n=4000)
    z = prof.z.values
    u = prof.velocity.sel(species="bulk", i="x").values
    inside = (z >= 0) & (z <= 16.0)
    mean = float(np.trapezoid(u[inside], z[inside])) / 16.0
    rheo = rh.Rheology(LAW["mu_s"], LAW["mu_2"], LAW["i0"], *PHI, {}, {}, 0, 0, 0, 0)
    _, phi, u_mean = rh.bagnold_mean_velocity(rheo, 26.0, 16.0)
    assert u_mean == pytest.approx(mean, rel=1e-4)
    pred = rh.predict_flow(rheo, prof)
    assert pred.h == pytest.approx(16.0, rel=2e-3) and abs(pred.error) < 5e-3
    # no steady flow below mu_s or above mu_2
    assert math.isnan(rh.inertial_number(0.3, LAW["mu_s"], LAW["mu_2"], LAW["i0"]))
    # so steep that the linear phi(I) is not positive: no Bagnold flow, no velocity
    steep = rh.Rheology(LAW["mu_s"], LAW["mu_2"], LAW["i0"], PHI[0], 10.0, {}, {}, 0, 0, 0, 0)
    inertial, phi, u = rh.bagnold_mean_velocity(steep, 30.0, 5.0)
    assert phi <= 0 and math.isnan(u)


def test_fit_closure_rheology_on_the_committed_steady_flows(tmp_path):
    """The command on the committed monodisperse runs: arrested runs left out, a
    leave-one-out prediction per flow, finite parameters with uncertainties."""
    import json

    files = sorted(str(p) for p in (Path(__file__).parents[1] / "validation" / "data"
                                    / "steady").glob("mono_*.nc"))
    if len(files) < 6:
        pytest.skip("the committed steady profiles are not here")
    out = tmp_path / "rheo.json"
    res = invoke("fit-closure", "rheology", *files, "-o", str(out))
    assert res.exit_code == 0, res.output
    rep = json.loads(out.read_text())
    assert any("t22" in f for f in rep["arrested"])  # jammed at 22 degrees
    r = rep["rheology"]
    assert 0.3 < r["mu_s"] < tan_deg(24.0) and r["uncertainty"]["mu_s"] < 0.01
    assert len(rep["held_out"]) >= 6 and rep["held_out_rms_error"] is not None


def tan_deg(theta: float) -> float:
    return math.tan(math.radians(theta))


def test_friction_fit_leaves_out_flows_that_are_not_steady():
    """--steady-tolerance 0.01: a flow whose depth-averaged friction is off tan(theta) by
    more than 1 % (accelerating or slowing) is left out and listed; without it every run
    is kept."""
    from granular_cg.closures.pipelines import fit_friction_from_files

    files = sorted(str(p) for p in (Path(__file__).parents[1] / "validation" / "data"
                                    / "steady").glob("mono_*.nc"))
    if len(files) < 6:
        pytest.skip("the committed steady profiles are not here")
    with pytest.warns(UserWarning, match="not a steady flow") as said:
        every = fit_friction_from_files(files, hstop_estimate="bracket")
    strict = fit_friction_from_files(files, hstop_estimate="bracket", steady_tolerance=0.01)
    left = strict.law.extra["not_steady"]
    # without the rule, each flow the rule would leave out is named in a warning
    named = {str(w.message).split(": not a steady")[0] for w in said
             if "not a steady flow" in str(w.message)}
    assert named == {x["source"] for x in left}
    assert left and every.law.extra["not_steady"] == []
    for x in left:  # each for a stated reason, and the reason holds
        assert x["reasons"]
        assert (abs(x["mu_depth_over_tan_theta"] - 1) > 0.01) == any(
            r.startswith("depth-averaged friction") for r in x["reasons"])
        drifts = x["ke_drift"] is not None and abs(x["ke_drift"]) > max(0.05,
                                                                       x["ke_drift_error"])
        assert drifts == any(r.startswith("kinetic energy") for r in x["reasons"])
    kept = {p.source for p in strict.flow}
    assert kept.isdisjoint(x["source"] for x in left) and len(kept) == len(every.flow) - len(left)
    for p in strict.flow:
        mu = p.extra["mu_depth"] / math.tan(math.radians(p.theta_deg))
        assert abs(mu - 1) <= 0.01
        drift, err = p.extra.get("ke_drift"), p.extra.get("ke_drift_error")
        assert drift is None or abs(drift) <= max(0.05, err)


def test_friction_fit_leaves_out_dilute_flows():
    """--min-volume-fraction 0.3: the thin layer at 34 deg, a granular gas (phi_h 0.06), is
    left out and listed with its volume fraction; the dense flows are all kept; without
    the option it is kept with a warning naming it."""
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.pipelines import fit_friction_from_files
    from granular_cg.closures.profiles import depth_averages

    steady = Path(__file__).parents[1] / "validation" / "data" / "steady"
    files = [str(steady / f"mono_{r}.nc") for r in ("t34_H2", "t24_H8", "t24_H12", "t26_H6",
                                                     "t26_H10", "t27_H12", "t29_H6", "t31_H4")]
    if not all(Path(f).is_file() for f in files):
        pytest.skip("the committed steady profiles are not here")
    gas = depth_averages(steady_profile(open_fields(files[0]), None, None)).volume_fraction
    assert gas < 0.1
    arrest = sorted(str(p) for p in (steady.parent / "arrest").glob("hstop_*.json"))
    dense = fit_friction_from_files(files, hstop_estimate="none", hstop_csv=arrest,
                                    min_volume_fraction=0.3)
    assert [x["source"] for x in dense.law.extra["not_dense"]] == [files[0]]
    assert dense.law.extra["not_dense"][0]["volume_fraction"] == pytest.approx(gas)
    assert all(p.extra["volume_fraction"] >= 0.3 for p in dense.flow)
    assert len(dense.flow) == len(files) - 1
    with pytest.warns(UserWarning, match="mono_t34_H2.nc: a dilute flow"):
        every = fit_friction_from_files(files, hstop_estimate="none", hstop_csv=arrest)
    assert every.law.extra["not_dense"] == [] and len(every.flow) == len(files)


def test_rheology_fit_leaves_out_flows_not_yet_steady():
    """--steady-tolerance 0.01, the friction fit's rule: 28/H6 (depth-averaged friction
    0.98 tan theta over its window) and 32/H10 (accelerating, 0.94) are left out and listed
    with their ratio; the steady flows are all kept; the fit differs from one with them."""
    import math

    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.profiles import depth_averages
    from granular_cg.closures.rheology import rheology_report

    steady = Path(__file__).parents[1] / "validation" / "data" / "steady"
    files = [str(steady / f"mono_{r}.nc") for r in ("t28_H6", "t32_H10", "t24_H12", "t26_H10",
                                                     "t27_H12", "t29_H6")]
    if not all(Path(f).is_file() for f in files):
        pytest.skip("the committed steady profiles are not here")
    ratios = []
    for f in files:
        a = depth_averages(steady_profile(open_fields(f), None, None))
        ratios.append(a.mu_depth / math.tan(math.radians(a.theta_deg)))
    assert ratios[0] < 0.99 and ratios[1] < 0.99
    assert all(abs(r - 1) <= 0.01 for r in ratios[2:])
    rep = rheology_report(files, steady_tolerance=0.01, ke_drift_limit=None)  # friction only
    assert sorted(rep["not_steady"]) == sorted(files[:2])
    assert rep["not_steady"][files[0]]["mu_depth_over_tan_theta"] == pytest.approx(ratios[0])
    assert sorted(rep["flows"]) == sorted(files[2:])
    every = rheology_report(files)
    assert every["not_steady"] == {} and len(every["flows"]) == len(files)
    # with the kinetic-energy half of the rule, each flow left out is named with its reason
    both = rheology_report(files, steady_tolerance=0.01)
    assert set(both["not_steady"]) >= set(files[:2])
    for f, why in both["not_steady"].items():
        assert all(r.startswith(("depth-averaged friction", "kinetic energy"))
                   for r in why["reasons"]) and why["reasons"], f
    assert every["rheology"]["mu_s"] != pytest.approx(rep["rheology"]["mu_s"], rel=1e-6)


def test_fit_closure_rheology_refuses_a_flow_that_is_not_steady(tmp_path):
    """By default (--steady-tolerance 0.01) a single flow whose depth-averaged friction is
    10 % short of tan(theta), e.g. the start of a foreign run, is refused, naming why, and
    nothing is written; with a large tolerance it is fitted."""
    prof = bagnold_profile(26.0, 12.0)
    i = list(prof["stress"].coords["i"].values).index("x")
    j = list(prof["stress"].coords["j"].values).index("z")
    stress = prof["stress"].values.copy()
    stress[..., i, j] *= 0.9
    stress[..., j, i] *= 0.9
    prof["stress"].values[...] = stress
    path = tmp_path / "start.nc"
    prof.to_netcdf(path)
    out = tmp_path / "rheo.json"
    res = invoke("fit-closure", "rheology", str(path), "-o", str(out))
    assert res.exit_code == 2 and "1 not steady" in res.output and not out.exists()
    res = invoke("fit-closure", "rheology", str(path), "-o", str(out), "--steady-tolerance", "1")
    assert res.exit_code == 0, res.output


def test_rheology_fit_leaves_out_a_flow_whose_kinetic_energy_drifts(tmp_path):
    """The friction fit's rule in the rheology fit: a flow whose file records a significant
    drift of the kinetic energy over its window (ke_drift, from the run's logs) is left out
    and listed with the reason, though its depth-averaged friction is tan(theta)."""
    from granular_cg.closures.rheology import rheology_report

    files = []
    for k, (theta, h) in enumerate([(22.0, 12.0), (24.0, 10.0), (26.0, 14.0), (28.0, 9.0)]):
        prof = bagnold_profile(theta, h)
        prof.attrs.update(ke_drift=0.3 if k == 2 else 0.0, ke_drift_error=0.01)
        files.append(str(tmp_path / f"f{k}.nc"))
        prof.to_netcdf(files[-1])
    rep = rheology_report(files, steady_tolerance=0.01)
    assert list(rep["not_steady"]) == [files[2]]
    assert "kinetic energy +30.0 %" in rep["not_steady"][files[2]]["reasons"][0]
    assert abs(rep["not_steady"][files[2]]["mu_depth_over_tan_theta"] - 1) < 0.01
    assert sorted(rep["flows"]) == sorted(files[:2] + files[3:])
    assert "kinetic energy" in rep["steady_rule"] and rep["ke_drift_limit"] == 0.05
