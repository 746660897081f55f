"""The public reader API: :func:`open_source` -> :class:`SnapshotSource` of snapshots.

::

    from granular_cg.io.stream import open_source
    src = open_source(["runs/s1.4/dump.*"])      # contacts.<step> beside, manifest.json
    src.type_map                                  # species and boundary atom types
    for snap in src:                              # one Snapshot in memory at a time
        ...
    refs = src.refs                               # picklable index: split over processes
    snap = src.read(refs[3])

A source streams: it holds an index of byte offsets (:class:`SnapshotRef`) and reads one
snapshot's bytes at a time. Formats: LAMMPS/LIGGGHTS text dumps (plain or ``.gz``, here),
MercuryDPM ``.data``/``.fstat``/``.restart`` (:mod:`granular_cg.io.mercury`) and anything
MDAnalysis reads (:mod:`granular_cg.io.mdanalysis`); ``format=`` forces one.
"""

from __future__ import annotations

import glob
import math
import os
import re
import warnings
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io import manifest as mf
from granular_cg.io.contacts import (
    ContactLayout,
    check_contacts,
    parse_contact_columns,
    read_contacts,
)
from granular_cg.io.lammps_dump import (
    BlockReader,
    Header,
    open_binary,
    parse_header,
    parse_table,
    scan_snapshots,
)
from granular_cg.io.snapshot import Contacts, Snapshot, TypeMap

FORMATS = ("auto", "lammps", "mercury", "mdanalysis")
MDANALYSIS_SUFFIXES = (".xtc", ".trr", ".dcd", ".gro", ".pdb", ".xyz", ".nc", ".ncdf", ".h5md",
                       ".tpr", ".psf", ".crd", ".mol2", ".trz", ".lammpsdata")


@dataclass(frozen=True)
class SnapshotRef:
    """Cheap, picklable address of one snapshot (and of its contacts).

    ``offset``/``end`` are byte offsets of the snapshot's ``ITEM: TIMESTEP`` and of the next
    one in the (decompressed) stream; ``index`` is its position within its file. Readers of
    other formats use ``offset`` for their own record number.
    """

    path: str
    offset: int
    end: int
    timestep: int
    time: float
    index: int
    contacts_path: str | None = None
    contacts_offset: int = 0
    contacts_end: int = 0
    contacts_index: int = 0


def natural_key(path: str) -> list:
    """Sort key ordering ``dump.2`` before ``dump.10`` (numbers compared as numbers)."""
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", path)]


