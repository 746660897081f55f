"""Synthetic chute-like runs in the formats of docs/formats.md, for benchmarks.

:func:`write_synthetic_run` writes ``dump.<step>`` (particles), ``contacts.<step>`` (the
normal + tangential layout that ``run-chute`` writes) and ``manifest.json``: a bidisperse
packing (size ratio 1.4, volume fraction 0.6) over a frozen base of type 3, a shear profile
u(z) plus noise, and contacts between near neighbours with repulsive normal forces. The
particles are not a DEM solution: the data serve to measure readers and the engine, not
physics.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

ATOM_COLUMNS = "id type radius mass x y z vx vy vz"
CONTACT_COLUMNS = "id1 id2 fnx fny fnz ftx fty ftz"


def _layout(n_particles: int, seed: int) -> dict:
    rng = np.random.default_rng(seed)
    s, phi = 1.4, 0.5
    d1 = 1.0 / (phi + (1 - phi) * s)
    d2 = s * d1
    rho = 6 / math.pi
    n_base = max(1, n_particles // 20)
    n_flow = n_particles - n_base
    # N1/N2 from equal volume shares of both species
    n1 = int(round(n_flow / (1 + (d1 / d2) ** 3)))
    n2 = n_flow - n1
    volume = n1 * math.pi / 6 * d1**3 + n2 * math.pi / 6 * d2**3
    height = 10.0
    area = volume / 0.6 / height
    length = math.sqrt(2 * area)
    width = length / 2
    types = np.concatenate([np.full(n1, 1), np.full(n2, 2), np.full(n_base, 3)])
    diam = np.where(types == 1, d1, np.where(types == 2, d2, 1.0))
    z = np.concatenate([rng.uniform(0.5, height, n_flow), rng.uniform(-1.0, 0.0, n_base)])
    x = np.column_stack([rng.uniform(0, length, n_particles),
                         rng.uniform(0, width, n_particles), z])
    return {"rng": rng, "types": types, "radius": diam / 2, "mass": rho * math.pi / 6 * diam**3,
            "x": x, "box_lo": np.array([0.0, 0.0, -1.5]),
            "box_hi": np.array([length, width, height + 2.0]), "d": (d1, d2), "rho": rho,
            "counts": (n1, n2, n_base), "height": height}


def _velocities(lay: dict) -> np.ndarray:
    rng, x, types = lay["rng"], lay["x"], lay["types"]
    h = lay["height"]
    u = np.clip(x[:, 2], 0, None) ** 1.5 / h**0.5
    v = rng.normal(0.0, 0.1, size=x.shape)
    v[:, 0] += u
    v[types == 3] = 0.0
    return v


def _contacts(lay: dict, per_particle: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """About ``per_particle`` contacts per particle between near neighbours."""
    rng, x = lay["rng"], lay["x"]
    lo, hi = lay["box_lo"], lay["box_hi"]
    length = hi - lo
    shifted = x - lo
    boxsize = np.array([length[0], length[1], 4 * length[2]])
    tree = cKDTree(np.mod(shifted, boxsize), boxsize=boxsize)
    k = int(math.ceil(2 * per_particle)) + 1
    _, nb = tree.query(np.mod(shifted, boxsize), k=k)
    i = np.repeat(np.arange(len(x)), k - 1)
    j = nb[:, 1:].reshape(-1)
    keep = i < j
    pairs = np.unique(np.column_stack([i[keep], j[keep]]), axis=0)
    n_want = min(len(pairs), int(per_particle * len(x)))
    pairs = pairs[rng.choice(len(pairs), n_want, replace=False)]
    a, b = pairs[:, 0], pairs[:, 1]
    rij = x[a] - x[b]
    rij[:, :2] -= length[:2] * np.round(rij[:, :2] / length[:2])
    n = rij / np.linalg.norm(rij, axis=1)[:, None]
    fn = n * rng.uniform(0.1, 2.0, size=(len(a), 1))
    t = np.cross(n, rng.normal(size=n.shape))
    t /= np.linalg.norm(t, axis=1)[:, None]
    ft = t * rng.uniform(0.0, 0.5, size=(len(a), 1)) * np.linalg.norm(fn, axis=1)[:, None]
    return a, b, np.hstack([fn, ft])


def _write_rows(path: Path, header: str, table: np.ndarray, int_cols: int) -> None:
    fmt = " ".join(["%d"] * int_cols + ["%.7g"] * (table.shape[1] - int_cols))
    with open(path, "w") as f:
        f.write(header)
        np.savetxt(f, table, fmt=fmt)


def _box_text(lo: np.ndarray, hi: np.ndarray) -> str:
    return "".join(f"{lo[d]:.16g} {hi[d]:.16g}\n" for d in range(3))


def write_synthetic_run(directory: str | os.PathLike, n_particles: int = 20000,
                        n_snapshots: int = 100, contacts_per_particle: float = 3.0,
                        seed: int = 1, *, every_steps: int = 1000, dt: float = 1e-4,
                        theta_deg: float = 26.0) -> Path:
    """Write a synthetic run to ``directory``; returns the directory.

    Snapshots are ``every_steps`` apart; particles are advected with their velocities and
    wrapped through the periodic x, y faces between snapshots; contacts are recomputed.
    """
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    lay = _layout(n_particles, seed)
    lo, hi = lay["box_lo"], lay["box_hi"]
    ids = np.arange(1, n_particles + 1)
    v = _velocities(lay)
    for k in range(n_snapshots):
        step = k * every_steps
        x = lay["x"]
        head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{n_particles}\n"
                f"ITEM: BOX BOUNDS pp pp fm\n{_box_text(lo, hi)}ITEM: ATOMS {ATOM_COLUMNS}\n")
        table = np.column_stack([ids, lay["types"], lay["radius"], lay["mass"], x, v])
        _write_rows(out / f"dump.{step}", head, table, 2)
        a, b, f = _contacts(lay, contacts_per_particle)
        head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(a)}\n"
                f"ITEM: BOX BOUNDS pp pp fm\n{_box_text(lo, hi)}"
                f"ITEM: ENTRIES {CONTACT_COLUMNS}\n")
        _write_rows(out / f"contacts.{step}", head, np.column_stack([ids[a], ids[b], f]), 2)
        moved = x + v * every_steps * dt
        moved[:, :2] = lo[:2] + np.mod(moved[:, :2] - lo[:2], (hi - lo)[:2])
        moved[lay["types"] == 3] = x[lay["types"] == 3]
        lay["x"] = moved
    _write_manifest(out, lay, every_steps, dt, theta_deg)
    return out


def _write_manifest(out: Path, lay: dict, every_steps: int, dt: float, theta_deg: float) -> None:
    th = math.radians(theta_deg)
    (d1, d2), rho = lay["d"], lay["rho"]
    n1, n2, nb = lay["counts"]
    species = [
        {"label": "1", "types": [1], "diameter": d1, "density": rho,
         "mass": rho * math.pi / 6 * d1**3, "count": n1, "volume_fraction": 0.5},
        {"label": "2", "types": [2], "diameter": d2, "density": rho,
         "mass": rho * math.pi / 6 * d2**3, "count": n2, "volume_fraction": 0.5},
    ]
    manifest = {
        "granflow_version": "synthetic", "command_line": "benchmarks/synthetic.py",
        "engine": {"name": "synthetic", "version": "", "executable": ""},
        "parameters": {"theta": theta_deg, "size_ratio": 1.4}, "derived": {"dt": dt},
        "dt": dt, "theta_deg": theta_deg,
        "gravity": [math.sin(th), 0.0, -math.cos(th)],
        "box": {"lo": lay["box_lo"].tolist(), "hi": lay["box_hi"].tolist(),
                "periodic": [True, True, False]},
        "species": species,
        "boundary": {"types": [3], "count": nb, "diameter": 1.0, "density": rho,
                     "description": "synthetic frozen base layer"},
        "dumps": {"particles": "dump.*", "contacts": "contacts.*", "every_steps": every_steps,
                  "every_time": every_steps * dt},
    }
    (out / "manifest.json").write_text(json.dumps(manifest, indent=2))
