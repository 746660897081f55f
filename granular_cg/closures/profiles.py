"""Depth-averaged flow quantities from a steady depth profile (thesis Ch. 2.1, docs/science.md
sec. 6; Weinhart et al. 2012).

Definitions (z normal to the base, bulk fields only, integrals over the whole profile):

- mass hold-up ``M = int rho dz`` (mass per unit base area);
- flow density ``rho_h = int rho^2 dz / M`` (mass-weighted mean density: for a uniform
  layer of density rho0 and height H this is rho0, so that ``h = M / rho_h = H`` exactly);
- flow height ``h = M / rho_h`` (used by every fit), and likewise the flow's volume
  fraction ``phi_h = int phi^2 dz / int phi dz`` (the layer's, not diluted by the air above
  it: a dense flow is at 0.4-0.6, a granular gas below 0.3); a second estimate ``h_surface =
  z_s - z_base`` with z_s the highest point where the bulk volume fraction is at least
  ``surface_fraction`` times its maximum (linearly interpolated);
- depth-averaged velocity ``u = int rho u_x dz / M`` (mass flux over hold-up);
- Froude number ``F = u / sqrt(g cos(theta) h)`` (Eq. 2.5);
- shape factor ``alpha = M int rho u_x^2 dz / (int rho u_x dz)^2`` (mean(u^2)/mean(u)^2);
- earth-pressure ratio ``K = int sigma_xx dz / int sigma_zz dz``;
- basal friction ``mu_base = -sigma_xz / sigma_zz`` at ``z_base`` (compression-positive
  stress: sigma_xz < 0 on a chute, so mu_base = tan(theta) in steady flow), and its
  depth-integrated counterpart ``mu_depth = -int sigma_xz dz / int sigma_zz dz`` (also
  tan(theta) in steady flow; less sensitive to how the fields resolve the base);
- velocity shape: ``u_x(z) = u_slip + U (1 - (1 - zeta)^n)``, ``zeta = (z - z_base)/h``,
  fitted on the flowing layer; Bagnold's profile has ``n = 3/2`` (Eq. 4.20).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import least_squares

from granular_cg.closures.fields import (
    cell_widths,
    component,
    gravity_magnitude,
    theta_deg,
)
from granular_cg.closures.leastsq import covariance, sigmas
from granular_cg.closures.verdict import KE_DRIFT_LIMIT
from granular_cg.errors import InputError


@dataclass
class DepthAverages:
    """The depth-averaged quantities of one steady profile (see module docstring)."""

    theta_deg: float
    h: float
    h_surface: float
    mass_holdup: float
    density: float
    u: float
    F: float
    alpha: float
    K: float
    mu_base: float
    mu_depth: float
    bagnold_n: float
    bagnold_n_err: float
    u_slip: float
    source: str = ""
    volume_fraction: float = math.nan
    #: the kinetic energy's relative drift over the averaging window and its error (two
    #: standard errors), from the run's logs (coarse-grain's ``ke_drift``); NaN: not recorded
    ke_drift: float = math.nan
    ke_drift_error: float = math.nan

    @property
    def friction_ratio(self) -> float:
        """mu_depth / tan(theta): 1 in steady uniform flow (Eq. 2.3)."""
        return friction_ratio(self.mu_depth, self.theta_deg)

    def to_dict(self) -> dict[str, Any]:
        return {k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in asdict(self).items()}


#: without a steadiness rule, a fit warns of each flow further than this from tan(theta)
UNSTEADY_WARN = 0.01


def ke_drift(attrs: dict[str, Any]) -> tuple[float, float]:
    """(drift, error) of the kinetic energy over a fields file's averaging window, as
    coarse-grain records it from the run's logs (``ke_drift``, ``ke_drift_error``); NaN
    when the file records none."""
    try:
        return float(attrs["ke_drift"]), float(attrs["ke_drift_error"])
    except (KeyError, TypeError, ValueError):
        return math.nan, math.nan


def unsteady_reasons(ratio: float, drift: float, error: float, tolerance: float | None,
                     ke_limit: float | None) -> list[str]:
    """Why a flow is not steady: its depth-averaged friction off tan(theta) by more than
    ``tolerance`` (Eq. 2.3), its kinetic energy drifting by more than ``ke_limit`` of its
    mean and by more than the drift's error over the averaging window. [] when steady (or
    when a measure is unknown or its limit None)."""
    out = []
    if tolerance is not None and not abs(ratio - 1.0) <= tolerance:
        out.append(f"depth-averaged friction {ratio:.4f} tan theta (tolerance {tolerance:g})")
    if (ke_limit is not None and math.isfinite(drift) and abs(drift) > ke_limit
            and abs(drift) > error):
        out.append(f"kinetic energy {100 * drift:+.1f} % +- {100 * error:.1f} % over the "
                   f"averaging window (limit {100 * ke_limit:g} %)")
    return out


def steady_rule(tolerance: float | None, ke_limit: float | None) -> str | None:
    """The steadiness rule of the fits, in words (None: no rule)."""
    if tolerance is None:
        return None
    rule = (f"flowing runs with |mu_depth / tan(theta) - 1| <= {tolerance:g} (depth-averaged "
            "friction)")
    if ke_limit is None:
        return rule
    return (rule + f" and no drift of the kinetic energy beyond {100 * ke_limit:g} % of its "
            "mean over the averaging window (linear fit; within 2 standard errors, for the "
            "series' autocorrelation, is none; "
            "from the run's logs, as coarse-grain records it: ke_drift)")


def warn_if_unsteady(source: str, ratio: float, fit: str, drift: float = math.nan,
                     error: float = math.nan) -> None:
    """Warn that a flow kept in ``fit`` is not steady by the 1 % measure or by its kinetic
    energy's drift (no rule given)."""
    import warnings

    for why in unsteady_reasons(ratio, drift, error, UNSTEADY_WARN, KE_DRIFT_LIMIT):
        warnings.warn(f"{source}: not a steady flow ({why}) in the {fit} fit; "
                      "--steady-tolerance leaves such runs out", stacklevel=4)


