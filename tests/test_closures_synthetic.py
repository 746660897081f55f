"""Synthetic coarse-grained fields of the docs/formats.md layout, built from known parameters,
and checks that the builder itself obeys the physics the closure tests rely on.

``synthetic_fields`` is imported by the other ``test_closures_*`` modules.
"""

from __future__ import annotations

import json
import math

import numpy as np
import xarray as xr

AXES = ["x", "y", "z"]


def phi_linear(z: np.ndarray, H: float, bottom: float = 0.85, top: float = 0.15) -> np.ndarray:
    """Share of species 1 in the solids volume: linear from ``bottom`` at z=0 to ``top`` at H."""
    return bottom + (top - bottom) * np.clip(z / H, 0.0, 1.0)


def synthetic_fields(*, theta: float = 26.0, H: float = 10.0, F: float | None = None,
                     u_mean: float = 1.0, u_slip: float = 0.1, bagnold_n: float = 1.5,
                     K: float = 0.95, vf0: float = 0.58, rho_p: float = 6 / math.pi,
                     s: float = 1.4, r: float = 1.0, B_contact: float = -0.005,
                     B_kinetic: float = 0.40, kinetic_share: float = 0.1, dz: float = 0.1,
                     below: float = 1.0, above: float = 2.0, ntimes: int = 3,
                     noise: float = 0.0, seed: int = 0, g: float = 1.0) -> xr.Dataset:
    """Fields of a steady bidisperse chute flow of height H (an exact top-hat on the grid).

    Bulk density rho0 = vf0 rho_p in 0 < z < H; lithostatic stress sigma_zz = rho0 g cos(theta)
    (H - z), sigma_xz = -tan(theta) sigma_zz, sigma_xx = K sigma_zz; velocity
    u_slip + U (1 - (1 - z/H)^n) with U set so that the mass-weighted mean is ``u_mean`` (or
    F sqrt(g cos(theta) H)). Partial stresses: the kinetic part carries ``kinetic_share`` of
    sigma, and sigma^nu_zz = phi^nu (1 + B^nu (1 - phi^nu)) sigma_zz per part, B^2 = -B^1, so
    B_total = share B_kinetic + (1 - share) B_contact. ``noise`` multiplies every partial
    stress by (1 + noise N(0,1)) independently per time and depth.
    """
    rng = np.random.default_rng(seed)
    nb, nf, na = round(below / dz), round(H / dz), round(above / dz)
    z = (np.arange(-nb, nf + na) + 0.5) * dz
    inside = (z > 0) & (z < H)
    rho_p1 = rho_p / (0.5 + 0.5 * r)
    rho_p2 = r * rho_p1
    phi1 = np.where(inside, phi_linear(z, H), 0.0)
    phi2 = np.where(inside, 1.0 - phi1, 0.0)
    vf = np.stack([vf0 * inside, vf0 * phi1, vf0 * phi2])
    rho = np.stack([vf[1] * rho_p1 + vf[2] * rho_p2, vf[1] * rho_p1, vf[2] * rho_p2])
    ct, tt = math.cos(math.radians(theta)), math.tan(math.radians(theta))
    dzs = np.full(z.size, dz)
    # lithostatic: sigma_zz(z) = int_z^top rho g cos dz' (exact for the cell-wise density)
    cum = np.cumsum((rho[0] * dzs)[::-1])[::-1]
    szz = g * ct * (cum - 0.5 * rho[0] * dzs)
    shape = np.where(inside, 1.0 - (1.0 - np.clip(z / H, 0, 1)) ** bagnold_n, 0.0)
    m = np.sum(rho[0] * dzs)
    if F is not None:
        u_mean = F * math.sqrt(g * ct * H)
    U = (u_mean * m - u_slip * m) / np.sum(rho[0] * shape * dzs)
    ux = np.where(inside, u_slip + U * shape, np.nan)
    nt = ntimes
    vel = np.zeros((nt, 3, z.size, 3))
    vel[..., 0] = ux
    stress = {}
    for part, share, B in (("kinetic", kinetic_share, B_kinetic),
                           ("contact", 1 - kinetic_share, B_contact)):
        p1 = phi_linear(z, H)  # below the base the stress still splits as at z = 0
        frac = np.stack([np.ones_like(z), p1 * (1 + B * (1 - p1)), (1 - p1) * (1 - B * p1)])
        t = np.zeros((nt, 3, z.size, 3, 3))
        base = share * szz
        for a, b, fac in (("x", "x", K), ("y", "y", 1.0), ("z", "z", 1.0),
                          ("x", "z", -tt), ("z", "x", -tt)):
            t[:, :, :, AXES.index(a), AXES.index(b)] = fac * base * frac
        if noise:
            t[:, 1:] *= 1 + noise * rng.standard_normal((nt, 2, z.size, 1, 1))
            t[:, 0] = t[:, 1] + t[:, 2]
        stress[part] = t
    total = stress["kinetic"] + stress["contact"]
    rho_t = np.broadcast_to(rho, (nt, 3, z.size)).copy()
    dims3 = ("time", "species", "z")
    coords = {"time": np.arange(nt, dtype=float) * 10.0, "species": ["bulk", "1", "2"],
              "z": z, "i": AXES, "j": AXES,
              "intrinsic_density": ("species", [rho_p, rho_p1, rho_p2]),
              "diameter": ("species", [1.0, 1.0 / (0.5 + 0.5 * s), s / (0.5 + 0.5 * s)])}
    ds = xr.Dataset(
        {"density": (dims3, rho_t),
         "volume_fraction": (dims3, np.broadcast_to(vf, (nt, 3, z.size)).copy()),
         "velocity": ((*dims3, "i"), vel),
         "momentum_density": ((*dims3, "i"), np.nan_to_num(vel) * rho_t[..., None]),
         "kinetic_stress": ((*dims3, "i", "j"), stress["kinetic"]),
         "contact_stress": ((*dims3, "i", "j"), stress["contact"]),
         "stress": ((*dims3, "i", "j"), total)},
        coords=coords)
    man = {"theta_deg": theta, "gravity": [g * math.sin(math.radians(theta)), 0.0, -g * ct],
           "species": [{"label": "1", "types": [1]}, {"label": "2", "types": [2]}],
           "boundary": {"types": [3]}}
    ds.attrs = {"theta_deg": theta, "gravity": man["gravity"], "stattype": "Z", "w": 0.5,
                "kernel": "lucy", "manifest": json.dumps(man),
                "conventions": "stress compression-positive"}
    return ds


