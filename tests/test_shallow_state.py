"""An unsteady shallow-flow solve records the state it reached (not the steady ODE's regime):
the tutorial's '(iii)', a reservoir at rest filled by a supercritical inflow, ends
subcritical with its jump at the inflow."""

from __future__ import annotations

import numpy as np

from granular_cg.continuum.shallow_solve import (
    ShallowProblem,
    reached_state,
    solve_shallow_transient,
)
from granular_cg.continuum.shallow_steady import ShallowModel

X = np.linspace(0.0, 200.0, 11)


def test_states_from_the_last_frame():
    assert reached_state(X, np.full(11, 2.0), 2.0, 120.0, 0.0) == "supercritical smooth (i)"
    assert reached_state(X, np.full(11, 0.5), 0.5, 120.0, 0.0) == "subcritical smooth (ii)"
    jump = np.where(X < 50, 2.0, 0.6)
    assert reached_state(X, jump, 2.0, 120.0, 0.0).startswith(
        "shock upstream of the contraction (iii) at x = 50")
    assert reached_state(X, np.where(X < 150, 2.0, 0.6), 2.0, 120.0, 0.0).startswith(
        "shock in the contraction (iv)")
    assert reached_state(X, np.full(11, 0.5), 2.0, 120.0, 0.0).startswith(
        "subcritical, with a jump at the inflow")
    assert "still changing" in reached_state(X, np.full(11, 2.0), 2.0, 120.0, 1e-3, 1e-9)


def test_unsteady_solve_records_the_state_reached():
    p = ShallowProblem(froude=2.0, bc=0.75, model=ShallowModel(26.0, None))
    ds = solve_shallow_transient(p, 60, 800.0, 4, h_init=2.0, u_init=0.0, steady_tol=1e-9)
    assert ds.attrs["steady_regime"] == "supercritical smooth (i)"  # the ODE's, not reached
    assert ds.attrs["state_reached"].startswith("subcritical, with a jump at the inflow")
    assert ds.attrs["title"].endswith(ds.attrs["state_reached"])
    assert "at t = 800" in ds.attrs["title"]
