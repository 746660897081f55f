"""Contact dumps: layouts, matching by timestep, and the errors of bad contact data."""

from __future__ import annotations

import numpy as np
import pytest
from test_io_fixtures import contact_text, manifest, particles, snapshot_text, write

from granular_cg.errors import InputError
from granular_cg.io.contacts import liggghts_layout, parse_contact_columns
from granular_cg.io.stream import open_source


def _run(tmp_path, steps=(0, 10), n=12, suffix=""):
    """Particle dumps dump.<step>; returns the particle columns per step."""
    cols = {}
    for s in steps:
        cols[s] = particles(n, seed=s, n_base=2)
        write(tmp_path / f"dump.{s}{suffix}", snapshot_text(s, cols[s], time=s / 100))
    return cols


def _pairs(cols, rng, m=6):
    ids = cols["id"]
    k = rng.choice(len(ids), size=(m, 2), replace=False)
    return ids[k[:, 0]], ids[k[:, 1]]


@pytest.mark.parametrize("suffix", ["", ".gz"])
def test_beside_dumps_normal_plus_tangential_is_summed(tmp_path, suffix):
    cols = _run(tmp_path, suffix=suffix)
    rng = np.random.default_rng(4)
    expect = {}
    for s, c in cols.items():
        a, b = _pairs(c, rng)
        fn, ft = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
        rows = np.column_stack([a, b, fn, ft])
        names = ["id1", "id2", "fnx", "fny", "fnz", "ftx", "fty", "ftz"]
        write(tmp_path / f"contacts.{s}{suffix}", contact_text(s, names, rows))
        expect[s] = (a, b, fn + ft)
    manifest(tmp_path)
    src = open_source([str(tmp_path / f"dump.*{suffix}")])
    assert all(r.contacts_path for r in src.refs)
    for snap in src:
        a, b, f = expect[snap.timestep]
        assert np.array_equal(snap.contacts.id1, a) and np.array_equal(snap.contacts.id2, b)
        assert np.array_equal(snap.contacts.force, f)


def test_canonical_layout_with_extra_columns_and_pattern(tmp_path):
    cols = _run(tmp_path, steps=(5,))
    a, b = _pairs(cols[5], np.random.default_rng(1))
    f = np.arange(18.0).reshape(6, 3)
    rows = np.column_stack([np.arange(6), a, b, np.ones(6), f])
    names = ["index", "id2", "id1", "dist", "fx", "fy", "fz"]  # names, not positions, count
    (tmp_path / "elsewhere").mkdir()
    write(tmp_path / "elsewhere" / "forces.5", contact_text(5, names, rows, int_cols=3))
    src = open_source([str(tmp_path / "dump.5")], contacts=str(tmp_path / "elsewhere/*"),
                      manifest=None, boundary_types="3")
    c = src.first().contacts
    assert np.array_equal(c.id1, b) and np.array_equal(c.id2, a)
    assert np.array_equal(c.force, f)


def test_column_maps_string_dict_and_manifest(tmp_path):
    cols = _run(tmp_path, steps=(0,))
    a, b = _pairs(cols[0], np.random.default_rng(2))
    f = np.random.default_rng(3).normal(size=(6, 3))
    names = ["c_p[1]", "c_p[2]", "c_f[1]", "c_f[2]", "c_f[3]"]
    write(tmp_path / "contacts.0", contact_text(0, names, np.column_stack([a, b, f])))
    spec = "id1=c_p[1],id2=c_p[2],f=c_f[1]:c_f[2]:c_f[3]"
    as_dict = {"id1": "c_p[1]", "id2": "c_p[2]", "f": ["c_f[1]", "c_f[2]", "c_f[3]"]}
    for kwargs in ({"contact_columns": spec}, {"contact_columns": as_dict}):
        src = open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="3",
                          **kwargs)
        assert np.array_equal(src.first().contacts.force, f)
    manifest(tmp_path, dumps={"contact_columns": as_dict})
    assert np.array_equal(open_source([str(tmp_path / "dump.0")]).first().contacts.force, f)
    with pytest.raises(InputError, match="contact columns not recognised") as err:
        list(open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="3"))
    assert "contacts.0" in str(err.value) and "--contact-columns" in str(err.value)


