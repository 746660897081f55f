"""Small hand-made LAMMPS dump fixtures shared by the reader tests (no tests here)."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import numpy as np

BOX_LO = np.array([0.0, 0.0, -1.0])
BOX_HI = np.array([6.0, 4.0, 8.0])


def particles(n: int, seed: int = 0, *, n_base: int = 0) -> dict[str, np.ndarray]:
    """Columns of ``n`` particles (types 1, 2; the last ``n_base`` of type 3)."""
    rng = np.random.default_rng(seed)
    types = rng.integers(1, 3, n)
    types[n - n_base:] = 3
    radius = np.where(types == 2, 0.7, 0.5)
    return {
        "id": np.arange(1, n + 1) * 3,  # ids need not be 1..N
        "type": types,
        "radius": radius,
        "mass": 2.0 * radius**3,
        "x": rng.uniform(BOX_LO[0], BOX_HI[0], n),
        "y": rng.uniform(BOX_LO[1], BOX_HI[1], n),
        "z": rng.uniform(0, 5, n),
        "vx": rng.normal(size=n),
        "vy": rng.normal(size=n),
        "vz": rng.normal(size=n),
    }


def snapshot_text(timestep: int, cols: dict[str, np.ndarray], *, time: float | None = None,
                  order: list[str] | None = None, flags: str = "pp pp fm",
                  count: int | None = None, fmt: str = "%.17g") -> str:
    order = order or list(cols)
    n = len(next(iter(cols.values())))
    head = f"ITEM: TIMESTEP\n{timestep}\n"
    if time is not None:
        head += f"ITEM: TIME\n{time!r}\n"
    head += f"ITEM: NUMBER OF ATOMS\n{n if count is None else count}\n"
    head += f"ITEM: BOX BOUNDS {flags}\n"
    head += "".join(f"{BOX_LO[d]} {BOX_HI[d]}\n" for d in range(3))
    head += f"ITEM: ATOMS {' '.join(order)}\n"
    rows = []
    for k in range(n):
        vals = []
        for c in order:
            v = cols[c][k]
            vals.append(str(int(v)) if c in ("id", "type") else fmt % v)
        rows.append(" ".join(vals))
    return head + "\n".join(rows) + ("\n" if rows else "")


def contact_text(timestep: int, names: list[str], rows: np.ndarray, *,
                 int_cols: int = 2, time: float | None = None) -> str:
    head = f"ITEM: TIMESTEP\n{timestep}\n"
    if time is not None:
        head += f"ITEM: TIME\n{time!r}\n"
    head += f"ITEM: NUMBER OF ENTRIES\n{len(rows)}\n"
    head += "ITEM: BOX BOUNDS pp pp fm\n"
    head += "".join(f"{BOX_LO[d]} {BOX_HI[d]}\n" for d in range(3))
    head += f"ITEM: ENTRIES {' '.join(names)}\n"
    lines = [" ".join(str(int(v)) if c < int_cols else repr(float(v)) for c, v in enumerate(r))
             for r in rows]
    return head + "".join(line + "\n" for line in lines)


def write(path: Path, text: str) -> Path:
    path = Path(path)
    if path.suffix == ".gz":
        with gzip.open(path, "wt") as f:
            f.write(text)
    else:
        path.write_text(text)
    return path


def manifest(directory: Path, *, dt: float = 0.001, **extra) -> dict:
    man = {
        "dt": dt, "theta_deg": 26.0, "gravity": [0.438, 0.0, -0.899],
        "species": [{"label": "1", "types": [1], "diameter": 1.0, "density": 1.9},
                    {"label": "2", "types": [2], "diameter": 1.4, "density": 1.9}],
        "boundary": {"types": [3], "diameter": 1.0, "density": 1.9},
    }
    man.update(extra)
    (Path(directory) / "manifest.json").write_text(json.dumps(man))
    return man
