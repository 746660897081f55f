"""The dimension of a run (2D discs or 3D spheres), as LAMMPS declares it.

Precedence: the user's ``--dimension`` option; then the run's manifest (key ``dimension``);
then a LAMMPS input deck or log beside the dumps (``in.*``, ``*.in``, ``log.lammps``,
``log.*``: the first ``dimension N`` command); else 3. The particle positions are never
used: a 3D monolayer (all z equal) is still a 3D run.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from granular_cg.errors import InputError

_COMMAND = re.compile(rb"^\s*dimension\s+(\S+)", re.MULTILINE)
_DECKS = ("in.*", "*.in", "log.lammps", "log.*")
_PEEK = 1 << 20  # the dimension command comes before any run: the head of a log suffices


def detect_dimension(option: str | int | None, manifest: dict[str, Any] | None,
                     inputs: Sequence[str]) -> tuple[int, str]:
    """(dimension, where it came from) for a run whose dump files are ``inputs``."""
    if option not in (None, "auto"):
        return _valid(option, "--dimension"), "option --dimension"
    if manifest and manifest.get("dimension") is not None:
        return _valid(manifest["dimension"], "the manifest's dimension"), "manifest"
    folders = sorted({Path(p).resolve().parent for p in inputs})
    for folder in folders:
        for pattern in _DECKS:
            for deck in sorted(folder.glob(pattern)):
                found = _from_deck(deck)
                if found is not None:
                    return found, f"'dimension {found}' in {deck}"
    return 3, "default (no manifest or LAMMPS input/log declares it)"


def _from_deck(path: Path) -> int | None:
    try:
        with open(path, "rb") as fh:
            head = fh.read(_PEEK)
    except OSError:
        return None
    m = _COMMAND.search(head)
    if m is None:
        return None
    try:
        return _valid(m.group(1).decode(), f"the 'dimension' command of {path}")
    except InputError:
        return None


def _valid(value: Any, what: str) -> int:
    try:
        d = int(value)
    except (TypeError, ValueError):
        d = 0
    if d not in (2, 3):
        raise InputError(f"{what} must be 2 or 3, got {value!r}")
    return d
