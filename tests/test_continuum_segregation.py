"""Segregation: exact Godunov flux, analytic shocks (docs/science.md sec. 4), convergence of the
finite-volume solutions to them, conservation and the no-segregation line s^a = r."""

from __future__ import annotations

import numpy as np
import pytest

from granular_cg.continuum.segregation_analytic import HomogeneousShocks
from granular_cg.continuum.segregation_flux import (
    PressureScaling,
    StressFractionClosure,
    VelocityProfile,
    godunov_flux,
    make_closure,
)
from granular_cg.continuum.segregation_numerics import (
    inflow_profile,
    inflow_profile_z,
    march_steady,
    solve_unsteady,
    triple_point_estimate,
)
from granular_cg.errors import GranflowError

S, A, PHI0 = 1.4, 3.0, 0.5


def _steady(nz, nx=None, *, phi0=PHI0, r=1.0, sr=1.0, length=None, alpha=0.0):
    c = PressureScaling(S, r, A)
    exact = HomogeneousShocks(phi0, sr * (c.sa - r), c.sa, r)
    L = length if length is not None else 2.0 * exact.x_triple
    res = march_steady(c, VelocityProfile(alpha), sr,
                       inflow_profile("homogeneous", phi0, np.linspace(0, 1, nz + 1), S),
                       L, nx or nz)
    ref = np.stack([exact.cell_average_psi(x, res.psi_edges) for x in res.x])
    return res, ref, exact, L


@pytest.mark.parametrize("closure", [PressureScaling(1.4, 1.0, 3.0),
                                     PressureScaling(0.7, 2.0, 1.0),
                                     StressFractionClosure(1.0, 1.4, 3.0, B1=-0.24),
                                     StressFractionClosure(1.4, 3.0, 3.0, B1=0.9)])
@pytest.mark.parametrize("rate", [1.3, -0.8])
def test_godunov_flux_is_the_exact_min_max(closure, rate):
    rng = np.random.default_rng(1)
    left, right = rng.uniform(0, 1, 300), rng.uniform(0, 1, 300)
    got = godunov_flux(closure, rate, left, right)
    s = np.linspace(0, 1, 20001)
    for lo, hi, g in zip(left, right, got, strict=True):
        seg = np.concatenate([s[(s > min(lo, hi)) & (s < max(lo, hi))], [lo, hi]])
        J = -rate * closure.G(seg)
        want = J.min() if lo <= hi else J.max()
        assert g == pytest.approx(want, abs=1e-8)


def test_flux_vanishes_at_pure_states_and_on_sa_equals_r():
    c = PressureScaling(S, 1.0, A)
    assert np.allclose(c.G(np.array([0.0, 1.0])), 0.0)
    assert np.all(PressureScaling(S, S ** A, A).G(np.linspace(0, 1, 11)) == 0.0)
    # Eq. 4.6: species 1 (small) sinks for s^a > r
    assert np.all(c.G(np.linspace(0.01, 0.99, 50)) > 0)


def test_shock_speeds_are_the_rankine_hugoniot_quotients():
    c = PressureScaling(S, 1.0, A)
    Sr, phi0 = 0.7 * (c.sa - 1.0), 0.3
    exact = HomogeneousShocks(phi0, Sr, c.sa)
    F = c.shape
    x = 0.4 * exact.x_triple
    sh = exact.shocks(x)
    # d psi/dx = -S_r [F]/[phi] (Eq. 4.16-4.18) between (1, phi0) and (phi0, 0)
    assert sh["psi1"] == pytest.approx(-Sr * (F(phi0) - F(1.0)) / (phi0 - 1.0) * x, rel=1e-13)
    assert 1 - sh["psi2"] == pytest.approx(Sr * (F(0.0) - F(phi0)) / (0.0 - phi0) * x, rel=1e-13)
    D = phi0 + (1 - phi0) * c.sa
    assert exact.x_triple == pytest.approx(D / Sr, rel=1e-14)
    assert exact.shocks(exact.x_triple)["psi3"] == pytest.approx(phi0)


