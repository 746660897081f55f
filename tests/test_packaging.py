"""What a user expects of the package: licence, citation, typing marker, and no reference
to a document the repository lacks (in its files, a rendered deck or a manifest)."""

from __future__ import annotations

import re
import subprocess
import tomllib
from pathlib import Path

import pytest
import yaml

from granular_cg.dem.chute import run_chute
from granular_cg.dem.params import ChuteParams

ROOT = Path(__file__).resolve().parents[1]
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
DOC_REF = re.compile(r"(?<![\w/.$-])((?:[\w.-]+/)*[\w.-]+\.md)\b")


def _tracked_text_files() -> list[Path]:
    out = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        pytest.skip("not a git checkout")
    files = [ROOT / name for name in out.stdout.splitlines()]
    return [f for f in files if f.suffix in {".py", ".md", ".tmpl", ".smk", ".yaml", ".toml",
                                               ".cff", ""} and f.is_file()]


def _missing_docs(text: str, where: Path) -> list[str]:
    missing = []
    for name in DOC_REF.findall(text):
        if not any((base / name).exists() for base in (ROOT, where.parent, ROOT / "docs",
                                                      ROOT / "validation")):
            missing.append(name)
    return missing


def test_licence_matches_pyproject():
    assert PYPROJECT["license"]["text"] == "MIT"
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")


def test_citation_names_software_and_thesis():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert cff["cff-version"] == "1.2.0"
    assert cff["version"] == PYPROJECT["version"]
    assert cff["license"] == "MIT"
    thesis = cff["preferred-citation"]
    assert thesis["type"] == "thesis"
    assert thesis["authors"][0]["family-names"] == "Tunuguntla"
    assert thesis["year"] == 2015
    assert thesis["institution"]["name"] == "University of Twente"
    assert thesis["doi"] in PYPROJECT["urls"]["Thesis"]


def test_typing_marker_is_shipped():
    assert (ROOT / "granular_cg" / "py.typed").exists()
    pkg_data = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    assert "py.typed" in pkg_data["package-data"]["granular_cg"]


def test_declared_dependencies_are_used():
    """Every core dependency is imported by the package, or is the engine (lammps, mpich)."""
    source = "\n".join(p.read_text() for p in (ROOT / "granular_cg").rglob("*.py"))
    for req in PYPROJECT["dependencies"]:
        name = re.split(r"[<>=!~ ]", req)[0].lower()
        if name in {"lammps", "mpich"}:
            continue
        module = {"netcdf4": "netCDF4"}.get(name, name)
        assert re.search(rf"^\s*(import|from) {module}\b", source, re.M), name


def test_no_reference_to_an_absent_document():
    bad = {}
    for path in _tracked_text_files():
        missing = _missing_docs(path.read_text(errors="replace"), path)
        if missing:
            bad[str(path.relative_to(ROOT))] = missing
    assert not bad, f"references to documents the repository lacks: {bad}"


def test_rendered_deck_and_manifest_cite_only_existing_documents(tmp_path):
    run_chute(ChuteParams(length=8.0, width=5.0, height=4.0, tc=0.05, t_end=1.0),
              tmp_path / "run", dry_run=True)
    for name in ("in.chute", "manifest.json"):
        text = (tmp_path / "run" / name).read_text()
        assert "SCIENCE" + ".md" not in text  # the digest kept outside the repository
        assert "docs/science.md" in text
        assert not _missing_docs(text, ROOT / name), name


def test_the_package_version_is_the_projects():
    import granular_cg

    assert granular_cg.__version__ == PYPROJECT["version"]
