"""Quick-look figures of coarse-grained fields (``granflow coarse-grain --plot``).

Profiles are drawn in the frame of the flow, read from the gravity vector of the file: the
normal axis is the one gravity points against most, the downslope axis the in-plane one
gravity drives along (a y-normal 2D chute gets sigma_yy and sigma_xy, not the zero sigma_zz
of the z-normal default). Cells with less than ``MASK_FRACTION`` of the peak bulk density
are left blank: near-empty cells give ratios (velocity, temperature) of a few particles.
"""

from __future__ import annotations

import json
import os
import re
from typing import Any

import numpy as np
import xarray as xr

MASK_FRACTION = 0.05
AXES = ("x", "y", "z")


def flow_frame(ds: xr.Dataset) -> tuple[str, str]:
    """(downslope, normal) axis names from the file's gravity vector (default x, z)."""
    g = _gravity(ds)
    if g is None or not np.any(g):
        return "x", "z"
    dims = 2 if int(ds.attrs.get("dimension", 3)) == 2 else 3
    normal = int(np.argmax(np.abs(g[:dims])))
    rest = [a for a in range(dims) if a != normal]
    down = max(rest, key=lambda a: abs(g[a])) if any(g[a] for a in rest) else rest[0]
    return AXES[down], AXES[normal]


def _gravity(ds: xr.Dataset) -> np.ndarray | None:
    g = ds.attrs.get("gravity")
    if isinstance(g, str):
        try:
            g = json.loads(g)
        except json.JSONDecodeError:
            return None
    try:
        arr = np.asarray(g, dtype=float).ravel()
    except (TypeError, ValueError):
        return None
    return arr if arr.size == 3 and np.all(np.isfinite(arr)) else None


def _units(da: xr.DataArray) -> str:
    """The unit of a variable as mathtext: its SI unit where the file is in SI ('kg m-3' ->
    kg m^{-3}), else its reduced one ('m d^-1 t^-2' -> m d^{-1} t^{-2}); '' if none."""
    u = str(da.attrs.get("units", ""))
    if u in ("", "1"):
        u = str(da.attrs.get("reduced_units", ""))
    if u in ("", "1"):
        return ""
    parts = []
    for tok in u.split():
        m = re.fullmatch(r"([A-Za-z]+)\^?(-?\d+)", tok)
        parts.append(rf"{m.group(1)}^{{{m.group(2)}}}" if m else tok)
    return r" ($" + r"\,".join(parts) + "$)"


def panels(ds: xr.Dataset) -> list[tuple[str, tuple[str, ...] | None, str]]:
    """(field, component, mathtext label) of the profile panels in the flow's frame."""
    down, normal = flow_frame(ds)
    two_d = int(ds.attrs.get("dimension", 3)) == 2
    frac = "area" if two_d else "volume"
    return [
        ("volume_fraction", None, rf"{frac} fraction $\phi$"),
        ("velocity", (down,), rf"$u_{down}$"),
        ("stress", (normal, normal), rf"$\sigma_{{{normal}{normal}}}$ (compression $+$)"),
        ("stress", (down, normal), rf"$\sigma_{{{down}{normal}}}$"),
        ("granular_temperature", None, r"granular temperature $T$"),
        ("coordination_number", None, r"coordination number $Z$"),
    ]


def _component(da: xr.DataArray, comp: tuple[str, ...] | None) -> xr.DataArray:
    if comp is None:
        return da
    return da.sel(i=comp[0]) if len(comp) == 1 else da.sel(i=comp[0], j=comp[1])


def describe(ds: xr.Dataset) -> str:
    """A title a reader understands: kernel and width, and what was averaged over time."""
    kernel = str(ds.attrs.get("kernel", "")).capitalize()
    w = ds.attrs.get("w")
    n_snap = ds.attrs.get("n_snapshots_used")
    frames = ds.sizes.get("time", 1)
    t = ds["time"].values if "time" in ds.coords else np.array([])
    span = f"t = {t.min():g} to {t.max():g}" if t.size > 1 else (
        f"t = {t[0]:g}" if t.size else "")
    if frames > 1:
        when = f"mean of {frames} frames, {span}"
    else:
        lo = ds.attrs.get("t_first_used", ds.attrs.get("tmin"))  # the times covered
        hi = ds.attrs.get("t_last_used", ds.attrs.get("tmax"))
        window = (f" (t = {float(lo):g} to {float(hi):g})" if lo not in (None, "none")
                  and hi not in (None, "none") else "")
        when = (f"time average of {n_snap} snapshots{window}" if n_snap and int(n_snap) > 1
                else f"one snapshot, {span}")
    return f"{kernel} kernel, w = {w} d; {when}"


def masked(mean: xr.Dataset) -> xr.Dataset:
    """Fields where the bulk density is at least MASK_FRACTION of its peak (NaN elsewhere)."""
    rho = mean.density.sel(species="bulk")
    keep = rho >= MASK_FRACTION * float(rho.max())
    return mean.where(keep)


