"""Depth averages of a known profile and the friction-law fit (Eq. 2.5-2.7)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from test_closures_synthetic import synthetic_fields

from granular_cg.cli.fit_closure import fit_closure
from granular_cg.closures.fields import steady_profile
from granular_cg.closures.friction_fit import (
    FlowPoint,
    HStopPoint,
    fit_friction_law,
    friction_report,
    froude_model,
    h_stop_model,
    split_arrested,
)
from granular_cg.closures.profiles import bagnold_fit, depth_averages
from granular_cg.continuum.friction import FrictionLaw, load_friction_law, save_friction_law
from granular_cg.errors import InputError

TRUE = {"delta1": 20.5, "delta2": 31.0, "A": 3.2, "beta": 0.65, "gamma": 0.12}
ANGLES = [22.0, 23.0, 24.0, 25.0, 26.0, 27.0, 28.0]
HEIGHTS = [10.0, 15.0, 20.0, 30.0, 40.0]


def law_points(noise: float = 0.0, seed: int = 1) -> tuple[list[FlowPoint], list[HStopPoint]]:
    rng = np.random.default_rng(seed)
    flow = []
    for th in ANGLES:
        for h in HEIGHTS:
            F = float(froude_model(th, h, **TRUE))
            flow.append(FlowPoint(th, h, F + noise * rng.standard_normal()))
    hs = [HStopPoint(th, float(h_stop_model(th, TRUE["delta1"], TRUE["delta2"], TRUE["A"]))
                     * math.exp(noise * rng.standard_normal())) for th in ANGLES]
    return flow, hs


def test_depth_averages_of_known_profile() -> None:
    theta, H = 25.0, 12.0
    prof = steady_profile(synthetic_fields(theta=theta, H=H, u_mean=1.3, K=0.9, bagnold_n=1.5))
    avg = depth_averages(prof)
    assert avg.h == pytest.approx(H, rel=1e-12)
    assert avg.h_surface == pytest.approx(H, rel=1e-12)
    assert avg.u == pytest.approx(1.3, rel=1e-12)
    assert avg.F == pytest.approx(1.3 / math.sqrt(math.cos(math.radians(theta)) * H), rel=1e-12)
    assert avg.K == pytest.approx(0.9, rel=1e-12)
    assert avg.mu_base == pytest.approx(math.tan(math.radians(theta)), rel=1e-12)
    assert avg.mu_depth == pytest.approx(math.tan(math.radians(theta)), rel=1e-12)
    assert avg.bagnold_n == pytest.approx(1.5, abs=1e-6)
    assert avg.u_slip == pytest.approx(0.1, abs=1e-6)
    assert avg.density == pytest.approx(0.58 * 6 / math.pi, rel=1e-12)
    assert avg.volume_fraction == pytest.approx(0.58, rel=1e-12)  # the layer's, not diluted
    # alpha = mean(u^2)/mean(u)^2 of the discrete profile
    ux = prof["velocity"].sel(species="bulk", i="x").values
    ux = ux[np.isfinite(ux)]
    assert avg.alpha == pytest.approx(np.mean(ux**2) / np.mean(ux) ** 2, rel=1e-12)
    assert avg.alpha > 1


def test_bagnold_fit_other_exponent() -> None:
    zeta = np.linspace(0, 1, 40)
    n, err, slip, U = bagnold_fit(zeta, 0.2 + 2.0 * (1 - (1 - zeta) ** 2.3))
    assert (n, slip, U) == pytest.approx((2.3, 0.2, 2.0), abs=1e-6)


def test_fit_recovers_law_without_noise() -> None:
    flow, hs = law_points()
    fit = fit_friction_law(flow, hs)
    for k, v in TRUE.items():
        assert getattr(fit.law, k) == pytest.approx(v, abs=1e-6), k
    assert fit.rms < 1e-8


def test_fit_with_noise_within_uncertainty() -> None:
    flow, hs = law_points(noise=0.01, seed=3)
    fit = fit_friction_law(flow, hs)
    for k, v in TRUE.items():
        err = fit.law.uncertainty[k]
        assert 0 < err < 0.5 * abs(v) + 0.1, k
        assert abs(getattr(fit.law, k) - v) < 3 * err, (k, getattr(fit.law, k), err)
    assert fit.rms == pytest.approx(0.01, rel=0.3)


def test_flowing_runs_alone_are_degenerate() -> None:
    flow, _ = law_points()
    with pytest.raises(InputError, match="beta/A"):
        fit_friction_law(flow, [])
    fit = fit_friction_law(flow, [], fixed={"beta": TRUE["beta"]})
    assert fit.law.A == pytest.approx(TRUE["A"], abs=1e-6)
    assert fit.law.uncertainty["beta"] == 0.0


def test_split_arrested_takes_thickest_stopped_run() -> None:
    pts = [FlowPoint(22.0, 5.0, 0.0), FlowPoint(22.0, 7.0, 0.001), FlowPoint(22.0, 9.0, 0.5),
           FlowPoint(24.0, 4.0, 0.0)]
    flow, hs = split_arrested(pts, 0.02)
    assert [p.h for p in flow] == [9.0]
    assert [(p.theta_deg, p.h_stop) for p in hs] == [(22.0, 7.0), (24.0, 4.0)]
    _, hs = split_arrested(pts, 0.02, "bracket")
    # an angle with arrested runs only has no bracket: a lower bound, not an h_stop point
    assert [(p.theta_deg, p.h_stop) for p in hs] == [(22.0, math.sqrt(63.0))]
    from granular_cg.closures.friction_fit import hstop_lower_bounds

    assert [(p.theta_deg, p.h_stop) for p in hstop_lower_bounds(pts, 0.02)] == [(24.0, 4.0)]


def test_json_round_trip_through_load_friction_law(tmp_path) -> None:
    flow, hs = law_points()
    fit = fit_friction_law(flow, hs, d=1.0)
    law = friction_report(fit, flow, hs, ["a.nc"])
    path = tmp_path / "friction.json"
    save_friction_law(law, path)
    back = load_friction_law(path)
    assert isinstance(back, FrictionLaw)
    for k in ("delta1", "delta2", "A", "beta", "gamma", "d"):
        assert getattr(back, k) == getattr(law, k)
    assert set(back.uncertainty) == set(TRUE)
    data = json.loads(path.read_text())
    assert data["law"] == "pouliquen-weinhart"
    assert len(data["points"]) == len(flow) + len(hs)
    assert "least squares" in data["method"]
    # the law read back predicts what the data says: mu = tan(theta) at steady (h, F)
    p = flow[7]
    assert float(back.mu(p.h, p.F)) == pytest.approx(math.tan(math.radians(p.theta_deg)),
                                                     rel=1e-6)


def test_cli_friction_from_fields(tmp_path) -> None:
    files = []
    for th in (22.0, 24.0, 26.0, 28.0):
        for H in (10.0, 16.0, 24.0):
            F = float(froude_model(th, H, **TRUE))
            path = tmp_path / f"t{th:g}_h{H:g}.nc"
            synthetic_fields(theta=th, H=H, F=F, ntimes=2).to_netcdf(path)
            files.append(str(path))
    table = tmp_path / "hstop.csv"
    table.write_text("theta,h_stop\n" + "".join(
        f"{th},{float(h_stop_model(th, TRUE['delta1'], TRUE['delta2'], TRUE['A']))!r}\n"
        for th in (22.0, 24.0, 26.0, 28.0)))
    out, fig = tmp_path / "friction.json", tmp_path / "friction.png"
    res = CliRunner().invoke(fit_closure, ["friction", *files, "-o", str(out), "--plot",
                                           str(fig), "--hstop", str(table)])
    assert res.exit_code == 0, res.output
    law = load_friction_law(out)
    for k, v in TRUE.items():
        assert getattr(law, k) == pytest.approx(v, abs=1e-6), k
    assert law.d == pytest.approx(1.0)
    assert fig.stat().st_size > 1000
    data = json.loads(out.read_text())
    assert data["points"][0]["mu_base"] == pytest.approx(math.tan(math.radians(22.0)))
    # exact data: no scatter to weigh the two kinds by; the fit says it fell back
    assert data["weighting"] == "uniform" and "exact fit" in data["weighting_note"]
    out.unlink()
    res = CliRunner().invoke(fit_closure, ["friction", *files, "-o", str(out), "--hstop",
                                           str(table), "--weighting", "uniform"])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    assert data["weighting"] == "uniform" and "weighting_note" not in data


def test_cli_friction_bad_input(tmp_path) -> None:
    bad = tmp_path / "bad.nc"
    synthetic_fields().drop_vars("stress").to_netcdf(bad)
    out = tmp_path / "f.json"
    res = CliRunner().invoke(fit_closure, ["friction", str(bad), "-o", str(out)])
    assert res.exit_code == 2
    assert "bad.nc" in res.output and "stress" in res.output
    assert not out.exists()


def test_cli_friction_with_arrested_runs(tmp_path) -> None:
    """Arrested runs (u = 0) at h = h_stop(theta) give the h_stop points of the fit."""
    files = []
    for th in (22.0, 24.0, 26.0, 28.0):
        hs = float(h_stop_model(th, TRUE["delta1"], TRUE["delta2"], TRUE["A"]))
        path = tmp_path / f"stop{th:g}.nc"
        synthetic_fields(theta=th, H=hs, dz=hs / 100, u_mean=0.0, u_slip=0.0,
                         ntimes=1).to_netcdf(path)
        files.append(str(path))
        for H in (12.0, 20.0):
            path = tmp_path / f"t{th:g}_h{H:g}.nc"
            synthetic_fields(theta=th, H=H, F=float(froude_model(th, H, **TRUE)),
                             ntimes=1).to_netcdf(path)
            files.append(str(path))
    out = tmp_path / "friction.json"
    res = CliRunner().invoke(fit_closure, ["friction", *files, "-o", str(out)])
    assert res.exit_code == 0, res.output
    law = load_friction_law(out)
    for k, v in TRUE.items():
        assert getattr(law, k) == pytest.approx(v, abs=1e-6), k
    kinds = [p["kind"] for p in json.loads(out.read_text())["points"]]
    assert kinds.count("h_stop") == 4 and kinds.count("flowing") == 8


def test_friction_json_read_by_solve_shallow(tmp_path) -> None:
    """What fit-closure friction writes, solve shallow reads (same parameters, same law)."""
    import xarray as xr

    from granular_cg.cli.main import cli

    flow, hs = law_points()
    fit = fit_friction_law(flow, hs)
    path = tmp_path / "friction.json"
    save_friction_law(friction_report(fit, flow, hs, ["synthetic"]), path)
    out = tmp_path / "shallow.nc"
    res = CliRunner().invoke(cli, ["solve", "shallow", "--froude", "3", "--bc", "0.6",
                                   "--theta", "26", "--friction", str(path), "-o", str(out),
                                   "--nx", "51", "--steps", "400", "-q"])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        for k, v in TRUE.items():
            assert float(ds.attrs[f"friction_{k}"]) == pytest.approx(v, abs=1e-6), k
        # inflow depth = the law's normal depth at F0 = 3: h_stop(26) (3 + gamma)/beta
        h_stop = float(h_stop_model(26.0, TRUE["delta1"], TRUE["delta2"], TRUE["A"]))
        assert float(ds.attrs["h0"]) == pytest.approx(h_stop * (3 + TRUE["gamma"]) / TRUE["beta"],
                                                      rel=1e-6)


def test_xz_fields_are_averaged_to_a_depth_profile(tmp_path) -> None:
    from granular_cg.closures.fields import open_fields

    ds = synthetic_fields(theta=25.0, H=12.0, u_mean=1.3, ntimes=1)
    xz = ds.expand_dims(x=[0.5, 1.5, 2.5]).transpose("time", "species", "x", "z", ...)
    path = tmp_path / "xz.nc"
    xz.to_netcdf(path)
    avg = depth_averages(steady_profile(open_fields(path)))
    assert avg.h == pytest.approx(12.0, rel=1e-12)
    assert avg.u == pytest.approx(1.3, rel=1e-12)


def test_hstop_estimate_none_takes_h_stop_from_the_scans_only(tmp_path) -> None:
    """--hstop-estimate none: arrested runs give no h_stop point, only lower bounds that the
    report checks; the h_stop points are the arrest scans' (here a table)."""
    from granular_cg.closures.pipelines import fit_friction_from_files

    files = []
    for th in (22.0, 24.0, 26.0, 28.0):
        for H in (10.0, 16.0, 24.0):
            F = float(froude_model(th, H, **TRUE))
            path = tmp_path / f"t{th:g}_h{H:g}.nc"
            synthetic_fields(theta=th, H=H, F=F, ntimes=2).to_netcdf(path)
            files.append(str(path))
    stop = tmp_path / "stop.nc"  # an arrested run thinner than h_stop(24): a wrong h_stop
    synthetic_fields(theta=24.0, H=2.0, dz=0.02, u_mean=0.0, u_slip=0.0,
                     ntimes=2).to_netcdf(stop)
    table = tmp_path / "hstop.csv"
    table.write_text("theta,h_stop\n" + "".join(
        f"{th},{float(h_stop_model(th, TRUE['delta1'], TRUE['delta2'], TRUE['A']))!r}\n"
        for th in (22.0, 25.0, 28.0)))
    res = fit_friction_from_files([*files, str(stop)], hstop_estimate="none",
                                  hstop_csv=[str(table)])
    assert len(res.hstop) == 3 and all(p.source == str(table) for p in res.hstop)
    for k, v in TRUE.items():
        assert getattr(res.law, k) == pytest.approx(v, abs=1e-6), k
    [bound] = res.law.extra["h_stop_lower_bounds"]
    assert bound["theta_deg"] == 24.0 and bound["h_stop_above"] < 2.5
    with_it = fit_friction_from_files([*files, str(stop)], hstop_estimate="arrested",
                                      hstop_csv=[str(table)])
    assert len(with_it.hstop) == 4 and with_it.law.A != pytest.approx(TRUE["A"], abs=1e-3)


