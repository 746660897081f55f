"""The compiled kernels: numba functions compiled on first use, or built ahead of time.

Every kernel of granflow is declared with :func:`njit` (numba's options, unchanged). The
decorator returns a :class:`CompiledFunction`, which imports numba only when a kernel is
first called: a ``granflow`` command whose kernels were built ahead of time
(:mod:`granular_cg.aot`: an extension module compiled by ``numba.pycc``) calls that build and
never imports numba, whose import and CPU-target set-up take about 0.35 s of a 0.85 s start.
Any other call (an argument of another type, a kernel not built ahead, no build) goes to
numba's dispatcher, compiled or loaded from numba's cache as before. A compiled caller sees
the dispatcher itself (numba's ``typeof`` of a CompiledFunction is its dispatcher's type), so
kernels call kernels, inlined or not, exactly as numba functions do.

numba's CPU-target set-up asks whether BLAS is available by importing
``scipy.linalg.cython_blas``; imported the usual way, that runs ``scipy.linalg``'s package
``__init__`` (its array-API shims, ``numpy.f2py``: 0.15 to 0.2 s) for a package no kernel
calls. :func:`preload_blas_probe`, run before numba is imported, loads that extension module
from its file on its own and registers it under its full name, where numba's probe (and its
BLAS bindings, should a kernel use ``np.dot``) find it; a later ``import scipy.linalg`` runs
the package normally and finds the same module object.
"""

from __future__ import annotations

import importlib
import importlib.machinery
import importlib.util
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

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


_numba_module: Any = None


def numba_module() -> Any:
    """numba, imported once (after the BLAS probe's module), with CompiledFunction typed."""
    global _numba_module
    if _numba_module is None:
        preload_blas_probe()
        import numba
        from numba.extending import typeof_impl

        @typeof_impl.register(CompiledFunction)
        def _typeof(value: CompiledFunction, context: Any) -> Any:
            return numba.typeof(value.dispatcher(), context)

        _numba_module = numba
    return _numba_module


class CompiledFunction:
    """A kernel: its ahead-of-time build when one is loaded and takes the arguments, else
    numba's dispatcher (created, and compiled or loaded from cache, on first use)."""

    def __init__(self, py_func: Callable, options: dict[str, Any]) -> None:
        self.py_func = py_func
        self.options = options
        self.__name__ = py_func.__name__
        self.__qualname__ = py_func.__qualname__
        self.__module__ = py_func.__module__
        self.__doc__ = py_func.__doc__
        self.__wrapped__ = py_func
        self._dispatcher: Any = None
        self._ahead: Any = None  # (function, accepts) of the build; False: none

    @property
    def qualified_name(self) -> str:
        return f"{self.__module__}.{self.__name__}"

    def dispatcher(self) -> Any:
        """numba's dispatcher of this kernel (numba is imported here)."""
        if self._dispatcher is None:
            self._dispatcher = numba_module().njit(**self.options)(self.py_func)
        return self._dispatcher

    def __call__(self, *args: Any) -> Any:
        ahead = self._ahead
        if ahead is None:
            from granular_cg import aot

            ahead = self._ahead = aot.lookup(self.qualified_name) or False
        if ahead and ahead[1](args):
            return ahead[0](*args)
        return self.dispatcher()(*args)

    def __getattr__(self, name: str) -> Any:
        """Anything else (signatures, overloads, inspect_llvm, ...) is the dispatcher's."""
        if name.startswith("__") or name in ("_dispatcher", "_ahead", "py_func", "options"):
            raise AttributeError(name)
        return getattr(self.dispatcher(), name)

    def __reduce__(self) -> tuple:
        return (_kernel, (self.__module__, self.__name__))

    def __repr__(self) -> str:
        return f"<compiled kernel {self.qualified_name}>"


def _kernel(module: str, name: str) -> CompiledFunction:
    return getattr(importlib.import_module(module), name)


def kernel(qualified_name: str) -> CompiledFunction:
    """The kernel ``module.function`` (imported by name: the ahead-of-time build and its
    check reach the engine's kernels this way, never by a static import)."""
    return _kernel(*qualified_name.rsplit(".", 1))


def njit(*args: Any, **options: Any) -> Any:
    """numba's ``njit``, as a :class:`CompiledFunction` (``@njit`` or ``@njit(...)``)."""
    if args and callable(args[0]) and not options:
        return CompiledFunction(args[0], {})
    return lambda func: CompiledFunction(func, options)


def __getattr__(name: str) -> Any:
    """``numba`` itself, imported on first use (for what is not a kernel: gufuncs)."""
    if name == "numba":
        return numba_module()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = ["CompiledFunction", "njit", "numba_module", "preload_blas_probe"]
