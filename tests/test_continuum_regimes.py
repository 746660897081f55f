"""The regime diagram (Fig. 2.6): inviscid curves against an independent derivation from the
jump conditions (Eq. 2.27), frictional curves against the steady solver."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from granular_cg.continuum.channel import Channel
from granular_cg.continuum.friction import FrictionLaw
from granular_cg.continuum.regimes import bc_shock_inviscid, classify, regime_dataset
from granular_cg.continuum.shallow_steady import (
    ShallowModel,
    nozzle_relation,
    steady_solution,
)

LAW = FrictionLaw(20.8, 32.8, 3.07, 0.63, 0.0, 1.0)
GEOM = {"W0": 20.0, "x_m": 120.0, "x_c": 220.0, "R": 1.0}


@pytest.mark.parametrize("F0", [1.1, 1.5, 2.0, 3.0, 4.0])
def test_inviscid_shock_curve_solves_the_jump_conditions(F0):
    # Eq. 2.27 with S = 0 and Fu = F0: (F0)^2 = H(1+H)/2 and
    # F0^2/2 = (3/2) H^2 (F0/B1)^(2/3) - H^3, solved here by root finding
    H = brentq(lambda H: 0.5 * H * (1 + H) - F0 ** 2, 1.0, 100.0, xtol=1e-15)
    B = brentq(lambda B: 1.5 * H ** 2 * (F0 / B) ** (2 / 3) - H ** 3 - 0.5 * F0 ** 2,
               1e-6, 1.0, xtol=1e-15)
    assert float(bc_shock_inviscid(F0)) == pytest.approx(B, rel=1e-10)


def test_inviscid_curves_and_regime_codes():
    F = np.array([0.5, 0.99, 1.5, 3.0])
    ds = regime_dataset(F, np.linspace(0.01, 1, 100), None, GEOM)
    assert np.allclose(ds["bc_critical_inviscid"], nozzle_relation(F), rtol=1e-14)
    assert ds["bc_critical"].attrs["model"] == "inviscid"
    assert np.isnan(ds["bc_shock_inviscid"].sel(froude=0.5))
    code = ds["regime"]
    at = lambda F, B: int(code.sel(froude=F, bc=B, method="nearest"))  # noqa: E731
    assert at(3.0, 1.0) == 1     # supercritical smooth
    assert at(0.5, 1.0) == 2     # subcritical smooth
    assert at(0.5, 0.1) == 3     # choked: upstream shocks
    assert at(3.0, 0.1) == 3
    assert at(3.0, 0.55) == 4    # between the two curves
    assert "equation" in ds["bc_shock_inviscid"].attrs


def test_classify_respects_the_curves():
    F = np.array([2.0])
    B = np.array([0.2, 0.6, 0.9])
    assert classify(F, B, np.array([0.5]), np.array([0.7])).tolist() == [[3, 4, 1]]
    # with friction the shock curve may fall below the critical one: between them the smooth
    # flow chokes but a steady shock stands in the contraction (iv), as the steady and the
    # unsteady solvers find (F0 = 1.57, Weinhart-type law: shock Bc 0.720, critical 0.810,
    # a stationary shock at Bc = 0.76); below the shock curve shocks run upstream (iii)
    assert classify(F, B, np.array([0.7]), np.array([0.5])).tolist() == [[3, 5, 1]]
    assert classify(np.array([1.57]), np.array([0.70, 0.76, 0.85]), np.array([0.810]),
                    np.array([0.720])).tolist() == [[3, 5, 1]]
    assert classify(np.array([0.5]), B, np.array([0.7]), np.array([np.nan])).tolist() == \
        [[3, 3, 2]]


def test_frictional_curves_match_the_steady_solver():
    model = ShallowModel(26.0, LAW)
    F = np.array([0.5, 2.0, 3.0])
    ds = regime_dataset(F, np.linspace(0.01, 1, 50), model, GEOM, n=300, iterations=24)
    crit = ds["bc_critical_frictional"].values
    shock = ds["bc_shock_frictional"].values
    assert ds["bc_critical"].attrs["model"] == "frictional"
    assert np.isnan(shock[0]) and np.all(np.isfinite(shock[1:]))
    for F0, bcf in zip(F[1:], crit[1:], strict=True):
        h0 = float(model.normal_depth(F0))
        geo = (GEOM["W0"], GEOM["x_m"], GEOM["x_c"])
        above = steady_solution(F0, h0, Channel(*geo, bcf + 0.02, GEOM["R"]), model, nx=51,
                                n=1500)
        below = steady_solution(F0, h0, Channel(*geo, bcf - 0.02, GEOM["R"]), model, nx=51,
                                n=1500)
        assert above.regime.startswith("supercritical smooth")
        assert not below.regime.startswith("supercritical smooth")
    # friction relaxes the supercritical flow towards normal flow: less choking than inviscid
    assert np.all(crit[1:] < ds["bc_critical_inviscid"].values[1:])
    # at Bc on the shock curve the steady shock stands at the contraction entrance
    F0, bcs = 2.0, float(shock[1])
    if bcs < crit[1]:
        sol = steady_solution(F0, float(model.normal_depth(F0)),
                              Channel(GEOM["W0"], GEOM["x_m"], GEOM["x_c"], bcs, GEOM["R"]),
                              model, nx=2001, n=2000)
        assert sol.shock_x == pytest.approx(GEOM["x_m"], abs=2.0)
