"""The side-walled chutes of Sec. 6.3.2 in the validation report.

The thesis's 20 x 10 box with walls at y = 0 and 10, flat (a frictional plane) or rough
(frozen base particles turned upright), at one inclination (``walls: true`` runs of
workflows/thesis). Per run the workflow keeps::

    manifests/<run>.json    the run is done
    steady/<run>.nc         its steady depth profile over the channel (--y 0 W)
    walls/<run>.json        analyze walls: base and walls against the weight, mu_b, mu_w
    walls/<run>_yz.nc       its cross-slope profile (stattype YZ)

What is measured (granular_cg.closures.side_walls): the walls' share of the downslope
weight, the momentum balance that the base and the walls close, the effective basal friction
mu_b = -F_base,x/F_base,z against tan(theta) (a periodic chute's) and against the periodic
friction law mu(h, F) (Eq. 2.7, validation/data/friction/law.json) at the walled flow's
width-averaged h and F, and Jop, Forterre & Pouliquen's (2005) tan(theta) = mu_b (1 + h/W).
The thesis prints no number for walled chutes (its Sec. 6.3.2 reviews Hanes & Walton's
experiments): every entry has no thesis value. Uncertainties: the standard error over
blocks of the steady window (``analyze walls --blocks``).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign, Run
from granular_cg.validation.results import Entry, verdict

COMMAND = ("granflow analyze walls validation/raw/runs/{run} --profile "
           "validation/data/steady/{run}.nc --tmin {tmin} --tmax {tmax}")
JOP = "Jop, Forterre & Pouliquen 2005, J. Fluid Mech. 541, 167"


def walled_runs(c: Campaign) -> list[tuple[Run, dict[str, Any]]]:
    """The done walled runs with their analyze-walls reports, flat before rough."""
    out = []
    for run in c.runs.values():
        path = run.path("walls", ".json")
        if run.walled and path.is_file():
            out.append((run, json.loads(path.read_text())))
    return sorted(out, key=lambda rr: (rr[1]["kind"] != "flat", rr[0].name))


def periodic_law(c: Campaign) -> Any:
    """The campaign's periodic friction law (Eq. 2.5-2.7), or None before it is fitted."""
    path = c.data / "friction" / "law.json"
    if not path.is_file():
        return None
    from granular_cg.continuum.friction import FrictionLaw

    return FrictionLaw.from_dict(json.loads(path.read_text()), source=str(path))


def _t(t: float | None) -> str:
    return "end" if t is None else f"{t:g}"


def _command(run: Run, rep: dict[str, Any]) -> str:
    tmin, tmax = rep["window"]
    return COMMAND.format(run=run.name, tmin=_t(tmin), tmax=_t(tmax))


