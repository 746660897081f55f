"""``granflow run-chute`` on LAMMPS, on tiny soft systems (seconds each)."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from click.testing import CliRunner
from dem_helpers import read_manifest, steps_of, tiny_run

from granular_cg.cli.main import cli
from granular_cg.dem import lammps
from granular_cg.dem.chute import resume_chute, run_chute
from granular_cg.dem.params import RHO_MEAN, ChuteParams
from granular_cg.dem.verify import contact_force_residual, read_table

pytestmark = pytest.mark.lammps

TINY = dict(length=8.0, width=5.0, height=4.0, tc=0.05, dump_every=0.5, t_end=4.0, seed=3)
#: long enough for the flow to land on the base (pairs inside the base are not computed, so
#: contact tests need the flow's own contacts)
LANDED = dict(t_end=8.0, dump_every=8.0)


@pytest.fixture(scope="module")
def chute(tmp_path_factory) -> Path:
    return tiny_run(tmp_path_factory, "chute", TINY)


@pytest.fixture(scope="module")
def manifest(chute) -> dict:
    return read_manifest(chute)


def test_outputs_and_manifest(chute, manifest):
    dumps, contacts = steps_of(chute, "dump"), steps_of(chute, "contacts")
    assert dumps == contacts == list(range(0, 4001, 500))
    assert (chute / "in.chute").is_file() and (chute / "log.lammps").is_file()
    for key in ("granflow_version", "command_line", "engine", "parameters", "derived", "dt",
                "theta_deg", "gravity", "box", "species", "boundary", "dumps"):
        assert key in manifest
    assert manifest["engine"]["name"] == "lammps" and "2025" in manifest["engine"]["version"]
    for key in ("k_n", "gamma_n", "k_t", "gamma_t", "dt"):
        assert manifest["derived"][key] > 0
    assert manifest["dumps"]["every_steps"] == 500
    assert manifest["status"] == "complete" and manifest["boundary"]["count"] > 0
    head = (chute / "dump.500").read_text().splitlines()
    assert "ITEM: TIME" not in head and not manifest["dumps"]["time_item"]
    atoms = next(ln for ln in head if ln.startswith("ITEM: ATOMS")).split()[2:]
    for col in "id type radius mass x y z vx vy vz omegax omegay omegaz".split():
        assert col in atoms
    entries = next(ln for ln in (chute / "contacts.500").read_text().splitlines()
                   if ln.startswith("ITEM: ENTRIES"))
    assert entries.split()[2:] == "id1 id2 fnx fny fnz ftx fty ftz".split()


def test_the_floor_walls_contacts_are_dumped(chute, manifest):
    """The floor wall below the base (a safety net) writes its contacts like any wall
    (issue: boundary traction complete); none touch it while the flow rests on the base."""
    assert manifest["dumps"]["wall_fixes"] == ["floor"]
    t = read_table(chute / f"dump.{steps_of(chute, 'dump')[-1]}")
    assert all(f"f_floor[{k}]" in t.columns for k in range(1, 8))
    assert not np.any(t["f_floor[1]"] > 0.5)
    assert "zplane -2.25 NULL contacts" in (chute / "in.chute").read_text()


def test_counts_diameters_and_masses_match_eq_d7(chute, manifest):
    t = read_table(chute / "dump.0")
    L, W, H = TINY["length"], TINY["width"], TINY["height"]
    d1 = 1 / (0.5 + 0.5 * 1.4)
    expected = {1: (round(0.5 * L * W * H / d1**3), d1),
                2: (round(0.5 * L * W * H / (1.4 * d1) ** 3), 1.4 * d1)}
    for typ, (count, d) in expected.items():
        sel = t["type"] == typ
        assert sel.sum() == count == manifest["species"][typ - 1]["count"]
        assert np.allclose(t["radius"][sel], d / 2, rtol=1e-11)
        assert np.allclose(t["mass"][sel], math.pi / 6 * d**3 * RHO_MEAN, rtol=1e-11)
    flowing = t["type"] != manifest["boundary"]["types"][0]
    vol = math.pi / 6 * (2 * t["radius"][flowing]) ** 3
    mass = t["mass"][flowing]
    assert (vol * 2 * t["radius"][flowing]).sum() / vol.sum() == pytest.approx(1.0, rel=1e-3)
    assert mass.sum() / vol.sum() == pytest.approx(6 / math.pi, rel=1e-11)
    assert (t["type"] == 3).sum() == manifest["boundary"]["count"]


def test_no_initial_overlaps(chute):
    t = read_table(chute / "dump.0")
    x, r = t.vector("x", "y", "z"), t["radius"]
    box = t.box[:, 1] - t.box[:, 0]
    d = x[:, None, :] - x[None, :, :]
    d[..., :2] -= box[:2] * np.round(d[..., :2] / box[:2])
    dist = np.sqrt((d**2).sum(-1))
    gap = dist - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    flow = t["type"] != 3
    assert gap[flow].min() >= -1e-12


def test_free_particles_fall_with_tilted_gravity(chute, manifest):
    """Particles high above the pile are free: v = g t and x = x0 + g t^2/2 exactly."""
    t0, t1 = read_table(chute / "dump.0"), read_table(chute / "dump.500")
    assert t1.step * manifest["dt"] == pytest.approx(0.5)
    g = np.array([math.sin(math.radians(26)), 0.0, -math.cos(math.radians(26))])
    assert manifest["gravity"] == pytest.approx(g.tolist(), rel=1e-15)
    high = t1["z"] > 3.0
    assert high.sum() > 20
    v = t1.vector("vx", "vy", "vz")[high]
    np.testing.assert_allclose(v, np.tile(g * 0.5, (high.sum(), 1)), rtol=1e-6, atol=1e-9)
    order0 = np.argsort(t0["id"])
    x0 = t0.vector("x", "y", "z")[order0][np.searchsorted(t0["id"][order0], t1["id"][high])]
    dx = t1.vector("x", "y", "z")[high] - x0
    dx[:, 0] -= TINY["length"] * np.round((dx[:, 0] - 0.125 * g[0]) / TINY["length"])
    np.testing.assert_allclose(dx, np.tile(g * 0.125, (high.sum(), 1)), rtol=1e-6, atol=1e-9)


def test_base_does_not_move(chute, manifest):
    base_type = manifest["boundary"]["types"][0]
    first = read_table(chute / "dump.0")
    sel0 = first["type"] == base_type
    for step in steps_of(chute, "dump")[1:]:
        t = read_table(chute / f"dump.{step}")
        sel = t["type"] == base_type
        assert np.array_equal(t["id"][sel], first["id"][sel0])
        assert np.array_equal(t.vector("x", "y", "z")[sel], first.vector("x", "y", "z")[sel0])
        assert not t.vector("vx", "vy", "vz", "omegax", "omegay", "omegaz")[sel].any()
    z = first["z"][sel0]
    assert z.max() <= 1e-9 and z.min() >= -1.7 - 1e-9


@pytest.fixture(scope="module")
def landed(tmp_path_factory) -> Path:
    """The tiny chute once its particles have landed on the base (t = 8)."""
    out = tmp_path_factory.mktemp("landed") / "run"
    run_chute(ChuteParams(**{**TINY, **LANDED}), out, quiet=True)
    return out


def test_box_is_periodic_in_x_and_y(landed):
    manifest = json.loads((landed / "manifest.json").read_text())
    t = read_table(landed / "dump.8000")
    assert t.flags[:2] == ["pp", "pp"] and manifest["box"]["periodic"] == [True, True, False]
    x = t.vector("x", "y", "z")
    assert (x[:, 0] >= 0).all() and (x[:, 0] < TINY["length"]).all()
    assert (x[:, 1] >= 0).all() and (x[:, 1] < TINY["width"]).all()
    # contacts across the periodic faces are listed (the pair's centres are a box apart);
    # pairs inside the frozen base are not (the deck excludes them), so this needs the flow
    # to touch itself and the base across both faces
    c = read_table(landed / "contacts.8000")
    index = {int(i): k for k, i in enumerate(t["id"])}
    i1 = [index[int(i)] for i in c["id1"]]
    i2 = [index[int(i)] for i in c["id2"]]
    dx = np.abs(x[i1] - x[i2])
    assert (dx[:, 0] > TINY["length"] / 2).any() and (dx[:, 1] > TINY["width"] / 2).any()


def test_pairs_inside_the_frozen_base_are_not_computed(landed):
    """The deck leaves base-base pairs out of the neighbour lists; base-flow pairs stay."""
    manifest = json.loads((landed / "manifest.json").read_text())
    base_type = manifest["boundary"]["types"][0]
    t = read_table(landed / "dump.8000")
    c = read_table(landed / "contacts.8000")
    is_base = dict(zip(t["id"].astype(int), t["type"] == base_type, strict=True))
    in_base = np.array([is_base[int(i)] for i in c["id1"]]) & \
        np.array([is_base[int(j)] for j in c["id2"]])
    with_base = np.array([is_base[int(i)] != is_base[int(j)]
                          for i, j in zip(c["id1"], c["id2"], strict=True)])
    assert not in_base.any() and with_base.any()
    assert "neigh_modify    exclude group base base" in (landed / "in.chute").read_text()


def test_contact_forces_balance_per_atom(landed):
    """+f on id1, -f on id2 summed per atom gives f - m g of every flowing particle.

    The damping part is recomputed at dump time, so it differs by O(dt): 1% of the
    largest contact force bounds the residual here; with e = 1 it is exact (next test).
    """
    manifest = json.loads((landed / "manifest.json").read_text())
    for step in (8000,):
        res = contact_force_residual(read_table(landed / f"dump.{step}"),
                                     read_table(landed / f"contacts.{step}"), manifest)
        assert res.contacts > 50 and res.base_contacts > 10 and res.duplicate_pairs == 0
        assert res.relative < 1e-2


def test_contact_forces_are_exact_without_damping(tmp_path):
    out = tmp_path / "elastic"
    run_chute(ChuteParams(**{**TINY, **LANDED, "restitution": 1.0}), out, quiet=True)
    man = json.loads((out / "manifest.json").read_text())
    res = contact_force_residual(read_table(out / "dump.8000"),
                                 read_table(out / "contacts.8000"), man)
    assert res.contacts > 30 and res.base_contacts > 10  # an elastic flow bounces
    assert res.relative < 1e-9


def test_flow_moves_downslope(chute):
    t = read_table(chute / "dump.4000")
    flowing = t["type"] != 3
    assert t["vx"][flowing].mean() > 0.1
    assert abs(t["vy"][flowing].mean()) < t["vx"][flowing].mean()


def _two_particle_deck(pair_style: str, dt: float) -> str:
    return f"""units lj
