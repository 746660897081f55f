"""NetCDF output of labelled fields: self-describing, compressed, written atomically."""

from __future__ import annotations

import json
import os
from typing import Any

import numpy as np
import xarray as xr

from granular_cg.io.atomic import atomic_path


def _attr_value(value: Any) -> Any:
    """NetCDF attributes hold numbers, strings and 1D numeric arrays; JSON-encode the rest."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (str, int, float, np.integer, np.floating)):
        return value
    if isinstance(value, (list, tuple, np.ndarray)):
        arr = np.asarray(value)
        if arr.ndim == 1 and arr.dtype.kind in "if" and arr.size:
            return arr
    return json.dumps(value, default=str)


def clean_attrs(ds: xr.Dataset) -> xr.Dataset:
    """A copy of ``ds`` whose global and variable attributes NetCDF can store."""
    ds = ds.copy()
    ds.attrs = {k: _attr_value(v) for k, v in ds.attrs.items()}
    for name in ds.variables:
        ds[name].attrs = {k: _attr_value(v) for k, v in ds[name].attrs.items()}
    return ds


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike, *, compress: bool = True) -> None:
    """Write ``ds`` to ``path`` (NetCDF4, zlib) through a temporary file and a rename."""
    ds = clean_attrs(ds)
    encoding = {}
    if compress:
        for name, var in ds.data_vars.items():
            if var.dtype.kind in "fiu":
                encoding[name] = {"zlib": True, "complevel": 4}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
