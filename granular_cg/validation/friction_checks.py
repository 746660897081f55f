"""Checks of the fitted friction law (Eq. 2.5-2.7) on data it was not fitted to.

Three checks, each against validation/data/friction/law.json (``granflow fit-closure
friction`` on the monodisperse sweep), and the held-out flows' mean velocity from mu(I)
(validation/data/rheology/rheology.json) beside the first:

- **held-out DEM flows**: the ``check_*`` runs of workflows/thesis (``friction_check: true``),
  steady flows at (theta, H) that no fit reads. Their measured F (depth averages of their
  steady profile, as the fit measures its own flows) against the law's F(theta, h) at their
  h. The uncertainty of the gap is the law's prediction error (its covariance pushed through
  Eq. 2.5) and one flow's scatter about the law (the fit's F residual scale) in quadrature.
- **leave-one-out**: each flow of the fit left out in turn, the law refitted without it
  (same weighting), and its F predicted; the rms of these errors against the fit's own
  residual scale says whether the law predicts as well as it fits.
- **delta2 from the local rheology**: in the depth-averaged law that mu(I) implies, a
  layer's friction tends to mu_2 as h/h_stop -> 0, and the field identifies mu_2 = tan delta2
  and mu_s = tan delta1 (Jop, Forterre & Pouliquen 2006 set their mu_s and mu_2 to the angles
  of Pouliquen's 1999 h_stop curve, 20.9 and 32.76 deg). The
  rheology fit (validation/data/rheology/rheology.json) reads per-height points, not depth
  averages or arrest scans: a second route to the angle the h_stop data barely reach.

Beside them, how well the data fix the law's angles: the profile-likelihood intervals that
``fit-closure friction --profile`` stored, and the chi^2 excess of the law refitted with
Weinhart et al.'s delta2 held (how strongly these data exclude it).

Each other base's law (``experiments.BASES``: the disordered monolayer) gets the
fit's own checks (leave-one-out, noise, profiles), and the laws are crossed: Weinhart et al.'s
published law and the other base's fitted law are each put to a law's data, as the rms of
their F errors on its flows and of their ln h_stop errors on its brackets, beside the fit's
own (which base a law belongs to).

No thesis value exists for any of them (the thesis uses Weinhart et al.'s law): each entry's
note says whether the gap is within two uncertainties.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from granular_cg.validation.campaign import Campaign
from granular_cg.validation.results import Entry, verdict

#: the held-out flows of the friction law (workflows/thesis ``friction_check: true``)
CHECK_PREFIX = "check_"
PARAMETERS = ("delta1", "delta2", "A", "beta", "gamma")
JOP_2006 = "Jop, Forterre & Pouliquen 2006, Nature 441:727"


def entries(c: Campaign) -> dict[str, Entry]:
    """Every check whose data are there: all of them for the thesis's base; the fit's own
    checks (leave-one-out, noise, profiles) for each other base's law."""
    from granular_cg.validation.experiments import BASES

    out: dict[str, Entry] = {}
    for base, b in BASES.items():
        law = law_file(c, b.law)
        if law is None:
            continue
        out.update(held_out(c, law, b.friction, b.checks, b.law))
        if base == "rough":
            out.update(rheology_held_out(c))
            out.update(rheology_across_bases(c))
            out.update(delta_from_rheology(c, law))
        out.update(leave_one_out(c, law, b.friction))
        out.update(flow_noise(c, law, b.friction))
        out.update(profiles(c, law, b.friction, b.law))
        out.update(other_laws(c, law, b.friction, b.law))
    return out


