"""The fit pipelines of ``granflow fit-closure`` as library functions (files in, results out).

- :func:`fit_friction_from_files`: steady runs -> the friction law mu(h, F) (Eq. 2.5-2.7);
- :func:`segregation_from_files`: one run's steady profile (and dumps) -> stress fractions,
  B^nu (Eq. 5.13-5.16), D_com and its centre-of-mass series (Sec. 4.3.2);
- :func:`segregation_map_from_files`: many runs -> D_com(s, r) and the exponent a of s^a = r.

Each returns what the command writes; the command only parses options and writes files.
"""

from __future__ import annotations

import csv
import math
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import xarray as xr

from granular_cg.closures.verdict import KE_DRIFT_LIMIT
from granular_cg.errors import InputError
from granular_cg.io import manifest as mf
from granular_cg.io.output import provenance
from granular_cg.io.snapshot import Snapshot, TypeMap

Progress = Callable[[int], None]


@dataclass
class FrictionResult:
    law: Any  # continuum.friction.FrictionLaw, with its report in law.extra
    fit: Any  # closures.friction_fit fit result (rms, covariance)
    flow: list = field(default_factory=list)  # flowing points
    hstop: list = field(default_factory=list)  # h_stop points


def read_hstop_points(path: str) -> list:
    """h_stop points from a CSV table or from the JSON of ``granflow analyze arrest``."""
    if path.lower().endswith(".json"):
        from granular_cg.closures.arrest import hstop_points

        return hstop_points(path)
    return read_hstop_table(path)


def read_hstop_table(path: str) -> list:
    """h_stop points from a CSV with columns ``theta`` (degrees) and ``h_stop``."""
    from granular_cg.closures.friction_fit import HStopPoint

    rows = []
    with open(path, newline="") as fh:
        reader = csv.DictReader(fh)
        if not reader.fieldnames or not {"theta", "h_stop"} <= set(reader.fieldnames):
            raise InputError("expected a CSV header with columns 'theta' (degrees) and "
                             "'h_stop'", path=path)
        for line, row in enumerate(reader, start=2):
            try:
                rows.append(HStopPoint(float(row["theta"]), float(row["h_stop"]), path))
            except (TypeError, ValueError) as exc:
                raise InputError(f"expected numbers in 'theta' and 'h_stop' ({exc})",
                                 path=path, where=f"line {line}") from exc
    if not rows:
        raise InputError("no h_stop rows", path=path)
    return rows


