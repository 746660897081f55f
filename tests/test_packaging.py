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
    assert PYPROJECT["license"] == "MIT"  # an SPDX expression (PEP 639)
    assert PYPROJECT["license-files"] == ["LICENSE"]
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


def _check_dist():
    import importlib.util

    spec = importlib.util.spec_from_file_location("check_dist", ROOT / ".ci" / "check_dist.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _fake_dists(dist: Path, files: set[str], version: str) -> None:
    """An sdist and a wheel holding ``files`` (empty contents) and the metadata."""
    import io
    import tarfile
    import zipfile

    top = f"granflow-{version}/"
    with tarfile.open(dist / f"granflow-{version}.tar.gz", "w:gz") as tar:
        for name in [*files, "LICENSE", "README.md", "CITATION.cff", "pyproject.toml",
                     "PKG-INFO"]:
            tar.addfile(tarfile.TarInfo(top + name), io.BytesIO(b""))
    info = f"granflow-{version}.dist-info/"
    meta = "".join(f"{k}: x\n" for k in ("Name", "Version", "Summary", "License-Expression",
                                           "Requires-Python", "Requires-Dist", "Classifier"))
    with zipfile.ZipFile(dist / f"granflow-{version}-py3-none-any.whl", "w") as whl:
        for name in files:
            whl.writestr(name, "")
        whl.writestr(info + "METADATA", meta)
        whl.writestr(info + "entry_points.txt",
                     "[console_scripts]\ngranflow = granular_cg.cli.main:cli\n")


def test_the_distribution_check_finds_a_missing_template(tmp_path):
    """.ci/check_dist.py (run by .ci/run after python -m build) passes complete
    distributions and names what an incomplete one lacks (a deck template)."""
    check = _check_dist()
    want = check.package_files(ROOT)
    assert "granular_cg/templates/lammps/in.chute.tmpl" in want
    assert "granular_cg/py.typed" in want and "granular_cg/cli/main.py" in want
    (tmp_path / "ok").mkdir()
    _fake_dists(tmp_path / "ok", want, PYPROJECT["version"])
    assert check.problems(tmp_path / "ok", ROOT) == []
    (tmp_path / "bad").mkdir()
    _fake_dists(tmp_path / "bad", want - {"granular_cg/templates/lammps/in.chute.tmpl"},
                PYPROJECT["version"])
    assert check.problems(tmp_path / "bad", ROOT) == [
        "sdist lacks granular_cg/templates/lammps/in.chute.tmpl",
        "wheel lacks granular_cg/templates/lammps/in.chute.tmpl"]


def test_ci_builds_and_checks_the_distributions():
    ci = (ROOT / ".ci" / "run").read_text()
    assert 'python -m build -q -o "$work/dist"' in ci
    assert 'python .ci/check_dist.py "$work/dist"' in ci
    assert any(r.startswith("build") for r in PYPROJECT["optional-dependencies"]["test"])
    assert "prune tests" in (ROOT / "MANIFEST.in").read_text()


def test_install_is_told_from_the_checkout():
    """granflow is on no package index: the docs and the hints say how to install it from
    the checkout."""
    index = (ROOT / "docs" / "index.md").read_text()
    assert "pip install granflow" not in index and "`pip install .`" in index
    assert "'.[vtk]'" in index
    for path in (ROOT / "granular_cg").rglob("*.py"):
        assert "granflow[" not in path.read_text(), path
