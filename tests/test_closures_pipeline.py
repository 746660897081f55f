"""run-chute -> coarse-grain -> fit-closure on a tiny real LAMMPS chute (seconds).

The run is far too short to segregate; the checks are the contracts between the commands
and identities that hold on any data.
"""

from __future__ import annotations

import json
import math

import pytest
from click.testing import CliRunner

from granular_cg.cli.main import cli

pytestmark = pytest.mark.lammps


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    root = tmp_path_factory.mktemp("closures")
    run = root / "run"
    res = CliRunner().invoke(cli, ["run-chute", "--out", str(run), "--length", "6", "--width",
                                   "4", "--height", "5", "--tc", "0.05", "--t-end", "20",
                                   "--dump-every", "1", "-q"])
    assert res.exit_code == 0, res.output
    steady = root / "steady.nc"
    res = CliRunner().invoke(cli, ["coarse-grain", str(run / "dump.*"), "--stattype", "Z",
                                   "--tmin", "10", "--tmax", "20", "-o", str(steady), "-q"])
    assert res.exit_code == 0, res.output
    return root


def test_segregation_pipeline_identities(tiny_run) -> None:
    out = tiny_run / "seg.json"
    res = CliRunner().invoke(cli, ["fit-closure", "segregation", str(tiny_run / "steady.nc"),
                                   "-o", str(out), "--dumps", str(tiny_run / "run" / "dump.*"),
                                   "--tmin", "10", "--tmax", "20", "-q"])
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    for part in ("contact", "kinetic", "total"):
        assert set(data[f"B_{part}"]) == {"1", "2"}
        assert all(math.isfinite(v) for v in data[f"B_{part}"].values())
    # partial contact stresses add up to the bulk, so B^2 = -B^1 exactly (Eq. 5.7)
    assert data["B_contact"]["2"] == pytest.approx(-data["B_contact"]["1"], abs=1e-9)
    # a symmetric kernel keeps the first moment of the mass: COM from the fields equals the
    # particles' COM in each snapshot (the averages differ only by mean of ratios vs ratio)
    assert data["D_com_fields"] == pytest.approx(data["D_com"], abs=2e-3)
    assert data["size_ratio"] == pytest.approx(1.4)
    assert data["D_com_species"]["2"]["n"] == 11


def test_depth_averages_of_real_run(tiny_run) -> None:
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.profiles import depth_averages

    avg = depth_averages(steady_profile(open_fields(tiny_run / "steady.nc")))
    # steady or not, the depth-integrated shear to normal stress ratio balances gravity
    # only in steady flow; after 20 time units it is within 10% of tan(theta)
    assert avg.mu_depth == pytest.approx(math.tan(math.radians(26.0)), rel=0.1)
    assert 3.5 < avg.h < 6.5
