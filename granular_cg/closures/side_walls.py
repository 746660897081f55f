"""The forces of a walled chute's boundaries on the flow (thesis Sec. 6.3.2): the base, the
rough side walls, and the share of the walls' force that acts on grains touching the base as
well (the corners where a wall meets the base).

A rough wall is frozen particles (``run-chute --side-walls rough``); its particles have the
base's type and are appended after the base, so they are the boundary particles with the
largest ids (the manifest's ``side_walls.count`` of them). A grain in a corner, pressed
sideways into a wall by the flow's lateral pressure, touches the wall's particles on its
upper side more than on its lower one (below it is the base): the wall pushes it down and the
base up by more than its weight, a force loop that closes through the two frozen boundaries
without acting on the rest of the flow (docs/validation.md, "Rough side walls").
"""

from __future__ import annotations

from typing import Any

import numpy as np

from granular_cg.errors import InputError


def wall_ids(snapshot: Any, boundary_types: tuple[int, ...], n_wall: int) -> np.ndarray:
    """Ids of the rough walls' particles: the ``n_wall`` largest boundary ids (sorted)."""
    ids = np.sort(snapshot.ids[np.isin(snapshot.types, boundary_types)])
    if n_wall > len(ids):
        raise InputError(f"{n_wall} wall particles asked of {len(ids)} boundary particles")
    return ids[len(ids) - n_wall:]


def snapshot_forces(snapshot: Any, boundary_types: tuple[int, ...],
                    walls: np.ndarray) -> dict[str, np.ndarray]:
    """Total force on the flowing grains from the base, from the walls, and the walls' and
    the base's force on the grains that touch both (the corners)."""
    c = snapshot.contacts
    if c is None:
        raise InputError("the boundary forces need the contact dumps", where=snapshot.where())
    frozen = set(snapshot.ids[np.isin(snapshot.types, boundary_types)].tolist())
    f1 = np.array([i in frozen for i in c.id1.tolist()], bool)
    f2 = np.array([i in frozen for i in c.id2.tolist()], bool)
    one = f1 ^ f2
    grain = np.where(f2, c.id1, c.id2)[one]
    other = np.where(f2, c.id2, c.id1)[one]
    force = np.where(f2[one, None], c.force[one], -c.force[one])  # on the grain
    on_wall = np.isin(other, walls)
    corner = np.isin(grain, np.intersect1d(grain[on_wall], grain[~on_wall]))
    return {"base": force[~on_wall].sum(axis=0), "walls": force[on_wall].sum(axis=0),
            "walls_on_corner_grains": force[on_wall & corner].sum(axis=0),
            "base_on_corner_grains": force[~on_wall & corner].sum(axis=0),
            "corner_grains": np.array([len(np.unique(grain[corner])), 0.0, 0.0])}


def boundary_forces(source: Any, n_wall: int, tmin: float | None = None,
                    tmax: float | None = None) -> dict[str, Any]:
    """Mean over the snapshots in [tmin, tmax] of :func:`snapshot_forces` and of the flow's
    weight m g, each force also as a fraction of the weight's component (x downslope, z
    normal to the base)."""
    bt = tuple(source.type_map.boundary)
    g = np.asarray(source.gravity, float)
    rows, weights = [], []
    for ref in source.refs:
        t = float(ref.time) if getattr(ref, "time", None) is not None else ref.timestep * source.dt
        if (tmin is not None and t < tmin) or (tmax is not None and t > tmax):
            continue
        snap = source.read(ref)
        rows.append(snapshot_forces(snap, bt, wall_ids(snap, bt, n_wall)))
        weights.append(snap.mass[~np.isin(snap.types, bt)].sum() * g)
    if not rows:
        raise InputError(f"no snapshot in {tmin} <= t <= {tmax}")
    weight = np.mean(weights, axis=0)
    out: dict[str, Any] = {"weight": weight.tolist(), "snapshots": len(rows)}
    for key in rows[0]:
        mean = np.mean([r[key] for r in rows], axis=0)
        out[key] = mean.tolist()
        if key != "corner_grains":
            out[f"{key}_per_weight"] = {"x": float(mean[0] / abs(weight[0])),
                                        "z": float(mean[2] / abs(weight[2]))}
    out["corner_grains"] = out["corner_grains"][0]
    return out
