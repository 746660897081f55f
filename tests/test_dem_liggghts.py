"""``granflow run-chute --engine liggghts`` on tiny soft systems, and the two engines compared."""

from __future__ import annotations

import json
import math
import subprocess
from pathlib import Path

import numpy as np
import pytest
from dem_helpers import read_manifest, steps_of, tiny_run

from granular_cg.dem import lammps, liggghts
from granular_cg.dem.chute import resume_chute, run_chute
from granular_cg.dem.compare import compare_runs
from granular_cg.dem.params import RHO_MEAN, ChuteParams
from granular_cg.dem.verify import contact_force_residual, read_table

pytestmark = [
    pytest.mark.liggghts,
    pytest.mark.skipif(not Path(liggghts.DEFAULT_BINARY).is_file(),
                       reason="LIGGGHTS is not installed (apt-get install -y liggghts)"),
]

TINY = dict(engine="liggghts", length=8.0, width=5.0, height=4.0, tc=0.05, dump_every=0.5,
            t_end=4.0, seed=3)
#: the steady comparison: t = 60 at tc = 0.05, profiles averaged over 30 <= t <= 60
#: long enough for the flow to land on the base (pairs inside the base are not computed, so
#: contact tests need the flow's own contacts)
LANDED = dict(t_end=8.0, dump_every=4.0)
STEADY = dict(length=8.0, width=5.0, height=4.0, tc=0.05, dump_every=1.0, t_end=60.0)
SEEDS = (3, 4, 5)


@pytest.fixture(scope="module")
def chute(tmp_path_factory) -> Path:
    return tiny_run(tmp_path_factory, "liggghts", TINY)


@pytest.fixture(scope="module")
def manifest(chute) -> dict:
    return read_manifest(chute)


def test_outputs_and_manifest(chute, manifest):
    assert steps_of(chute, "dump") == steps_of(chute, "contacts") == list(range(0, 4001, 500))
    assert manifest["engine"]["name"] == "liggghts"
    assert manifest["engine"]["version"].startswith("LIGGGHTS-PUBLIC 3.8")
    cols = manifest["dumps"]["contact_columns"]
    assert set(cols) == {"id1", "id2", "f"}
    head = (chute / "dump.500").read_text().splitlines()
    atoms = next(ln for ln in head if ln.startswith("ITEM: ATOMS")).split()[2:]
    for col in "id type radius mass x y z vx vy vz omegax omegay omegaz".split():
        assert col in atoms
    entries = next(ln for ln in (chute / "contacts.500").read_text().splitlines()
                   if ln.startswith("ITEM: ENTRIES")).split()[2:]
    assert cols["id1"] in entries and all(c in entries for c in cols["f"])
    # same derived constants as the LAMMPS deck of the same parameters
    ref = ChuteParams(**{**TINY, "engine": "lammps"})
    assert manifest["derived"]["k_n"] == pytest.approx(ref.contacts().k_n, rel=1e-15)
    assert manifest["derived"]["counts"] == {s.label: s.count for s in ref.flowing_species()}


def test_counts_and_sizes_match_eq_d7(chute, manifest):
    t = read_table(chute / "dump.0")
    for sp in manifest["species"]:
        sel = t["type"] == sp["types"][0]
        assert sel.sum() == sp["count"]
        assert np.allclose(t["radius"][sel], sp["diameter"] / 2, rtol=1e-11)
        assert np.allclose(t["mass"][sel], sp["mass"], rtol=1e-9)
    assert (t["type"] == 3).sum() == manifest["boundary"]["count"] > 0


def test_no_initial_overlaps(chute):
    t = read_table(chute / "dump.0")
    x, r = t.vector("x", "y", "z"), t["radius"]
    box = t.box[:, 1] - t.box[:, 0]
    d = x[:, None, :] - x[None, :, :]
    d[..., :2] -= box[:2] * np.round(d[..., :2] / box[:2])
    gap = np.sqrt((d**2).sum(-1)) - (r[:, None] + r[None, :])
    np.fill_diagonal(gap, np.inf)
    assert gap[t["type"] != 3].min() >= -1e-12


