"""Shallow-layer contraction flow: inviscid closed forms (Eq. 2.13, 2.14), RK4 order, the
regularised critical nozzle (App. A.1.5), the unsteady HLL scheme against the steady ODE and
Rankine-Hugoniot (Eq. 2.17-2.19)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granular_cg.continuum.channel import Channel
from granular_cg.continuum.friction import FrictionLaw
from granular_cg.continuum.shallow_steady import (
    ShallowModel,
    conjugate_ratio,
    critical_bc,
    critical_froude_inviscid,
    critical_point,
    inviscid_froude,
    march,
    mass_flux,
    nozzle_relation,
    steady_solution,
    upstream_froude_from_nozzle,
    width_relation,
)
from granular_cg.continuum.shallow_unsteady import froude, solve_shallow_unsteady
from granular_cg.errors import GranflowError

LAW = FrictionLaw(20.8, 32.8, 3.07, 0.63, 0.0, 1.0)
INVISCID = ShallowModel(26.0)
FRICTION = ShallowModel(26.0, LAW)


def channel(bc, W0=1.0, R=0.05):
    return Channel(W0, 6 * W0, 11 * W0, bc, R * W0)


@pytest.mark.parametrize("bc", [0.05, 0.3, 0.6, 0.9, 0.999])
def test_nozzle_relation_holds_on_both_branches(bc):
    sub = critical_froude_inviscid(bc, "sub")
    sup = critical_froude_inviscid(bc, "super")
    assert sub < 1 < sup
    for F0 in (sub, sup):
        assert abs(F0 * (3 / (2 + F0 ** 2)) ** 1.5 - bc) < 1e-10  # Eq. 2.14
        # Eq. 2.13 evaluated at the critical nozzle F = 1 is Eq. 2.14
        assert abs(width_relation(1.0, F0) - bc) < 1e-10


def test_rk4_is_fourth_order_against_the_closed_form():
    ch = channel(0.8)
    for F0, branch in ((3.0, "super"), (0.3, "sub")):
        Q = mass_flux(F0, 1.0, 1.0, INVISCID.gn)
        exact = inviscid_froude(float(ch.Wc), F0, branch)
        err = []
        for n in (30, 60, 120):
            m = march(np.float64(F0), np.float64(0.0), ch.x_end, np.float64(Q), ch, INVISCID,
                      n=n)
            assert not m.choked
            err.append(abs(float(m.F[-1]) - exact))
        orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
        assert np.all(orders > 3.5), (err, orders)


def test_critical_point_slope_is_that_of_eq_a34():
    ch = channel(0.5, R=0.1)
    cp = critical_point(np.float64(1.0), ch, INVISCID)
    W, _, Wpp = ch.width(np.float64(cp.x))
    R = ch.R
    assert float(Wpp) == pytest.approx(1 / R)
    assert float(cp.slope_sub) == pytest.approx(math.sqrt(3 / (4 * float(W) * R)), rel=1e-12)
    assert float(cp.slope_super) == pytest.approx(-float(cp.slope_sub))


def test_width_is_continuous_with_a_tangent_fillet():
    ch = channel(0.4, R=0.2)
    x = np.linspace(6.5, float(ch.x_end), 20001)  # past the kink at x_m
    W, Wp, _ = ch.width(x)
    assert np.max(np.abs(np.diff(W))) < 1e-3
    assert np.max(np.abs(np.diff(Wp))) < 0.02  # W' continuous through the tangent points
    assert float(W[-1]) == pytest.approx(0.4) and float(Wp[-1]) == pytest.approx(0.0, abs=1e-6)


def test_bisection_and_nozzle_iteration_reproduce_eq_2_14():
    F0 = np.array([0.3, 0.7, 1.6, 3.0])
    bc = critical_bc(F0, np.ones(4), 0.0, INVISCID, Channel(1.0, 6.0, 11.0, 1.0, 0.02), n=300,
                     iterations=30)
    assert np.allclose(bc, nozzle_relation(F0), atol=2e-4)
    for b, branch in ((0.6, "sub"), (0.6, "super")):
        F = upstream_froude_from_nozzle(channel(b, R=0.02), INVISCID, 1.0, branch=branch,
                                        n=600)
        assert F == pytest.approx(critical_froude_inviscid(b, branch), rel=2e-4)


def test_uniform_frictional_flow_is_an_exact_steady_state():
    ch = channel(1.0, W0=20.0)
    h0 = float(FRICTION.normal_depth(2.0))
    assert float(LAW.mu(h0, 2.0)) == pytest.approx(FRICTION.tan_theta, rel=1e-14)
    sol = steady_solution(2.0, h0, ch, FRICTION, nx=51, n=200)
    assert np.max(np.abs(sol.F - 2.0)) < 1e-12
    u0 = 2.0 * math.sqrt(FRICTION.gn * h0)
    res = solve_shallow_unsteady(ch, FRICTION, h0, u0, 40, 20.0, h_init=h0, u_init=u0)
    assert np.max(np.abs(res.h[-1] / h0 - 1)) < 1e-12


def test_well_balanced_at_rest_in_a_contraction():
    ch = channel(0.4, W0=20.0)
    res = solve_shallow_unsteady(ch, INVISCID, 2.0, 0.0, 100, 40.0, h_init=2.0, u_init=0.0,
                                 n_out=1)
    upstream = res.x < 100.0  # the outflow disturbance travels < sqrt(g h) t ~ 55
    assert np.max(np.abs(res.h[-1][upstream] - 2.0)) < 1e-12
    assert np.max(np.abs(res.u[-1][upstream])) < 1e-12


def test_unsteady_supercritical_flow_reaches_the_steady_ode_profile():
    W0, F0, bc = 20.0, 3.0, 0.6
    ch = channel(bc, W0=W0)
    h0 = float(FRICTION.normal_depth(F0))
    u0 = F0 * math.sqrt(FRICTION.gn * h0)
    st = steady_solution(F0, h0, ch, FRICTION, nx=2001, n=3000)
    assert st.regime.startswith("supercritical smooth")
    errors = []
    for nx in (50, 100):
        res = solve_shallow_unsteady(ch, FRICTION, h0, u0, nx, 300.0, steady_tol=1e-10)
        assert res.residual < 1e-8
        mass = res.mass - res.mass[0] - (res.inflow - res.outflow)
        assert np.max(np.abs(mass)) < 1e-9 * res.mass.max()
        errors.append(np.mean(np.abs(res.h[-1] - np.interp(res.x, st.x, st.h))) / h0)
    assert errors[1] < 5e-4
    assert errors[0] / errors[1] > 3.0  # second order in L1


def test_captured_steady_shock_satisfies_rankine_hugoniot():
    W0, F0, bc = 20.0, 2.0, 0.5
    ch = channel(bc, W0=W0)
    h0 = float(FRICTION.normal_depth(F0))
    u0 = F0 * math.sqrt(FRICTION.gn * h0)
    st = steady_solution(F0, h0, ch, FRICTION, nx=2001, n=3000)
    assert "steady shock" in st.regime
    nx = 80
    res = solve_shallow_unsteady(ch, FRICTION, h0, u0, nx, 800.0)
    h, u = res.h[-1], res.u[-1]
    i = int(np.argmax(np.abs(np.diff(h))))
    a, b = i - 2, i + 3
    dx = res.x[1] - res.x[0]
    assert abs(res.x[i] + dx / 2 - st.shock_x) < 2 * dx
    # Eq. 2.17 (s = 0): mass flux continuous; Eq. 2.19: conjugate depths
    assert h[b] * u[b] * res.W[b] == pytest.approx(h[a] * u[a] * res.W[a], rel=0.01)
    Fu = float(froude(h[a], u[a], FRICTION.gn))
    assert h[b] / h[a] == pytest.approx(float(conjugate_ratio(Fu)), rel=0.05)


def test_conjugate_ratio_solves_the_momentum_jump():
    F = np.linspace(1.0, 5.0, 9)
    H = conjugate_ratio(F)
    assert np.allclose(F ** 2, 0.5 * H * (1 + H), rtol=1e-13)  # Eq. 2.19 with s = 0


def test_bad_geometry_and_parameters_are_rejected():
    with pytest.raises(GranflowError, match="Bc"):
        Channel(1.0, 6.0, 11.0, 1.2, 0.05)
    with pytest.raises(GranflowError, match="W0"):
        Channel(-1.0, 6.0, 11.0, 0.5, 0.05)
    with pytest.raises(GranflowError, match="theta"):
        ShallowModel(40.0, LAW)
    with pytest.raises(GranflowError, match="inflow"):
        solve_shallow_unsteady(channel(0.5), INVISCID, -1.0, 1.0, 10, 1.0)


def test_the_bore_of_region_iii_moves_as_rankine_hugoniot_says():
    """Inviscid F0 = 2, Bc = 0.4 (region iii): the jump formed at the contraction runs
    upstream; the unsteady scheme's bore keeps the speed and the depth behind it that Eq.
    2.27 with S != 0 gives for a subcritical nozzle-controlled state behind it."""
    from granular_cg.continuum.shallow_bore import upstream_bore
    from granular_cg.continuum.shallow_solve import ShallowProblem

    p = ShallowProblem(froude=2.0, bc=0.4, model=ShallowModel(26.0), w0=20.0)
    b = upstream_bore(p.inflow_depth, p.inflow_velocity, 0.4, p.model.gn)
    assert b.speed < 0 and b.froude < 1 and b.h > p.inflow_depth
    r = solve_shallow_unsteady(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 440,
                               400.0, n_out=40, h_init=p.inflow_depth,
                               u_init=p.inflow_velocity)
    up = r.x < p.channel.x_m
    track = []
    for k in range(len(r.t)):
        j = int(np.argmax(np.diff(r.h[k][up])))
        x = 0.5 * (r.x[up][j] + r.x[up][j + 1])
        if 20 < x < 100:
            behind = r.h[k][(r.x > x + 5) & (r.x < x + 15)].mean()
            track.append((r.t[k], x, behind))
    t, x, behind = map(np.array, zip(*track, strict=True))
    assert len(t) >= 5
    assert np.polyfit(t, x, 1)[0] == pytest.approx(b.speed, rel=0.05)
    assert np.median(behind) == pytest.approx(b.h, rel=0.01)


WEINHART = FrictionLaw(17.56, 32.26, 3.84, 0.19, 0.045, 1.0)


def test_the_bore_theory_without_friction_is_the_closed_form():
    """frictional_bore with mu = tan(theta) (the march from the regularised critical point,
    the storage sweeps) reduces to the inviscid bore of Eq. 2.27 and keeps its speed."""
    from granular_cg.continuum.shallow_bore import frictional_bore, upstream_bore
    from granular_cg.continuum.shallow_solve import ShallowProblem

    p = ShallowProblem(froude=2.0, bc=0.4, model=ShallowModel(26.0), w0=20.0)
    exact = upstream_bore(p.inflow_depth, p.inflow_velocity, 0.4, p.model.gn)
    t = frictional_bore(2.0, p.inflow_depth, p.channel, p.model, positions=5, sweeps=2)
    assert np.allclose(t.speed, exact.speed, rtol=2e-4)  # RK4 (800 steps) and the fillet
    assert np.allclose(t.h, exact.h, rtol=5e-5)
    assert np.isnan(t.arrest_x) and "constant speed" in t.status


def _bore_path(r, h0: float, x_m: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, x_b, depth behind) of the jump in an unsteady run: x_b where h first rises
    half-way from h0 to its maximum upstream of x_m, the depth behind extrapolated back to
    x_b by a line through h on [x_b + 3, x_b + 15] (over the oscillations behind a jump)."""
    out = []
    for k in range(len(r.t)):
        h = r.h[k]
        level = h0 + 0.5 * (h[r.x < x_m].max() - h0)
        j = int(np.nonzero(h > level)[0][0])
        if j == 0 or h.max() < 1.5 * h0:
            continue
        xb = r.x[j - 1] + (level - h[j - 1]) / (h[j] - h[j - 1]) * (r.x[j] - r.x[j - 1])
        near = (r.x > xb + 3) & (r.x < xb + 15)
        out.append((r.t[k], xb, np.polyval(np.polyfit(r.x[near], h[near], 1), xb)))
    return tuple(np.array(v) for v in zip(*out, strict=True))


