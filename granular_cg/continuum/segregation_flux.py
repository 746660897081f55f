"""Segregation flux functions, bulk velocity profiles and the exact Godunov flux.

The scaled segregation equation for the volume fraction phi of species 1 (thesis Eq. 4.9,
with a downslope velocity u(z) only) is written throughout as

    d_t phi + d_x (u phi) + d_z J = 0,      J(phi, z) = -S * c(z) * G(phi),

where ``S`` is the segregation-rate scale (``--sr``), ``G`` the closure's flux function and
``c(z)`` a shear-rate factor (1 for constant shear, sqrt(1 - z) for the Bagnold rate).
Species 1 moves down where S G > 0. The closures:

- :class:`PressureScaling` (Eq. 4.6, 4.7, 4.9): G = (s^a - r) phi (1-phi)/(phi + (1-phi) s^a),
  so the thesis's S_r of Eq. 4.9 is ``S * (s^a - r)``; nothing segregates on s^a = r.
- :class:`BagnoldPressureScaling` (Eq. 4.20, 4.21): the same with the shear rate of a thick
  Bagnold flow, G = (s^a - r) phi (1-phi)/(phi + (1-phi) s^a)^2 and c(z) = sqrt(1 - z).
- :class:`StressFractionClosure` (Ch. 5, Eq. 5.10-5.12): f^1 = 1 + B^1 phi^2 gives the
  percolation velocity w1 - w = (g_n/c)(1-phi)[(r-1)(1 - B^1 phi) + B^1 r]. The thesis prints
  the density term of Eq. 5.11/5.12 with the opposite sign; the form here is the one that
  reduces to Eq. 4.6 and lets the lighter species rise. G = -phi(1-phi)[(r-1)(1-B^1 phi) + B^1 r].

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
    """G = (s^a - r) phi(1-phi)/(phi + (1-phi) s^a) (Eq. 4.7, 4.9)."""

    name = "pressure-scaling"
    equation = "G = (s^a - r) phi (1 - phi) / (phi + (1 - phi) s^a)  (thesis Eq. 4.7, 4.9)"

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        return (self.sa - self.density_ratio) * phi * (1.0 - phi) / (phi + (1.0 - phi) * self.sa)

    def shape(self, phi: ArrayLike) -> np.ndarray:
        """F(phi) = phi(1-phi)/(phi + (1-phi) s^a), the flux of Eq. 4.9 without S_r."""
        phi = np.asarray(phi, dtype=float)
        return phi * (1.0 - phi) / (phi + (1.0 - phi) * self.sa)


@dataclass(frozen=True)
class BagnoldPressureScaling(SegregationClosure):
    """Bagnold shear rate (Eq. 4.20, 4.21): G = (s^a-r) phi(1-phi)/(phi+(1-phi)s^a)^2,
    c(z) = sqrt(1 - z)."""

    name = "pressure-scaling-bagnold"
    equation = ("J = -M (s^a - r) sqrt(1 - z) phi (1 - phi) / (phi + (1 - phi) s^a)^2 "
                "(thesis Eq. 4.20, 4.21; M = --sr)")

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        return ((self.sa - self.density_ratio) * phi * (1.0 - phi)
                / (phi + (1.0 - phi) * self.sa) ** 2)

    def factor(self, z: ArrayLike) -> np.ndarray:
        return np.sqrt(np.clip(1.0 - np.asarray(z, dtype=float), 0.0, None))


@dataclass(frozen=True)
class StressFractionClosure(SegregationClosure):
    """Ch. 5 closure f^1 = 1 + B^1 phi^2 (Eq. 5.10-5.12, density term sign corrected)."""

    B1: float = 0.0
    name = "stress-fraction"
    equation = ("G = -phi (1 - phi) [(r - 1)(1 - B1 phi) + B1 r], from w1 - w = "
                "(g_n/c)(1 - phi)[(r - 1)(1 - B1 phi) + B1 r] (thesis Eq. 5.10-5.12)")

    def G(self, phi: ArrayLike) -> np.ndarray:
        phi = np.asarray(phi, dtype=float)
        r, b = self.density_ratio, self.B1
        return -phi * (1.0 - phi) * ((r - 1.0) * (1.0 - b * phi) + b * r)

    def attrs(self) -> dict[str, object]:
        return {**super().attrs(), "B1": self.B1}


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
    """The closure named ``kind`` ('pressure-scaling' or 'stress-fraction')."""
    if kind == "pressure-scaling":
        cls = BagnoldPressureScaling if shear == "bagnold" else PressureScaling
        return cls(size_ratio, density_ratio, a)
    if kind == "stress-fraction":
        if shear == "bagnold":
            raise GranflowError("the stress-fraction closure is defined for constant shear only")
        return StressFractionClosure(size_ratio, density_ratio, a, B1=B1)
    raise GranflowError(f"unknown segregation closure {kind!r}; expected 'pressure-scaling' "
                        "or 'stress-fraction'")
