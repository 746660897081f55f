"""A lighter start for the compiled kernels: numba's BLAS probe without scipy.linalg.

The first call of any compiled kernel sets up numba's CPU target, and that imports
``numba.np.arraymath``, whose module body asks whether BLAS is available by importing
``scipy.linalg.cython_blas``. Importing that Cython module the usual way runs
``scipy.linalg``'s package ``__init__`` first (its array-API shims, ``numpy.f2py``): 0.15 to
0.2 s of a ``granflow coarse-grain`` start of about 1 s, for a package granflow's kernels never
call. :func:`preload_blas_probe` loads the extension module ``scipy.linalg.cython_blas`` from its
file on its own and registers it under its full name, so that numba's probe (and numba's own
BLAS bindings, should a kernel use ``np.dot``) find it in ``sys.modules``. A later
``import scipy.linalg`` runs the package normally and finds the same module object.
"""

from __future__ import annotations

import importlib.machinery
import importlib.util
import sys
from pathlib import Path

BLAS_MODULE = "scipy.linalg.cython_blas"


def _extension_file(package_dir: Path, stem: str) -> Path | None:
    for suffix in importlib.machinery.EXTENSION_SUFFIXES:
        candidate = package_dir / f"{stem}{suffix}"
        if candidate.is_file():
            return candidate
    return None


def preload_blas_probe() -> bool:
    """Register ``scipy.linalg.cython_blas`` without its package; True when it is loaded.

    Does nothing (False) when scipy is absent, when ``scipy.linalg`` or the module is already
    imported, or when the file cannot be found or loaded: numba then imports it as usual.
    """
    if BLAS_MODULE in sys.modules or "scipy.linalg" in sys.modules:
        return False
    try:
        spec = importlib.util.find_spec("scipy")
    except (ImportError, ValueError):
        return False
    if spec is None or spec.origin is None:
        return False
    path = _extension_file(Path(spec.origin).parent / "linalg", "cython_blas")
    if path is None:
        return False
    module_spec = importlib.util.spec_from_file_location(BLAS_MODULE, path)
    if module_spec is None or module_spec.loader is None:
        return False
    module = importlib.util.module_from_spec(module_spec)
    sys.modules[BLAS_MODULE] = module
    try:
        module_spec.loader.exec_module(module)
    except Exception:  # an unusual scipy build: leave the import to numba
        del sys.modules[BLAS_MODULE]
        return False
    return True


preload_blas_probe()

import numba  # noqa: E402  (after the probe's module is registered)

njit = numba.njit

__all__ = ["numba", "njit", "preload_blas_probe"]
