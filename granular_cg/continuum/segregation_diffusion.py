"""Diffusive remixing and depth-dependent coefficients of the segregation equation.

The thesis's model has no diffusion (Sec. 4.4: it "predicts full segregation, eventually,
on either side of the no segregation line"; with diffusion "D_com could be reinterpreted as
a segregation Peclet number", Sec. 4.3.2). Following Gray & Chugunov (2006, J. Fluid Mech.
569, Eq. 2.7) the scaled equation (Eq. 4.8, 4.9) gains a Fickian flux,

    d_t phi + d_x (u phi) + d_z [ -S(z) c(z) G(phi) - D(z) d_z phi ] = 0,

with the same no-flux condition at the base and the surface (now on the total flux). The
diffusivity is the same for every species, so the diffusive fluxes of the species sum to
zero and sum_nu phi^nu = 1 is kept. In the depth-integrated coordinate psi (Eq. 4.13,
d_z = u d_psi) the steady problem is d_x phi + d_psi [J - D u d_psi phi] = 0: the
diffusivity in psi is D(z) u(z).

The scaled diffusivity D = D* L/(H^2 U) of a dimensional D* comes from one of

- ``--diffusion D0``: D* = D0 d^2 |du/dz| (Utter & Behringer 2004; Fan et al. 2014, J. Fluid
  Mech. 741: proportional to the shear rate and the diameter squared). The model prescribes
  its velocity profile, so the shear rate is known: D = D0 (L/H)/(H/d)^2 |du~/dz~|, uniform
  for the linear profile (2 (1 - alpha)) and proportional to sqrt(1 - z) for the Bagnold
  one, the same factor as the segregation rate's c(z), so the local Peclet number is
  uniform. A plug flow (alpha = 1) has no shear: refused (use ``--peclet``).
- ``--peclet PE``: D = |S strength| c(z)/PE, the segregation Peclet number PE = q H/D* of
  Gray & Chugunov (2006) with q the segregation velocity scale (S strength = S_r of Eq. 4.9
  for the pressure scaling), uniform in depth;
- a coefficient file (docs/formats.md): the rate S(z) and D(z) measured per height.

Numerics (:func:`diffusion_matrix`, :func:`diffuse`): the diffusive flux between two cells is
-K_f (phi_{i+1} - phi_i)/h_f and is taken implicitly (backward Euler) in each stage of the
SSP Runge-Kutta step, p = (I - dx A)^-1 (phi + dx R(phi)). A is conservative (its columns
weighted by the cell widths sum to zero) and keeps constants (its rows sum to zero),
(I - dx A)^-1 is a positive contraction, and a state with A phi + R(phi) = 0 is a fixed
point of the step: the marched steady state is the semi-discrete one whatever dx.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.linalg import solve_banded

from granular_cg.continuum.segregation_flux import SegregationClosure, VelocityProfile
from granular_cg.errors import GranflowError, InputError

#: the "format" of a coefficient file (docs/formats.md)
COEFFICIENTS_FORMAT = "granflow-segregation-coefficients"


@dataclass(frozen=True)
class CoefficientProfile:
    """Measured coefficients on heights z (scaled by H, 0 at the base): the segregation-rate
    scale S(z) (as --sr) and the diffusivity D(z), both already scaled (Eq. 4.8)."""

    z: np.ndarray
    rate: np.ndarray
    diffusivity: np.ndarray
    source: str = ""
    attrs: dict = field(default_factory=dict)

    def at(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """S and D at heights z, linear between the samples, the end values beyond them."""
        return np.interp(z, self.z, self.rate), np.interp(z, self.z, self.diffusivity)


@dataclass(frozen=True)
class Remixing:
    """How S(z) and D(z) are given: ``kind`` 'none', 'diffusion' (value D0), 'peclet' (value
    Pe) or 'file' (``profile``); ``depth`` is H/d and ``aspect`` L/H (for 'diffusion')."""

    kind: str = "none"
    value: float = 0.0
    depth: float | None = None
    aspect: float = 1.0
    profile: CoefficientProfile | None = None

    def __post_init__(self) -> None:
        if self.kind not in ("none", "diffusion", "peclet", "file"):
            raise GranflowError(f"unknown remixing {self.kind!r}")
        if self.kind == "diffusion" and not (math.isfinite(self.value) and self.value >= 0):
            raise GranflowError(f"--diffusion must be >= 0, got {self.value}")
        if self.kind == "peclet" and not (math.isfinite(self.value) and self.value > 0):
            raise GranflowError(f"--peclet must be > 0, got {self.value}")
        if self.kind == "diffusion" and not (self.depth is not None and self.depth > 0):
            raise GranflowError("--diffusion is in units of d^2 |du/dz|: give the flow depth "
                                "in particle diameters, --depth H/d")
        if not (math.isfinite(self.aspect) and self.aspect > 0):
            raise GranflowError(f"--aspect must be > 0, got {self.aspect}")
        if self.kind == "file" and self.profile is None:
            raise GranflowError("a coefficient file is needed")

    def faces(self, closure: SegregationClosure, profile: VelocityProfile, sr: float,
              z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The rate S(z) c(z) and the diffusivity D(z) at the heights z (module docstring)."""
        z = np.asarray(z, dtype=float)
        c = closure.factor(z)
        if self.kind == "file":
            S, D = self.profile.at(z)
            return S * c, D
        rate = sr * c
        if self.kind == "none":
            return rate, np.zeros_like(z)
        if self.kind == "peclet":
            return rate, abs(sr * strength_of(closure)) * c / self.value
        shear = profile.shear(z)
        if self.value > 0 and not np.all(shear > 0):
            raise GranflowError("--diffusion scales with the shear rate |du/dz|, and the plug "
                                "flow --alpha 1 has none: give --peclet instead")
        return rate, self.value * self.aspect / self.depth ** 2 * shear

    @property
    def active(self) -> bool:
        return self.kind != "none"

    def attrs(self) -> dict[str, object]:
        if self.kind == "none":
            return {"diffusion": "none (thesis Ch. 4: no diffusive remixing)"}
        out: dict[str, object] = {"diffusion": self.kind}
        if self.kind == "diffusion":
            out.update({"diffusion_D0": self.value, "depth_in_diameters": self.depth,
                        "aspect_L_over_H": self.aspect,
                        "diffusion_equation": "D = D0 (L/H) (d/H)^2 |du/dz| (scaled, Eq. 4.8)"})
        elif self.kind == "peclet":
            out.update({"peclet": self.value,
                        "diffusion_equation": "D = |sr strength| c(z)/Pe"})
        else:
            out.update({"coefficients_file": self.profile.source,
                        "diffusion_equation": "S(z), D(z) from the file (docs/formats.md)"})
        return out