atom_style sphere
atom_modify map array
boundary p p p
comm_modify vel yes
region box block 0 10 0 10 0 10
create_box 1 box
create_atoms 1 single 4.4 5 5
create_atoms 1 single 5.6 5 5
set type 1 diameter 1.0 density {RHO_MEAN!r}
velocity all set 0 0 0
set atom 1 vx 0.5
set atom 2 vx -0.5
{pair_style}
pair_coeff * *
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
fix 1 all nve/sphere
timestep {dt!r}
variable gap equal x[2]-x[1]-1.0
variable vrel equal vx[2]-vx[1]
fix out all print 1 "${{gap}} ${{vrel}}" file collision.txt screen no
run {int(round(0.4 / dt))}
"""


def test_two_particle_collision_reproduces_tc_and_e(tmp_path):
    """Head-on collision of two mean particles with the deck's pair style (dt = tc/500)."""
    p = ChuteParams(**{**TINY, "dt_factor": 500.0})
    run_chute(p, tmp_path / "deck", dry_run=True)
    deck = (tmp_path / "deck" / "in.chute").read_text().splitlines()
    pair_style = [ln for ln in deck if ln.startswith("pair_style")][-1]
    (tmp_path / "in.two").write_text(_two_particle_deck(pair_style, p.dt))
    subprocess.run(lammps.command("in.two", log="log.two"), cwd=tmp_path, check=True,
                   env=lammps.environment(), capture_output=True)
    data = np.loadtxt(tmp_path / "collision.txt", comments="#")
    gap, vrel = data[:, 0], data[:, 1]
    touching = gap < 0
    assert touching.any() and not touching[-1]
    tc = touching.sum() * p.dt
    e = vrel[-1] / -vrel[0]
    assert tc == pytest.approx(p.tc, rel=0.02)
    assert e == pytest.approx(p.restitution, rel=0.02)


