"""What every command prints on success: one summary line on stdout; with ``--json`` that
summary as one JSON object instead; with ``-q`` nothing (warnings and errors go to stderr
in every case). One definition of both flags, so their help reads the same everywhere."""

from __future__ import annotations

import json
from typing import Any

import click

JSON_HELP = "Print the summary as one JSON object to stdout (as every command's --json)."
QUIET_HELP = "No progress bar and no summary line (warnings and errors still go to stderr)."

#: ``--json``: the summary as JSON on stdout (a flag, never a file argument)
json_flag = click.option("--json", "as_json", is_flag=True, help=JSON_HELP)

#: ``-q/--quiet``: no progress bar and no summary line
quiet_flag = click.option("-q", "--quiet", is_flag=True, help=QUIET_HELP)


def json_option() -> click.Option:
    """``--json`` as a parameter object, for a command class that adds it to every command
    of a group."""
    return click.Option(["--json", "as_json"], is_flag=True, help=JSON_HELP)


def emit(summary: dict[str, Any], line: str, *, as_json: bool, quiet: bool) -> None:
    """The summary of a successful command: JSON with --json (even with -q: it was asked
    for), else ``line`` unless -q."""
    if as_json:
        from granular_cg.io.output import jsonable

        click.echo(json.dumps(jsonable(summary)))
    elif not quiet:
        click.echo(line)
