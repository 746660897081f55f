"""The steep thin flows run longer, hot-started and 20 x 10 (validation/friction_long.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr
from test_closures_synthetic import synthetic_fields
from test_friction_bases import _campaign

from granular_cg.continuum.friction import FrictionLaw
from granular_cg.validation import friction_long as FL
from granular_cg.validation.campaign import Campaign
from granular_cg.validation.experiments import WEINHART_2012
from granular_cg.validation.friction_checks import steady_of


def _flows() -> dict[str, tuple[float, float, float]]:
    return {"mono_t30_H4": (30.0, 4.0, 0.45), "long_t30_H4": (30.0, 4.0, 0.45),
            "hot_t30_H4": (30.0, 4.0, 0.45 * 1.3), "wlong_t30_H4": (30.0, 4.0, 0.45),
            "mono_t29_H5": (29.0, 5.0, 0.46), "long_t31_H4": (31.0, 4.0, 1.0)}


def test_each_run_is_set_against_its_twin_and_weinhart_et_al_s_law(tmp_path):
    """A run as fast as its twin is within its uncertainty; one 30 % faster is outside by
    0.3 F; a run without a twin (long_t31_H4: no mono_t31_H4) is left out; the rms of
    Weinhart et al.'s F minus the runs' F is the one their law gives at each run's h."""
    c = _campaign(tmp_path, _flows())
    e = FL.entries(c)
    assert set(e) == {"friction_long_long_t30_H4", "friction_long_hot_t30_H4",
                      "friction_long_wlong_t30_H4", "friction_long_by_weinhart_law_F_rms"}
    same, hot = e["friction_long_long_t30_H4"], e["friction_long_hot_t30_H4"]
    assert abs(same.value) < 1e-9 and "within" in same.note
    assert hot.value == pytest.approx(0.3 * 0.45, rel=0.02) and "outside" in hot.note
    assert "20 x 10 box" in e["friction_long_wlong_t30_H4"].quantity
    ref = FrictionLaw(**WEINHART_2012)
    gaps = []
    for name in ("hot_t30_H4", "long_t30_H4", "wlong_t30_H4"):
        avg = steady_of(c.runs[name])[0]
        gaps.append(float(ref.froude(avg.h, avg.theta_deg)) - avg.F)
    rms = e["friction_long_by_weinhart_law_F_rms"]
    assert rms.value == pytest.approx(math.sqrt(np.mean(np.square(gaps))), rel=1e-6)
    assert "3 runs near steady" in rms.note and "left out: none" in rms.note


def test_a_run_still_accelerating_is_left_out_of_weinhart_et_al_s_rms(tmp_path):
    """A window whose kinetic energy rises by 50 +- 3 % is not a steady F: the rms over the
    near-steady runs leaves it out and says why; its gap to its twin is still reported."""
    c = _campaign(tmp_path, _flows())
    path = c.data / "steady" / "hot_t30_H4.nc"
    with xr.open_dataset(path) as f:
        ds = f.load()
    ds.attrs.update(ke_drift=0.5, ke_drift_error=0.03)
    path.unlink()
    ds.to_netcdf(path)
    e = FL.entries(Campaign(tmp_path))
    rms = e["friction_long_by_weinhart_law_F_rms"]
    assert "2 runs near steady (long_t30_H4, wlong_t30_H4" in rms.note
    assert "left out: hot_t30_H4 (kinetic energy +50.0 %" in rms.note
    assert "friction_long_hot_t30_H4" in e


def test_the_figure_draws_each_run_s_froude_number_in_time(tmp_path):
    """F(t) of a run's time-resolved profiles is each frame's F (frames made with F = 0.9,
    0.6, 0.45); the figure is drawn only when some run has them."""
    c = _campaign(tmp_path, _flows())
    assert FL.draw(c, tmp_path / "none.png") is False
    frames = [synthetic_fields(theta=30.0, H=4.0, F=F, ntimes=1) for F in (0.9, 0.6, 0.45)]
    series = xr.concat(frames, dim="time").assign_coords(time=[250.0, 1000.0, 1900.0])
    (c.data / "transient").mkdir()
    series.to_netcdf(c.data / "transient" / "hot_t30_H4.nc")
    c = _campaign(tmp_path, _flows())
    t, F = FL.froude_series(c.runs["hot_t30_H4"])
    assert list(t) == [250.0, 1000.0, 1900.0]
    assert F == pytest.approx([0.9, 0.6, 0.45], rel=2e-3)
    assert FL.draw(c, tmp_path / "long.png") is True
    assert (tmp_path / "long.png").stat().st_size > 10_000
