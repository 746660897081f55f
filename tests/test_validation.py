"""The validation report's machinery: verdicts, the comparison CI makes, the measures."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from test_closures_synthetic import synthetic_fields

from granular_cg.validation import measures as M
from granular_cg.validation.results import Entry, differences, document, verdict


def test_verdict_rule():
    assert verdict(0.5, 0.45, 0.03) == "agrees"  # within two uncertainties
    assert verdict(0.5, 0.40, 0.03) == "differs"
    assert verdict([0.75, 1.5], 1.6, 0.06) == "agrees"  # range overlaps value +- 2u
    assert verdict([0.75, 1.5], 1.7, 0.06) == "differs"
    assert verdict(0.005, 0.005, None) == "agrees"  # a setting
    assert verdict(0.005, 0.02, None) == "differs"
    assert verdict(None, 1.0, 0.1) == "no thesis value"
    assert verdict(0.5, math.nan, None) == "differs"
    # two uncertainties exactly: a grid step of 0.05 held as 0.04999999999999999 agrees
    assert verdict(0.2, 0.1, 0.15 - 0.1) == "agrees"
    assert verdict(0.01, 0.005, 0.0025) == "agrees"
    assert verdict(0.2, 0.1, 0.0499) == "differs"


def test_differences_ignore_rounding_only():
    e = {"a": Entry("q", 0.5, 0.4512345678, 0.01, "1", 0.005, "n")}
    old = document(e)
    new = document({"a": Entry("q", 0.5, 0.4512345679, 0.01, "1", 0.005, "n")})
    assert differences(new, old) == []
    moved = document({"a": Entry("q", 0.5, 0.46, 0.01, "1", 0.005, "n")})
    assert differences(moved, old) == ["a.value: 0.451235 -> 0.46"]
    assert differences(document({}), old) == ["a: missing"]


def test_measure_from_blocks_and_seeds():
    m = M.Measure.of([1.0, 2.0, 3.0])
    assert m.value == 2.0 and m.uncertainty == pytest.approx(1 / math.sqrt(3))
    assert M.Measure.of([4.0]).uncertainty is None
    both = M.Measure.combine([M.Measure(1.0, 0.5, 7), M.Measure(1.02, 0.5, 7)])
    assert both.value == pytest.approx(1.01) and both.uncertainty == pytest.approx(
        math.sqrt(0.5) / 2 * 1.0, rel=1e-12) and both.n == 14


def _steady(theta: float = 26.0, scale_szz: float = 1.0):
    ds = synthetic_fields(theta=theta, ntimes=1).isel(time=0)
    g = np.array([math.sin(math.radians(theta)), 0.0, -math.cos(math.radians(theta))])
    bf = ds["density"].values[..., None] * g
    ds["body_force_density"] = (("species", "z", "i"), bf)
    if scale_szz != 1.0:
        s = ds["stress"].values.copy()
        s[..., 2, 2] *= scale_szz
        ds["stress"] = (ds["stress"].dims, s)
    return ds


def test_profile_measures_on_an_exact_steady_flow():
    p = _steady()
    assert M.base_top(p) == pytest.approx(0.0, abs=1e-12)
    assert M.surface(p) == pytest.approx(10.0, abs=1e-12)
    assert M.volume_fraction_mid(p) == pytest.approx(0.58)
    assert M.friction_mid(p) == pytest.approx(math.tan(math.radians(26.0)), rel=1e-12)
    assert M.lithostatic_error(p) < 1e-12 and M.shear_balance_error(p) < 1e-12
    off = _steady(scale_szz=1.05)
    assert M.lithostatic_error(off) == pytest.approx(0.05, rel=1e-9)


def test_block_means_and_half_time():
    import xarray as xr

    t = np.arange(0.0, 400.0, 1.0)
    series = xr.DataArray(0.4 * (1 - np.exp(-t / 100.0)), coords={"time": t}, dims="time")
    assert M.block_means(series, 200, 400, 100) == pytest.approx(
        [float(series.sel(time=slice(200, 299)).mean()),
         float(series.sel(time=slice(300, 399)).mean())])
    # exact half time of 1 - exp(-t/100): 100 ln 2, to the running mean's resolution
    assert M.half_time(series, 0.4, smooth=5.0) == pytest.approx(100 * math.log(2), abs=2.0)


def test_a_exponent_fit_recovers_a_known_line():
    """D_com = A tanh(k (a ln s - ln r)) with a = 2.4 on a map of 10 mixtures, noise
    0.01: the fit returns a within its uncertainty, and the uncertainty is finite."""
    import numpy as np

    from granular_cg.validation.experiments import fit_a_exponent
    from granular_cg.validation.measures import Measure

    rng = np.random.default_rng(3)
    pts = []
    for s, r in [(1.2, 1.0), (1.2, 1.5), (1.2, 2.0), (1.4, 1.0), (1.4, 2.0), (1.4, 3.0),
                 (1.6, 2.0), (1.6, 3.0), (1.3, 1.5), (1.3, 3.0)]:
        d = 0.4 * np.tanh(2.0 * (2.4 * np.log(s) - np.log(r))) + rng.normal(0, 0.01)
        pts.append((s, r, Measure(float(d), 0.01), ["synthetic"]))
    (A, k, a), (sA, sk, sa) = fit_a_exponent(pts)
    assert abs(a - 2.4) < 3 * sa and 0 < sa < 0.3
    assert A == pytest.approx(0.4, abs=5 * sA)


def _campaign(tmp_path, scans: dict[str, object]):
    """A campaign folder with one run (s = 2) and the given reduced files."""
    import json

    from granular_cg.validation.campaign import Campaign

    data = tmp_path / "data"
    for sub in ("manifests", "segregation", "wscan", "wtscan", "wwtscan"):
        (data / sub).mkdir(parents=True)
    (data / "campaign.json").write_text(json.dumps(
        {"format": 1, "tc": 0.005, "reference_box": [20, 10], "small_box": [10, 5]}))
    params = {"tc": 0.005, "size_ratio": 2.0, "density_ratio": 1.0, "length": 20.0,
              "width": 10.0, "seed": 1, "dump_every": 0.5}
    (data / "manifests" / "s2.json").write_text(json.dumps(
        {"parameters": params, "theta_deg": 26.0}))
    (data / "segregation" / "s2.json").write_text(json.dumps(
        {"selection": {"tmin": 600.0, "tmax": 1000.0}}))
    for rel, ds in scans.items():
        ds.to_netcdf(data / rel)
    return Campaign(tmp_path)


def _piecewise_log(x, knots, slopes):
    """f(x) = exp(sum of slope * clipped ln x segments): d ln f / d ln x = slope between
    successive knots (a closed-form field with known plateaus)."""
    lx = np.log(x)
    out = np.zeros_like(lx)
    for (a, b), s in zip(zip(knots[:-1], knots[1:], strict=True), slopes, strict=True):
        out += s * (np.clip(lx, np.log(a), np.log(b)) - np.log(a))
    return np.exp(out)


WSCAN = np.array([0.005, 0.0075, 0.01, 0.015, 0.02, 0.03, 0.05, 0.075, 0.1, 0.15, 0.2, 0.3,
                  0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0])
WTSCAN = np.array([1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 45.0, 60.0, 85.0, 100.0])


def _wscan(height: float):
    import xarray as xr

    # flat on [0.01, 0.2] and [0.75, 1.5], changing by 0.1 per e-fold elsewhere
    knots = [0.001, 0.01, 0.2, 0.75, 1.5, 10.0]
    phi = 0.5 * _piecewise_log(WSCAN, knots, [0.1, 0.0, 0.1, 0.0, -0.1])
    z = height + np.linspace(-0.045, 0.045, 10)
    vals = np.broadcast_to(phi[:, None, None, None], (len(WSCAN), 1, 3, 10)).copy()
    return xr.Dataset({"volume_fraction": (("w", "time", "species", "z"), vals)},
                      coords={"w": WSCAN, "time": [800.0], "species": ["bulk", "1", "2"],
                              "z": z, "diameter": ("species", [1.5, 1.0, 2.0])})


def _wtscan():
    import xarray as xr

    t = np.arange(100.0, 251.0, 10.0)
    z = np.linspace(0.0, 12.0, 25)
    g = _piecewise_log(WTSCAN, [0.5, 30.0, 85.0, 200.0], [-0.2, 0.0, 0.1])
    rho = (1.0 + 0.1 * z[None, :]) * (t[:, None] / 250.0)  # species 2 rising with time
    vf = np.full((len(WTSCAN), t.size, 3, z.size), 0.3)
    vf[:, :, 0] = 0.6  # the bulk: the base top at z = 0
    dens = np.stack([np.stack([rho * gk] * 3, axis=1) for gk in g])  # wt, time, species, z
    return xr.Dataset({"volume_fraction": (("wt", "time", "species", "z"), vf),
                       "density": (("wt", "time", "species", "z"), dens)},
                      coords={"wt": WTSCAN, "time": t, "species": ["bulk", "1", "2"], "z": z,
                              "diameter": ("species", [1.5, 1.0, 2.0])}, attrs={"w": 0.4})


def test_w_and_wt_plateaus_found_on_closed_form_scans(tmp_path):
    """Fig. 3.4 and 3.6 experiments: the plateaus of scans whose fields are flat on known
    intervals are those intervals; each end carries the scan's grid step as uncertainty."""
    from granular_cg.validation import experiments as E
    from granular_cg.validation import figures as F

    c = _campaign(tmp_path, {"wscan/s2_z1.nc": _wscan(1.0), "wscan/s2_z5.nc": _wscan(5.0),
                             "wtscan/s2.nc": _wtscan()})
    w = E.w_plateaus(c)
    assert (w["w_plateau1_lo_s2"].value, w["w_plateau1_hi_s2"].value) == (0.01, 0.2)
    assert (w["w_plateau2_lo_s2"].value, w["w_plateau2_hi_s2"].value) == (0.75, 1.5)
    assert all(e.verdict == "agrees" for e in w.values())
    assert w["w_plateau2_hi_s2"].uncertainty == pytest.approx(0.5)
    wt = E.wt_plateau(c)
    assert (wt["wt_plateau_lo"].value, wt["wt_plateau_hi"].value) == (30.0, 85.0)
    assert wt["wt_plateau_lo"].verdict == "agrees"
    entries = {**w, **wt}
    assert F.w_plateaus(c, tmp_path / "w.png") and F.wt_plateau(c, entries, tmp_path / "t.png")
    assert (tmp_path / "t.png").read_bytes().startswith(b"\x89PNG")