def campaign_like(sf: float, ss: float, seed: int) -> tuple[list[FlowPoint], list[HStopPoint]]:
    """35 flowing points with F noise ``sf`` and 7 h_stop points with ln h_stop noise ``ss``."""
    rng = np.random.default_rng(seed)
    flow = [FlowPoint(th, h, float(froude_model(th, h, **TRUE)) + sf * rng.standard_normal())
            for th in ANGLES for h in HEIGHTS]
    hs = [HStopPoint(th, float(h_stop_model(th, TRUE["delta1"], TRUE["delta2"], TRUE["A"]))
                     * math.exp(ss * rng.standard_normal())) for th in ANGLES]
    return flow, hs


def test_group_weighting_estimates_each_kinds_scatter() -> None:
    """Residuals of two kinds scattering 10x apart: the groups' scales are found, the leverage
    sums add up to the parameter count, and the scaled residuals' s^2 is 1 (so the covariance
    is (J^T J)^-1 of the weighted problem)."""
    sfs, sss = [], []
    for seed in range(12):
        fit = fit_friction_law(*campaign_like(0.02, 0.2, seed))
        assert fit.weighting == "groups" and not fit.note
        sc = fit.scales
        assert sc["F"]["leverage"] + sc["ln_h_stop"]["leverage"] == pytest.approx(5, rel=1e-6)
        n = len(fit.flow_residuals) + len(fit.hstop_residuals)
        z = np.concatenate([fit.flow_residuals / sc["F"]["scale"],
                            fit.hstop_residuals / sc["ln_h_stop"]["scale"]])
        assert float(z @ z) / (n - 5) == pytest.approx(1.0, rel=1e-6)
        sfs.append(sc["F"]["scale"])
        sss.append(sc["ln_h_stop"]["scale"])
    assert np.mean(sfs) == pytest.approx(0.02, rel=0.15)
    assert np.mean(sss) == pytest.approx(0.2, rel=0.3)


