"""MercuryDPM output as a :class:`~granular_cg.io.source.SnapshotSource`.

So that MercuryDPM users can coarse-grain with granflow, and granflow can be compared with
MercuryCG on identical input. Files (``NAME.data`` or ``NAME.data.0000``, ``NAME.0001``...):

- ``.data``: per snapshot a line ``N time xmin ymin zmin xmax ymax zmax``, then N lines
  ``x y z vx vy vz radius q1 q2 q3 omx omy omz xi`` (3D), ``xi`` the species index;
- ``.fstat`` (contacts): per snapshot three comment lines (``# time N``, ``# ...``,
  ``# ...``), then a line per contact and side ``time i j cx cy cz delta deltat fn ft nx ny
  nz tx ty tz``: particle indices i, j (walls j < 0), contact point c, overlap, normal and
  tangential force magnitudes and unit vectors; the force on i due to j is fn n + ft t with
  n pointing from j to i. A particle-particle contact appears once per non-fixed side; the
  reader keeps it once. Periodic ghost partners (j >= N) are mapped back to their real
  particle through x_j = c - (a_j - delta/2) n. Wall contacts are dropped (a
  :class:`~granular_cg.io.snapshot.Contacts` pairs particles only), with a warning.
- ``.restart`` (optional but recommended): domain ``xMin .. zMax``, ``timeStep``,
  ``gravity``, species densities (``... id K density RHO ...``), periodic boundaries
  (``PeriodicBoundary ... normal nx ny nz``) and fixed particles (``invMass 0``).

Particle ids are the 0-based indices of the ``.data`` rows; atom types are ``xi + 1``
(species index + 1), fixed particles (from the restart) get type 0, the boundary type.
Masses are rho_species 4/3 pi a^3 (densities from the restart, or ``density=``).
"""

from __future__ import annotations

import math
import mmap
import os
import re
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io import manifest as mf
from granular_cg.io.formats import DumpFormat, OpenRequest, ReaderOption, parse_per_type
from granular_cg.io.lammps_dump import BlockReader, Header, is_gzip, parse_table
from granular_cg.io.snapshot import Contacts, Snapshot, TypeMap
from granular_cg.io.source import SnapshotRef, SnapshotSource, expand_paths, natural_key
from granular_cg.jitstart import njit

DATA_COLUMNS = ["x", "y", "z", "vx", "vy", "vz", "radius", "q1", "q2", "q3",
                "omx", "omy", "omz", "xi"]
FSTAT_COLUMNS = ["time", "i", "j", "cx", "cy", "cz", "delta", "deltat", "fn", "ft",
                 "nx", "ny", "nz", "tx", "ty", "tz"]
BOUNDARY_TYPE = 0
_KIND = re.compile(r"\.(data|fstat|restart)(\.\d+)?$")


@dataclass
class RestartInfo:
    """What granflow needs from a MercuryDPM ``.restart`` file."""

    path: str | None = None
    box_lo: np.ndarray | None = None
    box_hi: np.ndarray | None = None
    dt: float | None = None
    gravity: tuple[float, float, float] | None = None
    densities: list[float] = field(default_factory=list)
    periodic: tuple[bool, bool, bool] = (False, False, False)
    fixed: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))


def _after(tokens: list[str], key: str, count: int = 1) -> list[str] | None:
    try:
        k = tokens.index(key)
    except ValueError:
        return None
    return tokens[k + 1: k + 1 + count]