def warn_if_unjudged(source: str, drift: float, fit: str) -> None:
    """Warn that a flow's kinetic energy could not be judged (its file records no drift)."""
    import warnings

    if not math.isfinite(drift):
        warnings.warn(f"{source}: records no drift of the kinetic energy over its window "
                      "(coarse-grain found no engine log covering it beside the dumps): "
                      f"judged steady in the {fit} fit by its depth-averaged friction only",
                      stacklevel=4)


def not_steady(source: str, ratio: float, drift: float | None, error: float | None,
               tolerance: float | None, ke_limit: float | None, fit: str
               ) -> dict[str, Any] | None:
    """One flowing run judged by the fits' steadiness rule (:func:`unsteady_reasons`):
    None when ``fit`` keeps it, warning without a rule (``tolerance`` None) of each measure
    it fails and with one of a drift its file does not record; else what the fit lists of
    it in ``not_steady``."""
    from granular_cg.closures.friction_fit import finite_or_none

    drift, error = (math.nan if v is None else float(v) for v in (drift, error))
    if tolerance is None:
        warn_if_unsteady(source, ratio, fit, drift, error)
        return None
    why = unsteady_reasons(ratio, drift, error, tolerance, ke_limit)
    if not why:
        warn_if_unjudged(source, drift, fit)
        return None
    return {"mu_depth_over_tan_theta": ratio, "ke_drift": finite_or_none(drift),
            "ke_drift_error": finite_or_none(error), "reasons": why}


def friction_ratio(mu_depth: float | None, theta_deg: float) -> float:
    """The depth-averaged friction over tan(theta), the steadiness measure of every fit
    (1 in a steady uniform flow, Eq. 2.3; below 1 while it accelerates); NaN if unknown."""
    if mu_depth is None:
        return math.nan
    return mu_depth / math.tan(math.radians(theta_deg))


def bulk_profile(ds: xr.Dataset, name: str) -> np.ndarray:
    """The bulk profile of variable ``name`` as a float array over ``z``."""
    return np.asarray(ds[name].sel(species="bulk").values, dtype=float)


def mass_holdup(z: np.ndarray, rho: np.ndarray) -> float:
    """M = int rho dz (midpoint rule on the cells)."""
    return float(np.sum(rho * cell_widths(z)))


def flow_height(z: np.ndarray, rho: np.ndarray) -> tuple[float, float]:
    """(h, rho_h): h = M/rho_h with rho_h = int rho^2 dz / M (module docstring)."""
    dz = cell_widths(z)
    m = float(np.sum(rho * dz))
    if m <= 0:
        raise InputError("the bulk density profile is empty (no mass): cannot define a "
                         "flow height")
    rho_h = float(np.sum(rho * rho * dz)) / m
    return m / rho_h, rho_h


def surface_height(z: np.ndarray, vf: np.ndarray, fraction: float = 0.5) -> float:
    """Highest z where the volume fraction is ``fraction`` of its maximum (interpolated)."""
    level = fraction * float(np.max(vf))
    above = np.flatnonzero(vf >= level)
    if above.size == 0:
        return math.nan
    k = int(above[-1])
    if k + 1 >= z.size:
        return float(z[k])
    v0, v1 = vf[k], vf[k + 1]
    return float(z[k] + (v0 - level) / (v0 - v1) * (z[k + 1] - z[k]))


