"""What a command prints on success: one summary line on stdout, the summary as one JSON
object with --json, nothing with -q (warnings and errors go to stderr)."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner
from test_cli_manners import CG, invoke, write_run

from granular_cg.cli.main import cli

#: the commands whose help promises --json and -q ("as every command's --json")
LEAVES = [("run-chute",), ("run-vibrated",), ("coarse-grain",), ("export",), ("steadiness",),
          ("analyze", "vibrated"), ("analyze", "arrest"), ("analyze", "walls"),
          ("fit-closure", "friction"), ("fit-closure", "segregation"),
          ("fit-closure", "segregation-map"), ("fit-closure", "segregation-velocity"),
          ("validate",)]


def _command(path: tuple[str, ...]):
    cmd = cli
    ctx = cli.make_context("granflow", [], resilient_parsing=True)
    for name in path:
        cmd = cmd.get_command(ctx, name)
    return cmd


@pytest.mark.parametrize("path", LEAVES, ids=" ".join)
def test_json_and_quiet_on_every_command(path):
    params = {o: p for p in _command(path).params for o in getattr(p, "opts", [])}
    assert "--json" in params and params["--json"].is_flag, path
    assert "-q" in params and "--quiet" in params, path
    assert "no summary line" in params["-q"].help, path


def _stdout(*args: str) -> tuple[int, str]:
    res = CliRunner().invoke(cli, list(args))
    return res.exit_code, res.stdout


def test_fit_closure_segregation_quiet_prints_nothing(tmp_path):
    from test_closures_segregation import synthetic_fields

    fields = tmp_path / "steady.nc"
    synthetic_fields().to_netcdf(fields)
    code, out = _stdout("fit-closure", "segregation", str(fields), "-o",
                        str(tmp_path / "a.json"), "-q")
    assert code == 0 and out == ""
    code, out = _stdout("fit-closure", "segregation", str(fields), "-o",
                        str(tmp_path / "b.json"), "--json")
    assert code == 0 and "B_contact" in json.loads(out)
    code, out = _stdout("fit-closure", "segregation", str(fields), "-o",
                        str(tmp_path / "c.json"))
    assert code == 0 and out.startswith("B_") and out.count("\n") == 1


def test_coarse_grain_prints_a_summary_line(tmp_path):
    write_run(tmp_path, 3)
    out = tmp_path / "f.nc"
    res = invoke("coarse-grain", str(tmp_path / "dump.*"), *[a for a in CG if a != "-q"],
                 "--n", "8", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert res.stdout.startswith(f"{out}: 1 frame from 3 snapshots (stattype Z")


def test_run_chute_dry_run_summary(tmp_path):
    """A dry run has no base yet: the summary says so (it printed 'base None'), on stdout."""
    code, out = _stdout("run-chute", "--out", str(tmp_path / "r"), "--dry-run", "--length",
                        "8", "--width", "5", "--height", "4", "--species", "1:1:0.5",
                        "--species", "1.4:1:0.5")
    assert code == 0 and "None" not in out and "base: built when the run starts" in out
    code, out = _stdout("run-chute", "--out", str(tmp_path / "s"), "--dry-run", "--json",
                        "--length", "8", "--width", "5", "--height", "4")
    assert code == 0 and json.loads(out)["status"] == "prepared"
