"""Benchmarks of the continuum solvers: convergence tables and timings against plain
reference implementations measured in the same run (ratios, not absolute times).

    python benchmarks/bench_continuum.py [--quick]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np

from granular_cg.continuum.channel import Channel
from granular_cg.continuum.friction import FrictionLaw
from granular_cg.continuum.segregation_analytic import HomogeneousShocks
from granular_cg.continuum.segregation_flux import PressureScaling, VelocityProfile
from granular_cg.continuum.segregation_numerics import (
    inflow_profile,
    march_steady,
    triple_point_estimate,
)
from granular_cg.continuum.shallow_steady import (
    ShallowModel,
    inviscid_froude,
    march,
    mass_flux,
    steady_solution,
)
from granular_cg.continuum.shallow_unsteady import solve_shallow_unsteady


def reference_godunov_march(closure, S, phi, length, nsteps):
    """Plain per-cell first-order Godunov march in psi (the textbook loop), for timing."""
    nz = len(phi)
    dpsi = 1.0 / nz
    dx = length / nsteps
    phi = list(phi)
    for _ in range(nsteps):
        J = [0.0] * (nz + 1)
        for i in range(1, nz):
            lo, hi = phi[i - 1], phi[i]
            a, b = min(lo, hi), max(lo, hi)
            pts = [a, b] + [e for e in closure.extrema if a < e < b]
            vals = [-S * float(closure.G(p)) for p in pts]
            J[i] = min(vals) if lo <= hi else max(vals)
        phi = [phi[i] - dx / dpsi * (J[i + 1] - J[i]) for i in range(nz)]
    return np.array(phi)


def segregation_table(sizes):
    c = PressureScaling(1.4, 1.0, 3.0)
    prof = VelocityProfile(0.0)
    phi0 = 0.5
    exact = HomogeneousShocks(phi0, c.sa - 1.0, c.sa)
    L = 2 * exact.x_triple
    print("\nsteady segregation, homogeneous inflow, s = 1.4, a = 3, S_r = 1.744, phi0 = 0.5")
    print(f"{'limiter':8s} {'nz':>5s} {'L1 error':>11s} {'order':>6s} {'x_t err/dx':>10s} "
          f"{'steps':>6s} {'time s':>7s}")
    for lim in ("none", "minmod", "mc"):
        prev = None
        for nz in sizes:
            t0 = time.perf_counter()
            r = march_steady(c, prof, 1.0, inflow_profile("homogeneous", phi0,
                                                          np.linspace(0, 1, nz + 1), 1.4),
                             L, nz, limiter=lim)
            dt = time.perf_counter() - t0
            ref = np.stack([exact.cell_average_psi(x, r.psi_edges) for x in r.x])
            err = np.abs(r.phi - ref).mean() * L
            xt = triple_point_estimate(r, phi0)
            order = f"{math.log2(prev / err):6.2f}" if prev else "     -"
            print(f"{lim:8s} {nz:5d} {err:11.3e} {order} {(xt - exact.x_triple) / (L / nz):10.2f} "
                  f"{r.steps:6d} {dt:7.3f}")
            prev = err


def segregation_timing(nz):
    c = PressureScaling(1.4, 1.0, 3.0)
    phi_in = inflow_profile("homogeneous", 0.5, np.linspace(0, 1, nz + 1), 1.4)
    L = 1.0
    t0 = time.perf_counter()
    r = march_steady(c, VelocityProfile(0.0), 1.0, phi_in, L, 1, limiter="none", cfl=0.45)
    t_vec = time.perf_counter() - t0
    # the vectorised run uses SSP-RK2 (two flux evaluations per step): compare per evaluation
    t0 = time.perf_counter()
    reference_godunov_march(c, 1.0, phi_in, L, r.steps)
    t_ref = time.perf_counter() - t0
    print(f"\nGodunov flux evaluations, nz = {nz}, {r.steps} steps: vectorised (2 per step) "
          f"{t_vec:.3f} s, plain loop (1 per step) {t_ref:.3f} s, "
          f"speed-up per evaluation x{2 * t_ref / t_vec:.1f}")


def rk4_table():
    model = ShallowModel(26.0)
    ch = Channel(1.0, 6.0, 11.0, 0.8, 0.05)
    F0 = 3.0
    exact = inviscid_froude(float(ch.Wc), F0, "super")
    print("\nRK4 march of Eq. 2.11, inviscid, F0 = 3, Bc = 0.8, against Eq. 2.13")
    prev = None
    for n in (25, 50, 100, 200, 400):
        m = march(np.float64(F0), np.float64(0.0), ch.x_end,
                  np.float64(mass_flux(F0, 1.0, 1.0, model.gn)), ch, model, n=n)
        err = abs(float(m.F[-1]) - exact)
        order = f"{math.log2(prev / err):6.2f}" if prev else "     -"
        print(f"  n = {n:4d}  error {err:10.3e}  order {order}")
        prev = err


def shallow_table(sizes):
    law = FrictionLaw(20.8, 32.8, 3.07, 0.63, 0.0, 1.0)
    model = ShallowModel(26.0, law)
    W0, F0, bc = 20.0, 3.0, 0.6
    ch = Channel(W0, 6 * W0, 11 * W0, bc, 0.05 * W0)
    h0 = float(model.normal_depth(F0))
    u0 = F0 * math.sqrt(model.gn * h0)
    st = steady_solution(F0, h0, ch, model, nx=4001, n=4000)
    print("\nunsteady HLL (Eq. 2.2) relaxed to steady, F0 = 3, Bc = 0.6, friction; error "
          "against the RK4 ODE profile")
    prev = None
    for nx in sizes:
        t0 = time.perf_counter()
        r = solve_shallow_unsteady(ch, model, h0, u0, nx, 400.0, steady_tol=1e-10)
        dt = time.perf_counter() - t0
        err = float(np.mean(np.abs(r.h[-1] - np.interp(r.x, st.x, st.h)))) / h0
        order = f"{math.log2(prev / err):6.2f}" if prev else "     -"
        print(f"  nx = {nx:4d}  L1(h)/h0 {err:10.3e}  order {order}  steps {r.steps:6d}  "
              f"{dt:6.2f} s  ({1e6 * dt / (r.steps * nx):.2f} us per cell-step)")
        prev = err


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="smaller grids")
    args = ap.parse_args()
    segregation_table((50, 100, 200) if args.quick else (50, 100, 200, 400, 800))
    segregation_timing(40 if args.quick else 100)
    rk4_table()
    shallow_table((50, 100) if args.quick else (50, 100, 200, 400))


if __name__ == "__main__":
    main()
