"""When is a run steady? A verdict from its kinetic energy and centres of mass.

The thesis calls a chute flow steady when the vertical centres of mass of the species stop
drifting (Sec. 4.3.2, Fig. 3.5a). The criterion here makes that a test a user can read:
over a window [t, t_end], the drift of a series is its fitted linear slope times the
window's length, and the run is steady from the earliest t at which

- the kinetic energy (the engine's log) drifts by at most ``ke_rel`` of its mean,
- the bulk centre of mass by at most ``com_rel`` of its mean height,
- D_com = (COM^nu - COM^bulk)/COM^bulk of every species by at most ``dcom_abs``,

a drift within ``sigmas`` standard errors of the fitted slope counting as no drift (noise;
the error of a slowly fluctuating series counts its correlated samples as fewer, :func:`drift`),
over a window of at least ``min_fraction`` of the series and ``min_samples`` samples.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import xarray as xr


@dataclass(frozen=True)
class Criterion:
    """The limits of a steady window (module docstring)."""

    ke_rel: float = 0.05
    com_rel: float = 0.01
    dcom_abs: float = 0.01
    sigmas: float = 2.0
    min_fraction: float = 0.2
    min_samples: int = 10

    def describe(self) -> str:
        return (f"no significant drift (linear fit over the window; within {self.sigmas:g} "
                f"standard errors, for the series' autocorrelation, is none) of the kinetic "
                f"energy beyond "
                f"{100 * self.ke_rel:g} % of its mean, of the bulk centre of mass beyond "
                f"{100 * self.com_rel:g} % of its height, of D_com beyond {self.dcom_abs:g}")


#: the kinetic energy's drift over an averaging window (relative to its mean) beyond which
#: a flow is not steady, when significant: the fits' steadiness rule (``--ke-drift-limit``)
KE_DRIFT_LIMIT = Criterion.ke_rel


@dataclass(frozen=True)
class Drift:
    """The drift of one series over a window, its standard error and its limit."""

    name: str
    drift: float
    error: float
    limit: float
    relative: bool

    @property
    def significant(self) -> bool:
        return abs(self.drift) > self.limit and abs(self.drift) > self.error

    def describe(self) -> str:
        if self.relative:
            return (f"{self.name} {100 * self.drift:+.1f} % (limit {100 * self.limit:g} %)")
        return f"{self.name} {self.drift:+.3g} (limit {self.limit:g})"


@dataclass(frozen=True)
class Verdict:
    """The earliest steady start (None: not steady), the run's end and the drifts over the
    window judged (from the steady start, else the last ``min_fraction`` of the run)."""

    steady_from: float | None
    t_start: float
    t_end: float
    drifts: list[Drift] = field(default_factory=list)
    criterion: Criterion = Criterion()

    def text(self) -> str:
        """'steady from t = X by criterion C' or 'not steady ...', with the drifts."""
        what = "; ".join(d.describe() for d in self.drifts)
        if self.steady_from is not None:
            return (f"steady from t = {self.steady_from:g} (to the end, t = {self.t_end:g}) "
                    f"by the criterion: {self.criterion.describe()}. Drifts over "
                    f"t = {self.steady_from:g} .. {self.t_end:g}: {what}")
        if not self.drifts:
            return (f"not judged: too few samples (at least {self.criterion.min_samples} are "
                    f"needed; t = {self.t_start:g} .. {self.t_end:g})")
        bad = [d.name for d in self.drifts if d.significant]
        return (f"not steady: over the last part of the run judged, t = {self.t_start:g} .. "
                f"{self.t_end:g}, {', '.join(bad)} still drift ({what}); criterion: "
                f"{self.criterion.describe()}")

    def as_dict(self) -> dict[str, object]:
        return {"steady": self.steady_from is not None, "steady_from": self.steady_from,
                "t_end": self.t_end, "criterion": self.criterion.describe(),
                "drifts": {d.name: {"drift": d.drift, "error": d.error, "limit": d.limit,
                                    "relative": d.relative, "significant": d.significant}
                           for d in self.drifts},
                "verdict": self.text()}


#: a window is judged as holding at least this many independent samples (fewer of a series
#: that holds that many): a series correlated over more than a twentieth of its window cannot
#: be told from a drift, and its drift is judged as if it were not (lengthen the window)
MIN_INDEPENDENT = 20


def drift(t: np.ndarray, v: np.ndarray, sigmas: float = 2.0) -> tuple[float, float]:
    """(drift, sigmas x its standard error): the least-squares slope of v(t) times the span
    of t, and the slope's standard error from the residuals, times the span. The samples of
    a slowly fluctuating series are not independent: the error is that of n_eff = n (1 - phi)
    /(1 + phi) samples (Santer et al. 2000, J. Geophys. Res. 105:7337, Eq. 6), phi the
    series' AR(1) coefficient from its variogram (:func:`ar1_coefficient`, which a smooth
    drift does not inflate as it does the residuals' lag-1 correlation), n_eff at least
    :data:`MIN_INDEPENDENT` (or n when fewer)."""
    t, v = np.asarray(t, float), np.asarray(v, float)
    ok = np.isfinite(t) & np.isfinite(v)
    t, v = t[ok], v[ok]
    span = float(np.ptp(t)) if t.size else 0.0
    if t.size < 3 or span <= 0:
        return math.nan, math.nan
    order = np.argsort(t, kind="stable")
    t, v = t[order], v[order]
    tc = t - t.mean()
    slope = float(np.dot(tc, v - v.mean()) / np.dot(tc, tc))
    res = v - v.mean() - slope * tc
    n_eff = effective_samples(v)
    se = math.sqrt(float(np.dot(res, res)) / (n_eff - 2) / float(np.dot(tc, tc)))
    return slope * span, sigmas * se * span


def effective_samples(v: np.ndarray) -> float:
    """n (1 - phi)/(1 + phi) of the series ``v`` (equally spaced), phi from
    :func:`ar1_coefficient`, clipped to [min(n, MIN_INDEPENDENT), n] (and above 2)."""
    n = int(np.asarray(v).size)
    phi = ar1_coefficient(np.asarray(v, float))
    floor = min(n, MIN_INDEPENDENT)
    return max(min(n * (1.0 - phi) / (1.0 + phi), n), floor, 2.0 + 1e-9)


def ar1_coefficient(v: np.ndarray, lags: int = 8) -> float:
    """The AR(1) coefficient phi in [0, 1) that fits the series' variogram gamma(L) =
    var(v[k + L] - v[k]) over L = 1 .. ``lags`` (at most n/4) as c (1 - phi^L): an AR(1)
    series has that variogram, and a drift that is linear over L samples only shifts the
    differences' mean, which is removed (0 for white noise, n < 8)."""
    n = v.size
    lags = min(lags, n // 4)
    if lags < 2:
        return 0.0
    g = np.array([np.var(v[k:] - v[:-k]) for k in range(1, lags + 1)])
    if not np.all(np.isfinite(g)) or g[0] <= 0:
        return 0.0
    phis = np.linspace(0.0, 0.999, 1000)
    model = 1.0 - phis[:, None] ** np.arange(1, lags + 1)[None, :]
    c = model @ g / np.einsum("ij,ij->i", model, model)
    cost = np.sum((g[None, :] - c[:, None] * model) ** 2, axis=1)
    return float(phis[int(np.argmin(cost))])


def window_drifts(thermo: xr.Dataset | None, com: xr.Dataset | None, tmin: float,
                  tmax: float, criterion: Criterion = Criterion()) -> list[Drift]:
    """The drift of every judged series over [tmin, tmax] (series with fewer than three
    samples there are left out)."""
    out: list[Drift] = []
    c = criterion
    if thermo is not None:
        ke = thermo["ke"].sel(time=slice(tmin, tmax))
        out += _drift("kinetic energy", ke, c.ke_rel, c.sigmas, relative=True)
    if com is not None:
        part = com.sel(time=slice(tmin, tmax))
        out += _drift("bulk centre of mass", part["com"].sel(species="bulk"), c.com_rel,
                      c.sigmas, relative=True)
        for sp in part["species"].values:
            if str(sp) != "bulk":
                out += _drift(f"D_com of species {sp}", part["d_com"].sel(species=sp),
                              c.dcom_abs, c.sigmas, relative=False)
    return out


def window_coverage(series: xr.Dataset, tmin: float, tmax: float) -> str | None:
    """None when ``series`` (a time axis) covers [tmin, tmax] to within one of its sampling
    intervals at each end, else what it covers ('t = 0 .. 500, 501 samples')."""
    t = np.sort(np.asarray(series["time"].values, float))
    step = float(np.median(np.diff(t))) if t.size > 1 else math.inf
    if t.size >= 3 and t[0] <= tmin + step * (1 + 1e-9) and t[-1] >= tmax - step * (1 + 1e-9):
        return None
    return (f"t = {t[0]:g} .. {t[-1]:g}, {t.size} samples" if t.size else "no samples")


def ke_drift_attrs(thermo: xr.Dataset, tmin: float, tmax: float,
                   criterion: Criterion = Criterion()) -> tuple[dict[str, object], list[Drift]]:
    """The kinetic energy's drift over [tmin, tmax] as the attributes a time-averaged fields
    file carries (``ke_drift``: relative drift, ``ke_drift_error``: its ``sigmas`` standard
    errors, ``ke_drift_limit``, ``ke_drift_source``; a window the logs do not cover gets
    ``ke_drift_note`` instead of a drift), and the drift judged ([] when none)."""
    cov = window_coverage(thermo, tmin, tmax)
    out: dict[str, object] = {"ke_drift_source": (
        f"{thermo.attrs.get('logs', 'log')} over t = {tmin:g} .. {tmax:g} (time: "
        f"{thermo.attrs.get('time_source') or 'the log'})")}
    drifts = [] if cov else window_drifts(thermo, None, tmin, tmax, criterion)
    if not drifts:
        out["ke_drift_note"] = (f"not judged: the logs cover {cov}" if cov else
                                "not judged: too few samples")
        return out, []
    d = drifts[0]
    out.update(ke_drift=d.drift, ke_drift_error=d.error, ke_drift_limit=d.limit)
    return out, drifts


def check_window(thermo: xr.Dataset | None, com: xr.Dataset | None, tmin: float,
                 tmax: float) -> None:
    """Refuse a window that a series does not cover (a drift judged on part of it, or on
    none, would read as 'no drift'), naming what each series covers."""
    from granular_cg.errors import InputError

    short = [f"{name} {cov}" for name, s in (
        (f"the log ({thermo.attrs.get('logs', 'log')}) covers" if thermo is not None else "",
         thermo), ("the dumps cover", com))
        if s is not None and (cov := window_coverage(s, tmin, tmax))]
    if short:
        raise InputError(f"cannot judge the window t = {tmin:g} .. {tmax:g}: "
                         + "; ".join(short) + " (give a window inside the run, or the logs "
                         "of its resumptions with --log, or --dumps none / --log none to "
                         "leave a series out)")


def _drift(name: str, series: xr.DataArray, limit: float, sigmas: float, *,
           relative: bool) -> list[Drift]:
    values = np.asarray(series.values, float)
    d, err = drift(series["time"].values, values, sigmas)
    if not math.isfinite(d):
        return []
    scale = abs(float(np.nanmean(values))) if relative else 1.0
    if relative and scale == 0:
        return []
    return [Drift(name, d / scale, err / scale, limit, relative)]


def judge(thermo: xr.Dataset | None, com: xr.Dataset | None,
          criterion: Criterion = Criterion(), candidates: int = 200) -> Verdict:
    """The earliest start t (of up to ``candidates`` sample times) from which every series
    meets ``criterion`` to the end of the run; else the drifts of the run's last part."""
    times = _sample_times(thermo, com)
    t0, t1 = float(times[0]), float(times[-1])
    latest = t1 - criterion.min_fraction * (t1 - t0)
    starts = times[times <= latest + 1e-9]
    if starts.size > candidates:
        starts = starts[np.linspace(0, starts.size - 1, candidates).astype(int)]
    for start in starts:
        if _samples(thermo, com, float(start)) < criterion.min_samples:
            break
        drifts = window_drifts(thermo, com, float(start), t1, criterion)
        if drifts and not any(d.significant for d in drifts):
            return Verdict(float(start), float(start), t1, drifts, criterion)
    if times.size < criterion.min_samples:
        return Verdict(None, t0, t1, [], criterion)
    tail = min(latest, float(times[-criterion.min_samples]))  # the shortest window judged
    drifts = window_drifts(thermo, com, tail, t1, criterion)
    steady = bool(drifts) and not any(d.significant for d in drifts)
    return Verdict(tail if steady else None, tail, t1, drifts, criterion)


def _sample_times(thermo: xr.Dataset | None, com: xr.Dataset | None) -> np.ndarray:
    """The times judged: the dumps' (the centres of mass are the thesis's criterion), else
    the log's."""
    src = com if com is not None else thermo
    if src is None:
        raise ValueError("nothing to judge: no log and no dumps")
    return np.sort(np.asarray(src["time"].values, float))


def _samples(thermo: xr.Dataset | None, com: xr.Dataset | None, start: float) -> int:
    counts = [int((np.asarray(s["time"].values) >= start).sum()) for s in (thermo, com)
              if s is not None]
    return min(counts)


def unsteady_warning(thermo: xr.Dataset | None, com: xr.Dataset | None,
                     tmin: float | None, tmax: float | None, where: str) -> str | None:
    """The warning for an averaging window [tmin, tmax] over which a series drifts (the
    criterion of :class:`Criterion`), naming the drifts and ``where`` they come from; None
    when nothing drifts or nothing can be judged."""
    times = _sample_times(thermo, com)
    lo = float(times[0]) if tmin is None else tmin
    hi = float(times[-1]) if tmax is None else tmax
    return window_warning(window_drifts(thermo, com, lo, hi), lo, hi, where)


def window_warning(drifts: list[Drift], lo: float, hi: float, where: str) -> str | None:
    """The warning that the window [lo, hi] is not steady, naming the significant ones of
    ``drifts`` and ``where`` they come from; None when none is."""
    bad = [d.describe() for d in drifts if d.significant]
    if not bad:
        return None
    return (f"the window t = {lo:g} .. {hi:g} is not steady: {'; '.join(bad)} over it "
            f"({where}); 'granflow steadiness' gives the run's steady start")
