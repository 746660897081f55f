"""Trajectories through MDAnalysis give the same snapshots as granflow's own reader."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from test_io_fixtures import BOX_HI, BOX_LO, particles, snapshot_text, write

from granular_cg.errors import InputError
from granular_cg.io.stream import open_source

pytest.importorskip("MDAnalysis")


@pytest.fixture
def dump(tmp_path):
    base = particles(30, seed=0, n_base=4)
    cols = []
    for s in range(3):  # a topology is fixed: same ids, types, radii; new x and v
        moved = particles(30, seed=s, n_base=4)
        cols.append({**base, **{k: moved[k] for k in ("x", "y", "z", "vx", "vy", "vz")}})
    text = "".join(snapshot_text(100 * k, c, fmt="%.6g") for k, c in enumerate(cols))
    return write(tmp_path / "traj.lammpstrj", text)


def test_lammps_dump_through_mdanalysis_matches_native_reader(dump):
    native = open_source([str(dump)], manifest=None, dt=0.01, boundary_types="3")
    radius = {1: 0.5, 2: 0.7, 3: 0.5}
    src = open_source([str(dump)], format="mdanalysis", mda_format="LAMMPSDUMP", dt=0.01,
                      manifest=None, boundary_types="3", radius=radius, density=2 / (4 / 3 *
                      math.pi), box_lo=tuple(BOX_LO), periodic="xy")
    assert len(src) == len(native) == 3
    assert src.type_map.species == {"1": (1,), "2": (2,)} and src.type_map.boundary == (3,)
    for a, b in zip(src, pickle.loads(pickle.dumps(native)), strict=True):
        order = np.argsort(a.ids)  # MDAnalysis sorts atoms by id
        assert np.array_equal(a.ids[order], b.ids)
        assert np.array_equal(a.types[order], b.types)
        assert np.allclose(a.x[order], b.x, rtol=1e-6, atol=1e-6)  # single precision
        assert np.allclose(a.v[order], b.v, rtol=1e-6, atol=1e-6)
        assert np.allclose(a.radius[order], b.radius)
        assert np.allclose(a.mass[order], b.mass, rtol=1e-6)  # m = 2 a^3 in the fixture
        assert a.time == pytest.approx(b.time) and a.timestep == b.timestep
        assert np.allclose(a.box_hi, BOX_HI) and a.periodic == (True, True, False)


def test_source_pickles_without_its_universe(dump):
    src = open_source([str(dump)], format="mdanalysis", mda_format="LAMMPSDUMP",
                      manifest=None, boundary_types="none", radius=0.5, mass=1.0)
    clone = pickle.loads(pickle.dumps(src))
    assert clone._universe is None
    assert np.array_equal(clone.read(clone.refs[2]).x, src.read(src.refs[2]).x)


def test_missing_radius_and_unreadable_input(dump, tmp_path):
    with pytest.raises(InputError, match="no particle radii"):
        open_source([str(dump)], format="mdanalysis", mda_format="LAMMPSDUMP",
                    manifest=None, boundary_types="none")
    with pytest.raises(InputError, match="no radius given for atom type 3"):
        open_source([str(dump)], format="mdanalysis", mda_format="LAMMPSDUMP",
                    manifest=None, boundary_types="none", radius={1: 0.5, 2: 0.7})
    bad = write(tmp_path / "bad.xyz", "not an xyz file\n")
    with pytest.raises(InputError, match="MDAnalysis cannot read"):
        open_source([str(bad)], manifest=None, boundary_types="none")


def test_several_files_no_topology_keep_every_frame_and_the_box_origin(tmp_path):
    """One snapshot per file, as LAMMPS writes dump.*: without a topology the first file is
    the topology and a frame too (it was taken as topology only: 3 files, 2 frames); the box
    origin comes back from the dump's header (MDAnalysis moves it to 0); the manifest's dt
    gives the times; --mda-format names the topology's format too (the ending '.*' says
    nothing)."""
    import json

    files = []
    base = particles(30, seed=0, n_base=4)
    for s in range(3):
        moved = particles(30, seed=s, n_base=4)
        cols = {**base, **{k: moved[k] for k in ("x", "y", "z", "vx", "vy", "vz")}}
        files.append(write(tmp_path / f"dump.{100 * s}", snapshot_text(100 * s, cols,
                                                                      fmt="%.6g")))
    (tmp_path / "manifest.json").write_text(json.dumps({"dt": 0.01, "boundary": {"types": [3]},
                                                        "species": [], "dumps": {}}))
    native = open_source([str(tmp_path / "dump.*")], boundary_types="3")
    src = open_source([str(tmp_path / "dump.*")], format="mdanalysis", mda_format="LAMMPSDUMP",
                      boundary_types="3", radius=0.5, mass=1.0, periodic="xy")
    assert len(src) == len(native) == 3
    for a, b in zip(src, native, strict=True):
        order = np.argsort(a.ids)
        assert np.allclose(a.x[order], b.x, rtol=1e-6, atol=1e-6)  # z not shifted
        assert np.allclose(a.box_lo, BOX_LO) and a.time == pytest.approx(b.time)
    assert [r.time for r in src.refs] == pytest.approx([0.0, 1.0, 2.0])  # manifest dt
