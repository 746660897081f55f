"""h_stop(theta) by Weinhart et al.'s protocol beside the arrest scans (friction campaign XII).

The arrest scans here lower theta step by step under one flowing layer (``run-chute
--theta-schedule``). Weinhart et al. (2012; MercuryDPM ``Drivers/Papers/FlowRulePaper/
hstop_StudyHeightHmaxAngle.cpp``) start a layer at each angle and run it to t = 500; the
largest angle at which it comes to rest brackets its arrest. Campaign XII runs that
protocol on the scans' layers, in their box, with granflow's start (a layer dropped onto the
base from random positions at rest; theirs is packed up from the base), and brackets each
layer with ``analyze arrest`` on its runs (validation/data/arrest_fixed/fixed_H<H>.json).

Entries (:func:`entries`): each layer's bracket angle minus its scan's
(``friction_fixed_H<H>_minus_scan_deg``, uncertainty the two half-widths in quadrature); the
mean shift; the rms ln h_stop error of Weinhart et al.'s curve and of the fitted law on the
fixed-angle brackets (``friction_fixed_by_{weinhart,fitted}_law_ln_hstop_rms``); and Eq. 2.6
fitted to them alone (``friction_fixed_curve_delta2``, Pouliquen's first step).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry

#: a set of fixed-angle runs and the scan of the same layer: fixed_H2 -> hstop_H2
SET_PREFIX, SCAN_PREFIX = "fixed_H", "hstop_H"


def brackets(c: Campaign) -> list[tuple[str, dict[str, Any], dict[str, Any] | None]]:
    """(H, the set's bracket, the scan's bracket or None) for every fixed-angle set."""
    out = []
    for path in sorted((c.data / "arrest_fixed").glob(f"{SET_PREFIX}*.json")):
        H = path.stem[len(SET_PREFIX):]
        scan = c.data / "arrest" / f"{SCAN_PREFIX}{H}.json"
        out.append((H, _bracket(path), _bracket(scan) if scan.is_file() else None))
    return sorted(out, key=lambda row: float(row[0]))


def _bracket(path: Path) -> dict[str, Any]:
    return {**json.loads(path.read_text())["bracket"], "source": str(path)}


def entries(c: Campaign) -> dict[str, Entry]:
    """The fixed-angle brackets against the scans, Weinhart et al.'s curve and the law."""
    rows = brackets(c)
    if not rows:
        return {}
    out, shifts = {}, []
    for H, fixed, scan in rows:
        if not (fixed.get("found") and scan and scan.get("found")):
            continue
        shift = fixed["theta_deg"] - scan["theta_deg"]
        shifts.append(shift)
        out[f"friction_fixed_H{H}_minus_scan_deg"] = Entry(
            f"arrest angle of a layer of H = {H} d started at each angle (Weinhart et al.'s "
            "protocol) minus the arrest scan's", None, shift,
            math.hypot(fixed["theta_halfwidth"], scan["theta_halfwidth"]), "degree", c.tc,
            f"fixed angles: at rest at {fixed['theta_arrested']:g}, flowing at "
            f"{fixed['theta_flowing']:g} (h_stop {fixed['h_stop']:.3g} d, {fixed['source']}); "
            f"the scan: {scan['theta_arrested']:g}/{scan['theta_flowing']:g} (h_stop "
            f"{scan['h_stop']:.3g} d)")
    missing = [f"H = {H}: {f.get('reason', 'no scan')}" for H, f, s in rows
               if not (f.get("found") and s and s.get("found"))]
    if shifts:
        out["friction_fixed_minus_scan_mean_deg"] = Entry(
            "mean arrest angle of the layers started at each angle minus the arrest scans'",
            None, float(np.mean(shifts)),
            float(np.std(shifts, ddof=1) / math.sqrt(len(shifts))) if len(shifts) > 1
            else None, "degree", c.tc,
            f"{len(shifts)} layers ({', '.join(f'{s:+g}' for s in shifts)} deg); "
            f"no bracket: {'; '.join(missing) or 'none'}; uncertainty: the standard error "
            "of the mean over the layers")
    found = [f for _, f, _ in rows if f.get("found")]
    out.update(_curves(c, found))
    out.update(_with_thick_scans(c, found, max(float(H) for H, _, _ in rows)))
    return out


