"""What kind of file a path is, recognised by its content (not only its name).

``kind_of`` tells a NetCDF file (by its signature), a ``run-chute`` manifest or another result
JSON, a LAMMPS/LIGGGHTS particle dump (``ITEM: ATOMS``) or contact dump (``ITEM: ENTRIES``),
plain or ``.gz``, and every other input format of the registry (:mod:`granular_cg.io.formats`).
``granflow info`` and ``granflow export`` decide with it what to do with a file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from granular_cg.errors import InputError

NETCDF_MAGIC = (b"CDF\x01", b"CDF\x02", b"CDF\x05", b"\x89HDF\r\n\x1a\n")
#: bytes read to recognise a file
PEEK = 65536


def kind_of(path: str) -> str:
    """``netcdf``, ``manifest``, ``json``, ``dump`` or ``contacts`` (LAMMPS), or the name of
    another input format of the registry (``mercury``, ``mdanalysis``, ...)."""
    from granular_cg.io import formats
    from granular_cg.io.lammps_dump import gzip_errors, open_binary

    with open(path, "rb") as f:
        magic = f.read(8)
    if any(magic.startswith(m) for m in NETCDF_MAGIC):
        return "netcdf"
    try:
        with gzip_errors(path), open_binary(path) as f:
            head = f.read(PEEK)
    except OSError as exc:
        raise InputError(f"cannot read the file ({exc})", path=path) from None
    if head.lstrip().startswith(b"{"):
        return "manifest" if looks_like_manifest(path) else "json"
    fmt = formats.detect(path)
    if fmt is not None and fmt.name == formats.DEFAULT:
        return "contacts" if b"ITEM: ENTRIES" in head else "dump"
    if fmt is not None:
        return fmt.name
    known = "; ".join(f"{f.name}: {f.summary}" for f in formats.registry().values())
    raise InputError("not a file granflow reads: expected a manifest or result JSON, a "
                     f"NetCDF file, or an input format ({known})", path=path)


def load_json(path: str) -> Any:
    try:
        return json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"not valid JSON (line {exc.lineno}, column {exc.colno}): {exc.msg}",
                         path=path) from None
    except UnicodeDecodeError as exc:
        raise InputError(f"not valid JSON: byte {exc.start} is not UTF-8 text", path=path
                         ) from None
    except RecursionError:
        raise InputError("JSON nested too deeply to be a granflow file", path=path) from None


def looks_like_manifest(path: str) -> bool:
    data = load_json(path)
    return isinstance(data, dict) and "dumps" in data and "species" in data


#: what reading a damaged NetCDF file raises (netCDF4/HDF5 report some damage only when the
#: data are read: RuntimeError "NetCDF: HDF error")
NETCDF_ERRORS = (OSError, ValueError, RuntimeError, KeyError, IndexError, TypeError,
                 AttributeError, UnicodeError)


def netcdf_problem(exc: Exception) -> str:
    """What went wrong opening a NetCDF file, in the user's terms (not xarray's advice on
    installing IO backends, which is what it says of a file that is not NetCDF at all)."""
    text = str(exc)
    if "IO backends" in text or "did not find a match" in text:
        return "not a NetCDF file: no NetCDF signature"
    if "HDF error" in text or "NetCDF: " in text:
        return "damaged or truncated NetCDF file: " + text.split(":", 1)[-1].strip()
    return text