def test_characteristic_speed_is_minus_sr_dF():
    c = PressureScaling(S, 1.0, A)
    exact = HomogeneousShocks(0.5, 1.3, c.sa)
    phi = np.linspace(0.05, 0.95, 7)
    assert np.allclose(exact.characteristic_speed(phi), -1.3 * c.dG(phi) / (c.sa - 1.0),
                       atol=1e-8)


def test_steady_solution_converges_at_least_linearly_to_the_shocks():
    errors = []
    for nz in (50, 100, 200):
        res, ref, _, L = _steady(nz)
        errors.append(np.abs(res.phi - ref).mean() * L)
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    assert np.all(orders >= 0.9), (errors, orders)
    assert errors[-1] < 1e-3


@pytest.mark.parametrize("phi0", [0.5, 0.2])
def test_triple_point_within_two_cells(phi0):
    res, _, exact, L = _steady(200, 200, phi0=phi0)
    xt = triple_point_estimate(res, phi0)
    c = PressureScaling(S, 1.0, A)
    assert exact.x_triple == pytest.approx((phi0 + (1 - phi0) * c.sa) / (c.sa - 1.0))
    assert abs(xt - exact.x_triple) <= 2 * L / 200


def test_species_mass_is_conserved_to_round_off():
    res, _, _, _ = _steady(120)
    assert np.max(np.abs(res.flux_integral - PHI0)) < 1e-12
    assert res.phi.min() >= -1e-14 and res.phi.max() <= 1 + 1e-14


def test_nothing_segregates_when_sa_equals_r():
    r = S ** A
    res, _, _, _ = _steady(40, 20, r=r, length=3.0)
    assert np.max(np.abs(res.phi - PHI0)) < 1e-14
    c = PressureScaling(S, r, A)
    un = solve_unsteady(c, VelocityProfile(0.3), 1.0, np.full(10, PHI0), PHI0, 1.0, 10, 0.5, 2)
    assert np.max(np.abs(un.phi - PHI0)) < 1e-14


def test_rising_species_mirror_the_sinking_solution():
    # s^a < r: species 1 rises; the exact solution is the mirror image in psi
    res, ref, exact, L = _steady(100, 60, r=4.0)
    assert exact.S_r < 0
    assert np.abs(res.phi - ref).mean() < 0.01
    assert exact.psi_triple == pytest.approx(1 - PHI0)


def test_unsteady_budget_and_relaxation_to_the_steady_shocks():
    c = PressureScaling(S, 1.0, A)
    prof = VelocityProfile(0.5)
    nz, nx = 24, 40
    exact = HomogeneousShocks(PHI0, c.sa - 1.0, c.sa)
    L = 1.5 * exact.x_triple
    res = solve_unsteady(c, prof, 1.0, inflow_profile_z("homogeneous", PHI0, nz, prof, S),
                         0.2, L, nx, 4.0 * L / 0.5, 4)
    budget = res.mass - res.mass[0] - (res.inflow - res.outflow)
    assert np.max(np.abs(budget)) < 1e-12 * res.mass.max()
    edges = np.linspace(0, 1, nz + 1)
    ref = np.stack([exact.cell_average_z(x, edges, prof) for x in res.x])
    assert np.abs(res.phi[-1] - ref).mean() < 0.03


def test_velocity_profiles_invert_and_have_unit_flux():
    z = np.linspace(0, 1, 41)
    for prof in (VelocityProfile(0.0), VelocityProfile(0.4), VelocityProfile(1.0),
                 VelocityProfile(0.2, "bagnold")):
        assert prof.psi(np.array(1.0)) == pytest.approx(1.0)
        assert np.allclose(prof.z(prof.psi(z)), z, atol=1e-12)
    # Eq. 4.19 for simple shear: z = sqrt(psi)
    assert np.allclose(VelocityProfile(0.0).z(z), np.sqrt(z))


def test_graded_inflow_carries_phi0_of_the_flux():
    edges = np.linspace(0, 1, 101)
    phi = inflow_profile("graded", 0.3, edges, 1.4)
    assert phi @ np.diff(edges) == pytest.approx(0.3)
    assert phi[-1] == 1.0 and phi[0] == 0.0  # small species 1 on top