def test_group_weighting_is_more_precise_and_its_errors_are_honest() -> None:
    """Over many noisy realisations the groups' delta2 scatters less about the truth than
    uniform weighting's, and its stated uncertainty matches that scatter (z-scores of unit
    spread); uniform weighting overstates it when one kind is much noisier."""
    est = {"groups": [], "uniform": []}
    zs, unc_u = [], []
    for seed in range(30):
        data = campaign_like(0.02, 0.3, 100 + seed)
        for w in est:
            fit = fit_friction_law(*data, weighting=w)
            est[w].append(fit.law.delta2)
            if w == "groups":
                zs.append((fit.law.delta2 - TRUE["delta2"]) / fit.law.uncertainty["delta2"])
            else:
                unc_u.append(fit.law.uncertainty["delta2"])
    rms = {w: float(np.sqrt(np.mean((np.array(v) - TRUE["delta2"]) ** 2)))
           for w, v in est.items()}
    assert rms["groups"] < 0.8 * rms["uniform"]
    assert 0.6 < float(np.sqrt(np.mean(np.square(zs)))) < 1.5
    assert np.mean(unc_u) > 1.2 * rms["groups"]


def test_group_weighting_needs_degrees_of_freedom() -> None:
    """Three h_stop points leave too few degrees of freedom for their scale: uniform, said."""
    flow, hs = campaign_like(0.02, 0.2, 5)
    fit = fit_friction_law(flow, hs[::3])
    assert fit.weighting == "uniform" and "degrees of freedom" in fit.note
    assert fit.scales == {}
    exact = fit_friction_law(*law_points())
    assert exact.weighting == "uniform" and "exact fit" in exact.note
    with pytest.raises(InputError, match="weighting"):
        fit_friction_law(flow, hs, weighting="robust")


