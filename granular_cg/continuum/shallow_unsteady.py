"""Unsteady width-averaged shallow granular flow (thesis Eq. 2.2) by a well-balanced HLL
finite-volume scheme.

    (hW)_t + (huW)_x = 0,
    (huW)_t + (hu^2 W + 1/2 g_n K W h^2)_x = 1/2 g_n K h^2 W_x + g_n h W (tan(theta) - mu(h, F)),

the pressure term 1/2 g_n K W (h^2)_x of Eq. 2.2 being split into a conservative flux and the
wall-reaction source 1/2 g_n K h^2 W_x. Cells carry A = hW and M = huW; faces use the exact
width W(x_f). The wall source of cell i is 1/2 g_n K <h^2>_i (W_{i+1/2} - W_{i-1/2})/dx with
<h^2>_i the mean of the squared reconstructed depths at the cell's two faces, so a state of
uniform depth at rest keeps its pressure flux and wall reaction in exact balance
(well-balanced for W(x)). Face states come from MUSCL reconstruction of h and u with a TVD
limiter, the flux is HLL (Harten, Lax & van Leer 1983; wave speeds u -/+ sqrt(g_n K h)), time
stepping is two-stage SSP Runge-Kutta. Boundaries (module shallow_boundaries): a supercritical
inflow imposes h and u through a ghost cell at x = 0, a subcritical one holds its mass flux
(the face flux of the boundary state, with the outgoing invariant u - 2c); free outflow at
the nozzle exit (zero gradient when supercritical, the critical state of a free overfall, or
a held depth, when subcritical).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from granular_cg.budget import check_memory
from granular_cg.continuum.channel import Channel
from granular_cg.continuum.fv import get_limiter, limited_slopes
from granular_cg.continuum.shallow_boundaries import inflow_state, outflow_state
from granular_cg.continuum.shallow_steady import ShallowModel
from granular_cg.errors import GranflowError
from granular_cg.progress import progress_bar

H_FLOOR = 1e-12
#: the memory estimate: working arrays of the grid's size (states, slopes, face states,
#: fluxes, the Runge-Kutta stages); each stored frame holds four
ARRAYS_PER_CELL = 48


@dataclass
class UnsteadyShallow:
    t: np.ndarray
    x: np.ndarray
    W: np.ndarray
    h: np.ndarray        # (nt, nx)
    u: np.ndarray        # (nt, nx)
    mass: np.ndarray     # int hW dx at each output time
    inflow: np.ndarray   # cumulative mass in through x = 0
    outflow: np.ndarray  # cumulative mass out through the exit
    steps: int
    residual: float      # max |d(hW)/dt| / max(hW) at the end
    info: dict = field(default_factory=dict)


def hll_flux(hL, uL, hR, uR, Wf, gk):
    """HLL flux of (A, M) = (hW, huW) for states left/right of faces of width Wf."""
    cL, cR = np.sqrt(gk * hL), np.sqrt(gk * hR)
    sL = np.minimum(uL - cL, uR - cR)
    sR = np.maximum(uL + cL, uR + cR)
    AL, AR = hL * Wf, hR * Wf
    ML, MR = AL * uL, AR * uR
    f1L, f1R = ML, MR
    f2L = ML * uL + 0.5 * gk * hL * hL * Wf
    f2R = MR * uR + 0.5 * gk * hR * hR * Wf
    den = np.where(sR - sL > 0, sR - sL, 1.0)
    f1 = (sR * f1L - sL * f1R + sL * sR * (AR - AL)) / den
    f2 = (sR * f2L - sL * f2R + sL * sR * (MR - ML)) / den
    f1 = np.where(sL >= 0, f1L, np.where(sR <= 0, f1R, f1))
    f2 = np.where(sL >= 0, f2L, np.where(sR <= 0, f2R, f2))
    return f1, f2, np.maximum(np.abs(sL), np.abs(sR))


def solve_shallow_unsteady(ch: Channel, model: ShallowModel, h_in: float, u_in: float,
                           nx: int, t_end: float, *, K: float = 1.0, n_out: int = 20,
                           h_init: float | np.ndarray | None = None,
                           u_init: float | np.ndarray | None = None, cfl: float = 0.45,
                           limiter: str = "minmod", steady_tol: float = 0.0,
                           h_exit: float | None = None, quiet: bool = True) -> UnsteadyShallow:
    """March Eq. 2.2 on [0, x_end] with nx cells to t_end (or until the relative residual
    max|d(hW)/dt|/max(hW) drops below steady_tol > 0). Initial state defaults to half the
    inflow depth and velocity (away from equilibrium). A subcritical inflow holds its mass
    flux h_in u_in W0; the exit is a free overfall, or holds the depth h_exit while the flow
    there is subcritical (module shallow_boundaries)."""
    if not (h_in > 0 and u_in >= 0):
        raise GranflowError(f"inflow needs h > 0 and u >= 0, got h={h_in}, u={u_in}")
    if nx < 4 or t_end <= 0 or n_out < 1 or K <= 0:
        raise GranflowError(f"need nx >= 4, t_end > 0, n_out >= 1, K > 0; got nx={nx}, "
                            f"t_end={t_end}, n_out={n_out}, K={K}")
    if not 0 < cfl <= 0.5:
        raise GranflowError(f"CFL number must be in (0, 0.5], got {cfl}")
    if h_exit is not None and not h_exit > 0:
        raise GranflowError(f"the held exit depth must be > 0, got {h_exit}")
    check_memory(8.0 * nx * (ARRAYS_PER_CELL + 4 * (n_out + 1)),
                 f"--nx {nx} with {n_out} frames", "give fewer cells (--nx) or frames")
    lim = get_limiter(limiter)
    x_end = float(ch.x_end)
    faces = np.linspace(0.0, x_end, nx + 1)
    dx = x_end / nx
    xc = 0.5 * (faces[:-1] + faces[1:])
    Wc = ch.width(xc)[0]
    Wf = ch.width(faces)[0]
    dW = np.diff(Wf) / dx
    gk = model.gn * K
    gn = model.gn
    h = np.broadcast_to(np.asarray(0.5 * h_in if h_init is None else h_init, float), xc.shape)
    u = np.broadcast_to(np.asarray(0.5 * u_in if u_init is None else u_init, float), xc.shape)
    A = h * Wc
    M = A * u

    def rhs(A: np.ndarray, M: np.ndarray):
        h = np.maximum(A / Wc, H_FLOOR)
        u = M / np.maximum(A, H_FLOOR * Wc)
        hb, ub, held = inflow_state(h_in, u_in, h[0], u[0], gk)
        hg, ug = outflow_state(h[-1], u[-1], gk, h_exit)
        he = np.concatenate([[hb], h, [hg]])
        ue = np.concatenate([[ub], u, [ug]])
        sh = limited_slopes(he, lim)
        su = limited_slopes(ue, lim)
        hL = np.maximum(he[:-1] + 0.5 * sh[:-1], H_FLOOR)
        hR = np.maximum(he[1:] - 0.5 * sh[1:], H_FLOOR)
        uL = ue[:-1] + 0.5 * su[:-1]
        uR = ue[1:] - 0.5 * su[1:]
        f1, f2, smax = hll_flux(hL, uL, hR, uR, Wf, gk)
        if held:  # the boundary state's own flux: exactly the prescribed mass flux
            f1[0] = h_in * u_in * Wf[0]
            f2[0] = (h_in * u_in * ub + 0.5 * gk * hb * hb) * Wf[0]
        h2 = 0.5 * (hR[:-1] ** 2 + hL[1:] ** 2)  # squared face depths inside each cell
        src = 0.5 * gk * h2 * dW
        if model.law is not None:
            F = np.abs(u) / np.sqrt(gn * h)
            with np.errstate(divide="ignore", invalid="ignore"):
                mu = model.law.mu(h, F)
            src = src + gn * h * Wc * (model.tan_theta - np.sign(u) * mu)
        dA = -(f1[1:] - f1[:-1]) / dx
        dM = -(f2[1:] - f2[:-1]) / dx + src
        return dA, dM, f1[0], f1[-1], float(smax.max())

    times = np.linspace(0.0, t_end, n_out + 1)
    hs, us = [A / Wc], [M / A]
    cin, cout = [0.0], [0.0]
    vin = vout = 0.0
    t, steps, res = 0.0, 0, float("inf")
    with progress_bar(total=n_out, quiet=quiet, desc="shallow (unsteady)", unit="frame") as bar:
        for tk in times[1:]:
            while t < tk - 1e-12 * t_end:
                dA1, dM1, i1, o1, smax = rhs(A, M)
                dt = min(cfl * dx / smax, tk - t)
                A1, M1 = A + dt * dA1, M + dt * dM1
                dA2, dM2, i2, o2, _ = rhs(A1, M1)
                A_new = 0.5 * (A + A1 + dt * dA2)
                M = 0.5 * (M + M1 + dt * dM2)
                res = float(np.max(np.abs(A_new - A)) / dt / np.max(A_new))
                A = A_new
                vin += 0.5 * dt * (i1 + i2)
                vout += 0.5 * dt * (o1 + o2)
                t += dt
                steps += 1
                if not np.all(np.isfinite(A)) or np.any(A <= 0):
                    raise GranflowError(f"shallow-layer solver lost positivity at t = {t:.4g}; "
                                        "reduce --cfl or refine --nx")
            hs.append(A / Wc)
            us.append(M / A)
            cin.append(vin)
            cout.append(vout)
            bar.update()
            if steady_tol > 0 and res < steady_tol:
                times = times[: len(hs)]
                break
    H, U = np.stack(hs), np.stack(us)
    return UnsteadyShallow(t=times, x=xc, W=Wc, h=H, u=U, mass=(H * Wc).sum(axis=1) * dx,
                           inflow=np.array(cin), outflow=np.array(cout), steps=steps,
                           residual=res, info={"cfl": cfl, "limiter": limiter, "K": K,
                                               "dx": dx, "h_exit": h_exit})


def froude(h: np.ndarray, u: np.ndarray, gn: float) -> np.ndarray:
    """F = u/sqrt(g_n h)."""
    return u / np.sqrt(gn * np.asarray(h))


__all__ = ["UnsteadyShallow", "froude", "hll_flux", "solve_shallow_unsteady"]
