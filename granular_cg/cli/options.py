"""Click options shared by several commands (one definition each)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

Decorator = Callable[[Any], Any]


def _apply(options: list[Decorator]) -> Decorator:
    def decorate(f: Any) -> Any:
        for opt in reversed(options):
            f = opt(f)
        return f

    return decorate


def output(what: str) -> Decorator:
    """``-o/--output FILE`` (required)."""
    return click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
                        help=what)


def plot(what: str = "Figure (.png, .pdf or .svg).") -> Decorator:
    """``--plot FILE``."""
    return click.option("--plot", type=click.Path(dir_okay=False), default=None, help=what)


quiet = click.option("-q", "--quiet", is_flag=True, help="No progress bar.")

time_window = _apply([
    click.option("--tmin", type=float, default=None,
                 help="Average only snapshots at or after this time (steady part)."),
    click.option("--tmax", type=float, default=None,
                 help="Average only snapshots at or before this time."),
])


def z_base(what: str) -> Decorator:
    """``--z-base Z``: the height of the top of the base."""
    return click.option("--z-base", type=float, default=0.0, show_default=True, help=what)


def outputs(what: str, figure: str = "PNG figure.") -> Decorator:
    """``-o/--output``, ``--plot`` and ``-q/--quiet`` together."""
    return _apply([output(what), plot(figure), quiet])