def test_profile_interval_matches_the_linear_error_where_the_law_is_near_linear() -> None:
    """On data the law fits with small scatter, chi^2 is close to quadratic in delta2: the
    profile interval is the linear +- sigma on each side, and chi^2 grows by 1 there; a
    value far outside is excluded by a large chi^2 excess."""
    from granular_cg.closures.friction_fit import profile_delta_chi2, profile_interval

    flow, hs = campaign_like(0.005, 0.05, 7)
    fit = fit_friction_law(flow, hs)
    pi = profile_interval(flow, hs, fit, "delta2")
    s, v = fit.law.uncertainty["delta2"], fit.law.delta2
    assert pi["low"] == pytest.approx(v - s, rel=0, abs=0.15 * s)
    assert pi["high"] == pytest.approx(v + s, rel=0, abs=0.15 * s)
    assert profile_delta_chi2(flow, hs, fit, "delta2", pi["high"]) == pytest.approx(1.0,
                                                                                   abs=1e-2)
    assert profile_delta_chi2(flow, hs, fit, "delta2", v + 10 * s) > 50


def test_cli_friction_profile(tmp_path) -> None:
    flow, hs = campaign_like(0.02, 0.2, 3)
    files = []
    for k, p in enumerate(flow[::2]):
        path = tmp_path / f"f{k}.nc"
        synthetic_fields(theta=p.theta_deg, H=p.h, F=p.F, ntimes=1).to_netcdf(path)
        files.append(str(path))
    table = tmp_path / "hstop.csv"
    table.write_text("theta,h_stop\n" + "".join(f"{p.theta_deg},{p.h_stop!r}\n" for p in hs))
    out = tmp_path / "law.json"
    res = CliRunner().invoke(fit_closure, ["friction", *files, "--hstop", str(table), "-o",
                                           str(out), "--profile", "delta2", "--json"])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    pi = data["profile"]["delta2"]
    assert pi["low"] < data["delta2"] < pi["high"]
    assert json.loads(res.stdout)["profile"]["delta2"] == [pi["low"], pi["high"]]