def expand_paths(paths: Sequence[str | os.PathLike] | str, *, what: str = "dump") -> list[str]:
    """Expand glob patterns, drop duplicates, natural-sort; InputError if nothing matches."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    out: list[str] = []
    for p in paths:
        p = os.fspath(p)
        if glob.has_magic(p):
            hits = sorted(glob.glob(p), key=natural_key)
            if not hits:
                raise InputError(f"no {what} file matches the pattern", path=p)
            out.extend(hits)
        else:
            if not os.path.isfile(p):
                raise InputError(f"no such {what} file", path=p)
            out.append(p)
    seen: set[str] = set()
    unique = [p for p in out if not (p in seen or seen.add(p))]
    if len(unique) > 1 and all(glob.has_magic(os.fspath(p)) for p in paths):
        unique.sort(key=natural_key)
    return unique


def contact_indices(snap: Snapshot) -> tuple[np.ndarray, np.ndarray]:
    """Positions of each contact's ``id1`` and ``id2`` in the snapshot's particle arrays."""
    if snap.contacts is None or len(snap.contacts) == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    lut = np.full(int(snap.ids.max()) + 1, -1, dtype=np.int64)
    lut[snap.ids] = np.arange(len(snap.ids))
    return lut[snap.contacts.id1], lut[snap.contacts.id2]


class SnapshotSource:
    """Snapshots of one run, in time order, read one at a time.

    Subclasses implement :meth:`read`. ``refs`` is the index, ``type_map`` tells species
    and boundary, ``manifest`` is the run's manifest (or None).
    """

    format = "base"

    def __init__(self, refs: list[SnapshotRef], *, manifest: dict | None = None,
                 manifest_path: str | None = None, type_map: TypeMap | None = None,
                 inputs: Sequence[str] = (), contact_inputs: Sequence[str] = ()) -> None:
        self.refs = refs
        self.manifest = manifest
        self.manifest_path = manifest_path
        self._type_map = type_map
        self.inputs = list(inputs)
        self.contact_inputs = list(contact_inputs)

    @property
    def type_map(self) -> TypeMap:
        """Species and boundary atom types; InputError when the boundary is unknown."""
        if self._type_map is None:
            raise InputError(mf.NO_BOUNDARY_HELP,
                             path=self.inputs[0] if self.inputs else None)
        return self._type_map

    @property
    def has_contacts(self) -> bool:
        return any(r.contacts_path for r in self.refs)

    @property
    def times(self) -> np.ndarray:
        return np.array([r.time for r in self.refs], dtype=np.float64)

    @property
    def gravity(self) -> tuple[float, float, float] | None:
        return mf.manifest_gravity(self.manifest)

    def read(self, ref: SnapshotRef) -> Snapshot:  # pragma: no cover - abstract
        raise NotImplementedError

    def first(self) -> Snapshot:
        """The first snapshot (for box and grid defaults)."""
        if not self.refs:
            raise InputError("no snapshots", path=self.inputs[0] if self.inputs else None)
        return self.read(self.refs[0])

    def __iter__(self) -> Iterator[Snapshot]:
        for ref in self.refs:
            yield self.read(ref)

    def __len__(self) -> int:
        return len(self.refs)

    def check_types(self, snap: Snapshot) -> None:
        """InputError when a particle's type is neither a species nor a boundary type."""
        if self._type_map is None or len(snap) == 0:
            return
        known = {t for ts in self._type_map.species.values() for t in ts}
        known |= set(self._type_map.boundary)
        if snap.types.min() < 0:
            raise InputError(f"negative atom type {int(snap.types.min())}", path=snap.source,
                             where=snap.where())
        types = np.flatnonzero(np.bincount(snap.types))
        unknown = [int(t) for t in types if int(t) not in known]
        if unknown:
            raise InputError(f"atom type(s) {unknown} are neither species "
                             f"{dict(self._type_map.species)} nor boundary types "
                             f"{list(self._type_map.boundary)}: pass --species-types / "
                             f"--boundary-types", path=snap.source, where=snap.where())


# --------------------------------------------------------------------------------------------
# LAMMPS / LIGGGHTS text dumps
# --------------------------------------------------------------------------------------------

POSITION_SETS = (("x", "y", "z"), ("xu", "yu", "zu"), ("xs", "ys", "zs"), ("xsu", "ysu", "zsu"))
VELOCITY = ("vx", "vy", "vz")


