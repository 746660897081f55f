"""Depth-averaged 2D shallow granular flow through the contraction (thesis Eq. 2.1, Sec. 2.3).

    h_t + (hu)_x + (hv)_y = 0,
    (hu)_t + (hu^2 + 1/2 g_n K h^2)_x + (huv)_y = g_n h (tan(theta) - mu(h, F) u/|u|),
    (hv)_t + (huv)_x + (hv^2 + 1/2 g_n K h^2)_y = -g_n h mu(h, F) v/|u|,

with F = |u|/sqrt(g_n h) and x downslope, y across the channel, on the geometry of the 1D
model (:class:`~granular_cg.continuum.channel.Channel`: walls at y = +-W(x)/2). Without a
friction law (inviscid) the source is zero, as the 1D model's tan(theta) - mu = 0.

Scheme: finite volumes on a mapped quadrilateral grid, x-faces at equally spaced x and
eta = 2y/W(x) in [-1, 1] equally spaced, so each cell is the quadrilateral through its four
vertices and its edges close exactly (sum of n L = 0): a state of uniform depth at rest is
kept to rounding (well balanced). Edge fluxes are HLL in the frame of the edge normal
(Harten, Lax & van Leer 1983; Toro, *Riemann Solvers and Numerical Methods for Fluid
Dynamics*, 2009, Sec. 10.3), from MUSCL states (minmod limiter) in the two index directions,
with two-stage SSP Runge-Kutta in time. Boundaries (module shallow_boundaries, as the 1D
solver): a supercritical inflow state (h0, u0, 0) in a ghost column at x = 0, a subcritical
inflow holding its mass flux h0 u0 per unit width; reflecting walls, whose HLL flux sees the
interior's reconstructed state and its mirror image (no mass crosses them, so the flux
through each cross-section is conserved to the residual); free outflow at the exit (a copy
when supercritical, else the critical state of a free overfall on the outgoing
characteristic). Steady states come from marching until the
relative residual max |dh/dt| / max h falls below ``steady_tol``.

A kept 2D library (Clawpack's PyClaw) was the alternative; a scheme of its own keeps the
solver installable everywhere granflow is (no Fortran build) and shares the 1D solver's
flux, limiter and boundary conventions, so the two can be compared term by term.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from granular_cg.budget import check_memory
from granular_cg.continuum.channel import Channel
from granular_cg.continuum.fv import get_limiter
from granular_cg.continuum.shallow_boundaries import inflow_state, outflow_state
from granular_cg.continuum.shallow_steady import ShallowModel
from granular_cg.errors import GranflowError
from granular_cg.progress import progress_bar

H_FLOOR = 1e-12
#: the memory estimate of a cell: the grid's and the solver's arrays, about 64 float64
BYTES_PER_CELL = 512


@dataclass
class Grid2D:
    """The mapped grid: vertices, cell areas and centres, edge normals and lengths."""

    xf: np.ndarray      # (nx + 1,) x of the x-faces
    Y: np.ndarray       # (nx + 1, ny + 1) y of the vertices
    area: np.ndarray    # (nx, ny)
    xc: np.ndarray      # (nx, ny) cell centroids
    yc: np.ndarray
    Lx: np.ndarray      # (nx + 1, ny) lengths of the x-faces (normal +x)
    ne: np.ndarray      # (2, nx, ny + 1) unit normals of the eta-faces (towards +eta)
    Le: np.ndarray      # (nx, ny + 1) their lengths
    W: np.ndarray       # (nx,) width at the column centres

    @classmethod
    def build(cls, ch: Channel, nx: int, ny: int) -> Grid2D:
        check_memory(BYTES_PER_CELL * (nx + 1) * (ny + 1), f"the {nx} x {ny} grid",
                     "give fewer cells (--nx, --ny)")
        x_end = float(ch.x_end)
        xf = np.linspace(0.0, x_end, nx + 1)
        eta = np.linspace(-1.0, 1.0, ny + 1)
        Wf = np.asarray(ch.width(xf)[0], dtype=float).ravel()
        Y = 0.5 * Wf[:, None] * eta[None, :]
        X = np.broadcast_to(xf[:, None], Y.shape)
        # quadrilateral (i, j): vertices (i, j), (i+1, j), (i+1, j+1), (i, j+1)
        x0, x1, x2, x3 = X[:-1, :-1], X[1:, :-1], X[1:, 1:], X[:-1, 1:]
        y0, y1, y2, y3 = Y[:-1, :-1], Y[1:, :-1], Y[1:, 1:], Y[:-1, 1:]
        cross = [(x0, y0, x1, y1), (x1, y1, x2, y2), (x2, y2, x3, y3), (x3, y3, x0, y0)]
        area = 0.5 * sum(a * d - c * b for a, b, c, d in cross)
        cx = sum((a + c) * (a * d - c * b) for a, b, c, d in cross) / (6.0 * area)
        cy = sum((b + d) * (a * d - c * b) for a, b, c, d in cross) / (6.0 * area)
        Lx = np.diff(Y, axis=1)
        dX = np.diff(X, axis=0)
        dY = np.diff(Y, axis=0)
        Le = np.hypot(dX, dY)
        ne = np.stack([-dY / Le, dX / Le])
        Wc = np.asarray(ch.width(0.5 * (xf[:-1] + xf[1:]))[0], dtype=float).ravel()
        return cls(xf, Y, area, cx, cy, Lx, ne, Le, Wc)


def hll_rotated(hL, uL, vL, hR, uR, vR, nx, ny, gk):
    """HLL flux of (h, hu, hv) across edges of unit normal (nx, ny), per unit length."""
    unL, utL = uL * nx + vL * ny, -uL * ny + vL * nx
    unR, utR = uR * nx + vR * ny, -uR * ny + vR * nx
    cL, cR = np.sqrt(gk * hL), np.sqrt(gk * hR)
    sL = np.minimum(unL - cL, unR - cR)
    sR = np.maximum(unL + cL, unR + cR)
    fL = (hL * unL, hL * unL * unL + 0.5 * gk * hL * hL, hL * unL * utL)
    fR = (hR * unR, hR * unR * unR + 0.5 * gk * hR * hR, hR * unR * utR)
    qL = (hL, hL * unL, hL * utL)
    qR = (hR, hR * unR, hR * utR)
    den = np.where(sR - sL > 0, sR - sL, 1.0)
    out = []
    for a, b, ql, qr in zip(fL, fR, qL, qR, strict=True):
        star = (sR * a - sL * b + sL * sR * (qr - ql)) / den
        out.append(np.where(sL >= 0, a, np.where(sR <= 0, b, star)))
    f_h, f_n, f_t = out
    return f_h, f_n * nx - f_t * ny, f_n * ny + f_t * nx, np.maximum(np.abs(sL), np.abs(sR))


@dataclass
class Shallow2D:
    """The state at the output times and what the march measured."""

    t: np.ndarray
    grid: Grid2D
    h: np.ndarray        # (nt, nx, ny)
    u: np.ndarray
    v: np.ndarray
    steps: int
    residual: float
    mass: np.ndarray     # sum h A at each output time
    info: dict = field(default_factory=dict)

    def width_average(self, k: int = -1) -> tuple[np.ndarray, np.ndarray]:
        """(h_bar, u_bar) of frame k on the column centres: h_bar = (1/W) int h dy,
        u_bar = int h u dy / int h dy (the width-averaged state of Eq. 2.2)."""
        dy = self.grid.area / np.diff(self.grid.xf)[:, None]
        hdy = (self.h[k] * dy).sum(axis=1)
        return hdy / self.grid.W, (self.h[k] * self.u[k] * dy).sum(axis=1) / hdy

    def section_flux(self, k: int = -1) -> np.ndarray:
        """The mass flux through each x-face of frame k, the sum over the face's edges of the
        scheme's own HLL flux times the edge length (what the march conserves)."""
        i = self.info
        h = np.maximum(self.h[k], H_FLOOR)
        fx, _ = edge_fluxes(h, self.u[k], self.v[k], self.grid, i["h_in"], i["u_in"],
                            get_limiter(i["limiter"]), i["gk"])
        return (fx[0] * self.grid.Lx).sum(axis=1)


