"""Any trajectory MDAnalysis reads, as a :class:`~granular_cg.io.source.SnapshotSource`.

::

    src = open_source(["traj.trr"], format="mdanalysis", topology="conf.gro",
                      radius=0.5, density=6 / 3.14159, boundary_types="none")

Frames need positions and velocities. Atom types come from the topology's ``types``
(numeric names are used as numbers; other names are numbered 1, 2, ... in sorted order, see
``source.type_names``). Radii: ``radius=`` (a number, or ``{type: radius}``), else the
topology's ``radii``. Masses: ``mass=`` (number or per type), else ``density=`` (number or
per type; m = rho 4/3 pi a^3), else per-type densities of the manifest, else the topology's
masses. MDAnalysis puts the box at ``[0, L)``; granflow moves it back to its origin, read
from a LAMMPS dump's header or the manifest's box (``box_lo=`` gives it by hand). Without a
``topology`` the first file is both the topology and the first frames.
``periodic=`` (e.g. ``"xy"``) defaults to the manifest's, else all three directions. Times
are step x ``dt`` when ``dt`` is given or the manifest has one, else the frames' times.

MDAnalysis keeps coordinates in single precision (about 7 significant digits) and converts
units to its own (Angstrom, ps); granflow takes the numbers as they come.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io import manifest as mf
from granular_cg.io.formats import DumpFormat, OpenRequest, ReaderOption, parse_per_type
from granular_cg.io.snapshot import Snapshot
from granular_cg.io.source import SnapshotRef, SnapshotSource

PerType = float | dict[int, float] | None


def _numbered(types: np.ndarray) -> tuple[np.ndarray, dict[int, str]]:
    names = [str(t) for t in types]
    if all(n.isdigit() for n in names):
        out = np.array([int(n) for n in names], dtype=np.int64)
        return out, {int(n): n for n in set(names)}
    order = {n: k + 1 for k, n in enumerate(sorted(set(names)))}
    return np.array([order[n] for n in names], dtype=np.int64), {v: k for k, v in order.items()}


def _per_type(value: PerType, types: np.ndarray, what: str, path: str) -> np.ndarray | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        return np.full(len(types), float(value))
    out = np.full(len(types), np.nan)
    for t, v in value.items():
        out[types == int(t)] = float(v)
    if np.isnan(out).any():
        raise InputError(f"no {what} given for atom type {int(types[np.isnan(out)][0])}",
                         path=path)
    return out


def _periodic(periodic: str | Sequence[bool] | None, manifest: dict | None) -> tuple:
    if periodic is None:
        box = (manifest or {}).get("box") or {}
        flags = box.get("periodic", (True, True, True))
        return tuple(bool(f) for f in flags)
    if isinstance(periodic, str):
        return tuple(a in periodic.lower() for a in "xyz")
    return tuple(bool(f) for f in periodic)


class MDAnalysisSource(SnapshotSource):
    """Frames of an MDAnalysis Universe; ``ref.offset`` is the frame number."""

    format = "mdanalysis"

    def __init__(self, refs: list[SnapshotRef], *, universe_args: tuple, universe_kwargs: dict,
                 options: dict, universe=None, **kwargs) -> None:
        super().__init__(refs, **kwargs)
        self._args, self._kwargs, self.options = universe_args, universe_kwargs, options
        self._universe = universe
        self.type_names: dict[int, str] = {}
        self._static: dict[str, np.ndarray] | None = None

    def __getstate__(self) -> dict:
        state = self.__dict__.copy()
        state["_universe"] = None  # rebuilt on demand in each process
        return state

    @property
    def universe(self):
        if self._universe is None:
            self._universe = _universe(self._args, self._kwargs)
        return self._universe

    def static_arrays(self) -> dict[str, np.ndarray]:
        """Ids, types, radii and masses (fixed for an MDAnalysis topology)."""
        if self._static is not None:
            return self._static
        atoms = self.universe.atoms
        path = self.inputs[0]
        types, self.type_names = _numbered(atoms.types)
        ids = np.asarray(getattr(atoms, "ids", np.arange(1, len(atoms) + 1)), dtype=np.int64)
        radius = _per_type(self.options.get("radius"), types, "radius", path)
        if radius is None:
            if not hasattr(atoms, "radii"):
                raise InputError("no particle radii: the topology has none; pass radius= "
                                 "(a number or {type: radius})", path=path)
            radius = np.asarray(atoms.radii, dtype=np.float64)
        mass = _per_type(self.options.get("mass"), types, "mass", path)
        if mass is None:
            rho = _per_type(self.options.get("density"), types, "density", path)
            per_type = mf.per_type_property(self.manifest, "density")
            if rho is None and per_type:
                rho = _per_type(per_type, types, "density (manifest)", path)
            if rho is not None:
                mass = rho * (4.0 / 3.0 * math.pi) * radius**3
            elif hasattr(atoms, "masses"):
                mass = np.asarray(atoms.masses, dtype=np.float64)
            else:
                raise InputError("no particle masses: pass mass= or density=", path=path)
        self._static = {"ids": ids, "types": types, "radius": radius, "mass": mass}
        return self._static

    def read(self, ref: SnapshotRef) -> Snapshot:
        static = self.static_arrays()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # MDAnalysis' dt guess: granflow sets times itself
            ts = self.universe.trajectory[int(ref.offset)]
        where = f"frame {ref.offset}"
        if not ts.has_velocities:
            raise InputError("the trajectory has no velocities: granflow needs positions and "
                             "velocities (e.g. LAMMPS dumps with vx vy vz, .trr, .h5md)",
                             path=ref.path, where=where)
        x = np.asarray(ts.positions, dtype=np.float64)
        v = np.asarray(ts.velocities, dtype=np.float64)
        if not (np.isfinite(x).all() and np.isfinite(v).all()):
            raise InputError("NaN or infinite position or velocity", path=ref.path, where=where)
        dims = ts.dimensions
        if dims is None:
            raise InputError("the frame has no box: pass a trajectory with box dimensions",
                             path=ref.path, where=where)
        if not np.allclose(dims[3:], 90.0):
            raise InputError("triclinic boxes are not supported", path=ref.path, where=where)
        lo = np.asarray(self.options.get("box_lo") or (0.0, 0.0, 0.0), dtype=np.float64)
        x += lo  # MDAnalysis puts the box origin at 0
        snap = Snapshot(timestep=ref.timestep, time=ref.time, box_lo=lo,
                        box_hi=lo + np.asarray(dims[:3], dtype=np.float64),
                        periodic=self.options["periodic"], ids=static["ids"],
                        types=static["types"], x=x, v=v, radius=static["radius"],
                        mass=static["mass"], contacts=None, source=ref.path,
                        index=int(ref.offset))
        self.check_types(snap)
        return snap


def _universe(args: tuple, kwargs: dict):
    import MDAnalysis as mda

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # mass and dt guesses: granflow sets its own
        try:
            return mda.Universe(*args, **kwargs)
        except Exception as exc:  # MDAnalysis raises many kinds for unreadable input
            raise InputError(f"MDAnalysis cannot read the input: "
                             f"{str(exc).removeprefix('Error: ')}",
                             path=str(args[0]) if args else None) from None


def open_mdanalysis(request: OpenRequest, *, topology: str | None = None,
                    mda_format: str | None = None, radius: PerType = None,
                    mass: PerType = None, density: PerType = None,
                    box_lo: Sequence[float] | None = None,
                    periodic: str | Sequence[bool] | None = None) -> MDAnalysisSource:
    """Open a trajectory with MDAnalysis (``mda_format`` forces its format, e.g. ``"TRR"``)."""
    files, manifest = request.files, request.manifest
    dt = request.dt if request.dt is not None else mf.manifest_dt(manifest)
    # without a topology the first file is the topology and every file a frame source
    # (Universe(a, b, c) would take a as topology only and drop its frames)
    args = (topology or files[0], list(files) if len(files) > 1 else files[0])
    kwargs = {"format": mda_format} if mda_format else {}
    if mda_format and topology is None:
        kwargs["topology_format"] = mda_format  # not guessed from the file ending
    u = _universe(args, kwargs)
    if box_lo is None:
        box_lo = _box_origin(files[0], manifest)
    refs = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for k, ts in enumerate(u.trajectory):
            step = int(ts.data.get("step", k))
            time = step * dt if dt is not None else float(ts.time)
            refs.append(SnapshotRef(str(files[0]), k, k + 1, step, float(time), k))
    options = {"radius": radius, "mass": mass, "density": density,
               "box_lo": tuple(box_lo) if box_lo is not None else None,
               "periodic": _periodic(periodic, manifest)}
    source = MDAnalysisSource(refs, universe_args=args, universe_kwargs=kwargs, options=options,
                              manifest=manifest, manifest_path=request.manifest_path,
                              inputs=list(files), universe=u)
    present = set(np.unique(source.static_arrays()["types"]).tolist())
    return source.with_type_map(mf.resolve_type_map(
        manifest, request.species_types, request.boundary_types, present,
        request.manifest_path))


#: file endings MDAnalysis reads that granflow hands to it
SUFFIXES = (".xtc", ".trr", ".dcd", ".gro", ".pdb", ".xyz", ".nc", ".ncdf", ".h5md", ".tpr",
            ".psf", ".crd", ".mol2", ".trz", ".lammpsdata")


def _box_origin(path: str, manifest: dict | None) -> tuple[float, float, float] | None:
    """The box's lower corner, which MDAnalysis moves to 0: from a LAMMPS dump's own
    header, else the manifest's box."""
    from granular_cg.io.lammps_dump import BlockReader, parse_header, scan_snapshots

    try:
        with open(path, "rb") as fh:
            is_dump = fh.read(64).lstrip().startswith(b"ITEM:")
    except OSError:
        is_dump = False
    if is_dump:
        ref = scan_snapshots(path)[0]
        head = parse_header(BlockReader().read(path, ref.offset, ref.end), path=path, index=0)
        return tuple(float(v) for v in head.box_lo)  # type: ignore[return-value]
    lo = ((manifest or {}).get("box") or {}).get("lo")
    return tuple(float(v) for v in lo) if lo is not None else None  # type: ignore[return-value]