def other_laws(c: Campaign, law: dict[str, Any], prefix: str, name: str
               ) -> dict[str, Entry]:
    """Weinhart et al.'s law and each other base's fitted law on this law's data: the rms
    F error on its flows and ln h_stop error on its brackets, beside the fit's own."""
    from granular_cg.validation.experiments import BASES, WEINHART_2012

    others = {"weinhart": (dict(WEINHART_2012), "Weinhart et al.'s published law "
                           "(Granular Matter 14:531, their base)")}
    for base, b in BASES.items():
        fitted = law_file(c, b.law)
        if b.friction != prefix and fitted is not None:
            others[base] = ({k: float(fitted[k]) for k in PARAMETERS},
                            f"the law fitted on {b.label} ({b.law})")
    own = {k: float(law[k]) for k in PARAMETERS}
    flow, hstop = law_points(law)
    out = {}
    for key, (q, label) in others.items():
        for kind, errors in (("F", F_errors), ("ln_hstop", ln_hstop_errors)):
            points = flow if kind == "F" else hstop
            if len(points) < 3:
                continue
            theirs, mine = rms_worst(errors(q, points, law))[0], \
                rms_worst(errors(own, points, law))[0]
            what = "F on its steady flows" if kind == "F" else "ln h_stop on its h_stop points"
            out[f"{prefix}_by_{key}_law_{kind}_rms"] = Entry(
                f"rms error of {label} in {what} (validation/data/friction/{name})", None,
                theirs, None, "1", c.tc,
                f"{len(points)} points; the fitted law's own rms is {mine:.3g} (this one's "
                f"is {theirs / mine if mine > 0 else math.inf:.3g} times that)"
                + (_by_angle(q, flow, law) if kind == "F" else ""))
    return out


#: the angle that splits a law's flows into the gentle and the steep ones: above it the
#: thin layers' h_stop of Eq. 2.6 is an extrapolation towards delta2 (the brackets end here)
STEEP = 28.0


def _by_angle(q: dict[str, float], flow: list[Any], law: dict[str, Any]) -> str:
    """The rms F error of another law on the flows below and from ``STEEP`` degrees, and
    its mean (signed: the law minus the flows)."""
    split = split_by_angle(flow, F_errors(q, flow, law))
    return "; " + split if split else ""


def split_by_angle(flow: list[Any], errors: Any) -> str:
    """The rms and mean of F errors (a law minus the flows, one per flow) below and from
    ``STEEP`` degrees."""
    e = np.asarray(errors, dtype=float)
    steep = np.array([p.theta_deg >= STEEP for p in flow], dtype=bool)
    parts = []
    for label, sel in ((f"below {STEEP:g} deg", ~steep),
                       (f"at {STEEP:g} deg and above", steep)):
        if sel.any():
            parts.append(f"{label}: rms {rms_worst(list(e[sel]))[0]:.3g}, mean "
                         f"{np.mean(e[sel]):+.3g} ({int(sel.sum())} flows)")
    return "; ".join(parts)


def F_errors(q: dict[str, float], flow: list[Any], law: dict[str, Any]) -> list[float]:
    from granular_cg.closures.friction_fit import froude_model

    d = float(law.get("d", 1.0))
    return [float(froude_model(np.array([p.theta_deg]), np.array([p.h]), **q, d=d)[0]) - p.F
            for p in flow]


def ln_hstop_errors(q: dict[str, float], hstop: list[Any], law: dict[str, Any]
                     ) -> list[float]:
    """ln of the law's h_stop over the measured one (inf where the law has no h_stop)."""
    from granular_cg.closures.friction_fit import h_stop_model

    d = float(law.get("d", 1.0))
    out = []
    for p in hstop:
        h = float(h_stop_model(np.array([p.theta_deg]), q["delta1"], q["delta2"], q["A"], d)[0])
        out.append(math.log(h / p.h_stop) if h > 0 else math.inf)
    return out


def law_file(c: Campaign, name: str = "law.json") -> dict[str, Any] | None:
    """A law file of validation/data/friction, or None before it is fitted."""
    path = c.data / "friction" / name
    return json.loads(path.read_text()) if path.is_file() else None


def predict(law: dict[str, Any], theta_deg: float, h: float) -> tuple[float, float]:
    """The law's F(theta, h) (Eq. 2.5 with Eq. 2.6) and its standard error from the fit's
    covariance (central differences of F in each free parameter)."""
    from granular_cg.closures.friction_fit import froude_model

    p = {k: float(law[k]) for k in PARAMETERS}
    d = float(law.get("d", 1.0))

    def f(q: dict[str, float]) -> float:
        return float(froude_model(np.array([theta_deg]), np.array([h]), **q, d=d)[0])

    cov = law.get("covariance") or {}
    names, rows = cov.get("parameters") or [], cov.get("matrix")
    if not names or rows is None:
        return f(p), math.nan
    grad = []
    for k in names:
        step = 1e-6 * max(abs(p[k]), 1.0)
        grad.append((f({**p, k: p[k] + step}) - f({**p, k: p[k] - step})) / (2 * step))
    g = np.array(grad)
    var = float(g @ np.asarray(rows, dtype=float) @ g)
    return f(p), math.sqrt(var) if var >= 0 else math.nan