def test_the_frictional_bore_slows_as_the_unsteady_solver_says():
    """Weinhart-type law, theta = 26, F0 = 3, Bc = 0.35 (region iii, no steady shock): the
    jump formed at the nozzle runs up the inflow and slows down. Once it is more than half
    the upstream channel away from the contraction (x_b in [10, 60], where the formation
    transient has decayed) the unsteady scheme (220 cells) moves it at the theory's S(x_b)
    within 3 % and leaves behind it the theory's depth within 1 %; without the storage term
    of the mass balance (one sweep, the purely quasi-steady jump) the speed is ~10 % off."""
    from granular_cg.continuum.shallow_bore import frictional_bore
    from granular_cg.continuum.shallow_solve import ShallowProblem

    model = ShallowModel(26.0, WEINHART)
    p = ShallowProblem(froude=3.0, bc=0.35, model=model)
    h0, x_m = p.inflow_depth, float(p.channel.x_m)
    theory = frictional_bore(3.0, h0, p.channel, model, positions=13, n=400)
    assert np.isnan(theory.arrest_x) and theory.status.startswith("decelerates")
    r = solve_shallow_unsteady(p.channel, model, h0, p.inflow_velocity, 220, 104.0, n_out=52,
                               h_init=h0, u_init=p.inflow_velocity)
    t, xb, behind = _bore_path(r, h0, x_m)
    speed = np.gradient(xb, t)
    window = (xb > 10) & (xb < 60)
    assert window.sum() >= 10
    S = np.interp(xb[window], theory.x, theory.speed)
    assert np.max(np.abs(speed[window] / S - 1)) < 0.03
    assert np.median(np.abs(behind[window] / np.interp(xb[window], theory.x, theory.h) - 1)) \
        < 0.01
    # it decelerates: slower near the inflow than half-way up, in both
    assert abs(np.interp(10, theory.x, theory.speed)) < 0.95 * abs(
        np.interp(60, theory.x, theory.speed))
    assert abs(speed[window][-1]) < 0.95 * abs(speed[window][0])
    plain = frictional_bore(3.0, h0, p.channel, model, positions=13, n=400, sweeps=1)
    S_plain = np.interp(xb[window], plain.x, plain.speed)
    assert np.max(np.abs(speed[window] / S_plain - 1)) > 0.05


