"""The campaign's shell scripts hand Snakemake the command lines they mean to: each
snakemake call of workflows/thesis/*.sh and workflows/vibrated/*.sh, its shell variables
filled in, parsed by Snakemake's own argument parser, names the run's targets as targets
(an option that takes several values, such as --rerun-triggers, swallows the targets that
follow it)."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest

snakemake_cli = pytest.importorskip("snakemake.cli")
WORKFLOWS = Path(__file__).parents[1] / "workflows"
FILL = {"${CORES:-2}": "2", "$cores": "2", "$run": "RUN", '"${targets[@]}"': "TARGETS",
        '"${dry[@]}"': ""}


def snakemake_calls(script: Path) -> list[list[str]]:
    """Every 'snakemake ...' command of a script, continuation lines joined."""
    text = script.read_text().replace("\\\n", " ")
    calls = []
    for line in text.splitlines():
        line = line.split(" || ")[0].strip()
        if not line.startswith("snakemake "):
            continue
        for key, value in FILL.items():
            line = line.replace(key, value)
        line = re.sub(r"\$\{?\w+\}?", "X", line)
        calls.append(shlex.split(line)[1:])
    return calls


SCRIPTS = sorted(WORKFLOWS.glob("*/*.sh"))


@pytest.mark.parametrize("script", SCRIPTS, ids=[f"{p.parent.name}/{p.name}" for p in SCRIPTS])
def test_snakemake_calls_parse_as_meant(script):
    """Every call parses; what Snakemake takes for targets are the files the script names
    (the vibrated batch names none: its figure's config makes them all)."""
    calls = snakemake_calls(script)
    if not calls:
        pytest.skip("no snakemake call")
    parser = snakemake_cli.get_argument_parser()
    for args in calls:
        parsed = parser.parse_args(args)
        assert all(t.endswith(".json") or t == "TARGETS" for t in parsed.targets), parsed.targets
        if script.parent.name == "thesis":
            assert parsed.targets, f"{script.name}: no target in {' '.join(args)}"


def test_resume_reduces_the_run_it_resumed():
    (args,) = snakemake_calls(WORKFLOWS / "thesis" / "resume.sh")
    parsed = snakemake_cli.get_argument_parser().parse_args(args)
    assert parsed.targets == ["validation/data/manifests/RUN.json"]
