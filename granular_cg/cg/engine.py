"""The coarse-graining engine: snapshots in, labelled fields out.

A :class:`CoarseGrain` is configured once (kernel, grid, time averaging), then :meth:`run`
streams the snapshots of a source (one in memory at a time), adds each snapshot's kernel sums
(:func:`granular_cg.cg.accumulate.snapshot_sums`) into the frames it contributes to with its
time weight, and derives the fields of every frame (:func:`granular_cg.cg.fields.derive`).

Work is split by snapshots: :meth:`partial` computes the frame sums of any subset of snapshots,
and partial results add up (``--jobs`` uses processes, ``--dask`` a Dask cluster), so parallel
results equal serial ones to round-off.
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np
import xarray as xr

from granular_cg import __version__
from granular_cg.cg.accumulate import Setup, snapshot_sums
from granular_cg.cg.fields import derive
from granular_cg.cg.grid import Grid
from granular_cg.cg.kernels import Kernel
from granular_cg.cg.timeavg import TimeSpec, frame_times, weight_matrix
from granular_cg.errors import InputError
from granular_cg.io.snapshot import Snapshot, TypeMap

DEFAULT_CELLS = {1: 100, 2: 50, 3: 20}


@dataclass
class Partial:
    """Frame sums of a subset of snapshots: add partials to reduce."""

    sums: np.ndarray  # (n_frames, n_species, nx, ny, nz, NCOMP)
    n_snapshots: int = 0

    def __add__(self, other: Partial) -> Partial:
        return Partial(self.sums + other.sums, self.n_snapshots + other.n_snapshots)


@dataclass
class CoarseGrain:
    """Configuration of a coarse-graining run (see ``granflow coarse-grain --help``)."""

    kernel: Kernel
    stattype: str = "Z"
    n: int | None = None
    counts: Sequence[int | None] = (None, None, None)
    ranges: Sequence[tuple[float, float] | None] = (None, None, None)
    values: str = "point"
    averaging: str = "exact"
    time: TimeSpec = field(default_factory=TimeSpec)
    gravity: Sequence[float] | None = None

    def grid_for(self, snap: Snapshot) -> Grid:
        """The grid on the box of ``snap`` (the first snapshot) unless ranges are given."""
        nres = sum(a in self.stattype.upper() for a in "XYZ")
        n = self.n if self.n is not None else DEFAULT_CELLS.get(nres, 1)
        grid = Grid.make(self.stattype, snap.box_lo, snap.box_hi, snap.periodic, n=n,
                         counts=self.counts, ranges=self.ranges)
        if self.values == "cell" and grid.ndim > 1:
            raise ValueError("exact cell averages (--values cell) need exactly one resolved "
                             "axis (stattype X, Y or Z)")
        if self.averaging == "kernel1d" and grid.ndim != 1:
            raise ValueError("the 1D-kernel convention needs stattype X, Y or Z")
        return grid

    def setup(self, grid: Grid, type_map: TypeMap) -> Setup:
        return Setup(grid, self.kernel, type_map, self.values, self.averaging)

    # -- map -----------------------------------------------------------------------------
    def partial(self, setup: Setup, snapshots: Iterable[Snapshot], weights: Any,
                columns: Sequence[int], n_frames: int,
                progress: Callable[[int], None] | None = None) -> Partial:
        """Frame sums of the snapshots whose global positions are ``columns``.

        ``weights`` is the sparse (frames x snapshots) matrix of :func:`weight_matrix`.
        """
        out = np.zeros((n_frames, *setup.empty().shape))
        count = 0
        for col, snap in zip(columns, snapshots, strict=True):
            w = weights[:, col]
            rows, vals = w.nonzero()[0], w.toarray().ravel()
            rows = rows[vals[rows] != 0]
            if len(rows):
                one = snapshot_sums(snap, setup)
                for k in rows:
                    out[k] += vals[k] * one
                count += 1
            if progress is not None:
                progress(1)
        return Partial(out, count)

    # -- reduce --------------------------------------------------------------------------
    def dataset(self, partial: Partial, setup: Setup, frames: np.ndarray,
                attrs: dict[str, Any]) -> xr.Dataset:
        """Derive the fields of every frame and label them (time, species, space, i, j)."""
        labels = setup.type_map.labels
        g = self.gravity
        frames_ds = [derive(partial.sums[k], setup.grid, labels, g) for k in range(len(frames))]
        if frames_ds:
            ds = xr.concat(frames_ds, dim="time", data_vars="all", coords="minimal",
                           join="override", compat="override")
        else:
            ds = derive(setup.empty(), setup.grid, labels, g).expand_dims(time=0)
        ds = ds.assign_coords(time=("time", np.asarray(frames, float),
                                    {"long_name": "time of the frame", "units": "t"}))
        ds.attrs.update(self.attrs(setup))
        ds.attrs.update(attrs)
        ds.attrs["n_snapshots_used"] = partial.n_snapshots
        return ds

    def attrs(self, setup: Setup) -> dict[str, Any]:
        g = setup.grid
        return {
            "title": "coarse-grained fields",
            "Conventions": "CF-1.8",
            "conventions": ("stress compression-positive; chute frame: x downslope, "
                            "y cross-slope, z normal to the base; species 'bulk' = sum of "
                            "species, boundary excluded"),
            "kernel": self.kernel.name, "w": self.kernel.w, "cutoff": self.kernel.cutoff,
            "kernel_convention": {"lucy": "w = cutoff/2 (thesis); MercuryCG's -w is the "
                                  "cutoff", "gauss": "w = standard deviation, cut at 3w, "
                                  "renormalised", "heaviside": "w = radius"}[self.kernel.name],
            "stattype": g.stattype, "grid_values": self.values,
            "averaged_axes": ("exact marginal of the 3D kernel" if self.averaging == "exact"
                              else "1D kernel in the resolved coordinate (MercuryCG)"),
            "range_lo": list(g.lo), "range_hi": list(g.hi), "cells": list(g.n),
            "wt": self.time.wt if self.time.wt is not None else "none",
            "time_average": self.time.describe(),
            "time_kernel": self.time.kernel if self.time.mode == "moving" else "none",
            "tmin": "none" if self.time.tmin is None else self.time.tmin,
            "tmax": "none" if self.time.tmax is None else self.time.tmax,
            "gravity": list(self.gravity) if self.gravity is not None else "unknown",
            "granflow_version": __version__,
        }


def snapshot_times(source: Any) -> np.ndarray:
    """Time of every snapshot of ``source`` from its index (ITEM: TIME, else timestep x dt)."""
    times = []
    dt = getattr(source, "dt", None)
    for ref in source.refs:
        t = getattr(ref, "time", None)
        if t is None:
            if dt is None:
                raise InputError("snapshot has no ITEM: TIME and no time step is known: pass "
                                 "--dt or keep manifest.json beside the dumps",
                                 path=str(getattr(ref, "path", "")),
                                 where=f"timestep {getattr(ref, 'timestep', '?')}")
            t = ref.timestep * dt
        times.append(float(t))
    return np.asarray(times)


def _run_chunk(cg: CoarseGrain, setup: Setup, source: Any, weights: Any,
               columns: Sequence[int], n_frames: int) -> Partial:
    snaps = (source.read(source.refs[c]) for c in columns)
    return cg.partial(setup, snaps, weights, columns, n_frames)


def coarse_grain(source: Any, cg: CoarseGrain, *, jobs: int = 1,
                 progress: Callable[[int], None] | None = None,
                 attrs: dict[str, Any] | None = None,
                 mapper: Callable[..., list[Partial]] | None = None) -> xr.Dataset:
    """Coarse-grain every snapshot of ``source`` (see :mod:`granular_cg.io.stream`).

    ``jobs > 1`` splits the snapshots into contiguous chunks over processes; ``mapper``
    (e.g. a Dask client's map) replaces the process pool.
    """
    times = snapshot_times(source)
    if len(times) == 0:
        raise InputError("no snapshots to coarse-grain")
    order = np.argsort(times, kind="stable")
    if np.any(np.diff(times[order]) == 0):
        dup = times[order][np.flatnonzero(np.diff(times[order]) == 0)[0]]
        raise InputError(f"two snapshots at the same time t={dup}")
    times_sorted = times[order]
    frames = frame_times(cg.time, times_sorted)
    if len(frames) == 0:
        raise InputError(_no_frames_message(cg.time, times_sorted))
    W = weight_matrix(cg.time, times_sorted, frames)
    used = np.flatnonzero(np.asarray(abs(W).sum(axis=0)).ravel() > 0)
    first = source.read(source.refs[order[used[0]]])
    if cg.gravity is None and getattr(source, "gravity", None) is not None:
        cg = replace(cg, gravity=tuple(source.gravity))
    setup = cg.setup(cg.grid_for(first), source.type_map)
    Wg = _to_global_columns(W, order)
    columns = [int(order[u]) for u in used]
    if jobs <= 1 and mapper is None:
        snaps = (first if k == 0 else source.read(source.refs[c])
                 for k, c in enumerate(columns))
        total = cg.partial(setup, snaps, Wg, columns, len(frames), progress)
    else:
        chunks = [list(c) for c in np.array_split(columns, max(1, jobs)) if len(c)]
        args = [(cg, setup, source, Wg, ch, len(frames)) for ch in chunks]
        if mapper is None:
            with ProcessPoolExecutor(max_workers=jobs) as pool:
                parts = list(pool.map(_run_chunk, *zip(*args, strict=True)))
        else:
            parts = mapper(_run_chunk, *zip(*args, strict=True))
        total = parts[0]
        for p in parts[1:]:
            total = total + p
        if progress is not None:
            progress(len(columns))
    attrs = dict(attrs or {})
    attrs.setdefault("inputs", json.dumps(sorted({str(getattr(r, "path", "")) for r in
                                                  source.refs})))
    manifest = getattr(source, "manifest", None)
    if manifest:
        attrs.setdefault("manifest", json.dumps(manifest))
        if "theta_deg" in manifest:
            attrs.setdefault("theta_deg", float(manifest["theta_deg"]))
    ds = cg.dataset(total, setup, frames, attrs)
    return _species_coords(ds, source)


def _to_global_columns(W: Any, order: np.ndarray) -> Any:
    """Reindex the columns of W from time order to the source's snapshot order."""
    inv = np.empty_like(order)
    inv[order] = np.arange(len(order))
    return W[:, inv].tocsc()


def _no_frames_message(spec: TimeSpec, times: np.ndarray) -> str:
    span = f"snapshots span t = {times[0]:g} .. {times[-1]:g}"
    if spec.mode == "window":
        return f"no snapshot in the window tmin={spec.tmin}, tmax={spec.tmax}: {span}"
    return (f"no full time window of half-width wt={spec.wt} fits: {span} "
            f"(need t_last - t_first >= 2 wt)")


def _species_coords(ds: xr.Dataset, source: Any) -> xr.Dataset:
    """Add intrinsic_density(species) and diameter(species) from the manifest if known."""
    manifest = getattr(source, "manifest", None) or {}
    species = manifest.get("species") or []
    by_label = {str(s.get("label")): s for s in species}
    labels = [str(v) for v in ds.species.values]
    rho_p, diam = [], []
    for lab in labels[1:]:
        s = by_label.get(lab, {})
        rho_p.append(float(s.get("density", np.nan)))
        diam.append(float(s.get("diameter", np.nan)))
    phi = [float(by_label.get(lab, {}).get("volume_fraction", np.nan)) for lab in labels[1:]]
    w = np.asarray(phi) if np.all(np.isfinite(phi)) and sum(phi) > 0 else None
    bulk_rho = float(np.average(rho_p, weights=w)) if w is not None else np.nan
    bulk_d = float(np.average(diam, weights=w)) if w is not None else np.nan
    return ds.assign_coords(
        intrinsic_density=("species", [bulk_rho, *rho_p],
                           {"long_name": "intrinsic (material) density", "units": "m d^-3"}),
        diameter=("species", [bulk_d, *diam],
                  {"long_name": "particle diameter (bulk: volume-weighted mean)",
                   "units": "d"}))


def environment_jobs(jobs: int | None) -> int:
    """``--jobs 0`` means one per core."""
    if jobs is None or jobs < 0:
        return 1
    return jobs or (os.cpu_count() or 1)
