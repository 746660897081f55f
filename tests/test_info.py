"""``granflow info``: what dumps, contact dumps, manifests, JSON and NetCDF files hold."""

from __future__ import annotations

import gzip
import json

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from granular_cg.cli.main import cli

BOX = "0 6\n0 4\n-2 10\n"


def dump_text(step: int, types: list[int], time: float | None = None,
              columns: str = "id type radius mass x y z vx vy vz") -> str:
    """One snapshot with the given atom types (ids 1..N)."""
    rng = np.random.default_rng(step)
    head = f"ITEM: TIMESTEP\n{step}\n"
    if time is not None:
        head += f"ITEM: TIME\n{time!r}\n"
    head += (f"ITEM: NUMBER OF ATOMS\n{len(types)}\nITEM: BOX BOUNDS pp pp fm\n{BOX}"
             f"ITEM: ATOMS {columns}\n")
    rows = [f"{i + 1} {t} 0.5 1 " + " ".join(f"{v:.6f}" for v in rng.random(6))
            for i, t in enumerate(types)]
    return head + "\n".join(rows) + "\n"


def contact_text(step: int, n: int) -> str:
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{n}\nITEM: BOX BOUNDS pp pp fm\n"
            f"{BOX}ITEM: ENTRIES id1 id2 fx fy fz\n")
    return head + "".join(f"{k + 1} {k + 2} 1 0 -1\n" for k in range(n))


def manifest(dt: float = 0.01) -> dict:
    return {"granflow_version": "0.1.0", "engine": {"name": "lammps"}, "dt": dt,
            "parameters": {"theta": 24.0, "length": 6.0}, "theta_deg": 24.0,
            "gravity": [0.4067, 0.0, -0.9135],
            "box": {"lo": [0, 0, -2], "hi": [6, 4, 10], "periodic": [True, True, False]},
            "species": [{"label": "1", "types": [1], "diameter": 1.0, "density": 1.9},
                        {"label": "2", "types": [2], "diameter": 1.4, "density": 1.9}],
            "boundary": {"types": [3], "count": 2},
            "dumps": {"particles": "dump.*", "contacts": "contacts.*", "every_steps": 100}}


def run(*args: str, input: str | None = None):
    return CliRunner().invoke(cli, ["info", *args], input=input)


def info_json(*args: str) -> list[dict]:
    res = run(*args, "--json")
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