def test_closure_rate_parts_on_closed_forms():
    """D_com of the exact plug-flow solution follows u - u^2/2 (u = S_r t / D, Eq.
    4.16-4.19 with psi = z), and the percolation coefficient of profiles built from
    w^1 - w = k (f^1 - 1) is k."""
    import xarray as xr

    from granular_cg.continuum.segregation_solve import (
        SegregationProblem,
        solve_segregation_steady,
    )

    p = SegregationProblem(size_ratio=1.4, sr=0.002, alpha=1.0, phi0=0.5, length=400.0,
                           nx=40, nz=2000)
    ds = solve_segregation_steady(p, method="analytic")
    u = p.S_r * ds["x"].values / (0.5 + 0.5 * 1.4**3)
    np.testing.assert_allclose(M.dcom_of_solution(ds["phi"].values, ds["z"].values),
                               u - u**2 / 2, atol=2e-6)
    z = np.linspace(0.0, 10.0, 41)
    t = np.array([10.0, 30.0, 50.0, 70.0])
    c1 = np.full((t.size, z.size), 0.5)
    c1[3] = 0.4  # the middle no longer mixed: left out
    d1, d2, k = 1.0, 1.4, 0.02
    f1 = d1**3 / (c1 * d1**3 + (1 - c1) * d2**3)
    w = np.zeros((t.size, 3, z.size, 3))
    w[:, 1, :, 2] = k * (f1 - 1.0)
    w[0, 1, :, 2] = 5.0  # the first frame (the flow starting): left out
    vf = np.stack([np.full_like(c1, 0.6), 0.6 * c1, 0.6 * (1 - c1)], axis=1)
    ds = xr.Dataset({"volume_fraction": (("time", "species", "z"), vf),
                     "velocity": (("time", "species", "z", "i"), w)},
                    coords={"time": t, "species": ["bulk", "1", "2"], "z": z,
                            "i": ["x", "y", "z"], "diameter": ("species", [1.2, d1, d2])})
    m = M.percolation_coefficient(ds, 0.0, 10.0)
    assert m.value == pytest.approx(k, rel=1e-12) and m.n == 2


