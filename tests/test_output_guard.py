"""The output guard every command calls: no output onto anything the command reads (dumps,
contacts, the manifest and logs beside them, run directories), only regular files or new
paths replaced, ``-o /dev/null`` discards, other non-regular targets refused, and a failed
write leaves no folder it made."""

from __future__ import annotations

import json
import os
import stat
import tempfile
from pathlib import Path

import pytest
from test_cli_manners import CG, invoke, write_run
from test_steadiness import LOG

from granular_cg.errors import InputError
from granular_cg.io import atomic, output

TYPES = ["--boundary-types", "none", "--dt", "0.001"]


@pytest.fixture(scope="module")
def fields(tmp_path_factory) -> Path:
    """A fields file of a three-snapshot run (outside the runs the tests guard)."""
    root = tmp_path_factory.mktemp("fields")
    write_run(root / "run", 3)
    res = invoke("coarse-grain", str(root / "run" / "dump.*"), *CG, "--n", "10",
                 "-o", str(root / "f.nc"))
    assert res.exit_code == 0, res.output
    return root / "f.nc"


@pytest.fixture
def run(tmp_path) -> Path:
    """A run directory as run-chute leaves it: dumps, manifest.json, log.lammps, in.chute."""
    d = tmp_path / "run"
    write_run(d, 3)
    (d / "manifest.json").write_text(json.dumps({
        "species": [{"label": "1", "types": [1]}, {"label": "2", "types": [2]}],
        "boundary": {"types": []}, "dt": 0.001, "gravity": [0.5, 0.0, -0.866]}))
    (d / "log.lammps").write_text(LOG)
    (d / "in.chute").write_text("dimension 3\n")
    return d


def _contents(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


# each: the command's arguments (RUN: the run directory, FIELDS: a fields file, TYPES: the
# type map and time step) and the file of the run its -o names
ONTO_INPUTS = [
    (["steadiness", "RUN", "TYPES"], "log.lammps"),
    (["steadiness", "RUN", "TYPES"], "dump.000000010"),
    (["steadiness", "RUN", "--dumps", "none"], "manifest.json"),
    (["analyze", "vibrated", "FIELDS", "--dumps", "RUN/dump.*"], "dump.000000010"),
    (["analyze", "vibrated", "FIELDS", "--dumps", "RUN/dump.*"], "log.lammps"),
    (["fit-closure", "segregation", "FIELDS", "--dumps", "RUN/dump.*"], "manifest.json"),
    (["analyze", "walls", "RUN"], "manifest.json"),
    (["analyze", "walls", "RUN", "--profile", "FIELDS"], "dump.000000010"),
    (["analyze", "arrest", "RUN"], "dump.000000010"),
    (["coarse-grain", "RUN/dump.*", "TYPES"], "manifest.json"),
    (["coarse-grain", "RUN/dump.*", "TYPES"], "log.lammps"),
    (["coarse-grain", "RUN/dump.*", "TYPES"], "in.chute"),
    (["fit-closure", "segregation-map", "RUN"], "manifest.json"),
]


def _args(args: list[str], run: Path, fields: Path) -> list[str]:
    out: list[str] = []
    for a in args:
        out.extend(TYPES if a == "TYPES" else
                   [a.replace("RUN", str(run)).replace("FIELDS", str(fields))])
    return out


@pytest.mark.parametrize("args, name", ONTO_INPUTS,
                         ids=[f"{a[0]}-{a[1]}-{n}" for a, n in ONTO_INPUTS])
def test_no_command_writes_onto_what_it_reads(run, fields, args, name):
    before = _contents(run)
    res = invoke(*_args(args, run, fields), "-q", "-o", str(run / name))
    assert res.exit_code == 2, res.output
    assert f"{run / name}: is also an input" in res.output
    assert _contents(run) == before


def test_a_run_directory_still_takes_new_outputs(run):
    res = invoke("steadiness", str(run), *TYPES, "-q", "-o", str(run / "steadiness.nc"))
    assert res.exit_code == 0, res.output
    res = invoke("steadiness", str(run), *TYPES, "-q", "-o", str(run / "steadiness.nc"))
    assert res.exit_code == 0, res.output  # its own earlier output is not an input


def test_the_files_read_beside_dumps_and_in_run_directories(run, tmp_path):
    (tmp_path / "manifest.json").write_text("{}")
    got = output.read_files([tmp_path / "f.nc"], [run / "dump.*"])
    names = sorted(Path(p).name for p in got)
    assert names == ["dump.000000000", "dump.000000010", "dump.000000020", "f.nc",
                     "in.chute", "log.lammps", "manifest.json"]  # not the one beside f.nc
    assert sorted(Path(p).name for p in output.read_files([], [run])) == [
        "in.chute", "log.lammps", "manifest.json"]


def _discard_folders() -> list[str]:
    return [n for n in os.listdir(tempfile.gettempdir())
            if n.startswith(f"granflow-discard.{os.getpid()}.")]


def _null(tmp_path: Path, how: str) -> str:
    """A null device to write to that is not /dev/null itself (a guard that failed would
    replace it with a regular file, as root): a link to it, or (root) a node of its own."""
    null = str(tmp_path / "null")
    if how == "link":
        os.symlink(os.devnull, null)
    elif os.geteuid() == 0:
        os.mknod(null, stat.S_IFCHR | 0o666, os.stat(os.devnull).st_rdev)
    else:
        pytest.skip("mknod needs root")
    return null


@pytest.mark.parametrize("how", ["link", "node"])
def test_the_null_device_discards_the_output_and_stays_what_it_was(run, tmp_path, how):
    null = _null(tmp_path, how)
    mode = os.lstat(null).st_mode
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", null)
    assert res.exit_code == 0, res.output
    res = invoke("steadiness", str(run), *TYPES, "-q", "-o", null)
    assert res.exit_code == 0, res.output
    res = invoke("solve", "segregation", "--nx", "10", "--nz", "10", "-q", "-o", null)
    assert res.exit_code == 0, res.output
    assert os.lstat(null).st_mode == mode and sorted(os.listdir(tmp_path)) == ["null", "run"]
    assert not _discard_folders()


def test_the_null_device_is_refused_where_the_command_reads_its_output_back(run, tmp_path):
    null = _null(tmp_path, "link")
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", null,
                 "--plot", str(tmp_path / "f.png"))
    assert res.exit_code == 2 and f"{null}: the command reads this output back" in res.output
    assert os.path.islink(null)


