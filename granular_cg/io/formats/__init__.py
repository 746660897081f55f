"""The reader registry: one module per input format, found by the registry itself.

A format is a module of this package that defines ``FORMAT = DumpFormat(...)`` (as xarray's
backends and MDAnalysis' readers register themselves): its name, a one-line summary,
``can_open(path)`` (cheap: the name or the first bytes), ``open(request, **options)``
returning a :class:`~granular_cg.io.source.SnapshotSource`, and the reader options it takes
(which ``coarse-grain`` offers as command-line flags). Adding a format is adding a module
here, plus its tests; packages outside granflow register theirs under the entry-point group
``granflow.formats`` (the entry point names a ``DumpFormat``).

Detection (``format="auto"``) asks the formats in order of ``priority`` (lower first) and
takes the first that can open the first file; when none claims it the LAMMPS reader reads it,
so that its error names what was expected.
"""

from __future__ import annotations

import importlib
import os
import pkgutil
import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from granular_cg.errors import InputError
from granular_cg.io.source import SnapshotSource

DEFAULT = "lammps"
ENTRY_POINT_GROUP = "granflow.formats"


@dataclass(frozen=True)
class OpenRequest:
    """What every reader is asked for, whatever its format."""

    files: list[str]
    manifest: dict | None = None
    manifest_path: str | None = None
    contacts: str | None = "auto"
    contact_columns: str | dict | None = None
    dt: float | None = None
    species_types: str | None = None
    boundary_types: str | None = None
    require_contacts: bool = False
    #: (tmin, tmax) of the snapshots that will be used, where the caller knows it (either
    #: may be None): what is read from a run's log applies to the runs of that window
    window: tuple[float | None, float | None] | None = None


@dataclass(frozen=True)
class ReaderOption:
    """A format-specific reader option, offered by ``coarse-grain`` as ``--flag``."""

    name: str
    help: str
    metavar: str | None = None
    default: Any = None
    parse: Callable[[str], Any] | None = None

    @property
    def flag(self) -> str:
        return "--" + self.name.replace("_", "-")


@dataclass(frozen=True)
class DumpFormat:
    """One input format: how to recognise it and how to open it."""

    name: str
    summary: str
    can_open: Callable[[str], bool]
    open: Callable[..., SnapshotSource]
    options: tuple[ReaderOption, ...] = field(default=())
    priority: int = 50

    def takes(self, option: str) -> bool:
        return any(o.name == option for o in self.options)


_registry: dict[str, DumpFormat] | None = None


def _discover() -> dict[str, DumpFormat]:
    found: list[DumpFormat] = []
    for info in pkgutil.iter_modules(__path__):
        module = importlib.import_module(f"{__name__}.{info.name}")
        fmt = getattr(module, "FORMAT", None)
        if isinstance(fmt, DumpFormat):
            found.append(fmt)
    for name, target in entry_points(ENTRY_POINT_GROUP):
        module, _, attr = target.partition(":")
        fmt = importlib.import_module(module.strip())
        for part in attr.strip().split(".") if attr.strip() else []:
            fmt = getattr(fmt, part)
        if not isinstance(fmt, DumpFormat):
            raise TypeError(f"entry point {name!r} of {ENTRY_POINT_GROUP} is not a DumpFormat")
        found.append(fmt)
    out: dict[str, DumpFormat] = {}
    for fmt in sorted(found, key=lambda f: (f.priority, f.name)):
        if fmt.name in out or fmt.name == "auto":
            raise ValueError(f"two input formats are named {fmt.name!r}")
        out[fmt.name] = fmt
    return out


