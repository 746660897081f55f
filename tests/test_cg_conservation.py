"""Exact integral properties of the coarse-graining engine (thesis Ch. 3, docs/science.md
sec. 2)."""

from __future__ import annotations

import numpy as np
import pytest
from cg_helpers import ListSource, TypeMap, contacts, make_snapshot, random_snapshot

from granular_cg.cg.engine import CoarseGrain, coarse_grain
from granular_cg.cg.kernels import FAMILIES, Kernel

KERNELS = list(FAMILIES)  # every kernel of the table
BOX = ((0.0, 0.0, 0.0), (4.0, 3.0, 5.0))
ZR = (-2.0, 7.0)  # open axis: covers every kernel support


def fields(snaps, stattype, kernel="lucy", w=0.4, n=20, values="point", type_map=None,
           **kw):
    src = ListSource(snaps if isinstance(snaps, list) else [snaps],
                     **({"type_map": type_map} if type_map else {}))
    cg = CoarseGrain(Kernel.make(kernel, w=w), stattype, n=n, values=values,
                     ranges=(None, None, ZR), **kw)
    return coarse_grain(src, cg)


def domain_integral(ds, name, **sel):
    da = ds[name].isel(time=0).sel(**sel)
    lo, hi = np.array(ds.attrs["range_lo"]), np.array(ds.attrs["range_hi"])
    spatial = [d for d in da.dims if d in "xyz"]
    return float(da.mean(dim=spatial).values) * np.prod(hi - lo) if spatial else \
        float(da.values) * np.prod(hi - lo)


def straddling_snapshot(rng):
    """Particles near and across both periodic faces, some outside the box (unwrapped)."""
    snap = random_snapshot(rng, n=30, box=BOX)
    snap.x[:4, 0] = [0.05, 3.97, -0.3, 4.2]
    snap.x[4:8, 1] = [0.02, 2.99, -0.5, 3.4]
    return snap


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("stattype", ["O", "X", "Y", "Z"])
def test_mass_integral_exact(kernel, stattype):
    """int density dV = total bulk mass to 1e-12, periodic straddlers included."""
    snap = straddling_snapshot(np.random.default_rng(3))
    bulk = snap.types != 3
    values = "point" if stattype == "O" else "cell"
    ds = fields(snap, stattype, kernel, n=17, values=values)
    assert domain_integral(ds, "density", species="bulk") == pytest.approx(
        snap.mass[bulk].sum(), rel=1e-12)
    for k, lab in enumerate(["1", "2"], start=1):
        assert domain_integral(ds, "density", species=lab) == pytest.approx(
            snap.mass[snap.types == k].sum(), rel=1e-12)


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("stattype", ["XY", "XZ", "YZ", "XYZ"])
def test_mass_integral_point_values_converge(kernel, stattype):
    """Midpoint values: the grid sum approaches the mass as cells shrink."""
    snap = straddling_snapshot(np.random.default_rng(4))
    mass = snap.mass[snap.types != 3].sum()
    errs = []
    for n in (12, 36):
        ds = fields(snap, stattype, kernel, w=0.6, n=n)
        errs.append(abs(domain_integral(ds, "density", species="bulk") / mass - 1))
    if kernel != "lucy":  # a jump at the cutoff: the midpoint error is erratic, O(h)
        assert errs[1] < 5e-3
    else:
        assert errs[1] < 0.5 * errs[0] and errs[1] < 2e-4


