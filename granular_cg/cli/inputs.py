"""Input paths on the command line: quoted globs, ``@list.txt`` files and ``-`` for stdin.

Globs are passed on unexpanded (the readers expand and naturally sort them), so a run with
more dump files than the shell's argument limit works with ``'dump.*'`` in quotes.
"""

from __future__ import annotations

from granular_cg.io.source import expand_arguments as expand_cli_paths

__all__ = ["expand_cli_paths"]