def flow_scale(law: dict[str, Any]) -> float:
    """One steady flow's scatter of F about the law: the fit's F residual scale (groups
    weighting), else the rms of its F residuals."""
    scales = law.get("residual_scales") or {}
    if "F" in scales:
        return float(scales["F"]["scale"])
    r = [p["residual_F"] for p in law.get("points", []) if p.get("kind") == "flowing"]
    return float(np.sqrt(np.mean(np.square(r)))) if r else math.nan


def held_out_flows(c: Campaign, checks: str = CHECK_PREFIX) -> list[tuple[Any, Any]]:
    """The done held-out runs (names starting with ``checks``) and their depth averages,
    measured as ``fit-closure friction`` measures its own flows (the whole steady window of
    the profile)."""
    return [(run, avg) for run, avg, _ in _held_out_profiles(c, checks)]


def _held_out_profiles(c: Campaign, checks: str = CHECK_PREFIX) -> list[tuple[Any, Any, Any]]:
    """(run, depth averages, steady profile) of each done held-out run, read once."""
    return [(run, *steady_of(run)) for run in sorted(c.runs.values(), key=lambda r: r.name)
            if run.name.startswith(checks) and run.has("steady")]


def steady_of(run: Any) -> tuple[Any, Any]:
    """(depth averages, steady profile) of a run, measured as ``fit-closure friction``
    measures its flows (the whole steady window), read once per run."""
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.profiles import depth_averages

    if "steady" not in run.memo:
        prof = steady_profile(open_fields(str(run.path("steady"))))
        run.memo["steady"] = (depth_averages(prof), prof)
    return run.memo["steady"]


def block_F_error(run: Any) -> float:
    """The standard error of a run's F over its steady window, from the F of its block
    averages (validation/data/blocks); nan with fewer than two blocks or none. Read once
    per run."""
    from granular_cg.validation.measures import frames

    if "block_F_error" not in run.memo:
        F = ([depth_averages_F(b) for b in frames(run.open("blocks"))]
             if run.has("blocks") else [])
        run.memo["block_F_error"] = (float(np.std(F, ddof=1)) / math.sqrt(len(F))
                                     if len(F) >= 2 else math.nan)
    return run.memo["block_F_error"]


def held_out(c: Campaign, law: dict[str, Any], prefix: str = "friction",
             checks: str = CHECK_PREFIX, name: str = "law.json") -> dict[str, Entry]:
    """Each held-out DEM flow's F against the law's prediction, and their rms."""
    from granular_cg.closures.profiles import unsteady_reasons

    s_flow = flow_scale(law)
    tolerance = law.get("steady_tolerance")
    rows = []
    for run, avg in held_out_flows(c, checks):
        pred, s_pred = predict(law, avg.theta_deg, avg.h)
        rows.append((run, avg, pred, math.hypot(s_pred, s_flow), s_pred))
    out = {}
    for run, avg, pred, unc, s_pred in rows:
        gap = avg.F - pred
        ratio = avg.friction_ratio
        why = unsteady_reasons(ratio, avg.ke_drift, avg.ke_drift_error, tolerance,
                               law.get("ke_drift_limit"))
        rule = (f" (outside the fit's steadiness rule: {'; '.join(why)})" if why else "")
        ke = ("" if not math.isfinite(avg.ke_drift) else
              f"; kinetic energy drift {100 * avg.ke_drift:+.1f} % +- "
              f"{100 * avg.ke_drift_error:.1f} % over the window")
        out[f"{prefix}_check_{run.name[len(checks):]}"] = Entry(
            f"F of the held-out flow at theta = {avg.theta_deg:g}, h = {avg.h:.3g} d minus "
            "the friction law's prediction", None, gap, unc, "1", c.tc,
            f"measured F = {avg.F:.4g} (run {run.name}, steady window of its config), law "
            f"F = {pred:.4g} +- {s_pred:.2g} (Eq. 2.5-2.6 at the measured h; "
            f"validation/data/friction/{name}, which does not read this run); uncertainty: "
            f"that and one flow's scatter about the law ({s_flow:.3g}) in quadrature; "
            f"{'within' if verdict(0.0, gap, unc) == 'agrees' else 'outside'} two "
            f"uncertainties; depth-averaged friction {ratio:.4f} tan theta{ke}"
            f"{rule}, phi_h {avg.volume_fraction:.3f}")
    if rows:
        rel = [(avg.F - pred) / avg.F for _, avg, pred, _, _ in rows]
        within = sum(verdict(0.0, avg.F - pred, unc) == "agrees"
                     for _, avg, pred, unc, _ in rows)
        out[f"{prefix}_check_rms_relative"] = Entry(
            "rms relative error of the friction law's F on the held-out DEM flows", None,
            float(np.sqrt(np.mean(np.square(rel)))), None, "1", c.tc,
            f"{len(rows)} flows (runs {', '.join(r.name for r, *_ in rows)}), {within} of "
            f"them within two uncertainties of the prediction; largest error "
            f"{max(rel, key=abs):+.3f}")
    return out


