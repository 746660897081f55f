"""`granflow solve segregation`: parameters -> solution -> self-describing xarray Dataset."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import xarray as xr

from granular_cg.continuum.output import finish
from granular_cg.continuum.segregation_analytic import HomogeneousShocks, shocks_in_z
from granular_cg.continuum.segregation_flux import (
    SegregationClosure,
    VelocityProfile,
    make_closure,
)
from granular_cg.continuum.segregation_numerics import (
    inflow_profile,
    inflow_profile_z,
    march_steady,
    solve_unsteady,
)
from granular_cg.errors import GranflowError

PHI_ATTRS = {"long_name": "volume fraction of species 1", "units": "1",
             "standard_name_hint": "phi = phi^1, species 2 fills 1 - phi"}


@dataclass(frozen=True)
class SegregationProblem:
    """Everything that defines a segregation solve (see `granflow solve segregation --help`)."""

    size_ratio: float = 1.4
    density_ratio: float = 1.0
    a: float = 3.0
    sr: float = 1.0
    phi0: float = 0.5
    inflow: str = "homogeneous"
    shear: str = "linear"
    alpha: float = 0.0
    closure: str = "pressure-scaling"
    B1: float = 0.0
    length: float | None = None
    nx: int = 200
    nz: int = 100
    cfl: float = 0.45
    limiter: str = "mc"

    def __post_init__(self) -> None:
        if not 0.0 <= self.phi0 <= 1.0:
            raise GranflowError(f"--phi0 must be in [0, 1], got {self.phi0}")
        if self.nx < 1 or self.nz < 2:
            raise GranflowError(f"need --nx >= 1 and --nz >= 2, got {self.nx}, {self.nz}")
        if self.length is not None and not self.length > 0:
            raise GranflowError(f"--length must be > 0, got {self.length}")

    def build(self) -> tuple[SegregationClosure, VelocityProfile]:
        closure = make_closure(self.closure, size_ratio=self.size_ratio,
                               density_ratio=self.density_ratio, a=self.a, B1=self.B1,
                               shear=self.shear)
        return closure, VelocityProfile(self.alpha, self.shear)

    @property
    def S_r(self) -> float:
        """The segregation number of Eq. 4.9 for the pressure-scaling closure: S (s^a - r)."""
        return self.sr * (self.size_ratio ** self.a - self.density_ratio)

    def analytic(self) -> HomogeneousShocks | None:
        """The exact shock solution when it applies (homogeneous inflow, Eq. 4.9 flux with
        constant shear rate)."""
        if self.inflow != "homogeneous" or self.closure != "pressure-scaling" or \
                self.shear != "linear":
            return None
        return HomogeneousShocks(self.phi0, self.S_r, self.size_ratio ** self.a)

    def domain_length(self) -> float:
        if self.length is not None:
            return float(self.length)
        exact = self.analytic()
        if exact is not None and np.isfinite(exact.x_triple):
            return 2.0 * exact.x_triple
        return 2.0

    def attrs(self) -> dict[str, object]:
        return {"size_ratio_s": self.size_ratio, "density_ratio_r": self.density_ratio,
                "pressure_exponent_a": self.a, "sr": self.sr, "phi0": self.phi0,
                "inflow": self.inflow, "shear": self.shear, "alpha": self.alpha,
                "closure": self.closure, "B1": self.B1, "length": self.domain_length(),
                "cfl": self.cfl, "limiter": self.limiter}


def _edges_z(profile: VelocityProfile, nz: int) -> tuple[np.ndarray, np.ndarray]:
    """psi-uniform cell edges and their depths."""
    pe = np.linspace(0.0, 1.0, nz + 1)
    return pe, profile.z(pe)


def solve_segregation_steady(p: SegregationProblem, method: str = "numerical",
                             quiet: bool = True) -> xr.Dataset:
    """Steady solution on nz cells uniform in psi (Eq. 4.13) and nx x-cells."""
    closure, profile = p.build()
    length = p.domain_length()
    pe, ze = _edges_z(profile, p.nz)
    pc = 0.5 * (pe[:-1] + pe[1:])
    x = (np.arange(p.nx) + 0.5) * length / p.nx
    exact = p.analytic()
    attrs: dict[str, object] = {"method": method}
    if method == "analytic":
        if exact is None:
            raise GranflowError("--method analytic needs --inflow homogeneous, the "
                                "pressure-scaling closure and --shear linear (Eq. 4.16-4.19)")
        phi = np.stack([exact.cell_average_psi(xx, pe) for xx in x])
        attrs["equation"] = ("exact shock solution of d_x phi - S_r d_psi F(phi) = 0 "
                             "(thesis Eq. 4.16-4.19, corrected shock speeds)")
    elif method == "numerical":
        res = march_steady(closure, profile, p.sr, inflow_profile(p.inflow, p.phi0, pe,
                                                                  p.size_ratio),
                           length, p.nx, cfl=p.cfl, limiter=p.limiter, quiet=quiet)
        phi = res.phi
        attrs.update({"equation": "d_x phi + d_psi J(phi) = 0, J = -sr c(z) G(phi), marched in "
                                  "x (thesis Eq. 4.10 in psi coordinates, Eq. 4.13)",
                      "scheme": "MUSCL + exact Godunov flux + SSP-RK2 in x",
                      "marching_steps": res.steps, "dx_max": res.info["dx_max"]})
    else:
        raise GranflowError(f"--method must be 'numerical' or 'analytic', got {method!r}")
    ds = xr.Dataset(
        {"phi": (("x", "z"), phi, {**PHI_ATTRS, "cell_average": "over psi (volume flux)"}),
         "species1_flux": (("x",), phi @ np.diff(pe), {
             "long_name": "species-1 volume flux int phi u dz = int phi dpsi", "units": "1",
             "description": "conserved exactly in x by the scheme"})},
        coords={
            "x": ("x", x, {"long_name": "downslope position (cell centre)", "units": "L"}),
            "z": ("z", profile.z(pc), {"long_name": "height above the base (centre of the "
                                                    "psi cell)", "units": "H"}),
            "psi": ("z", pc, {"long_name": "depth-integrated velocity coordinate "
                                           "psi = int_0^z u dz' (Eq. 4.13)", "units": "1"}),
            "z_edges": ("z_edge", ze, {"long_name": "cell edges in z", "units": "H"}),
            "u": ("z", profile.u(profile.z(pc)), {"long_name": "downslope velocity",
                                                  "units": "U", "equation": profile.equation})})
    if exact is not None:
        _add_analytic(ds, exact, x, pe, profile)
    ds.attrs.update({**p.attrs(), **closure.attrs(), **attrs,
                     "S_r": p.S_r if p.closure == "pressure-scaling" else np.nan,
                     "units": "non-dimensional: x in L, z in H, u in U (Eq. 4.8)"})
    return finish(ds, "steady bidisperse segregation (thesis Ch. 4)")


def _add_analytic(ds: xr.Dataset, exact: HomogeneousShocks, x: np.ndarray, pe: np.ndarray,
                  profile: VelocityProfile) -> None:
    ds["phi_analytic"] = (("x", "z"), np.stack([exact.cell_average_psi(xx, pe) for xx in x]),
                          {**PHI_ATTRS, "equation": "exact shocks, thesis Eq. 4.16-4.19"})
    names = {"1": "shock bounding pure species 1", "2": "shock bounding pure species 2",
             "3": "flat shock between the pure layers after the triple point"}
    for k, v in exact.shocks(x).items():
        ds[k.replace("psi", "psi_shock")] = (("x",), v, {"long_name": names[k[-1]] + " (psi)",
                                                         "units": "1"})
    for k, v in shocks_in_z(exact, x, profile).items():
        ds[k] = (("x",), v, {"long_name": names[k[-1]] + " (height)", "units": "H"})
    ds.attrs["x_triple"] = exact.x_triple
    ds.attrs["psi_triple"] = exact.psi_triple
    ds.attrs["x_triple_equation"] = "x_t = (phi0 + (1 - phi0) s^a)/|S_r|, psi = phi0"


def solve_segregation_unsteady(p: SegregationProblem, t_end: float, frames: int,
                               phi_initial: float, quiet: bool = True) -> xr.Dataset:
    """The (x, z, t) problem on a uniform grid, from phi = phi_initial."""
    closure, profile = p.build()
    length = p.domain_length()
    phi_in = inflow_profile_z(p.inflow, p.phi0, p.nz, profile, p.size_ratio)
    res = solve_unsteady(closure, profile, p.sr, phi_in, phi_initial, length, p.nx, t_end,
                         frames, cfl=p.cfl, limiter=p.limiter, quiet=quiet)
    dz = 1.0 / p.nz
    ds = xr.Dataset(
        {"phi": (("t", "x", "z"), res.phi, {**PHI_ATTRS, "cell_average": "over z"}),
         "species1_volume": (("t",), res.mass, {"long_name": "int phi dx dz", "units": "L H"}),
         "species1_inflow": (("t",), res.inflow, {"long_name": "cumulative species-1 volume "
                                                  "in through x = 0", "units": "L H"}),
         "species1_outflow": (("t",), res.outflow, {"long_name": "cumulative species-1 volume "
                                                    "out through x = length", "units": "L H"})},
        coords={"t": ("t", res.t, {"long_name": "time", "units": "L/U"}),
                "x": ("x", res.x, {"long_name": "downslope position (cell centre)",
                                   "units": "L"}),
                "z": ("z", res.z, {"long_name": "height above the base (cell centre)",
                                   "units": "H"}),
                "u": ("z", profile.u(res.z), {"long_name": "downslope velocity", "units": "U",
                                              "equation": profile.equation})})
    exact = p.analytic()
    if exact is not None:
        edges = np.arange(p.nz + 1) * dz
        ds["phi_steady_analytic"] = (("x", "z"), np.stack(
            [exact.cell_average_z(xx, edges, profile) for xx in res.x]),
            {**PHI_ATTRS, "equation": "steady exact shocks (Eq. 4.16-4.19), z-cell averages"})
    ds.attrs.update({**p.attrs(), **closure.attrs(), "method": "numerical",
                     "equation": "d_t phi + d_x(u phi) + d_z J(phi) = 0, J = -sr c(z) G(phi) "
                                 "(thesis Eq. 4.9, 4.10, 4.21)",
                     "scheme": "MUSCL + upwind x flux + exact Godunov z flux + SSP-RK2",
                     "phi_initial": phi_initial, "t_end": t_end, "steps": res.steps,
                     "S_r": p.S_r if p.closure == "pressure-scaling" else np.nan,
                     "units": "non-dimensional: x in L, z in H, t in L/U (Eq. 4.8)"})
    return finish(ds, "unsteady bidisperse segregation (thesis Ch. 4)")


__all__ = ["SegregationProblem", "solve_segregation_steady",
           "solve_segregation_unsteady"]
