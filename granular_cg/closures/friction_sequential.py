"""Pouliquen's two-step fit of the friction law (thesis Eq. 2.5-2.6): h_stop first, then F.

Pouliquen (1999) and Weinhart et al. (2012, Granular Matter 14:531) measure the arrest curve
and fit Eq. 2.6 to it alone, h_stop(theta) = A d (tan delta2 - tan theta)/(tan theta - tan
delta1); the flow rule F = beta h/h_stop(theta) - gamma (Eq. 2.5) is then a straight line
in h/h_stop through the flows, h_stop held. ``fit-closure friction`` fits all five at once
(:mod:`granular_cg.closures.friction_fit`), so that the flows' F also bear on the angles;
this module is the other procedure, to tell how much of a law's delta2 each one's data fix.

Step 1 (:func:`fit_hstop_curve`): nonlinear least squares of ``ln(h_stop_model/h_stop)``
over (delta1, delta2, A), bounds delta1 < every bracket's angle < delta2, A > 0 (the joint
fit's start points and solver). Step 2 (:func:`fit_flow_rule`): linear least squares of F
on h/h_stop(theta). Each step's covariance is ``s^2 (J^T J)^-1`` with its own residual
variance; step 2's is conditional on step 1's curve (its uncertainty is not carried on).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from granular_cg.closures.friction_fit import (
    FlowPoint,
    HStopPoint,
    _best_fit,
    _start_points,
    h_stop_model,
)
from granular_cg.closures.leastsq import covariance
from granular_cg.errors import InputError

#: the parameters of each step, in the order of its covariance
CURVE, RULE = ("delta1", "delta2", "A"), ("beta", "gamma")


@dataclass
class StepFit:
    """One step's parameters (in the order of its ``names``), covariance and residuals."""

    names: tuple[str, ...]
    values: dict[str, float]
    covariance: np.ndarray
    residuals: np.ndarray

    def uncertainty(self, name: str) -> float:
        """One standard error of a fitted parameter (0 for a held one)."""
        if name not in self.names:
            return 0.0
        k = self.names.index(name)
        return float(np.sqrt(self.covariance[k, k]))

    @property
    def ssr(self) -> float:
        """The sum of squared residuals."""
        return float(self.residuals @ self.residuals)


def fit_hstop_curve(hstop: list[HStopPoint], *, d: float = 1.0,
                    fixed: dict[str, float] | None = None) -> StepFit:
    """Eq. 2.6 on the arrest points alone; ``fixed`` holds some of (delta1, delta2, A)."""
    fixed = dict(fixed or {})
    free = tuple(k for k in CURVE if k not in fixed)
    if len(hstop) <= len(free):
        raise InputError(f"{len(hstop)} h_stop points cannot fit {list(free)} with a "
                         "residual left: add arrest brackets")
    th = np.array([p.theta_deg for p in hstop], float)
    h = np.array([p.h_stop for p in hstop], float)
    lo, hi = float(th.min()), float(th.max())
    if fixed.get("delta1", 0.0) >= lo or fixed.get("delta2", 90.0) <= hi:
        raise InputError(f"held angles must satisfy delta1 < {lo:g} < {hi:g} < delta2")
    bounds = {"delta1": (0.01, lo - 1e-6), "delta2": (hi + 1e-6, 89.99), "A": (1e-9, np.inf)}
    lb = np.array([bounds[k][0] for k in free])
    ub = np.array([bounds[k][1] for k in free])

    def residuals(x: np.ndarray) -> np.ndarray:
        p = {**fixed, **dict(zip(free, map(float, x), strict=True))}
        return np.log(np.abs(h_stop_model(th, p["delta1"], p["delta2"], p["A"], d)) / h)

    best = _best_fit(residuals, _start_points(free, lo, hi, lb, ub), lb, ub)
    values = {**fixed, **dict(zip(free, map(float, best.x), strict=True))}
    return StepFit(free, values, covariance(best.jac, best.fun), np.asarray(best.fun))


def fit_flow_rule(flow: list[FlowPoint], curve: dict[str, float], *, d: float = 1.0
                  ) -> StepFit:
    """Eq. 2.5 on the flows with h_stop(theta) of ``curve`` held: F = beta x - gamma,
    x = h/h_stop(theta)."""
    if len(flow) < 3:
        raise InputError(f"{len(flow)} flows cannot fit beta and gamma with a residual left")
    x = np.array([p.h / float(h_stop_model(np.array([p.theta_deg]), curve["delta1"],
                                           curve["delta2"], curve["A"], d)[0])
                  for p in flow])
    F = np.array([p.F for p in flow], float)
    jac = np.column_stack([x, -np.ones_like(x)])
    (beta, gamma), *_ = np.linalg.lstsq(jac, F, rcond=None)
    r = jac @ np.array([beta, gamma]) - F
    return StepFit(RULE, {"beta": float(beta), "gamma": float(gamma)}, covariance(jac, r), r)


def held_angle_delta_chi2(hstop: list[HStopPoint], free_fit: StepFit, name: str,
                          value: float, *, d: float = 1.0) -> float:
    """How much worse the arrest curve fits with one angle held at ``value``: the rise of
    its sum of squared residuals over the free fit's residual variance (a chi^2 with one
    degree of freedom: its square root counts standard errors)."""
    held = fit_hstop_curve(hstop, d=d, fixed={name: value})
    s2 = free_fit.ssr / (len(hstop) - len(free_fit.names))
    if s2 <= 1e-24:  # an exact fit: no scale; held at its own value or not
        return 0.0 if held.ssr <= 1e-20 else math.inf
    return (held.ssr - free_fit.ssr) / s2
