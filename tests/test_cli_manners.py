"""Shell-pipeline manners of every command: exit codes, stderr, no prompts, globs, @list, stdin.

Exit codes (docs/hpc.md): 0 success, 2 bad input (the message names the file and what was
expected), 1 internal or engine error. Errors go to stderr and nothing to stdout, so that
``--json`` output can be piped; no command ever waits for an answer on stdin.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from granular_cg.cli.main import COMMANDS, cli

GRANFLOW = [sys.executable, "-m", "granular_cg"]
ATOMS = "ITEM: ATOMS id type radius mass x y z vx vy vz\n"
ROWS = "1 1 0.5 1 1 1 1 1 0 0\n2 1 0.5 1 2 2 2 1 0 0\n3 2 0.5 1 3 2 3 0.5 0 0\n"


def snapshot(step: int) -> str:
    return (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n3\nITEM: BOX BOUNDS pp pp fm\n"
            f"0 4\n0 3\n0 5\n{ATOMS}{ROWS}")


def write_run(directory: Path, n: int, name: str = "dump") -> list[Path]:
    """``n`` three-particle snapshots, one per file, timesteps 0, 10, 20, ..."""
    directory.mkdir(parents=True, exist_ok=True)
    paths = []
    for k in range(n):
        p = directory / f"{name}.{10 * k:09d}"
        p.write_text(snapshot(10 * k))
        paths.append(p)
    return paths


CG = ["--dt", "0.001", "--boundary-types", "none", "--tmin", "0", "--tmax", "1e9", "-q"]


def invoke(*args: str, input: str | None = None):
    return CliRunner().invoke(cli, list(args), input=input)


def granflow(*args: str, stdin: str | None = None, env: dict | None = None,
             timeout: float = 300) -> subprocess.CompletedProcess:
    """The real console entry point in a subprocess; stdin closed unless given."""
    return subprocess.run([*GRANFLOW, *args], input=stdin, text=True, capture_output=True,
                          stdin=subprocess.DEVNULL if stdin is None else None,
                          env={**os.environ, **(env or {})}, timeout=timeout)


@pytest.fixture(scope="module")
def small(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("small")
    write_run(d, 4)
    res = invoke("coarse-grain", str(d / "dump.*"), *CG, "--n", "10", "-o", str(d / "f.nc"))
    assert res.exit_code == 0, res.output
    return d


# --------------------------------------------------------------------------------------------
# exit codes and where the messages go
# --------------------------------------------------------------------------------------------


@pytest.mark.parametrize("command", sorted(COMMANDS))
def test_help_of_every_command_exits_0(command):
    res = invoke(command, "--help")
    assert res.exit_code == 0, res.output
    assert "Usage:" in res.stdout


def bad_input_cases(d: Path) -> list[tuple[list[str], str]]:
    garbage = d / "garbage.txt"
    garbage.write_text("this is not a dump\n")
    bad_law = d / "bad_law.json"
    bad_law.write_text('{"law": "pouliquen-weinhart"}')
    return [
        (["coarse-grain", str(d / "missing.*"), *CG, "-o", str(d / "o.nc")], "missing.*"),
        (["coarse-grain", str(garbage), *CG, "-o", str(d / "o.nc")], "garbage.txt"),
        (["coarse-grain", f"@{d / 'nolist.txt'}", *CG, "-o", str(d / "o.nc")], "nolist.txt"),
        (["coarse-grain", str(d / "dump.*"), "--bogus-option", "-o", str(d / "o.nc")],
         "--bogus-option"),
        (["fit-closure", "friction", str(d / "missing.nc"), "-o", str(d / "l.json")],
         "missing.nc"),
        (["fit-closure", "segregation", str(garbage), "-o", str(d / "s.json")],
         "garbage.txt"),
        (["fit-closure", "segregation-map", str(d / "f.nc"), "-o", str(d / "m.nc")], "runs"),
        (["solve", "regimes", "--friction", str(bad_law), "-o", str(d / "r.nc")],
         "bad_law.json"),
        (["run-chute", "--out", str(d / "chute"), "--length", "-3", "-q"], "--length"),
        (["info", str(garbage)], "garbage.txt"),
    ]


def test_bad_input_exits_2_on_stderr_and_writes_nothing(small):
    for args, named in bad_input_cases(small):
        res = invoke(*args)
        assert res.exit_code == 2, (args, res.output, res.exception)
        assert named in res.stderr, (args, res.stderr)
        assert res.stdout == "", (args, res.stdout)
    leftovers = [p.name for p in small.iterdir()
                 if p.name.startswith(".") or p.name in ("o.nc", "l.json", "s.json", "m.nc",
                                                         "r.nc", "chute")]
    assert leftovers == []


def test_engine_failure_exits_1(tmp_path):
    """A DEM engine that fails is an engine error (exit 1), reported on stderr."""
    res = granflow("run-chute", "--engine", "liggghts", "--out", str(tmp_path / "run"),
                   "--length", "6", "--width", "4", "--height", "4", "--tc", "0.05",
                   "--t-end", "1", "-q", env={"GRANFLOW_LIGGGHTS": "/bin/false"})
    assert res.returncode == 1, res.stderr
    assert "liggghts failed" in res.stderr and "Traceback" not in res.stderr
    assert res.stdout == ""


def test_json_stdout_is_only_json(small, tmp_path):
    res = granflow("coarse-grain", str(small / "dump.*"), *CG, "--n", "10", "--json",
                   "-o", str(tmp_path / "f.nc"))
    assert res.returncode == 0, res.stderr
    summary = json.loads(res.stdout)
    assert summary["n_snapshots_used"] == 4 and summary["output"] == str(tmp_path / "f.nc")
    res = granflow("info", str(tmp_path / "f.nc"), "--json")
    assert json.loads(res.stdout)[0]["dims"]["z"] == 10


def test_json_counts_the_files_a_glob_expands_to(small, tmp_path):
    res = invoke("coarse-grain", str(small / "dump.*"), *CG, "--json", "-o",
                 str(tmp_path / "f.nc"))
    assert res.exit_code == 0, res.output
    assert json.loads(res.stdout)["n_inputs"] == 4


# --------------------------------------------------------------------------------------------
# no prompts, nothing half-written
# --------------------------------------------------------------------------------------------


def test_no_prompts_with_stdin_closed(small, tmp_path):
    out = tmp_path / "f.nc"
    out.write_text("old")
    res = granflow("coarse-grain", str(small / "dump.*"), *CG, "-o", str(out), timeout=120)
    assert res.returncode == 0, res.stderr  # overwrites, does not ask
    assert out.read_bytes()[:3] != b"old"
    res = granflow("coarse-grain", "-", *CG, "-o", str(tmp_path / "g.nc"), stdin="")
    assert res.returncode == 2 and "no input paths" in res.stderr
    run = tmp_path / "run"
    (run).mkdir()
    (run / "manifest.json").write_text("{}")
    res = granflow("run-chute", "--out", str(run), "-q", timeout=120)
    assert res.returncode == 2 and str(run) in res.stderr  # refuses, does not ask


def test_failure_in_a_late_snapshot_leaves_no_output(tmp_path):
    d = tmp_path / "run"
    paths = write_run(d, 6)
    paths[-1].write_text(snapshot(50).replace("3 2 0.5 1 3 2 3 0.5 0 0\n", "3 2 0.5 x\n"))
    out = tmp_path / "out" / "fields.nc"
    res = invoke("coarse-grain", str(d / "dump.*"), *CG, "-o", str(out))
    assert res.exit_code == 2
    assert paths[-1].name in res.stderr and "timestep 50" in res.stderr
    assert not out.exists()
    assert not out.parent.exists() or list(out.parent.iterdir()) == []


# --------------------------------------------------------------------------------------------
# more files than a command line holds; @list and stdin
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def many(tmp_path_factory) -> tuple[Path, list[Path]]:
    """More dump files than fit on one command line (their paths exceed ARG_MAX)."""
    limit = os.sysconf("SC_ARG_MAX")
    d = tmp_path_factory.mktemp("many") / ("a_long_directory_name_of_a_parameter_sweep_" * 3)
    per = len(str(d / "dump.000000000")) + 1
    paths = write_run(d, limit // per + 500)
    assert sum(len(str(p)) + 1 for p in paths) > limit
    return d, paths


def test_the_expanded_glob_would_not_fit_on_a_command_line(many):
    _, paths = many
    with pytest.raises(OSError) as err:
        subprocess.run(["true", *map(str, paths)], check=False)
    assert err.value.errno == 7  # E2BIG: argument list too long


def test_coarse_grain_expands_a_quoted_glob_of_many_files(many, tmp_path):
    d, paths = many
    res = granflow("coarse-grain", str(d / "dump.*"), *CG, "--n", "5", "--json",
                   "-o", str(tmp_path / "many.nc"))
    assert res.returncode == 0, res.stderr[-2000:]
    assert json.loads(res.stdout)["n_snapshots_used"] == len(paths)


def test_info_expands_a_quoted_glob_of_many_files(many):
    d, paths = many
    res = granflow("info", str(d / "dump.*"), "--combined", "--json")
    assert res.returncode == 0, res.stderr[-2000:]
    (desc,) = json.loads(res.stdout)
    assert desc["n_files"] == desc["n_snapshots"] == len(paths)
    assert desc["timestep_last"] == 10 * (len(paths) - 1)


def test_list_file_and_stdin_equal_the_glob(small, tmp_path):
    import xarray as xr

    files = sorted(str(p) for p in small.glob("dump.*"))
    lst = tmp_path / "list.txt"
    lst.write_text("# the run\n" + "\n".join(files) + "\n")
    outs = {}
    for how, args, stdin in (("glob", [str(small / "dump.*")], None),
                             ("list", [f"@{lst}"], None),
                             ("stdin", ["-"], "\n".join(files) + "\n")):
        out = tmp_path / f"{how}.nc"
        res = invoke("coarse-grain", *args, *CG, "--n", "10", "-o", str(out), input=stdin)
        assert res.exit_code == 0, (how, res.output)
        outs[how] = xr.load_dataset(out)
    for how in ("list", "stdin"):
        xr.testing.assert_equal(outs["glob"].drop_attrs(), outs[how].drop_attrs())


def test_json_means_the_same_on_every_command():
    """Wherever --json exists it is a flag that prints to stdout, never a file argument."""
    import importlib

    import click

    def walk(cmd):
        yield cmd
        if isinstance(cmd, click.Group):
            for sub in cmd.commands.values():
                yield from walk(sub)

    seen = 0
    for target in COMMANDS.values():
        module, attr = target.split(":")
        for cmd in walk(getattr(importlib.import_module(module), attr)):
            for p in cmd.params:
                if "--json" in getattr(p, "opts", []):
                    assert p.is_flag, f"{cmd.name}: --json takes a value"
                    seen += 1
    assert seen >= 4


def test_every_command_takes_quiet():
    """-q/--quiet on every leaf command (workflows pass it everywhere)."""
    import importlib

    import click

    def leaves(cmd):
        if isinstance(cmd, click.Group):
            for sub in cmd.commands.values():
                yield from leaves(sub)
        else:
            yield cmd

    for target in COMMANDS.values():
        module, attr = target.split(":")
        for cmd in leaves(getattr(importlib.import_module(module), attr)):
            flags = {o for p in cmd.params for o in getattr(p, "opts", [])}
            assert "-q" in flags or "--quiet" in flags, cmd.name


def test_commands_reading_dumps_share_one_type_and_time_option_set():
    """--species-types, --boundary-types and --dt: one definition, the same help on every
    command that reads particle dumps."""
    import importlib

    def params(target, *sub):
        module, attr = target.split(":")
        cmd = getattr(importlib.import_module(module), attr)
        for name in sub:
            cmd = cmd.commands[name]
        return {p.name: p for p in cmd.params}

    sets = [params(COMMANDS["coarse-grain"]), params(COMMANDS["export"]),
            params(COMMANDS["steadiness"]), params(COMMANDS["fit-closure"], "segregation")]
    for name in ("species_types", "boundary_types", "dt"):
        helps = {s[name].help for s in sets}
        assert len(helps) == 1, (name, helps)