def test_dry_run_deck_parses(tmp_path):
    out = tmp_path / "dry"
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "--dry-run", "-q",
                                      "--length", "8", "--width", "5", "--height", "4"])
    assert result.exit_code == 0, result.output
    assert (out / "in.chute").is_file() and (out / "manifest.json").is_file()
    assert not list(out.glob("dump.*"))
    proc = subprocess.run(lammps.command("in.chute", log="log.parse") + ["-skiprun"], cwd=out,
                          env=lammps.environment(), capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-2000:]
    assert "ERROR" not in proc.stdout


def test_resume_continues_where_the_run_stopped(tmp_path, chute):
    """Run to t = 2, resume to t = 3: the steps follow on, and the state follows the one run
    to t = 3. Not bit for bit: after a restart the engine recomputes the first forces from
    full-step velocities (an O(dt) change of the damping), which the flow then amplifies."""
    out = tmp_path / "part"
    run_chute(ChuteParams(**{**TINY, "t_end": 2.0, "restart_every": 1.0}), out, quiet=True)
    assert steps_of(out, "dump")[-1] == 2000
    stamp = (out / "dump.2000").stat().st_mtime_ns
    man = resume_chute(out, t_end=3.0, quiet=True)
    assert man["status"] == "complete" and man["resumed"][0]["from_step"] == 2000
    assert steps_of(out, "dump") == steps_of(out, "contacts") == list(range(0, 3001, 500))
    assert (out / "dump.2000").stat().st_mtime_ns == stamp  # not rewritten
    a, b = read_table(out / "dump.2500"), read_table(chute / "dump.2500")
    assert a.step == 2500 and a.time is None  # times are step x dt (manifest)
    assert np.array_equal(a["id"], b["id"])
    d = a.vector("x", "y", "z") - b.vector("x", "y", "z")
    d[:, :2] -= np.array([TINY["length"], TINY["width"]]) * np.round(
        d[:, :2] / [TINY["length"], TINY["width"]])
    assert np.abs(d).max() < 1e-3
    a, b = read_table(out / "dump.3000"), read_table(chute / "dump.3000")
    flow = a["type"] != 3
    assert a["vx"][flow].mean() == pytest.approx(b["vx"][flow].mean(), rel=0.05)


