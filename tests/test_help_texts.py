"""What ``--help`` tells a newcomer: whole one-line summaries in the command lists, and help
on every option."""

from __future__ import annotations

import importlib
import re

import click
from test_cli_manners import invoke

from granular_cg.cli.main import COMMANDS

#: a summary cut by click's default (the first sentence up to 45 characters) ends like this
CUT = re.compile(r"(\.\.\.|\b(Ch|Fig|Eq|Sec|App|e\.g|i\.e)\.)$")


def _commands() -> list[tuple[str, click.Command]]:
    out = []

    def walk(name: str, cmd: click.Command) -> None:
        out.append((name, cmd))
        for sub, child in getattr(cmd, "commands", {}).items():
            walk(f"{name} {sub}", child)

    for name, target in COMMANDS.items():
        module, attr = target.split(":")
        walk(name, getattr(importlib.import_module(module), attr))
    return out


def test_every_summary_is_whole():
    """The lists of ``granflow --help`` and of every group show each command's summary
    whole: not cut at an abbreviation ("(Ch.", "Fig.", "Eq.") nor by an ellipsis."""
    for name, cmd in _commands():
        text = cmd.get_short_help_str(limit=45)
        assert not CUT.search(text), (name, text)
        assert text.endswith((".", ")", "?")), (name, text)
    listing = invoke("--help").output + invoke("solve", "--help").output
    assert "(Ch.\n" not in listing and "(thesis Fig.\n" not in listing
    assert "(thesis Eq.\n" not in listing


def test_every_option_of_coarse_grain_and_run_chute_has_help():
    """--nx/--ny/--nz had none; run-chute's example claimed 'a few minutes' for a run of
    seconds."""
    for name, cmd in _commands():
        if name in ("coarse-grain", "run-chute", "run-vibrated", "steadiness"):
            bare = [p.opts for p in cmd.params if isinstance(p, click.Option) and not p.help]
            assert not bare, (name, bare)
    assert "a few minutes" not in invoke("run-chute", "--help").output