def _fifo(tmp_path: Path) -> Path:
    os.mkfifo(tmp_path / "fifo")
    return tmp_path / "fifo"


def _zero_link(tmp_path: Path) -> Path:
    os.symlink("/dev/zero", tmp_path / "zero")
    return tmp_path / "zero"


def _device(tmp_path: Path) -> Path:
    if os.geteuid() != 0:
        pytest.skip("mknod needs root")
    os.mknod(tmp_path / "node", stat.S_IFCHR | 0o644, os.makedev(1, 5))  # a /dev/zero node
    return tmp_path / "node"


@pytest.mark.parametrize("make, what", [(_fifo, "is a FIFO"), (_zero_link, "a link to"),
                                        (_device, "is a character device")])
def test_a_target_that_is_not_a_regular_file_is_refused(run, tmp_path, make, what):
    target = make(tmp_path)
    kind = os.lstat(target).st_mode
    for args in (["coarse-grain", str(run / "dump.*"), *CG],
                 ["steadiness", str(run), *TYPES, "-q"],
                 ["solve", "segregation", "--nx", "10", "--nz", "10", "-q"]):
        res = invoke(*args, "-o", str(target))
        assert res.exit_code == 2, res.output
        assert f"{target}: " in res.output and what in res.output
        assert "not a regular file" in res.output
    assert os.lstat(target).st_mode == kind  # not replaced


def test_the_writers_themselves_refuse_a_non_regular_target(tmp_path):
    with pytest.raises(InputError, match="FIFO"):
        output.write_json({"a": 1}, _fifo(tmp_path))
    with pytest.raises(InputError, match="empty output path"):
        output.write_json({"a": 1}, "")
    null = _null(tmp_path, "link")
    output.write_json({"a": 1}, null)  # discarded
    assert os.path.islink(null)
    assert not _discard_folders()


def test_an_empty_or_too_long_output_name_is_refused_before_work(run, tmp_path):
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", "")
    assert res.exit_code == 2 and "an empty output path" in res.output
    long = str(tmp_path / ("x" * 300 + ".nc"))
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", long)
    assert res.exit_code == 2 and "too long" in res.output


def test_a_failed_write_removes_the_folders_it_made(tmp_path):
    kept = tmp_path / "kept"
    kept.mkdir()
    with pytest.raises(RuntimeError), atomic.atomic_path(kept / "a" / "b" / "o.nc") as tmp:
        tmp.write_text("half")
        raise RuntimeError("failed")
    assert kept.is_dir() and list(kept.iterdir()) == []


def test_a_failed_coarse_grain_leaves_no_new_output_folder(run, tmp_path):
    dump = run / "dump.000000010"
    dump.write_text(dump.read_text().replace("2 1 0.5 1 2 2 2 1 0 0", "2 1 0.5 1 2 2 nan 1 0 0"))
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", str(tmp_path / "new" / "o.nc"))
    assert res.exit_code == 2 and "non-finite" in res.output
    assert not (tmp_path / "new").exists()


def _hold_lock(folder: Path) -> int:
    """Lock a run directory as a running run-chute does (another open file description, so
    it conflicts within this process too)."""
    import fcntl

    fd = os.open(folder, os.O_RDONLY)
    fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    return fd


