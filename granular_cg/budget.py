"""The memory and process budget, checked before a large allocation or before starting
processes: an estimate over the limit is refused (exit 2) with the estimate and the limit,
instead of the allocation failing (or the machine swapping) after the work began.

Memory: what the system reports available (``MemAvailable``), or ``GRANFLOW_MAX_MEMORY``
(bytes). Processes: the cores this process may run on (its CPU affinity, as ``taskset``,
``numactl`` or SLURM's binding set it, within a cgroup's CPU quota), or
``GRANFLOW_MAX_JOBS``; DEM ranks: SLURM's task count inside an allocation, else the usable
cores, or ``GRANFLOW_MAX_RANKS``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

from granular_cg.errors import InputError

#: where cgroup v2 states this process's CPU quota ("max 100000" or "200000 100000")
CPU_MAX = Path("/sys/fs/cgroup/cpu.max")


def available_memory() -> float | None:
    """Bytes available: ``GRANFLOW_MAX_MEMORY`` if set, else the system's available
    physical memory; None where neither is known."""
    limit = os.environ.get("GRANFLOW_MAX_MEMORY")
    if limit is not None:
        return float(limit)
    try:
        return float(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):  # pragma: no cover - not POSIX
        return None


def check_memory(need: float, what: str, hint: str) -> None:
    """InputError when ``need`` bytes for ``what`` exceed :func:`available_memory`."""
    available = available_memory()
    if available is not None and need > available:
        raise InputError(f"{what} needs about {need / 1e9:,.2f} GB and {available / 1e9:,.2f} "
                         f"GB are available (GRANFLOW_MAX_MEMORY sets another limit): {hint}")


def _cgroup_cpus() -> float:
    """The CPUs of this process's cgroup quota (infinite without one)."""
    try:
        quota, period = CPU_MAX.read_text().split()[:2]
        return math.inf if quota == "max" else max(1.0, float(quota) / float(period))
    except (OSError, ValueError):
        return math.inf


def usable_cores() -> int:
    """The cores this process may run on: its CPU affinity, within its cgroup's quota."""
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    return max(1, int(min(cores, _cgroup_cpus())))


def _limit(variable: str, default: int, source: str) -> tuple[int, str]:
    """(the limit, where it comes from): ``variable`` if set to a positive count."""
    given = os.environ.get(variable)
    if given is None:
        return default, source
    try:
        value = int(given)
    except ValueError:
        value = 0
    if value < 1:
        raise InputError(f"{variable} must be a positive count of processes, got {given!r}")
    return value, variable


def max_jobs() -> tuple[int, str]:
    """The most worker processes a command starts, and where that limit comes from."""
    cores = usable_cores()
    return _limit("GRANFLOW_MAX_JOBS", cores, f"the {cores} core(s) this process may use")


def max_ranks() -> tuple[int, str]:
    """The most MPI ranks times threads a DEM run starts, and where that limit comes from."""
    tasks = os.environ.get("SLURM_NTASKS")
    if tasks and tasks.isdigit() and int(tasks) > 0:
        default, source = int(tasks), f"SLURM_NTASKS={tasks}"
    else:
        cores = usable_cores()
        default, source = cores, f"the {cores} core(s) this process may use"
    return _limit("GRANFLOW_MAX_RANKS", default, source)


def check_processes(count: int, option: str, limit: tuple[int, str]) -> None:
    """InputError when ``count`` processes (``option``) exceed ``limit``."""
    most, source = limit
    if count > most:
        variable = "GRANFLOW_MAX_RANKS" if "np" in option else "GRANFLOW_MAX_JOBS"
        raise InputError(f"{option} asks for {count} processes, more than {source} "
                         f"({most}); give at most {most}, or set {variable} to allow more")
