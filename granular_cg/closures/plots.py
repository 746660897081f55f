"""Figures of the closure fits (matplotlib, written atomically; format from the suffix)."""

from __future__ import annotations

import os
from typing import Any

import numpy as np
import xarray as xr

from granular_cg.closures.friction_fit import FlowPoint, HStopPoint, h_stop_model
from granular_cg.continuum.friction import FrictionLaw
from granular_cg.io.output import save_figure


def _figure(ncols: int, width: float = 4.2) -> tuple[Any, Any]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, ncols, figsize=(width * ncols, 3.8), squeeze=False)
    return fig, axes[0]


def _save(fig: Any, path: str | os.PathLike) -> None:

    fig.tight_layout()
    save_figure(fig, path, dpi=130)


def plot_friction(law: FrictionLaw, flow: list[FlowPoint], hstop: list[HStopPoint],
                  path: str | os.PathLike) -> None:
    """F against h/h_stop(theta) with the line F = beta h/h_stop - gamma, and h_stop(theta)."""
    fig, (ax1, ax2) = _figure(2)
    p = dict(delta1=law.delta1, delta2=law.delta2, A=law.A, d=law.d)
    th = np.array([q.theta_deg for q in flow])
    x = np.array([q.h for q in flow]) / h_stop_model(th, **p)
    sc = ax1.scatter(x, [q.F for q in flow], c=th, cmap="viridis", label="runs")
    xs = np.linspace(0, max(float(x.max()), 1.0) * 1.05, 50)
    ax1.plot(xs, law.beta * xs - law.gamma, "k-",
             label=rf"$\beta={law.beta:.3g}$, $\gamma={law.gamma:.3g}$")
    ax1.set_xlabel(r"$h/h_{stop}(\theta)$")
    ax1.set_ylabel(r"$F = \bar u/\sqrt{g h\cos\theta}$")
    ax1.legend(fontsize=8)
    fig.colorbar(sc, ax=ax1, label=r"$\theta$ (deg)")
    t = np.linspace(law.delta1 + 0.05 * (law.delta2 - law.delta1), law.delta2, 100)
    ax2.plot(t, h_stop_model(t, **p) / law.d, "k-",
             label=rf"$\delta_1={law.delta1:.3g}^\circ$, $\delta_2={law.delta2:.3g}^\circ$, "
                   rf"$A={law.A:.3g}$")
    if hstop:
        ax2.plot([q.theta_deg for q in hstop], [q.h_stop / law.d for q in hstop], "o",
                 label=r"$h_{stop}$ data")
    ax2.plot(th, [q.h / law.d for q in flow], "x", color="0.5", label="flowing runs")
    ax2.set_xlabel(r"$\theta$ (deg)")
    ax2.set_ylabel(r"$h/d$")
    ax2.set_ylim(0, None)
    ax2.legend(fontsize=8)
    _save(fig, path)


def plot_segregation(fractions: dict[str, xr.Dataset], B: dict[str, dict[str, float]],
                     com: xr.Dataset | None, path: str | os.PathLike, *,
                     fields: xr.Dataset | None = None,
                     window: tuple[float | None, float | None] = (None, None)) -> Any:
    """Stress fractions against phi for each stress part with the fitted closure of
    Eq. 5.12 (f = phi (1 + B (1 - phi))), and the centre-of-mass time series when given,
    its averaging ``window`` shaded; ``fields`` (the profile) gives the species' diameters
    for the legends and the run's inclination, size ratio and tc for the title."""
    from granular_cg.cg.plot import run_label, species_label

    parts = list(fractions)
    fig, axes = _figure(len(parts) + (com is not None))
    name = (lambda s: species_label(fields, s)) if fields is not None else (
        lambda s: f"species {s}")
    ps = np.linspace(0, 1, 101)
    for ax, part in zip(axes, parts, strict=False):
        fr = fractions[part]
        used = fr["used"].values
        for k, lab in enumerate(fr["species"].values):
            lab = str(lab)
            color = f"C{k}"
            ax.plot(fr["phi"].sel(species=lab).values[used],
                    fr["fraction"].sel(species=lab).values[used], ".", color=color,
                    label=name(lab))
            b = B[part][lab]
            ax.plot(ps, ps * (1 + b * (1 - ps)), "-", color=color, label=f"B={b:.3g}")
        ax.plot(ps, ps, ":", color="0.6")
        ax.set_xlabel(r"$\phi^\nu$")
        ax.set_ylabel(rf"$\sigma^{{\nu}}_{{zz}}/\sigma_{{zz}}$ ({part})")
        ax.legend(fontsize=8)
    if com is not None:
        _com_panel(axes[-1], com, name, window)
    run = run_label(fields) if fields is not None else ""
    if run:
        fig.suptitle(run, fontsize=9)
    _save(fig, path)
    return fig


def _com_panel(ax: Any, com: xr.Dataset, name: Any,
               window: tuple[float | None, float | None]) -> None:
    """The centres of mass against time (from the base, in d), the window shaded."""
    t = com["time"].values
    for lab in com["species"].values:
        ax.plot(t, com["com"].sel(species=lab).values, lw=2 if str(lab) == "bulk" else 1.2,
                label=name(str(lab)))
    lo = t.min() if window[0] is None else window[0]
    hi = t.max() if window[1] is None else window[1]
    ax.axvspan(lo, hi, color="0.9", zorder=0, label=f"averaged: t = {lo:g} to {hi:g}")
    ax.set_xlabel(r"time $t$ ($\sqrt{d/g}$)")
    ax.set_ylabel(r"vertical centre of mass ($d$, from the base)")
    ax.legend(fontsize=8)


def plot_map(ds: xr.Dataset, path: str | os.PathLike) -> None:
    """D_com over (s, r) with the fitted no-segregation line s^a = r."""
    fig, (ax,) = _figure(1, width=5.0)
    lim = float(np.nanmax(np.abs(ds["D_com"].values))) or 1.0
    sc = ax.scatter(ds["s"], ds["r"], c=ds["D_com"], cmap="coolwarm", vmin=-lim, vmax=lim,
                    s=60, edgecolors="k")
    fig.colorbar(sc, ax=ax, label=r"$D_{com}$")
    if "a" in ds.attrs:
        s = np.linspace(float(ds["s"].min()), float(ds["s"].max()), 100)
        ax.plot(s, s ** float(ds.attrs["a"]), "k-", label=rf"$s^a=r$, $a={ds.attrs['a']:.3g}$")
        ax.legend(fontsize=8)
    r = ds["r"].values
    ax.set_ylim(0.9 * float(r.min()), 1.1 * float(r.max()))
    ax.set_xlabel("size ratio s")
    ax.set_ylabel("density ratio r")
    _save(fig, path)

