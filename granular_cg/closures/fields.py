"""Reading the coarse-grained fields that ``granflow coarse-grain`` writes (docs/formats.md).

A closure fit needs a steady depth profile: fields of stattype Z on the ``z`` axis, averaged
over the snapshots in a time window. :func:`open_fields` checks the layout and names the
file and the missing piece when it is wrong; :func:`steady_profile` averages over ``time``.
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

import numpy as np
import xarray as xr

from granular_cg.errors import InputError
from granular_cg.io.recognize import NETCDF_ERRORS, netcdf_problem

#: variables every closure needs, with the dimensions they must carry
REQUIRED_VARIABLES: dict[str, tuple[str, ...]] = {
    "density": ("species", "z"),
    "volume_fraction": ("species", "z"),
    "velocity": ("species", "z", "i"),
    "stress": ("species", "z", "i", "j"),
}


def open_fields(path: str | os.PathLike, *, need: tuple[str, ...] = ()) -> xr.Dataset:
    """Open a fields NetCDF file and check it has a ``z`` profile of the needed variables.

    ``need`` lists further variables (e.g. ``contact_stress``) beyond
    :data:`REQUIRED_VARIABLES`. The data are loaded into memory and the file is closed.
    """
    path = str(path)
    try:
        with xr.open_dataset(path) as ds:
            ds = ds.load()
    except NETCDF_ERRORS as exc:
        raise InputError(f"cannot read as NetCDF fields ({netcdf_problem(exc)})",
                         path=path) from None
    ds = to_flow_frame(ds)
    check_fields(ds, source=path, need=need)
    ds = depth_profile(ds)
    ds.attrs["source"] = path
    return ds


def flow_axes(ds: xr.Dataset) -> tuple[str, str]:
    """(downslope, normal) axes of the fields from their gravity vector (x, z by default)."""
    from granular_cg.cg.plot import flow_frame

    return flow_frame(ds)


def to_flow_frame(ds: xr.Dataset) -> xr.Dataset:
    """The fields relabelled into granflow's chute frame (x downslope, z normal) when their
    gravity vector says the run used another (a y-normal 2D chute: y -> z, z -> y):
    dimensions, coordinates, the component labels i, j and the gravity vector follow."""
    down, normal = flow_axes(ds)
    if (down, normal) == ("x", "z"):
        return ds
    other = next(a for a in "xyz" if a not in (down, normal))
    new = {down: "x", other: "y", normal: "z"}
    tmp = {a: f"_{a}" for a in "xyz" if a in ds.dims or a in ds.coords}
    out = ds.rename({a: t for a, t in tmp.items()})
    out = out.rename({t: new[a] for a, t in tmp.items()})
    for c in ("i", "j"):
        if c in out.coords:
            out = out.assign_coords({c: [new[str(v)] for v in out[c].values]})
    g = out.attrs.get("gravity")
    if g is not None and not isinstance(g, str) and len(np.asarray(g).ravel()) == 3:
        g = np.asarray(g, float).ravel()
        out.attrs["gravity"] = [float(g["xyz".index(a)]) for a in (down, other, normal)]
    st = str(out.attrs.get("stattype", ""))
    if st and st.upper() != "O":
        out.attrs["stattype"] = "".join(sorted((new[c.lower()] for c in st), key="xyz".index)
                                        ).upper()
    out.attrs["flow_frame"] = (f"relabelled to the chute frame: {down} -> x (downslope), "
                               f"{other} -> y, {normal} -> z (normal), from the gravity vector")
    out.attrs["normal_axis"] = normal
    return out


def depth_profile(ds: xr.Dataset) -> xr.Dataset:
    """Average resolved ``x``/``y`` axes away (a uniform chute flow: stattype XZ, YZ, XYZ)."""
    extra = [d for d in ("x", "y") if d in ds.dims]
    if not extra:
        return ds
    out = ds.mean(extra, keep_attrs=True)
    out.attrs["closures_note"] = f"averaged over {', '.join(extra)} to a depth profile"
    return out


def check_fields(ds: xr.Dataset, *, source: str, need: tuple[str, ...] = ()) -> None:
    """Raise :class:`InputError` unless ``ds`` has the layout of docs/formats.md."""
    if "time" in ds.dims and ds.sizes["time"] == 0:
        raise InputError("the fields have no frames (an empty time axis): nothing to average",
                         path=source)
    if "z" not in ds.dims:
        raise InputError(f"expected a depth profile with a 'z' dimension (stattype Z), "
                         f"found dimensions {sorted(map(str, ds.dims))}", path=source)
    if "species" not in ds.coords or "bulk" not in [str(s) for s in ds["species"].values]:
        raise InputError("expected a 'species' coordinate with a 'bulk' label", path=source)
    wanted = {**REQUIRED_VARIABLES, **{v: () for v in need}}
    for name, dims in wanted.items():
        if name not in ds.data_vars:
            raise InputError(f"missing variable '{name}'; expected the variables of "
                             f"docs/formats.md (have {sorted(map(str, ds.data_vars))})",
                             path=source)
        missing = [d for d in dims if d not in ds[name].dims]
        if missing:
            raise InputError(f"variable '{name}' lacks dimensions {missing}", path=source)
    z = np.asarray(ds["z"].values, dtype=float)
    if z.size < 3 or np.any(np.diff(z) <= 0):
        raise InputError("the 'z' coordinate must be increasing with at least 3 points",
                         path=source)


def time_window(data: xr.Dataset | xr.DataArray, tmin: float | None = None,
                tmax: float | None = None) -> xr.Dataset | xr.DataArray:
    """The snapshots (frames) with ``tmin <= time <= tmax``; InputError when none is."""
    t = data["time"].values
    if t.size == 0:
        raise InputError("no frames (an empty time axis)", path=data.attrs.get("source"))
    keep = np.ones(t.shape, dtype=bool)
    if tmin is not None:
        keep &= t >= tmin
    if tmax is not None:
        keep &= t <= tmax
    if not keep.any():
        raise InputError(f"no snapshot in the time window [{tmin}, {tmax}]; the times span "
                         f"{float(t.min())}..{float(t.max())}", path=data.attrs.get("source"))
    return data.isel(time=np.flatnonzero(keep))


def steady_profile(ds: xr.Dataset, tmin: float | None = None,
                   tmax: float | None = None) -> xr.Dataset:
    """Average the fields over the snapshots with ``tmin <= time <= tmax`` (a steady flow)."""
    if "time" not in ds.dims:
        return ds
    return time_window(ds, tmin, tmax).mean("time", keep_attrs=True)


def species_labels(ds: xr.Dataset) -> list[str]:
    """The flowing species labels, without ``bulk``."""
    return [str(s) for s in ds["species"].values if str(s) != "bulk"]


def theta_deg(ds: xr.Dataset) -> float:
    """Inclination in degrees: the ``theta_deg`` attribute, else the manifest's, else the
    angle between the ``gravity`` vector and minus the profile's axis (z for stattype Z, the
    resolved axis of a one-axis profile): cos(theta) = -g . n / |g|."""
    if "theta_deg" in ds.attrs:
        return float(ds.attrs["theta_deg"])
    man = manifest(ds)
    if "theta_deg" in man:
        return float(man["theta_deg"])
    g = ds.attrs.get("gravity")
    if g is not None and not isinstance(g, str):
        g = np.asarray(g, dtype=float)
        stattype = str(ds.attrs.get("stattype", "Z")).lower()
        axis = "xyz".index(stattype) if len(stattype) == 1 and stattype in "xyz" else 2
        norm = float(np.linalg.norm(g))
        if g.shape == (3,) and norm > 0:
            return math.degrees(math.acos(max(-1.0, min(1.0, -g[axis] / norm))))
    raise InputError("no inclination known: no 'theta_deg' or 'gravity' attribute and no "
                     "manifest; pass --theta", path=ds.attrs.get("source"))


def gravity_magnitude(ds: xr.Dataset) -> float:
    """|g| from the ``gravity`` attribute (the chute-frame vector), else 1 (scaled units)."""
    g = ds.attrs.get("gravity", manifest(ds).get("gravity"))
    if g is None:
        return 1.0
    g = np.atleast_1d(np.asarray(json.loads(g) if isinstance(g, str) else g, dtype=float))
    return float(np.linalg.norm(g)) if g.size > 1 else float(abs(g[0]))


def manifest(ds: xr.Dataset) -> dict[str, Any]:
    """The run's manifest (JSON text in the ``manifest`` attribute), or ``{}``."""
    text = ds.attrs.get("manifest")
    if not text:
        return {}
    try:
        data = json.loads(text)
    except (TypeError, json.JSONDecodeError) as exc:
        raise InputError(f"the 'manifest' attribute is not valid JSON ({exc})",
                         path=ds.attrs.get("source")) from exc
    return data if isinstance(data, dict) else {}


