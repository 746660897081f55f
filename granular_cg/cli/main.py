"""The ``granflow`` command group.

Subcommands live in their own modules and are imported only when used, so that
``granflow --help`` is fast and a command's heavy imports do not slow the others.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
import signal
import threading
import warnings
from collections.abc import Callable
from typing import Any

import click

from granular_cg import __version__
from granular_cg.errors import GranflowError, InputError


class _Exit(click.ClickException):
    """A granflow error as click reports it: 'Error: message' on stderr, its exit code."""

    def __init__(self, error: GranflowError) -> None:
        super().__init__(str(error))
        self.exit_code = error.exit_code


def file_error(exc: OSError) -> InputError | None:
    """A system error on a named file (unreadable, a directory, a dangling link or a loop of
    links, a read-only folder) as the bad input it is, naming the file; None for an error
    that names no file (an internal one: left as it is)."""
    if exc.filename is None:
        return None
    path = os.fsdecode(exc.filename)
    what = exc.strerror or type(exc).__name__
    if os.path.islink(path) and not os.path.exists(path):
        what += ": a symbolic link to nothing, or a loop of links"
    return InputError(f"cannot be read or written ({what})", path=path)


def _exited_cleanly(exc: BaseException) -> bool:
    """Whether ``exc`` ends a command successfully (an exit with status 0)."""
    if isinstance(exc, click.exceptions.Exit):
        return exc.exit_code == 0
    return isinstance(exc, SystemExit) and exc.code in (0, None)


def _invoke(invoke: Callable[[click.Context], Any], ctx: click.Context) -> Any:
    """Run ``invoke`` with all-or-nothing outputs (a failed command leaves none of them, and
    the files they would replace as they were); granflow errors become their exit codes,
    file errors exit 2."""
    from granular_cg.io.atomic import all_or_nothing

    try:
        with all_or_nothing(_exited_cleanly):
            return invoke(ctx)
    except GranflowError as exc:
        raise _Exit(exc) from exc
    except OSError as exc:
        error = file_error(exc)
        if error is None:
            raise
        raise _Exit(error) from exc


class Command(click.Command):
    """A command whose granflow errors become their exit codes (2 bad input, 1 engine), and
    system errors on a named file exit 2 naming it (:func:`file_error`)."""

    def invoke(self, ctx: click.Context):
        return _invoke(super().invoke, ctx)


class Group(click.Group):
    """A group of :class:`Command` (and of groups like itself)."""

    command_class = Command

    def invoke(self, ctx: click.Context):
        return _invoke(super().invoke, ctx)


Group.group_class = Group

#: command name -> "module:attribute" of its click command
COMMANDS: dict[str, str] = {
    "run-chute": "granular_cg.cli.run_chute:run_chute",
    "run-vibrated": "granular_cg.cli.run_vibrated:run_vibrated",
    "coarse-grain": "granular_cg.cli.coarse_grain:coarse_grain",
    "fit-closure": "granular_cg.cli.fit_closure:fit_closure",
    "solve": "granular_cg.cli.solve:solve",
    "info": "granular_cg.cli.info:info",
    "analyze": "granular_cg.cli.analyze:analyze",
    "export": "granular_cg.cli.export:export",
    "steadiness": "granular_cg.cli.steadiness:steadiness",
    "validate": "granular_cg.cli.validate:validate",
}


def _warning_line(message: Warning | str, category: type[Warning], *_: object,
                  **__: object) -> str:
    """A warning as a user reads it: 'granflow: warning: ...', without the path and line of
    the library code that raised it."""
    return f"granflow: warning: {message}\n"


def _terminate(signum: int, _frame: object) -> None:
    """SIGTERM (a scheduler's time limit) stops granflow as Ctrl-C does: outputs being
    written are removed, engines are stopped; exit status 128 + signal."""
    raise SystemExit(128 + signum)


class LazyGroup(Group):
    """A click group whose subcommands are imported on first use."""

    def invoke(self, ctx: click.Context):
        if threading.current_thread() is threading.main_thread():
            signal.signal(signal.SIGTERM, _terminate)
        warnings.formatwarning = _warning_line
        try:
            return super().invoke(ctx)
        except KeyboardInterrupt:
            click.echo("granflow: interrupted", err=True)
            raise SystemExit(128 + signal.SIGINT) from None

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(name for name in COMMANDS if self._available(name))

    def get_command(self, ctx: click.Context, name: str) -> click.Command | None:
        target = COMMANDS.get(name)
        if target is None:
            return None
        module, attr = target.split(":")
        if importlib.util.find_spec(module) is None:
            return None  # click then reports "No such command" (exit 2)
        return getattr(importlib.import_module(module), attr)

    @staticmethod
    def _available(name: str) -> bool:
        module = COMMANDS[name].split(":")[0]
        return importlib.util.find_spec(module) is not None


@click.group(cls=LazyGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="granflow")
def cli() -> None:
    """granflow: inclined-chute DEM, coarse-graining, closure fits and continuum solvers.

    \b
    Exit codes: 0 success, 2 bad input (the message names the file and what was
    expected), 1 internal or engine error.
    """


if __name__ == "__main__":  # pragma: no cover
    cli()