CHUTE = ["--length", "8", "--width", "5", "--height", "4", "--tc", "0.05", "--t-end", "1",
         "--dry-run", "-q"]


def test_a_second_run_chute_on_a_locked_run_exits_2(tmp_path):
    out = tmp_path / "run"
    out.mkdir()
    fd = _hold_lock(out)
    try:
        res = invoke("run-chute", "--out", str(out), *CHUTE)
        assert res.exit_code == 2 and "another granflow process" in res.output
        assert list(out.iterdir()) == []
    finally:
        os.close(fd)
    res = invoke("run-chute", "--out", str(out), *CHUTE)
    assert res.exit_code == 0, res.output
    fd = _hold_lock(out)
    try:
        res = invoke("run-chute", "--out", str(out), "--resume", "--t-end", "2", "-q")
        assert res.exit_code == 2 and "another granflow process" in res.output
    finally:
        os.close(fd)
    res = invoke("run-chute", "--out", str(out), *CHUTE)  # the lock is gone with its run
    assert res.exit_code == 2 and "already holds a chute run" in res.output


def test_a_run_chute_refused_before_any_file_leaves_no_directory(tmp_path):
    from granular_cg.dem.chute import run_chute
    from granular_cg.dem.params import ChuteParams
    from granular_cg.errors import GranflowError

    with pytest.raises(GranflowError, match="at least 3 mean diameters"):
        run_chute(ChuteParams(length=2, width=5, height=4, tc=0.05), tmp_path / "a" / "run",
                  dry_run=True)
    assert list(tmp_path.iterdir()) == []


def test_an_output_folder_where_no_file_can_be_made_is_refused_before_work(run):
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", "/proc/granflow-x.nc")
    assert res.exit_code == 2 and "no file can be made in /proc" in res.output


def _full_disk_for_figures(monkeypatch) -> None:
    import errno

    import matplotlib.figure

    def full(*args: object, **kwargs: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", full)


@pytest.mark.parametrize("before", [None, b"the previous result"])
def test_a_command_that_fails_after_one_output_leaves_none(tmp_path, monkeypatch, before):
    """The NetCDF is written, then the figure fails (a full disk): the NetCDF goes too, or
    the file it replaced comes back as it was."""
    out = tmp_path / "seg.nc"
    if before is not None:
        out.write_bytes(before)
    _full_disk_for_figures(monkeypatch)
    res = invoke("solve", "segregation", "--nx", "10", "--nz", "10", "-q", "-o", str(out),
                 "--plot", str(tmp_path / "seg.png"))
    assert res.exit_code == 1 and "seg.png: could not be written" in res.output  # the system's
    assert sorted(os.listdir(tmp_path)) == ([] if before is None else ["seg.nc"])
    assert before is None or out.read_bytes() == before


def test_a_command_that_succeeds_keeps_no_old_versions(tmp_path):
    out = tmp_path / "seg.nc"
    out.write_bytes(b"the previous result")
    res = invoke("solve", "segregation", "--nx", "10", "--nz", "10", "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert os.listdir(tmp_path) == ["seg.nc"] and out.read_bytes().startswith(b"\x89HDF")


def test_a_failed_run_keeps_its_manifest_saying_so(tmp_path, monkeypatch):
    from granular_cg.dem import chute

    def failed(*args: object, **kwargs: object) -> None:
        raise chute.EngineError("lmp: ERROR: something")

    monkeypatch.setattr(chute, "run_engine", failed)
    res = invoke("run-chute", "--out", str(tmp_path / "run"), *CHUTE[:-2], "-q")
    assert res.exit_code == 1
    manifest = json.loads((tmp_path / "run" / "manifest.json").read_text())
    assert manifest["status"] == "failed"


def test_an_engine_failure_on_a_full_disk_reports_the_engines_error(tmp_path, monkeypatch):
    """The engine stops on a full disk and the manifest cannot be marked failed: the
    engine's own message is the one reported (exit 1), the manifest's beside it."""
    from granular_cg.dem import chute
    from granular_cg.errors import InputError

    def failed(*args: object, **kwargs: object) -> None:
        raise chute.EngineError("lammps failed: ERROR: Cannot open dump file")

    writes = []

    def full_after_running(out: Path, manifest: dict) -> None:
        writes.append(manifest["status"])
        if manifest["status"] == "failed":
            raise InputError("could not be written (No space left on device)",
                             path=str(out / "manifest.json"))

    monkeypatch.setattr(chute, "run_engine", failed)
    monkeypatch.setattr(chute, "write_manifest", full_after_running)
    res = invoke("run-chute", "--out", str(tmp_path / "run"), *CHUTE[:-2], "-q")
    assert res.exit_code == 1 and writes[-1] == "failed"
    assert "ERROR: Cannot open dump file" in res.output
    assert "the manifest could not be marked failed either" in res.output