def test_bagnold_and_stress_fraction_closures_run_and_conserve():
    for c, prof in ((make_closure("pressure-scaling", size_ratio=1.26, density_ratio=0.5,
                                  a=3, shear="bagnold"), VelocityProfile(0.0, "bagnold")),
                    (make_closure("stress-fraction", size_ratio=1.0, density_ratio=1.4, a=3,
                                  B1=-0.24), VelocityProfile(0.0))):
        res = march_steady(c, prof, 0.1 if "bagnold" in c.name else 1.0,
                           inflow_profile("homogeneous", 0.6, np.linspace(0, 1, 41), 1.26),
                           2.0, 10)
        assert np.max(np.abs(res.flux_integral - 0.6)) < 1e-12
        assert np.ptp(res.phi[-1]) > 0.1  # it segregates


@pytest.mark.parametrize("kwargs", [dict(phi0=-0.1), dict(phi0=1.2)])
def test_bad_volume_fraction_is_rejected(kwargs):
    with pytest.raises(GranflowError, match="phi0"):
        HomogeneousShocks(kwargs["phi0"], 1.0, 2.0)
    with pytest.raises(GranflowError, match="phi0"):
        inflow_profile("homogeneous", kwargs["phi0"], np.linspace(0, 1, 5), 1.4)


def test_bad_closure_parameters_are_rejected():
    with pytest.raises(GranflowError, match="size ratio"):
        PressureScaling(-1.0, 1.0, 3.0)
    with pytest.raises(GranflowError, match="alpha"):
        VelocityProfile(1.5)
    with pytest.raises(GranflowError, match="closure"):
        make_closure("nope", size_ratio=1, density_ratio=1, a=1)


@pytest.mark.parametrize("s, r, sinks", [(1.4, 1.0, True), (1.0, 1.4, False),
                                         (0.5, 0.6, False)])
def test_shipped_closure_segregates_table_5_1_mixtures_as_the_dem_does(tmp_path, s, r, sinks):
    """solve segregation (pressure scaling, a = 3, the default) sends species 1 where the
    thesis-stiff DEM of validation/ puts it: down at (1.4, 1), up at (1.0, 1.4) and at
    (0.5, 0.6) (docs/validation.md; the stress-fraction closure with the measured B^1 gets
    (0.5, 0.6) wrong)."""
    import xarray as xr
    from click.testing import CliRunner

    from granular_cg.cli.main import cli

    out = tmp_path / "seg.nc"
    res = CliRunner().invoke(cli, ["solve", "segregation", "--size-ratio", str(s),
                                   "--density-ratio", str(r), "--a", "3", "--sr", "1",
                                   "--nx", "60", "--nz", "40", "-q", "-o", str(out)])
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        outlet = ds["phi"].isel(x=-1)
        bottom, top = float(outlet.isel(z=0)), float(outlet.isel(z=-1))
    assert (bottom > top) == sinks


# --- n species with the pressure scaling of Eq. 4.3 -------------------------------------

def _species(sizes, densities, fractions, *, length=3.0, nx=6, nz=60, sr=1.0):
    from granular_cg.continuum.segregation_species import Mixture, march_species

    mix = Mixture(tuple(sizes), tuple(densities), tuple(fractions), A)
    return mix, march_species(mix, VelocityProfile(0.0), sr, length, nx, nz)


def test_legacy_bidisperse_solve_is_unchanged_at_equal_densities():
    """At r = 1 the volume-averaged and the barycentric frames coincide: `solve segregation`
    gives the outlet column of a small solve as the solver wrote it before the frame was
    unified (identical bits on the machine that recorded them; 1e-14 leaves room for
    another libm)."""
    from granular_cg.continuum.segregation_solve import SegregationProblem, solve_segregation_steady

    outlet = [0.9999999999999959, 0.9999999999999917, 0.9999999999999776, 0.9999999999999437,
              0.9999159741190505, 5.14373973065042e-05, 2.058461483772004e-05,
              7.700060313790135e-06, 2.8692402019778568e-06, 1.4345683794253966e-06]
    ds = solve_segregation_steady(SegregationProblem(nx=12, nz=10))
    assert np.allclose(ds["phi"].values[-1], outlet, rtol=1e-14, atol=0.0)