def rheology_held_out(c: Campaign) -> dict[str, Entry]:
    """The mean velocity mu(I)'s Bagnold solution predicts for each held-out DEM flow (the
    rheology fit reads none of them), against the DEM's: its rms relative error."""
    held = [(run, prof) for run, _, prof in _held_out_profiles(c)]
    return _rheology_predicts(c, held, "rheology_check_rms_relative",
                              "held-out DEM flows", "flows that neither the rheology fit nor "
                              "the friction fit reads")


def rheology_across_bases(c: Campaign) -> dict[str, Entry]:
    """The rough base's mu(I) on the monolayer base's steady flows (those of its friction
    law): a local rheology is the grains', so it should carry over to another base."""
    from granular_cg.validation.experiments import BASES

    law = law_file(c, BASES["monolayer"].law)
    if law is None:
        return {}
    flows = []
    for p in law.get("points", []):
        run = c.runs.get(Path(str(p.get("source", ""))).stem)
        if p.get("kind") == "flowing" and run is not None and run.has("steady"):
            flows.append((run, steady_of(run)[1]))
    return _rheology_predicts(c, flows, "rheology_on_monolayer_rms_relative",
                              "monolayer base's steady flows", "steady flows of the monolayer "
                              "base (validation/data/friction/law_monolayer.json), which the "
                              "rough base's rheology fit does not read")


def _rheology_predicts(c: Campaign, flows: list[tuple[Any, Any]], key: str, what: str,
                       which: str) -> dict[str, Entry]:
    """The rough base's mu(I) (rheology.json) predicting ``flows``' mean velocities."""
    path = c.data / "rheology" / "rheology.json"
    if not path.is_file() or not flows:
        return {}
    from granular_cg.closures.rheology import Rheology, predict_flow

    rep = json.loads(path.read_text())
    rh = Rheology(**{k: v for k, v in rep["rheology"].items() if k != "extra"})
    d = float(rep.get("d", 1.0))
    err = np.array([predict_flow(rh, prof, d=d).error for _, prof in flows], dtype=float)
    ok = np.isfinite(err)
    if not ok.any():
        return {}
    each = ", ".join(f"{run.name} {e:+.3f}" for (run, _), e in zip(flows, err, strict=True))
    return {key: Entry(
        f"rms relative error of the mean velocity mu(I) predicts (Bagnold profile) for the "
        f"{what}", None, float(np.sqrt(np.mean(err[ok] ** 2))), None, "1", c.tc,
        f"{int(ok.sum())} {which} (validation/data/rheology/rheology.json: mu_s "
        f"{rh.mu_s:.4g}, mu_2 {rh.mu_2:.4g}, I0 {rh.I0:.3g}); each: {each}; aim 5 %")}


