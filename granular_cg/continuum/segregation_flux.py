"""Segregation flux functions, bulk velocity profiles and the exact Godunov flux.

The scaled segregation equation for the volume fraction phi of species 1 (thesis Eq. 4.9,
with a downslope velocity u(z) only) is written throughout as

    d_t phi + d_x (u phi) + d_z J = 0,      J(phi, z) = -S * c(z) * G(phi),

where ``S`` is the segregation-rate scale (``--sr``), ``G`` the closure's flux function and
``c(z)`` a shear-rate factor (1 for constant shear, sqrt(1 - z) for the Bagnold rate).
Species 1 moves down where S G > 0.

Reference frame. The thesis defines the bulk velocity as the barycentric (mass-averaged)
one, u = (rho^1 u^1 + rho^2 u^2)/rho (Sec. 4.1 and 5.3), derives the percolation velocities
w^nu - w relative to it (Eq. 4.6, 5.11) and then takes w = 0 (Eq. 4.10). With constant
intrinsic densities the mass balances give div(sum_nu phi^nu u^nu) = 0: it is the
volume-averaged velocity w_v = phi w^1 + (1 - phi) w^2 that vanishes on the impermeable
base, not w. From rho^1 (w^1 - w) + rho^2 (w^2 - w) = 0,

    w^1 - w_v = (w^1 - w) rho/rho_2 = (w^1 - w) (phi + (1 - phi) r)/r,

so every closure here gives the flux phi (w^1 - w_v): the thesis's flux times
:func:`volume_frame` (exactly 1 at r = 1, where both frames coincide). This is the frame of
the n-species solver (:mod:`~granular_cg.continuum.segregation_species`), so the two agree.
The closures:

- :class:`PressureScaling` (Eq. 4.6, 4.7, 4.9): G = (s^a - r) m(phi) phi (1-phi)/(phi +
  (1-phi) s^a), m = (phi + (1 - phi) r)/r, so the thesis's S_r of Eq. 4.9 is
  ``S * (s^a - r)``; nothing segregates on s^a = r.
- :class:`BagnoldPressureScaling` (Eq. 4.20, 4.21): the same with the shear rate of a thick
  Bagnold flow, G = (s^a - r) m phi (1-phi)/(phi + (1-phi) s^a)^2 and c(z) = sqrt(1 - z).
- :class:`StressFractionClosure` (Ch. 5, Eq. 5.10-5.12): f^1 = 1 + B^1 phi^2 gives the
  percolation velocity w1 - w = (g_n/c)(1-phi)[(r-1)(1 - B^1 phi) + B^1 r]. The thesis prints
  the density term of Eq. 5.11/5.12 with the opposite sign; the form here is the one that
  reduces to Eq. 4.6 and lets the lighter species rise.
  G = -m phi(1-phi)[(r-1)(1-B^1 phi) + B^1 r].
- :class:`LinearClosure` (Gray & Thornton 2005; Gray & Chugunov 2006, J. Fluid Mech. 569):
  w^1 - w_v = -S (1 - phi), G = phi (1 - phi), whatever s and r.

``strength`` is the closure's constant factor G/F (s^a - r for the pressure scaling, so
S * strength is the S_r of Eq. 4.9): the segregation Peclet number is S * strength / D.

The velocity profiles have unit depth-mean, so the depth-integrated coordinate
psi = int_0^z u dz' (Eq. 4.13) runs from 0 at the base to 1 at the surface.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.optimize import brentq

from granular_cg.continuum.roots import bisect
from granular_cg.errors import GranflowError

ArrayLike = float | np.ndarray


def volume_frame(phi: ArrayLike, r: float) -> np.ndarray:
    """m(phi) = rho/rho_2 = (phi + (1 - phi) r)/r: the factor taking a flux relative to the
    barycentric velocity (the thesis's, Eq. 4.6, 5.11) to the volume-averaged one (module
    docstring); exactly 1 at r = 1."""
    phi = np.asarray(phi, dtype=float)
    if r == 1.0:
        return np.ones_like(phi)
    return (phi + (1.0 - phi) * r) / r


@dataclass(frozen=True)
class SegregationClosure:
    """Base class: a flux shape G(phi) on [0, 1] with G(0) = G(1) = 0 and a factor c(z)."""

    size_ratio: float
    density_ratio: float
    a: float

    def __post_init__(self) -> None:
        if not self.size_ratio > 0:
            raise GranflowError(f"size ratio s must be > 0, got {self.size_ratio}")
        if not self.density_ratio > 0:
            raise GranflowError(f"density ratio r must be > 0, got {self.density_ratio}")
        if not self.a > 0:
            raise GranflowError(f"pressure-scaling exponent a must be > 0, got {self.a}")

    @property
    def sa(self) -> float:
        """s^a, the size ratio to the pressure-scaling power (Eq. 4.3)."""
        return float(self.size_ratio) ** float(self.a)

    name = "base"
    equation = ""

    def G(self, phi: ArrayLike) -> np.ndarray:  # pragma: no cover - abstract
        raise NotImplementedError

    @property
    def strength(self) -> float:
        """The constant factor of G: G = strength * F with F(phi) ~ phi (1 - phi) near the
        pure states (s^a - r for the pressure scaling: S * strength is S_r of Eq. 4.9)."""
        return 4.0 * float(self.G(0.5))

    def shape(self, phi: ArrayLike) -> np.ndarray:
        """F = G/strength, the flux shape of the steady profile int dphi/F = -Pe z."""
        k = self.strength
        if k == 0.0:
            raise GranflowError(f"the {self.name} closure does not segregate here (G = 0)")
        return self.G(phi) / k

    def factor(self, z: ArrayLike) -> np.ndarray:
        """Shear-rate factor c(z) multiplying G; 1 for constant shear."""
        return np.ones_like(np.asarray(z, dtype=float))

    def dG(self, phi: ArrayLike, h: float = 1e-6) -> np.ndarray:
        """dG/dphi by a central difference (G is a smooth rational function)."""
        phi = np.asarray(phi, dtype=float)
        return (self.G(phi + h) - self.G(phi - h)) / (2.0 * h)

    @cached_property
    def extrema(self) -> np.ndarray:
        """Interior points of [0, 1] where G' = 0: the candidates of the Godunov min/max."""
        grid = np.linspace(0.0, 1.0, 2001)
        d = self.dG(grid)
        roots = []
        for i in np.nonzero(np.sign(d[:-1]) * np.sign(d[1:]) < 0)[0]:
            roots.append(brentq(self.dG, grid[i], grid[i + 1], xtol=1e-14))
        return np.asarray(roots, dtype=float)

    def max_speed(self) -> float:
        """max |G'| on [0, 1] (the characteristic speed bound for the CFL condition)."""
        return float(np.max(np.abs(self.dG(np.linspace(0.0, 1.0, 4001)))))

    def attrs(self) -> dict[str, object]:
        return {"closure": self.name, "closure_equation": self.equation,
                "size_ratio": self.size_ratio, "density_ratio": self.density_ratio,
                "a": self.a, "s_pow_a": self.sa}


