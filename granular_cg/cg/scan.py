"""Scanning the kernel width: where fields stop depending on w (thesis Sec. 3.3.2).

Coarse-grained fields depend on the width w except on plateaus: a sub-particle plateau at
small w and a continuum plateau at larger w (0.75 <= w <= 1.5 for s = 2 in the thesis).
``granflow coarse-grain --w 0.1,0.2,...`` computes a scan in one pass (dimension ``w``);
:func:`w_sensitivity` and :func:`plateau` locate the widest plateau of a global norm, and
:func:`plateaus` every plateau at one point (e.g. a bulk and a near-base height, as the
thesis tracks them): runs of widths over which the field changes by less than ``tol`` (2 %)
per e-fold of w.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

SPATIAL = ("x", "y", "z")


def w_sensitivity(ds: xr.Dataset, variable: str = "density", species: str = "bulk",
                  **sel: str) -> xr.DataArray:
    """Relative change of a field per unit log w between successive widths.

    S(w_{k+1/2}) = ||f(w_{k+1}) - f(w_k)|| / (||f(w_{k+1/2})|| ln(w_{k+1}/w_k)), with the
    L2 norm over space (and time); small S marks a plateau. The result is labelled by the
    geometric mean of each pair of widths.
    """
    if "w" not in ds.dims or ds.sizes["w"] < 2:
        raise ValueError("a width scan needs a dataset with at least two values of w")
    f = ds[variable].sel(species=species, **sel).sortby("w")
    w = f.w.values
    other = [d for d in f.dims if d != "w"]
    diff = np.sqrt((f.diff("w", label="upper") ** 2).sum(other)).values
    mid = 0.5 * (f.isel(w=slice(1, None)).values + f.isel(w=slice(None, -1)).values)
    scale = np.sqrt((mid ** 2).reshape(len(w) - 1, -1).sum(axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        s = diff / (scale * np.log(w[1:] / w[:-1]))
    return xr.DataArray(s, dims="w_mid", coords={"w_mid": np.sqrt(w[1:] * w[:-1])},
                        name=f"{variable}_w_sensitivity",
                        attrs={"long_name": f"relative change of {variable} per unit ln w",
                               "units": "1"})


def plateau(ds: xr.Dataset, variable: str = "density", species: str = "bulk",
            tol: float | None = None, **sel: str) -> tuple[float, float]:
    """The widest interval of w over which :func:`w_sensitivity` stays below ``tol``.

    ``tol`` defaults to twice the smallest sensitivity of the scan. Returns (w_lo, w_hi),
    the first and last width of the run of consecutive pairs below the tolerance.
    """
    s = w_sensitivity(ds, variable, species, **sel)
    vals = np.nan_to_num(s.values, nan=np.inf)
    tol = 2.0 * float(vals.min()) if tol is None else tol
    w = np.sort(ds.w.values)
    best, start = (0, -1), None
    for k, ok in enumerate(np.append(vals <= tol, False)):
        if ok and start is None:
            start = k
        elif not ok and start is not None:
            if k - start > best[1] - best[0] + 1 or best[1] < 0:
                best = (start, k - 1)
            start = None
    if best[1] < 0:
        raise ValueError(f"no pair of widths changes {variable} by less than {tol}")
    return float(w[best[0]]), float(w[best[1] + 1])


def sensitivity_at(ds: xr.Dataset, variable: str = "volume_fraction", species: str = "bulk",
                   **at: float) -> xr.DataArray:
    """|d ln f / d ln w| between successive widths, of a field at one point (e.g. ``z=5``,
    interpolated; other dimensions such as time averaged): the relative change per e-fold
    of the width. Labelled by the geometric mean of each pair of widths."""
    f = ds[variable].sel(species=species).sortby("w")
    if at:
        f = f.interp(**at)
    other = [d for d in f.dims if d != "w"]
    if other:
        f = f.mean(other)
    w, v = f.w.values, f.values
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.abs(np.log(v[1:] / v[:-1])) / np.log(w[1:] / w[:-1])
    return xr.DataArray(s, dims="w_mid", coords={"w_mid": np.sqrt(w[1:] * w[:-1])},
                        name=f"{variable}_sensitivity",
                        attrs={"long_name": f"|d ln {variable} / d ln w|", "units": "1"})


def plateaus(ds: xr.Dataset, variable: str = "volume_fraction", species: str = "bulk",
             tol: float = 0.02, min_pairs: int = 2, **at: float) -> list[tuple[float, float]]:
    """Every plateau of a width scan at one point (thesis Sec. 3.3.2, Fig. 3.4): the maximal
    runs of at least ``min_pairs`` consecutive width pairs over which the field changes by
    less than ``tol`` per e-fold of w (:func:`sensitivity_at`), as (w_lo, w_hi), smallest w
    first. The thesis's two are the first (sub-particle) and the last (particle scale)."""
    s = np.nan_to_num(sensitivity_at(ds, variable, species, **at).values, nan=np.inf)
    w = np.sort(ds.w.values)
    out, start = [], None
    for k, ok in enumerate(np.append(s <= tol, False)):
        if ok and start is None:
            start = k
        elif not ok and start is not None:
            if k - start >= min_pairs:
                out.append((float(w[start]), float(w[k])))
            start = None
    return out
