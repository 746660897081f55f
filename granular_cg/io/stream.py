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
snapshot's bytes at a time. The formats are those of the registry
(:mod:`granular_cg.io.formats`): LAMMPS/LIGGGHTS text dumps, MercuryDPM
``.data``/``.fstat``/``.restart`` and anything MDAnalysis reads; ``format=`` forces one.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence

from granular_cg.errors import InputError
from granular_cg.io import formats
from granular_cg.io import manifest as mf
from granular_cg.io.source import SnapshotRef, SnapshotSource, expand_paths, natural_key

__all__ = ["open_source", "SnapshotRef", "SnapshotSource", "expand_paths", "natural_key"]


def open_source(paths: Sequence[str] | str, contacts: str | None = "auto",
                contact_columns: str | dict | None = None,
                manifest: str | dict | None = "auto", dt: float | None = None,
                species_types: str | None = None, boundary_types: str | None = None,
                require_contacts: bool = False, *, format: str = "auto",
                window: tuple[float | None, float | None] | None = None,
                **reader_options) -> SnapshotSource:
    """Open dumps (files or glob patterns) as a :class:`SnapshotSource`.

    ``contacts``: ``"auto"`` (``contacts.<step>`` beside ``dump.<step>``; none found means
    no contacts unless ``require_contacts``), a glob pattern, or None. ``manifest``:
    ``"auto"`` (``manifest.json`` beside the first dump), a path, a dict or None. ``dt``
    overrides the manifest's time step (used where dumps lack ``ITEM: TIME``).
    ``format``: ``auto`` (detected from the first file) or a name of
    :func:`granular_cg.io.formats.names`; further keyword options go to that format's reader.
    ``window``: (tmin, tmax) of the snapshots to be used (a run's log is read for its runs).
    """
    if dt is not None and not (math.isfinite(dt) and dt > 0):
        raise InputError(f"the time step must be a positive number, got {dt}", where="--dt")
    fmt = formats.get(format) if format != "auto" else None
    files = expand_paths(paths)
    fmt = fmt or formats.resolve(files)
    man, man_path = mf.load_manifest(manifest, beside=os.path.dirname(files[0]) or ".")
    request = formats.OpenRequest(
        files=files, manifest=man, manifest_path=man_path, contacts=contacts,
        contact_columns=contact_columns, dt=dt, species_types=species_types,
        boundary_types=boundary_types, require_contacts=require_contacts, window=window)
    try:
        return fmt.open(request, **reader_options)
    except TypeError as exc:
        if "unexpected keyword" in str(exc):
            raise TypeError(f"unexpected options for {fmt.name} input: "
                            f"{sorted(reader_options)}") from None
        raise