def _with_thick_scans(c: Campaign, found: list[dict[str, Any]], top: float
                      ) -> dict[str, Entry]:
    """Eq. 2.6 on the fixed-angle brackets with the scans of the thicker layers (the
    protocols' shift falls with H), as Weinhart et al.'s curve spans thin and thick layers;
    and Eq. 2.5 through the law's steady flows on that curve (Pouliquen's second step)."""
    from granular_cg.closures import friction_sequential as S
    from granular_cg.closures.friction_fit import HStopPoint
    from granular_cg.validation.experiments import FRICTION_UNITS, WEINHART_2012
    from granular_cg.validation.friction_checks import law_file, law_points, split_by_angle

    thick = []
    for path in sorted((c.data / "arrest").glob(f"{SCAN_PREFIX}*.json")):
        H = path.stem[len(SCAN_PREFIX):]
        b = _bracket(path)
        if H.replace(".", "", 1).isdigit() and float(H) > top and b.get("found"):
            thick.append(HStopPoint(b["theta_deg"], b["h_stop"], str(path)))
    pts = [HStopPoint(b["theta_deg"], b["h_stop"], b["source"]) for b in found] + thick
    if not thick or len(pts) <= len(S.CURVE):
        return {}
    curve = S.fit_hstop_curve(pts)
    sigma = math.sqrt(max(S.held_angle_delta_chi2(pts, curve, "delta2",
                                                  WEINHART_2012["delta2"]), 0.0))
    what = (f"{len(found)} fixed-angle brackets (H <= {top:g}) and {len(thick)} scans of "
            f"thicker layers; rms ln h_stop {math.sqrt(np.mean(curve.residuals ** 2)):.3g}")
    law = law_file(c)
    if law is not None:
        flow, _ = law_points(law)
        if len(flow) >= 3:
            rule = S.fit_flow_rule(flow, curve.values)
            what += (f"; the law's {len(flow)} steady flows on this curve: beta "
                     f"{rule.values['beta']:.3f}, gamma {rule.values['gamma']:.3f}, "
                     f"{split_by_angle(flow, rule.residuals)}")
    out = {}
    for key in S.CURVE:
        note = what + (f"; Weinhart et al.'s delta2 is {sigma:.2f} standard errors from it"
                       if key == "delta2" else "")
        out[f"friction_fixed_thick_curve_{key}"] = Entry(
            f"{key} of Eq. 2.6 on the brackets of Weinhart et al.'s protocol with the thick "
            "layers' scans", None, curve.values[key], curve.uncertainty(key),
            FRICTION_UNITS[key], c.tc, note,
            f"{WEINHART_2012[key]:g}: Weinhart et al. 2012 (arXiv:1108.5033)")
    return out


def _curves(c: Campaign, found: list[dict[str, Any]]) -> dict[str, Entry]:
    """Weinhart et al.'s curve and the fitted law on the fixed-angle brackets, and Eq. 2.6
    fitted to them alone."""
    from granular_cg.closures import friction_sequential as S
    from granular_cg.closures.friction_fit import HStopPoint
    from granular_cg.validation.experiments import WEINHART_2012
    from granular_cg.validation.friction_checks import law_file, ln_hstop_errors

    if len(found) < 2:
        return {}
    pts = [HStopPoint(b["theta_deg"], b["h_stop"], b["source"]) for b in found]
    laws = {"weinhart": ("Weinhart et al.'s h_stop(theta)", WEINHART_2012)}
    law = law_file(c)
    if law is not None:
        laws["fitted"] = ("the fitted law's h_stop(theta) (law.json)", law)
    out = {}
    for key, (label, q) in laws.items():
        r = ln_hstop_errors(q, pts, q)
        out[f"friction_fixed_by_{key}_law_ln_hstop_rms"] = Entry(
            f"rms ln h_stop error of {label} on the fixed-angle brackets", None,
            float(np.sqrt(np.mean(np.square(r)))), None, "1", c.tc,
            f"{len(pts)} brackets; mean {np.mean(r):+.3f} (positive: the curve above them)")
    if len(pts) > len(S.CURVE):
        curve = S.fit_hstop_curve(pts)
        out["friction_fixed_curve_delta2"] = Entry(
            "delta2 of Eq. 2.6 fitted to the fixed-angle brackets alone", None,
            curve.values["delta2"], curve.uncertainty("delta2"), "degree", c.tc,
            f"{len(pts)} brackets; delta1 {curve.values['delta1']:.2f} +- "
            f"{curve.uncertainty('delta1'):.2g}, A {curve.values['A']:.3g} +- "
            f"{curve.uncertainty('A'):.2g}; rms ln h_stop "
            f"{math.sqrt(np.mean(curve.residuals ** 2)):.3g}",
            f"{WEINHART_2012['delta2']:g}: Weinhart et al. 2012 (arXiv:1108.5033)")
    return out
