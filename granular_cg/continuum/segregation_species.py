"""Segregation of n species with the pressure scaling of thesis Eq. 4.3 (n >= 2).

Species nu has size s_nu and intrinsic density rho_nu (ratios to any reference: only ratios
enter) and volume fraction phi^nu, sum_nu phi^nu = 1. The partial pressure is
p^nu = phi^nu f^nu p with f^nu = s_nu^a / sum_k s_k^a phi^k (Eq. 4.2, 4.3). The normal
momentum balance of each species with the drag of Eq. 4.4, without inertia and in
lithostatic balance (dp/dz = -rho g_n, rho = sum_k phi^k rho_k), gives its percolation
velocity relative to the barycentric velocity w (Eq. 4.6 for n species):

    w^nu - w = q (rho f^nu/rho_nu - 1),      q = (g_n/c) gamma-dot.

For n = 2 this is Eq. 4.6. The thesis then sets w = 0 and solves for phi^1 alone (Eq. 4.7,
4.9); with unequal densities that does not keep sum_nu phi^nu = 1 (the flux of species 2 it
implies is not phi^2 (w^2 - w)), and for n > 2 no species can be left to fill the rest. Here
the volume fractions move relative to the volume-averaged velocity w_v = sum_k phi^k w^k,
which is what keeps the fractions summing to one, so the scaled flux of species nu is

    J^nu = S c(z) sum_k phi^nu phi^k V_nuk,   V_nuk = rho (s_nu^a/rho_nu - s_k^a/rho_k)
                                                        / sum_j s_j^a phi^j,

with S the rate scale of ``--sr``. For n = 2 it is J^1 = -S c G(phi) (rho/rho_2) with G of
Eq. 4.9: the thesis's flux when the densities are equal, and the thesis's flux times
rho/rho_2 otherwise; the no-segregation line s^a = r is the same. The species with the
largest s^a/rho rises to the surface.

With a diffusivity D(z) (:mod:`~granular_cg.continuum.segregation_diffusion`; the same for
every species, so the diffusive fluxes sum to zero) each species also carries -D d_z phi^nu,
taken implicitly in each Runge-Kutta stage; the rate S may vary with depth.

Numerics (:func:`march_species`): the steady problem d_x phi^nu + d_psi J^nu = 0 in the
depth-integrated coordinate psi (Eq. 4.13) on cells uniform in psi, marched in x with MUSCL
(minmod) face states and the two-stage SSP Runge-Kutta step. Each pair (nu, k) exchanges
the flux V_nuk phi^nu_below phi^k_above through a face when V_nuk > 0 (phi^nu_above
phi^k_below when V_nuk < 0), with V_nuk from the mean face composition: the pair fluxes are
antisymmetric, so sum_nu phi^nu = 1 and every species' volume flux int phi^nu dpsi are kept
to round-off, and a species absent on the upwind side is not moved. Far downstream of a
homogeneous inflow the mixture is stacked in pure layers, ordered by s^a/rho, of the
thicknesses in psi of the inflow shares (:func:`segregated_layers`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations

import numpy as np

from granular_cg.continuum.fv import get_limiter, muscl_faces
from granular_cg.continuum.segregation_flux import VelocityProfile
from granular_cg.continuum.segregation_numerics import (
    Coefficients,
    implicit_diffusion,
    march_stations,
)
from granular_cg.errors import GranflowError


@dataclass(frozen=True)
class Mixture:
    """Sizes, intrinsic densities and inflow volume fractions of n species; exponent a."""

    sizes: tuple[float, ...]
    densities: tuple[float, ...]
    fractions: tuple[float, ...]
    a: float = 3.0

    def __post_init__(self) -> None:
        n = len(self.sizes)
        if n < 2 or len(self.densities) != n or len(self.fractions) != n:
            raise GranflowError(f"need sizes, densities and fractions of the same number "
                                f"(>= 2) of species, got {len(self.sizes)}, "
                                f"{len(self.densities)}, {len(self.fractions)}")
        for name, values in (("size", self.sizes), ("density", self.densities)):
            if not all(np.isfinite(v) and v > 0 for v in values):
                raise GranflowError(f"every species {name} must be > 0, got {list(values)}")
        if not all(np.isfinite(c) and 0 <= c <= 1 for c in self.fractions):
            raise GranflowError(f"volume fractions must be in [0, 1], got {list(self.fractions)}")
        if abs(sum(self.fractions) - 1.0) > 1e-9:
            raise GranflowError(f"the species' volume fractions must sum to 1, got "
                                f"{list(self.fractions)} (sum {sum(self.fractions):.12g})")
        if not (np.isfinite(self.a) and self.a > 0):
            raise GranflowError(f"pressure-scaling exponent a must be > 0, got {self.a}")

    @property
    def n(self) -> int:
        return len(self.sizes)

    @property
    def sa(self) -> np.ndarray:
        """s_nu^a (Eq. 4.3)."""
        return np.asarray(self.sizes, dtype=float) ** float(self.a)

    @property
    def rho(self) -> np.ndarray:
        return np.asarray(self.densities, dtype=float)

    @property
    def mobility(self) -> np.ndarray:
        """s_nu^a/rho_nu: the larger, the higher the species ends up."""
        return self.sa / self.rho

    def pair_velocity(self, phi: np.ndarray, i: int, k: int) -> np.ndarray:
        """V_ik = rho (s_i^a/rho_i - s_k^a/rho_k)/sum_j s_j^a phi^j for compositions phi of
        shape (n, ...) (module docstring; w^i - w^k in units of q)."""
        bulk = np.tensordot(self.rho, phi, axes=1)
        pressure = np.tensordot(self.sa, phi, axes=1)
        m = self.mobility
        return bulk * (m[i] - m[k]) / pressure

    @property
    def strength(self) -> float:
        """The largest |(s_k/s_1)^a - rho_k/rho_1|: the S_r/S of Eq. 4.9 of the first species
        against the most different one (for n = 2 the bidisperse s^a - r in magnitude); the
        --peclet diffusivity is |S| strength/Pe."""
        sa, rho = self.sa, self.rho
        return float(np.max(np.abs(sa[1:] / sa[0] - rho[1:] / rho[0])))

    def max_speed(self) -> float:
        """A bound on the characteristic speeds of the pair fluxes (for the CFL step):
        twice the largest |V_ik| (sum_k phi^k = 1 bounds the sum over partners)."""
        m = self.mobility
        return 2.0 * float(self.rho.max() / self.sa.min() * (m.max() - m.min()))

    def attrs(self) -> dict[str, object]:
        return {"species_count": self.n, "pressure_exponent_a": self.a,
                "species_sizes": np.asarray(self.sizes), "species_densities": self.rho,
                "species_inflow_fractions": np.asarray(self.fractions)}


def species_flux(mix: Mixture, below: np.ndarray, above: np.ndarray, rate: np.ndarray
                 ) -> np.ndarray:
    """Upward fluxes J^nu through faces with compositions ``below`` and ``above`` (shape
    (n, faces)): the sum over pairs of the upwinded exchange V phi^i phi^k (module
    docstring), times ``rate`` = S c(z) at the faces."""
    mean = 0.5 * (below + above)
    mean = mean / np.maximum(mean.sum(axis=0), 1e-300)
    J = np.zeros(below.shape)
    for i, k in combinations(range(mix.n), 2):
        V = rate * mix.pair_velocity(mean, i, k)
        pair = np.where(V > 0, below[i] * above[k], below[k] * above[i]) * V
        J[i] += pair
        J[k] -= pair
    return J


@dataclass
class SpeciesSteadyResult:
    x: np.ndarray              # station positions
    psi_edges: np.ndarray
    phi: np.ndarray            # (n, nx, nz) cell averages in psi
    flux_integral: np.ndarray  # (n, nx): int phi^nu dpsi, each species' volume flux
    steps: int
    info: dict = field(default_factory=dict)


def _rhs(phi: np.ndarray, mix: Mixture, rate: np.ndarray, dpsi: np.ndarray, limiter
         ) -> np.ndarray:
    """-(J_{i+1/2} - J_{i-1/2})/dpsi for every species, J = 0 at the base and the surface."""
    below, above = muscl_faces(phi, limiter, axis=1)
    J = np.zeros((phi.shape[0], phi.shape[1] + 1))
    J[:, 1:-1] = species_flux(mix, np.clip(below, 0.0, 1.0), np.clip(above, 0.0, 1.0), rate)
    return -(J[:, 1:] - J[:, :-1]) / dpsi


def march_species(mix: Mixture, profile: VelocityProfile, S: float, length: float, nx: int,
                  nz: int, *, cfl: float = 0.45, limiter: str = "minmod",
                  quiet: bool = True, coefficients: Coefficients | None = None
                  ) -> SpeciesSteadyResult:
    """March d_x phi^nu + d_psi (J^nu - D u d_psi phi^nu) = 0 from the homogeneous inflow at
    x = 0 to ``length`` on nz cells uniform in psi, recording the ``nx`` x-cell centres.
    ``coefficients(z)`` gives the rate S(z) and D(z) at heights z (default: S, D = 0)."""
    if length <= 0 or nx < 1 or nz < 2:
        raise GranflowError(f"need length > 0, nx >= 1, nz >= 2; got {length}, {nx}, {nz}")
    if not 0 < cfl <= 0.5:
        raise GranflowError(f"CFL number must be in (0, 0.5], got {cfl}")
    lim = get_limiter(limiter)
    edges = np.linspace(0.0, 1.0, nz + 1)
    dpsi = np.diff(edges)
    z_faces = profile.z(edges[1:-1])
    if coefficients is None:
        rate, D = S * np.ones(nz - 1), np.zeros(nz - 1)  # constant shear: c(z) = 1
    else:
        rate, D = coefficients(z_faces)
    speed = float(np.max(np.abs(rate), initial=0.0)) * mix.max_speed()
    dx_max = cfl * float(dpsi.min()) / speed if speed > 0 else length / nx
    stations = (np.arange(nx) + 0.5) * length / nx
    phi = np.repeat(np.asarray(mix.fractions, dtype=float)[:, None], nz, axis=1)
    frames, steps = march_stations(lambda q: _rhs(q, mix, rate, dpsi, lim), phi, stations,
                                   dx_max, quiet=quiet, desc="segregation (n species)",
                                   implicit=implicit_diffusion(D * profile.u(z_faces), dpsi,
                                                               axis=1))
    out = np.moveaxis(frames, 0, 1)  # (n, nx, nz)
    return SpeciesSteadyResult(x=stations, psi_edges=edges, phi=out,
                               flux_integral=out @ dpsi, steps=steps,
                               info={"dx_max": dx_max, "cfl": cfl, "limiter": limiter})


def segregated_layers(mix: Mixture, edges_psi: np.ndarray) -> np.ndarray:
    """Cell averages (n, cells) of the fully segregated state: pure layers stacked by
    s^a/rho (smallest at the base), each as thick in psi as its inflow share (which the
    steady problem conserves). Species of equal s^a/rho share their layer in proportion."""
    edges_psi = np.asarray(edges_psi, dtype=float)
    a, b = edges_psi[:-1], edges_psi[1:]
    out = np.zeros((mix.n, len(a)))
    c = np.asarray(mix.fractions, dtype=float)
    levels = np.unique(mix.mobility)
    top = 0.0
    for level in levels:
        members = np.isclose(mix.mobility, level, rtol=1e-12, atol=0.0)
        lo, top = top, top + float(c[members].sum())
        share = np.clip(np.minimum(b, top) - np.maximum(a, lo), 0.0, None) / (b - a)
        out[members] = share[None, :] * (c[members] / max(c[members].sum(), 1e-300))[:, None]
    return out


__all__ = ["Mixture", "SpeciesSteadyResult", "march_species", "segregated_layers",
           "species_flux"]