@pytest.mark.parametrize("stattype", ["X", "XY", "XZ", "XYZ"])
@pytest.mark.parametrize("kernel", KERNELS)
def test_periodic_shift_rolls_field(stattype, kernel):
    """Shifting every particle by one cell along periodic x rolls the field by one cell,
    exactly, also for particles that straddle the face or sit outside the box."""
    rng = np.random.default_rng(5)
    snap = straddling_snapshot(rng)
    n = 8
    a = fields(snap, stattype, kernel, w=0.7, n=n)
    shifted = straddling_snapshot(np.random.default_rng(5))
    shifted.x[:, 0] += 4.0 / n
    b = fields(shifted, stattype, kernel, w=0.7, n=n)
    for name in ("density", "contact_stress", "momentum_flux"):
        np.testing.assert_allclose(b[name].roll(x=-1).values, a[name].values,
                                   rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("kernel", KERNELS)
@pytest.mark.parametrize("stattype,values", [("O", "point"), ("Z", "cell"), ("X", "cell")])
def test_static_pair_contact_stress(kernel, stattype, values):
    """int contact_stress dV = f_ij (x) r_ij; the partial split follows the branch lengths."""
    a1, a2 = 0.4, 0.6
    xi = np.array([1.0, 1.5, 2.0])
    direction = np.array([0.6, 0.0, 0.8])
    dist = a1 + a2 - 0.02
    xj = xi - dist * direction  # particle 2 (large) below-left of particle 1 (small)
    f = np.array([0.9, 0.2, 1.1])  # force on 1 due to 2 (not along n: friction)
    snap = make_snapshot([xi, xj], radius=[a1, a2], types=[1, 2], box=BOX,
                         contacts=contacts([[1, 2]], [f]))
    ds = fields(snap, stattype, kernel, n=23, values=values)
    expect = np.outer(f, xi - xj)
    bulk = np.array([[domain_integral(ds.sel(i=i, j=j), "contact_stress", species="bulk")
                      for j in "xyz"] for i in "xyz"])
    np.testing.assert_allclose(bulk, expect, rtol=1e-12, atol=1e-13)
    delta = a1 + a2 - dist
    share = {"1": (a1 - delta / 2) / dist, "2": (a2 - delta / 2) / dist}
    for lab, frac in share.items():
        part = np.array([[domain_integral(ds.sel(i=i, j=j), "contact_stress", species=lab)
                          for j in "xyz"] for i in "xyz"])
        np.testing.assert_allclose(part, frac * expect, rtol=1e-12, atol=1e-13)
    # drag: equal and opposite, each integrating to the contact force
    d1 = [domain_integral(ds.sel(i=i), "drag", species="1") for i in "xyz"]
    d2 = [domain_integral(ds.sel(i=i), "drag", species="2") for i in "xyz"]
    np.testing.assert_allclose(d1, f, rtol=1e-12)
    np.testing.assert_allclose(d2, -f, rtol=1e-12)
    np.testing.assert_allclose(ds.drag.sel(species="bulk").values, 0.0, atol=1e-12)


@pytest.mark.parametrize("stattype", ["Z", "XZ", "XYZ"])
def test_contact_stress_compression_positive(stattype):
    """Two particles pushed together along z: sigma_zz > 0 where the contact is."""
    snap = make_snapshot([[2.0, 1.5, 2.0], [2.0, 1.5, 2.9]], radius=0.5, types=[1, 1],
                         box=BOX, contacts=contacts([[1, 2]], [[0, 0, -1.0]]))
    ds = fields(snap, stattype, n=12)
    szz = ds.contact_stress.sel(species="bulk", i="z", j="z")
    assert float(szz.min()) >= -1e-15
    assert float(szz.max()) > 0


def test_boundary_traction_and_stress_down_to_base():
    """A bulk particle resting on a boundary particle: traction integrates to the force on
    the bulk particle, the bulk branch carries stress, the boundary branch does not."""
    top = np.array([2.0, 1.5, 2.0])
    base = np.array([2.0, 1.5, 1.05])
    f = np.array([0.0, 0.0, 2.0])  # on the bulk particle (id 1) due to the base (id 2)
    snap = make_snapshot([top, base], radius=0.5, types=[1, 3], box=BOX,
                         contacts=contacts([[2, 1]], [-f]))  # listed base-first
    ds = fields(snap, "Z", n=31, values="cell")
    t = [domain_integral(ds.sel(i=i), "boundary_traction", species="1") for i in "xyz"]
    np.testing.assert_allclose(t, f, rtol=1e-12, atol=1e-14)
    szz = domain_integral(ds.sel(i="z", j="z"), "contact_stress", species="bulk")
    delta = 1.0 - 0.95
    assert szz == pytest.approx(f[2] * (0.5 - delta / 2), rel=1e-12)
    # coordination: one contact for the one bulk particle
    cn = ds.coordination_number.sel(species="1").isel(time=0)
    assert np.nanmax(np.abs(cn.values - 1.0)) < 1e-12


@pytest.mark.parametrize("stattype", ["O", "Z", "XZ", "XYZ"])
def test_single_moving_particle(stattype):
    """int momentum_density = m v and the kinetic stress vanishes (one particle)."""
    v = np.array([0.7, -0.2, 0.3])
    snap = make_snapshot([[3.9, 0.1, 2.0]], v=[v], mass=2.5, types=[2], box=BOX)
    values = "cell" if stattype == "Z" else "point"
    ds = fields(snap, stattype, n=16 if stattype in ("O", "Z") else 40, values=values)
    p = [domain_integral(ds.sel(i=i), "momentum_density", species="2") for i in "xyz"]
    rel = 1e-12 if stattype in ("O", "Z") else 5e-3
    np.testing.assert_allclose(p, 2.5 * v, rtol=rel)
    kin = ds.kinetic_stress.sel(species="2").values
    assert np.nanmax(np.abs(kin)) < 1e-12 * float(ds.momentum_flux.max())
    vel = ds.velocity.sel(species="2").values
    inside = ds.density.sel(species="2").values > 0
    np.testing.assert_allclose(vel[inside], np.broadcast_to(v, vel.shape)[inside], rtol=1e-12)


def test_z_equals_xy_average_of_xyz():
    """The x-y average of an XYZ grid approaches stattype Z (an exact x-y integral)."""
    rng = np.random.default_rng(7)
    snap = random_snapshot(rng, n=25, box=BOX)
    z = fields(snap, "Z", w=0.8, n=10)
    errs = []
    for nxy in (8, 24):
        xyz = fields(snap, "XYZ", w=0.8, counts=(nxy, nxy, 10))
        avg = xyz.density.mean(dim=("x", "y"))
        scale = float(z.density.max())
        errs.append(float(np.abs(avg - z.density).max()) / scale)
    assert errs[1] < 1e-4
    assert errs[1] < errs[0] / 10


def test_unknown_type_is_an_error():
    snap = make_snapshot([[1, 1, 1]], types=[7], box=BOX)
    with pytest.raises(Exception, match="atom types \\[7\\]"):
        fields(snap, "Z", type_map=TypeMap({"1": (1,)}, boundary=(3,)))


@pytest.mark.parametrize("stattype,values", [("Z", "cell"), ("Y", "cell"), ("Z", "point")])
def test_same_species_pair_and_horizontal_contact(stattype, values):
    """Same-species contacts use the merged branch weight; a contact with n_z = 0 (flat in
    the resolved axis) uses the midpoint limit. Both integrate to f (x) r_ij exactly."""
    pairs = [([1.0, 1.0, 2.0], [1.3, 1.4, 2.85]), ([2.0, 1.0, 3.0], [2.0, 1.95, 3.0])]
    for xi, xj in pairs:
        xi, xj = np.array(xi), np.array(xj)
        f = np.array([0.3, -0.4, 1.2])
        snap = make_snapshot([xi, xj], radius=[0.5, 0.5], types=[2, 2], box=BOX,
                             contacts=contacts([[1, 2]], [f]))
        ds = fields(snap, stattype, n=29, values=values)
        got = np.array([[domain_integral(ds.sel(i=i, j=j), "contact_stress", species="2")
                         for j in "xyz"] for i in "xyz"])
        rel = 1e-12 if values == "cell" else 2e-3
        np.testing.assert_allclose(got, np.outer(f, xi - xj), rtol=rel, atol=rel)


@pytest.mark.parametrize("values", ["point", "cell"])
def test_bulk_contact_stress_independent_of_species_split(values):
    """The bulk profile of a contact does not depend on the species of its particles, also
    for a deep overlap where the small particle's branch points past its centre."""
    xi, xj = np.array([1.0, 1.0, 2.0]), np.array([1.03, 0.97, 2.11])  # |r| = 0.12
    f = np.array([-0.3, 0.55, 1.75])
    profiles = []
    for types in ([1, 1], [1, 2], [2, 1]):
        snap = make_snapshot([xi, xj], radius=[0.4, 0.6], types=types, box=BOX,
                             contacts=contacts([[1, 2]], [f]))
        ds = fields(snap, "Z", n=40, values=values)
        profiles.append(ds.contact_stress.sel(species="bulk").values)
    np.testing.assert_allclose(profiles[1], profiles[0], rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(profiles[2], profiles[0], rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("stattype", ["XZ", "YZ", "XYZ"])
def test_static_pair_contact_stress_resolved_axes(stattype):
    """Two or three resolved axes (midpoint values): the integrals of contact stress,
    its partial split and the drag approach their exact values as cells shrink."""
    a1, a2 = 0.4, 0.6
    xi = np.array([3.9, 0.1, 2.0])  # near the periodic corner: images matter
    direction = np.array([0.6, 0.0, 0.8])
    dist = a1 + a2 - 0.02
    xj = xi - dist * direction
    f = np.array([0.9, 0.2, 1.1])
    snap = make_snapshot([xi, xj], radius=[a1, a2], types=[1, 2], box=BOX,
                         contacts=contacts([[1, 2]], [f]))
    expect = np.outer(f, xi - xj)
    delta = a1 + a2 - dist
    errs = []
    for n in (16, 40):
        ds = fields(snap, stattype, "lucy", w=0.6, n=n)
        got = {lab: np.array([[domain_integral(ds.sel(i=i, j=j), "contact_stress", species=lab)
                               for j in "xyz"] for i in "xyz"]) for lab in ("bulk", "1")}
        drag = [domain_integral(ds.sel(i=i), "drag", species="1") for i in "xyz"]
        errs.append(max(np.abs(got["bulk"] - expect).max(),
                        np.abs(got["1"] - (a1 - delta / 2) / dist * expect).max(),
                        np.abs(np.array(drag) - f).max()) / np.abs(expect).max())
    assert errs[1] < 2e-3
    assert errs[1] < errs[0]