def fit_friction_from_files(fields: Sequence[str], *, tmin: float | None = None,
                            tmax: float | None = None, z_base: float = 0.0,
                            surface_fraction: float = 0.5, arrest_froude: float = 0.02,
                            hstop_estimate: str = "arrested",
                            hstop_csv: str | Sequence[str] | None = None,
                            fixed: dict[str, float] | None = None,
                            d: float | None = None,
                            steady_tolerance: float | None = None,
                            min_volume_fraction: float | None = None,
                            weighting: str = "groups",
                            ke_drift_limit: float | None = KE_DRIFT_LIMIT) -> FrictionResult:
    """Fit (delta1, delta2, A, beta, gamma) of Eq. 2.5-2.7 jointly to steady runs.

    A flowing run is steady when its depth-averaged friction -int sigma_xz dz/int sigma_zz
    dz equals tan(theta) to ``steady_tolerance`` (the momentum balance of a steady uniform
    flow, thesis Eq. 2.3; the base layer's own value, read at z_base inside the kernel's
    reach of the base, is not used for it) and its kinetic energy does not drift by more
    than ``ke_drift_limit`` of its mean over the averaging window (significantly: beyond
    two standard errors; the drift coarse-grain records from the run's logs); runs that are
    not are left out of the fit and listed with the reasons (``steady_tolerance`` None:
    keep every run, warning of each unsteady one). The law is one of dense flows: a flowing
    run whose depth-averaged volume fraction phi_h = int phi^2 dz / int phi dz is below
    ``min_volume_fraction`` (a thin layer on a steep slope turned into a granular gas;
    :func:`~granular_cg.closures.profiles.depth_averages`) is left out and listed too
    (None: keep it, with a warning below 0.3)."""
    from granular_cg.closures import profiles
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.friction_fit import (
        FlowPoint,
        fit_friction_law,
        friction_report,
        hstop_lower_bounds,
        split_arrested,
    )
    from granular_cg.closures.profiles import depth_averages

    points = []
    for path in fields:
        ds = open_fields(path)
        prof = steady_profile(ds, tmin, tmax)
        avg = depth_averages(prof, z_base=z_base, surface_fraction=surface_fraction)
        if d is None and "diameter" in ds.coords:
            d = float(ds["diameter"].sel(species="bulk"))
        extra = {k: v for k, v in avg.to_dict().items()
                 if k not in ("theta_deg", "h", "F", "source")}
        points.append(FlowPoint(avg.theta_deg, avg.h, avg.F, path, extra))
    d = d if d and d > 0 else 1.0
    points, unsteady = _steady_only(points, arrest_froude, steady_tolerance, ke_drift_limit)
    points, dilute = _dense_only(points, arrest_froude, min_volume_fraction)
    flow, hstop = split_arrested(points, arrest_froude, hstop_estimate)
    bounds = (hstop_lower_bounds(points, arrest_froude) if hstop_estimate == "bracket" else
              split_arrested(points, arrest_froude, "arrested")[1]  # every arrested run
              if hstop_estimate == "none" else [])
    for table in [hstop_csv] if isinstance(hstop_csv, str) else hstop_csv or ():
        hstop = hstop + read_hstop_points(table)
    fit = fit_friction_law(flow, hstop, d=d, fixed=fixed or {}, weighting=weighting)
    law = friction_report(fit, flow, hstop, list(fields), fixed or {})
    law.extra.update({**provenance(), "h_stop_estimate": hstop_estimate,
                      "h_stop_lower_bounds": [{"theta_deg": b.theta_deg, "h_stop_above": b.h_stop,
                                               "source": b.source} for b in bounds],
                      "arrest_froude": arrest_froude,
                      "steady_tolerance": steady_tolerance,
                      "ke_drift_limit": None if steady_tolerance is None else ke_drift_limit,
                      "steady_rule": profiles.steady_rule(steady_tolerance, ke_drift_limit),
                      "not_steady": unsteady,
                      "dense_rule": (None if min_volume_fraction is None else
                                     f"flowing runs with phi_h >= {min_volume_fraction:g} "
                                     "(phi_h = int phi^2 dz / int phi dz)"),
                      "not_dense": dilute,
                      "definitions": {"h": "mass hold-up / mass-weighted mean density",
                                      "F": "u / sqrt(g cos(theta) h)",
                                      "u": "mass flux / mass hold-up"}})
    return FrictionResult(law, fit, flow, hstop)


#: below this depth-averaged volume fraction a flow is a granular gas, not a dense flow
DILUTE = 0.3


def _dense_only(points: list, arrest_froude: float, minimum: float | None
                ) -> tuple[list, list[dict]]:
    """The points of arrested runs and of dense flowing ones, and the flowing runs left
    out as dilute (below ``minimum``); with no minimum, a warning names each flow below
    :data:`DILUTE`."""
    keep, out = [], []
    for p in points:
        phi = p.extra.get("volume_fraction", math.nan)
        if p.F > arrest_froude and minimum is not None and not phi >= minimum:
            out.append({"source": p.source, "theta_deg": p.theta_deg, "h": p.h, "F": p.F,
                        "volume_fraction": phi})
            continue
        if p.F > arrest_froude and minimum is None and phi < DILUTE:
            warnings.warn(f"{p.source}: a dilute flow (depth-averaged volume fraction "
                          f"{phi:.3f}, h = {p.h:.3g}, F = {p.F:.3g}) in a law of dense flows; "
                          "--min-volume-fraction leaves such runs out", stacklevel=3)
        keep.append(p)
    return keep, out


def _steady_only(points: list, arrest_froude: float, tolerance: float | None,
                 ke_limit: float | None = KE_DRIFT_LIMIT) -> tuple[list, list[dict]]:
    """The points of arrested runs and of steady flowing ones, and the flowing runs left
    out as not steady: their depth-averaged friction against tan(theta) and their kinetic
    energy's drift over the averaging window (:func:`~granular_cg.closures.profiles.
    not_steady`; the drift only with a ``tolerance``, as one rule)."""
    from granular_cg.closures.profiles import friction_ratio, not_steady

    keep, out = [], []
    for p in points:
        record = None if p.F <= arrest_froude else not_steady(
            p.source, friction_ratio(p.extra.get("mu_depth"), p.theta_deg),
            p.extra.get("ke_drift"), p.extra.get("ke_drift_error"), tolerance, ke_limit,
            "friction")
        if record is None:
            keep.append(p)
        else:
            out.append({"source": p.source, "theta_deg": p.theta_deg, "h": p.h, "F": p.F,
                        **record})
    return keep, out


