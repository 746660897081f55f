"""Which snapshots a coarse-graining uses, known before any is read: their count (the
progress bar's total), the times they cover (recorded in the output), and a time window
that reaches beyond the run (a warning: ``--tmin 100 --tmax 200`` on a run ending at
t = 100 averages one snapshot)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from granular_cg.cg.timeavg import TimeSpec, frame_times, weight_matrix

_EPS = 1e-9


@dataclass(frozen=True)
class Coverage:
    """The times of a run's snapshots and of those a time specification uses (sorted)."""

    times: np.ndarray
    used: np.ndarray

    @property
    def n_used(self) -> int:
        return int(self.used.size)


def coverage(times: np.ndarray, spec: TimeSpec) -> Coverage:
    """The snapshots of ``times`` that ``spec`` gives a weight in some frame."""
    ts = np.sort(np.asarray(times, float))
    frames = frame_times(spec, ts) if ts.size else np.empty(0)
    if frames.size == 0:
        return Coverage(ts, np.empty(0))
    w = weight_matrix(spec, ts, frames)
    return Coverage(ts, ts[np.diff(w.indptr) > 0])


def source_coverage(source: Any, spec: TimeSpec) -> Coverage:
    """:func:`coverage` of a snapshot source (its index's times; no snapshot is read)."""
    from granular_cg.cg.engine import snapshot_times

    return coverage(snapshot_times(source), spec)


def beyond_run(cov: Coverage, spec: TimeSpec) -> str | None:
    """The warning for a window (--tmin/--tmax) reaching past the run's snapshots, naming
    the times the average covers; None when the window lies within them."""
    if cov.times.size == 0 or cov.used.size == 0 or (spec.tmin is None and spec.tmax is None):
        return None
    t0, t1 = float(cov.times[0]), float(cov.times[-1])
    early = spec.tmin is not None and spec.tmin < t0 - _EPS
    late = spec.tmax is not None and spec.tmax > t1 + _EPS
    if not (early or late):
        return None
    asked = (f"{'-inf' if spec.tmin is None else f'{spec.tmin:g}'} .. "
             f"{'inf' if spec.tmax is None else f'{spec.tmax:g}'}")
    return (f"the window t = {asked} reaches beyond the snapshots (t = {t0:g} .. {t1:g}): "
            f"the fields cover {span(cov)}")


def span(cov: Coverage) -> str:
    """'t = 100 .. 100 (1 snapshot)': the times the used snapshots cover."""
    n = cov.n_used
    if n == 0:
        return "no snapshot"
    return (f"t = {float(cov.used[0]):g} .. {float(cov.used[-1]):g} "
            f"({n} snapshot{'s' if n != 1 else ''})")


def coverage_attrs(cov: Coverage, spec: TimeSpec) -> dict[str, Any]:
    """Attributes recording the times the fields actually cover: t_first_used, t_last_used,
    and the time_average text with them (the asked window stays in tmin and tmax)."""
    if cov.n_used == 0:
        return {}
    return {"t_first_used": float(cov.used[0]), "t_last_used": float(cov.used[-1]),
            "time_average": f"{spec.describe()}; the snapshots used cover {span(cov)}"}