def solve_shallow2d(ch: Channel, model: ShallowModel, h_in: float, u_in: float, nx: int,
                    ny: int, t_end: float, *, K: float = 1.0, n_out: int = 10,
                    cfl: float = 0.4, steady_tol: float = 0.0, limiter: str = "minmod",
                    h_init: float | None = None, u_init: float | None = None,
                    quiet: bool = True) -> Shallow2D:
    """March Eq. 2.1 on the contraction to ``t_end`` (or until the residual falls below
    ``steady_tol``); the initial state is uniform (default: the inflow state)."""
    if not (h_in > 0 and u_in >= 0):
        raise GranflowError(f"inflow needs h > 0 and u >= 0, got h={h_in}, u={u_in}")
    if nx < 4 or ny < 2 or t_end <= 0 or n_out < 1 or K <= 0:
        raise GranflowError(f"need nx >= 4, ny >= 2, t_end > 0, n_out >= 1, K > 0; got "
                            f"nx={nx}, ny={ny}, t_end={t_end}, n_out={n_out}, K={K}")
    if not 0 < cfl <= 0.5:
        raise GranflowError(f"CFL number must be in (0, 0.5], got {cfl}")
    g = Grid2D.build(ch, nx, ny)
    lim = get_limiter(limiter)
    gk, gn = model.gn * K, model.gn
    size = np.minimum(np.diff(g.xf)[:, None], g.area / np.diff(g.xf)[:, None])
    h = np.full((nx, ny), float(h_in if h_init is None else h_init))
    hu = h * float(u_in if u_init is None else u_init)
    hv = np.zeros_like(h)
    q = np.stack([h, hu, hv])

    def rhs(q: np.ndarray) -> tuple[np.ndarray, float]:
        h = np.maximum(q[0], H_FLOOR)
        u, v = q[1] / h, q[2] / h
        fx, fe = edge_fluxes(h, u, v, g, h_in, u_in, lim, gk)
        div = [(fx[k][1:] * g.Lx[1:] - fx[k][:-1] * g.Lx[:-1]
                + fe[k][:, 1:] * g.Le[:, 1:] - fe[k][:, :-1] * g.Le[:, :-1]) / g.area
               for k in range(3)]
        dq = -np.stack(div)
        if model.law is not None:
            speed = np.hypot(u, v)
            with np.errstate(divide="ignore", invalid="ignore"):
                mu = model.law.mu(h, speed / np.sqrt(gn * h))
            drag = np.where(speed > 0, gn * h * mu / np.where(speed > 0, speed, 1.0), 0.0)
            dq[1] += gn * h * model.tan_theta - drag * u
            dq[2] -= drag * v
        smax = max(float(fx[3].max()), float(fe[3].max()))
        return dq, smax

    times = np.linspace(0.0, t_end, n_out + 1)
    frames = [q.copy()]
    t, steps, res = 0.0, 0, float("inf")
    steady = False
    with progress_bar(total=n_out, quiet=quiet, desc="shallow2d", unit="frame") as bar:
        for tk in times[1:]:
            while t < tk - 1e-12 * t_end and not steady:
                d1, smax = rhs(q)
                dt = min(cfl * float(size.min()) / smax, tk - t)
                q1 = q + dt * d1
                d2, _ = rhs(q1)
                q_new = 0.5 * (q + q1 + dt * d2)
                res = float(np.max(np.abs(q_new[0] - q[0])) / dt / np.max(q_new[0]))
                q = q_new
                t += dt
                steps += 1
                if not np.all(np.isfinite(q)) or np.any(q[0] <= 0):
                    raise GranflowError(f"2D shallow solver lost positivity at t = {t:.4g}; "
                                        "reduce --cfl or refine --nx/--ny")
                steady = steady_tol > 0 and res < steady_tol
            frames.append(q.copy())
            bar.update()
            if steady:
                times = np.append(times[: len(frames) - 1], t)
                break
    Q = np.stack(frames)
    hh = Q[:, 0]
    return Shallow2D(t=times, grid=g, h=hh, u=Q[:, 1] / hh, v=Q[:, 2] / hh, steps=steps,
                     residual=res, mass=(hh * g.area).sum(axis=(1, 2)),
                     info={"cfl": cfl, "limiter": limiter, "K": K, "nx": nx, "ny": ny,
                           "h_in": h_in, "u_in": u_in, "gk": gk})


