"""``analyze arrest`` on several runs of one layer, each at its own fixed angle (Weinhart et
al.'s 2012 h_stop protocol): the runs are read steepest first as the stages of one scan."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from test_cli_manners import invoke

from granular_cg.closures.arrest import hstop_points

LAYER = ["--length", "6", "--width", "4", "--height", "3", "--tc", "0.05", "--size-ratio", "1",
         "--t-end", "20", "--seed", "2"]


@pytest.fixture(scope="module")
def fixed_runs(tmp_path_factory) -> list[Path]:
    """One 3 d layer at 34 deg (it flows), 24 and 12 deg (it stops): t = 20 each."""
    root = tmp_path_factory.mktemp("fixed")
    runs = []
    for theta in (12, 34, 24):
        out = root / f"t{theta}"
        res = invoke("run-chute", "--out", str(out), *LAYER, "--theta", str(theta), "-q")
        assert res.exit_code == 0, res.output
        runs.append(out)
    return runs


@pytest.mark.lammps
def test_runs_at_fixed_angles_bracket_the_arrest_steepest_first(fixed_runs, tmp_path):
    """The runs are ordered 34, 24, 12 whatever the order given; the layer flows at 34 deg
    and is at rest at 12; the bracket is the first arrested run after a flowing one, its h
    the arrested run's, and fit-closure friction reads it as an h_stop point."""
    out = tmp_path / "H3.json"
    res = invoke("analyze", "arrest", *map(str, fixed_runs), "-o", str(out), "-q")
    assert res.exit_code == 0, res.output
    rep = json.loads(out.read_text())
    states = rep["stages"]
    assert [s["theta_deg"] for s in states] == [34.0, 24.0, 12.0]
    assert [Path(s["run"]).name for s in states] == ["t34", "t24", "t12"]
    assert rep["runs"] == list(map(str, fixed_runs)) and "fixed angle" in rep["protocol"]
    assert states[0]["flowing"] and not states[-1]["flowing"]
    assert abs(states[-1]["u"]) < 0.02 * math.sqrt(states[-1]["h"])
    b = rep["bracket"]
    assert b["found"]
    first = next(k for k, s in enumerate(states) if not s["flowing"])
    assert (b["theta_flowing"], b["theta_arrested"]) == (states[first - 1]["theta_deg"],
                                                         states[first]["theta_deg"])
    assert b["h_stop"] == states[first]["h"]
    [pt] = hstop_points(str(out))
    assert (pt.theta_deg, pt.h_stop) == (b["theta_deg"], b["h_stop"])


def _dry(tmp_path: Path, name: str, *extra: str) -> str:
    out = tmp_path / name
    res = invoke("run-chute", "--out", str(out), *LAYER, *extra, "--dry-run")
    assert res.exit_code == 0, res.output
    return str(out)


@pytest.mark.parametrize("second, says", [
    (("--theta", "24", "--height", "4"), "different layers"),
    (("--theta", "30"), "several runs at theta = 30"),
    (("--theta", "24", "--theta-schedule", "22:5"), "give it alone"),
])
def test_runs_that_do_not_hold_one_layer_at_several_angles_are_refused(tmp_path, second,
                                                                       says):
    """Runs of different layers, two runs at one angle and a scan among fixed runs are
    refused with exit 2, naming what differs, and nothing is written."""
    a = _dry(tmp_path, "a", "--theta", "30")
    b = _dry(tmp_path, "b", *second)
    out = tmp_path / "x.json"
    res = invoke("analyze", "arrest", a, b, "-o", str(out))
    assert res.exit_code == 2 and says in res.output, res.output
    assert not out.exists()


def test_a_started_layer_flowing_below_its_arrest_keeps_the_bracket() -> None:
    """Runs at fixed angles are independent: a layer that flows at 27 deg after one at 27.5
    stopped keeps the bracket 27.5-28 (the steepest arrest, as Weinhart et al. take it) and
    lists 27 as flowing below it; in one scan the same order voids the bracket."""
    from granular_cg.closures.arrest import StageState, bracket

    def state(k: int, theta: float, flowing: bool) -> StageState:
        F = 0.3 if flowing else 0.0
        return StageState(k, theta, 0.0, 500.0, 375.0, 500.0, 3.0, F, F, F, flowing)

    states = [state(0, 28.5, True), state(1, 28.0, True), state(2, 27.5, False),
              state(3, 27.0, True), state(4, 26.5, False)]
    b = bracket(states, independent=True)
    assert b["found"] and (b["theta_flowing"], b["theta_arrested"]) == (28.0, 27.5)
    assert b["flowing_below"] == [27.0]
    scan = bracket(states)
    assert not scan["found"] and "not monotone" in scan["reason"]