def read_restart(path: str | os.PathLike) -> RestartInfo:
    """Domain, time step, gravity, species densities, periodicity, fixed particles."""
    path = os.fspath(path)
    info = RestartInfo(path=path)
    periodic = [False, False, False]
    fixed: list[int] = []
    section = None
    particle = 0
    try:
        lines = Path(path).read_text().splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"cannot read the MercuryDPM restart file: {exc}", path=path) from None
    for lineno, line in enumerate(lines, 1):
        tok = line.split()
        if not tok:
            continue
        try:
            if tok[0] in ("Species", "Particles", "Walls", "Boundaries", "Interactions"):
                section = tok[0]
                continue
            if "xMin" in tok:
                lo = [float(_after(tok, k)[0]) for k in ("xMin", "yMin", "zMin")]
                hi = [float(_after(tok, k)[0]) for k in ("xMax", "yMax", "zMax")]
                info.box_lo, info.box_hi = np.array(lo), np.array(hi)
            if tok[0] == "timeStep":
                info.dt = float(tok[1])
            if "gravity" in tok:
                g = [float(v) for v in _after(tok, "gravity", 3)]
                info.gravity = (g[0], g[1], g[2])
            if section == "Species" and "density" in tok and "MixedSpecies" not in tok[0]:
                info.densities.append(float(_after(tok, "density")[0]))
            if tok[0] == "PeriodicBoundary" and "normal" in tok:
                normal = np.abs([float(v) for v in _after(tok, "normal", 3)])
                periodic[int(np.argmax(normal))] = True
            if section == "Particles" and "radius" in tok:
                inv = _after(tok, "invMass")
                if inv is not None and float(inv[0]) == 0.0:
                    fixed.append(particle)
                particle += 1
        except (TypeError, ValueError, IndexError):
            raise InputError(f"line {lineno}: cannot read {' '.join(tok[:4])!r}...: expected "
                             f"MercuryDPM restart key/value pairs", path=path) from None
    info.periodic = (periodic[0], periodic[1], periodic[2])
    info.fixed = np.array(fixed, dtype=np.int64)
    return info


@njit(cache=True, nogil=True)
def _skip_lines(buf, start, nlines):
    """Position after ``nlines`` newlines from ``start`` (-1 - lines found if EOF first)."""
    p = start
    n = buf.shape[0]
    for k in range(nlines):
        while p < n and buf[p] != 10:
            p += 1
        if p >= n:
            return -1 - k
        p += 1
    return p


def _mapped(path: str):
    if is_gzip(path):
        raise InputError("compressed MercuryDPM files are not supported: decompress them "
                         "first (gunzip)", path=path)
    f = open(path, "rb")
    if os.path.getsize(path) == 0:
        f.close()
        raise InputError("empty file", path=path)
    return f, mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)


def scan_data(path: str) -> list[tuple[int, int, float, int]]:
    """``(offset, end, time, N)`` of each snapshot of a ``.data`` file."""
    f, mm = _mapped(path)
    buf = np.frombuffer(mm, dtype=np.uint8)
    try:
        out = []
        pos, size = 0, len(mm)
        while pos < size:
            e = mm.find(b"\n", pos)
            e = size if e < 0 else e
            tok = mm[pos:e].split()
            k = len(out)
            if not tok:
                pos = e + 1
                continue
            if len(tok) != 8:
                raise InputError(f"snapshot {k} header (line '{mm[pos:e][:60].decode()}') has "
                                 f"{len(tok)} values, expected 8 (N time xmin ymin zmin xmax "
                                 f"ymax zmax: a 3D MercuryDPM .data file)", path=path)
            try:
                n, time = int(tok[0]), float(tok[1])
            except ValueError:
                raise InputError(f"snapshot {k} header: expected 'N time ...', found "
                                 f"{mm[pos:e][:60]!r}", path=path) from None
            nxt = _skip_lines(buf, e + 1, n) if e < size else -1
            if nxt < 0:
                raise InputError(f"truncated snapshot: the header announces {n} particles, "
                                 f"the file ends after {-1 - nxt}", path=path,
                                 where=f"snapshot {k} (time {time:g})")
            out.append((pos, nxt, time, n))
            pos = nxt
        return out
    finally:
        del buf  # release the view before closing the map
        mm.close()
        f.close()


def scan_fstat(path: str) -> list[tuple[int, int, float]]:
    """``(offset, end, time)`` of each block (comment lines ``# time ...``, then contacts)."""
    f, mm = _mapped(path)
    try:
        size = len(mm)
        comments = [0] if mm[:1] == b"#" else []
        pos = mm.find(b"\n#")
        while pos >= 0:
            comments.append(pos + 1)
            pos = mm.find(b"\n#", pos + 1)
        is_comment = set(comments)
        starts = [c for c in comments
                  if c == 0 or (mm.rfind(b"\n", 0, c - 1) + 1) not in is_comment]
        blocks = []
        for k, s in enumerate(starts):
            end = starts[k + 1] if k + 1 < len(starts) else size
            e = mm.find(b"\n", s)
            first = mm[s: size if e < 0 else e].lstrip(b"#").split()
            try:
                time = float(first[0].rstrip(b","))
            except (IndexError, ValueError):
                raise InputError(f"block {k}: expected '# time ...' as first comment line, "
                                 f"found {mm[s:s + 60]!r}", path=path) from None
            blocks.append((s, end, time))
        if not blocks:
            raise InputError("no '# time' comment lines: not a MercuryDPM .fstat file",
                             path=path)
        return blocks
    finally:
        mm.close()
        f.close()


