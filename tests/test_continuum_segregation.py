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
    exact = HomogeneousShocks(phi0, sr * (c.sa - r), c.sa)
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


def test_legacy_bidisperse_solve_is_unchanged():
    """`solve segregation` with the bidisperse options keeps the solver of Eq. 4.9: the
    outlet column of two small solves as the solver wrote it before n species existed
    (identical bits on the machine that recorded them; 1e-14 leaves room for another libm)."""
    from granular_cg.continuum.segregation_solve import SegregationProblem, solve_segregation_steady

    before = {
        (): [0.9999999999999959, 0.9999999999999917, 0.9999999999999776, 0.9999999999999437,
             0.9999159741190505, 5.14373973065042e-05, 2.058461483772004e-05,
             7.700060313790135e-06, 2.8692402019778568e-06, 1.4345683794253966e-06],
        (("size_ratio", 1.26), ("density_ratio", 0.5), ("phi0", 0.6), ("alpha", 0.3)): [
            0.9999999999925303, 0.9999999999850607, 0.9999999999613073, 0.9999999998886941,
            0.9999999997176207, 0.9999656574258171, 2.1378555165529576e-05,
            8.183460118504024e-06, 3.1874635093636868e-06, 1.5935501766762872e-06]}
    for kw, outlet in before.items():
        ds = solve_segregation_steady(SegregationProblem(nx=12, nz=10, **dict(kw)))
        assert np.allclose(ds["phi"].values[-1], outlet, rtol=1e-14, atol=0.0)


def test_two_species_flux_is_eq_4_9_with_the_volume_reference():
    """For n = 2 the pair flux is J^1 = -G(phi) rho/rho_2 with G of Eq. 4.9: the thesis's
    flux at equal densities; no segregation on s^a = r either way."""
    from granular_cg.continuum.segregation_species import Mixture

    phi = np.linspace(0.01, 0.99, 23)
    for s, r in ((1.4, 1.0), (1.26, 0.5), (0.7, 2.0)):
        mix = Mixture((1.0, s), (1.0, r), (0.5, 0.5), A)
        comp = np.stack([phi, 1 - phi])
        J1 = phi * (1 - phi) * mix.pair_velocity(comp, 0, 1)
        G = PressureScaling(s, r, A).G(phi)
        assert np.allclose(J1, -G * (phi + (1 - phi) * r) / r, rtol=1e-13, atol=1e-15)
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
