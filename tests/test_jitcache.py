"""Compiled-kernel caches live in a user cache directory, never in the installed package."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import granular_cg

PACKAGE = Path(granular_cg.__file__).parent

SNIPPET = (
    "import os, granular_cg\n"
    "from granular_cg.cg import kernels\n"
    "print(os.environ['NUMBA_CACHE_DIR'])\n"
)


def _package_cache_files() -> set[Path]:
    return {p for p in PACKAGE.rglob("*") if p.suffix in (".nbi", ".nbc")}


def _run(env: dict[str, str]) -> str:
    out = subprocess.run([sys.executable, "-c", SNIPPET + _CALL], env=env, check=True,
                         capture_output=True, text=True)
    return out.stdout.strip().splitlines()[0]


# call one cached kernel so that numba writes its index and object file
_CALL = "kernels.psi3(0.3, kernels.LUCY, 1.0)\n"


def _clean_env(tmp_path: Path) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("NUMBA_", "XDG_"))}
    env["HOME"] = str(tmp_path / "home")
    return env


def test_default_cache_is_per_user_and_not_in_package(tmp_path):
    before = _package_cache_files()
    env = _clean_env(tmp_path)
    used = Path(_run(env))
    expected = tmp_path / "home" / ".cache" / "granflow" / "numba"
    if sys.platform == "darwin":
        expected = tmp_path / "home" / "Library" / "Caches" / "granflow" / "numba"
    assert used == expected
    written = [p for p in used.rglob("*") if p.suffix in (".nbi", ".nbc")]
    assert written, f"numba wrote no cache under {used}"
    assert _package_cache_files() == before, "a cache file appeared inside the package"


def test_user_numba_cache_dir_is_honoured(tmp_path):
    env = _clean_env(tmp_path)
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "mine")
    used = Path(_run(env))
    assert used == tmp_path / "mine"
    assert any(p.suffix == ".nbi" for p in used.rglob("*"))


def test_unwritable_home_falls_back_to_temp(tmp_path):
    env = _clean_env(tmp_path)
    home = tmp_path / "home"
    home.mkdir()
    (home / ".cache").write_text("a file where the cache folder would go")
    env["TMPDIR"] = str(tmp_path / "tmp")
    (tmp_path / "tmp").mkdir()
    used = Path(_run(env))
    assert used.is_relative_to(tmp_path / "tmp")
    assert any(p.suffix == ".nbi" for p in used.rglob("*"))
