"""Closures in the flow's own frame: a y-normal chute (a LAMMPS 2D run tilted in y) gives
the same closure values as the same flow written z-normal."""

from __future__ import annotations

import numpy as np
import pytest
from test_closures_synthetic import synthetic_fields

from granular_cg.closures.fields import steady_profile, to_flow_frame
from granular_cg.closures.segregation_fit import centres_of_mass
from granular_cg.closures.segregation_report import closure_report


def _y_normal(ds):
    """The z-normal synthetic flow written as a y-normal one (z <-> y everywhere)."""
    out = ds.rename({"z": "_z"}).rename({"_z": "y"})
    out = out.assign_coords(i=[{"y": "z", "z": "y"}.get(str(v), str(v)) for v in out.i.values],
                            j=[{"y": "z", "z": "y"}.get(str(v), str(v)) for v in out.j.values])
    g = np.asarray(ds.attrs["gravity"], float)
    out.attrs["gravity"] = [float(g[0]), float(g[2]), float(g[1])]
    out.attrs["stattype"] = "Y"
    out.attrs.pop("theta_deg", None)
    return out


def test_a_y_normal_flow_gives_the_z_normal_closures():
    z_normal = synthetic_fields(theta=24.0, ntimes=1)
    z_normal.attrs.pop("theta_deg", None)
    back = to_flow_frame(_y_normal(z_normal))
    assert back.attrs["normal_axis"] == "y" and back.attrs["stattype"] == "Z"
    np.testing.assert_allclose(back.attrs["gravity"], z_normal.attrs["gravity"])
    a = closure_report(z_normal, steady_profile(z_normal))
    b = closure_report(back, steady_profile(back))
    assert b["theta_deg"] == pytest.approx(24.0, abs=1e-9)
    for key in ("B_kinetic", "B_contact", "B_total"):
        for lab in a[key]:
            assert b[key][lab] == pytest.approx(a[key][lab], rel=1e-12, abs=1e-12)
    assert b["D_com_fields"] == pytest.approx(a["D_com_fields"], rel=1e-12)
    assert to_flow_frame(z_normal) is z_normal  # already in the chute frame


def test_centre_of_mass_along_the_normal_axis():
    from cg_helpers import TWO_SPECIES, make_snapshot

    snap = make_snapshot([[1, 1, 0], [1, 3, 0], [2, 2, 0]], radius=0.5, mass=[1, 1, 2],
                         types=[1, 1, 2], box=((0, 0, -0.5), (4, 4, 0.5)),
                         periodic=(True, False, True))
    com = centres_of_mass(snap, TWO_SPECIES, axis=1)
    assert com["1"] == pytest.approx(2.0) and com["2"] == pytest.approx(2.0)
    assert com["bulk"] == pytest.approx(2.0)
    assert centres_of_mass(snap, TWO_SPECIES)["bulk"] == pytest.approx(0.0)