@dataclass(frozen=True)
class PressureScaling(SegregationClosure):
    """G = (s^a - r) m phi(1-phi)/(phi + (1-phi) s^a) (Eq. 4.7, 4.9; m = volume_frame)."""

    name = "pressure-scaling"
    equation = ("G = (s^a - r) m phi (1 - phi) / (phi + (1 - phi) s^a), m = (phi + (1 - phi) "
                "r)/r  (thesis Eq. 4.7, 4.9, relative to the volume-averaged velocity)")

    @property
    def strength(self) -> float:
        return self.sa - self.density_ratio

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        r = self.density_ratio
        g = (self.sa - r) * phi * (1.0 - phi) / (phi + (1.0 - phi) * self.sa)
        return g if r == 1.0 else g * volume_frame(phi, r)

    def shape(self, phi: ArrayLike) -> np.ndarray:
        """F(phi) = m phi(1-phi)/(phi + (1-phi) s^a), the flux of Eq. 4.9 without S_r
        (m = 1 at r = 1: the thesis's F)."""
        phi = np.asarray(phi, dtype=float)
        f = phi * (1.0 - phi) / (phi + (1.0 - phi) * self.sa)
        return f if self.density_ratio == 1.0 else f * volume_frame(phi, self.density_ratio)


@dataclass(frozen=True)
class BagnoldPressureScaling(SegregationClosure):
    """Bagnold shear rate (Eq. 4.20, 4.21): G = (s^a-r) phi(1-phi)/(phi+(1-phi)s^a)^2,
    c(z) = sqrt(1 - z)."""

    name = "pressure-scaling-bagnold"
    equation = ("J = -M (s^a - r) sqrt(1 - z) m phi (1 - phi) / (phi + (1 - phi) s^a)^2, "
                "m = (phi + (1 - phi) r)/r (thesis Eq. 4.20, 4.21; M = --sr)")

    @property
    def strength(self) -> float:
        return self.sa - self.density_ratio

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        g = ((self.sa - self.density_ratio) * phi * (1.0 - phi)
             / (phi + (1.0 - phi) * self.sa) ** 2)
        return g if self.density_ratio == 1.0 else g * volume_frame(phi, self.density_ratio)

    def factor(self, z: ArrayLike) -> np.ndarray:
        return np.sqrt(np.clip(1.0 - np.asarray(z, dtype=float), 0.0, None))


