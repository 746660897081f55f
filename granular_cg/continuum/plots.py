"""PNG figures of the continuum solutions (matplotlib, written atomically)."""

from __future__ import annotations

import xarray as xr

from granular_cg.io.output import save_figure


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: str) -> None:
    save_figure(fig, path, dpi=120)


def plot_segregation(ds: xr.Dataset, path: str) -> None:
    """phi(x, z) (last frame when unsteady) with the analytic shocks when present; one
    panel per species for an n-species solve."""
    plt = _pyplot()
    if "species" in ds["phi"].dims:
        _plot_species(ds, path, plt)
        return
    phi = ds["phi"].isel(t=-1) if "t" in ds["phi"].dims else ds["phi"]
    fig, ax = plt.subplots(figsize=(7, 3.5))
    m = ax.pcolormesh(ds["x"], ds["z"], phi.transpose("z", "x"), vmin=0, vmax=1,
                      cmap="viridis", shading="auto")
    fig.colorbar(m, ax=ax, label="phi (species 1)")
    for k in ("z_shock1", "z_shock2", "z_shock3"):
        if k in ds:
            ax.plot(ds["x"], ds[k], "w--", lw=1)
    ax.set_xlabel("x")
    ax.set_ylabel("z")
    title = "segregation"
    if "t" in ds["phi"].dims:
        title += f", t = {float(ds['t'][-1]):.3g}"
    ax.set_title(title)
    _save(fig, path)
    plt.close(fig)


def _plot_species(ds: xr.Dataset, path: str, plt) -> None:
    """phi^nu(x, z) of every species, stacked."""
    n = ds.sizes["species"]
    fig, axes = plt.subplots(n, 1, figsize=(7, 1.9 * n + 0.6), sharex=True, squeeze=False)
    for ax, k in zip(axes[:, 0], range(n), strict=True):
        m = ax.pcolormesh(ds["x"], ds["z"], ds["phi"].isel(species=k).transpose("z", "x"),
                          vmin=0, vmax=1, cmap="viridis", shading="auto")
        fig.colorbar(m, ax=ax, label=f"phi^{k + 1}")
        ax.set_ylabel("z")
        ax.set_title(f"species {k + 1}: size {float(ds['size'][k]):g}, density "
                     f"{float(ds['density'][k]):g}, inflow {float(ds['inflow_fraction'][k]):g}",
                     fontsize=8)
    axes[-1, 0].set_xlabel("x")
    _save(fig, path)
    plt.close(fig)


def plot_shallow(ds: xr.Dataset, path: str) -> None:
    """h(x) and F(x) (last frame when unsteady), with the steady profile when present; an
    unsteady solve adds x-t maps of h and F (every frame)."""
    plt = _pyplot()
    unsteady = "t" in ds["h"].dims and ds.sizes.get("t", 1) > 1
    fig, axes = plt.subplots(2, 2 if unsteady else 1, figsize=(11 if unsteady else 7, 5),
                             squeeze=False)
    a1, a2 = axes[0, 0], axes[1, 0]
    h = ds["h"].isel(t=-1) if "t" in ds["h"].dims else ds["h"]
    F = ds["froude"].isel(t=-1) if "t" in ds["froude"].dims else ds["froude"]
    last = f" at t = {float(ds['t'][-1]):.4g}" if "t" in ds["h"].dims else ""
    a1.plot(ds["x"], h, "C0-", label="h" + last)
    a2.plot(ds["x"], F, "C0-", label="F" + last)
    if "h_steady" in ds:
        a1.plot(ds["x"], ds["h_steady"], "k--", lw=1, label="steady ODE")
        a2.plot(ds["x"], ds["froude_steady"], "k--", lw=1, label="steady ODE")
    a2.axhline(1.0, color="0.6", lw=0.8)
    for a in (a1, a2):
        a.axvspan(float(ds.attrs["x_m"]), float(ds.attrs["x_end"]), color="0.92")
        a.legend(fontsize=8)
    a1.set_ylabel(r"depth $h$ ($d$)")
    a2.set_ylabel(r"Froude number $F$")
    a2.set_xlabel(r"$x$ ($d$)")
    fig.suptitle(_shallow_title(ds), fontsize=9)
    if unsteady:
        for ax, name, label in ((axes[0, 1], "h", r"$h$ ($d$)"),
                                (axes[1, 1], "froude", r"$F$")):
            mesh = ax.pcolormesh(ds["x"], ds["t"], ds[name].transpose("t", "x"),
                                 shading="auto", cmap="viridis")
            fig.colorbar(mesh, ax=ax, label=label)
            ax.set_ylabel(r"time $t$ ($\sqrt{d/g}$)")
        axes[1, 1].set_xlabel(r"$x$ ($d$)")
        axes[0, 1].set_title("x-t: every frame", fontsize=9)
    _save(fig, path)
    plt.close(fig)


