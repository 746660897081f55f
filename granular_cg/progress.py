"""Progress bars: shown on a terminal, silent in pipes and with ``--quiet``."""

from __future__ import annotations

import sys
from typing import Any

from tqdm import tqdm


def show_progress(quiet: bool = False) -> bool:
    """True when a progress bar should be drawn (stderr is a terminal and not quiet)."""
    return (not quiet) and sys.stderr.isatty()


def progress_bar(total: float | None = None, *, quiet: bool = False, **kwargs: Any) -> tqdm:
    """A tqdm bar on stderr, disabled unless :func:`show_progress`."""
    return tqdm(total=total, disable=not show_progress(quiet), file=sys.stderr,
                dynamic_ncols=True, **kwargs)
