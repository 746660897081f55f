"""Chute parameters without an engine: species (Eq. D.5-D.7), contact constants, cadence."""

from __future__ import annotations

import math

import numpy as np
import pytest

from granular_cg.dem.context import cadence
from granular_cg.dem.layout import chute_layout
from granular_cg.dem.params import (
    RHO_MEAN,
    ChuteParams,
    bidisperse,
    contact_constants,
    derived_seeds,
    is_prime,
    normalise_species,
)
from granular_cg.errors import GranflowError


@pytest.mark.parametrize(("phi", "s", "r"), [(0.5, 1.4, 1.0), (0.3, 2.0, 0.6), (0.8, 0.5, 2.0)])
def test_bidisperse_follows_eq_d5_d7(phi, s, r):
    L, W, H = 20.0, 10.0, 10.0
    sp = normalise_species(bidisperse(phi, s, r), L * W * H)
    d1 = 1.0 / (phi + (1 - phi) * s)
    rho1 = RHO_MEAN / (phi + (1 - phi) * r)
    assert sp[0].diameter == pytest.approx(d1, rel=1e-14)
    assert sp[1].diameter == pytest.approx(s * d1, rel=1e-14)
    assert sp[0].density == pytest.approx(rho1, rel=1e-14)
    assert sp[1].density == pytest.approx(r * rho1, rel=1e-14)
    assert sp[0].count == round(phi * L * W * H / d1**3)
    assert sp[1].count == round((1 - phi) * L * W * H / (s * d1) ** 3)
    # volume-weighted means: diameter 1 and density 6/pi
    assert sum(x.volume_fraction * x.diameter for x in sp) == pytest.approx(1.0, rel=1e-14)
    assert sum(x.volume_fraction * x.density for x in sp) == pytest.approx(RHO_MEAN, rel=1e-14)
    # total particle volume (pi/6) L W H, up to rounding of the counts
    volume = sum(x.count * math.pi / 6 * x.diameter**3 for x in sp)
    assert volume == pytest.approx(math.pi / 6 * L * W * H, rel=2e-3)


def test_thesis_benchmark_numbers():
    sp = ChuteParams().flowing_species()
    assert [x.count for x in sp] == [1728, 630]
    assert sp[0].diameter == pytest.approx(1 / 1.2)
    assert sp[0].mass == pytest.approx((1 / 1.2) ** 3)


def test_n_species_are_normalised():
    raw = [(1.0, 2.0, 0.25), (2.0, 1.0, 0.5), (3.0, 3.0, 0.25)]
    sp = normalise_species(raw, 1000.0)
    phis = np.array([x.volume_fraction for x in sp])
    assert phis == pytest.approx([0.25, 0.5, 0.25])
    assert (phis * [x.diameter for x in sp]).sum() == pytest.approx(1.0)
    assert (phis * [x.density for x in sp]).sum() == pytest.approx(RHO_MEAN)
    # ratios are kept
    assert sp[2].diameter / sp[0].diameter == pytest.approx(3.0)
    assert sp[0].density / sp[1].density == pytest.approx(2.0)
    assert [x.label for x in sp] == ["1", "2", "3"]
    with pytest.raises(GranflowError, match="sum to 4"):  # fractions are not renormalised
        normalise_species([(1.0, 2.0, 1.0), (2.0, 1.0, 2.0), (3.0, 3.0, 1.0)], 1000.0)


def test_monodisperse_is_one_species_of_unit_size():
    sp = normalise_species(bidisperse(1.0, 1.4, 1.0), 100.0)
    assert len(sp) == 1 and sp[0].diameter == 1.0 and sp[0].mass == pytest.approx(1.0)


@pytest.mark.parametrize(("tc", "e"), [(0.005, 0.88), (0.05, 0.5), (0.01, 1.0)])
def test_contact_constants_give_tc_and_e_for_the_mean_pair(tc, e):
    """Damped oscillator m* x'' = -k x - gamma x': half period tc, velocity ratio e."""
    c = contact_constants(tc, e, 0.5)
    omega = math.sqrt(c.k_n / c.m_star - (c.gamma_n / (2 * c.m_star)) ** 2)
    assert math.pi / omega == pytest.approx(tc, rel=1e-12)
    assert math.exp(-c.gamma_n / (2 * c.m_star) * tc) == pytest.approx(e, rel=1e-12)
    assert c.k_t == pytest.approx(2 / 7 * c.k_n)
    assert c.gamma_t == pytest.approx(c.gamma_n)
    assert c.gamma_n_per_mass == pytest.approx(c.gamma_n / 0.5)


def test_bad_parameters_name_the_option():
    with pytest.raises(GranflowError, match="--restitution"):
        contact_constants(0.005, 1.5, 0.5)
    with pytest.raises(GranflowError, match="--theta"):
        ChuteParams(theta=95).validate()
    with pytest.raises(GranflowError, match="--species"):
        normalise_species([(1.0, -1.0, 0.5)], 10.0)


def test_seeds_are_distinct_primes_above_10000():
    seeds = derived_seeds(7, 5)
    assert len(set(seeds)) == 5 and all(s > 10000 and is_prime(s) for s in seeds)
    assert derived_seeds(7, 5) == seeds and derived_seeds(8, 5) != seeds


def test_cadence_and_layout():
    p = ChuteParams(tc=0.05, t_end=10, dump_every=0.5, restart_every=1.2)
    cad = cadence(p)
    assert p.dt == pytest.approx(1e-3)
    assert cad["dump_steps"] == 500 and cad["run_steps"] == 10000
    assert cad["restart_steps"] % cad["dump_steps"] == 0
    lay = chute_layout(p)
    assert lay.floor_z < -1.7 - 0.5 < 0 < lay.flow_insert_lo < lay.flow_insert_hi < lay.box_zhi
    assert lay.box_zlo < lay.floor_z
    assert lay.overlap == pytest.approx(max(1.0, p.flowing_species()[1].diameter))
