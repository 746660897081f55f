"""Each base's friction law fitted as Pouliquen and Weinhart et al. fit theirs: the arrest
curve first (Eq. 2.6 on the brackets alone), then the flow rule on it (Eq. 2.5), beside the
joint fit of ``fit-closure friction`` (granular_cg/closures/friction_sequential.py).

Entries per base (the prefixes of ``experiments.BASES``; the points of its law file: the
same steady flows and brackets): ``<prefix>_sequential_<parameter>`` for delta1, delta2, A
(step 1) and beta, gamma (step 2, conditional on step 1's curve); ``<prefix>_sequential_
weinhart_delta2_sigma``, how many standard errors the brackets alone put Weinhart et al.'s
delta2 from their own fit (the square root of the rise of their chi^2 with it held, delta1
and A refitted); ``<prefix>_sequential_F_rms_steep``, the two-step law's rms F error on the
flows at 28 deg and above (where the brackets end), with the gentler flows' in the note, and
the same for Weinhart et al.'s curve with beta and gamma refitted on these flows.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry

REFERENCE = "Weinhart et al. 2012, Granular Matter 14:531 (lambda = 1; arXiv:1108.5033)"


def entries(c: Campaign) -> dict[str, Entry]:
    """Every fitted base's two-step law (module docstring)."""
    return per_base(c, base_entries)


def per_base(c: Campaign, make: Callable[[Campaign, dict[str, Any], str, str],
                                         dict[str, Entry]]) -> dict[str, Entry]:
    """``make(c, law, prefix, file)`` for every base whose law file is fitted
    (``experiments.BASES``: its entry prefix and its file under validation/data/friction)."""
    from granular_cg.validation.experiments import BASES

    out = {}
    for b in BASES.values():
        path = c.data / "friction" / b.law
        if path.is_file():
            out.update(make(c, json.loads(path.read_text()), b.friction, b.law))
    return out


def base_entries(c: Campaign, law: dict[str, Any], prefix: str, name: str
                 ) -> dict[str, Entry]:
    """One base's two-step law against its joint one and Weinhart et al.'s."""
    from granular_cg.closures import friction_sequential as S
    from granular_cg.validation.experiments import FRICTION_UNITS, WEINHART_2012
    from granular_cg.validation.friction_checks import law_points, split_by_angle

    flow, hstop = law_points(law)
    if len(hstop) < 4 or len(flow) < 3:
        return {}
    d = float(law.get("d", 1.0))
    curve = S.fit_hstop_curve(hstop, d=d)
    rule = S.fit_flow_rule(flow, curve.values, d=d)
    src = (f"validation/data/friction/{name}: {len(hstop)} brackets, then {len(flow)} steady "
           f"flows on their curve")
    out = {}
    for step, key in [(curve, k) for k in S.CURVE] + [(rule, k) for k in S.RULE]:
        joint = law[key], (law.get("uncertainty") or {}).get(key, math.nan)
        out[f"{prefix}_sequential_{key}"] = Entry(
            f"{key} of the friction law fitted in two steps (Eq. 2.6 on the brackets, then "
            "Eq. 2.5 on the flows)", None, step.values[key], step.uncertainty(key),
            FRICTION_UNITS[key], c.tc,
            f"{src}; the joint fit's {joint[0]:.4g} +- {joint[1]:.2g}"
            + (f"; rms ln h_stop {math.sqrt(np.mean(curve.residuals**2)):.3g}"
               if step is curve else "; its uncertainty holds the curve fixed"),
            f"{WEINHART_2012[key]:g}: {REFERENCE}")
    sigma = math.sqrt(max(S.held_angle_delta_chi2(hstop, curve, "delta2",
                                                  WEINHART_2012["delta2"], d=d), 0.0))
    out[f"{prefix}_sequential_weinhart_delta2_sigma"] = Entry(
        "standard errors between Weinhart et al.'s delta2 and the brackets' own fit (Eq. 2.6 "
        "alone; delta1 and A refitted with it held)", None, sigma, None, "1", c.tc,
        f"{src.split(', then')[0]}; the brackets alone give delta2 "
        f"{curve.values['delta2']:.2f} +- {curve.uncertainty('delta2'):.2g}")
    theirs = S.fit_flow_rule(flow, {k: WEINHART_2012[k] for k in S.CURVE}, d=d)
    out[f"{prefix}_sequential_F_rms_steep"] = Entry(
        "rms F error of the two-step law on the flows at 28 deg and above", None,
        _rms(flow, rule.residuals, steep=True), None, "1", c.tc,
        f"{src}; {split_by_angle(flow, rule.residuals)}; Weinhart et al.'s curve with beta "
        f"{theirs.values['beta']:.3f} and gamma {theirs.values['gamma']:.3f} refitted on "
        f"these flows: {split_by_angle(flow, theirs.residuals)}; the joint fit's F residual scale "
        f"{_joint_scale(law):.3g}")
    return out


def _rms(flow: list[Any], r: np.ndarray, steep: bool) -> float:
    from granular_cg.validation.friction_checks import STEEP

    sel = np.array([(p.theta_deg >= STEEP) == steep for p in flow])
    return float(np.sqrt(np.mean(r[sel] ** 2))) if sel.any() else math.nan


def _joint_scale(law: dict[str, Any]) -> float:
    scales = law.get("residual_scales") or {}
    return float((scales.get("F") or {}).get("scale", math.nan))