def test_a_subcritical_inflow_holds_its_mass_flux():
    """Inviscid F0 = 0.4, Bc = 0.97, h0 = 1 (W0 = 20): the inflow face carries h0 u0 W0 =
    7.58 at every step (imposing h0 and u0 both through a ghost cell let 9.5 in), and the
    boundary state keeps the outgoing invariant u - 2c of the first cell."""
    from granular_cg.continuum.shallow_boundaries import inflow_state

    ch = channel(0.97, W0=20.0)
    u0 = 0.4 * math.sqrt(INVISCID.gn)
    r = solve_shallow_unsteady(ch, INVISCID, 1.0, u0, 40, 200.0, n_out=4)
    Q = u0 * 20.0
    assert np.allclose(np.diff(r.inflow) / np.diff(r.t), Q, rtol=1e-12, atol=0)
    h1, u1 = r.h[-1][0], r.u[-1][0]
    hb, ub, held = inflow_state(1.0, u0, h1, u1, INVISCID.gn)
    assert held and hb * ub == pytest.approx(u0, rel=1e-14)
    gn = INVISCID.gn
    assert ub - 2 * math.sqrt(gn * hb) == pytest.approx(u1 - 2 * math.sqrt(gn * h1), rel=1e-13)
    # a supercritical inflow imposes both
    assert inflow_state(1.0, 3.0, h1, u1, gn)[2] == np.False_