def test_free_particles_fall_with_tilted_gravity(chute):
    t1 = read_table(chute / "dump.500")
    g = np.array([math.sin(math.radians(26)), 0.0, -math.cos(math.radians(26))])
    high = t1["z"] > 3.0
    assert high.sum() > 20
    np.testing.assert_allclose(t1.vector("vx", "vy", "vz")[high],
                               np.tile(g * 0.5, (high.sum(), 1)), rtol=1e-6, atol=1e-9)


def test_base_does_not_move(chute, manifest):
    first = read_table(chute / "dump.0")
    sel0 = first["type"] == 3
    for step in steps_of(chute, "dump")[1:]:
        t = read_table(chute / f"dump.{step}")
        sel = t["type"] == 3
        assert np.array_equal(t.vector("x", "y", "z")[sel], first.vector("x", "y", "z")[sel0])
        assert not t.vector("vx", "vy", "vz", "omegax", "omegay", "omegaz")[sel].any()


def test_a_vibrated_bed_settles_then_its_base_follows_the_drive(tmp_path_factory):
    """run-vibrated on LIGGGHTS (thesis Sec. 6.3.1): the bed settles at rest, then fix move
    variable moves the rough base as A (1 - cos(2 pi f t)) from the first snapshot on."""
    amplitude, period = 0.05, 2.0
    run = tiny_run(tmp_path_factory, "liggghts_vibrated", dict(
        TINY, length=5.0, theta=0.0, height=3.0, drive_amplitude=amplitude,
        drive_frequency=1 / period, t_end=2.0))
    manifest = read_manifest(run)
    assert manifest["bed_settle"]["steps"] > 0 and manifest["drive"]["base"] == "rough"
    base = manifest["boundary"]["types"][0]
    first = read_table(run / "dump.0")
    z0 = first["z"][first["type"] == base]
    assert np.abs(first["vz"][first["type"] != base]).max() < 0.01
    for step in steps_of(run, "dump"):
        t = read_table(run / f"dump.{step}")
        dz = t["z"][t["type"] == base] - z0
        want = amplitude * (1 - math.cos(2 * math.pi * step * manifest["dt"] / period))
        assert np.allclose(dz, want, atol=1e-9)


