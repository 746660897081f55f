"""Local rheology mu(I), phi(I) from steady chute profiles, and the flows it predicts.

The inertial number of a sheared granular layer is I = gamma_dot d / sqrt(P / rho_p)
(GDR MiDi 2004, Eur. Phys. J. E 14:341), with gamma_dot = du_x/dz, P the normal stress
sigma_zz, d the mean diameter and rho_p the intrinsic density. The friction coefficient
mu = -sigma_xz/sigma_zz (stress compression-positive, so sigma_xz < 0 on a chute) and the
volume fraction phi are functions of I alone in dense flow:

    mu(I) = mu_s + (mu_2 - mu_s) / (I_0 / I + 1)       (Jop, Forterre & Pouliquen 2006,
                                                        Nature 441:727)
    phi(I) = phi_max - b I                             (GDR MiDi 2004, linear)

Points are taken per height from each steady profile, with the base and surface layers
excluded by the stated criterion :data:`LAYER_RULE`: cells at least ``EXCLUDE`` diameters
above the base (z = 0) and below the free surface (where phi falls to half its maximum),
where the shear rate is positive.

A steady uniform flow at inclination theta has mu = tan(theta) at every depth (the momentum
balance, thesis Eq. 2.3), so I = I_theta = I_0 (tan theta - mu_s)/(mu_2 - tan theta) is
constant and P = phi rho_p g cos(theta) (h - z): the Bagnold profile

    u(z) = (2/3) (I_theta / d) sqrt(phi g cos theta) (h^{3/2} - (h - z)^{3/2}),
    u_mean = (2/5) (I_theta / d) sqrt(phi g cos theta) h^{3/2},

and the depth-averaged law it implies, F = u_mean / sqrt(g cos theta h)
= (2/5) I_theta sqrt(phi) h/d (no h_stop: mu(I) alone flows at any depth once
tan theta > mu_s, which is what the h_stop term of Eq. 2.5 adds).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
import xarray as xr
from scipy.optimize import least_squares

from granular_cg.closures.fields import component, gravity_magnitude, theta_deg
from granular_cg.closures.leastsq import covariance, sigmas
from granular_cg.closures.profiles import bulk_profile, cell_widths, surface_height
from granular_cg.closures.verdict import KE_DRIFT_LIMIT
from granular_cg.errors import InputError

#: cells nearer than this (in mean diameters) to the base or the surface are left out
EXCLUDE = 2.0
LAYER_RULE = (f"cells at least {EXCLUDE:g} d above the base (z = 0) and {EXCLUDE:g} d below "
              "the surface (volume fraction half its maximum), with du/dz > 0")


@dataclass
class LocalPoint:
    """One height of one steady flow: (I, mu, phi) and where it comes from."""

    I: float  # noqa: E741 - the inertial number's symbol
    mu: float
    phi: float
    z: float
    theta_deg: float
    source: str = ""


def local_points(profile: xr.Dataset, *, d: float = 1.0, rho_p: float = 6.0 / math.pi,
                 exclude: float = EXCLUDE) -> list[LocalPoint]:
    """The (I, mu, phi) of every kept height of a steady profile (module docstring)."""
    z = np.asarray(profile["z"].values, dtype=float)
    vf = bulk_profile(profile, "volume_fraction")
    ux = np.asarray(component(profile["velocity"], "x").sel(species="bulk").values, float)
    stress = profile["stress"].sel(species="bulk")
    szz = np.asarray(component(stress, "z", "z").values, float)
    sxz = np.asarray(component(stress, "x", "z").values, float)
    shear = np.gradient(np.where(np.isfinite(ux), ux, 0.0), z)
    top = surface_height(z, vf)
    keep = (z >= exclude * d) & (z <= top - exclude * d) & (shear > 0) & (szz > 0)
    theta = theta_deg(profile)
    src = str(profile.attrs.get("source", ""))
    inertial = shear * d / np.sqrt(np.where(szz > 0, szz, np.nan) / rho_p)
    return [LocalPoint(float(inertial[k]), float(-sxz[k] / szz[k]), float(vf[k]),
                       float(z[k]), theta, src) for k in np.flatnonzero(keep)]


def mu_of_I(inertial: np.ndarray, mu_s: float, mu_2: float, i0: float) -> np.ndarray:
    """Jop et al. (2006): mu_s + (mu_2 - mu_s)/(I_0/I + 1)."""
    return mu_s + (mu_2 - mu_s) / (i0 / np.asarray(inertial, dtype=float) + 1.0)


def inertial_number(tan_theta: float, mu_s: float, mu_2: float, i0: float) -> float:
    """The I at which mu(I) = tan(theta); NaN outside (mu_s, mu_2) (no steady flow)."""
    if not mu_s < tan_theta < mu_2:
        return math.nan
    return i0 * (tan_theta - mu_s) / (mu_2 - tan_theta)


@dataclass
class Rheology:
    """Fitted mu(I) and phi(I) with standard errors and the parameters' correlations."""

    mu_s: float
    mu_2: float
    I0: float
    phi_max: float
    b: float
    uncertainty: dict[str, float]
    correlation: dict[str, float]
    rms_mu: float
    rms_phi: float
    n_points: int
    n_flows: int
    rule: str = LAYER_RULE
    extra: dict[str, Any] = field(default_factory=dict)

    def mu(self, inertial: np.ndarray) -> np.ndarray:
        return mu_of_I(inertial, self.mu_s, self.mu_2, self.I0)

    def phi(self, inertial: np.ndarray | float) -> np.ndarray | float:
        return self.phi_max - self.b * np.asarray(inertial)

    def to_dict(self) -> dict[str, Any]:
        def clean(v: Any) -> Any:
            if isinstance(v, float):
                return v if math.isfinite(v) else None
            if isinstance(v, dict):
                return {k: clean(x) for k, x in v.items()}
            return v

        return clean(asdict(self))


