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
                  dim: str = "w", **sel: str) -> xr.DataArray:
    """Relative change of a field per unit log w between successive widths.

    S(w_{k+1/2}) = ||f(w_{k+1}) - f(w_k)|| / (||f(w_{k+1/2})|| ln(w_{k+1}/w_k)), with the
    L2 norm over space (and time); small S marks a plateau. The result is labelled by the
    geometric mean of each pair of widths. ``dim="wt"`` does the same for a scan of the
    time half-width (Eq. 3.46, Fig. 3.6).
    """
    if dim not in ds.dims or ds.sizes[dim] < 2:
        raise ValueError(f"a {dim} scan needs a dataset with at least two values of {dim}")
    f = ds[variable].sel(species=species, **sel).sortby(dim)
    w = f[dim].values
    other = [d for d in f.dims if d != dim]
    diff = np.sqrt((f.diff(dim, label="upper") ** 2).sum(other)).values
    mid = 0.5 * (f.isel({dim: slice(1, None)}).values + f.isel({dim: slice(None, -1)}).values)
    scale = np.sqrt((mid ** 2).reshape(len(w) - 1, -1).sum(axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        s = diff / (scale * np.log(w[1:] / w[:-1]))
    return xr.DataArray(s, dims=f"{dim}_mid", coords={f"{dim}_mid": np.sqrt(w[1:] * w[:-1])},
                        name=f"{variable}_{dim}_sensitivity",
                        attrs={"long_name": f"relative change of {variable} per unit ln {dim}",
                               "units": "1"})


def runs_below(s: np.ndarray, grid: np.ndarray, tol: float,
               min_pairs: int = 1) -> list[tuple[float, float]]:
    """The maximal runs of at least ``min_pairs`` consecutive pairs of ``grid`` whose
    sensitivity ``s`` (one value per pair, NaN: not below) is at most ``tol``, as
    (first, last) grid values, in grid order."""
    ok = np.append(np.nan_to_num(s, nan=np.inf) <= tol, False)
    out, start = [], None
    for k, below in enumerate(ok):
        if below and start is None:
            start = k
        elif not below and start is not None:
            if k - start >= min_pairs:
                out.append((float(grid[start]), float(grid[k])))
            start = None
    return out


def default_tol(s: np.ndarray) -> float:
    """:func:`plateau`'s tolerance when none is given: twice the smallest change."""
    return 2.0 * float(np.nan_to_num(s, nan=np.inf).min())


def widest(found: list[tuple[float, float]]) -> tuple[float, float]:
    """The run of :func:`runs_below` spanning the most e-folds of the scanned width."""
    return max(found, key=lambda run: np.log(run[1] / run[0]))


def plateau(ds: xr.Dataset, variable: str = "density", species: str = "bulk",
            tol: float | None = None, dim: str = "w", **sel: str) -> tuple[float, float]:
    """The widest interval of w (or of ``dim``) over which :func:`w_sensitivity` stays below
    ``tol``.

    ``tol`` defaults to twice the smallest sensitivity of the scan. Returns (w_lo, w_hi),
    the first and last width of the run of consecutive pairs below the tolerance.
    """
    s = w_sensitivity(ds, variable, species, dim, **sel).values
    tol = default_tol(s) if tol is None else tol
    found = runs_below(s, np.sort(ds[dim].values), tol)
    if not found:
        raise ValueError(f"no pair of {dim} values changes {variable} by less than {tol}")
    return widest(found)


def sensitivity_at(ds: xr.Dataset, variable: str = "volume_fraction", species: str = "bulk",
                   dim: str = "w", **at: float) -> xr.DataArray:
    """|d ln f / d ln w| between successive widths, of a field at one point (e.g. ``z=5``,
    or ``z=7, time=250`` in a w_t scan, ``dim="wt"``; interpolated; other dimensions such as
    time averaged): the relative change per e-fold of the width. Labelled by the geometric
    mean of each pair of widths."""
    f = ds[variable].sel(species=species).sortby(dim)
    if at:
        f = f.interp(**at)
    other = [d for d in f.dims if d != dim]
    if other:
        f = f.mean(other)
    w, v = f[dim].values, f.values
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.abs(np.log(v[1:] / v[:-1])) / np.log(w[1:] / w[:-1])
    return xr.DataArray(s, dims=f"{dim}_mid", coords={f"{dim}_mid": np.sqrt(w[1:] * w[:-1])},
                        name=f"{variable}_sensitivity",
                        attrs={"long_name": f"|d ln {variable} / d ln {dim}|", "units": "1"})


def plateaus(ds: xr.Dataset, variable: str = "volume_fraction", species: str = "bulk",
             tol: float = 0.02, min_pairs: int = 2, **at: float) -> list[tuple[float, float]]:
    """Every plateau of a width scan at one point (thesis Sec. 3.3.2, Fig. 3.4): the maximal
    runs of at least ``min_pairs`` consecutive width pairs over which the field changes by
    less than ``tol`` per e-fold of w (:func:`sensitivity_at`), as (w_lo, w_hi), smallest w
    first. The thesis's two are the first (sub-particle) and the last (particle scale)."""
    s = sensitivity_at(ds, variable, species, **at).values
    return runs_below(s, np.sort(ds.w.values), tol, min_pairs)