def test_lammps_pair_local_and_liggghts_presets(tmp_path):
    cols = _run(tmp_path, steps=(0, 10))
    rng = np.random.default_rng(5)
    a, b = _pairs(cols[0], rng)
    fn, ft = rng.normal(size=(6, 3)), rng.normal(size=(6, 3))
    names = ["c_cprop[1]", "c_cprop[2]", *[f"c_cpair[{k}]" for k in range(1, 7)]]
    write(tmp_path / "contacts.0", contact_text(0, names, np.column_stack([a, b, fn, ft])))
    # LIGGGHTS pair/gran/local pos id force delta: 6 + 3 + 3 + 1 columns
    a2, b2 = _pairs(cols[10], rng)
    pos, f2 = rng.normal(size=(6, 6)), rng.normal(size=(6, 3))
    rows = np.column_stack([pos, a2, b2, np.zeros(6), f2, np.full(6, 0.01)])
    names = [f"c_cpgl[{k}]" for k in range(1, 14)]
    text = contact_text(10, names, rows, int_cols=0)
    write(tmp_path / "contacts.10", text)
    src = open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="3",
                      contact_columns="lammps-pair-local")
    c = src.first().contacts
    assert np.array_equal(c.id1, a) and np.array_equal(c.force, fn + ft)
    src = open_source([str(tmp_path / "dump.10")], manifest=None, boundary_types="3",
                      contact_columns="liggghts:pos,id,force,delta")
    c = src.first().contacts
    assert np.array_equal(c.id1, a2) and np.array_equal(c.id2, b2)
    assert np.array_equal(c.force, f2)
    lay = liggghts_layout("force_tangential id pos force_normal")  # order given is irrelevant
    assert (lay.id1, lay.id2, lay.force) == (6, 7, (9, 10, 11, 12, 13, 14))


def test_column_map_errors():
    with pytest.raises(InputError, match="needs three names"):
        parse_contact_columns("id1=a,id2=b,f=x:y")
    with pytest.raises(InputError, match="either f or both fn and ft"):
        parse_contact_columns("id1=a,id2=b,fn=x:y:z")
    with pytest.raises(InputError, match="KEY=NAME"):
        parse_contact_columns("id1=a,id2")
    with pytest.raises(InputError, match="as many values as the pair style keeps"):
        parse_contact_columns("liggghts:id,force,history")
    with pytest.raises(InputError, match="unknown or unsupported keyword"):
        parse_contact_columns("liggghts:id,force,colour")


def test_liggghts_contact_point_and_torque_parts_are_placed():
    """LIGGGHTS 3.8 writes pos, vel, id, force, force_normal, force_tangential, torque,
    torque_normal, torque_tangential, contactArea, delta, contactPoint in that order."""
    lay = liggghts_layout("contactPoint,id,force")
    assert (lay.id1, lay.id2, lay.force) == (0, 1, (3, 4, 5))
    lay = liggghts_layout("id torque_tangential force_normal force_tangential contactPoint")
    assert (lay.id1, lay.id2, lay.force) == (0, 1, (3, 4, 5, 6, 7, 8))
    with pytest.raises(InputError, match="heatFlux and contactPoint"):
        liggghts_layout("id,force,heatFlux,contactPoint")


def _bad(tmp_path, rows, *patterns, names=("id1", "id2", "fx", "fy", "fz"), step=0):
    write(tmp_path / f"contacts.{step}", contact_text(step, list(names), rows))
    with pytest.raises(InputError) as err:
        list(open_source([str(tmp_path / "dump.*")], manifest=None, boundary_types="3"))
    for p in (f"contacts.{step}", *patterns):
        assert p in str(err.value), str(err.value)
    assert err.value.exit_code == 2