def _sibling(data: str, kind: str) -> str | None:
    """``NAME.fstat[.NNNN]`` / ``NAME.restart`` beside ``NAME.data[.NNNN]``."""
    m = _KIND.search(data)
    if m is None:
        return None
    stem, counter = data[: m.start()], m.group(2) or ""
    for cand in (f"{stem}.{kind}{counter}", f"{stem}.{kind}"):
        if os.path.isfile(cand):
            return cand
    return None


class MercurySource(SnapshotSource):
    """MercuryDPM ``.data`` (+ ``.fstat``, ``.restart``) snapshots."""

    format = "mercury"

    def __init__(self, refs: list[SnapshotRef], *, restart: RestartInfo,
                 density: float | dict[int, float] | None = None, **kwargs) -> None:
        super().__init__(refs, **kwargs)
        self.restart = restart
        if density is None:
            self.densities = {k: rho for k, rho in enumerate(restart.densities)}
        elif isinstance(density, dict):
            self.densities = {int(k): float(v) for k, v in density.items()}
        else:  # one density for every species
            self.densities = {-1: float(density)}
        self._data = BlockReader()
        self._fstat = BlockReader()
        self._warned_walls = False

    @property
    def gravity(self) -> tuple[float, float, float] | None:
        return mf.manifest_gravity(self.manifest) or self.restart.gravity

    def read(self, ref: SnapshotRef) -> Snapshot:
        block = self._data.read(ref.path, ref.offset, ref.end)
        where = f"snapshot {ref.index} (time {ref.time:g})"
        first = block.find(b"\n")
        head = block[:first].split()
        n = int(head[0])
        lo = np.array([float(v) for v in head[2:5]])
        hi = np.array([float(v) for v in head[5:8]])
        if self.restart.box_lo is not None:
            lo, hi = self.restart.box_lo.copy(), self.restart.box_hi.copy()
        header = Header(ref.timestep, ref.time, n, lo, hi, self.restart.periodic,
                        DATA_COLUMNS, first + 1)
        want = {c: k for k, c in enumerate(["x", "y", "z", "vx", "vy", "vz", "radius", "xi"])}
        table = parse_table(block, header, want, path=ref.path, index=ref.index,
                            what="particle")
        xi = table[:, 7]
        species = np.rint(xi).astype(np.int64)
        if np.any(species != xi) or species.min(initial=0) < 0:
            raise InputError("the last column (xi, the species index) must hold non-negative "
                             "integers", path=ref.path, where=where)
        radius = table[:, 6].copy()
        rho = np.full(n, self.densities.get(-1, np.nan))
        for s, value in self.densities.items():
            if s >= 0:
                rho[species == s] = value
        if np.isnan(rho).any():
            s = int(species[np.isnan(rho)][0])
            raise InputError(f"no density for species {s}: give the .restart file beside the "
                             f".data, or density=", path=ref.path, where=where)
        types = species + 1
        fixed = self.restart.fixed[self.restart.fixed < n]
        types[fixed] = BOUNDARY_TYPE
        snap = Snapshot(timestep=ref.timestep, time=ref.time, box_lo=lo, box_hi=hi,
                        periodic=self.restart.periodic, ids=np.arange(n, dtype=np.int64),
                        types=types, x=table[:, 0:3].copy(), v=table[:, 3:6].copy(),
                        radius=radius, mass=rho * (4.0 / 3.0 * math.pi) * radius**3,
                        contacts=None, source=ref.path, index=ref.index)
        self.check_types(snap)
        if ref.contacts_path is not None:
            snap.contacts = self._contacts(ref, snap)
        return snap

    def _contacts(self, ref: SnapshotRef, snap: Snapshot) -> Contacts:
        path = ref.contacts_path
        assert path is not None
        block = self._fstat.read(path, ref.contacts_offset, ref.contacts_end)
        text = block[:-1]  # without the reader's NUL sentinel
        where = f"block {ref.contacts_index} (time {ref.time:g})"
        body = 0
        while block[body:body + 1] == b"#":  # the block's comment lines
            e = block.find(b"\n", body)
            body = len(block) if e < 0 else e + 1
        rows = text.count(b"\n", body) + (0 if text.endswith(b"\n") or body >= len(text)
                                          else 1)
        header = Header(ref.timestep, ref.time, rows, snap.box_lo, snap.box_hi, snap.periodic,
                        FSTAT_COLUMNS, body)
        want = {c: k for k, c in enumerate(["i", "j", "cx", "cy", "cz", "delta", "fn", "ft",
                                             "nx", "ny", "nz", "tx", "ty", "tz"])}
        t = parse_table(block, header, want, path=path, index=ref.contacts_index,
                        what="contact")
        i, j = t[:, 0].astype(np.int64), t[:, 1].astype(np.int64)
        n = len(snap)
        walls = j < 0
        if walls.any() and not self._warned_walls:
            warnings.warn(f"{path}: {int(walls.sum())} particle-wall contacts in {where} "
                          f"dropped: contacts pair particles only", stacklevel=2)
            self._warned_walls = True
        keep = ~walls
        t, i, j = t[keep], i[keep], j[keep]
        if np.any(i >= n) or np.any(i < 0):
            k = int(np.flatnonzero((i >= n) | (i < 0))[0])
            raise InputError(f"contact row names particle i = {i[k]}, but the .data snapshot "
                             f"has {n} particles", path=path, where=where)
        normal, tangent = t[:, 8:11], t[:, 11:14]
        force = t[:, 6:7] * normal + t[:, 7:8] * tangent
        ghosts = np.flatnonzero(j >= n)
        if ghosts.size:
            j[ghosts] = _resolve_ghosts(snap, t[ghosts, 2:5], normal[ghosts], t[ghosts, 5],
                                        path=path, where=where)
        lo, hi = np.minimum(i, j), np.maximum(i, j)
        _, first = np.unique(lo * np.int64(n) + hi, return_index=True)
        first.sort()
        return Contacts(id1=i[first], id2=j[first], force=force[first], source=path)