@dataclass(frozen=True)
class StressFractionClosure(SegregationClosure):
    """Ch. 5 closure f^1 = 1 + B^1 phi^2 (Eq. 5.10-5.12, density term sign corrected),
    relative to the volume-averaged velocity (factor m, module docstring)."""

    B1: float = 0.0
    name = "stress-fraction"
    equation = ("G = -m phi (1 - phi) [(r - 1)(1 - B1 phi) + B1 r], m = (phi + (1 - phi) r)/r, "
                "from w1 - w = (g_n/c)(1 - phi)[(r - 1)(1 - B1 phi) + B1 r] "
                "(thesis Eq. 5.10-5.12)")

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        r, b = self.density_ratio, self.B1
        return (-phi * (1.0 - phi) * ((r - 1.0) * (1.0 - b * phi) + b * r)
                * volume_frame(phi, r))

    def attrs(self) -> dict[str, object]:
        return {**super().attrs(), "B1": self.B1}


@dataclass(frozen=True)
class LinearClosure(SegregationClosure):
    """G = phi (1 - phi): w^1 - w_v = -S (1 - phi), the flux of Gray & Thornton (2005) and
    Gray & Chugunov (2006, J. Fluid Mech. 569, Eq. 2.5); s and r do not enter."""

    name = "linear"
    equation = "G = phi (1 - phi)  (Gray & Thornton 2005; Gray & Chugunov 2006)"

    @property
    def strength(self) -> float:
        return 1.0

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        return phi * (1.0 - phi)


def godunov_flux(closure: SegregationClosure, rate: ArrayLike, left: np.ndarray,
                 right: np.ndarray) -> np.ndarray:
    """Exact Godunov flux of J(phi) = -rate * G(phi) between states ``left`` (below) and
    ``right`` (above): min of J over [left, right] if left <= right, else max over
    [right, left]. Exact for the non-convex G because the extremum candidates are the
    interval ends and the interior roots of G'."""
    rate = np.broadcast_to(np.asarray(rate, dtype=float), np.shape(left))
    lo = np.minimum(left, right)
    hi = np.maximum(left, right)
    cand = [left, right] + [np.where((lo < e) & (e < hi), e, left) for e in closure.extrema]
    g = np.stack([closure.G(c) for c in cand])
    gmin, gmax = g.min(axis=0), g.max(axis=0)
    # J = -rate*G; the min of J is -rate*max G for rate >= 0, -rate*min G for rate < 0
    jmin = np.where(rate >= 0, -rate * gmax, -rate * gmin)
    jmax = np.where(rate >= 0, -rate * gmin, -rate * gmax)
    return np.where(left <= right, jmin, jmax)