def plot_fields(ds: xr.Dataset, path: str | os.PathLike) -> Any:
    """Profiles against the one resolved axis (mean over frames), or a density map on two
    axes; written to ``path`` (.png, .pdf or .svg) and returned (the Figure)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granular_cg.io.output import save_figure

    if "w" in ds.dims:  # a width scan: draw the middle width
        ds = ds.isel(w=ds.sizes["w"] // 2)
    if "wt" in ds.dims:
        ds = ds.isel(wt=ds.sizes["wt"] // 2)
    axes = [d for d in AXES if d in ds.dims]
    mean = ds.mean("time") if ds.sizes.get("time", 1) > 1 else ds.isel(time=0)
    if len(axes) == 1:
        fig = _profiles(plt, ds, mean, axes[0])
    elif len(axes) >= 2:
        fig = _map(plt, mean, axes)
    else:
        fig, ax = plt.subplots(figsize=(6, 4))
        rho = ds.density.sel(species="bulk")
        ax.plot(ds.time.values, np.atleast_1d(rho.values), "o-")
        ax.set_xlabel("time $t$ ($\\sqrt{d/g}$)")
        ax.set_ylabel("bulk density" + _units(ds.density))
    run = run_label(ds)
    fig.suptitle(describe(ds) + (f"\n{run}" if run else ""), fontsize=10)
    fig.tight_layout()
    save_figure(fig, path, dpi=150)
    return fig


def _manifest(ds: xr.Dataset) -> dict[str, Any]:
    try:
        out = json.loads(str(ds.attrs.get("manifest", "{}")))
    except json.JSONDecodeError:
        return {}
    return out if isinstance(out, dict) else {}


def run_label(ds: xr.Dataset) -> str:
    """What is known of the run, for a figure's title: 'theta = 26 deg, s = d2/d1 = 1.4,
    tc = 0.02' (the inclination from the file or its manifest, the size ratio of two species
    from their diameters, the collision time from the manifest); '' when nothing is."""
    manifest = _manifest(ds)
    params = manifest.get("parameters") or {}
    parts = []
    theta = ds.attrs.get("theta_deg", manifest.get("theta_deg"))
    if theta is not None:
        parts.append(f"theta = {float(theta):g} deg")
    if "diameter" in ds.coords and ds.sizes.get("species") == 3:
        d = ds["diameter"].values
        if np.all(np.isfinite(d[1:])) and d[1] > 0:
            parts.append(f"s = d2/d1 = {d[2] / d[1]:.3g}")
    if params.get("tc") is not None:
        parts.append(f"tc = {float(params['tc']):g}")
    return ", ".join(parts)


def species_label(ds: xr.Dataset, sp: Any) -> str:
    """'bulk', or 'species 1 (d = 0.833)' with the species' diameter where the file gives
    it (in its own unit: reduced, relative to the mean diameter, or SI)."""
    if str(sp) == "bulk":
        return "bulk"
    if "diameter" not in ds.coords:
        return f"species {sp}"
    d = float(ds["diameter"].sel(species=sp))
    unit = str(ds["diameter"].attrs.get("units", ""))
    unit = "" if unit in ("", "1", "d") else unit  # reduced: relative to the mean diameter
    return f"species {sp} (d = {d:.3g}{' ' + unit if unit else ''})" if np.isfinite(d) else (
        f"species {sp}")


def _profiles(plt: Any, ds: xr.Dataset, mean: xr.Dataset, ax_name: str) -> Any:
    fig, grid = plt.subplots(2, 3, figsize=(11, 7), sharey=True)
    mean = masked(mean)
    filled = np.flatnonzero(np.isfinite(mean.density.sel(species="bulk").values))
    if len(filled):  # draw where there is material (a chute box is much taller)
        lo, hi = max(filled[0] - 2, 0), min(filled[-1] + 3, mean.sizes[ax_name])
        mean = mean.isel({ax_name: slice(lo, hi)})
    coord = mean[ax_name].values
    for ax, (name, comp, label) in zip(grid.flat, panels(ds), strict=True):
        if name not in mean:
            ax.set_visible(False)
            continue
        for sp in mean.species.values:
            da = _component(mean[name].sel(species=sp), comp)
            ax.plot(da.values, coord, label=species_label(ds, sp),
                    lw=2 if sp == "bulk" else 1.2)
        ax.set_xlabel(label + _units(mean[name]))
        ax.grid(alpha=0.3)
    for ax in grid[:, 0]:
        ax.set_ylabel(rf"${ax_name}$" + _units(mean[ax_name]))
    grid.flat[0].legend(fontsize=8)
    return fig


def _map(plt: Any, mean: xr.Dataset, axes: list[str]) -> Any:
    """The bulk density over the first two resolved axes, cropped to where there is
    material (a chute's grid reaches far above the flow) and sized to its aspect."""
    a0, a1 = axes[0], axes[1]
    dens = mean.density.sel(species="bulk")
    dens = _crop(dens.mean([d for d in axes[2:]]) if len(axes) > 2 else dens, (a0, a1))
    x, y = dens[a0].values, dens[a1].values
    aspect = float(np.ptp(y) / np.ptp(x)) if np.ptp(x) > 0 and np.ptp(y) > 0 else 1.0
    fig, ax = plt.subplots(figsize=(8, float(np.clip(6.5 * aspect, 2.2, 8.0)) + 1.2))
    mesh = ax.pcolormesh(x, y, dens.transpose(a1, a0).values, shading="auto")
    fig.colorbar(mesh, ax=ax, label="bulk density" + _units(mean.density),
                 fraction=0.046, pad=0.03)
    ax.set_xlabel(rf"${a0}$" + _units(mean[a0]))
    ax.set_ylabel(rf"${a1}$" + _units(mean[a1]))
    ax.set_aspect("equal")
    return fig


def _crop(dens: xr.DataArray, axes: tuple[str, str], margin: int = 2) -> xr.DataArray:
    """``dens`` on the cells along each axis where some cell holds more than MASK_FRACTION
    of the peak density, with ``margin`` cells beside them."""
    peak = float(dens.max())
    if not peak > 0:
        return dens
    full = dens > MASK_FRACTION * peak
    keep = {}
    for a in axes:
        rows = np.flatnonzero(full.any([d for d in full.dims if d != a]).values)
        if rows.size:
            keep[a] = slice(max(rows[0] - margin, 0), min(rows[-1] + margin + 1,
                                                         dens.sizes[a]))
    return dens.isel(keep)
