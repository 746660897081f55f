"""LAMMPS particle dumps through open_source: values, layout variants, streaming, errors."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest
from test_io_fixtures import BOX_HI, BOX_LO, manifest, particles, snapshot_text, write

from granular_cg.errors import InputError
from granular_cg.io.lammps_dump import scan_snapshots
from granular_cg.io.stream import expand_paths, open_source


def _same(snap, cols):
    assert np.array_equal(snap.ids, cols["id"])
    assert np.array_equal(snap.types, cols["type"])
    assert np.array_equal(snap.x, np.column_stack([cols["x"], cols["y"], cols["z"]]))
    assert np.array_equal(snap.v, np.column_stack([cols["vx"], cols["vy"], cols["vz"]]))
    assert np.array_equal(snap.radius, cols["radius"])
    assert np.array_equal(snap.mass, cols["mass"])


@pytest.mark.parametrize("suffix", ["", ".gz"])
def test_values_round_trip_exactly_any_column_order(tmp_path, suffix):
    """17-digit values come back bit-identical, whatever the column order, plain or gzip."""
    cols = [particles(50, seed=s) for s in range(3)]
    order = ["vz", "x", "type", "mass", "y", "id", "radius", "vx", "z", "vy"]
    text = "".join(snapshot_text(1000 * k, c, order=order, time=0.5 * k)
                   for k, c in enumerate(cols))
    path = write(tmp_path / f"dump.all{suffix}", text)
    src = open_source([str(path)], manifest=None, boundary_types="none")
    assert len(src) == 3
    for k, snap in enumerate(src):
        _same(snap, cols[k])
        assert snap.timestep == 1000 * k and snap.time == 0.5 * k and snap.index == k
        assert snap.periodic == (True, True, False)
        assert np.array_equal(snap.box_lo, BOX_LO) and np.array_equal(snap.box_hi, BOX_HI)
        assert snap.contacts is None


def test_short_numbers_parse_like_python_float(tmp_path):
    """The compiled parser agrees with float() on %g, exponents, signs and long mantissas."""
    values = ["0", "-0", "1e-300", "-2.5E+07", "3.", ".5", "+7", "123456789012345678901",
              "0.1000000000000000055511151231257827", "6.02214076e23", "9007199254740993",
              "-1.7976931348623157e308", "4.9e-324", "0.000001234"]
    n = len(values)
    cols = particles(n)
    head = snapshot_text(0, cols).split("ITEM: ATOMS")[0]
    rows = [f"{cols['id'][k]} 1 0.5 1 {values[k]} 0 0 0 0 0" for k in range(n)]
    text = head + "ITEM: ATOMS id type radius mass x y z vx vy vz\n" + "\n".join(rows)
    path = write(tmp_path / "dump.0", text)
    snap = open_source([str(path)], manifest=None, boundary_types="none", dt=1.0).first()
    assert [float(v) for v in values] == snap.x[:, 0].tolist()


def test_fractions_of_every_length_parse_like_python_float(tmp_path):
    """Fractions are read eight digits at a time: 0-24 digits, every integer-part length,
    signs and exponents, and the last number of the file (its last bytes one at a time)."""
    rng = np.random.default_rng(3)
    values = []
    for nfrac in range(25):
        for nint in range(4):
            digits = "".join(rng.choice(list("0123456789"), nint + nfrac))
            sign = rng.choice(["", "-", "+"])
            exp = rng.choice(["", f"e{rng.integers(-30, 30)}", "E+05"])
            values.append(f"{sign}{digits[:nint]}.{digits[nint:]}{exp}")
    values = [v for v in values if any(ch.isdigit() for ch in v.split("e")[0].split("E")[0])]
    n = len(values)
    cols = particles(n)
    head = snapshot_text(0, cols).split("ITEM: ATOMS")[0]
    rows = [f"{cols['id'][k]} 1 0.5 1 0 0 0 0 0 {values[k]}" for k in range(n)]
    for tail in ("\n", ""):  # the file's last number ends with a newline, or at the end
        text = head + "ITEM: ATOMS id type radius mass x y z vx vy vz\n" + "\n".join(rows)
        path = write(tmp_path / "dump.0", text + tail)
        snap = open_source([str(path)], manifest=None, boundary_types="none",
                           dt=1.0).first()
        assert [float(v) for v in values] == snap.v[:, 2].tolist()


def test_natural_order_and_variable_particle_number(tmp_path):
    sizes = {2: 10, 10: 7, 100: 12}  # timestep -> N; files named so that text order differs
    for step, n in sizes.items():
        write(tmp_path / f"dump.{step}", snapshot_text(step, particles(n, seed=step)))
    assert [p.rsplit(".", 1)[1] for p in expand_paths([str(tmp_path / "dump.*")])] == [
        "2", "10", "100"]
    manifest(tmp_path, dt=0.01)
    src = open_source([str(tmp_path / "dump.*")])
    assert [r.timestep for r in src.refs] == [2, 10, 100]
    assert [len(s) for s in src] == [10, 7, 12]
    assert np.allclose(src.times, [0.02, 0.1, 1.0])  # timestep * dt from the manifest


def test_dt_option_overrides_manifest_and_missing_time_gives_timesteps(tmp_path):
    write(tmp_path / "dump.5", snapshot_text(5, particles(4)))
    src = open_source([str(tmp_path / "dump.5")], manifest=None, dt=0.2, boundary_types="3")
    assert src.refs[0].time == pytest.approx(1.0) and src.time_source.startswith("timestep x")
    # no ITEM: TIME and no dt: the times are the timesteps, and the source says so
    src = open_source([str(tmp_path / "dump.5")], manifest=None, boundary_types="3")
    assert src.refs[0].time == 5.0 and "--dt" in src.time_source


def test_random_access_pickled_refs_and_source(tmp_path):
    cols = [particles(20, seed=s) for s in range(4)]
    text = "".join(snapshot_text(10 * k, c, time=float(k)) for k, c in enumerate(cols))
    write(tmp_path / "dump.multi.gz", text)
    src = open_source([str(tmp_path / "dump.multi.gz")], manifest=None, boundary_types="none")
    clone = pickle.loads(pickle.dumps(src))
    refs = pickle.loads(pickle.dumps(src.refs))
    for k in (3, 0, 2, 1):  # backwards seeks in a gzip stream too
        _same(clone.read(refs[k]), cols[k])


def test_scan_offsets_point_at_each_timestep(tmp_path):
    text = "".join(snapshot_text(k, particles(3, seed=k)) for k in range(5))
    path = write(tmp_path / "dump.x", text)
    refs = scan_snapshots(path)
    raw = path.read_bytes()
    assert [r.timestep for r in refs] == list(range(5))
    for r in refs:
        assert raw[r.offset:].startswith(b"ITEM: TIMESTEP")
    assert refs[-1].end == len(raw) and all(
        a.end == b.offset for a, b in zip(refs[:-1], refs[1:], strict=True))


def test_gzip_index_across_chunk_boundaries(tmp_path, monkeypatch):
    """The gzip scan finds marks split across read chunks."""
    import granular_cg.io.lammps_dump as ld

    monkeypatch.setattr(ld, "_CHUNK", 97)
    monkeypatch.setattr(ld, "_HEADER_PEEK", 64)
    text = "".join(snapshot_text(k, particles(5, seed=k), time=k / 10) for k in range(7))
    plain = ld.scan_snapshots(write(tmp_path / "d.txt", text))
    gz = ld.scan_snapshots(write(tmp_path / "d.txt.gz", text))
    assert [(r.offset, r.end, r.timestep, r.time) for r in plain] == [
        (r.offset, r.end, r.timestep, r.time) for r in gz]


def test_scaled_coordinates_diameter_and_density_columns(tmp_path):
    cols = particles(6)
    lo, hi = BOX_LO, BOX_HI
    scaled = dict(cols)
    for k, c in enumerate("xyz"):
        scaled[c + "s"] = (cols[c] - lo[k]) / (hi[k] - lo[k])
    scaled["diameter"] = 2 * cols["radius"]
    scaled["density"] = np.full(6, 3.0)
    order = ["id", "type", "xs", "ys", "zs", "vx", "vy", "vz", "diameter", "density"]
    write(tmp_path / "dump.0", snapshot_text(0, scaled, order=order))
    snap = open_source([str(tmp_path / "dump.0")], manifest=None, boundary_types="none",
                       dt=1.0).first()
    assert np.allclose(snap.x, np.column_stack([cols["x"], cols["y"], cols["z"]]), atol=1e-14)
    assert np.array_equal(snap.radius, cols["radius"])
    assert np.allclose(snap.mass, 3.0 * 4 / 3 * math.pi * cols["radius"] ** 3, rtol=1e-15)


def test_mass_and_radius_from_manifest_per_type(tmp_path):
    cols = particles(8, n_base=2)
    order = ["id", "type", "x", "y", "z", "vx", "vy", "vz"]
    write(tmp_path / "dump.0", snapshot_text(0, cols, order=order))
    manifest(tmp_path)
    snap = open_source([str(tmp_path / "dump.*")]).first()
    d = np.select([snap.types == 1, snap.types == 2], [1.0, 1.4], 1.0)
    assert np.allclose(snap.radius, d / 2)
    assert np.allclose(snap.mass, 1.9 * math.pi / 6 * d**3)


def test_duplicate_timesteps_keep_the_first(tmp_path):
    a, b = particles(3, seed=1), particles(3, seed=2)
    write(tmp_path / "dump.a", snapshot_text(0, a) + snapshot_text(100, a))
    write(tmp_path / "dump.b", snapshot_text(100, b) + snapshot_text(200, b))
    with pytest.warns(UserWarning, match="timestep 100 already read"):
        src = open_source([str(tmp_path / "dump.a"), str(tmp_path / "dump.b")], manifest=None,
                          boundary_types="none", dt=1.0)
    assert [r.timestep for r in src.refs] == [0, 100, 200]
    assert src.refs[1].path.endswith("dump.a")


# ------------------------------------------------------------------------------- bad input


def _open(tmp_path, text, name="dump.7"):
    write(tmp_path / name, text)
    return open_source([str(tmp_path / name)], manifest=None, boundary_types="none", dt=1.0)


def _error(tmp_path, text, *patterns):
    with pytest.raises(InputError) as err:
        list(_open(tmp_path, text))
    msg = str(err.value)
    for p in ("dump.7", *patterns):
        assert p in msg, msg
    assert err.value.exit_code == 2
    return msg


def test_truncated_snapshot_names_file_snapshot_and_count(tmp_path):
    good = snapshot_text(3, particles(5))
    bad = snapshot_text(7, particles(10), count=12)
    _error(tmp_path, good + bad, "snapshot 1 (timestep 7)", "announces 12", "found 10")


def test_truncated_inside_a_row(tmp_path):
    text = snapshot_text(7, particles(10))
    _error(tmp_path, text[: text.rfind(" ")], "snapshot 0 (timestep 7)", "truncated")


def test_more_rows_than_announced(tmp_path):
    _error(tmp_path, snapshot_text(7, particles(6), count=4), "more atom rows", "says 4")


def test_row_with_missing_value(tmp_path):
    text = snapshot_text(7, particles(6)).rstrip("\n")
    lines = text.split("\n")
    lines[11] = lines[11].rsplit(" ", 1)[0]  # drop the last value of atom row 3
    _error(tmp_path, "\n".join(lines) + "\n", "atom row 3", "has 9 values, expected 10")


def test_missing_required_column(tmp_path):
    cols = particles(4)
    order = ["id", "type", "radius", "mass", "x", "y", "z", "vx", "vy"]
    _error(tmp_path, snapshot_text(7, cols, order=order), "missing column", "vz")
    order = ["id", "type", "x", "y", "z", "vx", "vy", "vz"]
    _error(tmp_path, snapshot_text(7, cols, order=order), "radius or diameter",
           "mass or density")


@pytest.mark.parametrize("token", ["nan", "-inf", "NaN", "inf"])
def test_non_finite_values(tmp_path, token):
    text = snapshot_text(7, particles(5)).split("\n")
    parts = text[12].split()
    parts[8] = token
    text[12] = " ".join(parts)
    _error(tmp_path, "\n".join(text), "non-finite", "'vy'", "atom row 4")


def test_garbage_number_and_non_integer_id(tmp_path):
    text = snapshot_text(7, particles(5)).split("\n")
    parts = text[10].split()
    parts[4] = "1.2.3"
    _error(tmp_path, "\n".join(text[:10] + [" ".join(parts)] + text[11:]),
           "expected a number in column 'x'")
    text = snapshot_text(7, particles(5)).split("\n")
    parts = text[9].split()
    parts[0] = "4.5"
    _error(tmp_path, "\n".join(text[:9] + [" ".join(parts)] + text[10:]),
           "column 'id' must hold integers")


def test_duplicate_particle_ids_and_unknown_types(tmp_path):
    cols = particles(5)
    cols["id"][3] = cols["id"][1]
    _error(tmp_path, snapshot_text(7, cols), "particle id 6 appears more than once")
    write(tmp_path / "dump.7", snapshot_text(7, particles(5)))
    src = open_source([str(tmp_path / "dump.7")], manifest=None, dt=1.0,
                      species_types="1:1", boundary_types="3")
    with pytest.raises(InputError, match=r"atom type\(s\) \[2\]"):
        src.first()


def test_not_a_dump_and_missing_files(tmp_path):
    write(tmp_path / "notes.txt", "hello\n")
    with pytest.raises(InputError, match="no 'ITEM: TIMESTEP'"):
        open_source([str(tmp_path / "notes.txt")], manifest=None, boundary_types="none")
    with pytest.raises(InputError, match="no dump file matches"):
        open_source([str(tmp_path / "nothing.*")])
    with pytest.raises(InputError, match="no such dump file"):
        open_source([str(tmp_path / "absent.0")])


def test_unknown_boundary_is_refused_with_help(tmp_path):
    write(tmp_path / "dump.0", snapshot_text(0, particles(4)))
    src = open_source([str(tmp_path / "dump.0")], manifest=None, dt=1.0)
    with pytest.raises(InputError, match="no boundary types known: pass --boundary-types none"):
        _ = src.type_map
    src = open_source([str(tmp_path / "dump.0")], manifest=None, dt=1.0, boundary_types="none")
    assert src.type_map.species == {"1": (1,), "2": (2,)} and src.type_map.boundary == ()


@pytest.mark.parametrize("suffix", ["", ".gz"])
def test_time_item_before_timestep_as_lammps_writes_it(tmp_path, suffix):
    """``dump_modify time yes``: LAMMPS puts ITEM: TIME first; it belongs to its snapshot."""
    cols = [particles(8, seed=s) for s in range(3)]
    text = ""
    for k, c in enumerate(cols):
        snap = snapshot_text(50 * k, c)
        text += f"ITEM: TIME\n{0.25 * k + 1}\n" + snap
    path = write(tmp_path / f"dump.all{suffix}", text)
    src = open_source([str(path)], manifest=None, boundary_types="none")  # no dt needed
    assert [r.time for r in src.refs] == [1.0, 1.25, 1.5]
    for k, snap in enumerate(src):
        _same(snap, cols[k])
        assert snap.time == 0.25 * k + 1