def com_from_dumps(pattern: str, manifest: str | None = "auto",
                   fallback: TypeMap | None = None, z_origin: float = 0.0,
                   progress: Progress | None = None, *, species_types: str | None = None,
                   boundary_types: str | None = None, dt: float | None = None,
                   axis: int = 2) -> xr.Dataset:
    """Centre-of-mass series along the normal ``axis`` (2: z) of the particle dumps matching
    ``pattern`` (streamed, one snapshot in memory at a time; contacts are not read).
    ``fallback`` is the type map to use where neither the options nor the dumps' own
    manifest tell one."""
    from granular_cg.closures.segregation_fit import com_series
    from granular_cg.io.stream import open_source

    source = open_source([pattern], contacts=None, manifest=manifest, dt=dt,
                         species_types=species_types, boundary_types=boundary_types)
    try:
        tm = source.type_map
    except InputError:
        if fallback is None:
            raise
        tm = fallback

    def snaps() -> Iterator[Snapshot]:
        for snap in source:
            if progress is not None:
                progress(1)
            yield snap

    return com_series(snaps(), tm, z_origin=z_origin, axis=axis)


@dataclass
class SegregationResult:
    report: dict[str, Any]  # the segregation JSON
    profile: xr.Dataset  # the steady profile the fractions come from
    series: xr.Dataset | None = None  # centre-of-mass series (with dumps)


def segregation_from_files(fields: str, *, tmin: float | None = None,
                           tmax: float | None = None, z_base: float = 0.0,
                           vf_fraction: float = 0.5, dumps: str | None = None,
                           manifest: str | None = "auto",
                           progress: Progress | None = None, theta: float | None = None,
                           species_types: str | None = None,
                           boundary_types: str | None = None,
                           dt: float | None = None) -> SegregationResult:
    """Stress fractions, B^nu (Eq. 5.13-5.16) and D_com of one run. ``theta`` (degrees)
    overrides the inclination the fields file tells; ``species_types``, ``boundary_types``
    and ``dt`` read dumps that have no run-chute manifest."""
    from granular_cg.closures.fields import manifest as ds_manifest
    from granular_cg.closures.fields import open_fields, species_labels, steady_profile
    from granular_cg.closures.segregation_report import closure_report, com_report

    ds = open_fields(fields, need=("contact_stress", "kinetic_stress"))
    if theta is not None:
        ds.attrs["theta_deg"] = float(theta)
    labels = species_labels(ds)
    if len(labels) < 2:
        raise InputError(f"segregation needs at least two species, found {labels}",
                         path=fields)
    prof = steady_profile(ds, tmin, tmax)
    report = closure_report(ds, prof, z_base=z_base, vf_fraction=vf_fraction)
    report["selection"].update({"tmin": tmin, "tmax": tmax})
    report.update({"inputs": {"fields": fields, "dumps": dumps}, **provenance()})
    series = None
    if dumps:
        fallback = mf.resolve_type_map(ds_manifest(ds) or None)
        axis = "xyz".index(str(ds.attrs.get("normal_axis", "z")))
        series = com_from_dumps(dumps, manifest, fallback, z_base, progress,
                                species_types=species_types, boundary_types=boundary_types,
                                dt=dt, axis=axis)
        report.update(com_report(series, labels, tmin, tmax))
        series.attrs.update({"source": dumps, **provenance()})
    return SegregationResult(report, prof, series)


def segregation_map_from_files(runs: Sequence[str], *, tmin: float | None = None,
                               tmax: float | None = None, z_base: float = 0.0,
                               method: str = "tanh") -> tuple[xr.Dataset, dict[str, Any]]:
    """D_com over (s, r) and the fitted exponent a of the line s^a = r (Fig. 4.4): the map
    dataset and the report."""
    from granular_cg.closures.segregation_map import collect_points, fit_exponent, map_dataset

    points = collect_points(list(runs), tmin, tmax, z_base)
    fit = fit_exponent(points, method)
    ds = map_dataset(points, fit)
    ds.attrs.update({**provenance(), "inputs": list(runs)})
    report = {"a": fit.a, "uncertainty": {"a": fit.sigma}, "method": fit.method,
              "model": "D_com = D_max tanh((a ln s - ln r)/w)" if fit.method == "tanh"
              else "D_com = b_s ln s + b_r ln r, a = -b_s/b_r",
              "parameters": fit.parameters, "rms_residual": fit.rms,
              "points": [p.__dict__ for p in points], "inputs": list(runs), **provenance()}
    return ds, report
