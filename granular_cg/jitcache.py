"""Where the compiled kernels of granflow are cached.

numba's ``cache=True`` writes its index and object files (``*.nbi``, ``*.nbc``) beside the
source by default, i.e. into the installed package. That breaks read-only and shared
installs, and files that ``pip uninstall`` does not know survive it: a leftover
``granular_cg/__pycache__`` then shadows a later editable install as a namespace package.

granflow therefore points numba at a per-user cache directory before numba is imported:

1. ``NUMBA_CACHE_DIR`` when the user has set it (numba's own variable, honoured as is);
2. otherwise ``$XDG_CACHE_HOME/granflow/numba`` (``~/.cache/granflow/numba``;
   ``~/Library/Caches/granflow/numba`` on macOS, ``%LOCALAPPDATA%\\granflow\\numba`` on Windows);
3. a per-user folder in the temporary directory when the home directory is not writable.
"""

from __future__ import annotations

import os
import sys
import tempfile
from pathlib import Path

ENV = "NUMBA_CACHE_DIR"


def user_cache_root() -> Path:
    """The platform's per-user cache folder (not created)."""
    if sys.platform == "win32" and os.environ.get("LOCALAPPDATA"):
        return Path(os.environ["LOCALAPPDATA"])
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches"
    xdg = os.environ.get("XDG_CACHE_HOME")
    return Path(xdg) if xdg else Path.home() / ".cache"


def _writable(path: Path) -> bool:
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError:
        return False
    return os.access(path, os.W_OK | os.X_OK)


def default_cache_dir() -> Path:
    """The compiled-kernel cache granflow uses when ``NUMBA_CACHE_DIR`` is not set."""
    try:
        candidate = user_cache_root() / "granflow" / "numba"
    except RuntimeError:  # no home directory could be determined
        candidate = None
    if candidate is not None and _writable(candidate):
        return candidate
    uid = os.getuid() if hasattr(os, "getuid") else os.getpid()
    return Path(tempfile.gettempdir()) / f"granflow-{uid}" / "numba"


def configure() -> str:
    """Point numba's cache outside the package; return the directory in use.

    Called from ``granular_cg/__init__.py``, i.e. before any granflow module imports
    numba. If numba was imported earlier (by the user's own code), its live config is
    updated too: numba reads ``config.CACHE_DIR`` each time it locates a cache.
    """
    path = os.environ.get(ENV) or str(default_cache_dir())
    os.environ.setdefault(ENV, path)
    numba_config = sys.modules.get("numba.core.config")
    if numba_config is not None and not getattr(numba_config, "CACHE_DIR", ""):
        numba_config.CACHE_DIR = path
    return path
