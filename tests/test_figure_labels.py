"""What the figures tell a reader: the run (theta, s, tc) in the title, the species with
their diameters, the file's own units (SI runs in SI), a map cropped to the material, and
the centre-of-mass panel of fractions.png with units and its averaging window shaded."""

from __future__ import annotations

import json

import matplotlib
import numpy as np
import xarray as xr
from test_plot import _profile

from granular_cg.cg.plot import plot_fields, run_label, species_label

matplotlib.use("Agg")

MANIFEST = {"theta_deg": 26.0, "parameters": {"tc": 0.02}}


def _labelled(ds: xr.Dataset, units: str = "1") -> xr.Dataset:
    ds = ds.assign_coords(diameter=("species", [1.0, 0.8333, 1.1667],
                                    {"units": units, "reduced_units": "d"}))
    ds.attrs["manifest"] = json.dumps(MANIFEST)
    return ds


def test_title_and_legend_name_the_run_and_the_diameters(tmp_path):
    th = np.radians(26)
    ds = _labelled(_profile((np.sin(th), 0.0, -np.cos(th))))
    assert run_label(ds) == "theta = 26 deg, s = d2/d1 = 1.4, tc = 0.02"
    assert species_label(ds, "2") == "species 2 (d = 1.17)"
    fig = plot_fields(ds, tmp_path / "f.png")
    assert "theta = 26 deg, s = d2/d1 = 1.4, tc = 0.02" in fig._suptitle.get_text()
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert legend == ["bulk", "species 1 (d = 0.833)", "species 2 (d = 1.17)"]


def test_an_si_file_is_labelled_in_si(tmp_path):
    th = np.radians(26)
    ds = _labelled(_profile((np.sin(th), 0.0, -np.cos(th))), units="m")
    ds["z"].attrs.update(units="m", reduced_units="d")
    ds["density"].attrs.update(units="kg m-3")
    assert species_label(ds, "1") == "species 1 (d = 0.833 m)"
    fig = plot_fields(ds, tmp_path / "f.png")
    assert fig.axes[0].get_ylabel() == "$z$ ($m$)"  # it read z (d) in SI runs


def test_a_map_is_cropped_to_the_material(tmp_path):
    """An XZ map of a chute whose grid reaches twice the flow's height: the blank half
    above the flow is left out."""
    x, z = np.linspace(0.25, 19.75, 40), np.linspace(-1.0, 22.0, 47)
    rho = np.where(z < 10.5, 1.0, 0.0)[None, :] * np.ones((40, 1))
    ds = xr.Dataset({"density": (("time", "species", "x", "z"),
                                 np.broadcast_to(rho, (1, 3, 40, 47)).copy(),
                                 {"units": "1", "reduced_units": "m d^-3"})},
                    coords={"time": [1.0], "species": ["bulk", "1", "2"], "x": x, "z": z},
                    attrs={"kernel": "lucy", "w": 0.5})
    fig = plot_fields(ds, tmp_path / "f.png")
    top = fig.axes[0].get_ylim()[1]
    assert 10.5 < top < 12.5, top


def test_fractions_com_panel_has_units_and_the_window(tmp_path):
    from granular_cg.closures.plots import plot_segregation

    t = np.arange(0.0, 11.0)
    com = xr.Dataset({"com": (("time", "species"), np.ones((11, 3)))},
                     coords={"time": t, "species": ["bulk", "1", "2"]})
    th = np.radians(26)
    fields = _labelled(_profile((np.sin(th), 0.0, -np.cos(th))))
    fr = xr.Dataset({"phi": (("species", "z"), np.full((2, 3), 0.5)),
                     "fraction": (("species", "z"), np.full((2, 3), 0.5)),
                     "used": ("z", [True, True, True])}, coords={"species": ["1", "2"]})
    fig = plot_segregation({"contact": fr}, {"contact": {"1": 0.0, "2": 0.0}}, com,
                           tmp_path / "f.png", fields=fields, window=(4.0, None))
    ax = fig.axes[-1]
    assert ax.get_ylabel() == "vertical centre of mass ($d$, from the base)"
    assert "sqrt{d/g}" in ax.get_xlabel()
    labels = [x.get_text() for x in ax.get_legend().get_texts()]
    assert "averaged: t = 4 to 10" in labels and "species 1 (d = 0.833)" in labels
    assert fig._suptitle.get_text() == "theta = 26 deg, s = d2/d1 = 1.4, tc = 0.02"


def test_steadiness_figure_names_from_the_manifest(tmp_path):
    from granular_cg.closures.steadiness import run_names

    (tmp_path / "manifest.json").write_text(json.dumps({
        **MANIFEST, "species": [{"label": "1", "diameter": 0.8333},
                                {"label": "2", "diameter": 1.1667}]}))
    names, facts = run_names(tmp_path)
    assert names == {"1": "species 1 (d = 0.833)", "2": "species 2 (d = 1.17)"}
    assert facts == "theta = 26 deg, s = d2/d1 = 1.4, tc = 0.02"
