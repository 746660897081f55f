"""What the unsteady flows say of delta2: where steady flow ends, and which laws they refute.

Eq. 2.6 makes delta2 "the angle above which the material accelerates" (thesis Sec. 2.2.1):
below it every layer thicker than h_stop has a steady state at F = beta h/h_stop - gamma
(Eq. 2.5), above it none. The joint fit reads delta2 off the steady flows and the brackets
only. The flows the steadiness rule rejects are data too, as inequalities: a flow whose
kinetic energy rises significantly over its window (by more than the rule's limit and two
standard errors) is on its way to a steady state faster than its window's F, if it has one;
one whose kinetic energy falls, to a slower one (or to rest). A law contradicts such a flow
when it gives it a steady state at theta < delta2 on the wrong side of its window's F.

Entries per base (``experiments.BASES``; the points and rejected flows of its law file):

- ``<prefix>_steepest_steady_deg``: the steepest angle of the law's steady flows, with the
  number of runs at steeper angles (none steady);
- ``<prefix>_unsteady_contradicted``: how many of the significantly drifting flows the
  fitted law contradicts, with the same count for Weinhart et al.'s law and for the law
  refitted with delta2 held (the other four free, the fit's residual scales), beside that
  refit's chi^2 excess on the steady flows and brackets.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry

#: delta2 values the law is refitted at, to see how the contradictions and the steady flows'
#: chi^2 trade against each other (degrees)
HELD_DELTA2 = (31.0, 32.257, 34.0, 36.0, 40.0)


def drifting(law: dict[str, Any]) -> list[tuple[dict[str, Any], int]]:
    """(flow, +1 accelerating / -1 decelerating) for the rejected flows whose kinetic energy
    drifts beyond the rule's limit and two standard errors."""
    limit = float(law.get("ke_drift_limit") or 0.05)
    out = []
    for p in law.get("not_steady") or []:
        drift, err = p.get("ke_drift"), p.get("ke_drift_error")
        if drift is None or err is None or not math.isfinite(drift):
            continue
        if abs(drift) > limit and abs(drift) > 2 * err:
            out.append((p, 1 if drift > 0 else -1))
    return out


def contradicted(q: dict[str, float], flows: list[tuple[dict[str, Any], int]],
                 d: float = 1.0) -> list[str]:
    """The flows a law (delta1, delta2, A, beta, gamma) contradicts (module docstring)."""
    from granular_cg.closures.friction_fit import froude_model

    out = []
    for p, sign in flows:
        if p["theta_deg"] >= q["delta2"] or p["theta_deg"] <= q["delta1"]:
            continue
        F = float(froude_model(np.array([p["theta_deg"]]), np.array([p["h"]]), **q, d=d)[0])
        if sign * (p["F"] - F) > 0:
            out.append(f"{_name(p)} ({'+' if sign > 0 else '-'}, F {p['F']:.2f} against "
                       f"{F:.2f})")
    return out


def _name(p: dict[str, Any]) -> str:
    return str(p.get("source", "?")).rsplit("/", 1)[-1].removesuffix(".nc")


def entries(c: Campaign) -> dict[str, Entry]:
    """Every fitted base's entries (module docstring)."""
    from granular_cg.validation.friction_sequential import per_base

    return per_base(c, base_entries)


def base_entries(c: Campaign, law: dict[str, Any], prefix: str, name: str
                 ) -> dict[str, Entry]:
    """One base's entries."""
    from granular_cg.validation.experiments import WEINHART_2012
    from granular_cg.validation.friction_checks import law_points

    flow, hstop = law_points(law)
    if not flow:
        return {}
    d = float(law.get("d", 1.0))
    steepest = max(p.theta_deg for p in flow)
    steeper = [p for p in law.get("not_steady") or [] if p["theta_deg"] > steepest]
    angles = sorted({p["theta_deg"] for p in steeper})
    out = {f"{prefix}_steepest_steady_deg": Entry(
        "steepest inclination of a steady flow (the law's steady set)", None, steepest, None,
        "degree", c.tc,
        f"validation/data/friction/{name}: {len(flow)} steady flows; {len(steeper)} runs at "
        f"steeper angles ({', '.join(f'{a:g}' for a in angles)} deg), none steady by the "
        "rule (Eq. 2.6's delta2 is the angle above which no steady flow exists)")}
    moving = drifting(law)
    if not moving:
        return out
    q = {k: float(law[k]) for k in ("delta1", "delta2", "A", "beta", "gamma")}
    mine = contradicted(q, moving, d)
    theirs = contradicted(dict(WEINHART_2012), moving, d)
    out[f"{prefix}_unsteady_contradicted"] = Entry(
        "drifting flows (kinetic energy beyond the rule's limit and two standard errors) "
        "whose direction the fitted law contradicts", None, float(len(mine)), None, "1",
        c.tc,
        f"validation/data/friction/{name}: {len(mine)} of {len(moving)} ("
        f"{sum(s > 0 for _, s in moving)} accelerating, {sum(s < 0 for _, s in moving)} "
        f"decelerating): {'; '.join(mine) or 'none'}. Weinhart et al.'s law contradicts "
        f"{len(theirs)}. {_held(law, flow, hstop, moving, d)}")
    return out


def _held(law: dict[str, Any], flow: list[Any], hstop: list[Any],
          moving: list[tuple[dict[str, Any], int]], d: float) -> str:
    """The law refitted at each ``HELD_DELTA2``: its chi^2 excess and contradictions."""
    from granular_cg.closures.friction_fit import chi2, chi2_scales, fit_friction_law
    from granular_cg.errors import InputError

    try:
        free = fit_friction_law(flow, hstop, d=d, weighting=law.get("weighting", "groups"))
    except InputError as exc:
        return f"(refits not made: {exc})"
    sc = chi2_scales(free)
    base = chi2(free, sc)
    top = max([p.theta_deg for p in flow] + [p.theta_deg for p in hstop])
    parts = []
    for d2 in HELD_DELTA2:
        if d2 <= top:
            continue
        fit = fit_friction_law(flow, hstop, d=d, fixed={"delta2": d2}, scales=sc)
        q = {"delta1": fit.law.delta1, "delta2": d2, "A": fit.law.A, "beta": fit.law.beta,
             "gamma": fit.law.gamma}
        parts.append(f"{d2:g} deg: chi^2 +{chi2(fit, sc) - base:.3g}, delta1 "
                     f"{fit.law.delta1:.3g}, {len(contradicted(q, moving, d))} contradicted")
    return ("Refitted with delta2 held (the other four free): " + "; ".join(parts)) if parts \
        else ""
