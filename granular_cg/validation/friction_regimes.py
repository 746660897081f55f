"""The regime diagram of Ch. 2 (thesis Fig. 2.6) with the campaign's friction law and with
the one Weinhart et al. (2012) published for base particles of the flow's size, which the
thesis uses, side by side.

Both laws enter the same frictional demarcation curves of ``granflow solve regimes``
(continuum/regimes.py: the critical nozzle width ratio Bc below which the contraction
chokes, and the Bc of a steady shock at the contraction entrance) at the thesis's
inclination and channel (theta = 26 deg, W0 = 20 d, x_m = 6 W0, x_c = 11 W0). The entries
are the largest gaps between the two laws' curves and the Froude range where the shock
curve lies below the critical one (the steady shock in the contraction, regime (iv)).
"""

from __future__ import annotations

import json
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry

THETA = 26.0
GEOMETRY = {"W0": 20.0, "x_m": 6.0 * 20.0, "x_c": 11.0 * 20.0, "R": 0.05 * 20.0}
#: denser where the curves bend and cross (1 < F0 < 2.2)
FROUDE = np.round(np.concatenate([np.linspace(0.25, 0.95, 8), np.linspace(1.05, 2.2, 24),
                                  np.linspace(2.4, 4.0, 9)]), 6)
REFERENCE = "Weinhart et al. 2012, Granular Matter 14:531 (lambda = 1)"


def laws(c: Campaign) -> dict[str, Any] | None:
    """{'fitted': FrictionLaw, 'Weinhart 2012': FrictionLaw}, or None without a fit."""
    from granular_cg.continuum.friction import FrictionLaw
    from granular_cg.validation.experiments import WEINHART_2012

    path = c.data / "friction" / "law.json"
    if not path.is_file():
        return None
    fitted = FrictionLaw.from_dict(json.loads(path.read_text()), source=str(path))
    return {"fitted": fitted, "Weinhart 2012": FrictionLaw(**WEINHART_2012)}


def curves(c: Campaign) -> dict[str, dict[str, np.ndarray]] | None:
    """Each law's (bc_critical_frictional, bc_shock_frictional) over FROUDE."""
    found = laws(c)
    if found is None:
        return None
    path = c.data / "friction" / "law.json"
    return _curves(str(path), path.stat().st_mtime_ns,
                   tuple((k, tuple(_params(v))) for k, v in found.items()))


def _params(law: Any) -> list[float]:
    return [law.delta1, law.delta2, law.A, law.beta, law.gamma, law.d]


@lru_cache(maxsize=4)
def _curves(path: str, mtime: int, params: tuple) -> dict[str, dict[str, np.ndarray]]:
    from granular_cg.continuum.channel import Channel
    from granular_cg.continuum.friction import FrictionLaw
    from granular_cg.continuum.regimes import frictional_curves
    from granular_cg.continuum.shallow_steady import ShallowModel

    g = GEOMETRY
    channel = Channel(g["W0"], g["x_m"], g["x_c"], 1.0, g["R"])
    out = {}
    for name, p in params:
        d1, d2, A, beta, gamma, d = p
        model = ShallowModel(THETA, FrictionLaw(d1, d2, A, beta, gamma, d))
        F = FROUDE[FROUDE > beta - gamma]
        crit, shock = frictional_curves(F, model, channel, n=600, iterations=30)
        out[name] = {"froude": F, "critical": crit, "shock": shock}
    return out


def entries(c: Campaign) -> dict[str, Entry]:
    """The gaps between the two laws' demarcation curves and each law's regime (iv)."""
    found = curves(c)
    if found is None:
        return {}
    a, b = found["fitted"], found["Weinhart 2012"]
    F = np.intersect1d(a["froude"], b["froude"])
    out = {}
    for key, what in (("critical", "critical nozzle width ratio (choking boundary)"),
                      ("shock", "Bc of a steady shock at the contraction entrance")):
        ga = np.interp(F, a["froude"], a[key], left=np.nan, right=np.nan)
        gb = np.interp(F, b["froude"], b[key], left=np.nan, right=np.nan)
        gap = np.abs(ga - gb)
        ok = np.isfinite(gap)
        if not ok.any():
            continue
        k = int(np.nanargmax(np.where(ok, gap, -1.0)))
        out[f"regimes_{key}_gap_max"] = Entry(
            f"largest gap in the {what} between the fitted law and Weinhart et al.'s, "
            f"theta = {THETA:g} (Fig. 2.6)", None, float(gap[k]), None, "1", c.tc,
            f"at F0 = {F[k]:g}: fitted {ga[k]:.4f}, Weinhart {gb[k]:.4f}; over F0 = "
            f"{F[ok].min():g}..{F[ok].max():g}, rms gap {float(np.sqrt(np.mean(gap[ok] ** 2))):.4f}"
            f"; channel W0 = 20 d, x_m = 6 W0, x_c = 11 W0 (granflow solve regimes)", REFERENCE)
    for name, cur in found.items():
        lo, hi = region_iv(cur)
        tag = "fitted" if name == "fitted" else "weinhart"
        out[f"regimes_region_iv_{tag}"] = Entry(
            f"upper F0 of the steady shock in the contraction (regime (iv): shock curve below "
            f"the critical one), {name} law, theta = {THETA:g}", None,
            float(hi) if np.isfinite(hi) else float("nan"), None, "1", c.tc,
            f"regime (iv) over F0 = {lo:.3g}..{hi:.3g} on the grid of {len(cur['froude'])} "
            "Froude numbers (the inviscid diagram has none: its shock curve lies above the "
            "critical one)" if np.isfinite(hi) else "no F0 of the grid has the shock curve below "
            "the critical one", REFERENCE if name != "fitted" else None)
    return out


def region_iv(cur: dict[str, np.ndarray]) -> tuple[float, float]:
    """The Froude range where the shock curve lies below the critical one (nan if none)."""
    F, crit, shock = cur["froude"], cur["critical"], cur["shock"]
    inside = np.isfinite(crit) & np.isfinite(shock) & (shock < crit) & (F > 1)
    if not inside.any():
        return float("nan"), float("nan")
    return float(F[inside].min()), float(F[inside].max())


def figure(c: Campaign, path: Path) -> bool:
    """Fig. 2.6 with both laws and the inviscid curves."""
    found = curves(c)
    if found is None:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from granular_cg.continuum.regimes import bc_shock_inviscid
    from granular_cg.continuum.shallow_steady import nozzle_relation

    fig, ax = plt.subplots(figsize=(6.0, 4.2), constrained_layout=True)
    F = np.linspace(0.05, 4.0, 400)
    ax.plot(F, nozzle_relation(F), color="0.6", lw=1.0, label="inviscid: critical")
    ax.plot(F, bc_shock_inviscid(F), color="0.6", lw=1.0, ls=":", label="inviscid: shock")
    for k, (name, cur) in enumerate(found.items()):
        color = f"C{k}"
        ax.plot(cur["froude"], cur["critical"], color=color, lw=1.6,
                label=f"{name}: critical")
        ax.plot(cur["froude"], cur["shock"], color=color, lw=1.6, ls="--",
                label=f"{name}: shock")
    ax.set_xlim(0, 4)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel(r"upstream Froude number $F_0$")
    ax.set_ylabel(r"nozzle width ratio $B_c = W_c/W_0$")
    ax.set_title(rf"regime boundaries, $\theta$ = {THETA:g}$^\circ$ (thesis Fig. 2.6)",
                 fontsize=10)
    ax.legend(fontsize=7, ncol=2, loc="lower right")
    fig.savefig(path, dpi=150)
    plt.close(fig)
    return True
