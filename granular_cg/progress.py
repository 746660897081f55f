"""Progress bars: shown on a terminal, silent in pipes and with ``--quiet``."""

from __future__ import annotations

import sys
from typing import Any


def show_progress(quiet: bool = False) -> bool:
    """True when a progress bar should be drawn (stderr is a terminal and not quiet)."""
    return (not quiet) and sys.stderr.isatty()


class SilentBar:
    """What the commands use of a tqdm bar, doing nothing: a bar that is not drawn needs no
    tqdm (whose import, importlib.metadata with it, is about 17 ms of a command's start)."""

    def __init__(self, total: float | None = None) -> None:
        self.total = total
        self.n: float = 0

    def update(self, n: float = 1) -> None:
        self.n += n

    def set_postfix_str(self, *_: Any, **__: Any) -> None:
        pass

    def refresh(self, *_: Any, **__: Any) -> None:
        pass

    def close(self) -> None:
        pass

    def __enter__(self) -> SilentBar:
        return self

    def __exit__(self, *_: Any) -> None:
        return None


def progress_bar(total: float | None = None, *, quiet: bool = False, **kwargs: Any) -> Any:
    """A tqdm bar on stderr when :func:`show_progress`, else a :class:`SilentBar`."""
    if not show_progress(quiet):
        return SilentBar(total)
    from tqdm import tqdm

    return tqdm(total=total, file=sys.stderr, dynamic_ncols=True, **kwargs)
