"""coarse-grain's time window against the snapshots it has: the progress bar counts only the
snapshots used, a window reaching past the run is warned of, and the output records the
times the fields actually cover."""

from __future__ import annotations

import xarray as xr
from test_cli_manners import invoke, write_run

import granular_cg.progress as progress
from granular_cg.cg.coverage import coverage
from granular_cg.cg.timeavg import TimeSpec

TYPES = ["--dt", "0.001", "--boundary-types", "none", "--n", "8"]


def test_coverage_of_a_window_past_the_end():
    cov = coverage([0.0, 0.5, 1.0], TimeSpec.from_options(1.0, 2.0, None, None))
    assert cov.n_used == 1 and float(cov.used[0]) == 1.0


def test_window_past_the_run_is_warned_of_and_recorded(tmp_path):
    write_run(tmp_path, 5)  # t = 0 .. 0.04
    out = tmp_path / "f.nc"
    res = invoke("coarse-grain", str(tmp_path / "dump.*"), *TYPES, "--tmin", "0.04",
                 "--tmax", "1", "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    assert "reaches beyond the snapshots (t = 0 .. 0.04)" in res.output
    assert "cover t = 0.04 .. 0.04 (1 snapshot)" in res.output
    with xr.open_dataset(out) as ds:
        assert ds.attrs["t_first_used"] == ds.attrs["t_last_used"] == 0.04
        assert "cover t = 0.04 .. 0.04 (1 snapshot)" in ds.attrs["time_average"]
        assert ds.attrs["time_average"].startswith("mean over snapshots")


def test_window_inside_the_run_is_not_warned_of(tmp_path):
    write_run(tmp_path, 5)
    res = invoke("coarse-grain", str(tmp_path / "dump.*"), *TYPES, "--tmin", "0.01",
                 "--tmax", "0.03", "-q", "-o", str(tmp_path / "f.nc"))
    assert res.exit_code == 0 and "warning" not in res.output, res.output


def test_progress_counts_only_the_snapshots_used(tmp_path, monkeypatch):
    seen = {}

    class Bar(progress.SilentBar):
        def __init__(self, total=None, **_):
            super().__init__(total)
            seen["bar"] = self

    monkeypatch.setattr(progress, "progress_bar", Bar)
    write_run(tmp_path, 6)  # t = 0 .. 0.05
    res = invoke("coarse-grain", str(tmp_path / "dump.*"), *TYPES, "--tmin", "0.03",
                 "-q", "-o", str(tmp_path / "f.nc"))
    assert res.exit_code == 0, res.output
    assert seen["bar"].total == 3 and seen["bar"].n == 3  # t = 0.03, 0.04, 0.05 of six
