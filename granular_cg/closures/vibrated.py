"""Measures of a vibrated bed (thesis Sec. 6.3.1, Figs. 6.3-6.6): packing-density profiles
per species, the rise of the centres of mass above their rest values, and the segregation
intensity.

Segregation intensity, as the thesis uses it (0 for a perfectly mixed bed, 0.5 for a fully
separated one of equal volumes): the solid-volume-weighted root-mean-square deviation of
species 1's local volume concentration c = phi^1/phi from its mean over the bed,

    I_s = sqrt( sum_k phi_k (c_k - c_mean)^2 / sum_k phi_k ),  c_mean = sum phi^1 / sum phi,

over the cells k of a depth profile (a 50:50 bed split into two pure layers gives 0.5).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import xarray as xr

from granular_cg.errors import InputError


def segregation_intensity(profile: xr.Dataset, species: str = "1") -> float:
    """I_s of a depth profile (one frame) from the volume fractions of the bulk and of
    ``species``."""
    phi = profile["volume_fraction"].sel(species="bulk").values
    phi1 = profile["volume_fraction"].sel(species=species).values
    ok = np.isfinite(phi) & np.isfinite(phi1) & (phi > 0)
    if not ok.any():
        raise InputError("no cell holds material: the segregation intensity is undefined")
    w, c = phi[ok], phi1[ok] / phi[ok]
    mean = float(phi1[ok].sum() / w.sum())
    return float(math.sqrt(np.sum(w * (c - mean) ** 2) / w.sum()))


def com_rise(series: xr.Dataset) -> xr.DataArray:
    """Centre of mass of each species and the bulk above its value in the first snapshot.
    The thesis measures the rise above the bed at rest (Sec. 6.3.1); run-vibrated settles
    the bed on the still base before the drive starts, so its first snapshot is that rest
    state (the manifest's ``bed_settle``). Other dumps need a first snapshot at rest."""
    com = series["com"]
    return com - com.isel(time=0)


def vibrated_report(fields: xr.Dataset, series: xr.Dataset | None = None) -> dict[str, Any]:
    """I_s per frame (phase bin or time), the bed's mean packing density, and with the
    centre-of-mass series the change of every species' centre of mass since the first
    snapshot (mean over the series' second half)."""
    if "z" not in fields.dims:
        raise InputError("expected a depth profile (stattype Z)", path=fields.attrs.get("source"))
    frames = fields.sizes.get("time", 1)
    prof = [fields.isel(time=k) if "time" in fields.dims else fields for k in range(frames)]
    labels = [str(s) for s in fields["species"].values if str(s) != "bulk"]
    out: dict[str, Any] = {
        "segregation_intensity": [segregation_intensity(p, labels[0]) for p in prof],
        "frame_times": [float(t) for t in fields["time"].values] if "time" in fields.dims
        else [0.0],
        "definition": "I_s = sqrt(sum phi (c - c_mean)^2 / sum phi), c = phi^1/phi (0 mixed, "
                      "0.5 fully separated for equal volumes)",
        "phase_resolved": "phase_period" in fields.attrs,
    }
    if series is not None:
        rise = com_rise(series)
        half = rise.isel(time=slice(rise.sizes["time"] // 2, None)).mean("time")
        out["com_above_first"] = {str(s): float(half.sel(species=s)) for s in rise.species.values}
    return out


def plot_vibrated(fields: xr.Dataset, report: dict[str, Any], series: xr.Dataset | None,
                  path: str) -> Any:
    """Packing density per species against height (Fig. 6.3), I_s per frame (Fig. 6.6 for
    one bed) and the centres of mass against time (Figs. 6.4-6.5)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granular_cg.io.output import save_figure

    n = 3 if series is not None else 2
    fig, axes = plt.subplots(1, n, figsize=(4 * n, 3.6), squeeze=False)
    ax = axes[0, 0]
    mean = fields.mean("time") if "time" in fields.dims else fields
    for sp in mean.species.values:
        ax.plot(mean.volume_fraction.sel(species=sp), mean.z, lw=2 if str(sp) == "bulk" else 1,
                label="bulk" if str(sp) == "bulk" else f"species {sp}")
    ax.set_xlabel(r"packing density $\phi$")
    ax.set_ylabel(r"height $z$ ($d$)")
    ax.legend(fontsize=8)
    ax = axes[0, 1]
    ax.plot(report["frame_times"], report["segregation_intensity"], "ko-", ms=3)
    ax.set_xlabel("phase time in a period" if report["phase_resolved"] else r"time $t$")
    ax.set_ylabel(r"segregation intensity $I_s$")
    ax.set_ylim(0, 0.5)
    if series is not None:
        ax = axes[0, 2]
        rise = com_rise(series)
        for sp in rise.species.values:
            ax.plot(rise.time, rise.sel(species=sp), lw=2 if str(sp) == "bulk" else 1,
                    label=str(sp))
        ax.set_xlabel(r"time $t$ ($\sqrt{d/g}$)")
        ax.set_ylabel(r"centre of mass above rest ($d$)")
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=150)
    return fig
