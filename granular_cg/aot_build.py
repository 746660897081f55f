"""The ahead-of-time build of the engine's hot kernels (``python -m granular_cg.aot_build``).

The build compiles :data:`granular_cg.aot.EXPORTS` with ``numba.pycc`` into one extension
module for this machine's CPU, checks it against numba's own compile
(:mod:`granular_cg.aot_check`) and puts it where :mod:`granular_cg.aot` loads it from. The
direction is one way: this module imports the loader, the check and (through the check) the
engine; the loader imports none of them, so a process that only runs kernels never imports
the build, the check or numba.pycc.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from granular_cg import aot, aot_check, jitstart


def build(folder: Path | None = None) -> Path:
    """Compile the build into ``folder`` (default :func:`build_dir`) and return its file.

    The kernels are compiled with LLVM's SLP vectoriser (numba's default leaves it off; the
    9-component updates of the moments loop gain about 15 %) and the result is checked
    against numba's own compile on a sample workload (:mod:`granular_cg.aot_check`); a build
    that differs is made again without the vectoriser. Compiles into a temporary folder
    beside the target and moves the module in place in one rename, so that processes
    building at once never see half a file.
    """
    jitstart.numba_module()  # CompiledFunction typed for numba
    folder = aot.build_dir() if folder is None else folder
    folder.mkdir(parents=True, exist_ok=True)
    for name in aot.EXPORTS:  # numba's own compile first (and of every callee): vectoriser off
        jitstart.kernel(name).dispatcher().compile(aot.signature(name))
    with tempfile.TemporaryDirectory(dir=folder, prefix=".build-") as tmp:
        made = _compile(Path(tmp) / "slp", vectorise=True)
        differ = aot_check.agrees(aot.import_build(made), aot.EXPORTS, aot.accepts)
        if differ:
            print(f"the vectorised build differs from numba's compile in {differ}; "
                  "building without the vectoriser", file=sys.stderr)
            made = _compile(Path(tmp) / "plain", vectorise=False)
        (folder / aot.BUILD_NOTE).write_text(f"vectorised: {'no' if differ else 'yes'}\n")
        target = folder / made.name
        os.replace(made, target)
    return target


def _compile(out: Path, *, vectorise: bool) -> Path:
    """numba.pycc's compile of :data:`EXPORTS` into folder ``out``; its module file."""
    from numba.pycc import CC

    out.mkdir(parents=True)
    with _releasing_gil(), _slp_vectoriser(vectorise):
        cc = CC(aot.MODULE)
        cc.output_dir = str(out)
        cc.target_cpu = "host"
        cc.verbose = False
        for name in aot.EXPORTS:
            kernel = jitstart.kernel(name)
            if not kernel.options.get("nogil"):
                raise ValueError(f"{name} is not nogil=True: its build would release the GIL")
            cc.export(name.rsplit(".", 1)[1], aot.signature(name))(kernel.py_func)
        cc.compile()
    made = aot.module_file(out)
    if made is None:
        raise RuntimeError("numba.pycc wrote no extension module")
    return made


@contextlib.contextmanager
def _slp_vectoriser(on: bool) -> Iterator[None]:
    """numba's SLP vectoriser setting (read for every module it optimises) inside the block."""
    from numba.core import config

    old = config.SLP_VECTORIZE
    config.SLP_VECTORIZE = int(on)
    try:
        yield
    finally:
        config.SLP_VECTORIZE = old


@contextlib.contextmanager
def _releasing_gil() -> Iterator[None]:
    """pycc compiles its exports with default flags, whose Python wrappers hold the GIL; the
    exported kernels are ``nogil=True`` (the engine's pipeline runs them on threads), so
    their wrappers are built to release it, as numba's dispatchers do."""
    import numba.pycc.compiler as pycc_compiler

    base = pycc_compiler.Flags

    class Flags(base):  # type: ignore[misc, valid-type]
        def __init__(self, *args: Any, **kwargs: Any) -> None:
            super().__init__(*args, **kwargs)
            self.release_gil = True

    pycc_compiler.Flags = Flags
    try:
        yield
    finally:
        pycc_compiler.Flags = base


if __name__ == "__main__":
    print(build())
