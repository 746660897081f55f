"""LIGGGHTS ``dump custom/vtk`` files (legacy ASCII VTK polydata, one snapshot a file), read
as the text dumps they hold.

LIGGGHTS writes the particles as the points of a ``POLYDATA`` with a ``FIELD`` of per-point
arrays named after the dumped quantities (``id``, ``type``, ``mass``, ``radius``, ``v`` with
three components, ``f_force_ID[1-3]``, ...). A file holds neither its timestep nor the box:
both come from the run's log beside it (:mod:`granular_cg.io.rundir`): the timestep from the
dump command's file pattern (``*``), the box from ``create_box``'s block region and the
``boundary`` command. :func:`text_block` gives the snapshot as LAMMPS's text dump of it, which
the text reader parses.
"""

from __future__ import annotations

import functools
import io
import os
import re
from pathlib import Path

import numpy as np

from granular_cg.errors import InputError

MAGIC = b"# vtk DataFile"
#: VTK array names -> the dump columns they hold (component k of a vector: [k])
_VECTORS = {"v": ("vx", "vy", "vz"), "f": ("fx", "fy", "fz"), "omega":
            ("omegax", "omegay", "omegaz"), "i": ("ix", "iy", "iz")}


def is_vtk(path: str | os.PathLike) -> bool:
    try:
        with open(path, "rb") as fh:
            return fh.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


def _arrays(path: str) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """The points and the named point arrays of a legacy ASCII VTK polydata file."""
    words = Path(path).read_text(errors="replace").split()
    if "BINARY" in words[:12]:
        raise InputError("a binary VTK file: dump custom/vtk with a .vtk name in ASCII is "
                         "read", path=path)
    try:
        k = words.index("POINTS")
        n = int(words[k + 1])
        points = np.array(words[k + 3:k + 3 + 3 * n], dtype=np.float64).reshape(n, 3)
        k = words.index("FIELD", k)
        narrays, k = int(words[k + 2]), k + 3
        out: dict[str, np.ndarray] = {}
        for _ in range(narrays):
            name, ncomp, count = words[k], int(words[k + 1]), int(words[k + 2])
            k += 4
            out[name] = np.array(words[k:k + ncomp * count], dtype=np.float64).reshape(
                count, ncomp)
            k += ncomp * count
    except (ValueError, IndexError):
        raise InputError("not a LIGGGHTS dump custom/vtk file: expected POINTS and a FIELD of "
                         "point arrays", path=path) from None
    return points, out


def _columns(arrays: dict[str, np.ndarray]) -> tuple[list[str], list[np.ndarray]]:
    names, cols = [], []
    for name, values in arrays.items():
        if values.shape[1] == 1:
            names.append(name)
            cols.append(values[:, 0])
            continue
        m = re.fullmatch(r"(.+)\[(\d+)-(\d+)\]", name)
        parts = (_VECTORS.get(name) or ([f"{m.group(1)}[{j}]" for j in range(
            int(m.group(2)), int(m.group(3)) + 1)] if m else
            [f"{name}[{j + 1}]" for j in range(values.shape[1])]))
        names += list(parts)
        cols += [values[:, j] for j in range(values.shape[1])]
    return names, cols


@functools.lru_cache(maxsize=16)
def _run(folder: str):
    from granular_cg.io import rundir

    log = rundir.find_log(folder)
    return None if log is None else rundir.read_run_directory(log)


def step_of(path: str) -> int:
    """The timestep of a custom/vtk file, from its dump command's file pattern."""
    rd = _run(os.path.dirname(os.path.abspath(path)))
    hit = rd.dump_of(path) if rd is not None else None
    if hit is None:
        raise InputError("a dump custom/vtk file holds no timestep: the run's log (or deck) "
                         "beside it, with the dump command that wrote it, is needed", path=path)
    pattern = os.path.basename(hit[0].args[4])
    rx = re.escape(pattern).replace(r"\*", r"(\d+)").replace("%", r"\d+")
    m = re.fullmatch(rx, os.path.basename(path))
    if m is None or not m.groups():
        raise InputError(f"the file name does not carry the step of its pattern {pattern}",
                         path=path)
    return int(m.group(1))


def text_block(path: str) -> bytes:
    """The snapshot of a custom/vtk file as LAMMPS's text dump of it (box from the log)."""
    rd = _run(os.path.dirname(os.path.abspath(path)))
    if rd is None or rd.box is None:
        raise InputError("a dump custom/vtk file holds no box: the run's log with create_box "
                         "on a block region is needed beside it", path=path)
    points, arrays = _arrays(path)
    names, cols = _columns(arrays)
    table = np.column_stack([points, *cols]) if cols else points
    out = io.StringIO()
    flags = " ".join(b * 2 if len(b) == 1 else b for b in rd.boundary)
    out.write(f"ITEM: TIMESTEP\n{step_of(path)}\nITEM: NUMBER OF ATOMS\n{len(points)}\n")
    out.write(f"ITEM: BOX BOUNDS {flags}\n")
    for k in range(3):
        out.write(f"{rd.box[0][k]!r} {rd.box[1][k]!r}\n")
    out.write("ITEM: ATOMS x y z " + " ".join(names) + "\n")
    np.savetxt(out, table, fmt="%.17g")
    return out.getvalue().encode("ascii")
