"""Steady segregation from a homogeneous inflow: characteristics, three shocks, triple point.

In the depth-integrated coordinate psi (Eq. 4.13) the steady form of Eq. 4.10 is the scalar
conservation law  d_x phi - S_r d_psi F(phi) = 0  with x time-like, F(phi) =
m phi(1-phi)/(phi + (1-phi) s^a) and S_r = S (s^a - r) (Eq. 4.9), where m = (phi + (1 - phi)
r)/r takes the thesis's barycentric flux to the volume-averaged frame (1 at r = 1; see
:mod:`~granular_cg.continuum.segregation_flux`). Characteristics are the
straight lines psi = -S_r F'(phi_l) (x - x_l) + psi_l (Eq. 4.12, 4.14) and a jump between
phi- (below) and phi+ (above) travels at d psi_J/dx = -S_r [F]/[phi] (Eq. 4.16-4.18).
For S_r > 0 (species 1 sinks) a homogeneous inflow phi0 gives

- the lower shock (pure species 1 below, phi0 above): psi1 = S_r x phi0/D,
- the upper shock (phi0 below, pure species 2 above): psi2 = 1 - S_r x (1-phi0)/D,
- the triple point x_t = D/S_r at psi = phi0, then a flat shock psi3 = phi0,

with D = phi0 (1 - phi0)/F(phi0) = (phi0 + (1-phi0) s^a) r/(phi0 + (1 - phi0) r) (the
thesis's phi0 + (1-phi0) s^a at r = 1; its printed formulas have a product where the
quotient D is). The two shocks are admissible (Oleinik) when F lies above its chords over
[0, phi0] and [phi0, 1]: always at r = 1 (F is concave there), not for every r
(:meth:`HomogeneousShocks.admissible`). For S_r < 0 the picture is mirrored in
psi -> 1 - psi. The map back to z uses the velocity profile, e.g. Eq. 4.19 for
u = alpha + 2(1-alpha) z.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granular_cg.continuum.segregation_flux import VelocityProfile
from granular_cg.errors import GranflowError


@dataclass(frozen=True)
class HomogeneousShocks:
    """The exact steady solution for homogeneous inflow phi0 with rate S_r (Eq. 4.16-4.19)."""

    phi0: float
    S_r: float
    sa: float
    r: float = 1.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.phi0 <= 1.0:
            raise GranflowError(f"inflow volume fraction phi0 must be in [0, 1], got {self.phi0}")
        if not self.sa > 0:
            raise GranflowError(f"s^a must be > 0, got {self.sa}")
        if not self.r > 0:
            raise GranflowError(f"density ratio r must be > 0, got {self.r}")

    @property
    def D(self) -> float:
        """phi0 (1 - phi0)/F(phi0): phi0 + (1 - phi0) s^a at r = 1."""
        d = self.phi0 + (1.0 - self.phi0) * self.sa
        return d if self.r == 1.0 else d * self.r / (self.phi0 + (1.0 - self.phi0) * self.r)

    def F(self, phi: float | np.ndarray) -> np.ndarray:
        """m phi (1 - phi)/(phi + (1 - phi) s^a) (module docstring)."""
        phi = np.asarray(phi, dtype=float)
        m = (phi + (1.0 - phi) * self.r) / self.r
        return m * phi * (1.0 - phi) / (phi + (1.0 - phi) * self.sa)

    def admissible(self, samples: int = 4001) -> bool:
        """Both shocks satisfy Oleinik's chord condition: F above the chords of [0, phi0]
        and [phi0, 1] to 1e-8 F(phi0) (either sign of S_r; the flat shock's chord over
        [0, 1] is 0 <= F)."""
        f0 = float(self.F(self.phi0))
        tol = 1e-8 * max(f0, 1e-300)
        lo = np.linspace(0.0, self.phi0, samples)
        hi = np.linspace(self.phi0, 1.0, samples)
        below = self.F(lo) - f0 * lo / max(self.phi0, 1e-300)
        above = self.F(hi) - f0 * (1.0 - hi) / max(1.0 - self.phi0, 1e-300)
        return bool(below.min() >= -tol and above.min() >= -tol)

    @property
    def x_triple(self) -> float:
        """Triple point x_t = (phi0 + (1-phi0) s^a)/|S_r|; infinite without segregation."""
        if self.S_r == 0.0 or self.phi0 in (0.0, 1.0):
            return float("inf")
        return self.D / abs(self.S_r)

    @property
    def psi_triple(self) -> float:
        return self.phi0 if self.S_r >= 0 else 1.0 - self.phi0

    def characteristic_speed(self, phi: float | np.ndarray) -> np.ndarray:
        """d psi/dx along a characteristic of level phi: -S_r F'(phi) (Eq. 4.12, 4.14)."""
        phi = np.asarray(phi, dtype=float)
        k, r = self.sa, self.r
        d = phi + (1.0 - phi) * k
        dF = ((phi - 1.0) ** 2 * k - phi ** 2) / d ** 2  # the thesis's F' (m = 1)
        if r != 1.0:
            m = (phi + (1.0 - phi) * r) / r
            dF = dF * m + phi * (1.0 - phi) / d * (1.0 - r) / r
        return -self.S_r * dF

    def shocks(self, x: float | np.ndarray) -> dict[str, np.ndarray]:
        """psi1(x) (the shock bounding pure species 1), psi2(x) (bounding pure species 2),
        both nan beyond the triple point, and psi3 (nan before it)."""
        x = np.asarray(x, dtype=float)
        s = abs(self.S_r)
        before = x < self.x_triple
        psi1 = np.where(before, s * x * self.phi0 / self.D, np.nan)
        psi2 = np.where(before, 1.0 - s * x * (1.0 - self.phi0) / self.D, np.nan)
        psi3 = np.where(before, np.nan, self.phi0)
        if self.S_r < 0:
            psi1, psi2, psi3 = 1.0 - psi1, 1.0 - psi2, 1.0 - psi3
        return {"psi1": psi1, "psi2": psi2, "psi3": psi3}

    def _layers(self, x: float) -> tuple[float, float]:
        """(psi_low, psi_high): phi = 1 below psi_low, phi0 between, 0 above psi_high
        (S_r > 0 frame)."""
        if x <= 0 or self.S_r == 0.0:
            return 0.0, 1.0
        if x >= self.x_triple:
            return self.phi0, self.phi0
        s = abs(self.S_r)
        return s * x * self.phi0 / self.D, 1.0 - s * x * (1.0 - self.phi0) / self.D

    def cell_average_psi(self, x: float, edges: np.ndarray) -> np.ndarray:
        """Exact cell averages in psi of phi(x, psi) over cells with the given psi edges."""
        edges = np.asarray(edges, dtype=float)
        if self.S_r < 0:  # species 1 rises: the S_r > 0 solution in psi' = 1 - psi
            mirrored = HomogeneousShocks(self.phi0, -self.S_r, self.sa, self.r)
            return mirrored.cell_average_psi(x, (1.0 - edges)[::-1])[::-1]
        lo_s, hi_s = self._layers(x)
        a, b = edges[:-1], edges[1:]
        width = b - a

        def overlap(p: float, q: float) -> np.ndarray:
            return np.clip(np.minimum(b, q) - np.maximum(a, p), 0.0, None)

        mass = overlap(0.0, lo_s) * 1.0 + overlap(lo_s, hi_s) * self.phi0
        return mass / width

    def cell_average_z(self, x: float, edges_z: np.ndarray,
                       profile: VelocityProfile) -> np.ndarray:
        """Exact cell averages in z (plain depth averages) for the profile's map psi(z)."""
        edges_z = np.asarray(edges_z, dtype=float)
        pts = np.array([0.0, *self._breaks(x), 1.0])
        zb = profile.z(pts)
        vals = self.point(x, 0.5 * (pts[:-1] + pts[1:]))  # phi on each psi interval
        a, b = edges_z[:-1], edges_z[1:]
        out = np.zeros(len(a))
        for lo, hi, v in zip(zb[:-1], zb[1:], vals, strict=True):
            out += v * np.clip(np.minimum(b, hi) - np.maximum(a, lo), 0.0, None)
        return out / (b - a)

    def _breaks(self, x: float) -> list[float]:
        lo_s, hi_s = self._layers(x)
        if self.S_r < 0:
            lo_s, hi_s = 1.0 - hi_s, 1.0 - lo_s
        return sorted({lo_s, hi_s} - {0.0, 1.0})

    def point(self, x: float, psi: np.ndarray) -> np.ndarray:
        """phi at (x, psi) (point values; the shock itself takes the upper state)."""
        psi = np.asarray(psi, dtype=float)
        if self.S_r < 0:
            return HomogeneousShocks(self.phi0, -self.S_r, self.sa, self.r).point(x, 1.0 - psi)
        lo_s, hi_s = self._layers(x)
        return np.where(psi < lo_s, 1.0, np.where(psi < hi_s, self.phi0, 0.0))



