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
                encoding[name] = {"zlib": True, "complevel": 1, "shuffle": True}
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)


class FrameWriter:
    """Write a time series of frames to NetCDF one frame at a time (memory bounded).

    Usage: ``with FrameWriter(path) as w: w.start(first_frame, n_frames); w.write(k, frame)``.
    ``first_frame`` carries the coordinates and attributes of the file (time of length 1);
    every frame has the same variables. The file appears at ``path`` only on success.
    """

    def __init__(self, path: str | os.PathLike, *, compress: bool = True) -> None:
        self.path = path
        self.compress = compress
        self.nc = None
        self.dims: dict[str, int] = {}
        self.variables: list[str] = []

    def __enter__(self) -> FrameWriter:
        self._ctx = atomic_path(self.path)
        self.tmp = self._ctx.__enter__()
        return self

    def __exit__(self, *exc: Any) -> bool | None:
        if self.nc is not None:
            self.nc.close()
            self.nc = None
        return self._ctx.__exit__(*exc)

    def start(self, template: xr.Dataset, n_frames: int) -> None:
        import netCDF4

        template = clean_attrs(template)
        nc = netCDF4.Dataset(self.tmp, "w", format="NETCDF4")
        self.nc = nc
        for dim, size in template.sizes.items():
            nc.createDimension(dim, n_frames if dim == "time" else size)
            self.dims[dim] = n_frames if dim == "time" else int(size)
        aux = [str(c) for c in template.coords if c not in template.dims]
        for name, var in template.variables.items():
            self._define(nc, str(name), var)
            if name in template.data_vars:  # CF: auxiliary coordinates, as xarray writes them
                mine = [c for c in aux if set(template[c].dims) <= set(var.dims)]
                if mine:
                    nc[str(name)].setncattr("coordinates", " ".join(mine))
        nc.setncatts(template.attrs)
        self.variables = sorted(str(v) for v in template.data_vars)

    def _define(self, nc: Any, name: str, var: xr.Variable) -> None:
        if var.dtype.kind in "UO":
            out = nc.createVariable(name, str, var.dims)
            out[:] = np.asarray(var.values, dtype=object)
        else:
            zlib = self.compress and name not in var.dims
            # one frame per chunk: a frame is final once written, so nothing stays cached
            chunks = ([1 if d == "time" else int(n) for d, n in zip(var.dims, var.shape,
                                                                     strict=True)]
                      if "time" in var.dims else None)
            out = nc.createVariable(name, var.dtype, var.dims, zlib=zlib, complevel=1,
                                    shuffle=True,
                                    chunksizes=chunks,
                                    fill_value=np.nan if var.dtype.kind == "f" else None)
            if "time" not in var.dims:
                out[:] = var.values
            else:  # cache no more than the one chunk being written
                out.set_var_chunk_cache(size=max(1 << 16, 2 * var.nbytes), nelems=7,
                                        preemption=1.0)
        out.setncatts(var.attrs)

    def write(self, k: int, frame: xr.Dataset) -> None:
        """Store frame ``k`` (a dataset with time of length one)."""
        for name, var in frame.variables.items():
            if "time" in var.dims:
                self.nc[str(name)][k] = np.asarray(var.values)[0]
