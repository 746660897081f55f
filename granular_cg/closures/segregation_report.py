"""The content of the segregation JSON (``granflow fit-closure segregation``).

Keys others rely on: ``B_contact``, ``B_kinetic``, ``B_total`` (species label -> B^nu),
``D_com`` (from particle snapshots, when given), ``size_ratio``, ``density_ratio``.
"""

from __future__ import annotations

from typing import Any

import xarray as xr

from granular_cg.closures.fields import species_labels, species_ratios, theta_deg, time_window
from granular_cg.closures.segregation_fit import (
    ESTIMATOR,
    STRESS_PARTS,
    com_from_fields,
    d_com_summary,
    fit_stress_fractions,
)

CONVENTIONS = ("stress compression-positive; phi^nu = nu^nu/nu (share of the solids volume); "
               "heights from z_base; D_com > 0: species 2 near the surface")


def closure_report(ds: xr.Dataset, profile: xr.Dataset, *, z_base: float = 0.0,
                   vf_fraction: float = 0.5) -> dict[str, Any]:
    """B^nu of every stress part (Eq. 5.14-5.16) and the centres of mass of the profile."""
    labels = species_labels(ds)
    kw = {"z_base": z_base, "vf_fraction": vf_fraction}
    fits = {part: fit_stress_fractions(profile, part, **kw) for part in STRESS_PARTS}
    s, r = species_ratios(ds)
    com_f = com_from_fields(profile, z_base)
    return {
        "closure": "sigma^nu_zz/sigma_zz = phi^nu (1 + B^nu (1 - phi^nu)) (Eq. 5.7-5.16)",
        "estimator": ESTIMATOR,
        **{f"B_{part}": {lab: f.B for lab, f in fits[part].items()} for part in STRESS_PARTS},
        "uncertainty": {f"B_{part}": {lab: f.sigma for lab, f in fits[part].items()}
                        for part in STRESS_PARTS},
        "B_integral": {f"B_{part}": {lab: f.B_integral for lab, f in fits[part].items()}
                       for part in STRESS_PARTS},
        "n_points": {part: next(iter(fits[part].values())).n for part in STRESS_PARTS},
        "species": labels,
        "size_ratio": s,
        "density_ratio": r,
        "theta_deg": theta_deg(ds),
        "D_com_fields": float(com_f["d_com"].sel(species=labels[1]).mean()),
        "com_fields": {str(k): float(com_f["com"].sel(species=k).mean())
                       for k in com_f["species"].values},
        "selection": kw,
        "conventions": CONVENTIONS,
    }


def com_report(series: xr.Dataset, labels: list[str], tmin: float | None,
               tmax: float | None) -> dict[str, Any]:
    """D_com of species ``labels[1]`` (Sec. 4.3.2), per-species summaries and mean COMs."""
    summary = d_com_summary(series, tmin, tmax)
    win = time_window(series, tmin, tmax)["com"]
    return {"D_com": summary[labels[1]]["mean"], "D_com_species": summary,
            "com": {str(k): float(win.sel(species=k).mean()) for k in win["species"].values}}