def run_entries(c: Campaign, run: Run, rep: dict[str, Any]) -> dict[str, Entry]:
    """The entries of one walled run (module docstring)."""
    k, u = rep["kind"], rep.get("uncertainty", {})
    flow = rep.get("flow") or {}
    h, F = flow.get("h", math.nan), flow.get("F", math.nan)
    where = (f"run {run.name} ({k} walls at y = 0 and {rep['width']:g}, theta = "
             f"{rep['theta_deg']:g}, h = {h:.3g}, u = {flow.get('u', math.nan):.3g}, F = "
             f"{F:.3g}; {rep['forces']['snapshots']} snapshots of t = {_t(rep['window'][0])}-"
             f"{_t(rep['window'][1])}, validation/data/walls/{run.name}.json)")
    cmd = _command(run, rep)

    def entry(quantity: str, value: float, unc: float | None, units: str, note: str,
              reference: str | None) -> Entry:
        return Entry(quantity, None, float(value), unc, units, run.tc, note, reference, cmd)

    out = {f"walls_{k}_share_downslope": entry(
        f"share of the downslope weight the {k} side walls hold",
        100 * rep["walls_share_downslope"], 100 * u.get("walls_share_downslope", math.nan), "%",
        f"{where}; the walls' friction mu_w = {rep['mu_walls']:.3f}, their earth-pressure "
        f"ratio K_y = {rep.get('K_walls', math.nan):.3f}; their vertical force "
        f"{100 * rep['walls_share_normal']:+.1f} % of the normal weight", None),
        f"walls_{k}_momentum_balance": entry(
        "downslope momentum balance (m g sin theta + F_base,x + F_walls,x)/(m g sin theta)",
        100 * rep["balance_downslope"], 100 * u.get("balance_downslope", math.nan), "%",
        where, "0 in a steady flow")}
    tan = rep["tan_theta"]
    law = periodic_law(c)
    mu_law = float(law.mu(h, F)) if law is not None else math.nan
    out[f"walls_{k}_mu_base"] = entry(
        "effective basal friction of the walled chute, -F_base,x/F_base,z", rep["mu_base"],
        u.get("mu_base"), "1",
        f"{where}; the base holds {100 * (1 - rep['walls_share_downslope']):.1f} % of the "
        f"downslope weight and {100 * rep['forces']['base'][2] / -rep['forces']['weight'][2]:.1f}"
        f" % of the normal weight; {_corners(rep)}",
        f"tan theta = {tan:.4f} on a periodic chute (Eq. 2.4)")
    if math.isfinite(mu_law):
        centre = centre_froude(run, rep)
        at_centre = (f"; at the channel's centre (|y - W/2| < 1, F = {centre:.3g}) the "
                     f"periodic law gives {float(law.mu(h, centre)):.4f}"
                     if centre is not None else "")
        gap = rep["mu_base"] - mu_law
        unc = u.get("mu_base")
        near = verdict(0.0, gap, unc) == "agrees"
        out[f"walls_{k}_mu_base_vs_periodic_law"] = entry(
            "effective basal friction less the periodic law's mu(h, F) (Eq. 2.7) at the "
            "walled flow's width-averaged h and F", gap, unc, "1",
            f"{where}; the periodic law gives mu = {mu_law:.4f}: the walled base's friction is "
            f"{'within' if near else 'outside'} two uncertainties of it (h and F averaged "
            f"over the width: the flow is slower at the walls){at_centre}",
            "0 if the base's friction follows the periodic law")
    if "jop_tan_theta" in rep:
        unc = u.get("jop_tan_theta")
        near = verdict(tan, rep["jop_tan_theta"], unc) == "agrees"
        out[f"walls_{k}_jop"] = entry(
            "tan theta by Jop et al.'s model mu_b (1 + h/W) (walls as rough as the base, "
            "K_y = 1)", rep["jop_tan_theta"], unc, "1",
            f"{where}; {'within' if near else 'outside'} two uncertainties of tan theta; "
            f"measured mu_w K_y = {rep['mu_walls'] * rep['K_walls']:.3f} against mu_b = "
            f"{rep['mu_base']:.3f}", f"tan theta = {tan:.4f} ({JOP})")
    return out


def _corners(rep: dict[str, Any]) -> str:
    """The corner grains' part (grains touching a wall and the base, module docstring of
    granular_cg.closures.side_walls): mu_b without their base contacts."""
    f = rep["forces"]
    b, bc = np.asarray(f["base"], float), np.asarray(f["base_on_corner_grains"], float)
    w = -float(f["weight"][2])
    return (f"{f['corner_grains']:.1f} grains touch a wall and the base, the walls push them "
            f"with {100 * f['walls_on_corner_grains'][2] / w:+.1f} % of the normal weight and the "
            f"base holds them with {100 * bc[2] / w:.1f} %; without their base contacts mu_b = "
            f"{-(b[0] - bc[0]) / (b[2] - bc[2]):.4f}")


def entries(c: Campaign) -> dict[str, Entry]:
    """Every walled run's entries."""
    out: dict[str, Entry] = {}
    for run, rep in walled_runs(c):
        out.update(run_entries(c, run, rep))
    return out


