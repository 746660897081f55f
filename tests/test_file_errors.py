"""System errors on a named file (a directory, a dangling link or a loop of links matching a
glob, an unreadable file, a read-only folder) exit 2 naming the file, never a traceback."""

from __future__ import annotations

import errno
import os
from pathlib import Path

import click
import pytest
from click.testing import CliRunner
from test_cli_manners import CG, invoke, write_run

from granular_cg.cli.main import Command


@pytest.mark.parametrize("kind", ["dangling", "loop", "directory"])
def test_a_glob_that_matches_what_is_not_a_readable_file_exits_2(tmp_path, kind):
    run = write_run(tmp_path / "run", 3)[0].parent
    odd = run / "dump.999999999"
    if kind == "dangling":
        odd.symlink_to(run / "nowhere")
    elif kind == "loop":
        odd.symlink_to(odd)
    else:
        odd.mkdir()
    res = invoke("coarse-grain", str(run / "dump.*"), *CG, "-o", str(tmp_path / "o.nc"))
    assert res.exit_code == 2, res.output
    assert str(odd) in res.output and "Traceback" not in res.output
    assert not (tmp_path / "o.nc").exists()


@pytest.mark.parametrize("error, words", [
    (PermissionError(errno.EACCES, "Permission denied", "runs/f.nc"),
     "runs/f.nc: cannot be read or written (Permission denied)"),
    (IsADirectoryError(errno.EISDIR, "Is a directory", "runs/dump.1"),
     "runs/dump.1: cannot be read or written (Is a directory)"),
])
def test_a_system_error_on_a_named_file_exits_2_naming_it(error, words):
    """As root no permission is refused, so the error is raised as the reader would."""
    @click.command(cls=Command)
    def fails() -> None:
        raise error

    res = CliRunner().invoke(fails, [])
    assert res.exit_code == 2 and words in res.output


def test_an_error_that_names_no_file_stays_an_internal_error():
    @click.command(cls=Command)
    def fails() -> None:
        raise OSError(errno.EIO, "Input/output error")

    res = CliRunner().invoke(fails, [])
    assert res.exit_code == 1 and isinstance(res.exception, OSError)


def test_a_read_only_folder_for_run_chute_exits_2(tmp_path, monkeypatch):
    """mkdir refused as in a read-only folder (root may write anywhere)."""
    def refuse(self: Path, *args: object, **kwargs: object) -> None:
        raise PermissionError(errno.EACCES, "Permission denied", os.fspath(self))

    monkeypatch.setattr(Path, "mkdir", refuse)
    res = invoke("run-chute", "--out", str(tmp_path / "ro" / "run"), "--dry-run", "-q")
    assert res.exit_code == 2 and "Permission denied" in res.output
    assert str(tmp_path / "ro") in res.output
