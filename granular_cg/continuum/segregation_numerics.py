"""Shock-capturing finite-volume solvers of the segregation equation (thesis Eq. 4.9, 4.10).

Two problems, both with no flux through the base and the surface (J = 0 at z = 0, 1):

- :func:`march_steady`: the steady problem  d_x phi + d_psi J(phi) = 0  on cells uniform in
  the depth-integrated coordinate psi (Eq. 4.13), marched downstream with x as time
  (cells in psi are columns of equal volume flux, so sum(phi) dpsi, the species-1 flux, is
  conserved to round-off);
- :func:`solve_unsteady`: d_t phi + d_x(u phi) + d_z J = 0 on a uniform (x, z) grid with an
  inflow at x = 0 and a free outflow at x = L.

Both use MUSCL reconstruction with a TVD limiter, the exact Godunov flux of the (possibly
non-convex) J = -S c(z) G(phi) (:func:`~granular_cg.continuum.segregation_flux.godunov_flux`),
upwind fluxes u phi in x (u > 0) and the two-stage SSP Runge-Kutta (Heun) step. The rate
S(z) c(z) may vary with depth. With a diffusivity (Gray & Chugunov 2006;
:mod:`~granular_cg.continuum.segregation_diffusion`) each stage takes the diffusive flux
implicitly, p = (I - h A)^-1 (phi + h R(phi)), which conserves each column's content, keeps
the step's stability limit that of the segregation flux alone and has the semi-discrete
steady state as its fixed point.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from granular_cg.continuum.fv import get_limiter, limited_slopes, muscl_faces
from granular_cg.continuum.segregation_diffusion import diffuse, diffusion_matrix
from granular_cg.continuum.segregation_flux import (
    SegregationClosure,
    VelocityProfile,
    godunov_flux,
)
from granular_cg.errors import GranflowError
from granular_cg.progress import progress_bar


def inflow_profile(kind: str, phi0: float, edges_psi: np.ndarray, size_ratio: float
                   ) -> np.ndarray:
    """Cell averages in psi of the inflow phi(0, psi).

    ``homogeneous``: phi0 everywhere. ``graded`` (normally graded): the smaller species on
    top of the larger, with the interface where the species-1 share of the volume flux is
    phi0 (psi = 1 - phi0 when species 1 is the small one, s > 1; psi = phi0 otherwise).
    """
    if not 0.0 <= phi0 <= 1.0:
        raise GranflowError(f"inflow volume fraction phi0 must be in [0, 1], got {phi0}")
    a, b = edges_psi[:-1], edges_psi[1:]
    if kind == "homogeneous":
        return np.full(len(a), float(phi0))
    if kind == "graded":
        if size_ratio >= 1.0:  # species 1 small: on top, psi in [1 - phi0, 1]
            lo, hi = 1.0 - phi0, 1.0
        else:  # species 1 large: at the base, psi in [0, phi0]
            lo, hi = 0.0, phi0
        return np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None) / (b - a)
    raise GranflowError(f"unknown inflow {kind!r}; expected 'homogeneous' or 'graded'")


#: heights -> (rate S(z) c(z), diffusivity D(z)) at those heights
Coefficients = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


@dataclass
class SteadyResult:
    x: np.ndarray            # station positions (cell centres in x)
    psi_edges: np.ndarray
    phi: np.ndarray          # (nx, nz) cell averages in psi
    flux_integral: np.ndarray  # sum(phi dpsi) at each station: the species-1 volume flux
    steps: int
    info: dict = field(default_factory=dict)


def _rhs_psi(phi: np.ndarray, closure: SegregationClosure, rate_faces: np.ndarray,
             dpsi: np.ndarray, limiter: Callable) -> np.ndarray:
    """-(J_{i+1/2} - J_{i-1/2})/dpsi_i with J = 0 at the base and the surface."""
    left, right = muscl_faces(phi, limiter)
    j = np.zeros(phi.size + 1)
    j[1:-1] = godunov_flux(closure, rate_faces, left, right)
    return -(j[1:] - j[:-1]) / dpsi


#: an implicit stage: (h, state) -> (I - h A)^-1 state
Implicit = Callable[[float, np.ndarray], np.ndarray]


def implicit_diffusion(K_faces: np.ndarray, widths: np.ndarray, axis: int = -1
                       ) -> Implicit | None:
    """The backward-Euler diffusion stage for face diffusivities K (None where all are 0);
    the banded matrix is cached for the step length. The solution p of (I - h A) p = b is
    written back in flux form, b - h (F_{i+1/2} - F_{i-1/2})/w_i with F from p, so that the
    column content changes only by the telescoping sum of the fluxes (the solve's own
    round-off would otherwise accumulate over the steps)."""
    K = np.asarray(K_faces, dtype=float)
    if not np.any(K > 0):
        return None
    w = np.asarray(widths, dtype=float)
    k = K / (0.5 * (w[:-1] + w[1:]))
    cache: dict[float, np.ndarray] = {}

    def solve(h: float, state: np.ndarray) -> np.ndarray:
        if h not in cache:
            cache.clear()
            cache[h] = diffusion_matrix(K_faces, widths, h)
        p = np.moveaxis(diffuse(cache[h], state, axis=axis), axis, -1)
        flux = np.zeros(p.shape[:-1] + (p.shape[-1] + 1,))
        flux[..., 1:-1] = -k * np.diff(p, axis=-1)
        out = np.moveaxis(state, axis, -1) - h * np.diff(flux, axis=-1) / w
        return np.moveaxis(out, -1, axis)
    return solve


def march_stations(rhs: Callable[[np.ndarray], np.ndarray], phi: np.ndarray,
                   stations: np.ndarray, dx_max: float, *, quiet: bool = True,
                   desc: str = "segregation (steady)", implicit: Implicit | None = None
                   ) -> tuple[np.ndarray, int]:
    """March d_x phi = rhs(phi) (+ the implicit part) with two-stage SSP Runge-Kutta steps
    of at most dx_max from x = 0 through the increasing ``stations``; phi at each station
    stacked on a new first axis, and the number of steps."""
    phi = phi.copy()
    out = []
    x, steps = 0.0, 0
    with progress_bar(total=len(stations), quiet=quiet, desc=desc, unit="station") as bar:
        for xs in stations:
            while x < xs:
                h = min(dx_max, xs - x)
                if implicit is None:
                    p1 = phi + h * rhs(phi)
                    phi = 0.5 * (phi + p1 + h * rhs(p1))
                else:
                    p1 = implicit(h, phi + h * rhs(phi))
                    phi = 0.5 * (phi + implicit(h, p1 + h * rhs(p1)))
                x = xs if h == xs - x else x + h
                steps += 1
            out.append(phi.copy())
            bar.update()
    return np.stack(out), steps


def march_steady(closure: SegregationClosure, profile: VelocityProfile, S: float,
                 phi_in: np.ndarray, length: float, nx: int, *, cfl: float = 0.45,
                 limiter: str = "mc", quiet: bool = True,
                 coefficients: Coefficients | None = None) -> SteadyResult:
    """March the steady problem from x = 0 to ``length`` on len(phi_in) uniform psi cells,
    recording the solution at the ``nx`` x-cell centres (x_j = (j + 1/2) length/nx).

    ``coefficients(z)`` gives the rate S(z) c(z) and the diffusivity D(z) at heights z
    (default: S c(z) and no diffusion); the diffusivity in psi is D u (d_z = u d_psi)."""
    if length <= 0 or nx < 1:
        raise GranflowError(f"need length > 0 and nx >= 1, got length={length}, nx={nx}")
    if not 0 < cfl <= 0.5:
        raise GranflowError(f"CFL number must be in (0, 0.5], got {cfl}")
    lim = get_limiter(limiter)
    nz = len(phi_in)
    edges = np.linspace(0.0, 1.0, nz + 1)
    dpsi = np.diff(edges)
    z_faces = profile.z(edges[1:-1])
    if coefficients is None:
        rate_faces, D_faces = S * closure.factor(z_faces), np.zeros_like(z_faces)
    else:
        rate_faces, D_faces = coefficients(z_faces)
    speed = closure.max_speed() * float(np.max(np.abs(rate_faces), initial=0.0))
    dx_max = cfl * float(dpsi.min()) / speed if speed > 0 else length / nx
    stations = (np.arange(nx) + 0.5) * length / nx
    out, steps = march_stations(
        lambda phi: _rhs_psi(phi, closure, rate_faces, dpsi, lim),
        np.asarray(phi_in, dtype=float), stations, dx_max, quiet=quiet,
        desc="segregation (steady)",
        implicit=implicit_diffusion(D_faces * profile.u(z_faces), dpsi))
    return SteadyResult(x=stations, psi_edges=edges, phi=out, flux_integral=out @ dpsi,
                        steps=steps, info={"dx_max": dx_max, "cfl": cfl, "limiter": limiter})


@dataclass
class UnsteadyResult:
    t: np.ndarray
    x: np.ndarray
    z: np.ndarray
    phi: np.ndarray           # (nt, nx, nz)
    mass: np.ndarray          # int phi dx dz at each output time
    inflow: np.ndarray        # cumulative species-1 volume in through x = 0
    outflow: np.ndarray       # cumulative species-1 volume out through x = L
    steps: int
    info: dict = field(default_factory=dict)


def solve_unsteady(closure: SegregationClosure, profile: VelocityProfile, S: float,
                   phi_in_z: np.ndarray, phi_init: float, length: float, nx: int,
                   t_end: float, n_out: int, *, cfl: float = 0.45, limiter: str = "mc",
                   quiet: bool = True, coefficients: Coefficients | None = None
                   ) -> UnsteadyResult:
    """Solve d_t phi + d_x(u phi) + d_z (J - D d_z phi) = 0 on [0, length] x [0, 1] (uniform
    cells; nz = len(phi_in_z)) from phi = phi_init, with phi = phi_in_z entering at x = 0;
    ``coefficients`` as in :func:`march_steady` (default: S c(z), D = 0)."""
    if length <= 0 or nx < 2 or t_end <= 0 or n_out < 1:
        raise GranflowError(f"need length > 0, nx >= 2, t_end > 0, n_out >= 1; got "
                            f"length={length}, nx={nx}, t_end={t_end}, n_out={n_out}")
    if not 0.0 <= phi_init <= 1.0:
        raise GranflowError(f"initial volume fraction must be in [0, 1], got {phi_init}")
    lim = get_limiter(limiter)
    nz = len(phi_in_z)
    dz, dx = 1.0 / nz, length / nx
    zc = (np.arange(nz) + 0.5) * dz
    xc = (np.arange(nx) + 0.5) * dx
    u = profile.u(zc)
    z_faces = np.arange(1, nz) * dz
    if coefficients is None:
        rate_faces, D_faces = S * closure.factor(z_faces), np.zeros_like(z_faces)
    else:
        rate_faces, D_faces = coefficients(z_faces)
    speed = closure.max_speed() * float(np.max(np.abs(rate_faces), initial=0.0))
    dt_max = cfl / (float(u.max()) / dx + speed / dz)
    phi_in = np.asarray(phi_in_z, dtype=float)
    implicit = implicit_diffusion(D_faces, np.full(nz, dz), axis=1)

    def fluxes(phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # x: upwind face states (u > 0), ghost cell = inflow upstream, copy downstream
        ext = np.concatenate([phi_in[None, :], phi, phi[-1:]], axis=0)
        s = limited_slopes(ext, lim, axis=0)
        fx = u[None, :] * (ext[:-1] + 0.5 * s[:-1])  # faces 0..nx
        fx[0] = u * phi_in
        left, right = muscl_faces(phi, lim, axis=1)
        jz = np.zeros((phi.shape[0], nz + 1))
        jz[:, 1:-1] = godunov_flux(closure, rate_faces[None, :], left, right)
        rhs = -(fx[1:] - fx[:-1]) / dx - (jz[:, 1:] - jz[:, :-1]) / dz
        return rhs, fx[0], fx[-1]

    times = np.linspace(0.0, t_end, n_out + 1)
    phi = np.full((nx, nz), float(phi_init))
    frames = [phi.copy()]
    cum_in, cum_out = [0.0], [0.0]
    t, steps, vin, vout = 0.0, 0, 0.0, 0.0
    with progress_bar(total=n_out, quiet=quiet, desc="segregation (unsteady)",
                      unit="frame") as bar:
        for tk in times[1:]:
            while t < tk:
                h = min(dt_max, tk - t)
                r1, i1, o1 = fluxes(phi)
                if implicit is None:
                    p1 = phi + h * r1
                    r2, i2, o2 = fluxes(p1)
                    phi = 0.5 * (phi + p1 + h * r2)
                else:
                    p1 = implicit(h, phi + h * r1)
                    r2, i2, o2 = fluxes(p1)
                    phi = 0.5 * (phi + implicit(h, p1 + h * r2))
                vin += 0.5 * h * float(np.sum(i1 + i2)) * dz
                vout += 0.5 * h * float(np.sum(o1 + o2)) * dz
                t = tk if h == tk - t else t + h
                steps += 1
            frames.append(phi.copy())
            cum_in.append(vin)
            cum_out.append(vout)
            bar.update()
    arr = np.stack(frames)
    return UnsteadyResult(t=times, x=xc, z=zc, phi=arr, mass=arr.sum(axis=(1, 2)) * dx * dz,
                          inflow=np.array(cum_in), outflow=np.array(cum_out), steps=steps,
                          info={"dt_max": dt_max, "cfl": cfl, "limiter": limiter})


def inflow_profile_z(kind: str, phi0: float, nz: int, profile: VelocityProfile,
                     size_ratio: float) -> np.ndarray:
    """Cell averages in z of the inflow (see :func:`inflow_profile`) on nz uniform z-cells."""
    edges_z = np.linspace(0.0, 1.0, nz + 1)
    if kind == "homogeneous":
        return inflow_profile(kind, phi0, edges_z, size_ratio)
    # the graded interface sits at a psi level: map it to z
    level = 1.0 - phi0 if size_ratio >= 1.0 else phi0
    zi = float(profile.z(np.array([level]))[0])
    lo, hi = (zi, 1.0) if size_ratio >= 1.0 else (0.0, zi)
    inflow_profile(kind, phi0, edges_z, size_ratio)  # validates kind and phi0
    a, b = edges_z[:-1], edges_z[1:]
    return np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None) / (b - a)


def triple_point_estimate(res: SteadyResult, phi0: float) -> float:
    """Numerical triple point for S_r > 0 (species 1 sinks).

    The upper shock is tracked as the topmost crossing of the level phi0/2; it descends
    linearly until it meets the flat shock psi3, whose crossing is read at the last station.
    The estimate intersects a straight-line fit of the descending part (stations more than
    three cells above the final level) with that level. The marched domain must extend past
    the triple point."""
    centres = 0.5 * (res.psi_edges[:-1] + res.psi_edges[1:])
    dpsi = float(np.max(np.diff(res.psi_edges)))
    level = 0.5 * phi0
    pos = np.empty(len(res.x))
    for j, col in enumerate(res.phi):
        above = np.nonzero(col >= level)[0]
        if above.size == 0 or above[-1] + 1 >= len(col):
            pos[j] = np.nan
            continue
        i = above[-1]
        f0, f1 = col[i], col[i + 1]
        pos[j] = centres[i] + (f0 - level) / (f0 - f1) * (centres[i + 1] - centres[i])
    final = pos[-1]
    use = np.isfinite(pos) & (pos > final + 3.0 * dpsi)
    if use.sum() < 2 or not np.isfinite(final):
        return float("inf")
    slope, intercept = np.polyfit(res.x[use], pos[use], 1)
    return float((final - intercept) / slope) if slope < 0 else float("inf")
