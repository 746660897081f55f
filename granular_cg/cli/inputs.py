"""Input paths on the command line: quoted globs, ``@list.txt`` files and ``-`` for stdin.

Globs are passed on unexpanded (the readers expand and naturally sort them), so a run with
more dump files than the shell's argument limit works with ``'dump.*'`` in quotes.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable

from granular_cg.errors import InputError


def _lines(text: str) -> list[str]:
    return [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.startswith("#")]


def expand_cli_paths(args: Iterable[str]) -> list[str]:
    """Paths and patterns from arguments, ``@file`` lists (one per line) and ``-`` (stdin)."""
    out: list[str] = []
    for arg in args:
        if arg == "-":
            out.extend(_lines(sys.stdin.read()))
        elif arg.startswith("@"):
            try:
                with open(arg[1:]) as fh:
                    out.extend(_lines(fh.read()))
            except OSError as exc:
                raise InputError(f"cannot read the path list ({exc.strerror})",
                                 path=arg[1:]) from exc
        else:
            out.append(arg)
    if not out:
        raise InputError("no input paths given (arguments, @list.txt or - for stdin)")
    return out
