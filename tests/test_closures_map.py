"""The D_com(s, r) map and the exponent a of the no-segregation line s^a = r (Fig. 4.4)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from granular_cg.cli.fit_closure import fit_closure
from granular_cg.closures.segregation_map import MapPoint, fit_exponent
from granular_cg.errors import InputError

S = [0.5, 0.7, 0.9, 1.0, 1.2, 1.4, 2.0]
R = [0.6, 0.8, 1.0, 1.4, 2.0, 3.0]


def grid_points(a: float = 3.0, noise: float = 0.0, seed: int = 2) -> list[MapPoint]:
    rng = np.random.default_rng(seed)
    pts = []
    for s in S:
        for r in R:
            d = 0.6 * np.tanh((a * np.log(s) - np.log(r)) / 0.4)
            pts.append(MapPoint(s, r, float(d + noise * rng.standard_normal()), f"{s},{r}",
                                "particles"))
    return pts


def test_tanh_fit_recovers_exponent() -> None:
    fit = fit_exponent(grid_points(a=3.0))
    assert fit.a == pytest.approx(3.0, abs=1e-6)
    assert fit.parameters["D_max"] == pytest.approx(0.6, abs=1e-6)
    assert fit.parameters["w"] == pytest.approx(0.4, abs=1e-6)


def test_tanh_fit_with_noise_within_uncertainty() -> None:
    fit = fit_exponent(grid_points(a=2.0, noise=0.03, seed=4))
    assert 0 < fit.sigma < 0.5
    assert abs(fit.a - 2.0) < 3 * fit.sigma


def test_linear_fit_exact_on_linear_data() -> None:
    pts = [MapPoint(s, r, 0.3 * (2.5 * np.log(s) - np.log(r)), "", "fields")
           for s in S for r in R]
    fit = fit_exponent(pts, "linear")
    assert fit.a == pytest.approx(2.5, abs=1e-9)


def test_too_few_runs() -> None:
    with pytest.raises(InputError, match="at least 3"):
        fit_exponent(grid_points()[:2])


def test_cli_segregation_map_from_run_directories(tmp_path) -> None:
    dirs = []
    for p in grid_points(a=3.0):
        d = tmp_path / f"s{p.s}_r{p.r}"
        d.mkdir()
        (d / "seg.json").write_text(json.dumps({"D_com": p.D_com, "size_ratio": p.s,
                                                "density_ratio": p.r, "B_total": {}}))
        dirs.append(str(d))
    out, js, fig = tmp_path / "phase.nc", tmp_path / "phase.json", tmp_path / "phase.png"
    res = CliRunner().invoke(fit_closure, ["segregation-map", *dirs, "-o", str(out), "--report",
                                           str(js), "--plot", str(fig)])
    assert res.exit_code == 0, res.output
    ds = xr.open_dataset(out)
    assert ds.attrs["a"] == pytest.approx(3.0, abs=1e-6)
    assert ds["D_com_map"].shape == (len(S), len(R))
    assert not np.isnan(ds["D_com_map"]).any()
    ds.close()
    assert json.loads(js.read_text())["a"] == pytest.approx(3.0, abs=1e-6)
    assert fig.stat().st_size > 1000


def test_cli_segregation_map_bad_directory(tmp_path) -> None:
    (tmp_path / "empty").mkdir()
    out = tmp_path / "phase.nc"
    res = CliRunner().invoke(fit_closure, ["segregation-map", str(tmp_path / "empty"), "-o",
                                           str(out)])
    assert res.exit_code == 2 and "empty" in res.output
    assert not out.exists()


def test_collect_points_from_run_directory_dumps(tmp_path) -> None:
    from test_closures_segregation import write_dump

    from granular_cg.closures.segregation_map import collect_points

    run = tmp_path / "run"
    run.mkdir()
    (run / "manifest.json").write_text(json.dumps({
        "dt": 1.0, "dumps": {"particles": "dump.*"},
        "species": [{"label": "1", "types": [1], "diameter": 0.8, "density": 2.0},
                    {"label": "2", "types": [2], "diameter": 1.2, "density": 2.4}],
        "boundary": {"types": [3]}}))
    types = np.array([1, 1, 2, 2, 3])
    mass = np.ones(5)
    for step, top in ((0, 5.0), (1, 5.0), (2, 9.0), (3, 9.0)):
        write_dump(run / f"dump.{step}", [(step, np.array([1.0, 3.0, top, top, -1.0]), types,
                                           mass)])
    (p,) = collect_points([str(run)])
    # second half of the snapshots: COM2 = 9, COMB = (1 + 3 + 18)/4
    assert p.D_com == pytest.approx((9 - 5.5) / 5.5, rel=1e-12)
    assert (p.s, p.r) == pytest.approx((1.5, 1.2))
    assert p.estimate == "particles"