def entry_points(group: str) -> list[tuple[str, str]]:
    """(name, 'module:attr') of the installed distributions' entry points in ``group``.

    Read from the ``entry_points.txt`` of the ``*.dist-info``/``*.egg-info`` folders on
    ``sys.path`` (the first distribution of a name wins, as in importlib.metadata), without
    importing importlib.metadata, which costs about 50 ms of a command's start. A path entry
    that is a file (a zip) is left to importlib.metadata.
    """
    if any(os.path.isfile(entry) for entry in sys.path if entry):
        import importlib.metadata

        return [(ep.name, ep.value)
                for ep in importlib.metadata.entry_points(group=group)]
    seen: set[str] = set()
    out: list[tuple[str, str]] = []
    for entry in sys.path:
        folder = entry or os.getcwd()
        try:
            names = sorted(os.listdir(folder))
        except OSError:
            continue
        for name in names:
            if not name.endswith((".dist-info", ".egg-info")):
                continue
            stem = name.rsplit(".", 1)[0]  # without .dist-info / .egg-info
            dist = re.sub(r"[-_.]+", "_", stem.split("-")[0]).lower()
            if dist in seen:
                continue
            seen.add(dist)
            try:
                text = Path(folder, name, "entry_points.txt").read_text(errors="replace")
            except OSError:
                continue
            out += _section(text, group)
    return out


def _section(text: str, group: str) -> list[tuple[str, str]]:
    """The ``name = value`` lines of section ``[group]`` of an entry_points.txt."""
    out, inside = [], False
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("[") and line.endswith("]"):
            inside = line[1:-1].strip() == group
        elif inside and "=" in line and not line.startswith(("#", ";")):
            name, value = line.split("=", 1)
            out.append((name.strip(), value.strip()))
    return out


def registry() -> dict[str, DumpFormat]:
    """Name -> format, in detection order."""
    global _registry
    if _registry is None:
        _registry = _discover()
    return _registry


def names() -> list[str]:
    return list(registry())


def get(name: str) -> DumpFormat:
    """The format called ``name``; InputError naming the known ones otherwise."""
    try:
        return registry()[name]
    except KeyError:
        raise InputError(f"unknown format {name!r}: expected one of auto, "
                         f"{', '.join(names())}") from None


def detect(path: str) -> DumpFormat | None:
    """The first format (by priority) that recognises ``path``; None if none does."""
    return next((f for f in registry().values() if f.can_open(path)), None)


def resolve(files: Sequence[str], name: str = "auto") -> DumpFormat:
    """The format to read ``files`` with: ``name``, or detected from the first file."""
    if name != "auto":
        return get(name)
    return detect(files[0]) or get(DEFAULT)


def reader_options() -> list[ReaderOption]:
    """Every format's reader options, each name once (formats sharing one agree on it)."""
    seen: dict[str, ReaderOption] = {}
    for fmt in registry().values():
        for opt in fmt.options:
            seen.setdefault(opt.name, opt)
    return list(seen.values())


def select_options(fmt: DumpFormat, given: dict[str, Any]) -> dict[str, Any]:
    """The reader options for ``fmt`` among those given (None or the default: not given);
    InputError when an option given belongs to other formats only."""
    options = {o.name: o for o in reader_options()}
    chosen, foreign = {}, []
    for name, value in given.items():
        opt = options.get(name)
        if opt is None:
            raise TypeError(f"unknown reader option {name!r}")
        if value is None or value == opt.default:
            continue
        if not fmt.takes(name):
            foreign.append(opt)
            continue
        chosen[name] = opt.parse(value) if opt.parse and isinstance(value, str) else value
    if foreign:
        owners = {o.name: [f.name for f in registry().values() if f.takes(o.name)]
                  for o in foreign}
        what = "; ".join(f"{o.flag} applies to {' and '.join(owners[o.name])} input"
                         for o in foreign)
        raise InputError(f"{what}, not to {fmt.name} input")
    return chosen


def parse_per_type(text: str, what: str = "value") -> float | dict[int, float]:
    """'0.5' -> 0.5; '1:0.5,2:0.7' -> {1: 0.5, 2: 0.7} (a value for every atom type)."""
    try:
        if ":" not in text:
            return float(text)
        return {int(k): float(v) for k, v in (item.split(":") for item in text.split(","))}
    except ValueError:
        raise InputError(f"expected a {what}: a number or TYPE:VALUE,..., got {text!r}"
                         ) from None