def test_two_species_flux_is_the_bidisperse_flux_in_the_volume_frame():
    """For n = 2 the pair flux is J^1 = -G(phi) of the bidisperse closure, which is the
    thesis's Eq. 4.9 flux (barycentric w = 0) times rho/rho_2 = (phi + (1 - phi) r)/r: one
    frame for both solvers; no segregation on s^a = r either way."""
    from granular_cg.continuum.segregation_species import Mixture

    phi = np.linspace(0.01, 0.99, 23)
    for s, r in ((1.4, 1.0), (1.26, 0.5), (0.7, 2.0), (1.0, 1.4)):
        mix = Mixture((1.0, s), (1.0, r), (0.5, 0.5), A)
        comp = np.stack([phi, 1 - phi])
        J1 = phi * (1 - phi) * mix.pair_velocity(comp, 0, 1)
        G = PressureScaling(s, r, A).G(phi)
        thesis = (s ** A - r) * phi * (1 - phi) / (phi + (1 - phi) * s ** A)
        assert np.allclose(J1, -G, rtol=1e-13, atol=1e-15)
        assert np.allclose(G, thesis * (phi + (1 - phi) * r) / r, rtol=1e-13, atol=1e-15)
        assert mix.strength == pytest.approx(abs(PressureScaling(s, r, A).strength))
    flat = Mixture((1.0, S), (1.0, S ** A), (0.5, 0.5), A)
    assert np.all(flat.pair_velocity(np.stack([phi, 1 - phi]), 0, 1) == 0)


def test_every_species_volume_flux_is_conserved_exactly():
    mix, res = _species((1.0, 1.4, 2.0), (1.0, 2.0, 0.7), (0.3, 0.3, 0.4), length=2.0)
    assert np.max(np.abs(res.flux_integral - np.array(mix.fractions)[:, None])) < 1e-13
    assert np.max(np.abs(res.phi.sum(axis=0) - 1.0)) < 1e-13
    assert res.phi.min() >= -1e-14 and res.phi.max() <= 1 + 1e-13
    assert np.ptp(res.phi[:, -1], axis=1).min() > 0.5  # and it segregates


def test_three_species_two_of_them_identical_are_the_two_species_solution():
    """Species 2 and 3 alike (same size and density): their sum moves as species 2 of the
    bidisperse mixture, to round-off, with unequal densities too; at equal densities both
    converge to the exact shocks of Eq. 4.16-4.19 as the thesis's solver does."""
    _, three = _species((1.0, 1.4, 1.4), (1.0, 2.0, 2.0), (0.5, 0.2, 0.3), nz=80)
    _, two = _species((1.0, 1.4), (1.0, 2.0), (0.5, 0.5), nz=80)
    assert np.max(np.abs(three.phi[0] - two.phi[0])) < 1e-12
    assert np.max(np.abs(three.phi[1] + three.phi[2] - two.phi[1])) < 1e-12
    assert np.allclose(three.phi[1] * 0.3, three.phi[2] * 0.2, atol=1e-13)  # mixed as fed
    exact = HomogeneousShocks(PHI0, PressureScaling(S, 1.0, A).sa - 1.0, S ** A)
    L = 2.0 * exact.x_triple
    errors = []
    for nz in (50, 100, 200):
        _, res = _species((1.0, S, S), (1.0, 1.0, 1.0), (0.5, 0.25, 0.25), length=L, nx=nz,
                          nz=nz)
        ref = np.stack([exact.cell_average_psi(x, res.psi_edges) for x in res.x])
        errors.append(np.abs(res.phi[0] - ref).mean() * L)
    assert errors[-1] < 2e-3 and errors[0] / errors[-1] > 3.5, errors  # first order or better


def test_far_downstream_the_species_stack_in_pure_layers():
    """The closed-form limit: pure layers ordered by s^a/rho with the inflow shares as
    thicknesses in psi. A dense large species (s = 2, rho = 10: s^3/rho = 0.8) sinks below
    the small one (1): density beats size."""
    from granular_cg.continuum.segregation_species import segregated_layers

    mix, res = _species((1.0, 1.4, 2.0), (1.0, 1.0, 10.0), (0.3, 0.3, 0.4), length=6.0)
    layers = segregated_layers(mix, res.psi_edges)
    assert np.abs(res.phi[:, -1] - layers).mean() < 2e-3
    assert np.array_equal(np.argmax(layers, axis=0)[[0, 30, -1]], [2, 0, 1])
    assert np.allclose(layers @ np.diff(res.psi_edges), mix.fractions)