def _resolve_ghosts(snap: Snapshot, c: np.ndarray, n: np.ndarray, delta: np.ndarray, *,
                    path: str, where: str) -> np.ndarray:
    """Real particle index of each periodic ghost partner: x_j = c - (a_j - delta/2) n."""
    from scipy.spatial import cKDTree

    length = snap.box_hi - snap.box_lo
    periodic = np.array(snap.periodic)
    extent = np.where(periodic, length, 0.0)
    span = np.ptp(np.vstack([snap.x, c]), axis=0) + 10 * snap.radius.max(initial=1.0)
    box = np.where(periodic, length, 4 * span + 1.0)

    def wrap(x: np.ndarray) -> np.ndarray:
        y = x - snap.box_lo
        y[:, periodic] = np.mod(y[:, periodic], length[periodic])
        y[:, ~periodic] += 2 * span[~periodic]
        return np.mod(y, box)

    tree = cKDTree(wrap(snap.x.copy()), boxsize=box)
    best = np.full(len(c), -1, dtype=np.int64)
    best_d = np.full(len(c), np.inf)
    for radius in np.unique(snap.radius):
        guess = wrap(c - (radius - delta / 2)[:, None] * n)
        d, k = tree.query(guess)
        ok = (np.abs(snap.radius[k] - radius) <= 1e-9 * radius) & (d < best_d)
        best[ok], best_d[ok] = k[ok], d[ok]
    tol = 1e-3 * snap.radius.max(initial=1.0) + 1e-9 * float(np.max(extent, initial=1.0))
    bad = np.flatnonzero(best_d > tol)
    if bad.size:
        raise InputError(f"a contact partner index is beyond the {len(snap)} particles of the "
                         f"snapshot and no periodic image of a particle sits at its position "
                         f"(contact point {c[bad[0]].tolist()})", path=path, where=where)
    return best


