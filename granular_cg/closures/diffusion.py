"""Self-diffusivity normal to the base, per species and height, from particle trajectories.

The segregation models with diffusion (Gray & Chugunov 2006, J. Fluid Mech. 569:365; Fan et
al. 2014, J. Fluid Mech. 741:252) need the diffusivity D(z) normal to the base, which DEM
gives from the mean squared displacement: for a lag tau,

    var_tau(z) = < (dz - <dz>)^2 >,   dz = z(t + tau) - z(t),

over the particles of a species starting at height z (a bin of the starting height), the mean
drift <dz> of that bin removed (segregation and settling move whole bins). In the diffusive
regime var_tau = 2 D tau: D is the slope of var against tau through the origin over the lags
used, and the regime is checked by comparing the shortest lag's D with the longest's (their
ratio is reported; within ``LINEAR_TOLERANCE`` the regime is called linear). z is not periodic,
so raw positions serve. Beside D the local shear rate du/dz of the steady fields gives the
scaled diffusivity D / (gamma_dot d^2) (Utter & Behringer 2004; Fan et al. 2014 find it about
constant, 0.04 to 0.1).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from granular_cg.errors import InputError

#: the shortest lag's D within this fraction of the longest's: the regime is diffusive
LINEAR_TOLERANCE = 0.25


@dataclass
class Trajectories:
    """Heights z[k, t] of the particles ``ids`` (sorted) of one species at ``times``."""

    times: np.ndarray
    ids: np.ndarray
    z: np.ndarray


def collect(snapshots: Iterable[Any], species_of: Any, axis: int = 2) -> dict[str, Trajectories]:
    """Per species label, the heights of the particles present in every snapshot.

    ``species_of(snapshot)`` gives each particle's species label, or "" for boundary
    particles (left out). Memory: one float per particle and snapshot.
    """
    rows: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    times: list[float] = []
    for snap in snapshots:
        labels = np.asarray(species_of(snap))
        times.append(float(snap.time))
        for label in {str(s) for s in np.unique(labels) if s}:
            pick = labels == label
            order = np.argsort(snap.ids[pick])
            rows.setdefault(label, []).append((snap.ids[pick][order],
                                               snap.x[pick, axis][order]))
    if len(times) < 3:
        raise InputError(f"{len(times)} snapshots: mean squared displacements need at least 3")
    out = {}
    for label, series in rows.items():
        if len(series) != len(times):
            continue  # a species absent from some snapshots
        common = series[0][0]
        for ids, _ in series[1:]:
            common = np.intersect1d(common, ids)
        z = np.stack([zs[np.searchsorted(ids, common)] for ids, zs in series], axis=1)
        out[label] = Trajectories(np.asarray(times), common, z)
    return out


def diffusivity(traj: Trajectories, edges: np.ndarray, lags: Sequence[int]
                ) -> dict[str, np.ndarray]:
    """D(z) per height bin (``edges``) from the variance of the displacements over ``lags``
    (in snapshots) with each bin's mean drift removed (module docstring)."""
    dt = float(np.median(np.diff(traj.times)))
    if not np.allclose(np.diff(traj.times), dt, rtol=1e-6):
        raise InputError("the snapshots are not evenly spaced in time: lags need a constant "
                         "interval")
    nb, nl = len(edges) - 1, len(lags)
    var = np.full((nl, nb), np.nan)
    count = np.zeros((nl, nb), dtype=np.int64)
    for k, lag in enumerate(lags):
        start, dz = traj.z[:, :-lag], traj.z[:, lag:] - traj.z[:, :-lag]
        bins = np.digitize(start.ravel(), edges) - 1
        ok = (bins >= 0) & (bins < nb)
        b, d = bins[ok], dz.ravel()[ok]
        n = np.bincount(b, minlength=nb)
        s1 = np.bincount(b, d, minlength=nb)
        s2 = np.bincount(b, d * d, minlength=nb)
        with np.errstate(invalid="ignore", divide="ignore"):
            var[k] = np.where(n > 1, (s2 - s1 * s1 / np.maximum(n, 1)) / np.maximum(n - 1, 1),
                              np.nan)
        count[k] = n
    tau = np.asarray(lags, dtype=float) * dt
    D = np.nansum(var * tau[:, None], axis=0) / (2 * np.sum(tau ** 2))  # slope through 0
    D[np.all(~np.isfinite(var), axis=0)] = np.nan
    short, long = var[0] / (2 * tau[0]), var[-1] / (2 * tau[-1])
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = short / long
    return {"z": 0.5 * (edges[1:] + edges[:-1]), "D": D, "D_shortest_lag": short,
            "D_longest_lag": long, "lag_ratio": ratio, "count": count[0], "tau": tau}