def fit_rheology(points: list[LocalPoint]) -> Rheology:
    """Least-squares fits of mu(I) (mu_s, mu_2, I_0) and phi(I) (phi_max, b), each with the
    covariance s^2 (J^T J)^-1 (closures.leastsq), so the correlations are reported."""
    if len(points) < 5:
        raise InputError(f"{len(points)} points for the mu(I) fit: at least 5 are needed "
                         "(steady flows thicker than twice the excluded layers)")
    inertial = np.array([p.I for p in points])
    mu = np.array([p.mu for p in points])
    phi = np.array([p.phi for p in points])
    p0 = np.array([max(0.05, float(mu.min()) - 0.02), float(mu.max()) + 0.1,
                   float(np.median(inertial))])
    res = least_squares(lambda p: mu_of_I(inertial, *p) - mu, p0, x_scale="jac",
                        bounds=([0.0, 0.0, 1e-6], [5.0, 10.0, 100.0]))
    cov = covariance(res.jac, res.fun)
    err = sigmas(cov)
    A = np.column_stack([np.ones_like(inertial), -inertial])
    lin, *_ = np.linalg.lstsq(A, phi, rcond=None)
    r_phi = A @ lin - phi
    cov_phi = covariance(A, r_phi)
    err_phi = sigmas(cov_phi)
    names = ("mu_s", "mu_2", "I0")
    corr = {f"{names[i]},{names[j]}": float(cov[i, j] / (err[i] * err[j]))
            for i in range(3) for j in range(i + 1, 3)}
    corr["phi_max,b"] = float(cov_phi[0, 1] / (err_phi[0] * err_phi[1]))
    return Rheology(mu_s=float(res.x[0]), mu_2=float(res.x[1]), I0=float(res.x[2]),
                    phi_max=float(lin[0]), b=float(lin[1]),
                    uncertainty={"mu_s": float(err[0]), "mu_2": float(err[1]),
                                 "I0": float(err[2]), "phi_max": float(err_phi[0]),
                                 "b": float(err_phi[1])},
                    correlation=corr, rms_mu=float(np.sqrt(np.mean(res.fun ** 2))),
                    rms_phi=float(np.sqrt(np.mean(r_phi ** 2))), n_points=len(points),
                    n_flows=len({(p.source, p.theta_deg) for p in points}))


@dataclass
class Prediction:
    """A flow predicted from mu(I): its inertial number, volume fraction, mean velocity and
    Froude number, beside the DEM's."""

    source: str
    theta_deg: float
    h: float
    I: float  # noqa: E741
    phi: float
    u_mean: float
    u_mean_dem: float
    F: float
    error: float  # (predicted - DEM)/DEM


def bagnold_mean_velocity(rheo: Rheology, theta: float, h: float, *, d: float = 1.0,
                          g: float = 1.0) -> tuple[float, float, float]:
    """(I_theta, phi, u_mean) of the steady uniform flow of height h (module docstring);
    u_mean NaN where there is none: tan(theta) outside (mu_s, mu_2), or so steep that the
    linear phi(I) is not positive at I_theta."""
    inertial = inertial_number(math.tan(math.radians(theta)), rheo.mu_s, rheo.mu_2, rheo.I0)
    phi = float(rheo.phi(inertial))
    if not phi > 0.0:
        return inertial, phi, math.nan
    gn = g * math.cos(math.radians(theta))
    return inertial, phi, 0.4 * inertial / d * math.sqrt(phi * gn) * h ** 1.5


def predict_flow(rheo: Rheology, profile: xr.Dataset, *, d: float = 1.0) -> Prediction:
    """The mean velocity mu(I) predicts for a steady profile's inclination and height (the
    height of the Bagnold solution: the mass hold-up over phi rho_p), against the DEM's."""
    from granular_cg.closures.profiles import depth_averages

    avg = depth_averages(profile)
    theta, g = avg.theta_deg, gravity_magnitude(profile)
    z = np.asarray(profile["z"].values, dtype=float)
    vf = bulk_profile(profile, "volume_fraction")
    inertial0, phi0, _ = bagnold_mean_velocity(rheo, theta, 1.0, d=d, g=g)
    h = float(np.sum(vf * cell_widths(z))) / phi0 if phi0 > 0 else math.nan
    inertial, phi, u = bagnold_mean_velocity(rheo, theta, h, d=d, g=g)
    F = u / math.sqrt(g * math.cos(math.radians(theta)) * h) if h > 0 else math.nan
    return Prediction(avg.source, theta, h, inertial, phi, u, avg.u, F,
                      (u - avg.u) / avg.u if avg.u else math.nan)


