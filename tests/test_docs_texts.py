"""What the README and the tutorial tell a newcomer: no steady window claimed for a window
that drifts, the chain's commands with their windows, the shipped friction law named
instead of numbers of a law the user lacks, run times, every command in the docs' table."""

from __future__ import annotations

import re
from pathlib import Path

from granular_cg.cli.main import COMMANDS

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
TUTORIAL = (ROOT / "docs" / "tutorial.md").read_text()
TIME = re.compile(r"\b(\d+(\.\d+)?|a few) (s|seconds?|minutes?)\b|half an hour|\d+ s\b")


def _sections(text: str) -> list[str]:
    return re.split(r"^## ", text, flags=re.M)[1:]


def test_readme_says_what_the_demo_window_is():
    intro = README.split("```sh")[0] + README.split("```")[2]
    assert "steady second half" not in intro
    assert "not steady" in intro and "granflow steadiness runs/demo" in intro
    assert "t = 50 to 100" in intro


def test_readme_chain_averages_d_com_over_the_profiles_window():
    chain = next(b for b in README.split("```sh")[1:] if "fit-closure segregation" in b)
    line = next(ln for ln in chain.splitlines() if "fit-closure segregation" in ln)
    assert "--tmin 100 --tmax 200" in line
    assert "granflow steadiness runs/s1.4" in chain


def test_tutorial_names_the_shipped_law_not_its_numbers():
    assert "51.546" not in TUTORIAL and "20.42" not in TUTORIAL
    assert "validation/data/friction/law.json" in TUTORIAL
    assert (ROOT / "validation" / "data" / "friction" / "law.json").is_file()


def test_every_tutorial_step_says_how_long_it_takes():
    for section in _sections(TUTORIAL):
        if "```sh" in section:
            assert TIME.search(section), section.splitlines()[0]


def test_docs_index_table_lists_every_command():
    index = (ROOT / "docs" / "index.md").read_text()
    table = [ln for ln in index.splitlines() if ln.startswith("| `granflow ")]
    for name in COMMANDS:
        assert any(f"`granflow {name}" in ln for ln in table), name