class LammpsDumpSource(SnapshotSource):
    """LAMMPS/LIGGGHTS text dumps with optional contact dumps (``dump local``).

    Per-particle columns: ``id type``, positions (``x y z``, ``xu yu zu``, scaled ``xs ys zs``
    or ``xsu ysu zsu``), ``vx vy vz``; ``radius`` or ``diameter`` (else per-type diameters
    from the manifest); ``mass`` (else a ``density`` column, else per-type densities from
    the manifest, with m = rho 4/3 pi a^3).
    """

    format = "lammps"

    def __init__(self, refs: list[SnapshotRef], *, layout: ContactLayout | None = None,
                 **kwargs) -> None:
        super().__init__(refs, **kwargs)
        self.layout = layout
        self._diameter = mf.per_type_property(self.manifest, "diameter")
        self._density = mf.per_type_property(self.manifest, "density")
        self._particles = BlockReader()
        self._contacts = BlockReader()

    def read(self, ref: SnapshotRef) -> Snapshot:
        block = self._particles.read(ref.path, ref.offset, ref.end)
        header = parse_header(block, path=ref.path, index=ref.index)
        snap = self._snapshot(block, header, ref)
        self.check_types(snap)
        if ref.contacts_path is not None:
            snap.contacts = self._read_contacts(ref, snap)
        return snap

    def _snapshot(self, block: bytes, header: Header, ref: SnapshotRef) -> Snapshot:
        where = f"snapshot {ref.index} (timestep {header.timestep})"
        cols = header.columns
        pos = next((s for s in POSITION_SETS if set(s) <= set(cols)), None)
        missing = [c for c in ("id", "type") if c not in cols]
        if pos is None:
            missing.append("x y z (or xu yu zu, xs ys zs)")
        missing += [c for c in VELOCITY if c not in cols]
        size = "radius" if "radius" in cols else "diameter" if "diameter" in cols else None
        if size is None and not self._diameter:
            missing.append("radius or diameter (or per-type diameters in the manifest)")
        massc = "mass" if "mass" in cols else "density" if "density" in cols else None
        if massc is None and not self._density:
            missing.append("mass or density (or per-type densities in the manifest)")
        if missing:
            raise InputError(f"missing column(s) {', '.join(missing)} in 'ITEM: ATOMS "
                             f"{' '.join(cols)}'", path=ref.path, where=where)
        names = ["id", "type", *pos, *VELOCITY]  # type: ignore[misc]
        if size:
            names.append(size)
        if massc:
            names.append(massc)
        table = parse_table(block, header, {n: k for k, n in enumerate(names)},
                            path=ref.path, index=ref.index)
        ids = _integer_column(table[:, 0], "id", ref.path, where)
        types = _integer_column(table[:, 1], "type", ref.path, where)
        x = table[:, 2:5].copy()
        if pos[0].startswith("xs"):  # scaled coordinates
            x = header.box_lo + x * (header.box_hi - header.box_lo)
        v = table[:, 5:8].copy()
        k = 8
        if size:
            radius = table[:, k].copy()
            if size == "diameter":
                radius *= 0.5
            k += 1
        else:
            radius = self._per_type(self._diameter, types, "diameter", ref.path, where) / 2
        if massc == "mass":
            mass = table[:, k].copy()
        else:
            rho = (table[:, k] if massc == "density"
                   else self._per_type(self._density, types, "density", ref.path, where))
            mass = rho * (4.0 / 3.0 * math.pi) * radius**3
        _check_ids(ids, ref.path, where)
        return Snapshot(timestep=header.timestep, time=_time(header, ref), box_lo=header.box_lo,
                        box_hi=header.box_hi, periodic=header.periodic, ids=ids, types=types,
                        x=x, v=v, radius=radius, mass=mass, contacts=None, source=ref.path,
                        index=ref.index)

    @staticmethod
    def _per_type(table: dict[int, float], types: np.ndarray, what: str, path: str,
                  where: str) -> np.ndarray:
        lut = np.full(int(max([*table, int(types.max(initial=0))])) + 1, np.nan)
        for t, value in table.items():
            lut[t] = value
        out = lut[types]
        if np.isnan(out).any():
            t = int(types[np.isnan(out)][0])
            raise InputError(f"no {what} for atom type {t}: the dump has no {what} column and "
                             f"the manifest gives none for this type", path=path, where=where)
        return out

    def _read_contacts(self, ref: SnapshotRef, snap: Snapshot) -> Contacts:
        path = ref.contacts_path
        assert path is not None
        block = self._contacts.read(path, ref.contacts_offset, ref.contacts_end)
        header, contacts = read_contacts(block, path=path, index=ref.contacts_index,
                                         layout=self.layout)
        where = f"snapshot {ref.contacts_index} (timestep {header.timestep})"
        if header.timestep != snap.timestep:
            raise InputError(f"contact snapshot has timestep {header.timestep}, expected "
                             f"{snap.timestep}", path=path, where=where)
        check_contacts(contacts, _present(snap.ids), path=path, where=where)
        return contacts


def _time(header: Header, ref: SnapshotRef) -> float:
    return header.time if header.time is not None else ref.time


