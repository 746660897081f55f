"""LAMMPS binary dumps (``dump custom ... dump.*.bin``), read as the text dumps they encode.

A binary snapshot is (as LAMMPS's ``DumpCustom::header_binary`` writes it and its
``tools/binary2txt`` reads it): since LAMMPS 2021, a negative int64 -L and a magic string of L
bytes (``DUMPCUSTOM``), an int32 endian flag (1) and an int32 revision; then the int64
timestep, the int64 number of atoms, the int32 triclinic flag, six int32 boundary codes, the
box bounds (6 doubles, 9 when triclinic), the int32 number of values per atom; from revision
2 on the units (int32 length and its bytes), a time flag byte and the time (a double when
set), the column names (int32 length and its bytes); the int32 number of chunks (one per
processor) and each chunk's int32 count of doubles followed by them.

:func:`scan` indexes the snapshots of a file by byte offset; :func:`text_block` turns one
into the text of the same snapshot (numbers printed with 17 significant digits, so they read
back exactly), which the text reader then parses: one reader for both.
"""

from __future__ import annotations

import io
import os
import struct

import numpy as np

from granular_cg.errors import InputError

MAGIC = b"DUMPCUSTOM"
_BOUNDARY = {0: "p", 1: "f", 2: "s", 3: "m"}


def is_binary_dump(path: str | os.PathLike) -> bool:
    """A LAMMPS binary custom dump of the current format (magic string after -len)."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(8 + len(MAGIC))
    except OSError:
        return False
    return len(head) == 8 + len(MAGIC) and struct.unpack("<q", head[:8])[0] == -len(MAGIC) \
        and head[8:] == MAGIC


class _Cursor:
    def __init__(self, data: memoryview | bytes, path: str, pos: int = 0) -> None:
        self.data, self.path, self.pos = data, path, pos

    def take(self, fmt: str) -> tuple:
        size = struct.calcsize(fmt)
        if self.pos + size > len(self.data):
            raise InputError(f"binary dump ends inside a snapshot (byte {self.pos} of "
                             f"{len(self.data)})", path=self.path)
        out = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return out

    def text(self) -> str:
        (n,) = self.take("<i")
        raw = self.take(f"<{n}s")[0] if n > 0 else b""
        return raw.decode("ascii", "replace")


def _header(cur: _Cursor) -> dict:
    (first,) = cur.take("<q")
    if first >= 0:
        raise InputError("a binary dump of LAMMPS's format before 2021 (no magic string, no "
                         "column names): convert it with LAMMPS's tools/binary2txt",
                         path=cur.path)
    magic = cur.take(f"<{-first}s")[0]
    if magic != MAGIC:
        raise InputError(f"binary dump of kind {magic!r}: only custom dumps are read",
                         path=cur.path)
    endian, revision = cur.take("<ii")
    if endian != 1:
        raise InputError("binary dump written on a machine of the other byte order",
                         path=cur.path)
    step, natoms, triclinic = cur.take("<qqi")
    if triclinic:
        raise InputError("a triclinic binary dump: only orthogonal boxes are read",
                         path=cur.path)
    boundary = cur.take("<6i")
    box = cur.take("<6d")
    (size_one,) = cur.take("<i")
    units, time, columns = None, None, None
    if revision > 1:
        units = cur.text() or None
        (flag,) = cur.take("<b")
        if flag:
            (time,) = cur.take("<d")
        columns = cur.text().split()
    if not columns or len(columns) != size_one:
        raise InputError(f"binary dump without the names of its {size_one} columns "
                         f"(revision {revision})", path=cur.path)
    return {"step": step, "natoms": natoms, "triclinic": triclinic, "boundary": boundary,
            "box": box, "size_one": size_one, "units": units, "time": time,
            "columns": columns}


def _skip_chunks(cur: _Cursor) -> None:
    (nchunk,) = cur.take("<i")
    for _ in range(nchunk):
        (n,) = cur.take("<i")
        cur.pos += 8 * n
        if cur.pos > len(cur.data):
            raise InputError("binary dump ends inside a snapshot's values", path=cur.path)


def scan(path: str | os.PathLike) -> list[tuple[int, int, int, float | None]]:
    """(offset, end, timestep, time) of every snapshot of a binary dump."""
    path = os.fspath(path)
    with open(path, "rb") as fh:
        data = fh.read()
    cur, out = _Cursor(memoryview(data), path), []
    while cur.pos < len(data):
        start = cur.pos
        head = _header(cur)
        _skip_chunks(cur)
        out.append((start, cur.pos, head["step"], head["time"]))
    return out


def text_block(path: str, offset: int, end: int) -> bytes:
    """The snapshot at bytes [offset, end) of a binary dump, as LAMMPS's text dump of it."""
    with open(path, "rb") as fh:
        fh.seek(offset)
        data = fh.read(end - offset)
    cur = _Cursor(data, path)
    head = _header(cur)
    (nchunk,) = cur.take("<i")
    parts = []
    for _ in range(nchunk):
        (n,) = cur.take("<i")
        parts.append(np.frombuffer(data, "<f8", n, cur.pos))
        cur.pos += 8 * n
    values = np.concatenate(parts) if parts else np.zeros(0)
    rows = values.reshape(-1, head["size_one"])
    if len(rows) != head["natoms"]:
        raise InputError(f"binary snapshot at timestep {head['step']} holds {len(rows)} "
                         f"atoms, its header says {head['natoms']}", path=path)
    b = [_BOUNDARY.get(k, "p") for k in head["boundary"]]
    box = head["box"]
    out = io.StringIO()
    out.write(f"ITEM: TIMESTEP\n{head['step']}\n")
    if head["time"] is not None:
        out.write(f"ITEM: TIME\n{head['time']!r}\n")
    out.write(f"ITEM: NUMBER OF ATOMS\n{len(rows)}\n")
    out.write(f"ITEM: BOX BOUNDS {b[0]}{b[1]} {b[2]}{b[3]} {b[4]}{b[5]}\n")
    for k in range(3):
        out.write(f"{box[2 * k]!r} {box[2 * k + 1]!r}\n")
    out.write("ITEM: ATOMS " + " ".join(head["columns"]) + "\n")
    np.savetxt(out, rows, fmt="%.17g")
    return out.getvalue().encode("ascii")