@dataclass(frozen=True)
class VelocityProfile:
    """Downslope velocity u(z) on 0 <= z <= 1 with unit depth-mean (so psi(1) = 1)."""

    alpha: float = 0.0
    kind: str = "linear"

    def __post_init__(self) -> None:
        if not 0.0 <= self.alpha <= 1.0:
            raise GranflowError(f"slip fraction alpha must be in [0, 1], got {self.alpha}")
        if self.kind not in ("linear", "bagnold"):
            raise GranflowError(f"shear profile must be 'linear' or 'bagnold', got {self.kind!r}")

    @property
    def equation(self) -> str:
        if self.kind == "linear":
            return "u = alpha + 2 (1 - alpha) z, psi = alpha z + (1 - alpha) z^2 (Eq. 4.19)"
        return ("u = alpha + (5/3)(1 - alpha)(1 - (1 - z)^(3/2)) (Bagnold, from the shear "
                "rate of Eq. 4.20)")

    def u(self, z: ArrayLike) -> np.ndarray:
        z = np.asarray(z, dtype=float)
        a = self.alpha
        if self.kind == "linear":
            return a + 2.0 * (1.0 - a) * z
        return a + (5.0 / 3.0) * (1.0 - a) * (1.0 - np.clip(1.0 - z, 0, None) ** 1.5)

    def shear(self, z: ArrayLike) -> np.ndarray:
        """|du/dz| (in U/H): 2 (1 - alpha) for the linear profile, (5/2)(1 - alpha)
        sqrt(1 - z) for the Bagnold one."""
        z = np.asarray(z, dtype=float)
        if self.kind == "linear":
            return np.full_like(z, 2.0 * (1.0 - self.alpha))
        return 2.5 * (1.0 - self.alpha) * np.sqrt(np.clip(1.0 - z, 0.0, None))

    def psi(self, z: ArrayLike) -> np.ndarray:
        """Depth-integrated velocity coordinate psi(z) = int_0^z u dz' (Eq. 4.13)."""
        z = np.asarray(z, dtype=float)
        a = self.alpha
        if self.kind == "linear":
            return a * z + (1.0 - a) * z * z
        w = np.clip(1.0 - z, 0, None)
        return a * z + (5.0 / 3.0) * (1.0 - a) * (z - 0.4 * (1.0 - w ** 2.5))

    def z(self, psi: ArrayLike) -> np.ndarray:
        """The inverse map z(psi) (Eq. 4.19 for the linear profile)."""
        psi = np.asarray(psi, dtype=float)
        a = self.alpha
        if self.kind == "linear":
            if a == 1.0:
                return psi.copy()
            return (-a + np.sqrt(a * a + 4.0 * (1.0 - a) * psi)) / (2.0 * (1.0 - a))
        # psi(z) is strictly increasing: bisection to round-off
        return bisect(lambda z: self.psi(z) < psi, np.zeros_like(psi), np.ones_like(psi))


def make_closure(kind: str, *, size_ratio: float, density_ratio: float, a: float,
                 B1: float = 0.0, shear: str = "linear") -> SegregationClosure:
    """The closure named ``kind`` ('pressure-scaling', 'stress-fraction' or 'linear')."""
    if kind == "linear":
        return LinearClosure(size_ratio, density_ratio, a)
    if kind == "pressure-scaling":
        cls = BagnoldPressureScaling if shear == "bagnold" else PressureScaling
        return cls(size_ratio, density_ratio, a)
    if kind == "stress-fraction":
        if shear == "bagnold":
            raise GranflowError("the stress-fraction closure is defined for constant shear only")
        return StressFractionClosure(size_ratio, density_ratio, a, B1=B1)
    raise GranflowError(f"unknown segregation closure {kind!r}; expected 'pressure-scaling', "
                        "'stress-fraction' or 'linear'")