def _law_files(tmp_path, drifts: dict[tuple[float, float], tuple[float, float]]):
    """Steady files on the law (synthetic profiles), some with a recorded drift of the
    kinetic energy (ke_drift, ke_drift_error as coarse-grain writes them), and the h_stop
    table."""
    files = []
    for th in (22.0, 24.0, 26.0, 28.0):
        for H in (10.0, 16.0, 24.0):
            ds = synthetic_fields(theta=th, H=H, F=float(froude_model(th, H, **TRUE)),
                                  ntimes=2)
            drift, err = drifts.get((th, H), (0.01, 0.02))
            if drift is not None:
                ds.attrs.update(ke_drift=drift, ke_drift_error=err, ke_drift_limit=0.05)
            path = tmp_path / f"t{th:g}_h{H:g}.nc"
            ds.to_netcdf(path)
            files.append(str(path))
    table = tmp_path / "hstop.csv"
    table.write_text("theta,h_stop\n" + "".join(
        f"{th},{float(h_stop_model(th, TRUE['delta1'], TRUE['delta2'], TRUE['A']))!r}\n"
        for th in (22.0, 24.0, 26.0, 28.0)))
    return files, str(table)


def test_the_steadiness_rule_leaves_out_a_flow_whose_kinetic_energy_drifts(tmp_path):
    """The rule of the issue: depth-averaged friction = tan(theta) within the tolerance AND
    no significant drift of the kinetic energy. 26/H16 drifts by +20 % +- 2 % over its
    window: left out, with the reason; 24/H16's +20 % +- 30 % is noise: kept; 28/H24
    records no drift: kept with a warning. Without --steady-tolerance all are kept and the
    drifting one is warned of."""
    from granular_cg.closures.pipelines import fit_friction_from_files

    files, table = _law_files(tmp_path, {(26.0, 16.0): (0.2, 0.02), (24.0, 16.0): (0.2, 0.3),
                                         (28.0, 24.0): (None, None)})
    with pytest.warns(UserWarning, match="t28_h24.nc: records no drift of the kinetic"):
        res = fit_friction_from_files(files, hstop_estimate="none", hstop_csv=table,
                                      steady_tolerance=0.01)
    left = res.law.extra["not_steady"]
    assert [x["source"] for x in left] == [files[7]]
    assert left[0]["ke_drift"] == pytest.approx(0.2)
    assert "kinetic energy +20.0 % +- 2.0 %" in left[0]["reasons"][0]
    assert len(res.flow) == len(files) - 1 and res.law.extra["ke_drift_limit"] == 0.05
    assert "no drift of the kinetic energy beyond 5 %" in res.law.extra["steady_rule"]
    loose = fit_friction_from_files(files, hstop_estimate="none", hstop_csv=table,
                                    steady_tolerance=0.01, ke_drift_limit=0.5)
    assert loose.law.extra["not_steady"] == [] and len(loose.flow) == len(files)
    with pytest.warns(UserWarning, match=r"t26_h16.nc: not a steady flow \(kinetic energy"):
        every = fit_friction_from_files(files, hstop_estimate="none", hstop_csv=table)
    assert len(every.flow) == len(files)
    out = tmp_path / "law.json"
    res = CliRunner().invoke(fit_closure, ["friction", *files, "--hstop", table, "-o",
                                           str(out), "--steady-tolerance", "0.01",
                                           "--ke-drift-limit", "0.1"])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    assert [x["source"] for x in data["not_steady"]] == [files[7]]
    assert data["ke_drift_limit"] == 0.1
    point = next(p for p in data["points"] if p.get("source") == files[0])
    assert point["ke_drift"] == pytest.approx(0.01)
