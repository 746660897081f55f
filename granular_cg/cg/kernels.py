"""Coarse-graining kernels and their exact marginals (thesis Eq. 3.16, docs/science.md sec. 2).

A kernel psi(r) is non-negative, radially symmetric, integrates to one and has compact support
(cutoff R). Three families:

- ``lucy``: psi = 105/(16 pi c^3) (-3 a^4 + 8 a^3 - 6 a^2 + 1), a = |r|/c < 1; the thesis width
  is w = c/2 (MercuryCG's ``-w`` for Lucy is the cutoff c itself);
- ``gauss``: (sqrt(2 pi) w)^-3 exp(-|r|^2/(2 w^2)), cut at R = 3w and renormalised;
- ``heaviside``: uniform in a sphere of radius R = w.

Averaging a field over periodic directions means integrating the kernel over them. With ``m``
averaged directions the engine needs the marginal of the 3D kernel over ``m`` axes:

- ``psi3(r)``: the kernel itself (no direction averaged);
- ``psi2(rho)``: integral over one axis, a function of the in-plane distance rho;
- ``psi1(z)``: integral over two axes, a function of the remaining coordinate:
  psi1(z) = 2 pi int_|z|^R r psi(r) dr;
- ``cdf1(z)`` = int_-R^z psi1 and ``icdf1(z)`` = int_-R^z cdf1, used for exact cell averages and
  exact branch-line integrals along one resolved axis.

All marginals are closed forms (polynomials, erf, a logarithm for Lucy's psi2): no tabulation.
Each family also has MercuryCG's one-dimensional kernel (a 1D Lucy/Gauss/Heaviside in the
resolved coordinate), offered for comparison via ``averaging="kernel1d"``.

:data:`FAMILIES` is the one table of kernels: name, the ids of its 3D kernel and of its 1D
kernel (the ids the compiled functions branch on), the cutoff per unit width and the width
convention written into every fields file. Adding a kernel is one entry there plus one
branch per compiled function; an id no branch knows raises instead of falling through.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from granular_cg.jitstart import njit

LUCY, GAUSS, HEAVISIDE, LUCY1D, GAUSS1D, HEAVISIDE1D = 0, 1, 2, 3, 4, 5
SQRT2 = math.sqrt(2.0)
SQRTPI = math.sqrt(math.pi)


@dataclass(frozen=True)
class KernelFamily:
    """One row of the kernel table."""

    name: str
    kid: int  # the 3D kernel and its exact marginals
    kid_1d: int  # MercuryCG's 1D kernel in the resolved coordinate
    cutoff_per_w: float  # cutoff = cutoff_per_w * w
    convention: str  # what --w means, for the fields file's attributes


FAMILIES: dict[str, KernelFamily] = {f.name: f for f in (
    KernelFamily("lucy", LUCY, LUCY1D, 2.0,
                 "w = cutoff/2 (thesis); MercuryCG's -w is the cutoff"),
    KernelFamily("gauss", GAUSS, GAUSS1D, 3.0,
                 "w = standard deviation, cut at 3w, renormalised"),
    KernelFamily("heaviside", HEAVISIDE, HEAVISIDE1D, 1.0, "w = radius"),
)}
AVERAGING = ("exact", "kernel1d")


def family(name: str) -> KernelFamily:
    """The table row of kernel ``name``; ValueError naming the known kernels otherwise."""
    try:
        return FAMILIES[name.lower()]
    except KeyError:
        raise ValueError(f"unknown kernel {name!r}; expected one of {sorted(FAMILIES)}"
                         ) from None


@dataclass(frozen=True)
class Kernel:
    """A kernel family with its width ``w`` and cutoff radius ``cutoff``.

    ``Kernel.make("lucy", w=0.4)`` has cutoff 0.8 (thesis convention w = c/2);
    ``Kernel.make("lucy", cutoff=0.8)`` is the same kernel; Gauss cuts at 3w; Heaviside at w.
    """

    name: str
    w: float
    cutoff: float

    @classmethod
    def make(cls, name: str, w: float | None = None, cutoff: float | None = None) -> Kernel:
        fam = family(name)
        factor = fam.cutoff_per_w
        if w is None and cutoff is None:
            raise ValueError("give the kernel width w or its cutoff")
        if w is not None and cutoff is not None and not math.isclose(cutoff, factor * w):
            raise ValueError(f"{fam.name}: w={w} and cutoff={cutoff} disagree "
                             f"(cutoff = {factor} w)")
        w = float(w) if w is not None else float(cutoff) / factor
        if not w > 0:
            raise ValueError(f"kernel width must be positive, got {w}")
        return cls(fam.name, w, factor * w)

    @property
    def family(self) -> KernelFamily:
        return FAMILIES[self.name]

    @property
    def kid(self) -> int:
        return self.family.kid

    def kid_for(self, averaging: str) -> int:
        """Kernel id for one resolved axis under an averaging convention (exact marginal of
        the 3D kernel, or MercuryCG's 1D kernel)."""
        if averaging not in AVERAGING:
            raise ValueError(f"unknown averaging {averaging!r}; expected one of {AVERAGING}")
        return self.family.kid_1d if averaging == "kernel1d" else self.family.kid


@njit(cache=True)
def _gauss_norm(R: float) -> float:
    """1 / int_{|r|<R} exp(-r^2/(2 w^2)) dV with w = R/3."""
    w = R / 3.0
    t = math.erf(3.0 / SQRT2) - math.sqrt(2.0 / math.pi) * 3.0 * math.exp(-4.5)
    return 1.0 / ((2.0 * math.pi * w * w) ** 1.5 * t)


@njit(cache=True)
def psi3(r: float, kid: int, R: float) -> float:
    """The 3D kernel at distance r (Eq. 3.16)."""
    if r >= R:
        return 0.0
    if kid == LUCY:
        a = r / R
        return 105.0 / (16.0 * math.pi * R ** 3) * (((-3.0 * a + 8.0) * a - 6.0) * a * a + 1.0)
    if kid == GAUSS:
        w = R / 3.0
        return _gauss_norm(R) * math.exp(-r * r / (2.0 * w * w))
    if kid == HEAVISIDE:
        return 3.0 / (4.0 * math.pi * R ** 3)
    raise ValueError("psi3: unknown kernel id")


@njit(cache=True)
def psi2(rho: float, kid: int, R: float) -> float:
    """int psi(sqrt(rho^2 + y^2)) dy over the whole line: the kernel averaged over one axis."""
    if rho >= R:
        return 0.0
    Y = math.sqrt(R * R - rho * rho)
    if kid == LUCY:
        K = 105.0 / (16.0 * math.pi * R ** 3)
        p2 = rho * rho
        i0 = Y
        i2 = p2 * Y + Y ** 3 / 3.0
        i4 = p2 * p2 * Y + 2.0 * p2 * Y ** 3 / 3.0 + Y ** 5 / 5.0
        i3 = Y * (2.0 * Y * Y + 5.0 * p2) * R / 8.0
        if rho > 0.0:
            i3 += 3.0 * p2 * p2 / 8.0 * (math.log(Y + R) - math.log(rho))
        return 2.0 * K * (i0 - 6.0 * i2 / R ** 2 + 8.0 * i3 / R ** 3 - 3.0 * i4 / R ** 4)
    if kid == GAUSS:
        w = R / 3.0
        return (2.0 * _gauss_norm(R) * math.exp(-rho * rho / (2.0 * w * w))
                * SQRTPI / SQRT2 * w * math.erf(Y / (SQRT2 * w)))
    if kid == HEAVISIDE:
        return 3.0 / (4.0 * math.pi * R ** 3) * 2.0 * Y
    raise ValueError("psi2: unknown kernel id")


@njit(cache=True)
def psi1(z: float, kid: int, R: float) -> float:
    """The kernel integrated over two axes, at coordinate z of the third."""
    a = abs(z) / R
    if a >= 1.0:
        return 0.0
    if kid == LUCY:  # 2 pi K R^2 = 105/(8 R)
        a2 = a * a
        return 13.125 / R * (0.1 + a2 * (-0.5 + a2 * (1.5 + a * (-1.6 + 0.5 * a))))
    if kid == GAUSS:
        w = R / 3.0
        return 2.0 * math.pi * _gauss_norm(R) * w * w * (math.exp(-z * z / (2 * w * w))
                                                       - math.exp(-4.5))
    if kid == HEAVISIDE:
        return 3.0 / (4.0 * R ** 3) * (R * R - z * z)
    if kid == LUCY1D:
        return 1.25 / R * (((-3.0 * a + 8.0) * a - 6.0) * a * a + 1.0)
    if kid == GAUSS1D:
        w = R / 3.0
        return math.exp(-z * z / (2 * w * w)) / (SQRT2 * SQRTPI * w * math.erf(3.0 / SQRT2))
    if kid == HEAVISIDE1D:
        return 0.5 / R
    raise ValueError("psi1: unknown kernel id")


@njit(cache=True)
def _q1(z: float, kid: int, R: float) -> float:
    """int_0^z psi1 for 0 <= z <= R."""
    a = z / R
    if kid == LUCY:  # 2 pi K R^3 = 105/8
        a2 = a * a
        return 13.125 * a * (0.1 + a2 * (-1.0 / 6.0 + a2 * (0.3 + a * (-4.0 / 15.0
                                                                       + a / 14.0))))
    if kid == GAUSS:
        w = R / 3.0
        B = 2.0 * math.pi * _gauss_norm(R) * w * w
        return B * (SQRTPI / SQRT2 * w * math.erf(z / (SQRT2 * w)) - math.exp(-4.5) * z)
    if kid == HEAVISIDE:
        return 3.0 / (4.0 * R ** 3) * (R * R * z - z ** 3 / 3.0)
    if kid == LUCY1D:
        return 1.25 * a * (1.0 - 2.0 * a * a + 2.0 * a ** 3 - 0.6 * a ** 4)
    if kid == GAUSS1D:
        w = R / 3.0
        return 0.5 * math.erf(z / (SQRT2 * w)) / math.erf(3.0 / SQRT2)
    if kid == HEAVISIDE1D:
        return 0.5 * a
    raise ValueError("cdf1 (_q1): unknown kernel id")


@njit(cache=True)
def _r1(z: float, kid: int, R: float) -> float:
    """int_0^z _q1 for 0 <= z <= R."""
    a = z / R
    if kid == LUCY:
        K = 105.0 / (16.0 * math.pi * R ** 3)
        a2 = a * a
        return 2.0 * math.pi * K * R ** 4 * a2 * (0.05 - a2 / 24.0 + a2 * a2 / 20.0
                                                  - 4.0 / 105.0 * a2 * a2 * a + a2 ** 3 / 112.0)
    if kid == GAUSS:
        w = R / 3.0
        B = 2.0 * math.pi * _gauss_norm(R) * w * w
        s = SQRT2 * w
        ierf = z * math.erf(z / s) + s / SQRTPI * (math.exp(-(z / s) ** 2) - 1.0)
        return B * (SQRTPI / SQRT2 * w * ierf - math.exp(-4.5) * z * z / 2.0)
    if kid == HEAVISIDE:
        return 3.0 / (4.0 * R ** 3) * (R * R * z * z / 2.0 - z ** 4 / 12.0)
    if kid == LUCY1D:
        return 1.25 * R * a * a * (0.5 - 0.5 * a * a + 0.4 * a ** 3 - 0.1 * a ** 4)
    if kid == GAUSS1D:
        w = R / 3.0
        s = SQRT2 * w
        ierf = z * math.erf(z / s) + s / SQRTPI * (math.exp(-(z / s) ** 2) - 1.0)
        return 0.5 * ierf / math.erf(3.0 / SQRT2)
    if kid == HEAVISIDE1D:
        return 0.25 * z * a
    raise ValueError("icdf1 (_r1): unknown kernel id")


@njit(cache=True)
def cdf1(z: float, kid: int, R: float) -> float:
    """int_-R^z psi1: 0 below -R, 1 above R (exact)."""
    if z <= -R:
        return 0.0
    if z >= R:
        return 1.0
    q = _q1(abs(z), kid, R)
    return 0.5 + q if z >= 0 else 0.5 - q


@njit(cache=True)
def icdf1(z: float, kid: int, R: float) -> float:
    """int_-R^z cdf1: 0 below -R, z above R (exact)."""
    if z <= -R:
        return 0.0
    if z >= R:
        return z
    return 0.5 * (z + R) - _r1(R, kid, R) + _r1(abs(z), kid, R)