@pytest.fixture
def rundir(tmp_path):
    """dump.0 .. dump.300 (types 1 x3, 2 x2, 3 x2), contacts with 4 + step/100 entries."""
    types = [1, 2, 1, 3, 2, 1, 3]
    for step in (0, 100, 200, 300):
        (tmp_path / f"dump.{step}").write_text(dump_text(step, types))
        (tmp_path / f"contacts.{step}").write_text(contact_text(step, 4 + step // 100))
    (tmp_path / "manifest.json").write_text(json.dumps(manifest()))
    return tmp_path


def test_dump_counts_types_and_times_from_manifest_dt(rundir):
    (d,) = info_json(str(rundir / "dump.200"))
    assert d["kind"] == "dump" and d["n_snapshots"] == 1
    assert d["timestep_first"] == d["timestep_last"] == 200
    assert d["time_first"] == pytest.approx(2.0)  # 200 x dt, no ITEM: TIME
    assert "dt = 0.01" in d["time_source"]
    assert d["particles"] == {"min": 7, "max": 7, "total": 7}
    assert d["types_first_snapshot"] == {"1": {"count": 3, "role": "species 1"},
                                         "2": {"count": 2, "role": "species 2"},
                                         "3": {"count": 2, "role": "boundary"}}
    assert d["columns"] == "id type radius mass x y z vx vy vz".split()
    assert d["box"] == {"lo": [0, 0, -2], "hi": [6, 4, 10], "periodic": [True, True, False]}


def test_multi_snapshot_file_with_item_time_and_gzip(tmp_path):
    text = "".join(dump_text(s, [1] * (5 + k), time=0.5 * k)
                   for k, s in enumerate((0, 50, 100)))
    path = tmp_path / "run.dump.gz"
    path.write_bytes(gzip.compress(text.encode()))
    (d,) = info_json(str(path))
    assert d["n_snapshots"] == 3 and d["timestep_interval"] == 50
    assert (d["time_first"], d["time_last"]) == (0.0, 1.0)
    assert d["time_source"] == "ITEM: TIME"
    assert d["particles"] == {"min": 5, "max": 7, "total": 18}
    assert d["types_first_snapshot"]["1"]["role"] == "unknown"  # no manifest beside it


def test_combined_glob_describes_a_run(rundir):
    dumps, contacts = info_json(str(rundir / "dump.*"), str(rundir / "contacts.*"),
                                "--combined")
    assert dumps["n_files"] == 4 and dumps["n_snapshots"] == 4
    assert (dumps["timestep_first"], dumps["timestep_last"]) == (0, 300)
    assert dumps["timestep_interval"] == 100
    assert (dumps["time_first"], dumps["time_last"]) == pytest.approx((0.0, 3.0))
    assert contacts["kind"] == "contacts" and contacts["n_snapshots"] == 4
    assert contacts["contacts"] == {"min": 4, "max": 7, "total": 4 + 5 + 6 + 7}
    assert contacts["layout"].startswith("canonical")


def test_file_by_file_without_combined(rundir):
    out = info_json(str(rundir / "dump.*"))
    assert [d["timestep_first"] for d in out] == [0, 100, 200, 300]  # natural order


def test_manifest_and_result_json(rundir, tmp_path):
    law = tmp_path / "friction.json"
    law.write_text(json.dumps({"law": "pouliquen-weinhart", "delta1": 17.5, "beta": 0.14,
                               "uncertainty": {"delta1": 0.1}, "points": [1, 2, 3]}))
    m, j = info_json(str(rundir / "manifest.json"), str(law))
    assert m["kind"] == "manifest" and m["theta_deg"] == 24.0
    assert [s["label"] for s in m["species"]] == ["1", "2"]
    assert m["boundary"]["types"] == [3]
    assert j["kind"] == "json"
    assert j["entries"]["delta1"] == 17.5
    assert j["entries"]["points"] == "list of 3"
    assert j["entries"]["uncertainty"] == "object with 1 entries"


def test_netcdf_dims_variables_attrs(tmp_path):
    ds = xr.Dataset(
        {"density": (("time", "z"), np.ones((2, 5)), {"units": "m d^-3",
                                                     "long_name": "mass density"})},
        coords={"time": [1.0, 2.0], "z": np.linspace(0, 4, 5)},
        attrs={"kernel": "lucy", "w": 0.5})
    ds.to_netcdf(tmp_path / "f.nc")
    (d,) = info_json(str(tmp_path / "f.nc"))
    assert d["kind"] == "netcdf" and d["dims"] == {"time": 2, "z": 5}
    assert d["variables"]["density"] == {"dims": ["time", "z"], "dtype": "float64",
                                         "units": "m d^-3", "long_name": "mass density"}
    assert d["coords"]["z"]["range"] == [0.0, 4.0]
    assert d["attrs"] == {"kernel": "lucy", "w": 0.5}
    text = run(str(tmp_path / "f.nc"))
    assert text.exit_code == 0
    assert "density(time, z) [m d^-3]: mass density" in text.stdout


def test_paths_from_list_file_and_stdin(rundir, tmp_path):
    lst = tmp_path / "list.txt"
    lst.write_text(f"# dumps\n{rundir / 'dump.0'}\n{rundir / 'dump.100'}\n")
    assert len(info_json(f"@{lst}")) == 2
    res = run("-", "--json", input=f"{rundir / 'dump.300'}\n")
    assert res.exit_code == 0
    assert json.loads(res.stdout)[0]["timestep_first"] == 300


@pytest.mark.parametrize("content, expect", [
    ("hello world\n", "not a file granflow reads"),
    ("ITEM: TIMESTEP\nabc\n", "expected an integer timestep"),
    ("ITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp fm\n0 1\n",
     "truncated header"),
    ("{not json", "not valid JSON"),
])
def test_bad_files_exit_2_with_the_file_named(tmp_path, content, expect):
    bad = tmp_path / "bad.file"
    bad.write_text(content)
    res = run(str(bad))
    assert res.exit_code == 2
    assert str(bad) in res.stderr and expect in res.stderr
    assert res.stdout == ""


def test_missing_file_and_empty_glob_exit_2(tmp_path):
    res = run(str(tmp_path / "nope.nc"))
    assert res.exit_code == 2 and "no such file" in res.stderr
    res = run(str(tmp_path / "dump.*"))
    assert res.exit_code == 2 and "no file matches" in res.stderr