def leave_one_out(c: Campaign, law: dict[str, Any], prefix: str = "friction"
                  ) -> dict[str, Entry]:
    """Each of the fit's flows predicted by the law refitted without it."""
    from granular_cg.closures.friction_fit import fit_friction_law, froude_model
    from granular_cg.errors import InputError

    flow, hstop = law_points(law)
    if len(flow) < 8 or not hstop:
        return {}
    weighting = law.get("weighting", "uniform")
    errors = []
    for i, p in enumerate(flow):
        try:
            fit = fit_friction_law(flow[:i] + flow[i + 1:], hstop, d=float(law.get("d", 1.0)),
                                   fixed=law.get("fixed") or {}, weighting=weighting)
        except InputError:
            continue
        q = {k: getattr(fit.law, k) for k in PARAMETERS}
        errors.append(float(froude_model(np.array([p.theta_deg]), np.array([p.h]), **q,
                                         d=fit.law.d)[0]) - p.F)
    if not errors:
        return {}
    rms, worst = rms_worst(errors)
    return {f"{prefix}_loo_rms": Entry(
        "rms error of F predicted for each flow of the friction fit by the law refitted "
        "without it (leave-one-out)", None, rms, None, "1", c.tc,
        f"{len(errors)} flows, {weighting} weighting as the fit; the fit's own F residual "
        f"scale is {flow_scale(law):.4g} (a law that predicts as well as it fits gives about "
        f"that); largest error {errors[worst]:+.3f} at theta = {flow[worst].theta_deg:g}, "
        f"h = {flow[worst].h:.3g}")}


def rms_worst(values: list[float]) -> tuple[float, int]:
    """The rms of ``values`` and the index of the largest in magnitude."""
    return float(np.sqrt(np.mean(np.square(values)))), int(np.argmax(np.abs(values)))


def depth_averages_F(frame: Any) -> float:
    """F of one frame, measured as the friction fit measures its flows."""
    from granular_cg.closures.profiles import depth_averages

    return depth_averages(frame).F


def flow_noise(c: Campaign, law: dict[str, Any], prefix: str = "friction"
               ) -> dict[str, Entry]:
    """How much of the flows' scatter about the law is their own noise: the standard error
    of each fitted flow's F over its steady window, from the F of its block averages
    (validation/data/blocks, blocks of config blocks.length), pooled as an rms over the
    flows with two blocks or more, against the fit's F residual scale."""
    errors, names = [], []
    for p in law.get("points", []):
        run = c.runs.get(Path(str(p.get("source", ""))).stem)
        if p.get("kind") != "flowing" or run is None:
            continue
        if math.isfinite(err := block_F_error(run)):
            errors.append(err)
            names.append(run.name)
    if len(errors) < 3:
        return {}
    (rms, worst), s_flow = rms_worst(errors), flow_scale(law)
    ratio = s_flow / rms
    verdict_text = ("most of the flows' scatter about the law is the law's form (Eq. 2.5-2.6), "
                    "not their noise, so longer runs of these flows would barely narrow it"
                    if ratio > 2 else
                    "the flows' own noise is a large part of their scatter about the law")
    note = (f"{len(errors)} of the fit's flows with two blocks or more (validation/data/"
            f"blocks); largest {errors[worst]:.3g} ({names[worst]}); the fit's F residual "
            f"scale is {s_flow:.4g}, {ratio:.2g} times this (noise-free flows would leave "
            f"sqrt(s_F^2 - noise^2) = {math.sqrt(max(s_flow**2 - rms**2, 0.0)):.3g}): "
            + verdict_text)
    quantity = ("rms standard error of the fitted flows' own F (their steady windows' block "
                "averages)")
    return {f"{prefix}_flow_noise_rms": Entry(quantity, None, rms, None, "1", c.tc, note)}