def scaled(d_of_z: dict[str, np.ndarray], z: np.ndarray, shear: np.ndarray,
           diameter: float) -> np.ndarray:
    """D / (gamma_dot d^2) at the bins' heights (the shear rate interpolated there)."""
    rate = np.interp(d_of_z["z"], z, shear)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(rate > 0, d_of_z["D"] / (rate * diameter ** 2), np.nan)


def summary(result: dict[str, np.ndarray], ratio: np.ndarray | None = None) -> dict[str, Any]:
    """The bins whose regime is linear, and the mean scaled diffusivity over them."""
    linear = np.abs(result["lag_ratio"] - 1.0) <= LINEAR_TOLERANCE
    out: dict[str, Any] = {"linear_bins": int(np.sum(linear)),
                           "bins": int(np.sum(np.isfinite(result["D"])))}
    if ratio is not None:
        good = linear & np.isfinite(ratio)
        vals = ratio[good]
        out["D_over_shear_d2_mean"] = float(np.mean(vals)) if vals.size else math.nan
        out["D_over_shear_d2_std"] = float(np.std(vals)) if vals.size else math.nan
    return out


def diffusion_report(dumps: str, fields: str | None, *, bin_width: float = 1.0,
                     lags: Sequence[int] = (1, 2, 5, 10), tmin: float | None = None,
                     tmax: float | None = None, dt: float | None = None,
                     species_types: str | None = None,
                     boundary_types: str | None = None) -> dict[str, Any]:
    """D(z) of every species from the dumps (snapshots in [tmin, tmax]), with the steady
    fields' shear rate for D / (gamma_dot d^2) where ``fields`` is given."""
    from granular_cg.io.stream import open_source

    source = open_source([dumps], contacts=None, dt=dt, species_types=species_types,
                         boundary_types=boundary_types, window=(tmin, tmax))
    tm = source.type_map
    labels = np.array(["", *tm.labels], dtype=object)
    refs = [r for r in source.refs if (tmin is None or r.time >= tmin - 1e-9)
            and (tmax is None or r.time <= tmax + 1e-9)]
    if len(refs) <= max(lags):
        raise InputError(f"{len(refs)} snapshots in the window: the longest lag "
                         f"({max(lags)} snapshots) needs more", path=dumps)
    trajs = collect((source.read(r) for r in refs),
                    lambda s: labels[tm.species_index(s.types) + 1])
    shear = diameter = None
    if fields is not None:
        shear, diameter = _shear_profile(fields, tmin, tmax)
    out: dict[str, Any] = {"dumps": dumps, "fields": fields, "lags_snapshots": list(lags),
                           "bin_width": bin_width, "method": (
                               "var(dz - <dz>) over the particles of a species and starting "
                               "height bin, D = slope of var against tau through 0 over the "
                               f"lags; diffusive where D of the shortest and longest lag agree "
                               f"within {LINEAR_TOLERANCE:.0%}"), "species": {}}
    for label, traj in sorted(trajs.items()):
        lo, hi = float(np.floor(traj.z.min())), float(np.ceil(traj.z.max()))
        edges = np.arange(lo, hi + bin_width, bin_width)
        res = diffusivity(traj, edges, lags)
        ratio = None
        if shear is not None:
            ratio = scaled(res, shear[0], shear[1][label], diameter[label])
        entry = {k: np.asarray(v).tolist() for k, v in res.items()}
        if ratio is not None:
            entry["D_over_shear_d2"] = ratio.tolist()
        entry.update(summary(res, ratio), n_particles=int(len(traj.ids)))
        out["species"][label] = entry
    return out


def _shear_profile(fields: str, tmin: float | None, tmax: float | None):
    """(z, {label: du/dz of the bulk}) and each species' diameter, from steady fields."""
    from granular_cg.closures.fields import component, open_fields, steady_profile

    prof = steady_profile(open_fields(fields, need=("velocity",)), tmin, tmax)
    z = np.asarray(prof["z"].values, dtype=float)
    ux = np.asarray(component(prof["velocity"], "x").sel(species="bulk").values, float)
    rate = np.gradient(np.where(np.isfinite(ux), ux, 0.0), z)
    labels = [str(s) for s in prof["species"].values if str(s) != "bulk"]
    diam = {s: float(prof["diameter"].sel(species=s)) if "diameter" in prof.coords else 1.0
            for s in labels}
    return (z, {s: rate for s in labels}), diam