def test_species_of_equal_mobility_do_not_segregate():
    mix, res = _species((1.0, 2.0, 1.5), (1.0, 8.0, 1.5 ** 3), (0.2, 0.5, 0.3), nx=3)
    assert np.max(np.abs(res.phi - np.array(mix.fractions)[:, None, None])) < 1e-15


@pytest.mark.parametrize("kwargs, message", [
    (dict(sizes=(1.0,), densities=(1.0,), fractions=(1.0,)), "same number"),
    (dict(sizes=(1.0, -1.0), densities=(1.0, 1.0), fractions=(0.5, 0.5)), "size"),
    (dict(sizes=(1.0, 1.4), densities=(1.0, 1.0), fractions=(0.5, 0.6)), "sum to 1"),
])
def test_bad_mixtures_are_rejected(kwargs, message):
    from granular_cg.continuum.segregation_species import Mixture

    with pytest.raises(GranflowError, match=message):
        Mixture(**kwargs)


# --- one reference frame: --species and the bidisperse options ---------------------------

def _outlet_triple_point(x, psi_edges, phi, phi0):
    """Triple point of a steady solution, tracked on the sinking species."""
    from granular_cg.continuum.segregation_numerics import SteadyResult

    if phi[-1, 0] < phi[-1, -1]:  # species 1 rises: follow species 2
        phi, phi0 = 1.0 - phi, 1.0 - phi0
    res = SteadyResult(x, psi_edges, phi, phi @ np.diff(psi_edges), 0)
    return triple_point_estimate(res, phi0)


@pytest.mark.parametrize("s, r, phi0", [(1.4, 1.0, 0.5), (1.0, 1.4, 0.5), (1.4, 2.0, 0.5),
                                        (0.5, 0.6, 0.3), (1.26, 0.5, 0.7)])
def test_species_and_bidisperse_options_give_one_segregation_length(s, r, phi0):
    """The same mixture through `--species 1:1:phi0 --species s:r:1-phi0` and through
    `--size-ratio s --density-ratio r --phi0 phi0`: the same triple point (to 1 %; the
    schemes differ) and the same field, at the volume-frame x_t = phi0 (1 - phi0)/|S_r F|
    (before the frames were unified, (1, 1.4) gave 2.49 against 2.90)."""
    from granular_cg.continuum.segregation_solve import (
        SegregationProblem,
        solve_segregation_species,
        solve_segregation_steady,
    )
    from granular_cg.continuum.segregation_species import Mixture

    p = SegregationProblem(size_ratio=s, density_ratio=r, phi0=phi0, nx=60, nz=60,
                           limiter="minmod")
    L = p.domain_length()
    bi = solve_segregation_steady(p)
    sp = solve_segregation_species(Mixture((1.0, s), (1.0, r), (phi0, 1 - phi0), A), 1.0,
                                   length=L, nx=60, nz=60)
    edges = np.linspace(0, 1, 61)
    x = bi["x"].values
    xt_bi = _outlet_triple_point(x, edges, bi["phi"].values, phi0)
    xt_sp = _outlet_triple_point(x, edges, sp["phi"].values[0], phi0)
    assert xt_sp == pytest.approx(xt_bi, rel=0.01)
    assert xt_bi == pytest.approx(p.segregation_length(), rel=0.03)
    assert np.abs(bi["phi"].values - sp["phi"].values[0]).mean() < 5e-3