def cross_slope_velocity(run: Run) -> tuple[np.ndarray, np.ndarray] | None:
    """y and the depth-averaged (mass-weighted) downslope velocity of a walled run's YZ
    profile."""
    path = run.path("walls", "_yz.nc")
    if not path.is_file():
        return None
    import xarray as xr

    with xr.open_dataset(path) as ds:
        if "time" in ds.dims:
            ds = ds.isel(time=0)
        rho = ds["density"].sel(species="bulk").transpose("y", "z").values
        ux = ds["velocity"].sel(species="bulk", i="x").transpose("y", "z").values
        y = ds["y"].values
    ux = np.where(np.isfinite(ux), ux, 0.0)
    mass = rho.sum(axis=1)
    return y, np.where(mass > 0, (rho * ux).sum(axis=1) / np.where(mass > 0, mass, 1), np.nan)


def centre_froude(run: Run, rep: dict[str, Any]) -> float | None:
    """The Froude number of the channel's centre (|y - W/2| < 1 d): its depth-averaged
    velocity from the YZ profile over sqrt(g cos(theta) h) with the width-averaged h."""
    prof = cross_slope_velocity(run)
    flow = rep.get("flow") or {}
    if prof is None or not flow.get("h") or not flow.get("u") or not flow.get("F"):
        return None
    y, u = prof
    mid = np.abs(y - 0.5 * rep["width"]) < 1.0
    return float(np.nanmean(u[mid]) / flow["u"] * flow["F"]) if mid.any() else None


def figure(c: Campaign, path: Path) -> bool:
    """(a) the depth-averaged velocity across the channel; (b) the basal friction against
    tan(theta), the periodic law at the flow's (h, F) and Jop et al.'s model."""
    runs = walled_runs(c)
    if not runs:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granular_cg.io.output import save_figure

    plt.rcParams.update({"font.size": 9, "axes.titlesize": 9, "legend.fontsize": 7})
    fig, (a, b) = plt.subplots(1, 2, figsize=(7.2, 3.0))
    law = periodic_law(c)
    for j, (run, rep) in enumerate(runs):
        color = f"C{j}"
        prof = cross_slope_velocity(run)
        if prof is not None:
            a.plot(prof[0], prof[1], color=color, label=f"{rep['kind']} walls")
        flow = rep.get("flow") or {}
        unc = rep.get("uncertainty", {})
        x = np.array([0, 1, 2]) + 0.35 * (j - 0.5 * (len(runs) - 1))
        mu_law = float(law.mu(flow["h"], flow["F"])) if law is not None and flow else np.nan
        vals = [rep["mu_base"], mu_law, rep.get("jop_tan_theta", np.nan)]
        errs = [2 * unc.get("mu_base", 0.0), 0.0, 2 * unc.get("jop_tan_theta", 0.0)]
        b.bar(x, vals, width=0.33, yerr=errs, color=color, capsize=2,
              label=f"{rep['kind']} walls")
    tan = runs[0][1]["tan_theta"]
    b.axhline(tan, color="k", lw=0.8, ls="--", label=r"$\tan\theta$")
    b.set_xticks([0, 1, 2], [r"$\mu_b$ measured", r"periodic $\mu(h, F)$",
                             r"$\mu_b(1 + h/W)$"])
    b.set_ylabel("friction coefficient")
    b.set_title(rf"(b) basal friction, $\theta = {runs[0][1]['theta_deg']:g}^\circ$ "
                "(bars: 2 s.e.)")
    b.legend(loc="upper left")
    a.set_xlabel(r"$y/d$ across the channel")
    a.set_ylabel(r"depth-averaged $u_x/\sqrt{gd}$")
    a.set_title(f"(a) walls at y = 0 and {runs[0][1]['width']:g}")
    a.set_ylim(bottom=0)
    a.legend()
    fig.tight_layout()
    save_figure(fig, path, dpi=150)
    plt.close(fig)
    return True