def shocks_in_z(sol: HomogeneousShocks, x: np.ndarray, profile: VelocityProfile
                ) -> dict[str, np.ndarray]:
    """The shock curves z_shock1..3(x) in physical height, mapped with z(psi) (Eq. 4.19)."""
    out = {}
    for k, v in sol.shocks(x).items():
        out[k.replace("psi", "z_shock")] = np.where(np.isnan(v), np.nan,
                                                    profile.z(np.nan_to_num(v)))
    return out


def gray_chugunov_steady(z: np.ndarray, pe: float, phi_mean: float) -> np.ndarray:
    """The steady profile of Gray & Chugunov (2006, J. Fluid Mech. 569, Sec. 3) for the flux
    phi (1 - phi) with diffusion, on 0 <= z <= 1 with no flux through z = 0 and z = 1.

    Zero total flux, -S phi (1 - phi) - D d_z phi = 0, with Pe = S/D gives
    d_z phi = -Pe phi (1 - phi), so phi = 1/(1 + exp(Pe (z - z0))) (species 1 below for
    Pe > 0). Mass conservation fixes z0: int_0^1 phi dz = 1 - ln[(1 + e^{Pe (1 - z0)})/
    (1 + e^{-Pe z0})]/Pe = phi_mean, whose root is

        z0 = ln[(e^Pe - e^{Pe (1 - phi_mean)})/(e^{Pe (1 - phi_mean)} - 1)]/Pe

    (z0 = 1/2 at phi_mean = 1/2). In the x-marched problem the conserved quantity is the
    flux int phi u dz, so this is its far-downstream limit for the plug flow u = 1."""
    z = np.asarray(z, dtype=float)
    if not 0.0 < phi_mean < 1.0:
        return np.full_like(z, float(phi_mean))
    if pe == 0.0:
        return np.full_like(z, float(phi_mean))
    if pe < 0:  # species 1 on top: the mirror image
        return 1.0 - gray_chugunov_steady(1.0 - z, -pe, 1.0 - phi_mean)
    # ln(e^Pe - e^{Pe(1-m)}) = Pe + ln(1 - e^{-Pe m}); ln(e^{Pe(1-m)} - 1) likewise
    m = float(phi_mean)
    num = pe + np.log(-np.expm1(-pe * m))
    den = pe * (1.0 - m) + np.log(-np.expm1(-pe * (1.0 - m)))
    z0 = (num - den) / pe
    return 0.5 * (1.0 - np.tanh(0.5 * pe * (z - z0)))
