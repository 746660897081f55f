"""The solvers finish as every command does: one summary line (the file, its title, the
regime), --json for the summary as JSON, -q for nothing; --species spelled as run-chute's."""

from __future__ import annotations

import json

import pytest
from test_summaries import _command, _stdout

SOLVERS = [("solve", "segregation"), ("solve", "shallow"), ("solve", "shallow2d"),
           ("solve", "regimes")]


@pytest.mark.parametrize("path", SOLVERS, ids=" ".join)
def test_json_and_quiet_on_every_solver(path):
    params = {o: p for p in _command(path).params for o in getattr(p, "opts", [])}
    assert "--json" in params and params["--json"].is_flag, path
    assert "no summary line" in params["-q"].help, path


def test_solve_shallow_summary_json_and_quiet(tmp_path):
    base = ["solve", "shallow", "--froude", "3", "--bc", "0.6", "--nx", "51", "-o"]
    code, out = _stdout(*base, str(tmp_path / "a.nc"))
    assert code == 0 and out.count("\n") == 1
    assert out.startswith(f"{tmp_path / 'a.nc'}: steady width-averaged")
    assert "supercritical smooth (i)" in out
    code, out = _stdout(*base, str(tmp_path / "b.nc"), "--json")
    assert code == 0 and json.loads(out)["regime"] == "supercritical smooth (i)"
    code, out = _stdout(*base, str(tmp_path / "c.nc"), "-q")
    assert code == 0 and out == ""


def test_species_is_spelled_the_same_in_run_chute_and_solve():
    """--species D:RHO:PHI in both (colons or commas); run-vibrated takes --out as run-chute
    does."""
    from granular_cg.cli.run_chute import parse_species as chute_species
    from granular_cg.cli.solve import parse_species as solve_species

    assert chute_species(("1.4:1:0.5",)) == chute_species(("1.4,1,0.5",))
    a = solve_species(("1:1:0.5", "1.4:1:0.5"), 3.0)
    b = solve_species(("1,1,0.5", "1.4,1,0.5"), 3.0)
    assert a.sizes == b.sizes and a.fractions == b.fractions
    for path in (("run-chute",), ("run-vibrated",), ("solve", "segregation")):
        opt = next(p for p in _command(path).params if p.name == "species")
        assert opt.metavar == "D:RHO:PHI", path
    opts = {o for p in _command(("run-vibrated",)).params for o in p.opts}
    assert "--out" in opts
