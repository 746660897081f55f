"""Stress fractions and B^nu (Eq. 5.13-5.16), centres of mass and D_com (Sec. 4.3.2)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner
from test_closures_synthetic import synthetic_fields

from granular_cg.cli.fit_closure import fit_closure
from granular_cg.closures.fields import steady_profile
from granular_cg.closures.segregation_fit import (
    centres_of_mass,
    com_from_fields,
    com_series,
    d_com_summary,
    fit_B,
    fit_stress_fractions,
)
from granular_cg.errors import InputError
from granular_cg.io.snapshot import Snapshot, TypeMap

TYPES = TypeMap(species={"1": (1,), "2": (2,)}, boundary=(3,))


def test_fit_B_exact_both_estimators() -> None:
    phi = np.linspace(0.1, 0.9, 17)
    fit = fit_B(phi, phi * (1 + 0.37 * (1 - phi)))
    assert fit.B == pytest.approx(0.37, abs=1e-12)
    assert fit.B_integral == pytest.approx(0.37, abs=1e-12)
    assert fit.sigma < 1e-12


def test_B_from_synthetic_fields_no_noise() -> None:
    share = 0.1
    prof = steady_profile(synthetic_fields(B_contact=-0.005, B_kinetic=0.40,
                                           kinetic_share=share))
    expect = {"contact": -0.005, "kinetic": 0.40, "total": share * 0.40 + (1 - share) * -0.005}
    for part, B in expect.items():
        fits = fit_stress_fractions(prof, part)
        assert fits["1"].B == pytest.approx(B, abs=1e-6), part
        assert fits["2"].B == pytest.approx(-B, abs=1e-6), part
        assert fits["1"].B_integral == pytest.approx(B, abs=1e-6), part


def test_B_with_noise_within_uncertainty() -> None:
    prof = steady_profile(synthetic_fields(B_contact=0.2, B_kinetic=-0.32, noise=0.02,
                                           ntimes=1, seed=5))
    for part, B in (("contact", 0.2), ("kinetic", -0.32)):
        f = fit_stress_fractions(prof, part)["1"]
        assert 0 < f.sigma < 0.1
        assert abs(f.B - B) < 3 * f.sigma, (part, f.B, f.sigma)


def test_fully_segregated_profile_is_an_error() -> None:
    with pytest.raises(InputError, match="usable depth points"):
        fit_B(np.array([1.0, 1.0, 0.0]), np.array([1.0, 1.0, 0.0]))


def snapshot(z: np.ndarray, types: np.ndarray, mass: np.ndarray, t: float = 0.0,
             step: int = 0) -> Snapshot:
    n = z.size
    x = np.column_stack([np.linspace(0, 5, n), np.zeros(n), z])
    return Snapshot(timestep=step, time=t, box_lo=np.zeros(3), box_hi=np.array([20, 10, 30.0]),
                    periodic=(True, True, False), ids=np.arange(1, n + 1), types=types,
                    x=x, v=np.zeros((n, 3)), radius=np.full(n, 0.5), mass=mass,
                    source="constructed")


def test_centres_of_mass_and_d_com_of_constructed_configuration() -> None:
    # species 1 (mass 1) at z = 1, 2, 3; species 2 (mass 2) at z = 6, 8; base (type 3) at -1
    z = np.array([1.0, 2.0, 3.0, 6.0, 8.0, -1.0, -1.0])
    types = np.array([1, 1, 1, 2, 2, 3, 3])
    mass = np.array([1.0, 1, 1, 2, 2, 50, 50])
    com = centres_of_mass(snapshot(z, types, mass), TYPES)
    assert com["1"] == pytest.approx(2.0, abs=1e-12)
    assert com["2"] == pytest.approx(7.0, abs=1e-12)
    bulk = (6.0 + 28.0) / 7.0
    assert com["bulk"] == pytest.approx(bulk, abs=1e-12)
    ser = com_series([snapshot(z, types, mass, t=1.0), snapshot(z, types, mass, t=2.0)], TYPES)
    assert float(ser["d_com"].sel(species="2")[0]) == pytest.approx((7.0 - bulk) / bulk, 1e-12)
    # measured from another origin the heights shift
    com0 = centres_of_mass(snapshot(z, types, mass), TYPES, z_origin=1.0)
    assert com0["2"] == pytest.approx(6.0, abs=1e-12)


def test_com_series_drift_of_rising_species() -> None:
    rng = np.random.default_rng(0)
    types = np.array([1] * 50 + [2] * 50)
    mass = np.ones(100)
    snaps = []
    for k, t in enumerate(np.linspace(0, 100, 11)):
        z = rng.uniform(0, 10, 100)
        z[50:] += 0.01 * t  # species 2 rises steadily
        snaps.append(snapshot(z, types, mass, t=t, step=k))
    ser = com_series(iter(snaps), TYPES)
    summ = d_com_summary(ser)
    assert summ["2"]["drift"] > 0 and summ["1"]["drift"] < 0
    late = d_com_summary(ser, tmin=50)
    assert late["2"]["n"] == 6


def test_unknown_atom_type_is_reported() -> None:
    s = snapshot(np.array([1.0, 2.0]), np.array([1, 7]), np.ones(2))
    with pytest.raises(InputError, match=r"snapshot 0.*atom types \[7\]"):
        centres_of_mass(s, TYPES)


def test_com_from_fields_matches_profile() -> None:
    ds = synthetic_fields(H=10.0, ntimes=1)
    com = com_from_fields(ds).isel(time=0)
    # bulk is uniform on (0, 10): centre 5; species 1 follows phi = 0.85 - 0.07 z
    assert float(com["com"].sel(species="bulk")) == pytest.approx(5.0, rel=1e-12)
    z = np.linspace(0, 10, 200001)
    phi = 0.85 - 0.07 * z
    expect = np.trapezoid(phi * z, z) / np.trapezoid(phi, z)
    assert float(com["com"].sel(species="1")) == pytest.approx(expect, rel=1e-4)
    assert float(com["d_com"].sel(species="2")) > 0


def test_cli_segregation_writes_keys(tmp_path) -> None:
    path = tmp_path / "steady.nc"
    synthetic_fields(B_contact=-0.005, B_kinetic=0.4).to_netcdf(path)
    out, fig = tmp_path / "seg.json", tmp_path / "fractions.png"
    res = CliRunner().invoke(fit_closure, ["segregation", str(path), "-o", str(out),
                                           "--plot", str(fig)])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    assert data["B_kinetic"]["1"] == pytest.approx(0.4, abs=1e-6)
    assert data["B_contact"]["1"] == pytest.approx(-0.005, abs=1e-6)
    assert data["B_total"]["2"] == pytest.approx(-(0.1 * 0.4 - 0.9 * 0.005), abs=1e-6)
    assert data["size_ratio"] == pytest.approx(1.4)
    assert data["D_com_fields"] > 0
    assert "D_com" not in data
    assert fig.stat().st_size > 1000


def test_cli_segregation_needs_partial_stresses(tmp_path) -> None:
    path = tmp_path / "steady.nc"
    synthetic_fields().drop_vars("kinetic_stress").to_netcdf(path)
    out = tmp_path / "seg.json"
    res = CliRunner().invoke(fit_closure, ["segregation", str(path), "-o", str(out)])
    assert res.exit_code == 2 and "kinetic_stress" in res.output
    assert not out.exists()


def write_dump(path, snaps: list[tuple[int, np.ndarray, np.ndarray, np.ndarray]]) -> None:
    """A LAMMPS text dump: (timestep, z, types, mass) per snapshot."""
    lines = []
    for step, z, types, mass in snaps:
        n = z.size
        lines += ["ITEM: TIMESTEP", str(step), "ITEM: NUMBER OF ATOMS", str(n),
                  "ITEM: BOX BOUNDS pp pp fm", "0 20", "0 10", "-2 30",
                  "ITEM: ATOMS id type radius mass x y z vx vy vz"]
        lines += [f"{i + 1} {types[i]} 0.5 {float(mass[i])!r} {0.1 * i!r} 1.0 {float(z[i])!r} 0 0 0"
                  for i in range(n)]
    path.write_text("\n".join(lines) + "\n")


def test_cli_segregation_with_dumps(tmp_path) -> None:
    fields = tmp_path / "steady.nc"
    synthetic_fields().to_netcdf(fields)
    z = np.array([1.0, 2.0, 3.0, 6.0, 8.0, -1.0])
    types = np.array([1, 1, 1, 2, 2, 3])
    mass = np.array([1.0, 1, 1, 2, 2, 50])
    for step in (0, 100, 200):
        zz = z + np.where(types == 2, 0.001 * step, 0.0)
        write_dump(tmp_path / f"dump.{step}", [(step, zz, types, mass)])
    (tmp_path / "manifest.json").write_text(json.dumps({
        "dt": 0.01, "species": [{"label": "1", "types": [1]}, {"label": "2", "types": [2]}],
        "boundary": {"types": [3]}}))
    out, com = tmp_path / "seg.json", tmp_path / "com.nc"
    res = CliRunner().invoke(fit_closure, ["segregation", str(fields), "-o", str(out),
                                           "--dumps", str(tmp_path / "dump.*"),
                                           "--com-output", str(com), "--tmin", "1.0"])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    # times 0, 1, 2 (dt 0.01); window t >= 1: species 2 at 7.1 and 7.2, bulk (6 + 4 COM2)/7
    d = [(c2 - (6 + 4 * c2) / 7) / ((6 + 4 * c2) / 7) for c2 in (7.1, 7.2)]
    assert data["D_com"] == pytest.approx(np.mean(d), rel=1e-9)
    assert data["D_com_species"]["2"]["n"] == 2
    assert data["com"]["1"] == pytest.approx(2.0)
    import xarray as xr

    with xr.open_dataset(com) as ser:
        assert ser.sizes["time"] == 3
        assert list(ser["species"].values) == ["bulk", "1", "2"]