def interpolate_at(z: np.ndarray, f: np.ndarray, z0: float) -> float:
    """Linear interpolation of f at z0 (clamped to the profile)."""
    return float(np.interp(z0, z, f))


def bagnold_fit(zeta: np.ndarray, u: np.ndarray) -> tuple[float, float, float, float]:
    """Fit u = u_slip + U (1 - (1 - zeta)^n) on 0 <= zeta <= 1; returns (n, sigma_n, u_slip, U).

    Bagnold's rheology gives n = 3/2 (thesis Eq. 4.20); sigma_n from the Jacobian.
    """
    keep = (zeta >= 0) & (zeta <= 1) & np.isfinite(u)
    zeta, u = zeta[keep], u[keep]
    if zeta.size < 4 or np.ptp(u) <= 0:
        return math.nan, math.nan, math.nan, math.nan

    def model(p: np.ndarray) -> np.ndarray:
        return p[0] + p[1] * (1.0 - (1.0 - zeta) ** p[2])

    p0 = np.array([float(u[0]), float(u.max() - u[0]), 1.5])
    res = least_squares(lambda p: model(p) - u, p0,
                        bounds=([-np.inf, 0, 0.05], [np.inf, np.inf, 20]),
                        x_scale="jac", xtol=1e-14, ftol=1e-14, gtol=1e-14)
    err = float(sigmas(covariance(res.jac, res.fun))[2])
    return float(res.x[2]), err, float(res.x[0]), float(res.x[1])


def depth_averages(profile: xr.Dataset, *, z_base: float = 0.0,
                   surface_fraction: float = 0.5) -> DepthAverages:
    """The depth-averaged quantities of a steady profile (no ``time`` dimension)."""
    src = str(profile.attrs.get("source", ""))
    z = np.asarray(profile["z"].values, dtype=float)
    rho = bulk_profile(profile, "density")
    vf = bulk_profile(profile, "volume_fraction")
    ux = np.asarray(component(profile["velocity"], "x").sel(species="bulk").values, float)
    ux_fit = ux
    ux = np.where(np.isfinite(ux), ux, 0.0)
    stress = profile["stress"].sel(species="bulk")
    sxx = np.asarray(component(stress, "x", "x").values, float)
    szz = np.asarray(component(stress, "z", "z").values, float)
    sxz = np.asarray(component(stress, "x", "z").values, float)
    if "momentum_density" in profile.data_vars:
        px = np.asarray(component(profile["momentum_density"], "x").sel(species="bulk").values,
                        float)
    else:
        px = rho * ux
    dz = cell_widths(z)
    h, rho_h = flow_height(z, rho)
    m = mass_holdup(z, rho)
    mom = float(np.sum(px * dz))
    u = mom / m
    theta = theta_deg(profile)
    g = gravity_magnitude(profile)
    gn = g * math.cos(math.radians(theta))
    alpha = m * float(np.sum(px * ux * dz)) / mom**2 if mom != 0 else math.nan
    szz_int = float(np.sum(szz * dz))
    K = float(np.sum(sxx * dz)) / szz_int if szz_int != 0 else math.nan
    mu_depth = -float(np.sum(sxz * dz)) / szz_int if szz_int != 0 else math.nan
    szz_b = interpolate_at(z, szz, z_base)
    mu_base = -interpolate_at(z, sxz, z_base) / szz_b if szz_b != 0 else math.nan
    z_s = surface_height(z, vf, surface_fraction)
    if np.nanmax(np.abs(ux_fit), initial=0.0) > 1e-3 * math.sqrt(gn * h):
        n, n_err, u_slip, _ = bagnold_fit((z - z_base) / h, ux_fit)
    else:  # arrested: no velocity profile to fit
        n = n_err = u_slip = math.nan
    vf_mass = np.nan_to_num(vf)
    ke = ke_drift(profile.attrs)
    phi_h = flow_height(z, vf_mass)[1] if np.sum(vf_mass) > 0 else math.nan
    return DepthAverages(theta_deg=theta, h=h, h_surface=z_s - z_base, mass_holdup=m,
                         density=rho_h, u=u, F=u / math.sqrt(gn * h), alpha=alpha, K=K,
                         mu_base=mu_base, mu_depth=mu_depth, bagnold_n=n,
                         bagnold_n_err=n_err, u_slip=u_slip, source=src,
                         volume_fraction=phi_h, ke_drift=ke[0], ke_drift_error=ke[1])