def open_mercury(request: OpenRequest, *, restart: str | None = "auto",
                 density: float | dict | None = None) -> MercurySource:
    """Open MercuryDPM ``.data`` files (``.fstat``/``.restart`` given: their ``.data``)."""
    contacts = request.contacts
    data_files = []
    for f in request.files:
        m = _KIND.search(f)
        if m is not None and m.group(1) != "data":
            sib = _sibling(f, "data")
            if sib is None:
                raise InputError("no .data file beside this MercuryDPM file", path=f)
            f = sib
        data_files.append(f)
    data_files = sorted(dict.fromkeys(data_files), key=natural_key)
    info = RestartInfo()
    if restart == "auto":
        rpath = _sibling(data_files[0], "restart")
        if rpath is not None:
            info = read_restart(rpath)
    elif restart is not None:
        info = read_restart(restart)
    dt = info.dt
    refs: list[SnapshotRef] = []
    fstat_files: list[str] = []
    if contacts == "auto":
        fstat_files = [s for s in (_sibling(f, "fstat") for f in data_files) if s]
    elif contacts is not None:
        fstat_files = expand_paths([contacts], what="fstat")
    blocks = [(p, k, s, e, t) for p in dict.fromkeys(fstat_files)
              for k, (s, e, t) in enumerate(scan_fstat(p))]
    counter = 0
    for f in data_files:
        for k, (off, end, time, _) in enumerate(scan_data(f)):
            step = int(round(time / dt)) if dt else counter
            counter += 1
            match = [b for b in blocks if math.isclose(b[4], time, rel_tol=1e-9, abs_tol=1e-12)]
            if match:
                p, bk, s, e, _ = match[0]
                refs.append(SnapshotRef(f, off, end, step, time, k, p, s, e, bk))
            else:
                refs.append(SnapshotRef(f, off, end, step, time, k))
    refs.sort(key=lambda r: r.time)
    times = [r.time for r in refs]
    orphan = [b for b in blocks
              if not any(math.isclose(b[4], t, rel_tol=1e-9, abs_tol=1e-12) for t in times)]
    if orphan:
        raise InputError(f"fstat block at time {orphan[0][4]:g} has no .data snapshot",
                         path=orphan[0][0], where=f"block {orphan[0][1]}")
    if (blocks or request.require_contacts) and any(r.contacts_path is None for r in refs):
        r = next(r for r in refs if r.contacts_path is None)
        raise InputError("no .fstat contacts for this snapshot", path=r.path,
                         where=f"snapshot {r.index} (time {r.time:g})")
    source = MercurySource(refs, restart=info, density=density, manifest=request.manifest,
                           manifest_path=request.manifest_path, inputs=data_files,
                           contact_inputs=list(dict.fromkeys(fstat_files)))
    return source.with_type_map(_type_map(source, info, request))


def _type_map(source: MercurySource, info: RestartInfo,
              request: OpenRequest) -> TypeMap | None:
    if (request.species_types is not None or request.boundary_types is not None
            or request.manifest is not None):
        return mf.resolve_type_map(request.manifest, request.species_types,
                                   request.boundary_types, source.present_types())
    if info.path is None:
        return None  # boundary unknown: refuse until told
    n_species = max(1, len(info.densities))
    species = {str(k + 1): (k + 1,) for k in range(n_species)}
    density = {str(k + 1): rho for k, rho in enumerate(info.densities)}
    boundary = (BOUNDARY_TYPE,) if info.fixed.size else ()
    return TypeMap(species=species, boundary=boundary, intrinsic_density=density)


def can_open(path: str) -> bool:
    """MercuryDPM output by its name: ``NAME.data``, ``.fstat``, ``.restart`` (``.0001`` ...)."""
    return _KIND.search(path) is not None


FORMAT = DumpFormat(
    name="mercury",
    summary="MercuryDPM .data (particles), .fstat (contacts) and .restart (species, domain)",
    can_open=can_open,
    open=open_mercury,
    options=(
        ReaderOption("restart", "MercuryDPM: the .restart file with species and domain.",
                     metavar="PATH|auto", default="auto"),
        ReaderOption("density", "MDAnalysis/MercuryDPM: intrinsic density (mass from radius).",
                     metavar="RHO|TYPE:RHO,...",
                     parse=lambda text: parse_per_type(text, "density")),
    ),
    priority=20,
)
