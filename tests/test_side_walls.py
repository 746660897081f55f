"""run-chute --side-walls flat|rough (thesis Sec. 6.3.2): wall forces dumped and
coarse-grained; the walls hold part of the flow's weight and slow it down near them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from dem_helpers import cli_run
from test_cli_manners import invoke

from granular_cg.dem import liggghts
from granular_cg.dem.chute import prepare
from granular_cg.dem.params import ChuteParams

pytestmark = pytest.mark.lammps
WIDTH = 5.0


@pytest.fixture(scope="module", params=["flat", "rough", "liggghts-flat"])
def walled(request, tmp_path_factory):
    engine, _, kind = request.param.rpartition("-")
    if engine == "liggghts" and not Path(liggghts.DEFAULT_BINARY).is_file():
        pytest.skip("LIGGGHTS is not installed (CI installs it)")
    return cli_run(tmp_path_factory, f"walled_{request.param}", "run-chute", "--side-walls",
                   kind, "--engine", engine or "lammps", "--length", "6", "--width",
                   f"{WIDTH:g}", "--height", "4", "--tc", "0.05", "--t-end", "30",
                   "--dump-every", "1")


def _wall_fixes(manifest: dict) -> list[str]:
    """The wall fixes each engine's deck dumps: LAMMPS's 'contacts' columns, LIGGGHTS's
    per-atom forces on planes (store_force yes)."""
    if manifest["engine"]["name"] == "lammps":
        return ["floor", "side"]
    floor = manifest["boundary"]["floor_wall_z"]
    return [f"floor:zplane={floor!r}", "side_lo:yplane=0.0", f"side_hi:yplane={WIDTH!r}"]


def _downslope(walled, tmp_path, *extra):
    """Weight of the flow and the boundary traction (base, walls, wall fixes) on it."""
    out = tmp_path / f"o{len(extra)}.nc"
    res = invoke("coarse-grain", str(walled / "dump.*"), "--stattype", "O", "--tmin", "20",
                 "--tmax", "30", "-q", "-o", str(out), *extra)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        f = ds.isel(time=0)
        V = np.prod(np.array(ds.attrs["range_hi"]) - np.array(ds.attrs["range_lo"]))
        weight = float(f.density.sel(species="bulk")) * V * np.asarray(ds.attrs["gravity"])
        return weight, f.boundary_traction.sel(species="bulk").values * V


def test_base_and_walls_carry_the_weight(walled, tmp_path):
    """Base and walls together hold the nearly steady flow up and back (within 15 %)."""
    manifest = json.loads((walled / "manifest.json").read_text())
    assert manifest["dumps"]["wall_fixes"] == _wall_fixes(manifest)
    assert manifest["box"]["periodic"] == [True, False, False]
    weight, with_walls = _downslope(walled, tmp_path)
    assert with_walls[0] == pytest.approx(-weight[0], rel=0.15)
    assert with_walls[2] == pytest.approx(-weight[2], rel=0.15)
    if manifest["side_walls"]["kind"] == "flat":  # the flat walls' share is their contacts'
        _, base_only = _downslope(walled, tmp_path, "--wall-fix", "none")
        assert abs(with_walls[0] + weight[0]) < abs(base_only[0] + weight[0])


def test_velocity_falls_towards_the_walls(walled, tmp_path):
    out = tmp_path / "yz.nc"
    res = invoke("coarse-grain", str(walled / "dump.*"), "--stattype", "YZ", "--ny", "5",
                 "--nz", "6", "--y", "0", f"{WIDTH:g}", "--z", "0", "6", "--tmin", "10",
                 "--tmax", "30", "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        u = ds.velocity.isel(time=0).sel(species="bulk", i="x").sel(z=[1.5, 2.5, 3.5]).mean("z")
        u = u.values
        assert 0.5 * (u[0] + u[-1]) < u[2]


@pytest.mark.parametrize("walled", ["rough"], indirect=True)
def test_rough_walls_are_the_base_turned_upright(walled):
    """Frozen particles at y in [-1.7, 0] and [W, W + 1.7] from z = 0 up, counted in the
    manifest; the flowing particles stay in the channel between them (small ones nest in
    the walls' hollows, less than a diameter deep)."""
    manifest = json.loads((walled / "manifest.json").read_text())
    assert manifest["side_walls"]["kind"] == "rough"
    last = sorted(walled.glob("dump.*"), key=lambda p: int(p.suffix[1:]))[-1]
    d = np.loadtxt(last, skiprows=9)
    frozen = d[d[:, 1] == manifest["boundary"]["types"][0]]
    walls = frozen[frozen[:, 6] > 0]  # the base lies below z = 0
    y = walls[:, 5]
    assert len(walls) == manifest["side_walls"]["count"] > 0
    assert np.all((y > -1.75) & (y < 0.01) | (y > WIDTH - 0.01) & (y < WIDTH + 1.75))
    assert walls[:, 6].max() > manifest["derived"]["layout"]["flow_insert_hi"]
    flow = d[d[:, 1] != manifest["boundary"]["types"][0]]
    assert np.all((flow[:, 5] > -1.0) & (flow[:, 5] < WIDTH + 1.0))


@pytest.mark.parametrize("walled", ["rough"], indirect=True)
def test_rough_walls_push_down_only_through_the_corner_grains(walled, tmp_path):
    """Base and rough walls on the flow summed from the contact dumps, wall particles told
    by id: the same totals as coarse-grain's boundary traction (no sign or axis slip). The
    walls hold back 53 % of the downslope weight of a flow they nearly stop; their vertical
    force (-4.3 % of the weight here, -26 % in the same chute resumed at t = 5: the split of
    a jammed packing's load is history-dependent) acts mostly on the few grains that touch
    the base too (-3.1 % on 4.3 grains, which the base holds up with 9.3 %): grains clamped
    in the corners between two frozen boundaries (docs/validation.md)."""
    from granular_cg.closures.side_walls import boundary_forces
    from granular_cg.io.stream import open_source

    manifest = json.loads((walled / "manifest.json").read_text())
    f = boundary_forces(open_source(str(walled / "dump.*")), manifest["side_walls"]["count"],
                        20.0, 30.0)
    _, traction = _downslope(walled, tmp_path)
    total = np.add(f["base"], f["walls"])
    np.testing.assert_allclose(total, traction, rtol=1e-6, atol=1e-6)
    walls, corner = f["walls_per_weight"], f["walls_on_corner_grains_per_weight"]
    assert walls["x"] < -0.3 and corner["z"] < 0
    assert abs(walls["z"] - corner["z"]) < 0.02
    assert f["base_on_corner_grains_per_weight"]["z"] > -corner["z"]
    assert 0 < f["corner_grains"] < 12


def test_liggghts_refuses_rough_walls_and_a_wall_friction_of_their_own(tmp_path):
    for name, args in (("--side-walls rough", ["--side-walls", "rough"]),
                       ("--wall-friction", ["--side-walls", "flat", "--wall-friction", "0.3"])):
        out = tmp_path / name.strip("-").replace(" ", "_")
        res = invoke("run-chute", "-o", str(out), "--engine", "liggghts", *args, "--dry-run",
                     "-q")
        assert res.exit_code == 2
        assert f"{name} needs --engine lammps" in res.output
        assert "LIGGGHTS-PUBLIC 3.8" in res.output
        assert not (out / "in.chute").exists()
    res = invoke("run-chute", "-o", str(tmp_path / "ok"), "--engine", "liggghts",
                 "--side-walls", "flat", "--wall-friction", "0.5", "--dry-run", "-q")
    assert res.exit_code == 0, res.output  # the particles' own friction: nothing to refuse


def test_rough_walls_deck_copies_the_base(tmp_path):
    _, manifest = prepare(ChuteParams(side_walls="rough", length=6, width=5, height=4),
                          tmp_path / "d", [])
    deck = (tmp_path / "d" / "in.chute").read_text()
    assert deck.count("read_data       base.data add append") % 2 == 0
    assert "change_box      all boundary p f fm" in deck
    assert manifest["side_walls"]["friction"] == 0.5