# ------------------------------------------------------------------------- from files


def rheology_report(files: list[str], *, tmin: float | None = None, tmax: float | None = None,
                    arrest_froude: float = 0.02, d: float = 1.0,
                    rho_p: float = 6.0 / math.pi,
                    min_volume_fraction: float | None = None,
                    steady_tolerance: float | None = None,
                    ke_drift_limit: float | None = KE_DRIFT_LIMIT) -> dict[str, Any]:
    """mu(I) and phi(I) fitted to the flowing runs of ``files``, each flow's mean velocity
    predicted from a fit that leaves that flow out (leave-one-out), and the depth-averaged
    law mu(I) implies beside the DEM's F. A flow whose depth-averaged volume fraction is
    below ``min_volume_fraction`` (a granular gas, not a dense flow) is left out and listed;
    so is one whose depth-averaged friction differs from tan(theta) by more than
    ``steady_tolerance`` (relative: still accelerating or decelerating, Eq. 2.3) or whose
    kinetic energy drifts beyond ``ke_drift_limit`` over the averaging window (the friction
    fit's rule, :func:`~granular_cg.closures.profiles.unsteady_reasons`), since its local
    mu is not the steady rheology's."""
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.profiles import depth_averages, not_steady, steady_rule

    profiles, arrested, dilute, unsteady = {}, [], {}, {}
    for f in files:
        prof = steady_profile(open_fields(f, need=("velocity", "stress", "volume_fraction")),
                              tmin, tmax)
        prof.attrs["source"] = f
        avg = depth_averages(prof)
        if not avg.F > arrest_froude:
            arrested.append(f)
        elif min_volume_fraction is not None and not avg.volume_fraction >= min_volume_fraction:
            dilute[f] = avg.volume_fraction
        elif (record := not_steady(f, avg.friction_ratio, avg.ke_drift, avg.ke_drift_error,
                                   steady_tolerance, ke_drift_limit, "rheology")) is not None:
            unsteady[f] = record
        else:
            profiles[f] = prof
    if not profiles:
        named = "; ".join([*(f"{f}: arrested" for f in arrested),
                           *(f"{f}: dilute (phi_h {v:.3f})" for f, v in dilute.items()),
                           *(f"{f}: not steady ({'; '.join(r['reasons'])})"
                             for f, r in unsteady.items())][:5])
        raise InputError(f"none of the {len(files)} runs is a dense steady flow to fit mu(I) "
                         f"to ({len(arrested)} arrested, {len(dilute)} dilute, "
                         f"{len(unsteady)} not steady: {named}); --steady-tolerance and "
                         "--min-volume-fraction set the rules")
    points = {f: local_points(p, d=d, rho_p=rho_p) for f, p in profiles.items()}
    every = [q for pts in points.values() for q in pts]
    fit = fit_rheology(every)
    held = []
    for f, prof in profiles.items():
        rest = [q for g, pts in points.items() if g != f for q in pts]
        if len(rest) < 5:
            continue
        pred = predict_flow(fit_rheology(rest), prof, d=d)
        held.append({**asdict(pred), "points_of_this_flow": len(points[f])})
    errors = np.array([h["error"] for h in held if math.isfinite(h["error"])])
    return {"rheology": fit.to_dict(), "method": (
        "least squares of mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1) (Jop et al. 2006) and "
        "phi(I) = phi_max - b I on per-height points, I = (du/dz) d/sqrt(sigma_zz/rho_p), "
        "mu = -sigma_xz/sigma_zz; " + LAYER_RULE + "; uncertainty sqrt(diag(s^2 (J^T J)^-1))"),
            "d": d, "rho_p": rho_p, "arrest_froude": arrest_froude, "arrested": arrested,
            "min_volume_fraction": min_volume_fraction, "not_dense": dilute,
            "steady_tolerance": steady_tolerance,
            "ke_drift_limit": None if steady_tolerance is None else ke_drift_limit,
            "steady_rule": steady_rule(steady_tolerance, ke_drift_limit),
            "not_steady": unsteady,
            "flows": {f: len(p) for f, p in points.items()},
            "held_out": held,
            "held_out_rms_error": float(np.sqrt(np.mean(errors ** 2))) if errors.size else None,
            "held_out_max_error": float(np.max(np.abs(errors))) if errors.size else None,
            "depth_averaged_law": ("F = (2/5) I(theta) sqrt(phi(I)) h/d with I(theta) = I0 "
                                   "(tan theta - mu_s)/(mu_2 - tan theta): no h_stop, F "
                                   "linear in h through the origin")}
