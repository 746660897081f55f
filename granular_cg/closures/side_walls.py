"""The forces of a walled chute's boundaries on the flow (thesis Sec. 6.3.2): the base, the
side walls (flat or rough), and the share of the walls' force that acts on grains touching the
base as well (the corners where a wall meets the base).

A rough wall is frozen particles (``run-chute --side-walls rough``); its particles have the
base's type and are appended after the base, so they are the boundary particles with the
largest ids (the manifest's ``side_walls.count`` of them). A flat wall is a wall fix whose
contacts are dumped (LAMMPS ``fix wall/gran ... contacts``); the reader turns each wall
contact into a virtual boundary particle at the grain's mirror image through the contact
point, so a wall contact is one whose virtual partner lies outside the channel ``0 < y < W``
(the floor's partners lie below the base, inside it). A grain in a corner, pressed sideways
into a rough wall by the flow's lateral pressure, touches the wall's particles on its upper
side more than on its lower one (below it is the base): the wall pushes it down and the base
up by more than its weight, a force loop that closes through the two frozen boundaries
without acting on the rest of the flow (docs/validation.md, "Rough side walls").

The effective basal friction of a walled chute is the base's shear over its normal force,
``mu_b = -F_base,x / F_base,z``; in a steady periodic chute it is tan(theta) (Eq. 2.4). With
walls the steady downslope balance is ``m g sin(theta) = -F_base,x - F_walls,x``; per unit
base area (Jop, Forterre & Pouliquen 2005, J. Fluid Mech. 541, 167) tan(theta) = mu_b +
mu_w K_y h / W to first order, with ``mu_w = -F_walls,x / N_walls`` the walls' friction
(N_walls the two walls' normal forces) and ``K_y = N_walls / (rho g cos(theta) h^2 L)`` the
lateral earth-pressure ratio (a hydrostatic load on two walls of height h and length L).
That decomposition is exact up to the balance's residual; Jop et al.'s model adds that the
walls' friction times K_y is the base's (the same mu(I), K_y = 1), so tan(theta) = mu_b (1 +
h/W): that is the walled chute's test of it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io.snapshot import WALL_TYPE


def wall_ids(snapshot: Any, boundary_types: tuple[int, ...], n_wall: int) -> np.ndarray:
    """Ids of the rough walls' particles: the ``n_wall`` largest boundary ids (sorted)."""
    ids = np.sort(snapshot.ids[np.isin(snapshot.types, boundary_types)])
    if n_wall > len(ids):
        raise InputError(f"{n_wall} wall particles asked of {len(ids)} boundary particles")
    return ids[len(ids) - n_wall:]


def boundary_mask(snapshot: Any, boundary_types: tuple[int, ...]) -> np.ndarray:
    """Particles that are boundary: the frozen types and the wall fixes' virtual partners."""
    return np.isin(snapshot.types, boundary_types) | (snapshot.types == WALL_TYPE)


def snapshot_forces(snapshot: Any, boundary_types: tuple[int, ...], walls: np.ndarray,
                    width: float) -> dict[str, np.ndarray]:
    """Total force on the flowing grains from the base, from the walls (both, and the wall at
    y = 0 alone), and the walls' and the base's force on the grains that touch both (the
    corners). ``walls``: the rough walls' particle ids (empty for flat walls)."""
    c = snapshot.contacts
    if c is None:
        raise InputError("the boundary forces need the contact dumps", where=snapshot.where())
    order = np.argsort(snapshot.ids)
    ids = snapshot.ids[order]
    frozen = boundary_mask(snapshot, boundary_types)

    def where(i: np.ndarray) -> np.ndarray:
        """Index into the snapshot's arrays of each id."""
        k = np.minimum(np.searchsorted(ids, i), len(ids) - 1)
        if np.any(ids[k] != i):
            raise InputError("a contact names a particle the dump does not hold",
                             where=snapshot.where())
        return order[k]

    k1, k2 = where(c.id1), where(c.id2)
    f1, f2 = frozen[k1], frozen[k2]
    one = f1 ^ f2
    grain = np.where(f2, c.id1, c.id2)[one]
    other = np.where(f2, k2, k1)[one]
    force = np.where(f2[one, None], c.force[one], -c.force[one])  # on the grain
    y = snapshot.x[other, 1]
    virtual = snapshot.types[other] == WALL_TYPE
    on_wall = np.isin(snapshot.ids[other], walls) | (virtual & ((y < 0.0) | (y > width)))
    low = on_wall & (y < 0.5 * width)
    corner = np.isin(grain, np.intersect1d(grain[on_wall], grain[~on_wall]))
    return {"base": force[~on_wall].sum(axis=0), "walls": force[on_wall].sum(axis=0),
            "wall_low": force[low].sum(axis=0),
            "walls_on_corner_grains": force[on_wall & corner].sum(axis=0),
            "base_on_corner_grains": force[~on_wall & corner].sum(axis=0),
            "corner_grains": np.array([len(np.unique(grain[corner])), 0.0, 0.0])}


