"""``granflow coarse-grain --dask``: snapshots mapped over a Dask cluster equal serial results.

A ``distributed.LocalCluster`` of two worker processes (one thread each) stands in for a
cluster; the command connects to it by address and by scheduler file, as on an HPC system.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner

from granular_cg.cli.main import cli

distributed = pytest.importorskip("distributed")

BENCH = Path(__file__).resolve().parents[1] / "benchmarks" / "synthetic.py"


def _synthetic():
    spec = importlib.util.spec_from_file_location("granflow_bench_synthetic", BENCH)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Path:
    """10 snapshots of 600 particles with contacts (dt 1e-3, one snapshot per time unit)."""
    out = tmp_path_factory.mktemp("dask_run")
    _synthetic().write_synthetic_run(out, n_particles=600, n_snapshots=10, every_steps=1000,
                                     dt=1e-3)
    return out


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as c:
        yield c


def coarse_grain(run: Path, out: Path, *extra: str) -> xr.Dataset:
    res = CliRunner().invoke(cli, ["coarse-grain", str(run / "dump.*"), "--n", "24",
                                   "--wt", "2", "--t-out", "1", "-q", "-o", str(out),
                                   *extra])
    assert res.exit_code == 0, res.output
    return xr.load_dataset(out)


def assert_same_fields(a: xr.Dataset, b: xr.Dataset) -> None:
    assert sorted(a.data_vars) == sorted(b.data_vars)
    assert a.sizes == b.sizes and a.sizes["time"] > 1
    for name in a.data_vars:
        x, y = a[name].values, b[name].values
        scale = max(float(np.nanmax(np.abs(x))), 1e-300)
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-12 * scale, err_msg=name)
        assert np.array_equal(np.isnan(x), np.isnan(y)), name
    assert a.attrs["n_snapshots_used"] == b.attrs["n_snapshots_used"]


@pytest.fixture(scope="module")
def serial(run, tmp_path_factory) -> xr.Dataset:
    return coarse_grain(run, tmp_path_factory.mktemp("serial") / "serial.nc")


def test_dask_address_equals_serial(run, cluster, serial, tmp_path):
    ds = coarse_grain(run, tmp_path / "dask.nc", "--dask", cluster.scheduler_address,
                      "--jobs", "4")
    assert_same_fields(serial, ds)


def test_dask_scheduler_file_equals_serial(run, cluster, serial, tmp_path):
    sched = tmp_path / "scheduler.json"
    sched.write_text(json.dumps({"type": "Scheduler", "id": "test",
                                 "address": cluster.scheduler_address}))
    ds = coarse_grain(run, tmp_path / "dask.nc", "--dask", str(sched), "--jobs", "3")
    assert_same_fields(serial, ds)


def test_dask_work_spreads_over_every_worker(run, cluster, tmp_path):
    """--dask without --jobs maps the snapshots over all the cluster's workers."""
    with distributed.Client(cluster.scheduler_address) as client:
        with distributed.get_task_stream(client) as stream:
            coarse_grain(run, tmp_path / "dask.nc", "--dask", cluster.scheduler_address)
        workers = {t["worker"] for t in stream.data}
    assert workers == set(cluster.scheduler_info["workers"])


def test_missing_scheduler_file_is_bad_input(run, tmp_path):
    """A mistyped scheduler file is bad input (exit 2, named), not an internal error."""
    missing = tmp_path / "no-such-dir" / "scheduler.json"
    res = CliRunner().invoke(cli, ["coarse-grain", str(run / "dump.*"), "-q", "-o",
                                   str(tmp_path / "x.nc"), "--dask", str(missing)])
    assert res.exit_code == 2, res.output
    assert str(missing) in res.stderr
    assert not (tmp_path / "x.nc").exists()
