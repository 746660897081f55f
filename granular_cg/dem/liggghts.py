"""The LIGGGHTS-PUBLIC engine: Debian's ``/usr/bin/liggghts``, MPI through Debian's OpenMPI.

The Debian binary is linked against the system OpenMPI, so parallel runs use the system
``mpirun`` (``mpirun.openmpi``), not the mpich wheel's ``mpiexec``.
"""

from __future__ import annotations

import functools
import os
import re
import shutil
import subprocess
import tempfile
from pathlib import Path

from granular_cg.dem.runner import engine_env
from granular_cg.errors import EngineError

NAME = "liggghts"
PAIR_STYLE = "gran model hooke/stiffness tangential history"
#: compute pair/gran/local pos id force delta, as dumped by the deck
CONTACT_COLUMNS = {"id1": "c_cpair[7]", "id2": "c_cpair[8]",
                   "f": ["c_cpair[10]", "c_cpair[11]", "c_cpair[12]"]}
#: the other columns of that dump, for users (manifest dumps.contact_other_columns)
CONTACT_OTHER_COLUMNS = {"x1": ["c_cpair[1]", "c_cpair[2]", "c_cpair[3]"],
                         "x2_wrapped": ["c_cpair[4]", "c_cpair[5]", "c_cpair[6]"],
                         "periodic_flag": "c_cpair[9]", "overlap": "c_cpair[13]"}
DEFAULT_BINARY = "/usr/bin/liggghts"


def binary() -> Path | None:
    """``$GRANFLOW_LIGGGHTS``, else /usr/bin/liggghts, else ``liggghts`` on PATH."""
    env = os.environ.get("GRANFLOW_LIGGGHTS")
    for candidate in (env, DEFAULT_BINARY, shutil.which("liggghts")):
        if candidate and Path(candidate).is_file():
            return Path(candidate)
    return None


def locate() -> Path:
    found = binary()
    if found is None:
        raise EngineError("LIGGGHTS not found: install it (apt-get install -y liggghts) "
                          "or set GRANFLOW_LIGGGHTS to the executable")
    return found


def mpirun() -> Path | None:
    """Debian's OpenMPI launcher."""
    for name in ("/usr/bin/mpirun.openmpi", "/usr/bin/orterun"):
        if Path(name).is_file():
            return Path(name)
    return None


@functools.lru_cache(maxsize=1)
def version() -> str:
    """e.g. ``LIGGGHTS-PUBLIC 3.8.0``."""
    try:  # in a scratch directory: LIGGGHTS writes log.liggghts even for -h
        with tempfile.TemporaryDirectory() as scratch:
            out = subprocess.run([str(locate()), "-h"], capture_output=True, text=True,
                                 timeout=60, cwd=scratch).stdout
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise EngineError(f"cannot run {locate()}: {exc}") from exc
    match = re.search(r"Version ([^,)]+)", out)
    return match.group(1).strip() if match else "unknown"


def command(deck: str, *, np: int = 1, omp: int = 1, log: str = "log.liggghts") -> list[str]:
    """Command line running ``deck`` (a file name in the run directory)."""
    cmd = [str(locate()), "-in", deck, "-log", log]
    if np > 1:
        launcher = mpirun()
        if launcher is None:
            raise EngineError("--np > 1 with LIGGGHTS needs OpenMPI's mpirun "
                              "(apt-get install -y openmpi-bin)")
        extra = ["--allow-run-as-root"] if hasattr(os, "geteuid") and os.geteuid() == 0 else []
        cmd = [str(launcher), *extra, "--oversubscribe", "-np", str(np)] + cmd
    return cmd


def environment(omp: int = 1) -> dict[str, str]:
    return engine_env((), omp=omp)


def executable() -> str:
    return str(locate())
