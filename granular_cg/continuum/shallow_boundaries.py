"""Boundary states of the shallow-layer finite-volume solvers (thesis Eq. 2.1, 2.2).

The 1D and 2D schemes share them, row by row in 2D. With c = sqrt(g_n K h) the Riemann
invariants u -/+ 2c travel along u -/+ c (LeVeque 2002, Sec. 13.8; Toro 2009, Ch. 5):

- inflow at x = 0: a supercritical inflow (u0 >= c0) has both characteristics entering, so
  h0 and u0 are imposed. A subcritical one has one: the mass flux q0 = h0 u0 is held and the
  outgoing invariant u - 2c of the first cell closes the state, q0/h_b - 2 c_b = u_1 - 2 c_1
  (the depth at the inflow then follows the flow downstream: a nozzle that draws the flow
  down lowers it);
- outflow at the exit: a copy of the last cell when it is supercritical; else the incoming
  invariant u + 2c of the last cell with either the critical state F = 1 (a free overfall,
  the default) or a held depth h_exit (a downstream control such as a gate; where h_exit is
  below the critical depth the control is drowned out and the overfall is used).
"""

from __future__ import annotations

import numpy as np

NEWTON_STEPS = 60


def inflow_state(h0: float, u0: float, h1: np.ndarray, u1: np.ndarray, gk: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(h_b, u_b, held) at the inflow from the prescribed (h0, u0) and the first cell's
    (h1, u1): held is True where the flux q0 = h0 u0 is held with the outgoing invariant
    (subcritical inflow), False where h0 and u0 are both imposed."""
    h1, u1 = np.asarray(h1, dtype=float), np.asarray(u1, dtype=float)
    q0 = h0 * u0
    if u0 * u0 >= gk * h0 or q0 <= 0:
        full = np.broadcast_to(np.float64(h0), h1.shape), np.broadcast_to(np.float64(u0),
                                                                          h1.shape)
        return full[0], full[1], np.zeros(h1.shape, dtype=bool)
    r = u1 - 2.0 * np.sqrt(gk * h1)
    c = _flux_root(q0 * gk, r, np.sqrt(gk * h1))
    h_b = c * c / gk
    u_b = q0 / h_b
    held = u_b < c  # a supercritical root: both characteristics enter, impose h0 and u0
    return np.where(held, h_b, h0), np.where(held, u_b, u0), held


def _flux_root(a: float, r: np.ndarray, c: np.ndarray) -> np.ndarray:
    """The c > 0 with a/c^2 - 2c = r (a > 0) from the guess c: the left side falls
    monotonically from +inf to -inf and is convex, so the root is unique and Newton steps
    from below it (the guess halved until the left side exceeds r) rise to it monotonically."""
    c = np.array(c, dtype=float)
    while True:
        above = a / (c * c) - 2.0 * c <= r
        if not np.any(above):
            break
        c = np.where(above, 0.5 * c, c)
    for _ in range(NEWTON_STEPS):
        step = (a / (c * c) - 2.0 * c - r) / (2.0 * a / c ** 3 + 2.0)
        c = c + step
        if np.all(step <= 1e-15 * c):
            break
    return c


def outflow_state(h: np.ndarray, u: np.ndarray, gk: float, h_exit: float | None = None
                  ) -> tuple[np.ndarray, np.ndarray]:
    """Ghost state at the exit from the last cell's (h, u): a copy where it is
    supercritical; else on the invariant u + 2c the critical state (free overfall) or, with
    h_exit, the held depth where it lies above the critical depth."""
    h, u = np.asarray(h, dtype=float), np.asarray(u, dtype=float)
    c = np.sqrt(gk * h)
    invariant = u + 2.0 * c
    cs = np.maximum(invariant / 3.0, 0.0)
    hg, ug = cs * cs / gk, cs
    if h_exit is not None:
        c_exit = np.sqrt(gk * h_exit)
        held = c_exit > cs
        hg = np.where(held, h_exit, hg)
        ug = np.where(held, invariant - 2.0 * c_exit, ug)
    sup = u >= c
    return np.where(sup, h, hg), np.where(sup, u, ug)