def can_open(path: str) -> bool:
    """A trajectory MDAnalysis reads, by its file ending."""
    return Path(path).suffix.lower() in SUFFIXES


def _per_type_option(what: str):
    return lambda text: parse_per_type(text, what)


FORMAT = DumpFormat(
    name="mdanalysis",
    summary="any trajectory MDAnalysis reads (.xtc, .trr, .dcd, .h5md, LAMMPS data, ...)",
    can_open=can_open,
    open=open_mdanalysis,
    options=(
        ReaderOption("topology", "MDAnalysis: topology file for the trajectory."),
        ReaderOption("mda_format", "MDAnalysis: force the trajectory format."),
        ReaderOption("radius", "MDAnalysis: particle radius, one value or per atom type.",
                     metavar="R|TYPE:R,...", parse=_per_type_option("radius")),
        ReaderOption("mass", "MDAnalysis: particle mass, one value or per atom type.",
                     metavar="M|TYPE:M,...", parse=_per_type_option("mass")),
        ReaderOption("density", "MDAnalysis/MercuryDPM: intrinsic density (mass from radius).",
                     metavar="RHO|TYPE:RHO,...", parse=_per_type_option("density")),
        ReaderOption("periodic", "MDAnalysis: periodic axes, e.g. 'xy' (default: manifest, "
                     "else xyz).", metavar="AXES"),
    ),
    priority=30,
)