def _weinhart_problem(F0: float, bc: float):
    from granular_cg.continuum.shallow_solve import ShallowProblem

    return ShallowProblem(froude=F0, bc=bc, model=ShallowModel(26.0, WEINHART))


def test_regime_ii_reaches_the_steady_state_its_exit_selects():
    """Weinhart-type law, F0 = 0.4, Bc = 0.97 (region ii): the steady march from the inflow
    (Fig. 2.7 (ii)) leaves the exit subcritical (F = 0.48, h = 6.76), so it is steady only with
    that exit depth held; an open exit (free overfall) draws the flow down to the
    nozzle-controlled state of the same mass flux (F = 1 at the critical point). From the
    default start (h0/2, u0/2) the unsteady solver reaches each with its exit condition,
    where before it reached the overfall state and was compared with the held one (35 % off
    in depth at the exit)."""
    from granular_cg.continuum.shallow_steady import depth

    p = _weinhart_problem(0.4, 0.97)
    st = steady_solution(0.4, p.inflow_depth, p.channel, p.model, nx=401, n=1000)
    assert st.regime == "subcritical smooth (ii)" and st.info["froude_exit"] < 0.5
    h_over = depth(st.info["overfall_froude"], st.W, st.Q, p.model.gn)
    assert h_over[-1] < 0.75 * st.h[-1]  # the two states differ
    for h_exit, h_ref in ((st.info["h_exit"], st.h), (None, h_over)):
        r = solve_shallow_unsteady(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 30,
                                   600.0, n_out=2, steady_tol=1e-7, h_exit=h_exit)
        assert r.residual < 1e-7
        err = np.abs(r.h[-1] / np.interp(r.x, st.x, h_ref) - 1)
        assert err.max() < 0.03, (h_exit, err.max())  # 30 cells: 2.4 % and 0.2 %
    held = steady_solution(0.4, p.inflow_depth, p.channel, p.model, nx=401, n=1000,
                           h_exit=st.info["h_exit"])
    assert np.allclose(held.h, st.h, rtol=1e-9)  # the held exit depth gives back (ii)