@pytest.fixture(scope="module")
def landed(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("landed") / "run"
    run_chute(ChuteParams(**{**TINY, **LANDED}), out, quiet=True)
    return out


def test_contacts_balance_forces_and_flag_periodic_faces(landed):
    """Damped contacts balance f - m g within 1 % while the flow lands (t = 4).

    Pairs inside the frozen base are not computed, so fewer contacts are listed than the
    LAMMPS test sees. (Once the flow is dense, t = 8, LIGGGHTS's dump-time recomputation of
    the damping departs from the integrated force by about 7 % of the largest force, with or
    without the base exclusion; LAMMPS stays within 1 %.)"""
    manifest = json.loads((landed / "manifest.json").read_text())
    step = 4000
    parts, cont = read_table(landed / f"dump.{step}"), read_table(landed / f"contacts.{step}")
    res = contact_force_residual(parts, cont, manifest)
    assert res.contacts > 10 and res.base_contacts > 5 and res.duplicate_pairs == 0
    assert res.relative < 1e-2
    flag = cont[manifest["dumps"]["contact_other_columns"]["periodic_flag"]]
    assert flag.any()
    assert parts.flags[:2] == ["pp", "pp"]


def test_elastic_contacts_are_exact(tmp_path):
    out = tmp_path / "elastic"
    run_chute(ChuteParams(**{**TINY, **LANDED, "restitution": 1.0}), out, quiet=True)
    man = json.loads((out / "manifest.json").read_text())
    res = contact_force_residual(read_table(out / "dump.8000"),
                                 read_table(out / "contacts.8000"), man)
    assert res.contacts > 30 and res.relative < 1e-9  # an elastic flow bounces


def _collision_deck(engine: str, setup: str, frozen: bool, dt: float) -> str:
    head = {"liggghts": "atom_style granular\nnewton off\ncommunicate single vel yes\n",
            "lammps": "atom_style sphere\ncomm_modify vel yes\n"}[engine]
    return f"""units lj
{head}atom_modify map array
boundary p p p
region box block 0 10 0 10 0 10
create_box 3 box
create_atoms 1 single 4.4 5 5
create_atoms 1 single 5.6 5 5
set type 1 diameter 1.0 density {RHO_MEAN!r}
group a id 1
group b id 2
velocity a set 0.5 0 0
velocity b set {0.0 if frozen else -0.5} 0 0
{setup}
pair_coeff * *
neighbor 0.2 bin
neigh_modify delay 0 every 1 check yes
fix 1 {'a' if frozen else 'all'} nve/sphere
{'fix 2 b freeze' if frozen else ''}
timestep {dt!r}
variable gap equal x[2]-x[1]-1.0
variable vrel equal vx[2]-vx[1]
fix out all print 1 "${{gap}} ${{vrel}}" file collision.txt screen no
run {int(round(0.5 / dt))}
"""


def _collide(tmp_path: Path, engine: str, frozen: bool) -> tuple[float, float]:
    p = ChuteParams(**{**TINY, "engine": engine, "dt_factor": 500.0})
    where = tmp_path / f"{engine}{int(frozen)}"
    run_chute(p, where / "deck", dry_run=True)
    deck = (where / "deck" / "in.chute").read_text().splitlines()
    pair = [ln for ln in deck if ln.startswith("pair_style")][-1]
    materials = {ln.split()[1]: ln for ln in deck if ln.startswith("fix             m_")}
    setup = "\n".join([*materials.values(), pair])
    (where / "in.two").write_text(_collision_deck(engine, setup, frozen, p.dt))
    mod = liggghts if engine == "liggghts" else lammps
    subprocess.run(mod.command("in.two", log="log.two"), cwd=where, env=mod.environment(),
                   check=True, capture_output=True)
    data = np.loadtxt(where / "collision.txt", comments="#")
    return (data[:, 0] < 0).sum() * p.dt, data[-1, 1] / -data[0, 1]


def test_two_particle_collision_reproduces_tc_and_e(tmp_path):
    tc, e = _collide(tmp_path, "liggghts", frozen=False)
    assert tc == pytest.approx(TINY["tc"], rel=0.02)
    assert e == pytest.approx(0.88, rel=0.02)


def test_engines_treat_frozen_base_particles_alike(tmp_path):
    """A particle hitting a frozen one: both engines use m_eff = mass of the moving one."""
    lg, lm = _collide(tmp_path, "liggghts", True), _collide(tmp_path, "lammps", True)
    assert lg == pytest.approx(lm, rel=1e-6)
    m = 1.0
    c = ChuteParams(**TINY).contacts()
    damp = c.gamma_n_per_mass / 2
    omega = math.sqrt(c.k_n / m - damp**2)
    assert lg[0] == pytest.approx(math.pi / omega, rel=0.02)
    assert lg[1] == pytest.approx(math.exp(-damp * math.pi / omega), rel=0.02)


def test_resume_continues_where_the_run_stopped(tmp_path, chute):
    out = tmp_path / "part"
    run_chute(ChuteParams(**{**TINY, "t_end": 2.0, "restart_every": 1.0}), out, quiet=True)
    kept = (out / "dump.2000").read_bytes()
    man = resume_chute(out, t_end=3.0, quiet=True)
    assert man["status"] == "complete"
    assert steps_of(out, "dump") == steps_of(out, "contacts") == list(range(0, 3001, 500))
    assert (out / "dump.2000").read_bytes() == kept
    a, b = read_table(out / "dump.2500"), read_table(chute / "dump.2500")
    assert np.array_equal(a["id"], b["id"])
    d = a.vector("x", "y", "z") - b.vector("x", "y", "z")
    d[:, :2] -= np.array([8.0, 5.0]) * np.round(d[:, :2] / [8.0, 5.0])
    assert np.abs(d).max() < 1e-3


def test_two_mpi_ranks_list_each_contact_once(tmp_path):
    out = tmp_path / "np2"
    # elastic, so that the balance is exact (see the damped test above)
    run_chute(ChuteParams(**{**TINY, **LANDED, "np": 2, "restitution": 1.0}), out, quiet=True)
    man = json.loads((out / "manifest.json").read_text())
    assert "mpirun" in man["runs"][0]["command"][0]
    res = contact_force_residual(read_table(out / "dump.4000"),
                                 read_table(out / "contacts.4000"), man)
    assert res.duplicate_pairs == 0 and res.contacts > 10 and res.relative < 1e-9


@pytest.fixture(scope="module")
def ensembles(tmp_path_factory) -> dict[str, list[Path]]:
    """Three seeds of the same steady chute on each engine, one on LAMMPS at 22 degrees."""
    root = tmp_path_factory.mktemp("steady")
    runs: dict[str, list[Path]] = {"lammps": [], "liggghts": [], "lammps22": []}
    for seed in SEEDS:
        for key, engine, theta in (("lammps", "lammps", 26.0), ("liggghts", "liggghts", 26.0),
                                   ("lammps22", "lammps", 22.0)):
            if key == "lammps22" and seed != SEEDS[0]:
                continue
            out = root / f"{key}-{seed}"
            run_chute(ChuteParams(engine=engine, theta=theta, seed=seed, **STEADY), out,
                      quiet=True)
            runs[key].append(out)
    return runs


@pytest.mark.slow
def test_engines_agree_on_steady_profiles(ensembles):
    """Density and downslope velocity profiles of LAMMPS and LIGGGHTS ensembles agree
    within 3 standard errors of the ensemble means at every height of the dense flow."""
    c = compare_runs(ensembles["lammps"], ensembles["liggghts"], tmin=30, tmax=60,
                     z=(0.0, 6.0), n=24)
    assert c.agree(k=3.0), c.max_z_score
    ds = c.dataset
    assert float(ds["velocity_x_a"].sel(z=2.0, method="nearest")) > 0.1


@pytest.mark.slow
def test_profile_comparison_detects_a_different_chute(ensembles):
    """The same comparison tells a 22-degree chute from the 26-degree one."""
    c = compare_runs(ensembles["lammps"], ensembles["lammps22"], tmin=30, tmax=60,
                     z=(0.0, 6.0), n=24)
    assert not c.agree(k=3.0)
    assert c.max_z_score["velocity_x"] > 5


def test_floor_wall_forces_are_dumped_and_read(chute, manifest, tmp_path):
    """The floor wall keeps its force on each atom (store_force yes): the particle dumps
    carry f_force_floor[1..3], the manifest names the wall as floor:zplane=POS, and
    coarse-grain reads the run with it (the manifest's default)."""
    from test_cli_manners import invoke

    (fix,) = manifest["dumps"]["wall_fixes"]
    assert fix == f"floor:zplane={manifest['boundary']['floor_wall_z']!r}"
    head = (chute / "dump.500").read_text().splitlines()
    atoms = next(ln for ln in head if ln.startswith("ITEM: ATOMS")).split()[2:]
    assert [f"f_force_floor[{k}]" for k in (1, 2, 3)] == atoms[-3:]
    res = invoke("coarse-grain", str(chute / "dump.*"), "--stattype", "O", "-q",
                 "-o", str(tmp_path / "o.nc"))
    assert res.exit_code == 0, res.output