def test_table_profiles_average_the_seeds_and_are_not_rewritten(tmp_path):
    """data/s1.4_r1.nc is the mean of the mixture's steady profiles (the small box when the
    reference box has none), rewritten only when the values change."""
    import json

    import xarray as xr

    from granular_cg.validation.campaign import Campaign
    from granular_cg.validation.profiles import write_table_profiles

    c = _campaign(tmp_path, {})
    data = tmp_path / "data"
    (data / "steady").mkdir()
    for k, level in ((1, 0.5), (2, 0.7)):
        name = f"box_seed{k}"
        params = {"tc": 0.005, "size_ratio": 1.4, "density_ratio": 1.0, "length": 10.0,
                  "width": 5.0, "seed": k}
        (data / "manifests" / f"{name}.json").write_text(json.dumps(
            {"parameters": params, "theta_deg": 26.0}))
        xr.Dataset({"volume_fraction": (("time", "z"), np.full((1, 4), level))},
                   coords={"time": [1.0], "z": np.arange(4.0)}).to_netcdf(
            data / "steady" / f"{name}.nc")
    c = Campaign(tmp_path)
    table = {(1.4, 1.0): None, (1.0, 1.4): None}
    (path,) = write_table_profiles(c, table)
    assert path == data / "s1.4_r1.nc"
    with xr.open_dataset(path) as ds:
        np.testing.assert_allclose(ds["volume_fraction"].values, 0.6, rtol=1e-15)
        assert ds.attrs["averaged_runs"] == "box_seed1, box_seed2"
    assert write_table_profiles(c, table) == []  # the same values: left as committed


