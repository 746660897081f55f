"""Bores of region (iii): the moving shock of thesis Eq. 2.20/2.27 with S != 0.

When the nozzle chokes a supercritical inflow and no steady shock can stand in the
contraction, a jump forms there and runs upstream into the inflow. Across it the
Rankine-Hugoniot conditions (Eq. 2.17-2.20) hold in the frame of the bore. Written with the
bore's velocity S (S < 0: upstream; the thesis's s is -S), an upstream state (h_u, u_u) and
the depth h_1 = H h_u behind it:

    mass        h_u (u_u - S) = h_1 (u_1 - S),
    momentum    (u_u - S)^2 = g_n h_u H (1 + H)/2           (Eq. 2.20, 2.27_1: (F_u + s)^2 =
                                                             H (1 + H)/2 in the thesis).

Inviscid (:func:`upstream_bore`): the state behind the bore is uniform and the nozzle passes
it critically, so its Froude number is the subcritical root F_1 of Eq. 2.14 for Bc (this is
Eq. 2.27_2); the bore keeps a constant speed.

Frictional (:func:`frictional_bore`), with the friction law mu(h, F) of Eq. 2.7. The thesis
(after Eq. 2.27) states that friction makes the shocks steady with time but does not give
the moving bore; granflow derives it under these assumptions:

1. The upstream state is the supercritical inflow, marched with Eq. 2.11 from x = 0 (the
   uniform normal-depth flow for the default inflow).
2. Quasi-steady flow behind the bore: between the bore at x_b and the nozzle the profile is
   the steady subcritical branch of Eq. 2.11 for the nozzle's mass flux Q_c, marched with
   RK4 from the (regularised) critical point upstream to x_b (App. A.1.5), so the depth
   behind the bore is h_1 = h_branch(x_b; Q_c).
3. The mass in that region follows exactly from the integral mass balance
   d/dt int_{x_b}^{x_c} h W dx = h_u W (u_u - S) - Q_c; with the quasi-steady volume
   V(x_b, Q_c) this gives the flux through the nozzle
   Q_c = Q_u + S [W (h_1 - h_u) - (dV/dQ) (dQ_c/dx_b)]. The last term (the storage of the
   region as the nozzle flux changes with the bore's position) is found by fixed-point
   sweeps over the bore positions, starting from the sweep without it (where Q_c is the
   flux h_1 u_1 W behind the jump).
4. The momentum condition above closes the system: one unknown H per bore position,
   solved by regula falsi.

So the bore's speed S(x_b) depends on where it is: friction can slow it and arrest it where
S = 0 (there Q_c = Q_u and the jump is the steady conjugate shock of Eq. 2.28, the steady
shock upstream of the contraction). The bore's path follows from dx_b/dt = S(x_b). The
theory leaves out the formation of the bore in the contraction, whose transient depends on
how the chute was filled: it holds once the bore has run some way upstream of x_m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from granular_cg.continuum.channel import Channel
from granular_cg.continuum.roots import bisect, regula_falsi
from granular_cg.continuum.shallow_steady import (
    ShallowModel,
    critical_froude_inviscid,
    depth,
    march,
    mass_flux,
    nozzle_branch,
)
from granular_cg.errors import GranflowError


@dataclass(frozen=True)
class Bore:
    """A shock moving into the inflow (region (iii)): its speed and the state behind it."""

    speed: float  # S < 0: upstream
    h: float      # depth behind the bore (between it and the contraction)
    u: float
    froude: float


def upstream_bore(h0: float, u0: float, bc: float, gn: float) -> Bore:
    """The bore of region (iii) for an inviscid flow (Eq. 2.27 with S != 0): behind it the
    flow is subcritical with the Froude number F1 that the nozzle passes critically
    (Eq. 2.14: F1 (3/(2 + F1^2))^(3/2) = Bc, subcritical root); the Rankine-Hugoniot
    conditions h0 (u0 - S) = h1 (u1 - S) and m (u0 - u1) = g_n (h1^2 - h0^2)/2 with
    m = h0 (u0 - S) fix h1 and S."""
    F1 = critical_froude_inviscid(bc, "sub")

    def speed(h1: float) -> float:
        u1 = F1 * math.sqrt(gn * h1)
        return (h1 * u1 - h0 * u0) / (h1 - h0)

    def residual(h1: float) -> float:
        u1 = F1 * math.sqrt(gn * h1)
        m = h0 * (u0 - speed(h1))
        return m * (u0 - u1) - 0.5 * gn * (h1 * h1 - h0 * h0)

    lo, hi = h0 * (1.0 + 1e-9), h0 * 2.0
    while residual(hi) * residual(lo) > 0 and hi < 1e6 * h0:
        hi *= 2.0
    h1 = float(brentq(residual, lo, hi, xtol=1e-14 * h0, rtol=1e-14, maxiter=500))
    u1 = F1 * math.sqrt(gn * h1)
    return Bore(speed=speed(h1), h=h1, u=u1, froude=F1)


@dataclass
class BoreTrack:
    """The frictional bore at the positions x (upstream of the contraction, increasing)."""

    x: np.ndarray            # bore positions x_b
    speed: np.ndarray        # S(x_b), < 0 upstream
    h: np.ndarray            # depth just behind the bore
    u: np.ndarray            # velocity just behind the bore
    froude: np.ndarray       # Froude number just behind the bore
    nozzle_flux: np.ndarray  # Q_c(x_b), the mass flux through the nozzle
    time: np.ndarray         # time since the bore left x_m (nan where it never gets)
    arrest_x: float          # where S = 0 (nan: not arrested in the channel)
    status: str
    storage_change: float    # max relative change of S (where S < 0) in the last sweep


def jump_speed(h_u: np.ndarray, u_u: np.ndarray, H: np.ndarray, gn: float) -> np.ndarray:
    """S = u_u - sqrt(g_n h_u H (1 + H)/2): velocity of a jump from h_u up to H h_u moving
    into a flow of velocity u_u (momentum condition, Eq. 2.20, 2.27_1)."""
    return u_u - np.sqrt(gn * h_u * H * (1.0 + H) / 2.0)


def _upstream_state(F0: float, h0: float, ch: Channel, model: ShallowModel,
                    x: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray, float]:
    """(h_u, u_u) of the supercritical inflow at the stations x (Eq. 2.11 from x = 0) and
    its mass flux Q_u."""
    Q = float(mass_flux(F0, h0, ch.W0, model.gn))
    m = march(np.full(x.shape, float(F0)), np.zeros(x.shape), x, np.float64(Q), ch, model,
              n=n)
    W = ch.width(x)[0]
    h = depth(m.F[-1], W, Q, model.gn)
    return h, Q / (W * h), Q


def _nozzle_flux(H: np.ndarray, h_u: np.ndarray, u_u: np.ndarray, W: np.ndarray, Q_u: float,
                 storage: np.ndarray, gn: float) -> np.ndarray:
    """Q_c = Q_u + S [W (h_1 - h_u) - storage] (assumption 3 of the module docstring)."""
    S = jump_speed(h_u, u_u, H, gn)
    return Q_u + S * (W * h_u * (H - 1.0) - storage)


def _branch_froude(Q: np.ndarray, ch: Channel, model: ShallowModel, x: np.ndarray, n: int
                   ) -> np.ndarray:
    """F at x of the nozzle-controlled subcritical branch of flux Q (1 where that branch
    turns critical before it gets to x)."""
    F = nozzle_branch(Q, ch, model, "sub", x, n=n).F[-1]
    return np.where(np.isfinite(F), F, 1.0)


def _branch_volume(Q: np.ndarray, ch: Channel, model: ShallowModel, x: np.ndarray, n: int
                   ) -> np.ndarray:
    """V(x_b, Q) = int_{x_b}^{x_crit} h W dx of the subcritical branch of flux Q."""
    m = nozzle_branch(Q, ch, model, "sub", x, n=n)
    W = ch.width(m.x)[0]
    f = depth(m.F, W, Q, model.gn) * W
    return np.sum(0.5 * (f[1:] + f[:-1]) * (m.x[:-1] - m.x[1:]), axis=0)


def _solve_positions(h_u: np.ndarray, u_u: np.ndarray, Q_u: float, x: np.ndarray,
                     storage: np.ndarray, ch: Channel, model: ShallowModel, n: int,
                     guess: np.ndarray | None = None) -> np.ndarray:
    """The depth ratio H across the bore at every position x for the given storage term:
    the nozzle branch of flux Q_c(H) reaches x with the Froude number of the jump's back.
    A ``guess`` (the previous sweep's H) narrows the brackets where it brackets the root."""
    gn = model.gn
    W = ch.width(x)[0]
    hi = np.full(x.shape, 2.0)
    for _ in range(60):  # widen until Q_c < 0 (the flow behind the jump would stand)
        pos = _nozzle_flux(hi, h_u, u_u, W, Q_u, storage, gn) > 0
        if not np.any(pos):
            break
        hi = np.where(pos, 2.0 * hi, hi)
    one = np.ones(x.shape)
    H_max = bisect(lambda H: _nozzle_flux(H, h_u, u_u, W, Q_u, storage, gn) > 0, one, hi)

    def residual(H: np.ndarray) -> np.ndarray:
        Q_c = _nozzle_flux(H, h_u, u_u, W, Q_u, storage, gn)
        h1 = H * h_u
        return _branch_froude(Q_c, ch, model, x, n) - Q_c / (W * h1 * np.sqrt(gn * h1))

    lo, hi = one * (1.0 + 1e-9), H_max * (1.0 - 1e-9)
    if guess is not None:
        a, b = np.maximum(lo, 0.99 * guess), np.minimum(hi, 1.01 * guess)
        ok = residual(a) * residual(b) <= 0
        lo, hi = np.where(ok, a, lo), np.where(ok, b, hi)
    return regula_falsi(residual, lo, hi, rtol=1e-10)


def _storage_term(Q_c: np.ndarray, x: np.ndarray, ch: Channel, model: ShallowModel, n: int
                  ) -> np.ndarray:
    """(dV/dQ)(dQ_c/dx_b) of assumption 3, by central differences."""
    eps = 1e-4
    dV = (_branch_volume(Q_c * (1 + eps), ch, model, x, n)
          - _branch_volume(Q_c * (1 - eps), ch, model, x, n)) / (2 * eps * Q_c)
    return np.nan_to_num(dV * np.gradient(Q_c, x))


def frictional_bore(F0: float, h0: float, ch: Channel, model: ShallowModel, *,
                    positions: int = 25, n: int = 800, sweeps: int = 4) -> BoreTrack:
    """The bore of region (iii) with friction at ``positions`` bore positions in [0, x_m]
    (module docstring: quasi-steady nozzle-controlled flow behind it, integral mass balance
    with ``sweeps`` storage sweeps, Rankine-Hugoniot jump against the inflow)."""
    if not ch.x_m > 0 or positions < 3:
        raise GranflowError("a bore track needs an upstream channel (x_m > 0) and at least "
                            "3 positions")
    x = np.linspace(0.0, float(ch.x_m), positions)
    h_u, u_u, Q_u = _upstream_state(F0, h0, ch, model, x, n)
    W = ch.width(x)[0]
    storage = np.zeros(x.shape)
    S_prev = H = None
    change = float("nan")
    for _ in range(sweeps):
        H = _solve_positions(h_u, u_u, Q_u, x, storage, ch, model, n, guess=H)
        Q_c = _nozzle_flux(H, h_u, u_u, W, Q_u, storage, model.gn)
        S = jump_speed(h_u, u_u, H, model.gn)
        if S_prev is not None:
            moving = S < 0
            change = float(np.nanmax(np.abs(S - S_prev)[moving], initial=0.0)
                           / np.nanmax(np.abs(S)[moving], initial=1.0))
        S_prev = S
        storage = _storage_term(Q_c, x, ch, model, n)
    h1 = H * h_u
    u1 = S + h_u * (u_u - S) / h1
    arrest, time = _path(x, S)
    return BoreTrack(x=x, speed=S, h=h1, u=u1, froude=u1 / np.sqrt(model.gn * h1),
                     nozzle_flux=Q_c, time=time, arrest_x=arrest,
                     status=_status(x, S, arrest, time), storage_change=change)


def _path(x: np.ndarray, S: np.ndarray) -> tuple[float, np.ndarray]:
    """The arrest point (the first zero of S met going upstream from x_m, nan if none) and
    the time t(x_b) = int_{x_b}^{x_m} dx/(-S) to get to each position (nan beyond it)."""
    stop = np.nonzero((S[:-1] > 0) & (S[1:] <= 0))[0]
    arrest = float("nan")
    reach = np.ones(x.shape, dtype=bool)
    if S[-1] >= 0:
        reach[:-1] = False
    elif stop.size:
        i = int(stop[-1])
        arrest = float(x[i] + S[i] / (S[i] - S[i + 1]) * (x[i + 1] - x[i]))
        reach[: i + 1] = False
    rate = np.where(reach, -1.0 / np.where(S < 0, S, -np.inf), np.nan)
    seg = 0.5 * (rate[1:] + rate[:-1]) * np.diff(x)
    time = np.concatenate([np.cumsum(seg[::-1])[::-1], [0.0]])
    return arrest, np.where(reach, time, np.nan)


def _status(x: np.ndarray, S: np.ndarray, arrest: float, time: np.ndarray) -> str:
    """A sentence saying what the bore does."""
    if S[-1] >= 0:
        return "the jump does not run upstream of the contraction entrance (S >= 0 at x_m)"
    if np.isfinite(arrest):
        return (f"decelerates from S = {S[-1]:.4g} at x_m and is arrested at x = "
                f"{arrest:.4g} (steady shock upstream of the contraction)")
    if abs(S[0] - S[-1]) <= 1e-3 * abs(S[-1]):
        trend = "runs at constant speed"
    else:
        trend = "decelerates" if abs(S[0]) < abs(S[-1]) else "accelerates"
    return (f"{trend} from S = {S[-1]:.4g} at x_m to S = {S[0]:.4g} at the inflow x = 0, "
            f"reached {time[0]:.4g} after leaving x_m")


__all__ = ["Bore", "BoreTrack", "frictional_bore", "jump_speed", "upstream_bore"]
