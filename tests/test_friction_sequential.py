"""Pouliquen's two-step fit of the friction law (closures/friction_sequential.py) and the
validation entries made with it (validation/friction_sequential.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granular_cg.closures import friction_sequential as S
from granular_cg.closures.friction_fit import FlowPoint, HStopPoint, h_stop_model
from granular_cg.validation.experiments import WEINHART_2012

CURVE = {k: WEINHART_2012[k] for k in S.CURVE}


def _brackets(curve: dict[str, float], thetas: np.ndarray, noise: float = 0.0,
              seed: int = 1) -> list[HStopPoint]:
    rng = np.random.default_rng(seed)
    h = h_stop_model(thetas, curve["delta1"], curve["delta2"], curve["A"])
    return [HStopPoint(float(t), float(x * math.exp(noise * rng.standard_normal())))
            for t, x in zip(thetas, h, strict=True)]


def _flows(curve: dict[str, float], beta: float, gamma: float) -> list[FlowPoint]:
    out = []
    for theta in (21.0, 23.0, 25.0, 27.0, 29.0):
        for h in (6.0, 10.0, 16.0):
            hs = float(h_stop_model(np.array([theta]), **curve)[0])
            out.append(FlowPoint(theta, h, beta * h / hs - gamma))
    return out


def test_exact_brackets_and_flows_give_back_their_law():
    """Brackets on Weinhart et al.'s curve give its delta1, delta2 and A; flows on its flow
    rule give its beta and gamma, each step with nothing left over."""
    curve = S.fit_hstop_curve(_brackets(CURVE, np.linspace(20.0, 30.0, 11)))
    for k in S.CURVE:
        assert curve.values[k] == pytest.approx(CURVE[k], rel=1e-6)
    rule = S.fit_flow_rule(_flows(CURVE, 0.191, 0.045), curve.values)
    assert rule.values["beta"] == pytest.approx(0.191, rel=1e-6)
    assert rule.values["gamma"] == pytest.approx(0.045, rel=1e-5)
    assert np.max(np.abs(rule.residuals)) < 1e-6


def test_the_curve_s_uncertainty_is_its_scatter_over_realisations():
    """With ln h_stop scattered by 0.1 over 12 brackets at 20-29 deg, the reported standard
    error of delta2 is the standard deviation of delta2 over 80 realisations (within 30 %),
    and holding delta2 two standard errors off its fit raises chi^2 by about 4."""
    thetas = np.linspace(20.0, 29.0, 12)
    fits = [S.fit_hstop_curve(_brackets(CURVE, thetas, 0.1, seed)) for seed in range(80)]
    d2 = np.array([f.values["delta2"] for f in fits])
    reported = np.median([f.uncertainty("delta2") for f in fits])
    assert reported == pytest.approx(float(np.std(d2)), rel=0.3)
    one = fits[0]
    pts = _brackets(CURVE, thetas, 0.1, 0)
    assert S.held_angle_delta_chi2(pts, one, "delta2", one.values["delta2"]) == \
        pytest.approx(0.0, abs=1e-6)
    off = one.values["delta2"] + 2 * one.uncertainty("delta2")
    assert S.held_angle_delta_chi2(pts, one, "delta2", off) == pytest.approx(4.0, rel=0.35)


def test_too_few_points_and_impossible_held_angles_are_refused():
    from granular_cg.errors import InputError

    with pytest.raises(InputError, match="cannot fit"):
        S.fit_hstop_curve(_brackets(CURVE, np.array([21.0, 24.0, 27.0])))
    with pytest.raises(InputError, match="held angles"):
        S.fit_hstop_curve(_brackets(CURVE, np.linspace(20, 29, 6)), fixed={"delta2": 28.0})
    with pytest.raises(InputError, match="beta and gamma"):
        S.fit_flow_rule(_flows(CURVE, 0.19, 0.05)[:2], CURVE)


def _law(curve: dict[str, float], thetas: np.ndarray) -> dict:
    """A law file's points: brackets on ``curve`` (ln scatter 0.1) and exact flows."""
    pts = [{"kind": "h_stop", "theta_deg": p.theta_deg, "h_stop": p.h_stop}
           for p in _brackets(curve, thetas, 0.1, 3)]
    pts += [{"kind": "flowing", "theta_deg": p.theta_deg, "h": p.h, "F": p.F}
            for p in _flows(curve, 0.2, 0.1)]
    return {"points": pts, "d": 1.0, **curve, "beta": 0.2, "gamma": 0.1,
            "uncertainty": {k: 0.1 for k in ("delta1", "delta2", "A", "beta", "gamma")},
            "residual_scales": {"F": {"scale": 0.03}}}