def _integer_column(values: np.ndarray, name: str, path: str, where: str) -> np.ndarray:
    out = values.astype(np.int64)
    bad = np.flatnonzero(out != values)
    if bad.size:
        raise InputError(f"column '{name}' must hold integers; atom row {bad[0] + 1} holds "
                         f"{values[bad[0]]!r}", path=path, where=where)
    return out


def _check_ids(ids: np.ndarray, path: str, where: str) -> None:
    if ids.size == 0:
        return
    if ids.min() < 0:
        raise InputError(f"negative particle id {int(ids.min())}", path=path, where=where)
    if ids.max() <= 16 * ids.size + (1 << 20):
        counts = np.bincount(ids)
        dup = np.flatnonzero(counts > 1)
    else:
        u, c = np.unique(ids, return_counts=True)
        dup = u[c > 1]
    if dup.size:
        raise InputError(f"particle id {int(dup[0])} appears more than once", path=path,
                         where=where)


def _present(ids: np.ndarray) -> np.ndarray:
    present = np.zeros(int(ids.max(initial=-1)) + 1, dtype=bool)
    present[ids] = True
    return present


# --------------------------------------------------------------------------------------------
# building the index
# --------------------------------------------------------------------------------------------


def _contacts_beside(dump: str) -> str | None:
    """``contacts.<step>`` beside ``dump.<step>`` (also with/without ``.gz``)."""
    d, name = os.path.split(dump)
    if "dump" not in name:
        return None
    base = name.replace("dump", "contacts", 1)
    stem = base[:-3] if base.endswith(".gz") else base
    for cand in (base, stem, stem + ".gz"):
        full = os.path.join(d, cand)
        if os.path.isfile(full):
            return full
    return None


def _index_particles(files: list[str], dt: float | None) -> list[SnapshotRef]:
    raw = [r for f in files for r in scan_snapshots(f)]
    raw.sort(key=lambda r: r.timestep)  # stable: file order, then position, breaks ties
    refs: list[SnapshotRef] = []
    seen: dict[int, tuple[str, int]] = {}
    for r in raw:
        if r.timestep in seen:
            p, i = seen[r.timestep]
            warnings.warn(f"{r.path}: snapshot {r.index}: timestep {r.timestep} already read "
                          f"from {p} snapshot {i}; skipping the repeat", stacklevel=3)
            continue
        seen[r.timestep] = (r.path, r.index)
        if r.time is None and dt is None:
            raise InputError("no ITEM: TIME in the dump and no time step known: pass --dt, or "
                             "put manifest.json (with 'dt') beside the dumps", path=r.path,
                             where=f"snapshot {r.index} (timestep {r.timestep})")
        time = r.time if r.time is not None else r.timestep * dt  # type: ignore[operator]
        refs.append(SnapshotRef(r.path, r.offset, r.end, r.timestep, float(time), r.index))
    return refs


def _attach_contacts(refs: list[SnapshotRef], files: list[str], *, auto: bool,
                     require: bool) -> list[SnapshotRef]:
    table: dict[int, tuple[str, int, int, int]] = {}
    for f in files:
        for r in scan_snapshots(f):
            if r.timestep not in table:
                table[r.timestep] = (r.path, r.offset, r.end, r.index)
    steps = {r.timestep for r in refs}
    orphans = sorted(set(table) - steps)
    if orphans:
        path, _, _, index = table[orphans[0]]
        raise InputError(f"contact snapshot with timestep {orphans[0]} has no particle "
                         f"snapshot among the dumps read", path=path,
                         where=f"snapshot {index} (timestep {orphans[0]})")
    if table or require:
        lacking = [r for r in refs if r.timestep not in table]
        if lacking:
            r = lacking[0]
            hint = ("expected contacts.<step> beside dump.<step>" if auto
                    else "no contact file of the pattern has this timestep")
            raise InputError(f"no contacts for this snapshot ({hint}); pass --contacts "
                             f"PATTERN, or --no-contacts to ignore contacts", path=r.path,
                             where=f"snapshot {r.index} (timestep {r.timestep})")
    out = []
    for r in refs:
        c = table.get(r.timestep)
        if c is None:
            out.append(r)
        else:
            out.append(SnapshotRef(r.path, r.offset, r.end, r.timestep, r.time, r.index,
                                   c[0], c[1], c[2], c[3]))
    return out