def _shallow_title(ds: xr.Dataset) -> str:
    """The inflow and the state shown: a steady solve's regime, an unsteady one's state
    reached at its last frame (the steady ODE's regime beside it)."""
    a = ds.attrs
    head = (f"theta = {a.get('theta_deg', '?')} deg, F0 = {a.get('froude_inflow', '?')}, "
            f"Bc = {a.get('bc', '?')}")
    if "state_reached" in a:
        import textwrap

        t = float(ds["t"][-1]) if "t" in ds.coords else float("nan")
        text = (f"{head}; at t = {t:.4g}: {a['state_reached']} (steady ODE: "
                f"{a.get('steady_regime', '-')})")
        return "\n".join(textwrap.wrap(text, 110))
    return f"{head}; {a.get('regime', '')}"


def plot_shallow2d(ds: xr.Dataset, path: str) -> None:
    """h and F over the channel (x, y), and the width-averaged depth against the 1D profile."""
    import numpy as np

    plt = _pyplot()
    fig = plt.figure(figsize=(8, 7.5))
    grid = fig.add_gridspec(3, 2, width_ratios=[40, 1], hspace=0.3)
    x = ds["x"].values
    dx = float(x[1] - x[0])
    xf = np.concatenate([x - 0.5 * dx, [x[-1] + 0.5 * dx]])
    Wf = np.interp(xf, x, ds["W"].values)
    eta = np.linspace(-1.0, 1.0, ds.sizes["eta"] + 1)
    X = np.broadcast_to(xf[:, None], (len(xf), len(eta)))
    Y = 0.5 * Wf[:, None] * eta[None, :]
    axes = [fig.add_subplot(grid[k, 0]) for k in range(3)]
    for k, (name, label) in enumerate((("h", r"depth $h$ ($d$)"),
                                       ("froude", r"Froude number $F$"))):
        ax = axes[k]
        mesh = ax.pcolormesh(X, Y, ds[name].values, shading="flat", cmap="viridis")
        fig.colorbar(mesh, cax=fig.add_subplot(grid[k, 1]), label=label)
        ax.plot(xf, 0.5 * Wf, "k-", lw=0.8)
        ax.plot(xf, -0.5 * Wf, "k-", lw=0.8)
        ax.set_ylabel(r"$y$ ($d$)")
        ax.set_xlim(xf[0], xf[-1])
    a = axes[2]
    a.plot(x, ds["h_width_averaged"], "C0-", label="2D, width-averaged")
    a.plot(x, ds["h_steady_1d"], "k--", lw=1, label="1D steady (Eq. 2.11)")
    a.axvspan(float(ds.attrs["x_m"]), float(ds.attrs["x_end"]), color="0.92")
    a.set_xlim(xf[0], xf[-1])
    a.set_xlabel(r"$x$ ($d$)")
    a.set_ylabel(r"$\bar h$ ($d$)")
    a.legend(fontsize=8)
    axes[0].set_title(f"F0 = {ds.attrs.get('froude_inflow')}, Bc = {ds.attrs.get('bc')}; "
                      f"1D regime: {ds.attrs.get('steady_regime_1d')}", fontsize=9)
    _save(fig, path)
    plt.close(fig)


__all__ = ["plot_segregation", "plot_shallow", "plot_shallow2d"]
