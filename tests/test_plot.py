"""coarse-grain --plot: panels in the flow's frame, masked empty cells, readable labels."""

from __future__ import annotations

import numpy as np
import xarray as xr

from granular_cg.cg.plot import describe, flow_frame, masked, panels, plot_fields


def _profile(gravity, dimension=3, axis="z"):
    n = 12
    coord = np.linspace(0.5, 11.5, n)
    rho = np.where(coord < 8, 1.0, 0.001)
    species = ["bulk", "1", "2"]
    vec = np.zeros((1, 3, n, 3))
    ten = np.zeros((1, 3, n, 3, 3))
    ds = xr.Dataset(
        {"density": (("time", "species", axis), np.broadcast_to(rho, (1, 3, n)).copy(),
                     {"units": "1", "reduced_units": "m d^-3"}),
         "volume_fraction": (("time", "species", axis), np.full((1, 3, n), 0.5)),
         "velocity": (("time", "species", axis, "i"), vec, {"reduced_units": "d t^-1"}),
         "stress": (("time", "species", axis, "i", "j"), ten,
                    {"reduced_units": "m d^-1 t^-2"}),
         "granular_temperature": (("time", "species", axis), np.ones((1, 3, n))),
         "coordination_number": (("time", "species", axis), np.ones((1, 3, n)))},
        coords={"time": [5.0], "species": species, axis: coord, "i": list("xyz"),
                "j": list("xyz")},
        attrs={"gravity": list(gravity), "dimension": dimension, "kernel": "lucy", "w": 0.5,
               "n_snapshots_used": 40, "tmin": 10, "tmax": 50})
    return ds


def test_panels_follow_gravity():
    th = np.radians(26)
    chute = _profile((np.sin(th), 0.0, -np.cos(th)))
    assert flow_frame(chute) == ("x", "z")
    th = np.radians(20)
    flat = _profile((np.sin(th), -np.cos(th), 0.0), dimension=2, axis="y")
    assert flow_frame(flat) == ("x", "y")
    labels = [p[2] for p in panels(flat)]
    assert r"$\sigma_{yy}$ (compression $+$)" in labels and r"$\sigma_{xy}$" in labels
    assert labels[0].startswith("area fraction")
    assert flow_frame(_profile((0.0, 0.0, 0.0))) == ("x", "z")  # no gravity: the default


def test_empty_cells_are_masked_and_the_title_says_what_was_averaged(tmp_path):
    ds = _profile((0.4, 0.0, -0.9))
    m = masked(ds.isel(time=0))
    assert np.isnan(m.velocity.sel(species="bulk", i="x").values[-1])
    assert np.isfinite(m.velocity.sel(species="bulk", i="x").values[0])
    assert describe(ds) == "Lucy kernel, w = 0.5 d; time average of 40 snapshots (t = 10 to 50)"
    fig = plot_fields(ds, tmp_path / "f.svg")
    assert (tmp_path / "f.svg").read_bytes().lstrip().startswith(b"<?xml")
    xlabels = [ax.get_xlabel() for ax in fig.axes if ax.get_visible()]
    assert any("m\\,d^{-1}\\,t^{-2}" in lab for lab in xlabels)