def species_ratios(ds: xr.Dataset) -> tuple[float, float]:
    """(s, r) = (d2/d1, rho2/rho1) from the ``diameter`` and ``intrinsic_density`` coords."""
    labels = species_labels(ds)
    if len(labels) < 2:
        return math.nan, math.nan
    a, b = labels[0], labels[1]
    out = []
    for name in ("diameter", "intrinsic_density"):
        if name not in ds.coords and name not in ds.data_vars:
            out.append(math.nan)
            continue
        v = ds[name]
        out.append(float(v.sel(species=b)) / float(v.sel(species=a)))
    return out[0], out[1]


def cell_widths(z: np.ndarray) -> np.ndarray:
    """Widths of the cells whose midpoints are ``z`` (edges halfway between midpoints)."""
    z = np.asarray(z, dtype=float)
    edges = np.empty(z.size + 1)
    edges[1:-1] = 0.5 * (z[1:] + z[:-1])
    edges[0] = z[0] - 0.5 * (z[1] - z[0])
    edges[-1] = z[-1] + 0.5 * (z[-1] - z[-2])
    return np.diff(edges)


def component(da: xr.DataArray, *names: str) -> xr.DataArray:
    """Select tensor components, e.g. ``component(stress, 'z', 'z')`` for sigma_zz."""
    dims = ("i", "j")[: len(names)]
    for d, n in zip(dims, names, strict=True):
        if d in da.coords:
            da = da.sel({d: n})
        else:
            da = da.isel({d: "xyz".index(n)})
    return da