def test_regime_curves_of_two_equal_laws_do_not_differ(tmp_path):
    """Fig. 2.6 with the fitted law and Weinhart et al.'s: a fit equal to the published law
    gives zero gaps; another law gives the gaps of its own curves."""
    from granular_cg.validation import friction_regimes as R
    from granular_cg.validation.campaign import Campaign
    from granular_cg.validation.experiments import WEINHART_2012

    (tmp_path / "data" / "friction").mkdir(parents=True)
    law = tmp_path / "data" / "friction" / "law.json"
    law.write_text(json.dumps({"law": "pouliquen-weinhart", **WEINHART_2012, "d": 1.0}))
    (tmp_path / "data" / "campaign.json").write_text(json.dumps(
        {"format": 1, "tc": 0.005, "reference_box": [20, 10], "small_box": [10, 5]}))
    c = Campaign(tmp_path)
    e = R.entries(c)
    assert e["regimes_critical_gap_max"].value == 0.0
    assert e["regimes_shock_gap_max"].value == 0.0
    assert e["regimes_region_iv_fitted"].value == e["regimes_region_iv_weinhart"].value
    assert 1.0 < e["regimes_region_iv_weinhart"].value < 2.5
    law.write_text(json.dumps({"law": "pouliquen-weinhart", **{**WEINHART_2012, "A": 2.0},
                               "d": 1.0}))
    e2 = R.entries(c)
    assert e2["regimes_critical_gap_max"].value > 1e-3
    assert R.figure(c, tmp_path / "r.png") and (tmp_path / "r.png").stat().st_size > 10000


def test_region_iv_is_where_the_shock_curve_lies_below_the_critical_one():
    from granular_cg.validation.friction_regimes import region_iv

    F = np.array([0.5, 1.1, 1.5, 2.0, 3.0])
    cur = {"froude": F, "critical": np.array([0.9, 0.95, 0.8, 0.6, 0.4]),
           "shock": np.array([np.nan, 0.9, 0.7, 0.65, 0.5])}
    assert region_iv(cur) == (1.1, 1.5)
    cur["shock"] = cur["critical"] + 0.1
    assert all(np.isnan(region_iv(cur)))


def test_reparametrised_friction_correlation_carries_the_covariance_over():
    """A replaced by h_stop(25 deg): the correlation the entry reports equals that of
    samples of the fitted law's Gaussian pushed through Eq. 2.6 (small covariance: the map
    is linear over it), and a delta2/A trade-off beyond 0.95 becomes a determined h_*."""
    from granular_cg.validation.experiments import THETA_REF, _reparametrised_correlation

    names = ["delta1", "delta2", "A", "beta", "gamma"]
    law = {"delta1": 19.0, "delta2": 38.5, "A": 1.3, "beta": 0.18, "gamma": 0.14}
    sd = np.array([0.04, 0.2, 0.03, 0.003, 0.008])
    corr = np.eye(5)
    corr[1, 2] = corr[2, 1] = -0.96
    corr[3, 4] = corr[4, 3] = 0.9
    cov = corr * np.outer(sd, sd)

    class C:
        tc = 0.005

    entry = _reparametrised_correlation(law, names, cov, C())["friction_max_correlation_"
                                                                "reparametrised"]
    rng = np.random.default_rng(1)
    x = rng.multivariate_normal([law[k] for k in names], cov, size=200_000)
    t = math.tan(math.radians(THETA_REF))
    h = x[:, 2] * (np.tan(np.radians(x[:, 1])) - t) / (t - np.tan(np.radians(x[:, 0])))
    y = x.copy()
    y[:, 2] = h
    r = np.corrcoef(y.T)
    off = np.abs(r - np.eye(5))
    assert abs(entry.value) == pytest.approx(off.max(), abs=0.01)
    assert abs(entry.value) < 0.95 < abs(corr[1, 2])