def _detect_format(files: list[str]) -> str:
    """LAMMPS text dumps by content (``ITEM:`` first), else by extension."""
    first = files[0]
    with open_binary(first) as f:
        if f.read(64).lstrip().startswith(b"ITEM:"):
            return "lammps"
    if re.search(r"\.(data|fstat|restart)(\.\d+)?$", first):
        return "mercury"
    if Path(first).suffix.lower() in MDANALYSIS_SUFFIXES:
        return "mdanalysis"
    return "lammps"


def open_source(paths: Sequence[str] | str, contacts: str | None = "auto",
                contact_columns: str | dict | None = None,
                manifest: str | dict | None = "auto", dt: float | None = None,
                species_types: str | None = None, boundary_types: str | None = None,
                require_contacts: bool = False, *, format: str = "auto",
                **reader_options) -> SnapshotSource:
    """Open dumps (files or glob patterns) as a :class:`SnapshotSource`.

    ``contacts``: ``"auto"`` (``contacts.<step>`` beside ``dump.<step>``; none found means
    no contacts unless ``require_contacts``), a glob pattern, or None. ``manifest``:
    ``"auto"`` (``manifest.json`` beside the first dump), a path, a dict or None. ``dt``
    overrides the manifest's time step (used where dumps lack ``ITEM: TIME``).
    ``format``: ``auto`` (by extension), ``lammps``, ``mercury``, ``mdanalysis``; further
    keyword options go to the MercuryDPM / MDAnalysis readers.
    """
    if format not in FORMATS:
        raise InputError(f"unknown format {format!r}: expected one of {', '.join(FORMATS)}")
    files = expand_paths(paths)
    fmt = _detect_format(files) if format == "auto" else format
    man, man_path = mf.load_manifest(manifest, beside=os.path.dirname(files[0]) or ".")
    if fmt == "mercury":
        from granular_cg.io.mercury import open_mercury

        return open_mercury(files, contacts=contacts, manifest=man, manifest_path=man_path,
                            species_types=species_types, boundary_types=boundary_types,
                            require_contacts=require_contacts, **reader_options)
    if fmt == "mdanalysis":
        from granular_cg.io.mdanalysis import open_mdanalysis

        return open_mdanalysis(files, manifest=man, manifest_path=man_path, dt=dt,
                               species_types=species_types, boundary_types=boundary_types,
                               **reader_options)
    if reader_options:
        raise TypeError(f"unexpected options for LAMMPS dumps: {sorted(reader_options)}")
    dt = dt if dt is not None else mf.manifest_dt(man)
    refs = _index_particles(files, dt)
    if contacts is None:
        cfiles: list[str] = []
    elif contacts == "auto":
        cfiles = [c for c in (_contacts_beside(f) for f in files) if c is not None]
        cfiles = list(dict.fromkeys(cfiles))
    else:
        cfiles = expand_paths([contacts], what="contact")
    refs = _attach_contacts(refs, cfiles, auto=contacts == "auto",
                            require=require_contacts)
    spec = contact_columns if contact_columns is not None else mf.manifest_contact_columns(man)
    layout = parse_contact_columns(spec)
    source = LammpsDumpSource(refs, layout=layout, manifest=man, manifest_path=man_path,
                              inputs=files, contact_inputs=cfiles)
    source._type_map = _type_map(source, man, man_path, species_types, boundary_types)
    return source


def _type_map(source: SnapshotSource, man: dict | None, man_path: str | None,
              species_types: str | None, boundary_types: str | None) -> TypeMap | None:
    need_present = species_types is None and not (man and man.get("species"))
    boundary_known = boundary_types is not None or (man is not None and "boundary" in man)
    present: set[int] = set()
    if need_present and boundary_known and source.refs:
        present = {int(t) for t in np.unique(source.first().types)}
    return mf.resolve_type_map(man, species_types, boundary_types, present, man_path)