def test_contacts_naming_unknown_ids(tmp_path):
    cols = _run(tmp_path, steps=(0,))
    ids = cols[0]["id"]
    rows = np.array([[ids[0], ids[1], 1, 0, 0], [ids[2], 10**6, 0, 1, 0]], dtype=float)
    _bad(tmp_path, rows, "contact row 2", "id2 = 1000000", "not in the particle snapshot")
    rows = np.array([[ids[0], ids[0], 1, 0, 0]], dtype=float)
    _bad(tmp_path, rows, "with itself")


def test_duplicate_pairs_in_either_order(tmp_path):
    cols = _run(tmp_path, steps=(0,))
    ids = cols[0]["id"]
    rows = np.array([[ids[0], ids[1], 1, 0, 0], [ids[3], ids[4], 0, 1, 0],
                     [ids[1], ids[0], -1, 0, 0]], dtype=float)
    _bad(tmp_path, rows, f"duplicate contact pair ({ids[0]}, {ids[1]})", "rows 1 and 3")


def test_truncated_contacts_and_nan_force(tmp_path):
    cols = _run(tmp_path, steps=(0,))
    ids = cols[0]["id"]
    rows = np.array([[ids[0], ids[1], 1, 0, 0], [ids[3], ids[4], 0, np.nan, 0]])
    _bad(tmp_path, rows, "non-finite", "'fy'", "contact row 2")
    text = contact_text(0, ["id1", "id2", "fx", "fy", "fz"], rows[:1])
    write(tmp_path / "contacts.0", text.replace("NUMBER OF ENTRIES\n1", "NUMBER OF ENTRIES\n3"))
    with pytest.raises(InputError, match="announces 3 contact rows, found 1"):
        list(open_source([str(tmp_path / "dump.*")], manifest=None, boundary_types="3"))


def test_contact_timestep_without_particles_and_missing_contacts(tmp_path):
    cols = _run(tmp_path, steps=(0, 10))
    ids = cols[0]["id"]
    rows = np.array([[ids[0], ids[1], 1.0, 0, 0]])
    names = ["id1", "id2", "fx", "fy", "fz"]
    write(tmp_path / "contacts.0", contact_text(0, names, rows) + contact_text(20, names, rows))
    with pytest.raises(InputError, match="timestep 20 has no particle snapshot"):
        open_source([str(tmp_path / "dump.*")], manifest=None, boundary_types="3")
    write(tmp_path / "contacts.0", contact_text(0, names, rows))  # dump.10 has none
    with pytest.raises(InputError, match="no contacts for this snapshot") as err:
        open_source([str(tmp_path / "dump.*")], manifest=None, boundary_types="3")
    assert "dump.10" in str(err.value) and "timestep 10" in str(err.value)
    src = open_source([str(tmp_path / "dump.*")], contacts=None, manifest=None,
                      boundary_types="3")
    assert not any(r.contacts_path for r in src.refs) and all(s.contacts is None for s in src)


def test_require_contacts(tmp_path):
    _run(tmp_path, steps=(0,))
    src = open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="3")
    assert not any(r.contacts_path for r in src.refs)
    with pytest.raises(InputError, match="no contacts for this snapshot"):
        open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="3",
                    require_contacts=True)


def test_contact_timestep_mismatch_inside_file(tmp_path):
    """A contacts.<step> file whose header says another step than its name is caught."""
    cols = _run(tmp_path, steps=(0, 10))
    rows = np.array([[cols[0]["id"][0], cols[0]["id"][1], 1.0, 0, 0]])
    names = ["id1", "id2", "fx", "fy", "fz"]
    write(tmp_path / "contacts.0", contact_text(0, names, rows))
    write(tmp_path / "contacts.10", contact_text(0, names, rows))
    with pytest.raises(InputError, match="no contacts for this snapshot"):
        open_source([str(tmp_path / "dump.*")], manifest=None, boundary_types="3")
