"""Check the distributions `python -m build` wrote: one sdist and one wheel of the project's
version, each holding every module of the package, its deck templates and typing marker,
the sdist the licence, README, citation and pyproject, the wheel the console script and
complete metadata (name, version, summary, licence, Python, dependencies).

    python .ci/check_dist.py DIST_DIR [REPO]
"""

from __future__ import annotations

import email.parser
import subprocess
import sys
import tarfile
import tomllib
import zipfile
from pathlib import Path

METADATA_KEYS = ("Name", "Version", "Summary", "License-Expression", "Requires-Python",
                 "Requires-Dist", "Classifier")
SDIST_FILES = ("LICENSE", "README.md", "CITATION.cff", "pyproject.toml", "PKG-INFO")


def package_files(repo: Path) -> set[str]:
    """The package's files as installed: its tracked modules, the deck templates (the
    templates folder links to inputs/) and py.typed."""
    out = subprocess.run(["git", "ls-files", "granular_cg", "inputs"], cwd=repo, check=True,
                         capture_output=True, text=True).stdout.split()
    files = {f for f in out if f.startswith("granular_cg/") and f.endswith(".py")}
    files |= {"granular_cg/templates/" + f.removeprefix("inputs/") for f in out
              if f.startswith("inputs/") and f.endswith(".tmpl")}
    return files | {"granular_cg/py.typed"}


def problems(dist: Path, repo: Path) -> list[str]:
    """What is missing or wrong in ``dist`` (empty: the distributions are complete)."""
    version = tomllib.loads((repo / "pyproject.toml").read_text())["project"]["version"]
    sdists, wheels = sorted(dist.glob("*.tar.gz")), sorted(dist.glob("*.whl"))
    if len(sdists) != 1 or len(wheels) != 1:
        return [f"expected one sdist and one wheel in {dist}, found {len(sdists)} and "
                f"{len(wheels)}"]
    bad = []
    want = package_files(repo)
    if not wheels[0].name.startswith(f"granflow-{version}-"):
        bad.append(f"{wheels[0].name}: not version {version}")
    with tarfile.open(sdists[0]) as tar:
        top = f"granflow-{version}/"
        names = {n.removeprefix(top) for n in tar.getnames()}
    bad += [f"sdist lacks {f}" for f in sorted((want | set(SDIST_FILES)) - names)]
    with zipfile.ZipFile(wheels[0]) as whl:
        names = set(whl.namelist())
        info = f"granflow-{version}.dist-info/"
        meta = email.parser.Parser().parsestr(whl.read(info + "METADATA").decode())
        entry = whl.read(info + "entry_points.txt").decode()
    bad += [f"wheel lacks {f}" for f in sorted(want - names)]
    bad += [f"wheel metadata lacks {k}" for k in METADATA_KEYS if not meta.get_all(k)]
    if "granflow = granular_cg.cli.main:cli" not in entry:
        bad.append("wheel lacks the console script granflow")
    return bad


def main(argv: list[str]) -> int:
    dist = Path(argv[1])
    repo = Path(argv[2]) if len(argv) > 2 else Path(__file__).resolve().parents[1]
    bad = problems(dist, repo)
    for line in bad:
        print(f"check_dist: {line}", file=sys.stderr)
    if not bad:
        print(f"check_dist: {dist}: sdist and wheel complete")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
