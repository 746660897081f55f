"""The friction law's flows on two bases and in two boxes side by side: the thesis's rough
base (validation/data/friction/law.json) and Weinhart et al.'s disordered monolayer
(``run-chute --base monolayer``, law_monolayer.json), each with its own fit, against the law
Weinhart et al. (2012, Granular Matter 14:531) published for the monolayer; and flows of the
10 x 5 box run again in a 20 x 10 box (friction campaign X).

Entries (:func:`entries`): each pair of flows at the same (theta, H) on the two bases, their F
against each other (``friction_bases_F_*``); each 20 x 10 run's F against its 10 x 5 run's
(``friction_box_*``), with the standard errors of both from their block averages. No thesis
value exists: the notes say whether the gap is within two uncertainties.

The figure ``friction_bases.png``:

(a) h_stop(theta) (Eq. 2.6): each base's arrest brackets and fitted curve, and Weinhart et
al.'s; (b) the steady flows' F against h/h_stop(theta) (Eq. 2.5), each base's flows on its
own law's h_stop, with each fitted line beta x - gamma and the published one.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry, verdict

#: name prefixes of the flows at one (theta, H) on each base: mono_t27_H8 and ml_t27_H8
ROUGH_FLOW, MONOLAYER_FLOW = "mono_", "ml_"
#: 20 x 10 runs and the 10 x 5 run each repeats: box_t27_H8 -> mono_t27_H8,
#: ml_box_t28_H6 -> ml_t28_H6
BOX_RUNS = {"box_": "mono_", "ml_box_": "ml_"}
#: the friction fit's rule for a dense flow (fit-closure friction --min-volume-fraction)
DENSE = 0.3
#: pairs compared: both flows' depth-averaged friction within this of tan theta (neither
#: accelerating nor arresting; looser than the fit's 1 %, which few thin flows pass)
NEAR_STEADY = 0.02

#: each base's look in the figure (the bases and their files: ``experiments.BASES``):
#: base -> (label, marker, colour)
STYLE = {
    "rough": ("rough base (thesis)", "s", "C3"),
    "monolayer": ("disordered monolayer base", "o", "C0"),
}


def laws(c: Campaign) -> dict[str, tuple[dict[str, Any], Any]]:
    """base -> (the law file's content, its FrictionLaw), for the bases fitted."""
    from granular_cg.continuum.friction import FrictionLaw
    from granular_cg.validation.experiments import BASES

    out = {}
    for base, b in BASES.items():
        path = c.data / "friction" / b.law
        if path.is_file():
            data = json.loads(path.read_text())
            out[base] = (data, FrictionLaw.from_dict(data, source=str(path)))
    return out


def draw(c: Campaign, path: Path) -> bool:
    """The figure, when both bases have a law; False otherwise."""
    from granular_cg.continuum.friction import FrictionLaw
    from granular_cg.validation.experiments import WEINHART_2012
    from granular_cg.validation.figures import _figure, _save

    fitted = laws(c)
    if len(fitted) < 2:
        return False
    ref = FrictionLaw(**WEINHART_2012)
    fig, axes = _figure(2, width=3.8, height=3.1)
    ax, ax2 = axes[0]
    for base, (data, law) in fitted.items():
        label, marker, colour = STYLE[base]
        _hstop_panel(ax, data, law, label, marker, colour, c.data / "arrest")
        _flow_panel(ax2, data, law, label, marker, colour)
    tt = np.linspace(ref.delta1 + 0.3, ref.delta2 - 0.05, 200)
    ax.plot(tt, ref.h_stop(tt), "k--", lw=1, label="Weinhart et al. 2012")
    ax.set_yscale("log")
    ax.set_ylim(0.3, 80.0)
    ax.set_xlim(17.5, 34.0)
    ax.set_xlabel(r"$\theta$ (degrees)")
    ax.set_ylabel(r"$h_{stop}$ ($d$)")
    ax.set_title(r"arrest thickness (Eq. 2.6)")
    ax.legend(fontsize=6, loc="upper right")
    xx = np.linspace(0.0, ax2.get_xlim()[1], 50)
    ax2.plot(xx, ref.beta * xx - ref.gamma, "k--", lw=1,
             label=rf"Weinhart et al., on its own $h_{{stop}}$ ($\beta$={ref.beta:.3f}, "
                   rf"$\gamma$={ref.gamma:.3f})")
    ax2.set_xlabel(r"$h / h_{stop}(\theta)$ (each base's own law)")
    ax2.set_ylabel(r"$F = \bar u / \sqrt{g h \cos\theta}$")
    ax2.set_title("steady flows (Eq. 2.5)")
    ax2.legend(fontsize=5.5, loc="upper left")
    _save(fig, path)
    return True


def halfwidth(source: str, arrest: Path) -> float:
    """A bracket's half-width in theta, from its arrest scan's file (0 if not there)."""
    path = arrest / Path(source).name
    if not path.is_file():
        return 0.0
    return float(json.loads(path.read_text()).get("bracket", {}).get("theta_halfwidth", 0.0))


def _hstop_panel(ax: Any, data: dict[str, Any], law: Any, label: str, marker: str,
                 colour: str, arrest: Path) -> None:
    """One base's brackets (theta's half-width as the error bar) and its fitted curve."""
    stops = [p for p in data.get("points", []) if p.get("kind") == "h_stop"]
    if stops:
        ax.errorbar([p["theta_deg"] for p in stops], [p["h_stop"] for p in stops],
                    xerr=[halfwidth(str(p.get("source", "")), arrest) for p in stops],
                    fmt=marker, color=colour, ms=4, mfc="none", lw=0.8,
                    label=f"{label}: brackets")
    top = min(law.delta2 - 0.05, 34.0)
    tt = np.linspace(law.delta1 + 0.3, top, 200)
    ax.plot(tt, law.h_stop(tt), "-", color=colour, lw=1,
            label=rf"{label.split(' (')[0]}, fit: $\delta_1$={law.delta1:.1f}, "
                  rf"$\delta_2$={law.delta2:.0f}")


def _flow_panel(ax: Any, data: dict[str, Any], law: Any, label: str, marker: str,
                colour: str) -> None:
    pts = [p for p in data.get("points", []) if p.get("kind") == "flowing"]
    x = np.array([p["h"] / float(law.h_stop(p["theta_deg"])) for p in pts])
    ax.plot(x, [p["F"] for p in pts], marker, color=colour, ms=4, mfc="none",
            label=f"{label}: {len(pts)} flows")
    xx = np.linspace(0.0, max(x.max() * 1.05, 3.0), 50)
    ax.plot(xx, law.beta * xx - law.gamma, "-", color=colour, lw=1,
            label=rf"{label.split(' (')[0]}, fit ($\beta$={law.beta:.3f}, "
                  rf"$\gamma$={law.gamma:.3f})")


def entries(c: Campaign) -> dict[str, Entry]:
    """The bases' F at the same (theta, H), and the boxes' (see the module docstring)."""
    out = _bases(c)
    out.update(_boxes(c))
    return out


def flow_F(run: Any) -> tuple[float, float, Any]:
    """F of a run's steady profile, its standard error from its block averages (nan without
    blocks) and its depth averages."""
    from granular_cg.validation.friction_checks import block_F_error, steady_of

    avg = steady_of(run)[0]
    return avg.F, block_F_error(run), avg


def _bases(c: Campaign) -> dict[str, Entry]:
    rows = []
    for name, run in sorted(c.runs.items()):
        other = c.runs.get(ROUGH_FLOW + name[len(MONOLAYER_FLOW):])
        if (not name.startswith(MONOLAYER_FLOW + "t") or other is None
                or not (run.has("steady") and other.has("steady"))):
            continue
        (Fm, sm, am), (Fr, sr, ar) = flow_F(run), flow_F(other)
        if (min(am.volume_fraction, ar.volume_fraction) >= DENSE and Fr > 0
                and max(abs(am.friction_ratio - 1), abs(ar.friction_ratio - 1)) <= NEAR_STEADY):
            rows.append((name[len(MONOLAYER_FLOW):], Fm, sm, Fr, sr))
    if len(rows) < 3:
        return {}
    rel = np.array([Fm / Fr - 1.0 for _, Fm, _, Fr, _ in rows])
    ratio = [(Fm - Fr) / math.hypot(sm, sr) for _, Fm, sm, Fr, sr in rows
             if math.isfinite(math.hypot(sm, sr)) and math.hypot(sm, sr) > 0]
    within = sum(abs(r) <= 2 for r in ratio)
    each = ", ".join(f"{k} {Fm:.3f}/{Fr:.3f}" for k, Fm, _, Fr, _ in rows)
    note = (f"{len(rows)} dense pairs (phi_h >= {DENSE:g} and depth-averaged friction within "
            f"{100 * NEAR_STEADY:g} % of tan theta on both; each flow's steady window "
            f"of its config, so the rough base's extended runs are read later in time): "
            f"{each} (monolayer/rough); {within} of {len(ratio)} within two standard errors "
            "of their block averages")
    return {
        "friction_bases_F_rms_relative": Entry(
            "rms relative difference of F between the monolayer base's and the rough base's "
            "flows at the same (theta, H)", None, float(np.sqrt(np.mean(rel**2))), None, "1",
            c.tc, note),
        "friction_bases_F_mean_relative": Entry(
            "mean relative difference of F, monolayer base's flows over the rough base's "
            "minus 1, at the same (theta, H)", None, float(np.mean(rel)),
            float(np.std(rel, ddof=1) / math.sqrt(len(rel))), "1", c.tc,
            note + "; uncertainty: the standard error of the mean over the pairs")}


def _boxes(c: Campaign) -> dict[str, Entry]:
    out = {}
    for name, run in sorted(c.runs.items()):
        prefix = next((p for p in BOX_RUNS if name.startswith(p)), None)
        if prefix is None or not run.has("steady"):
            continue
        small = c.runs.get(BOX_RUNS[prefix] + name[len(prefix):])
        if small is None or not small.has("steady"):
            continue
        (Fb, sb, ab), (Fs, ss, as_) = flow_F(run), flow_F(small)
        gap, unc = Fb - Fs, math.hypot(sb, ss)
        u = unc if math.isfinite(unc) else None
        out[f"friction_box_{name}"] = Entry(
            f"F of the flow at theta = {ab.theta_deg:g}, H = {run.parameters['height']:g} in a "
            f"20 x 10 box minus in the 10 x 5 box", None, gap, u, "1", c.tc,
            f"{name}: F {Fb:.4f} +- {sb:.2g} (h {ab.h:.3g}, {ab.friction_ratio:.4f} tan "
            f"theta); {small.name}: F {Fs:.4f} +- {ss:.2g} (h {as_.h:.3g}, "
            f"{as_.friction_ratio:.4f} tan theta); relative {gap / Fs:+.3f}; "
            f"{'within' if verdict(0.0, gap, u) == 'agrees' else 'outside'} two "
            "uncertainties (each F's standard error from its block averages)")
    return out
