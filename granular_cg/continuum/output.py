"""Dataset assembly for the continuum solvers (their files are written by
:mod:`granular_cg.io.output`)."""

from __future__ import annotations

import xarray as xr

from granular_cg.io.output import clean_attrs, provenance


def finish(ds: xr.Dataset, title: str) -> xr.Dataset:
    """Add the global provenance attributes every granflow output carries."""
    ds.attrs = clean_attrs({"title": title, "Conventions": "CF-1.8", **provenance(),
                            **ds.attrs})
    for var in ds.variables.values():
        var.attrs = clean_attrs(var.attrs)
    return ds