def test_volume_frame_shocks_where_admissible():
    """At r != 1 the volume-frame flux need not be concave: the shock solution is used where
    Oleinik's chord condition holds ((1, 1.4), (1.4, 2)) and not where it fails ((2, 0.5):
    F dips 5 % of F(phi0) below the chord of [0, phi0])."""
    ok = HomogeneousShocks(0.5, 1.0 - 1.4, 1.0, 1.4)
    assert ok.admissible() and ok.x_triple == pytest.approx(1.0 * 1.4 / 1.2 / 0.4)
    assert HomogeneousShocks(0.5, 1.4 ** 3 - 2.0, 1.4 ** 3, 2.0).admissible()
    assert not HomogeneousShocks(0.5, 8.0 - 0.5, 8.0, 0.5).admissible()
    c = PressureScaling(1.0, 1.4, A)
    exact = HomogeneousShocks(0.5, c.strength, c.sa, 1.4)
    phi = np.linspace(0.02, 0.98, 9)
    assert np.allclose(exact.characteristic_speed(phi), -c.dG(phi), rtol=1e-6, atol=1e-9)


# --- diffusive remixing (Gray & Chugunov 2006) -------------------------------------------

def _plug_outlet(closure, pe, phi0, *, nz=160, length=8.0, r=1.0, s=1.4):
    from granular_cg.continuum.segregation_diffusion import Remixing
    from granular_cg.continuum.segregation_solve import SegregationProblem, solve_segregation_steady

    p = SegregationProblem(size_ratio=s, density_ratio=r, phi0=phi0, alpha=1.0,
                           closure=closure, nx=4, nz=nz, length=length,
                           remixing=Remixing("peclet", pe))
    ds = solve_segregation_steady(p)
    return ds, p


def test_gray_chugunov_closed_form_steady_profile():
    """Flux phi(1 - phi) (--closure linear) with --peclet 8 in a plug flow (psi = z): far
    downstream the marched solution is phi = 1/(1 + exp(Pe (z - z0))) with z0 from mass
    conservation (segregation_analytic.gray_chugunov_steady): its cell averages to 2e-5 on
    average and 1.5e-4 in the base cell at 160 cells; the closed form itself holds
    int phi dz = phi0."""
    from scipy.integrate import quad

    from granular_cg.continuum.segregation_analytic import gray_chugunov_steady

    for pe, phi0 in ((8.0, 0.3), (3.0, 0.6)):
        ds, _ = _plug_outlet("linear", pe, phi0)
        edges = ds["z_edges"].values
        fine = np.linspace(0, 1, 160 * 64 + 1)  # exact cell averages to ~1e-9
        cum = np.concatenate([[0], np.cumsum(np.diff(fine) * gray_chugunov_steady(
            0.5 * (fine[1:] + fine[:-1]), pe, phi0))])
        want = np.diff(np.interp(edges, fine, cum)) / np.diff(edges)
        err = np.abs(ds["phi"].values[-1] - want)
        assert err.max() < 1.5e-4 and err.mean() < 2e-5, (err.max(), err.mean())
        mass = quad(lambda zz, pe=pe, m=phi0: float(gray_chugunov_steady(np.array(zz), pe, m)),
                    0, 1)[0]
        assert mass == pytest.approx(phi0, abs=1e-12)
        assert np.ptp(want) > 0.5  # it is a segregated profile, not the mixed inflow
    assert np.allclose(ds["peclet"].values, 3.0)


