"""Kernel-width scans (Sec. 3.3.2): one pass over the data, a plateau locator."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr
from cg_helpers import ListSource, random_snapshot

from granular_cg.cg.engine import CoarseGrain, coarse_grain
from granular_cg.cg.kernels import Kernel
from granular_cg.cg.scan import plateau, w_sensitivity

BOX = ((0.0, 0.0, 0.0), (4.0, 3.0, 5.0))


def test_scan_equals_separate_runs():
    rng = np.random.default_rng(2)
    src = ListSource([random_snapshot(rng, n=30, box=BOX, time=k, timestep=k)
                      for k in range(3)])
    widths = [0.2, 0.4, 0.8]
    scan = coarse_grain(src, CoarseGrain(Kernel.make("gauss", w=widths[0]), "Z", n=20,
                                         ranges=(None, None, (-2, 7)), widths=widths))
    assert scan.density.dims[:3] == ("time", "w", "species")
    np.testing.assert_allclose(scan.cutoff, [3 * w for w in widths])
    for w in widths:
        one = coarse_grain(src, CoarseGrain(Kernel.make("gauss", w=w), "Z", n=20,
                                            ranges=(None, None, (-2, 7))))
        for name in ("density", "stress", "velocity"):
            np.testing.assert_allclose(scan[name].sel(w=w), one[name], rtol=1e-13,
                                       atol=1e-15)


def fake_scan(widths, profile):
    z = np.linspace(0, 1, 30)
    data = np.stack([profile(w, z) for w in widths])[None, :, None, :]
    return xr.Dataset({"density": (("time", "w", "species", "z"), data)},
                      coords={"w": widths, "species": ["bulk"], "z": z})


def test_plateau_found_where_the_field_stops_changing():
    widths = np.geomspace(0.05, 4.0, 25)

    def profile(w, z):  # varies below 0.5 and above 1.5, flat in between
        shift = np.log(w / 0.5) if w < 0.5 else (np.log(w / 1.5) if w > 1.5 else 0.0)
        return 1.0 + 0.3 * np.sin(6 * z + shift) + 0.01 * z

    ds = fake_scan(widths, profile)
    s = w_sensitivity(ds)
    assert s.sizes["w_mid"] == len(widths) - 1
    lo, hi = plateau(ds, tol=1e-6)
    assert lo == pytest.approx(widths[widths >= 0.5][0])
    assert hi == pytest.approx(widths[widths <= 1.5][-1])


def test_scan_needs_two_widths():
    ds = fake_scan([0.5], lambda w, z: z)
    with pytest.raises(ValueError, match="at least two"):
        w_sensitivity(ds)


def test_two_plateaus_of_a_scan_at_a_chosen_height():
    """A field flat for w < 0.15 and for 0.8 < w < 1.6, changing between and beyond: both
    plateaus are found at the height asked, and a flat profile gives one plateau."""
    import xarray as xr

    from granular_cg.cg.scan import plateaus, sensitivity_at

    w = np.geomspace(0.005, 5.0, 40)
    lw = np.log(w)
    # steps in ln f at w ~ 0.35 and w ~ 2.5 (smooth, 0.02 wide in ln f)
    f = 0.5 + 0.05 * np.tanh((lw - np.log(0.35)) / 0.25) - 0.1 * np.tanh(
        (lw - np.log(2.5)) / 0.2)
    z = np.array([1.0, 5.0])
    ds = xr.Dataset({"volume_fraction": (("w", "species", "z"),
                                         np.stack([f, f]).T[:, None, :] * [[1.0, 1.0]])},
                    coords={"w": w, "species": ["bulk"], "z": z})
    found = plateaus(ds, z=5.0)
    assert len(found) >= 2
    (lo1, hi1), (lo2, hi2) = found[0], found[-1]
    assert lo1 == pytest.approx(0.005) and 0.08 < hi1 < 0.25
    assert 0.5 < lo2 < 1.0 and 1.2 < hi2 < 2.0
    assert sensitivity_at(ds, z=5.0).max() > 0.1
    flat = ds.assign(volume_fraction=ds.volume_fraction * 0 + 0.55)
    assert plateaus(flat, z=1.0) == [(0.005, 5.0)]
