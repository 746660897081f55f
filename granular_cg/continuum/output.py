"""Dataset assembly and atomic NetCDF writing for the continuum solvers."""

from __future__ import annotations

import os
import sys
from typing import Any

import numpy as np
import xarray as xr

from granular_cg import __version__
from granular_cg.io.atomic import atomic_path


def clean_attrs(attrs: dict[str, Any]) -> dict[str, Any]:
    """NetCDF-safe attributes: booleans as 0/1, None dropped, other objects as strings."""
    out: dict[str, Any] = {}
    for k, v in attrs.items():
        if v is None:
            continue
        if isinstance(v, bool | np.bool_):
            out[k] = int(v)
        elif isinstance(v, int | float | str | np.integer | np.floating | np.ndarray):
            out[k] = v
        else:
            out[k] = str(v)
    return out


def finish(ds: xr.Dataset, title: str) -> xr.Dataset:
    """Add the global provenance attributes every granflow output carries."""
    ds.attrs = clean_attrs({
        "title": title, "conventions": "CF-1.8", "granflow_version": __version__,
        "command_line": " ".join([os.path.basename(sys.argv[0]), *sys.argv[1:]]),
        **ds.attrs})
    for var in ds.variables.values():
        var.attrs = clean_attrs(var.attrs)
    return ds


def write_netcdf(ds: xr.Dataset, path: str) -> None:
    """Write ``ds`` to ``path`` through a temporary file (never half-written)."""
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp)