def test_builder_lithostatic_balance() -> None:
    """d sigma_zz/dz = -rho g cos(theta), sigma_xz = -tan(theta) sigma_zz (docs/science.md 2)."""
    ds = synthetic_fields(theta=24.0)
    szz = ds["stress"].isel(time=0).sel(species="bulk", i="z", j="z").values
    sxz = ds["stress"].isel(time=0).sel(species="bulk", i="x", j="z").values
    rho = ds["density"].isel(time=0).sel(species="bulk").values
    dz = float(ds["z"][1] - ds["z"][0])
    grad = np.diff(szz) / dz
    expected = -0.5 * (rho[1:] + rho[:-1]) * math.cos(math.radians(24.0))
    np.testing.assert_allclose(grad, expected, atol=1e-12)
    np.testing.assert_allclose(-sxz / np.where(szz > 0, szz, 1) * (szz > 0),
                               math.tan(math.radians(24.0)) * (szz > 0), atol=1e-12)


def test_builder_partials_sum_to_bulk() -> None:
    """Partial densities, volume fractions and stresses add up to the bulk."""
    ds = synthetic_fields(B_contact=0.1, B_kinetic=-0.3)
    for name in ("density", "volume_fraction", "stress", "contact_stress", "kinetic_stress"):
        v = ds[name]
        np.testing.assert_allclose(v.sel(species="1") + v.sel(species="2"), v.sel(species="bulk"),
                                   atol=1e-12, err_msg=name)
