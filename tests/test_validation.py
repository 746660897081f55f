"""The validation report's machinery: verdicts, the comparison CI makes, the measures."""

from __future__ import annotations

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