def edge_fluxes(h: np.ndarray, u: np.ndarray, v: np.ndarray, g: Grid2D, h_in: float,
                u_in: float, lim, gk: float) -> tuple[tuple, tuple]:
    """HLL fluxes per unit length across the x-faces and the eta-faces of the state (h, u, v):
    ghost columns at the inflow and the exit, mirrored rows at the walls, MUSCL states in
    each index direction. Each is (f_h, f_hu, f_hv, max wave speed)."""
    ny = h.shape[1]
    hb, ub, held = inflow_state(h_in, u_in, h[0], u[0], gk)
    hg, ug = outflow_state(h[-1], u[-1], gk)
    H = np.concatenate([hb[None], h, hg[None]], axis=0)
    U = np.concatenate([ub[None], u, ug[None]], axis=0)
    V = np.concatenate([np.zeros((1, ny)), v, v[-1:]], axis=0)
    fx = _x_fluxes(H, U, V, lim, gk)
    _hold_inflow_flux(fx, held, h_in * u_in, hb, ub, gk)
    return fx, _eta_fluxes(h, u, v, g, lim, gk)


def _hold_inflow_flux(fx, held: np.ndarray, q0: float, hb: np.ndarray, ub: np.ndarray,
                      gk: float) -> None:
    """On the inflow face of the rows where a subcritical inflow holds its flux, the flux of
    the boundary state itself (mass flux q0 per unit width exactly, no cross-slope flux)."""
    if np.any(held):
        fx[0][0] = np.where(held, q0, fx[0][0])
        fx[1][0] = np.where(held, q0 * ub + 0.5 * gk * hb * hb, fx[1][0])
        fx[2][0] = np.where(held, 0.0, fx[2][0])