def test_two_mpi_ranks_list_each_contact_once(tmp_path):
    out = tmp_path / "np2"
    run_chute(ChuteParams(**{**TINY, **LANDED, "np": 2}), out, quiet=True)
    man = json.loads((out / "manifest.json").read_text())
    assert "mpiexec" in man["runs"][0]["command"][0]
    res = contact_force_residual(read_table(out / "dump.8000"),
                                 read_table(out / "contacts.8000"), man)
    assert res.duplicate_pairs == 0 and res.contacts > 50 and res.relative < 1e-2


def test_bad_input_exits_2_and_writes_nothing(tmp_path):
    out = tmp_path / "bad"
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "--tc", "-1"])
    assert result.exit_code == 2 and "--tc" in result.output
    assert not out.exists()
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "--species", "1,2"])
    assert result.exit_code == 2 and "DIAMETER:DENSITY:VOLUME_FRACTION" in result.output


def test_existing_run_is_not_overwritten(chute):
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(chute), "--dry-run"])
    assert result.exit_code == 2 and "--resume" in result.output


def test_engine_error_carries_the_lammps_message(tmp_path):
    out = tmp_path / "broken"
    run_chute(ChuteParams(**{**TINY, "t_end": 1.0, "restart_every": 0.5}), out, quiet=True)
    for restart in out.glob("restart.*"):  # every one: --resume falls back to older ones
        restart.write_bytes(b"this is not a restart file")
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "--resume",
                                      "--t-end", "2", "-q"])
    assert result.exit_code == 1
    assert "ERROR" in result.output and "restart" in result.output.lower()
    assert json.loads((out / "manifest.json").read_text())["status"] == "failed"


def test_mdanalysis_reads_run_chute_dumps(chute, manifest):
    """Other tools read the dumps as they are (no ITEM: TIME); granflow takes the times from
    the manifest's dt."""
    mda = pytest.importorskip("MDAnalysis")
    u = mda.Universe(str(chute / "dump.500"), format="LAMMPSDUMP", atom_style="id type x y z")
    assert len(u.atoms) == sum(s["count"] for s in manifest["species"]) + \
        manifest["boundary"]["count"]
    from granular_cg.io.stream import open_source

    src = open_source([str(chute / "dump.*")])
    assert src.times[1] == pytest.approx(500 * manifest["dt"])


def test_granflow_readers_take_the_run_directory(chute, manifest):
    """The streaming readers see species, boundary and contacts from the manifest."""
    from granular_cg.io.stream import open_source

    src = open_source([str(chute / "dump.*")], require_contacts=True)
    assert src.type_map.species == {"1": (1,), "2": (2,)}
    assert tuple(src.type_map.boundary) == (3,)
    snap = src.read(src.refs[-1])
    assert snap.time == pytest.approx(4.0) and snap.contacts is not None
    c = read_table(chute / "contacts.4000")
    fn, ft = c.vector("fnx", "fny", "fnz"), c.vector("ftx", "fty", "ftz")
    np.testing.assert_allclose(snap.contacts.force, fn + ft, rtol=1e-12, atol=1e-12)


def test_short_insertion_fails_loudly(tmp_path, monkeypatch):
    """create_atoms random ... overlap inserts fewer atoms than asked with only a warning:
    the deck counts them and stops with granflow's own ERROR line."""
    from granular_cg.dem import layout

    monkeypatch.setattr(layout, "INSERT_FRACTION", 0.6)  # beyond random sequential packing
    out = tmp_path / "short"
    result = CliRunner().invoke(cli, ["run-chute", "--out", str(out), "-q", "--tc", "0.05",
                                      "--length", "8", "--width", "5", "--height", "4"])
    assert result.exit_code == 1
    assert "ERROR: granflow: only" in result.output and "inserted" in result.output


def test_mpi_library_is_found_whatever_ld_library_path(monkeypatch):
    monkeypatch.setenv("LD_LIBRARY_PATH", "/nonexistent/lib")
    env = lammps.environment()
    first = Path(env["LD_LIBRARY_PATH"].split(":")[0])
    assert (first / "libmpi.so.12").exists()
    assert env["LD_LIBRARY_PATH"].endswith("/nonexistent/lib")
    assert lammps.locate().lmp.name == "lmp" and lammps.locate().mpiexec is not None