def boundary_forces(source: Any, n_wall: int, tmin: float | None = None,
                    tmax: float | None = None, width: float | None = None,
                    blocks: int = 1) -> dict[str, Any]:
    """Mean over the snapshots in [tmin, tmax] of :func:`snapshot_forces` and of the flow's
    weight m g and downslope momentum, each force also as a fraction of the weight's
    component (x downslope, z normal to the base). ``n_wall``: the rough walls' particle
    count (0 for flat walls); ``width``: the channel's (default: the manifest's walls);
    ``blocks`` > 1: the same means over that many consecutive blocks of the snapshots too
    (``blocks``), for standard errors."""
    bt = tuple(source.type_map.boundary)
    g = np.asarray(source.gravity, float)
    if width is None:
        width = float(((source.manifest or {}).get("side_walls") or {}).get("y", [0, math.inf])[1])
    rows, weights, momenta, masses = [], [], [], []
    for ref in source.refs:
        t = float(ref.time) if getattr(ref, "time", None) is not None else ref.timestep * source.dt
        if (tmin is not None and t < tmin) or (tmax is not None and t > tmax):
            continue
        snap = source.read(ref)
        walls = wall_ids(snap, bt, n_wall) if n_wall else np.empty(0, np.int64)
        rows.append(snapshot_forces(snap, bt, walls, width))
        grains = ~boundary_mask(snap, bt)
        masses.append(snap.mass[grains].sum())
        weights.append(masses[-1] * g)
        momenta.append((snap.mass[grains, None] * snap.v[grains]).sum(axis=0))
    if not rows:
        raise InputError(f"no snapshot in {tmin} <= t <= {tmax}")
    out = _means(rows, weights, momenta, masses)
    if blocks > 1:
        cut = np.array_split(np.arange(len(rows)), min(blocks, len(rows)))
        out["blocks"] = [_means([rows[i] for i in k], [weights[i] for i in k],
                                [momenta[i] for i in k], [masses[i] for i in k]) for k in cut]
    return out


def _means(rows: list[dict[str, np.ndarray]], weights: list[np.ndarray],
           momenta: list[np.ndarray], masses: list[float]) -> dict[str, Any]:
    """Means of :func:`snapshot_forces` rows, each force also per weight component."""
    weight = np.mean(weights, axis=0)
    out: dict[str, Any] = {"weight": weight.tolist(), "snapshots": len(rows),
                           "mass": float(np.mean(masses)),
                           "mean_velocity": (np.mean(momenta, axis=0) / np.mean(masses)).tolist()}
    for key in rows[0]:
        mean = np.mean([r[key] for r in rows], axis=0)
        out[key] = mean.tolist()
        if key != "corner_grains":
            out[f"{key}_per_weight"] = {"x": float(mean[0] / abs(weight[0])),
                                        "z": float(mean[2] / abs(weight[2]))}
    out["corner_grains"] = out["corner_grains"][0]
    return out


def block_errors(forces: dict[str, Any], **geometry: Any) -> dict[str, float]:
    """Standard error over the blocks of :func:`boundary_forces` of every number of
    :func:`wall_report` (``geometry``: its keyword arguments)."""
    blocks = forces.get("blocks") or []
    if len(blocks) < 2:
        return {}
    reports = [wall_report(b, **geometry) for b in blocks]
    keys = [k for k, v in reports[0].items() if isinstance(v, float)]
    return {k: float(np.std([r[k] for r in reports], ddof=1) / math.sqrt(len(reports)))
            for k in keys if k not in geometry and k != "tan_theta"}


def wall_report(forces: dict[str, Any], *, theta_deg: float, width: float, length: float,
                h: float | None = None, density: float | None = None) -> dict[str, Any]:
    """The measures of a walled chute from :func:`boundary_forces` (module docstring):
    the momentum balance, the effective basal friction mu_b against tan(theta), the walls'
    friction mu_w, and, given the flow height ``h`` and its density, the lateral
    earth-pressure ratio K_y, the walls' term mu_w K_y h/W of tan(theta) and Jop et al.'s
    model of tan(theta), mu_b (1 + h/W)."""
    w, base, walls = (np.asarray(forces[k], float) for k in ("weight", "base", "walls"))
    low = np.asarray(forces["wall_low"], float)
    normal = low[1] - (walls[1] - low[1])  # both walls push inwards: +y at y = 0, -y at W
    out: dict[str, Any] = {
        "theta_deg": theta_deg, "tan_theta": math.tan(math.radians(theta_deg)),
        "mu_base": float(-base[0] / base[2]) if base[2] else math.nan,
        "walls_normal": float(normal),
        "mu_walls": float(-walls[0] / normal) if normal > 0 else math.nan,
        "walls_share_downslope": float(-walls[0] / w[0]),
        "walls_share_normal": float(walls[2] / -w[2]),
        "balance_downslope": float((w[0] + base[0] + walls[0]) / w[0]),
        "balance_normal": float((w[2] + base[2] + walls[2]) / -w[2]),
        "balance_cross_slope": float((w[1] + base[1] + walls[1]) / -w[2]),
        "width": width, "length": length}
    if h is not None and density is not None and h > 0:
        g = float(np.linalg.norm(w)) / forces["mass"]
        load = density * g * math.cos(math.radians(theta_deg)) * h**2 * length
        out.update(h=h, density=density, K_walls=float(normal / load))
        out["walls_term"] = out["mu_walls"] * out["K_walls"] * h / width
        out["jop_tan_theta"] = out["mu_base"] * (1.0 + h / width)
    return out
