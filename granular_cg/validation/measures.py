"""Quantities measured on a run's reduced data, each with its uncertainty.

Uncertainties come from block averages over the steady window (the ``blocks`` file has one
frame per block; the standard error is the blocks' standard deviation over sqrt(n)), or from
independent seeds where a run has several; never from one window's snapshot scatter.

Heights are measured from the top of the base, ``z_base``: the height where the flowing
particles' bulk volume fraction first reaches half its maximum (the base particles are not
in the fields; their tops are where the flow begins).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from granular_cg.cg.scan import plateaus, sensitivity_at, w_sensitivity
from granular_cg.closures.fields import cell_widths, component, time_window
from granular_cg.closures.profiles import surface_height
from granular_cg.closures.segregation_fit import fit_stress_fractions


@dataclass(frozen=True)
class Measure:
    """A value with its standard error (None where only one sample exists)."""

    value: float
    uncertainty: float | None
    n: int = 1

    @classmethod
    def of(cls, samples: Sequence[float]) -> Measure:
        """Mean and standard error of independent samples (blocks or seeds)."""
        x = np.asarray([s for s in samples if math.isfinite(s)], dtype=float)
        if x.size == 0:
            return cls(math.nan, None, 0)
        if x.size == 1:
            return cls(float(x[0]), None, 1)
        return cls(float(x.mean()), float(x.std(ddof=1) / math.sqrt(x.size)), int(x.size))

    @classmethod
    def combine(cls, parts: Sequence[Measure]) -> Measure:
        """Several independent runs (seeds): mean of their values; the seed scatter, or the
        propagated block errors where that is larger (two seeds scatter little by chance)."""
        vals = [p.value for p in parts if math.isfinite(p.value)]
        if not vals:
            return cls(math.nan, None, 0)
        seeds = cls.of(vals)
        errs = [p.uncertainty for p in parts if p.uncertainty is not None]
        prop = math.sqrt(sum(e * e for e in errs)) / len(errs) if errs else None
        candidates = [u for u in (seeds.uncertainty, prop) if u is not None]
        return cls(seeds.value, max(candidates) if candidates else None,
                   sum(p.n for p in parts))


def bulk(ds: xr.Dataset, name: str) -> xr.DataArray:
    return ds[name].sel(species="bulk")


def base_top(profile: xr.Dataset) -> float:
    """z where the bulk volume fraction first reaches half its maximum (the flow's bottom)."""
    z = profile["z"].values
    vf = bulk(profile, "volume_fraction").values
    level = 0.5 * float(np.nanmax(vf))
    k = int(np.flatnonzero(vf >= level)[0])
    if k == 0:
        return float(z[0])
    return float(z[k - 1] + (level - vf[k - 1]) / (vf[k] - vf[k - 1]) * (z[k] - z[k - 1]))


def surface(profile: xr.Dataset) -> float:
    """The free surface: the highest z where the volume fraction is half its maximum."""
    return surface_height(profile["z"].values, bulk(profile, "volume_fraction").values, 0.5)


def mid_depth(profile: xr.Dataset) -> float:
    return 0.5 * (base_top(profile) + surface(profile))


def frames(ds: xr.Dataset) -> list[xr.Dataset]:
    """The frames of a time series (each block of a blocks file)."""
    if "time" not in ds.dims:
        return [ds]
    return [ds.isel(time=k) for k in range(ds.sizes["time"])]


def per_block(blocks: xr.Dataset, quantity: Callable[[xr.Dataset], float]) -> Measure:
    """A profile quantity on every block, then its mean and standard error."""
    return Measure.of([quantity(b) for b in frames(blocks)])


def on_steady(steady: xr.Dataset, blocks: xr.Dataset,
              quantity: Callable[[xr.Dataset], float]) -> Measure:
    """A quantity of the whole steady average, with the standard error of its block values
    (for quantities not linear in the fields, such as a maximum over depth, whose block
    mean is biased by the blocks' noise)."""
    frame = steady.isel(time=0) if "time" in steady.dims else steady
    return Measure(quantity(frame), per_block(blocks, quantity).uncertainty,
                   blocks.sizes.get("time", 1))


# --------------------------------------------------------------------- profile quantities


def volume_fraction_mid(p: xr.Dataset) -> float:
    """Bulk volume fraction at mid-depth."""
    return float(bulk(p, "volume_fraction").interp(z=mid_depth(p)))


def friction_mid(p: xr.Dataset) -> float:
    """mu = -sigma_xz/sigma_zz at mid-depth (compression-positive stress)."""
    s = bulk(p, "stress")
    zm = mid_depth(p)
    return float(-component(s, "x", "z").interp(z=zm) / component(s, "z", "z").interp(z=zm))


def surface_velocity(p: xr.Dataset) -> float:
    """Downslope bulk velocity at the free surface."""
    return float(component(bulk(p, "velocity"), "x").interp(z=surface(p)))


def weight_integral(p: xr.Dataset, axis: str) -> tuple[np.ndarray, np.ndarray]:
    """(sigma_?z, int_z^top rho g_? dz') on the grid (the lithostatic and shear balances)."""
    z = p["z"].values
    dz = cell_widths(z)
    rho_g = bulk(p, "body_force_density")
    g = component(rho_g, axis).values
    above = np.cumsum((g * dz)[::-1])[::-1] - 0.5 * g * dz  # int from the cell midpoint up
    sigma = component(bulk(p, "stress"), axis, "z").values
    return sigma, above


def _bulk_range(p: xr.Dataset, margin: float = 1.5) -> np.ndarray:
    """Cells in the bulk: at least ``margin`` above the base top and below the surface."""
    z = p["z"].values
    return (z >= base_top(p) + margin) & (z <= surface(p) - margin)


def lithostatic_error(p: xr.Dataset) -> float:
    """max over the bulk of |sigma_zz - int_z^top rho g cos(theta)| / that weight."""
    sigma, weight = weight_integral(p, "z")
    inside = _bulk_range(p)
    return float(np.max(np.abs(sigma[inside] + weight[inside]) / np.abs(weight[inside])))


def shear_balance_error(p: xr.Dataset) -> float:
    """max over the bulk of |sigma_xz + int_z^top rho g sin(theta)| / that weight."""
    sigma, weight = weight_integral(p, "x")
    inside = _bulk_range(p)
    return float(np.max(np.abs(sigma[inside] + weight[inside]) / np.abs(weight[inside])))


def partial_balance_residual(p: xr.Dataset, species: str) -> float:
    """Normal momentum balance of one species, -d sigma^nu_zz/dz + rho^nu g_z + beta^nu_z
    + t^nu_z = 0: max |residual| over the bulk relative to the largest term there."""
    z = p["z"].values
    sel = p.sel(species=species)
    dsig = np.gradient(component(sel["stress"], "z", "z").values, z)
    terms = [-dsig, component(sel["body_force_density"], "z").values,
             component(sel["drag"], "z").values,
             component(sel["boundary_traction"], "z").values]
    inside = _bulk_range(p)
    resid = np.abs(sum(terms))[inside]
    scale = max(float(np.max(np.abs(t[inside]))) for t in terms)
    return float(np.max(resid) / scale)


def b_values(p: xr.Dataset, part: str, z_base: float) -> float:
    """B^1 of a stress part (Eq. 5.13-5.16, least squares) of one profile."""
    return fit_stress_fractions(p, part, z_base=z_base, vf_fraction=0.5)["1"].B


# ---------------------------------------------------------------------- series quantities


def d_com(series: xr.Dataset, z_base: float, species: int = 2) -> xr.DataArray:
    """D_com(t) = (COM2 - COMB)/COMB with heights from ``z_base`` (Sec. 4.3.2); the series
    stores heights from its own origin (attribute ``z_origin`` of ``com``, default 0).
    ``species=1`` gives (COM1 - COMB)/COMB: D_com with the labels swapped."""
    origin = float(series["com"].attrs.get("z_origin", 0.0))
    com = series["com"] + origin - z_base
    labels = [str(s) for s in series["species"].values if str(s) != "bulk"]
    return (com.sel(species=labels[species - 1]) - com.sel(species="bulk")) / com.sel(
        species="bulk")


def block_means(da: xr.DataArray, tmin: float, tmax: float, length: float) -> list[float]:
    """Means of a series over consecutive blocks of ``length`` in [tmin, tmax]."""
    out = []
    t0 = tmin
    while t0 + length <= tmax + 1e-9:
        win = time_window(da, t0, t0 + length - 1e-9)
        out.append(float(win.mean()))
        t0 += length
    return out


def half_time(series: xr.DataArray, final: float, smooth: float = 20.0) -> float:
    """First time the running mean (width ``smooth``) of a series reaches half of ``final``
    (the approach from a mixed start)."""
    t = series["time"].values
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(smooth / dt)))
    run = np.convolve(series.values, np.ones(k) / k, mode="same")
    target = 0.5 * final
    hit = np.flatnonzero((run - target) * np.sign(final) >= 0)
    hit = hit[hit >= k // 2]
    return float(t[hit[0]]) if hit.size else math.nan


def decorrelation_stride(snaps: xr.Dataset, level: float = math.exp(-2.0)) -> int:
    """Snapshots between decorrelated ones: the smallest lag k at which the autocorrelation
    of the bulk density profile's fluctuations falls below ``level`` (two correlation times
    for an exponential decay)."""
    rho = bulk(snaps, "density").transpose("time", "z").values
    d = rho - rho.mean(axis=0)
    c0 = float(np.mean(np.sum(d * d, axis=1)))
    for k in range(1, rho.shape[0] // 4):
        if float(np.mean(np.sum(d[:-k] * d[k:], axis=1))) / c0 < level:
            return k
    return rho.shape[0] // 4


def snapshot_error_curve(snaps: xr.Dataset, counts: Sequence[int]) -> tuple[np.ndarray,
                                                                             np.ndarray]:
    """E(N): L2 norm of the mean bulk density profile of N consecutive snapshots minus the
    all-snapshot mean, relative to the norm of that mean (Eq. 3.45, Fig. 3.5f), averaged
    over the disjoint groups of N the snapshots hold."""
    rho = bulk(snaps, "density").transpose("time", "z").values
    ref = rho.mean(axis=0)
    norm = float(np.sqrt(np.sum(ref * ref)))
    errs = []
    for n in counts:
        groups = [rho[k:k + n].mean(axis=0) for k in range(0, rho.shape[0] - n + 1, n)]
        errs.append(np.mean([np.sqrt(np.sum((g - ref) ** 2)) / norm for g in groups]))
    return np.asarray(counts, float), np.asarray(errs)


def load(path: str | Path) -> xr.Dataset:
    """A committed NetCDF file of the reduced data, loaded and closed."""
    with xr.open_dataset(path) as ds:
        return ds.load()


def w_plateaus(scan: xr.Dataset, height: float, tol: float) -> list[tuple[float, float]]:
    """The plateaus in w of the bulk volume fraction at ``height`` (Fig. 3.4), each a run
    of at least two successive width pairs changing it by less than ``tol`` per e-fold."""
    return plateaus(scan, "volume_fraction", "bulk", tol=tol, min_pairs=2, z=height)


def sensitivity_at_height(scan: xr.Dataset, height: float) -> xr.DataArray:
    """|d ln phi / d ln w| of the bulk volume fraction at ``height`` (Fig. 3.4)."""
    return sensitivity_at(scan, "volume_fraction", "bulk", z=height)


def split_plateaus(found: list[tuple[float, float]], sub_particle: float = 0.5
                   ) -> tuple[tuple[float, float], tuple[float, float]]:
    """(sub-particle, particle-scale) plateaus as the thesis reads Fig. 3.4: the first and
    the last of the scan; a single plateau is the one or the other as its geometric centre
    lies below or above ``sub_particle``; NaNs where there is none."""
    none = (math.nan, math.nan)
    if len(found) >= 2:
        return found[0], found[-1]
    if not found:
        return none, none
    (lo, hi), = found
    return ((lo, hi), none) if math.sqrt(lo * hi) < sub_particle else (none, (lo, hi))


def describe_plateaus(found: list[tuple[float, float]]) -> str:
    return ", ".join(f"{lo:g}-{hi:g}" for lo, hi in found) or "no plateau"


def large_species(ds: xr.Dataset) -> str:
    """The label of the species with the largest diameter (the last when unknown)."""
    labels = [str(v) for v in ds["species"].values][1:]
    d = ds["diameter"].values[1:] if "diameter" in ds.coords else np.full(len(labels), np.nan)
    return labels[int(np.nanargmax(d))] if np.isfinite(d).any() else labels[-1]


def wt_sensitivity(scan: xr.Dataset, species: str, time: float,
                   heights: np.ndarray) -> np.ndarray:
    """|d ln rho / d ln w_t| of a species' density between successive time half-widths of a
    w_t scan (Eq. 3.46), at one instant, the median over ``heights`` of the pointwise values
    (the thesis tracks one point, Fig. 3.6(d); several points, as Fig. 3.4 tracks them,
    keep one point's noise out)."""
    per_point = [sensitivity_at(scan, "density", species, dim="wt", z=float(z), time=time).values
                 for z in heights]
    return np.median(np.array(per_point), axis=0)


def wt_profile_change(scan: xr.Dataset, species: str) -> np.ndarray:
    """The relative L2 change of a species' volume fraction profiles (z and every frame) per
    e-fold of w_t (:func:`~granular_cg.cg.scan.w_sensitivity`)."""
    return w_sensitivity(scan, "volume_fraction", species, dim="wt").values


def percolation_coefficient(transient: xr.Dataset, z_base: float, z_surface: float,
                            a: float = 3.0, mixed_within: float = 0.01) -> Measure:
    """The coefficient k = (g_n/c) gamma-dot of the percolation velocity of the pressure
    scaling closure, w^1 - w = k (f^1 - 1) for equal densities (Eq. 4.6, docs/science.md
    sec. 4), measured from the time-resolved profiles: per frame the median over the middle
    half of the flow of (w^1 - w)/(f^1 - 1), with f^1 = d_1^a / sum_k c^k d_k^a from the
    local concentrations c^k. Only frames while the middle is still mixed (its mean
    concentration of species 1 within ``mixed_within`` of the first frame's; the first frame,
    the flow starting, is left out): there the concentration gradient, and with it the
    diffusive flux the closure leaves out, vanishes, and the net velocity is the
    percolation alone. The frames' scatter gives the uncertainty."""
    phib = transient["volume_fraction"].sel(species="bulk")
    labels = [str(v) for v in transient["species"].values][1:]
    d = transient["diameter"].values[1:]
    c1 = transient["volume_fraction"].sel(species=labels[0]) / phib
    f1 = d[0] ** a / (c1 * d[0] ** a + (1.0 - c1) * d[1] ** a)
    w1 = transient["velocity"].sel(species=labels[0], i="z")
    wb = transient["velocity"].sel(species="bulk", i="z")
    k = ((w1 - wb) / (f1 - 1.0)).values
    z = transient["z"].values
    mid = (z > z_base + 0.25 * (z_surface - z_base)) & (z < z_base + 0.75 * (z_surface - z_base))
    c_mid = c1.values[:, mid].mean(axis=1)
    keep = np.abs(c_mid - c_mid[0]) < mixed_within
    keep[0] = False
    stop = np.flatnonzero(~keep[1:])
    frames = np.arange(1, 1 + (stop[0] if stop.size else len(keep) - 1))
    return Measure.of([float(np.median(k[f, mid])) for f in frames])


def dcom_of_solution(phi: np.ndarray, z: np.ndarray) -> np.ndarray:
    """D_com = (COM2 - COMB)/COMB of continuum profiles phi(x or t, z) of species 1 on a
    uniform bulk over 0 <= z <= 1 (heights from the base, Sec. 4.3.2)."""
    c2 = 1.0 - phi
    com2 = (c2 * z).sum(axis=1) / c2.sum(axis=1)
    return (com2 - 0.5) / 0.5