def _implicit_profile(shape, pe, phi0, z):
    """The steady profile of d_z phi = -Pe F(phi) by quadrature: z(phi) = z_h -
    int_{1/2}^phi dphi'/F(phi')/Pe, with z_h such that int_0^1 phi dz = phi0."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    levels = np.linspace(1e-9, 1 - 1e-9, 4001)
    Phi = np.array([quad(lambda q: 1.0 / float(shape(q)), 0.5, p, limit=200)[0]
                    for p in levels])

    def profile(zh, at):
        zl = zh - Phi / pe  # monotone in phi: decreasing for pe > 0
        order = np.argsort(zl)
        ends = (1.0, 0.0) if pe > 0 else (0.0, 1.0)
        return np.interp(at, zl[order], levels[order], left=ends[0], right=ends[1])

    fine = np.linspace(0, 1, 20001)
    zh = brentq(lambda h: np.trapezoid(profile(h, fine), fine) - phi0, -2.0, 3.0, xtol=1e-13)
    return profile(zh, z)


@pytest.mark.parametrize("s, r, pe", [(1.4, 1.0, 6.0), (1.0, 1.4, 5.0)])
def test_thesis_flux_with_diffusion_gives_the_implicit_profile(s, r, pe):
    """The thesis's flux F = m phi(1 - phi)/(phi + (1 - phi) s^a) with --peclet: far
    downstream int dphi/F(phi) = -Pe (z - z_h), checked against the profile built by
    quadrature (to 2e-4); species 1 is at the base where it sinks (s^a > r) and at the
    surface where it rises ((1, 1.4))."""
    from granular_cg.continuum.segregation_flux import make_closure

    ds, p = _plug_outlet("pressure-scaling", pe, 0.5, s=s, r=r)
    c = make_closure("pressure-scaling", size_ratio=s, density_ratio=r, a=A)
    signed = pe if c.strength > 0 else -pe
    want = _implicit_profile(c.shape, signed, 0.5, ds["z"].values)
    got = ds["phi"].values[-1]
    assert np.max(np.abs(got - want)) < 2e-4
    assert (got[0] > got[-1]) == (c.strength > 0)


def test_diffusive_solves_conserve_every_species_to_round_off():
    """With diffusion (implicit stages) the species-1 flux of the bidisperse march, each
    species' flux and sum phi = 1 of the n-species march, and the unsteady volume budget
    stay exact to round-off."""
    from granular_cg.continuum.segregation_diffusion import Remixing
    from granular_cg.continuum.segregation_solve import (
        SegregationProblem,
        solve_segregation_species,
        solve_segregation_steady,
        solve_segregation_unsteady,
    )
    from granular_cg.continuum.segregation_species import Mixture

    remix = Remixing("diffusion", 0.05, depth=10.0, aspect=20.0)
    p = SegregationProblem(nx=20, nz=40, remixing=remix, shear="bagnold")
    flux = solve_segregation_steady(p)["species1_flux"].values
    assert np.max(np.abs(flux - 0.5)) < 1e-13
    mix = Mixture((1.0, 1.4, 2.0), (1.0, 2.0, 0.7), (0.3, 0.3, 0.4), A)
    sp = solve_segregation_species(mix, 1.0, nx=10, nz=20, length=1.0,
                                   remixing=Remixing("peclet", 4.0))
    assert np.max(np.abs(sp["species_flux"].values - np.array(mix.fractions)[:, None])) < 1e-13
    assert np.max(np.abs(sp["phi"].values.sum(axis=0) - 1.0)) < 1e-13
    assert np.ptp(sp["phi"].values[:, -1], axis=1).min() > 0.1
    ds = solve_segregation_unsteady(SegregationProblem(nx=20, nz=20, remixing=remix),
                                    1.0, 2, 0.5)
    budget = ds["species1_volume"] - ds["species1_volume"][0] - ds["species1_inflow"] \
        + ds["species1_outflow"]
    assert np.max(np.abs(budget.values)) < 1e-13


def test_diffusion_is_d0_d2_times_the_shear_rate():
    """--diffusion D0: D = D0 (L/H)(d/H)^2 |du/dz|, uniform 2 (1 - alpha) for linear shear
    and ~ sqrt(1 - z) for Bagnold, as the segregation rate, so the local Peclet number is
    uniform; the plug flow has no shear and is refused."""
    from granular_cg.continuum.segregation_diffusion import Remixing
    from granular_cg.continuum.segregation_solve import SegregationProblem, solve_segregation_steady

    remix = Remixing("diffusion", 0.04, depth=20.0, aspect=50.0)
    ds = solve_segregation_steady(SegregationProblem(nx=2, nz=10, alpha=0.2, remixing=remix))
    assert np.allclose(ds["diffusivity"].values, 0.04 * 50.0 / 400.0 * 1.6)
    bag = solve_segregation_steady(SegregationProblem(nx=2, nz=10, shear="bagnold",
                                                      remixing=remix))
    z = bag["z"].values
    assert np.allclose(bag["diffusivity"].values, 0.04 * 50 / 400 * 2.5 * np.sqrt(1 - z))
    assert np.allclose(bag["peclet"].values, bag["peclet"].values[0], rtol=1e-12)
    with pytest.raises(GranflowError, match="--peclet"):
        solve_segregation_steady(SegregationProblem(nx=2, nz=10, alpha=1.0, remixing=remix))