def _faces(q: np.ndarray, lim, axis: int) -> tuple[np.ndarray, np.ndarray]:
    """Left and right MUSCL states at the faces between neighbours of ``q`` along ``axis``
    (``q`` carries one ghost layer on each side along it; ghosts get zero slope)."""
    n = q.shape[axis]
    d = np.diff(q, axis=axis)
    s = lim(np.take(d, range(0, n - 2), axis=axis), np.take(d, range(1, n - 1), axis=axis))
    pad = [(0, 0)] * q.ndim
    pad[axis] = (1, 1)
    s = np.pad(s, pad)
    left = np.take(q + 0.5 * s, range(0, n - 1), axis=axis)
    right = np.take(q - 0.5 * s, range(1, n), axis=axis)
    return left, right


def _x_fluxes(H, U, V, lim, gk):
    hL, hR = _faces(H, lim, 0)
    uL, uR = _faces(U, lim, 0)
    vL, vR = _faces(V, lim, 0)
    return hll_rotated(np.maximum(hL, H_FLOOR), uL, vL, np.maximum(hR, H_FLOOR), uR, vR,
                       1.0, 0.0, gk)


def _mirror(u: np.ndarray, v: np.ndarray, n0: np.ndarray, n1: np.ndarray
            ) -> tuple[np.ndarray, np.ndarray]:
    """The velocity reflected about a wall of unit normal (n0, n1)."""
    un = u * n0 + v * n1
    return u - 2 * un * n0, v - 2 * un * n1


def _eta_fluxes(h, u, v, g: Grid2D, lim, gk):
    """Fluxes across the eta-faces. The walls (first and last) see the interior's
    reconstructed state and its mirror image, so the HLL mass flux through them vanishes
    exactly (the cross-section flux is then conserved to the residual); the mirrored ghost
    rows only give the wall rows their slopes."""
    n0, n1 = g.ne[0], g.ne[1]
    ub, vb = _mirror(u[:, :1], v[:, :1], n0[:, :1], n1[:, :1])
    ut, vt = _mirror(u[:, -1:], v[:, -1:], n0[:, -1:], n1[:, -1:])
    H = np.concatenate([h[:, :1], h, h[:, -1:]], axis=1)
    U = np.concatenate([ub, u, ut], axis=1)
    V = np.concatenate([vb, v, vt], axis=1)
    hL, hR = _faces(H, lim, 1)
    uL, uR = _faces(U, lim, 1)
    vL, vR = _faces(V, lim, 1)
    hL[:, 0], hR[:, -1] = hR[:, 0], hL[:, -1]
    uL[:, 0], vL[:, 0] = _mirror(uR[:, 0], vR[:, 0], n0[:, 0], n1[:, 0])
    uR[:, -1], vR[:, -1] = _mirror(uL[:, -1], vL[:, -1], n0[:, -1], n1[:, -1])
    return hll_rotated(np.maximum(hL, H_FLOOR), uL, vL, np.maximum(hR, H_FLOOR), uR, vR,
                       n0, n1, gk)


__all__ = ["Grid2D", "Shallow2D", "hll_rotated", "solve_shallow2d"]
