"""The steep thin flows run longer, started hot and in a larger box (friction campaign XI).

At 28-30 deg Weinhart et al.'s law (2012, Granular Matter 14:531) is 0.5 in F faster than the
rough base's flows, which ran to t = 500-800 in a 10 x 5 box from a layer dropped onto the
base (docs/validation.md). Their flow-rule runs went to t = 2000 in a 20 x 10 box (MercuryDPM's
drivers for the paper, ``Drivers/Papers/FlowRulePaper``: ``SilbertPeriodic`` sets ``tmax``
2000, a 20 x 10 chute). Each run here repeats one of those flows (its "twin", the ``mono_``
run at the same theta and H) with one thing changed:

- ``long_``: to t = 2000, steady window [1500, 2000] (same box, base and seed);
- ``hot_``: the layer first accelerated at theta = 33 for t = 200, then at the twin's theta
  to t = 2000: whether the flow keeps a faster state it was given (two steady states) or
  returns to the twin's;
- ``wlong_``: in a 20 x 10 box to t = 2000, their box and run length together.

Entries (:func:`entries`): each run's F over its window minus its twin's
(``friction_long_<run>``), with both standard errors from their block averages, and the
rms by which Weinhart et al.'s law over-predicts the runs' F (``friction_long_by_weinhart_
law_F_rms``), beside the same for the twins. No thesis value exists.

The figure ``friction_long.png``: F(t) of each run (its time-resolved depth profiles, Eq.
3.46: Heaviside windows), one panel per (theta, H), with the twin's steady F over its window
and the F that Weinhart et al.'s law and the rough base's fitted law give at the run's h.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry, verdict

#: run prefix -> (its twin's prefix, what it changes); ``wlong_`` is tested before ``long_``
LONG_RUNS = {
    "wlong_": ("mono_", "20 x 10 box to t = 2000"),
    "long_": ("mono_", "to t = 2000"),
    "hot_": ("mono_", "accelerated at 33 deg for t = 200 first"),
}
#: each kind's look in the figure: prefix -> (marker colour, line style)
STYLE = {"long_": ("C0", "-"), "hot_": ("C3", "-"), "wlong_": ("C2", "-")}


def prefix_of(name: str) -> str | None:
    """The campaign-XI prefix of a run's name (None for other runs)."""
    return next((p for p in LONG_RUNS if name.startswith(p)), None)


def pairs(c: Campaign) -> list[tuple[str, Any, Any]]:
    """(prefix, run, twin) for every campaign-XI run with a steady profile and its twin's."""
    out = []
    for name, run in sorted(c.runs.items()):
        prefix = prefix_of(name)
        if prefix is None or not run.has("steady"):
            continue
        twin = c.runs.get(LONG_RUNS[prefix][0] + name[len(prefix):])
        if twin is not None and twin.has("steady"):
            out.append((prefix, run, twin))
    return out


def entries(c: Campaign) -> dict[str, Entry]:
    """Each run's F against its twin's, and Weinhart et al.'s law on both (module
    docstring)."""
    from granular_cg.validation.experiments import WEINHART_2012
    from granular_cg.validation.friction_bases import flow_F
    from granular_cg.validation.friction_checks import law_file, predict

    rows = pairs(c)
    if not rows:
        return {}
    law = law_file(c)
    ref = {**WEINHART_2012, "d": 1.0}
    out, gaps, twin_gaps, kept, left = {}, [], [], [], []
    for prefix, run, twin in rows:
        (F, s, a), (Ft, st, at) = flow_F(run), flow_F(twin)
        w, wt = predict(ref, a.theta_deg, a.h)[0], predict(ref, at.theta_deg, at.h)[0]
        why = _unsteady(a, law)
        if why:
            left.append(f"{run.name} ({'; '.join(why)})")
        else:
            kept.append(run.name)
            gaps.append(w - F)
            twin_gaps.append(wt - Ft)
        gap, unc = F - Ft, math.hypot(s, st)
        u = unc if math.isfinite(unc) else None
        fitted = (f"; the rough base's law {predict(law, a.theta_deg, a.h)[0]:.3f}"
                  if law else "")
        out[f"friction_long_{run.name}"] = Entry(
            f"F of the flow at theta = {a.theta_deg:g}, H = {run.parameters['height']:g} "
            f"({LONG_RUNS[prefix][1]}) minus its twin's ({twin.name})", None, gap, u, "1",
            c.tc,
            f"{run.name}: F {F:.4f} +- {s:.2g}, h {a.h:.3g}, {_state(a)}; {twin.name}: F "
            f"{Ft:.4f} +- {st:.2g}, h {at.h:.3g}, {_state(at)}; relative {gap / Ft:+.3f}; "
            f"{'within' if verdict(0.0, gap, u) == 'agrees' else 'outside'} two "
            f"uncertainties (block averages); at the run's h Weinhart et al.'s law gives F "
            f"{w:.3f}{fitted}")
    if gaps:
        out["friction_long_by_weinhart_law_F_rms"] = Entry(
            "rms of Weinhart et al.'s F minus the flow's F over the campaign-XI runs near "
            "steady (longer, hot-started, 20 x 10)", None,
            float(np.sqrt(np.mean(np.square(gaps)))), None, "1", c.tc,
            f"{len(kept)} runs near steady ({', '.join(kept)}: {_rule(law)}); mean "
            f"{np.mean(gaps):+.3f} (positive: their law faster); on their twins (t = 500-1200,"
            f" 10 x 5) rms {np.sqrt(np.mean(np.square(twin_gaps))):.3f}, mean "
            f"{np.mean(twin_gaps):+.3f}; left out: {'; '.join(left) or 'none'}")
    return out