def strength_of(closure: SegregationClosure) -> float:
    """The closure's constant factor G/F (s^a - r for the pressure scaling)."""
    k = float(closure.strength)
    if k == 0.0:
        raise GranflowError("--peclet: the closure does not segregate this mixture "
                            "(s^a = r), so no Peclet number defines a diffusivity")
    return k


def diffusion_matrix(K_faces: np.ndarray, widths: np.ndarray, h: float) -> np.ndarray:
    """Banded form (for :func:`scipy.linalg.solve_banded` with (1, 1)) of I - h A, where
    (A phi)_i = [K_{i+1/2} (phi_{i+1} - phi_i)/d_{i+1/2} - K_{i-1/2} (phi_i - phi_{i-1})
    /d_{i-1/2}]/w_i, d the distance of the cell centres, zero flux at both ends."""
    w = np.asarray(widths, dtype=float)
    d = 0.5 * (w[:-1] + w[1:])
    k = np.asarray(K_faces, dtype=float) / d
    ab = np.zeros((3, w.size))
    ab[0, 1:] = -h * k / w[:-1]   # super-diagonal: row i, column i + 1
    ab[2, :-1] = -h * k / w[1:]   # sub-diagonal: row i + 1, column i
    diag = np.zeros(w.size)
    diag[:-1] += k
    diag[1:] += k
    ab[1] = 1.0 + h * diag / w
    return ab


def diffuse(ab: np.ndarray, rhs: np.ndarray, axis: int = -1) -> np.ndarray:
    """Solve (I - h A) p = rhs along ``axis`` (every other axis a separate column)."""
    moved = np.moveaxis(rhs, axis, 0)
    flat = moved.reshape(moved.shape[0], -1)
    out = solve_banded((1, 1), ab, flat, check_finite=False)
    return np.moveaxis(out.reshape(moved.shape), 0, axis)


def _array(doc: dict, key: str, path: str) -> np.ndarray:
    if key not in doc:
        raise InputError(f"the coefficient file has no {key!r} (docs/formats.md)", path=path)
    try:
        arr = np.asarray(doc[key], dtype=float)
    except (TypeError, ValueError):
        raise InputError(f"{key!r} must be a list of numbers", path=path) from None
    if arr.ndim != 1 or arr.size < 1 or not np.all(np.isfinite(arr)):
        raise InputError(f"{key!r} must be a non-empty list of finite numbers", path=path)
    return arr


def _scale(doc: dict, key: str, path: str) -> float:
    v = doc.get(key)
    if not isinstance(v, int | float) or isinstance(v, bool) or not (math.isfinite(v) and v > 0):
        raise InputError(f"{key!r} must be a number > 0, got {v!r}", path=path)
    return float(v)


def load_coefficients(path: str | Path, aspect: float = 1.0) -> CoefficientProfile:
    """Read a coefficient file (docs/formats.md) and scale it (Eq. 4.8): z/H,
    S = segregation_velocity L/(H U) and D = diffusivity L/(H^2 U), with L = aspect H."""
    path = str(path)
    try:
        doc = json.loads(Path(path).read_text())
    except json.JSONDecodeError as exc:
        raise InputError(f"not JSON: {exc.msg} (line {exc.lineno})", path=path) from None
    if not isinstance(doc, dict) or doc.get("format") != COEFFICIENTS_FORMAT:
        raise InputError(f"not a coefficient file: expected \"format\": "
                         f"\"{COEFFICIENTS_FORMAT}\" (docs/formats.md)", path=path)
    z = _array(doc, "z", path)
    q = _array(doc, "segregation_velocity", path)
    D = _array(doc, "diffusivity", path)
    if not z.size == q.size == D.size:
        raise InputError(f"'z', 'segregation_velocity' and 'diffusivity' must have one value "
                         f"a height, got {z.size}, {q.size}, {D.size}", path=path)
    if np.any(np.diff(z) <= 0):
        raise InputError("'z' must increase strictly", path=path)
    if np.any(D < 0):
        raise InputError("'diffusivity' must be >= 0", path=path)
    H, U = _scale(doc, "depth", path), _scale(doc, "velocity", path)
    keep = {k: doc[k] for k in ("closure", "size_ratio", "density_ratio", "units", "source")
            if k in doc}
    return CoefficientProfile(z=z / H, rate=q * aspect / U, diffusivity=D * aspect / (H * U),
                              source=path, attrs={**keep, "depth": H, "velocity": U})


__all__ = ["COEFFICIENTS_FORMAT", "CoefficientProfile", "Remixing", "diffuse",
           "diffusion_matrix", "load_coefficients", "strength_of"]