def delta_from_rheology(c: Campaign, law: dict[str, Any]) -> dict[str, Entry]:
    """atan(mu_2) against delta2 and atan(mu_s) against delta1, with their gaps."""
    path = c.data / "rheology" / "rheology.json"
    if not path.is_file():
        return {}
    rh = json.loads(path.read_text())["rheology"]
    out = {}
    for mu, delta in (("mu_2", "delta2"), ("mu_s", "delta1")):
        m, sm = float(rh[mu]), float((rh.get("uncertainty") or {}).get(mu, math.nan))
        angle = math.degrees(math.atan(m))
        s_angle = math.degrees(sm / (1.0 + m * m))
        d, sd = float(law[delta]), float((law.get("uncertainty") or {}).get(delta) or math.nan)
        gap, unc = angle - d, math.hypot(s_angle, sd)
        out[f"friction_{delta}_from_rheology"] = Entry(
            f"atan({mu}) of the local rheology mu(I) minus {delta} of the friction law",
            None, gap, unc, "degree", c.tc,
            f"atan({mu}) = {angle:.3f} +- {s_angle:.3f} deg ({mu} = {m:.4f} +- {sm:.4f}, "
            f"{rh.get('n_points')} per-height points of {rh.get('n_flows')} flows, "
            f"validation/data/rheology/rheology.json) against {delta} = {d:.3f} +- {sd:.3f} "
            f"(law.json); {'within' if verdict(0.0, gap, unc) == 'agrees' else 'outside'} "
            f"two uncertainties; {mu} = tan {delta} as in {JOP_2006} (their mu_s and mu_2 are "
            "the angles of an h_stop curve)", None)
    return out


def law_points(law: dict[str, Any]) -> tuple[list[Any], list[Any]]:
    """(steady flows, h_stop points) of a law file, as its fit read them."""
    from granular_cg.closures.friction_fit import FlowPoint, HStopPoint

    pts = law.get("points") or []
    return ([FlowPoint(p["theta_deg"], p["h"], p["F"], p.get("source", ""))
             for p in pts if p.get("kind") == "flowing"],
            [HStopPoint(p["theta_deg"], p["h_stop"], p.get("source", ""))
             for p in pts if p.get("kind") == "h_stop"])


def profiles(c: Campaign, law: dict[str, Any], prefix: str = "friction",
             name: str = "law.json") -> dict[str, Entry]:
    """Each stored profile interval, and the chi^2 excess at Weinhart et al.'s delta2."""
    from granular_cg.closures.friction_fit import fit_friction_law, profile_delta_chi2
    from granular_cg.validation.experiments import FRICTION_UNITS, WEINHART_2012

    out = {}
    for key, pi in (law.get("profile") or {}).items():
        v, lo, hi = pi["value"], pi["low"], pi["high"]
        ends = [("open" if e is None else f"{e:.4g}") for e in (lo, hi)]
        wide = max((v - lo) if lo is not None else math.inf,
                   (hi - v) if hi is not None else math.inf)
        out[f"{prefix}_{key}_profile"] = Entry(
            f"{key} of the friction law, profile-likelihood interval (chi^2 within 1 of its "
            "minimum, the other parameters refitted)", None, float(v),
            float(wide) if math.isfinite(wide) else None, FRICTION_UNITS.get(key, "1"),
            c.tc, f"[{ends[0]}, {ends[1]}]" + (
                f" (-{v - lo:.3g} / +{hi - v:.3g})" if lo is not None and hi is not None else "")
            + f"; the linear standard error is {pi['linear_uncertainty']:.3g}; the entry's "
            f"uncertainty is the wider side (validation/data/friction/{name}, fit-closure "
            "friction --profile)")
    flow, hstop = law_points(law)
    if len(flow) >= 8 and hstop:
        ref = WEINHART_2012["delta2"]
        fit = fit_friction_law(flow, hstop, d=float(law.get("d", 1.0)),
                               fixed=law.get("fixed") or {},
                               weighting=law.get("weighting", "uniform"))
        if ref > max(p.theta_deg for p in [*flow, *hstop]):
            dc = profile_delta_chi2(flow, hstop, fit, "delta2", ref,
                                    d=float(law.get("d", 1.0)), fixed=law.get("fixed") or {})
            out[f"{prefix}_delta2_weinhart_delta_chi2"] = Entry(
                f"chi^2 excess of the friction law refitted with delta2 held at Weinhart et "
                f"al.'s {ref:g} deg", None, float(dc), None, "1", c.tc,
                f"the other four parameters refitted to the same {len(flow)} flows and "
                f"{len(hstop)} h_stop points with the fit's residual scales; sqrt = "
                f"{math.sqrt(max(dc, 0.0)):.3g} standard errors (1 would be one): these data "
                f"{'exclude' if dc > 4 else 'do not exclude'} it (4: two)")
    return out