def _unsteady(avg: Any, law: dict[str, Any] | None) -> list[str]:
    """Why a run's window is not near steady: its depth-averaged friction off tan theta by
    more than ``NEAR_STEADY``, or its kinetic energy drifting beyond the law's limit."""
    from granular_cg.closures.profiles import unsteady_reasons
    from granular_cg.validation.friction_bases import NEAR_STEADY

    limit = (law or {}).get("ke_drift_limit", 0.05)
    return unsteady_reasons(avg.friction_ratio, avg.ke_drift, avg.ke_drift_error,
                            NEAR_STEADY, limit)


def _rule(law: dict[str, Any] | None) -> str:
    from granular_cg.validation.friction_bases import NEAR_STEADY

    limit = (law or {}).get("ke_drift_limit", 0.05)
    return (f"depth-averaged friction within {100 * NEAR_STEADY:g} % of tan theta, no "
            f"kinetic-energy drift beyond {100 * limit:g} % and its error")


def _state(avg: Any) -> str:
    ke = ("" if not math.isfinite(avg.ke_drift) else
          f", kinetic energy {100 * avg.ke_drift:+.1f} % +- {100 * avg.ke_drift_error:.1f} %")
    return f"friction {avg.friction_ratio:.4f} tan theta{ke} over its window"


def froude_series(run: Any) -> tuple[np.ndarray, np.ndarray]:
    """(t, F(t)) of a run's time-resolved depth profiles (validation/data/transient), each
    frame's F measured as the friction fit measures a steady profile (the total stress,
    when the file keeps only its kinetic and contact parts, is their sum)."""
    from granular_cg.validation.friction_checks import depth_averages_F
    from granular_cg.validation.measures import frames

    ds = run.open("transient")
    if "stress" not in ds and {"kinetic_stress", "contact_stress"} <= set(ds.data_vars):
        ds = ds.assign(stress=ds["kinetic_stress"] + ds["contact_stress"])
    t = np.asarray(ds["time"].values, dtype=float)
    return t, np.array([depth_averages_F(f) for f in frames(ds)])


def draw(c: Campaign, path: Path) -> bool:
    """The figure (module docstring); False without campaign-XI runs with time series."""
    from granular_cg.validation.experiments import WEINHART_2012
    from granular_cg.validation.figures import _figure, _save
    from granular_cg.validation.friction_bases import flow_F
    from granular_cg.validation.friction_checks import law_file, predict

    groups: dict[str, list[tuple[str, Any, Any]]] = {}
    for prefix, run, twin in pairs(c):
        if run.has("transient"):
            groups.setdefault(twin.name, []).append((prefix, run, twin))
    if not groups:
        return False
    law, ref = law_file(c), {**WEINHART_2012, "d": 1.0}
    ncol = min(2, len(groups))
    nrow = math.ceil(len(groups) / ncol)
    fig, axes = _figure(ncol, nrow, width=3.6, height=2.7)
    flat = [ax for row in axes for ax in row]
    for ax, (_, rows) in zip(flat, sorted(groups.items()), strict=False):
        _panel(ax, rows, law, ref, flow_F, predict)
    for ax in flat[len(groups):]:
        ax.set_visible(False)
    flat[0].legend(fontsize=6.5, loc="upper right", frameon=False)
    _save(fig, path)
    return True


def _panel(ax: Any, rows: list, law: dict[str, Any] | None, ref: dict[str, Any],
           flow_F: Any, predict: Any) -> None:
    twin = rows[0][2]
    Ft, st, at = flow_F(twin)
    for prefix, run, _ in rows:
        t, F = froude_series(run)
        colour, style = STYLE[prefix]
        ax.plot(t, F, style, color=colour, lw=0.9, label=LONG_RUNS[prefix][1])
    window = _window(twin)
    if window is None:
        ax.axhline(Ft, color="k", lw=0.9, label="the twin's steady F")
    else:
        tmin, tmax = window
        ax.errorbar([0.5 * (tmin + tmax)], [Ft], xerr=[0.5 * (tmax - tmin)], yerr=[2 * st],
                    fmt="ks", ms=3.5, capsize=2, lw=0.9,
                    label="the twin's steady window (10 x 5)")
    ax.axhline(predict(ref, at.theta_deg, at.h)[0], color="k", ls="--", lw=0.9,
               label="Weinhart et al. 2012 at its h")
    if law:
        ax.axhline(predict(law, at.theta_deg, at.h)[0], color="0.5", ls=":", lw=1.1,
                   label="rough base's law at its h")
    ax.set_title(rf"$\theta$ = {at.theta_deg:g}$^\circ$, H = {twin.parameters['height']:g}",
                 fontsize=8)
    ax.set_xlabel("t")
    ax.set_ylabel(r"F = $\bar u/\sqrt{g h \cos\theta}$")
    ax.set_xlim(0, None)
    ax.set_ylim(0, None)


def _window(run: Any) -> tuple[float, float] | None:
    """The steady window a run's steady profile was averaged over (coarse-grain's tmin and
    tmax attributes; None when it does not say)."""
    attrs = run.open("steady").attrs
    if "tmin" not in attrs or "tmax" not in attrs:
        return None
    return float(attrs["tmin"]), float(attrs["tmax"])
