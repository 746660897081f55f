"""The LAMMPS engine: the ``lmp`` binary of the PyPI ``lammps`` wheel, MPI from ``mpich``.

liblammps needs ``libmpi.so.12`` from the mpich wheel, which lives in the environment's
``lib/`` folder; it is found from the wheel's file list (``importlib.metadata``) or from
``sys.prefix``, and put on ``LD_LIBRARY_PATH`` of the child process only, whatever the
user's own setting.
"""

from __future__ import annotations

import functools
import importlib.metadata
import importlib.util
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from granular_cg.dem.runner import engine_env
from granular_cg.errors import EngineError

NAME = "lammps"
#: the deck's pair style: the manifest records it
PAIR_STYLE = "gran/hooke/history"
#: columns of the contact dump as written by the deck (names set by dump_modify colname)
CONTACT_COLUMNS = {"id1": "id1", "id2": "id2", "fn": ["fnx", "fny", "fnz"],
                   "ft": ["ftx", "fty", "ftz"]}
CONTACT_OTHER_COLUMNS: dict = {}


@dataclass(frozen=True)
class LammpsInstall:
    lmp: Path
    mpiexec: Path | None
    lib_dirs: tuple[Path, ...]


def _dist_file(dist: str, suffix: str) -> Path | None:
    """Absolute path of the first file of distribution ``dist`` whose path ends with suffix."""
    try:
        files = importlib.metadata.files(dist) or []
    except importlib.metadata.PackageNotFoundError:
        return None
    for f in files:
        if str(f).endswith(suffix):
            path = Path(f.locate()).resolve()
            if path.exists():
                return path
    return None


def mpi_lib_dir() -> Path | None:
    """Folder holding the mpich wheel's ``libmpi.so.12``."""
    lib = _dist_file("mpich", "libmpi.so.12")
    if lib is not None:
        return lib.parent
    candidate = Path(sys.prefix) / "lib" / "libmpi.so.12"
    return candidate.parent if candidate.exists() else None


def mpiexec_path() -> Path | None:
    """The mpich wheel's ``mpiexec`` (hydra)."""
    found = _dist_file("mpich", "bin/mpiexec")
    if found is not None:
        return found
    candidate = Path(sys.prefix) / "bin" / "mpiexec"
    return candidate if candidate.exists() else None


def lmp_path() -> Path | None:
    """The ``lmp`` executable inside the lammps wheel (not the console-script wrapper)."""
    spec = importlib.util.find_spec("lammps")
    if spec is not None and spec.submodule_search_locations:
        for loc in spec.submodule_search_locations:
            candidate = Path(loc) / "lmp"
            if candidate.is_file():
                return candidate
    found = shutil.which("lmp")
    return Path(found) if found else None


@functools.lru_cache(maxsize=1)
def locate() -> LammpsInstall:
    """Find lmp, mpiexec and the MPI library folder; EngineError if lmp is missing."""
    lmp = lmp_path()
    if lmp is None:
        raise EngineError("LAMMPS not found: install the 'lammps' and 'mpich' wheels "
                          "(pip install lammps mpich)")
    lib = mpi_lib_dir()
    return LammpsInstall(lmp=lmp, mpiexec=mpiexec_path(),
                         lib_dirs=(lib,) if lib is not None else ())


@functools.lru_cache(maxsize=1)
def version() -> str:
    """LAMMPS version string, e.g. ``22 Jul 2025 - Update 4``."""
    inst = locate()
    try:
        out = subprocess.run([str(inst.lmp), "-h"], capture_output=True, text=True,
                             env=engine_env(inst.lib_dirs), timeout=60).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise EngineError(f"cannot run {inst.lmp}: {exc}") from exc
    match = re.search(r"Simulator - (.+)", out)
    if match:
        return match.group(1).strip()
    try:
        return importlib.metadata.version("lammps")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def command(deck: str, *, np: int = 1, omp: int = 1, log: str = "log.lammps") -> list[str]:
    """Command line running ``deck`` (a file name in the run directory)."""
    inst = locate()
    cmd = [str(inst.lmp), "-in", deck, "-log", log, "-nocite"]
    if omp > 1:
        cmd += ["-sf", "omp", "-pk", "omp", str(omp)]
    if np > 1:
        if inst.mpiexec is None:
            raise EngineError("--np > 1 needs mpiexec from the mpich wheel (pip install mpich)")
        cmd = [str(inst.mpiexec), "-n", str(np)] + cmd
    return cmd


def environment(omp: int = 1) -> dict[str, str]:
    return engine_env(locate().lib_dirs, omp=omp)


def executable() -> str:
    return str(locate().lmp)
