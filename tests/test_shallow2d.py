"""The depth-averaged 2D shallow-flow solver (Eq. 2.1) against the 1D theory (Sec. 2.3)."""

from __future__ import annotations

import numpy as np
import pytest

from granular_cg.continuum.shallow2d import solve_shallow2d
from granular_cg.continuum.shallow_solve import ShallowProblem, solve_shallow_steady
from granular_cg.continuum.shallow_steady import ShallowModel
from granular_cg.continuum.shallow_unsteady import solve_shallow_unsteady


def _problem(F0, bc):
    return ShallowProblem(froude=F0, bc=bc, model=ShallowModel(26.0), w0=1.0, radius=0.05)


def _centres(r):
    return 0.5 * (r.grid.xf[:-1] + r.grid.xf[1:])


def test_a_uniform_layer_at_rest_stays_at_rest():
    """Edges close exactly around every quadrilateral (slanted walls included), so pressure
    fluxes cancel: well balanced to rounding until the exit's overfall signal arrives."""
    p = _problem(1.0, 0.6)
    r = solve_shallow2d(p.channel, p.model, 1.0, 0.0, 110, 6, 0.1, n_out=1, cfl=0.4)
    # the numerical domain of dependence: two cells per stage (MUSCL), two stages per step
    dx = float(r.grid.xf[1] - r.grid.xf[0])
    far = _centres(r) < float(p.channel.x_end) - (4 * r.steps + 1) * dx
    assert np.any(far & (_centres(r) > p.channel.x_m + 1.0))  # slanted-wall cells included
    assert np.abs(r.h[-1][far] - 1.0).max() < 1e-13
    assert np.abs(r.u[-1][far]).max() < 1e-13 and np.abs(r.v[-1][far]).max() < 1e-13
    assert np.any(~far)  # the overfall did drain the last cells


def test_supercritical_width_average_converges_to_the_1d_profile():
    """Region (i), F0 = 3, Bc = 0.6 (thesis Fig. 2.8): the width-averaged depth approaches
    the 1D steady solution at first order (the cross-waves from the contraction's corners
    are resolved more sharply on finer grids)."""
    p = _problem(3.0, 0.6)
    one = solve_shallow_steady(p, nx=1601)
    errors = []
    for nx, ny in ((120, 8), (240, 16)):
        r = solve_shallow2d(p.channel, p.model, p.inflow_depth, p.inflow_velocity, nx, ny,
                            40.0, n_out=1, steady_tol=1e-8)
        assert r.residual < 1e-8
        hb, ub = r.width_average()
        h1 = np.interp(_centres(r), one.x.values, one.h.values)
        errors.append(np.abs(hb - h1).max() / p.inflow_depth)
    assert errors[0] < 0.08 and errors[1] < 0.045
    assert errors[1] < 0.6 * errors[0]


def test_subcritical_width_average_matches_the_1d_scheme_with_the_same_boundaries():
    """Region (ii), F0 = 0.5, Bc = 0.9: against the 1D unsteady scheme (inflow h0, u0; free
    overfall at the exit), both marched to steady state."""
    p = _problem(0.5, 0.9)
    one = solve_shallow_unsteady(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 480,
                                 300.0, steady_tol=1e-7, n_out=10)
    r = solve_shallow2d(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 120, 8, 300.0,
                        n_out=1, steady_tol=1e-7)
    hb, _ = r.width_average()
    h1 = np.interp(_centres(r), one.x, one.h[-1])
    assert np.abs(hb - h1).max() / p.inflow_depth < 0.02


@pytest.mark.slow
def test_a_steady_shock_stands_in_the_contraction_near_the_1d_position():
    """Region (iv) with a Weinhart-type law, F0 = 1.57, Bc = 0.76 (W0 = 20): the width-
    averaged 2D jump stands in the contraction just upstream of the 1D position (154.74 at
    50 x 2, 154.91 at 100 x 4, 154.96 at 200 x 8 against 155.05 in 1D: the gap halves with
    the cells; docs/science.md sec. 6). Before the walls stopped leaking mass it stood at
    136.4 and 146.3 on the two coarser grids."""
    from granular_cg.continuum.friction import FrictionLaw

    law = FrictionLaw(17.56, 32.26, 3.84, 0.19, 0.045)
    p = ShallowProblem(froude=1.57, bc=0.76, model=ShallowModel(26.0, law), w0=20.0,
                       radius=0.05)
    one = solve_shallow_steady(p, nx=801)
    assert one.attrs["regime"] == "steady shock in the contraction (iv)"
    r = solve_shallow2d(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 100, 4, 3000.0,
                        n_out=1, steady_tol=1e-6)
    assert r.residual < 1e-6
    hb, _ = r.width_average()
    xc = _centres(r)
    k = int(np.argmax(np.diff(hb)))
    shock = 0.5 * (xc[k] + xc[k + 1])
    assert p.channel.x_m < shock < one.attrs["shock_x"]
    assert one.attrs["shock_x"] - shock < 2.2  # one cell; 0.14 by sub-cell interpolation


def test_the_cross_section_flux_is_conserved():
    """Region (i), F0 = 3, Bc = 0.6: the scheme's face-flux sums through every x-face agree
    with the inflow's h0 u0 W0 to 1e-6 at steady state (the walls' HLL flux once let mass
    through: 2 % lost along the contraction at 120 x 8); a subcritical inflow's face carries
    its prescribed flux exactly at any time."""
    p = _problem(3.0, 0.6)
    r = solve_shallow2d(p.channel, p.model, p.inflow_depth, p.inflow_velocity, 40, 4, 40.0,
                        n_out=1, steady_tol=1e-10)
    assert r.residual < 1e-10
    Q0 = p.inflow_depth * p.inflow_velocity * p.w0
    assert np.abs(r.section_flux() / Q0 - 1).max() < 1e-6
    sub = _problem(0.5, 0.9)
    r = solve_shallow2d(sub.channel, sub.model, sub.inflow_depth, sub.inflow_velocity, 20, 2,
                        5.0, n_out=1, h_init=0.5 * sub.inflow_depth)
    Q0 = sub.inflow_depth * sub.inflow_velocity * sub.w0
    assert r.section_flux()[0] == pytest.approx(Q0, rel=1e-13)
