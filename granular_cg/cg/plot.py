"""Quick-look plots of coarse-grained fields (``granflow coarse-grain --plot``)."""

from __future__ import annotations

import os

import numpy as np
import xarray as xr

PANELS = (
    ("volume_fraction", None, "volume fraction"),
    ("velocity", ("x",), "u_x"),
    ("stress", ("z", "z"), "sigma_zz (compression +)"),
    ("stress", ("x", "z"), "sigma_xz"),
    ("granular_temperature", None, "granular temperature"),
    ("coordination_number", None, "coordination number"),
)


def _component(da: xr.DataArray, comp: tuple[str, ...] | None) -> xr.DataArray:
    if comp is None:
        return da
    return da.sel(i=comp[0]) if len(comp) == 1 else da.sel(i=comp[0], j=comp[1])


def plot_fields(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """Profiles against the one resolved axis (mean over frames), or density maps in 2D."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granular_cg.io.output import save_figure

    if "w" in ds.dims:  # a width scan: draw the middle width
        ds = ds.isel(w=ds.sizes["w"] // 2)
    axes = [d for d in ("x", "y", "z") if d in ds.dims]
    mean = ds.mean("time") if ds.sizes.get("time", 1) > 1 else ds.isel(time=0)
    title = (f"{ds.attrs.get('kernel')} w={ds.attrs.get('w')}, stattype "
             f"{ds.attrs.get('stattype')}, {ds.sizes.get('time', 1)} frame(s)")
    if len(axes) == 1:
        fig, grid = plt.subplots(2, 3, figsize=(12, 7), sharey=True)
        ax_name = axes[0]
        filled = np.flatnonzero(mean.density.sel(species="bulk").values
                                > 1e-3 * float(mean.density.sel(species="bulk").max()))
        if len(filled):  # draw where there is material (a chute box is much taller)
            lo, hi = max(filled[0] - 2, 0), min(filled[-1] + 3, mean.sizes[ax_name])
            mean = mean.isel({ax_name: slice(lo, hi)})
        coord = mean[ax_name].values
        for ax, (name, comp, label) in zip(grid.flat, PANELS, strict=True):
            for sp in mean.species.values:
                da = _component(mean[name].sel(species=sp), comp)
                ax.plot(da.values, coord, label=str(sp), lw=2 if sp == "bulk" else 1)
            ax.set_xlabel(label)
            ax.grid(alpha=0.3)
        for ax in grid[:, 0]:
            ax.set_ylabel(ax_name)
        grid.flat[0].legend(title="species")
    elif len(axes) >= 2:
        a0, a1 = axes[0], axes[1]
        dens = mean.density.sel(species="bulk")
        dens = dens.mean([d for d in axes[2:]]) if len(axes) > 2 else dens
        fig, ax = plt.subplots(figsize=(8, 5))
        mesh = ax.pcolormesh(dens[a0].values, dens[a1].values, dens.transpose(a1, a0).values,
                             shading="auto")
        fig.colorbar(mesh, ax=ax, label="bulk density")
        ax.set_xlabel(a0)
        ax.set_ylabel(a1)
    else:
        fig, ax = plt.subplots(figsize=(6, 4))
        rho = ds.density.sel(species="bulk")
        ax.plot(ds.time.values, np.atleast_1d(rho.values), "o-")
        ax.set_xlabel("time")
        ax.set_ylabel("mean bulk density")
    fig.suptitle(title)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