def test_the_entries_say_how_far_the_brackets_put_weinhart_et_al_s_delta2(tmp_path):
    """Brackets on Weinhart et al.'s own curve put their delta2 within about a standard
    error; brackets on a curve with delta2 = 40 deg, reaching 31 deg, many standard errors
    off. The two-step law's steep-flow error is nil on exact flows."""
    from test_friction_bases import _campaign

    from granular_cg.validation.friction_sequential import base_entries

    c = _campaign(tmp_path, {})
    thetas = np.linspace(20.0, 31.0, 14)
    near = base_entries(c, _law(CURVE, thetas), "friction", "law.json")
    far = base_entries(c, _law({"delta1": 19.0, "delta2": 40.0, "A": 1.0}, thetas),
                       "friction", "law.json")
    assert near["friction_sequential_weinhart_delta2_sigma"].value < 2.0
    assert far["friction_sequential_weinhart_delta2_sigma"].value > 4.0
    d2 = far["friction_sequential_delta2"]
    assert abs(d2.value - 40.0) < 2 * d2.uncertainty < 10.0
    assert near["friction_sequential_F_rms_steep"].value < 0.05
    assert "refitted on these flows" in near["friction_sequential_F_rms_steep"].note


def test_drifting_flows_are_bounds_that_a_law_can_contradict(tmp_path):
    """A flow accelerating through an F above the law's steady F, or decelerating through
    one below it, contradicts the law; one drifting the law's way, one above delta2 or one
    whose drift is within its error or the rule's limit does not. The steepest steady flow
    and the runs beyond it are counted."""
    from test_friction_bases import _campaign

    from granular_cg.closures.friction_fit import froude_model
    from granular_cg.validation.friction_onset import base_entries, contradicted, drifting

    law = _law(CURVE, np.linspace(20.0, 30.0, 12))
    q = {k: law[k] for k in ("delta1", "delta2", "A", "beta", "gamma")}

    def F(theta: float, h: float) -> float:
        return float(froude_model(np.array([theta]), np.array([h]), **q)[0])

    def run(name, theta, h, F_obs, drift, err=0.01):
        return {"source": f"steady/{name}.nc", "theta_deg": theta, "h": h, "F": F_obs,
                "ke_drift": drift, "ke_drift_error": err}

    law["ke_drift_limit"] = 0.05
    law["not_steady"] = [
        run("fast", 31.0, 5.0, F(31.0, 5.0) + 0.5, 0.3),     # accelerating past the law
        run("slowing", 28.0, 6.0, F(28.0, 6.0) - 0.2, -0.3),  # decelerating below it
        run("on_its_way", 31.0, 5.0, F(31.0, 5.0) - 0.5, 0.3),
        run("beyond", 33.0, 3.0, 3.0, 0.5),                  # above delta2: no steady state
        run("noisy", 31.0, 5.0, F(31.0, 5.0) + 0.5, 0.3, err=0.2),
        run("small", 31.0, 5.0, F(31.0, 5.0) + 0.5, 0.04)]
    moving = drifting(law)
    assert [p["source"] for p, _ in moving] == [f"steady/{n}.nc" for n in
                                                ("fast", "slowing", "on_its_way", "beyond")]
    assert [s.split(" ")[0] for s in contradicted(q, moving)] == ["fast", "slowing"]
    e = base_entries(_campaign(tmp_path, {}), law, "friction", "law.json")
    assert e["friction_unsteady_contradicted"].value == 2
    assert "2 of 4 (3 accelerating, 1 decelerating)" in e["friction_unsteady_contradicted"].note
    assert "delta2 held" in e["friction_unsteady_contradicted"].note
    steep = e["friction_steepest_steady_deg"]
    assert steep.value == 29.0 and "5 runs at steeper angles (31, 33 deg)" in steep.note
