"""`granflow solve shallow`: steady (Eq. 2.11) or unsteady (Eq. 2.2) contraction flow as a
self-describing xarray Dataset."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from granular_cg.continuum.channel import Channel
from granular_cg.continuum.output import finish
from granular_cg.continuum.shallow_steady import ShallowModel, depth, steady_solution
from granular_cg.continuum.shallow_unsteady import froude, solve_shallow_unsteady
from granular_cg.errors import GranflowError


@dataclass(frozen=True)
class ShallowProblem:
    """Inflow (F0, h0), channel geometry (lengths in units of W0 where noted) and model."""

    froude: float
    bc: float
    model: ShallowModel
    h0: float | None = None
    w0: float = 20.0
    x_entrance: float = 6.0   # in W0
    x_exit: float = 11.0      # in W0
    radius: float = 0.05      # in W0

    def __post_init__(self) -> None:
        if not self.froude > 0:
            raise GranflowError(f"--froude must be > 0, got {self.froude}")
        if not 0 < self.bc <= 1:
            raise GranflowError(f"--bc (nozzle width ratio Wc/W0) must be in (0, 1], "
                                f"got {self.bc}")
        if not self.w0 > 0:
            raise GranflowError(f"--w0 (channel width) must be > 0, got {self.w0}")
        if self.h0 is not None and not self.h0 > 0:
            raise GranflowError(f"--h0 (inflow depth) must be > 0, got {self.h0}")

    @property
    def channel(self) -> Channel:
        return Channel(self.w0, self.x_entrance * self.w0, self.x_exit * self.w0, self.bc,
                       self.radius * self.w0)

    @property
    def inflow_depth(self) -> float:
        if self.h0 is not None:
            return float(self.h0)
        if self.model.law is None:
            return 1.0
        h = float(self.model.normal_depth(self.froude))
        if not h > 0:
            raise GranflowError("the normal depth of the friction law is not positive at this "
                                "Froude number: give --h0")
        return h

    def below_h_stop(self) -> str | None:
        """A warning when the inflow is thinner than h_stop(theta): such a layer would not
        flow (Eq. 2.6); None otherwise or without a friction law."""
        law = self.model.law
        if law is None:
            return None
        h_stop = float(law.h_stop(self.model.theta_deg))
        h = self.inflow_depth
        if h < h_stop:
            return (f"the inflow depth h0 = {h:.4g} is below h_stop({self.model.theta_deg:g} "
                    f"deg) = {h_stop:.4g}: a layer this thin would not flow (Eq. 2.6)")
        return None

    @property
    def inflow_velocity(self) -> float:
        return self.froude * float(np.sqrt(self.model.gn * self.inflow_depth))

    def attrs(self) -> dict[str, object]:
        ch = self.channel
        return {"froude_inflow": self.froude, "bc": self.bc, "h0": self.inflow_depth,
                "u0": self.inflow_velocity, "W0": self.w0, "x_m": ch.x_m, "x_c": ch.x_c,
                "x_end": float(ch.x_end), "fillet_radius": ch.R,
                "h0_source": "given" if self.h0 is not None else (
                    "normal depth h_stop (F0 + gamma)/beta (Eq. 2.5)" if self.model.law
                    else "unit depth (inviscid flows scale with h0)"),
                **self.model.attrs()}


def _coords(x: np.ndarray, W: np.ndarray) -> dict:
    return {"x": ("x", x, {"long_name": "downslope position", "units": "d"}),
            "W": ("x", W, {"long_name": "channel width W(x)", "units": "d"})}


def _var(name: str, data, dims=("x",), **extra) -> tuple:
    meta = {"h": {"long_name": "flow depth (width-averaged)", "units": "d"},
            "u": {"long_name": "depth- and width-averaged downslope velocity",
                  "units": "sqrt(g d)"},
            "froude": {"long_name": "Froude number u/sqrt(g cos(theta) h)", "units": "1"}}
    return dims, data, {**meta[name.split("_")[0]], **extra}


def solve_shallow_steady(p: ShallowProblem, nx: int = 501, steps: int = 4000,
                         branch: str = "smooth", choke: str = "flux",
                         h_exit: float | None = None) -> xr.Dataset:
    """The steady profile (RK4 of Eq. 2.11, nozzle control, steady shocks); ``branch``
    chooses the state in the multiple-state region (smooth or shock), ``choke`` what a
    choked subcritical inflow keeps (the mass flux, as the thesis, or the depth), ``h_exit``
    a held exit depth of a subcritical inflow. A smooth subcritical state (ii) also gets the
    free-overfall state of its mass flux (h_overfall, froude_overfall)."""
    if nx < 2 or steps < 16:
        raise GranflowError(f"need --nx >= 2 and --steps >= 16, got {nx}, {steps}")
    sol = steady_solution(p.froude, p.inflow_depth, p.channel, p.model, nx=nx, n=steps,
                          branch=branch, choke=choke, h_exit=h_exit)
    eq = "RK4 march of dF/dx (thesis Eq. 2.11, A.25), h = (Q/(W F sqrt(g_n)))^(2/3) (Eq. 2.10)"
    ds = xr.Dataset({"h": _var("h", sol.h, equation=eq), "u": _var("u", sol.u, equation=eq),
                     "froude": _var("froude", sol.F, equation=eq)},
                    coords=_coords(sol.x, sol.W))
    over = sol.info.pop("overfall_froude", None)
    if over is not None:
        note = "the free-overfall state of the same mass flux (F = 1 at the critical point)"
        ds["froude_overfall"] = _var("froude", over, equation=eq, description=note)
        ds["h_overfall"] = _var("h", depth(over, sol.W, sol.Q, p.model.gn), equation=eq,
                                description=note)
    if "shock_stable" in sol.info:  # netCDF attributes: numbers, not booleans
        sol.info["shock_positions"] = np.asarray(sol.info["shock_positions"], dtype=float)
        sol.info["shock_stable"] = np.asarray(sol.info["shock_stable"], dtype=np.int8)
    ds.attrs.update({**p.attrs(), "regime": sol.regime, "shock_x": sol.shock_x,
                     "mass_flux_Q": sol.Q, "rk4_steps": steps, "method": "steady",
                     **{k: v for k, v in sol.info.items()},
                     "shock_condition": "h_d/h_u = (-1 + sqrt(1 + 8 F_u^2))/2 "
                                        "(Rankine-Hugoniot, Eq. 2.17-2.19 with s = 0)"})
    if p.froude > 1 and "(iii)" in sol.regime:
        _add_bore(ds, p, sol.regime)
    return finish(ds, "steady width-averaged shallow granular flow through a contraction "
                      "(thesis Ch. 2)")


def _add_bore(ds: xr.Dataset, p: ShallowProblem, regime: str) -> None:
    """The bore of region (iii) (Eq. 2.20, 2.27 with S != 0): inviscid, its constant speed
    and the uniform state behind it; frictional, the same at the contraction entrance x_m
    and, on x_bore, along its path upstream (module granular_cg.continuum.shallow_bore)."""
    from granular_cg.continuum.shallow_bore import frictional_bore, upstream_bore

    if p.model.law is None:
        if regime.startswith("upstream-moving"):
            b = upstream_bore(p.inflow_depth, p.inflow_velocity, p.bc, p.model.gn)
            ds.attrs.update(bore_speed=b.speed, bore_depth_behind=b.h, bore_velocity_behind=b.u,
                            bore_froude_behind=b.froude,
                            bore_model="inviscid: uniform state behind, critical at the nozzle "
                                       "(Eq. 2.14, 2.27); constant speed")
        return
    t = frictional_bore(p.froude, p.inflow_depth, p.channel, p.model)
    meta = {"speed": ("bore_speed", "velocity of the bore (< 0: upstream)", "sqrt(g d)"),
            "h": ("bore_depth_behind", "flow depth just behind the bore", "d"),
            "u": ("bore_velocity_behind", "velocity just behind the bore", "sqrt(g d)"),
            "froude": ("bore_froude_behind", "Froude number just behind the bore", "1"),
            "nozzle_flux": ("bore_nozzle_flux", "mass flux through the nozzle", "d^3/sqrt(d/g)"),
            "time": ("bore_time", "time since the bore left the contraction entrance x_m",
                     "sqrt(d/g)")}
    reached = np.isfinite(t.time)  # upstream of an arrest the bore never gets
    for field, (name, long_name, units) in meta.items():
        values = getattr(t, field)
        ds[name] = (("x_bore",), np.where(reached, values, np.nan),
                    {"long_name": long_name, "units": units})
        if field != "time":
            ds.attrs[name] = float(values[-1])
    ds.coords["x_bore"] = ("x_bore", t.x, {"long_name": "position of the bore", "units": "d"})
    ds.attrs.update(bore_speed_inflow=float(t.speed[0]), bore_arrest_x=t.arrest_x,
                    bore_status=t.status, bore_storage_sweep_change=t.storage_change,
                    bore_model="frictional, quasi-steady nozzle-controlled flow behind the bore "
                               "(Eq. 2.11 from the critical point), integral mass balance with "
                               "storage, Rankine-Hugoniot jump (Eq. 2.20); scalar bore_* "
                               "attributes at x_m")


def solve_shallow_transient(p: ShallowProblem, nx: int, t_end: float, frames: int, *,
                            K: float = 1.0, cfl: float = 0.45, limiter: str = "minmod",
                            steady_tol: float = 0.0, quiet: bool = True,
                            h_init: float | None = None, u_init: float | None = None,
                            h_exit: float | None = None) -> xr.Dataset:
    """The unsteady problem (Eq. 2.2) from a uniform initial state (default half the inflow
    depth and velocity; ``h_init``/``u_init`` set it, e.g. a reservoir at rest with
    ``u_init=0``); the steady ODE profile is added as h_steady/froude_steady."""
    res = solve_shallow_unsteady(p.channel, p.model, p.inflow_depth, p.inflow_velocity, nx,
                                 t_end, K=K, n_out=frames, cfl=cfl, limiter=limiter,
                                 steady_tol=steady_tol, quiet=quiet, h_init=h_init,
                                 u_init=u_init, h_exit=h_exit)
    F = froude(res.h, res.u, p.model.gn)
    eq = "(hW)_t + (huW)_x = 0, (huW)_t + (hu^2W)_x + g_n K W (h^2)_x/2 = g_n h W (tan theta - mu)"
    ds = xr.Dataset({"h": _var("h", res.h, ("t", "x"), equation=eq),
                     "u": _var("u", res.u, ("t", "x"), equation=eq),
                     "froude": _var("froude", F, ("t", "x"), equation=eq),
                     "mass": (("t",), res.mass, {"long_name": "int h W dx", "units": "d^3"}),
                     "mass_inflow": (("t",), res.inflow, {"long_name": "cumulative mass in",
                                                          "units": "d^3"}),
                     "mass_outflow": (("t",), res.outflow, {"long_name": "cumulative mass out",
                                                            "units": "d^3"})},
                    coords={**_coords(res.x, res.W),
                            "t": ("t", res.t, {"long_name": "time", "units": "sqrt(d/g)"})})
    if K == 1.0:
        st = _steady_for_exit(p, 4 * nx + 1, h_exit)
        ds["h_steady"] = _var("h", np.interp(res.x, st.x, st.h), equation="Eq. 2.11 (RK4)")
        ds["froude_steady"] = _var("froude", np.interp(res.x, st.x, st.F),
                                   equation="Eq. 2.11 (RK4)")
        ds.attrs.update({"steady_regime": st.regime, "steady_shock_x": st.shock_x})
    state = reached_state(res.x, F[-1], p.froude, float(p.channel.x_m),
                          float(res.residual), steady_tol)
    ds.attrs.update({**p.attrs(), "method": "unsteady", "equation": eq + " (thesis Eq. 2.2)",
                     "state_reached": state, "t_final": float(res.t[-1]),
                     "initial_state": (f"h = {h_init if h_init is not None else 'h0/2'}, "
                                       f"u = {u_init if u_init is not None else 'u0/2'}"),
                     "scheme": "well-balanced HLL finite volumes, MUSCL, SSP-RK2",
                     "K": K, "cfl": cfl, "limiter": limiter, "steps": res.steps,
                     "final_residual": res.residual,
                     "h_exit": "free overfall" if h_exit is None else h_exit,
                     "boundaries": "inflow at x = 0: h0, u0 if supercritical, else the mass "
                                   "flux h0 u0 W0 held with the outgoing invariant u - 2c; "
                                   "free outflow (zero gradient if supercritical, critical "
                                   "free overfall or the held depth h_exit if subcritical)"})
    return finish(ds, "unsteady width-averaged shallow granular flow through a contraction "
                      f"(thesis Eq. 2.2): at t = {float(res.t[-1]):.4g}, {state}")


def reached_state(x: np.ndarray, F: np.ndarray, froude_inflow: float, x_m: float,
                  residual: float, steady_tol: float = 0.0) -> str:
    """The state an unsteady solve (Eq. 2.2) reached, in the labels of the steady states
    (Sec. 2.2, Fig. 2.6), from its last frame's Froude numbers F(x): a jump is a change from
    supercritical to subcritical downstream (a shock, Eq. 2.17-2.19); a supercritical inflow
    whose first cell is subcritical has its jump at the inflow (the bore reached x = 0).
    A residual above ``steady_tol`` (> 0) adds that the flow is still changing."""
    sup = np.asarray(F) > 1.0
    jumps = np.flatnonzero(sup[:-1] & ~sup[1:])
    if froude_inflow > 1 and not sup[0]:
        state = "subcritical, with a jump at the inflow (the bore reached x = 0)"
    elif jumps.size:
        xj = float(0.5 * (x[jumps[0]] + x[jumps[0] + 1]))
        state = (f"shock in the contraction (iv) at x = {xj:.4g}" if xj >= x_m
                 else f"shock upstream of the contraction (iii) at x = {xj:.4g}")
    elif sup.all():
        state = "supercritical smooth (i)"
    elif not sup.any():
        state = "subcritical smooth (ii)"
    else:
        state = "subcritical, nozzle-controlled (choked)"
    if steady_tol > 0 and residual > steady_tol:
        state += (f"; still changing (residual max|d(hW)/dt|/max(hW) = {residual:.2g} > "
                  f"{steady_tol:g})")
    return state


def _steady_for_exit(p: ShallowProblem, nx: int, h_exit: float | None):
    """The steady state (Eq. 2.11) of the unsteady run's exit: with a held depth the
    exit-controlled state; with the free overfall the nozzle-controlled state of the inflow's
    mass flux where the smooth subcritical state (ii) would need its exit depth held."""
    st = steady_solution(p.froude, p.inflow_depth, p.channel, p.model, nx=nx, h_exit=h_exit)
    over = st.info.pop("overfall_froude", None)
    if h_exit is None and over is not None:
        h = depth(over, st.W, st.Q, p.model.gn)
        st = replace(st, F=over, h=h, u=over * np.sqrt(p.model.gn * h),
                     regime="subcritical, free overfall (nozzle-controlled)")
    return st


def solve_shallow2d_problem(p: ShallowProblem, nx: int, ny: int, t_end: float, *,
                            K: float = 1.0, cfl: float = 0.4, steady_tol: float = 1e-8,
                            quiet: bool = True) -> xr.Dataset:
    """The depth-averaged 2D equations (Eq. 2.1) on the contraction, marched to steady state
    from the uniform inflow state; its width average beside the 1D profiles (steady ODE,
    and the 1D unsteady scheme with the same boundaries) for comparison (Sec. 2.3)."""
    from granular_cg.continuum.shallow2d import solve_shallow2d

    res = solve_shallow2d(p.channel, p.model, p.inflow_depth, p.inflow_velocity, nx, ny,
                          t_end, K=K, cfl=cfl, steady_tol=steady_tol, quiet=quiet, n_out=1)
    g = res.grid
    x = 0.5 * (g.xf[:-1] + g.xf[1:])
    eta = np.linspace(-1.0, 1.0, ny + 1)
    eta = 0.5 * (eta[:-1] + eta[1:])
    h, u, v = res.h[-1], res.u[-1], res.v[-1]
    F = np.hypot(u, v) / np.sqrt(p.model.gn * h)
    hb, ub = res.width_average()
    eq = ("h_t + div(h u) = 0, (h u)_t + div(h u u + g_n K h^2 I/2) = "
          "g_n h (tan(theta) e_x - mu u/|u|)")
    two = ("x", "eta")
    ds = xr.Dataset(
        {"h": (two, h, {"long_name": "flow depth", "units": "d", "equation": eq}),
         "u": (two, u, {"long_name": "depth-averaged downslope velocity",
                        "units": "sqrt(g d)"}),
         "v": (two, v, {"long_name": "depth-averaged cross-slope velocity",
                        "units": "sqrt(g d)"}),
         "froude": (two, F, {"long_name": "Froude number |u|/sqrt(g cos(theta) h)",
                             "units": "1"}),
         "h_width_averaged": _var("h", hb, definition="(1/W) int h dy"),
         "u_width_averaged": _var("u", ub, definition="int h u dy / int h dy")},
        coords={"x": ("x", x, {"long_name": "downslope position (cell centres)",
                               "units": "d"}),
                "eta": ("eta", eta, {"long_name": "mapped cross-slope coordinate 2y/W(x)",
                                     "units": "1"}),
                "y": (two, g.yc, {"long_name": "cross-slope position of the cell centroid",
                                  "units": "d"}),
                "W": ("x", g.W, {"long_name": "channel width W(x)", "units": "d"})})
    st = steady_solution(p.froude, p.inflow_depth, p.channel, p.model, nx=4 * nx + 1)
    ds["h_steady_1d"] = _var("h", np.interp(x, st.x, st.h), equation="Eq. 2.11 (RK4)")
    ds.attrs.update({**p.attrs(), "method": "2d", "equation": eq + " (thesis Eq. 2.1)",
                     "scheme": "HLL finite volumes on a mapped quadrilateral grid, MUSCL "
                               "(minmod), SSP-RK2", "K": K, "cfl": cfl, "nx": nx, "ny": ny,
                     "steps": res.steps, "t_final": float(res.t[-1]),
                     "final_residual": res.residual, "steady_regime_1d": st.regime,
                     "steady_shock_x_1d": st.shock_x,
                     "boundaries": "inflow h0, u0, v = 0 at x = 0; reflecting walls at "
                                   "y = +-W(x)/2; free outflow at the exit (as the 1D scheme)"})
    return finish(ds, "depth-averaged 2D shallow granular flow through a contraction "
                      "(thesis Eq. 2.1)")
