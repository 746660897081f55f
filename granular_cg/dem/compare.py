"""Compare steady depth profiles of chute runs (e.g. the same chute on two engines).

Each run is coarse-grained snapshot by snapshot (stattype Z, Lucy kernel, no time
averaging); its steady profile is the mean over the snapshots in ``[tmin, tmax]``.

Statistical error. A small chute is one realisation of a random base and packing, and the
realisation-to-realisation spread of a steady profile is much larger than the error of its
time mean (in tiny chutes, same engine and different seeds differ by 5-15 block errors near
the base). So the error is estimated from an ensemble: ``R`` runs per engine with different
seeds; the ensemble mean's standard error is ``std(time means, ddof=1) / sqrt(R)``, and two
ensembles agree where ``|mean_a - mean_b| <= k sqrt(se_a^2 + se_b^2)`` at every height of the
dense part of the flow (bulk volume fraction above a threshold in both). With a single run
per side the block-averaging error of its time mean is used instead (``blocks`` contiguous
blocks, ``std(block means, ddof=1) / sqrt(blocks)``; Flyvbjerg & Petersen 1989), which only
measures the time-sampling part of the error.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from granular_cg.errors import InputError

FIELDS = {"density": None, "velocity_x": ("velocity", "x")}


def snapshot_profiles(run: str | Path, *, tmin: float, tmax: float, w: float = 0.5,
                      z: tuple[float, float] = (0.0, 6.0), n: int = 30) -> xr.Dataset:
    """Bulk density and downslope velocity, one profile per snapshot in [tmin, tmax]."""
    from granular_cg.cg.engine import CoarseGrain, coarse_grain
    from granular_cg.cg.kernels import Kernel
    from granular_cg.cg.timeavg import TimeSpec
    from granular_cg.io.stream import open_source

    source = open_source([str(Path(run) / "dump.*")], contacts=None)
    cg = CoarseGrain(kernel=Kernel.make("lucy", w=w), stattype="Z", n=n,
                     ranges=(None, None, z), time=TimeSpec("each"))
    ds = coarse_grain(source, cg).sel(species="bulk")
    ds = ds.sel(time=slice(tmin, tmax))
    if ds.sizes["time"] < 4:
        raise InputError(f"only {ds.sizes['time']} snapshots in [{tmin}, {tmax}]; need >= 4",
                         path=str(run))
    return xr.Dataset({"density": ds["density"],
                       "volume_fraction": ds["volume_fraction"],
                       "velocity_x": ds["velocity"].sel(i="x")})


def block_mean(profiles: xr.DataArray, blocks: int) -> tuple[xr.DataArray, xr.DataArray]:
    """Time mean and its block-averaging standard error."""
    n = profiles.sizes["time"] // blocks * blocks
    if n < 2 * blocks:
        raise InputError(f"{profiles.sizes['time']} snapshots are too few for {blocks} blocks")
    data = profiles.isel(time=slice(profiles.sizes["time"] - n, None))
    means = data.coarsen(time=n // blocks).mean()
    se = means.std("time", ddof=1) / np.sqrt(blocks)
    return data.mean("time"), se


@dataclass
class Comparison:
    """Steady profiles of two ensembles, their errors and the largest normalised difference."""

    dataset: xr.Dataset
    max_z_score: dict[str, float]

    def agree(self, k: float = 3.0) -> bool:
        return all(v <= k for v in self.max_z_score.values())


def ensemble_profile(runs: list[str | Path], name: str, profiles: list[xr.Dataset],
                     blocks: int) -> tuple[xr.DataArray, xr.DataArray]:
    """Mean profile of ``runs`` and its standard error (ensemble, or block for one run)."""
    means = [block_mean(p[name], blocks) for p in profiles]
    if len(runs) == 1:
        return means[0]
    stack = xr.concat([m for m, _ in means], dim="run")
    return stack.mean("run"), stack.std("run", ddof=1) / np.sqrt(len(runs))


def compare_runs(a: str | Path | list, b: str | Path | list, *, tmin: float, tmax: float,
                 w: float = 0.5, z: tuple[float, float] = (0.0, 6.0), n: int = 30,
                 blocks: int = 5, dense: float = 0.3) -> Comparison:
    """Steady density and velocity profiles of runs (or ensembles of runs) ``a`` and ``b``."""
    runs_a = list(a) if isinstance(a, list | tuple) else [a]
    runs_b = list(b) if isinstance(b, list | tuple) else [b]
    pa = [snapshot_profiles(r, tmin=tmin, tmax=tmax, w=w, z=z, n=n) for r in runs_a]
    pb = [snapshot_profiles(r, tmin=tmin, tmax=tmax, w=w, z=z, n=n) for r in runs_b]
    phi_a = sum(p["volume_fraction"].mean("time") for p in pa) / len(pa)
    phi_b = sum(p["volume_fraction"].mean("time") for p in pb) / len(pb)
    mask = (phi_a > dense) & (phi_b > dense)
    if not bool(mask.any()):
        raise InputError(f"no height where both runs are denser than volume fraction {dense}")
    out, scores = {}, {}
    for name in ("density", "velocity_x"):
        ma, sa = ensemble_profile(runs_a, name, pa, blocks)
        mb, sb = ensemble_profile(runs_b, name, pb, blocks)
        zscore = (np.abs(ma - mb) / np.sqrt(sa**2 + sb**2)).where(mask)
        out.update({f"{name}_a": ma, f"{name}_b": mb, f"{name}_se_a": sa,
                    f"{name}_se_b": sb, f"{name}_z_score": zscore})
        scores[name] = float(zscore.max())
    ds = xr.Dataset(out)
    ds.attrs.update(runs_a=[str(r) for r in runs_a], runs_b=[str(r) for r in runs_b],
                    tmin=tmin, tmax=tmax, w=w, blocks=blocks, dense_threshold=dense,
                    error="ensemble standard error over runs (block error for one run)")
    return Comparison(ds, scores)