def test_the_shock_branch_at_f0_3_bc_05_is_unstable():
    """Weinhart-type law, F0 = 3, Bc = 0.5 (the multiple-state region): the steady solver's
    shock at x = 188.3 is a root where the depth behind the jump falls through the conjugate
    depth, so it is reported unstable; the unsteady solver started from that state with the
    jump nudged 5 d downstream washes it out to the smooth state (i), nudged 5 d upstream
    runs it up as a bore (iii)."""
    p = _weinhart_problem(3.0, 0.5)
    st = steady_solution(3.0, p.inflow_depth, p.channel, p.model, nx=1001, n=1500,
                         branch="shock")
    assert st.shock_x == pytest.approx(188.3, abs=0.1)
    assert st.info["shock_stable"] == [False] and "unstable" in st.info["shock_stability"]
    nx = 80
    xc = (np.arange(nx) + 0.5) * float(p.channel.x_end) / nx
    moved = []
    for nudge in (5.0, -5.0):
        h0 = np.interp(xc - nudge, st.x, st.h, left=p.inflow_depth)
        u0 = np.interp(xc - nudge, st.x, st.u, left=p.inflow_velocity)
        r = solve_shallow_unsteady(p.channel, p.model, p.inflow_depth, p.inflow_velocity, nx,
                                   100.0, n_out=1, h_init=h0, u_init=u0)
        F = froude(r.h[-1], r.u[-1], p.model.gn)
        jumps = np.flatnonzero((F[:-1] > 1) & (F[1:] < 1))
        moved.append(float(xc[jumps[0]]) if jumps.size else np.inf)
    assert moved[0] > float(p.channel.x_c)  # swept out of the contraction
    assert moved[1] < st.shock_x - 15.0  # on its way upstream (163.7 at t = 100)
