"""The DEM progress bar: no time-left estimate while the bed is made (base, insertion,
settling), then one from the flow phase's own rate (it showed 0 % for 29 s, then 3:16:21
left for a 41 s run)."""

from __future__ import annotations

import sys

import granular_cg.dem.runner as runner
from granular_cg.dem.runner import FlowEstimate, run_engine
from granular_cg.progress import SilentBar


def test_no_estimate_before_the_flow_then_the_flows_rate():
    est = FlowEstimate(t_end=100.0)
    assert est.postfix("settle", None, 5.0) == ", making the bed (settle): no estimate yet"
    assert est.postfix("flow", (0, 0.0), 30.0) == ", flow: estimating"
    # 10 time units in 2 s of the flow (whatever the settling took): 90 left -> 18 s
    assert est.postfix("flow", (1000, 10.0), 32.0) == "<00:18 left, 500 steps/s"


def test_run_engine_shows_the_phases_and_the_flows_estimate(tmp_path, monkeypatch):
    seen: list[str] = []

    class Bar(SilentBar):
        def set_postfix_str(self, text: str = "", **_) -> None:
            seen.append(text)

    monkeypatch.setattr(runner, "progress_bar", lambda **kw: Bar(kw.get("total")))
    script = ("print('granflow: phase settle'); print('Step Time KinEng');"
              "[print(f'{k} {k * 0.1} 1') for k in range(3)];"
              "print('Loop time of 1'); print('granflow: phase flow');"
              "print('Step Time KinEng');"
              "[print(f'{k} {k * 0.1} 1', flush=True) for k in range(0, 50, 10)]")
    run_engine([sys.executable, "-c", script], cwd=tmp_path, env={}, t_end=4.0)
    assert seen[0] == ", making the bed (settle): no estimate yet"
    assert "estimating" in seen[1] or "left" in seen[1]
    assert all("left" in s or "estimating" in s for s in seen[1:]), seen
