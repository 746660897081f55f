"""The Snakemake workflows of workflows/, end to end on their tiny configurations.

Each workflow runs once per module (``snakemake --cores 2`` on a temporary directory, about
a minute each); the tests check the final outputs and their consistency with the
intermediate ones, and that the MPI ranks resource reaches run-chute.
"""

from __future__ import annotations

import json
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml

ROOT = Path(__file__).resolve().parents[1] / "workflows"

pytestmark = [pytest.mark.lammps, pytest.mark.slow,
              pytest.mark.skipif(shutil.which("snakemake") is None,
                                 reason="snakemake is not installed")]


def snakemake(name: str, workdir: Path, *extra: str) -> subprocess.CompletedProcess:
    cmd = ["snakemake", "-s", str(ROOT / name / "Snakefile"), "--configfile",
           str(ROOT / name / "config.tiny.yaml"), "--directory", str(workdir), "--cores", "2",
           *extra]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=900)


def run_workflow(name: str, workdir: Path) -> Path:
    res = snakemake(name, workdir)
    assert res.returncode == 0, res.stdout[-3000:] + res.stderr[-5000:]
    return workdir / "results"


def tiny(name: str) -> dict:
    return yaml.safe_load((ROOT / name / "config.tiny.yaml").read_text())


@pytest.fixture(scope="module")
def segmap(tmp_path_factory) -> Path:
    return run_workflow("segregation-map", tmp_path_factory.mktemp("segmap"))


@pytest.fixture(scope="module")
def friction(tmp_path_factory) -> Path:
    return run_workflow("friction-law", tmp_path_factory.mktemp("friction"))


def test_segregation_map_covers_the_grid(segmap):
    grid = tiny("segregation-map")["grid"]
    n = len(grid["size_ratio"]) * len(grid["density_ratio"])
    fit = json.loads((segmap / "segregation_map.json").read_text())
    assert len(fit["points"]) == n
    got = sorted((round(p["s"], 9), round(p["r"], 9)) for p in fit["points"])
    want = sorted((s, r) for s in grid["size_ratio"] for r in grid["density_ratio"])
    assert [v for pair in got for v in pair] == pytest.approx([v for pair in want for v in pair])
    assert math.isfinite(fit["a"]) and fit["a"] > 0
    assert (segmap / "segregation_map.png").stat().st_size > 0


def test_segregation_map_carries_each_runs_dcom(segmap):
    """D_com of every point is the one fit-closure segregation wrote for that run."""
    fit = json.loads((segmap / "segregation_map.json").read_text())
    with xr.open_dataset(segmap / "segregation_map.nc") as ds:
        assert ds.sizes["run"] == len(fit["points"])
        for p in fit["points"]:
            seg = json.loads((segmap.parent / p["source"]).read_text())
            assert p["D_com"] == seg["D_com"]
            cell = ds["D_com_map"].sel(size_ratio=p["s"], density_ratio=p["r"],
                                       method="nearest")
            assert float(cell) == pytest.approx(p["D_com"], abs=1e-15)


def test_segregation_direction_large_rise_heavy_sink(segmap):
    """Large (s > 1) particles end higher than heavy (r > 1) ones of equal size."""
    d = {(round(p["s"], 6), round(p["r"], 6)): p["D_com"]
         for p in json.loads((segmap / "segregation_map.json").read_text())["points"]}
    assert d[(1.5, 1.0)] > d[(1.0, 3.0)]


def test_steady_window_uses_the_snapshots_of_the_config(segmap):
    cfg = tiny("segregation-map")
    every, (tmin, tmax) = cfg["chute"]["dump_every"], (cfg["steady"]["tmin"],
                                                      cfg["steady"]["tmax"])
    for summary in sorted((segmap / "steady").glob("*.json")):
        s = json.loads(summary.read_text())
        assert s["n_snapshots_used"] == round((tmax - tmin) / every) + 1
        assert s["dims"]["z"] == cfg["coarse_grain"]["n"]


def test_friction_law_fit_and_regimes(friction):
    cfg = tiny("friction-law")
    law = json.loads((friction / "friction.json").read_text())
    fixed = dict(item.split("=") for item in cfg["fit_friction"]["fix"])
    for k, v in fixed.items():
        assert law[k] == pytest.approx(float(v))
    assert math.isfinite(law["beta"]) and law["beta"] > 0 and math.isfinite(law["gamma"])
    n = len(cfg["grid"]["theta"]) * len(cfg["grid"]["height"])
    assert len(law["points"]) == n
    with xr.open_dataset(friction / "regimes.nc") as ds:
        F0 = ds["froude"].values
        opts = cfg["solve_regimes"]
        assert len(F0) == opts["n_froude"]
        assert (F0.min(), F0.max()) == pytest.approx((opts["froude_min"], opts["froude_max"]))
        # the inviscid critical nozzle, Eq. 2.14: Bc = F0 (3 / (2 + F0^2))^(3/2)
        np.testing.assert_allclose(ds["bc_critical_inviscid"].values,
                                   F0 * (3 / (2 + F0**2)) ** 1.5, rtol=1e-10)
        fr = ds["bc_critical_frictional"].values
        assert np.isfinite(fr).any() and np.nanmax(fr) <= 1 + 1e-12
        assert ds.attrs["friction_delta1"] == pytest.approx(float(fixed["delta1"]))


def test_rerun_is_a_no_op_and_ranks_reach_run_chute(segmap, tmp_path):
    res = snakemake("segregation-map", segmap.parent, "-n")
    assert res.returncode == 0 and "Nothing to be done" in res.stdout + res.stderr
    res = snakemake("segregation-map", tmp_path, "-n", "-p", "--set-resources",
                    "run_chute:tasks=3")
    assert res.returncode == 0, res.stderr[-3000:]
    out = res.stdout + res.stderr
    runs = [ln for ln in out.splitlines() if "granflow run-chute" in ln]
    assert len(runs) == 4 and all("--np 3" in ln for ln in runs)


def test_slurm_profile_names_existing_rules_and_resources(tmp_path):
    """The profile's per-rule resources refer to rules of the workflows, and the runtimes of
    the production configs are whole minutes, as the SLURM executor expects."""
    profile = yaml.safe_load((ROOT / "profiles" / "slurm" / "config.yaml").read_text())
    assert profile["executor"] == "slurm"
    assert {"slurm_account", "slurm_partition", "runtime"} <= set(profile["default-resources"])
    rules: set[str] = set()
    for name in ("segregation-map", "friction-law"):
        res = snakemake(name, tmp_path / name, "--list-rules")
        assert res.returncode == 0, res.stderr[-2000:]
        own = {ln.split()[0] for ln in res.stdout.splitlines() if ln.strip()}
        rules |= own
        cfg = yaml.safe_load((ROOT / name / "config.yaml").read_text())
        assert set(cfg["runtime_minutes"]) <= own
        assert all(isinstance(v, int) and v > 0 for v in cfg["runtime_minutes"].values())
    assert set(profile["set-resources"]) <= rules


@pytest.fixture(scope="module")
def thesis(tmp_path_factory) -> Path:
    """The campaign workflow on its tiny config, laid out as validation/ is."""
    work = tmp_path_factory.mktemp("thesis")
    run_workflow("thesis", work)
    (work / "results" / "campaign.json").write_text(json.dumps(
        {"format": 1, "tc": 0.05, "reference_box": [6, 4], "small_box": [3, 2]}))
    camp = work / "campaign"
    camp.mkdir()
    (camp / "data").symlink_to(work / "results")
    return camp


def test_thesis_workflow_reduces_every_run_and_validate_reads_it(thesis):
    cfg = tiny("thesis")
    data = thesis / "data"
    for run, spec in cfg["runs"].items():
        man = json.loads((data / "manifests" / f"{run}.json").read_text())
        assert man["parameters"]["tc"] == spec.get("tc", cfg["chute"]["tc"])
        with xr.open_dataset(data / "blocks" / f"{run}.nc") as blocks:
            t0, t1 = spec["steady"]
            b = cfg["blocks"]["length"]
            np.testing.assert_allclose(blocks["time"], np.arange(t0 + b / 2, t1, b))
    with xr.open_dataset(data / "snapshots" / "ref_s1.4_r1.nc") as snaps:
        assert sorted(snaps.data_vars) == ["density", "volume_fraction"]
        t0, t1 = cfg["runs"]["ref_s1.4_r1"]["snapshots"]
        np.testing.assert_allclose(snaps["time"], np.arange(t0, t1 + 1e-9, 0.5))
    res = subprocess.run(["granflow", "validate", str(thesis)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    out = json.loads((thesis / "results.json").read_text())
    assert out["format"] == 1
    assert {"tc_used", "lithostatic_error", "dcom_s1.4_r1", "bkin_s1.4_r1",
            "tc_convergence_mu_tc0.1"} <= set(out["experiments"])
    for entry in out["experiments"].values():
        assert entry["verdict"] in ("agrees", "differs", "no thesis value")
    assert (thesis / "figures" / "table_5_1.png").stat().st_size > 10_000
    again = subprocess.run(["granflow", "validate", str(thesis), "--check"],
                           capture_output=True, text=True)
    assert again.returncode == 0, again.stderr
    doc = json.loads((thesis / "results.json").read_text())
    doc["experiments"]["dcom_s1.4_r1"]["value"] += 0.1
    (thesis / "results.json").write_text(json.dumps(doc))
    changed = subprocess.run(["granflow", "validate", str(thesis), "--check"],
                             capture_output=True, text=True)
    assert changed.returncode == 1 and "dcom_s1.4_r1.value" in changed.stderr


def test_vibrated_workflow_sweeps_frequency_and_density_ratio(tmp_path):
    """workflows/vibrated on its tiny config: every grid point analysed, I_s in [0, 0.5]."""
    out = run_workflow("vibrated", tmp_path)
    grid = tiny("vibrated")["grid"]
    rows = json.loads((out / "segregation_intensity.json").read_text())
    assert len(rows) == len(grid["frequency"]) * len(grid["density_ratio"])
    assert all(0.0 <= r["I_s"] <= 0.5 for r in rows)
    assert (out / "segregation_intensity.png").read_bytes().startswith(b"\x89PNG")


def test_vibrated_ranks_come_from_the_bed_section(tmp_path):
    """run-vibrated gets the ranks of the config's ``bed.np`` (2 in config.yaml; the thesis
    figures' configs run one rank a bed)."""
    config = ROOT / "vibrated" / "config.yaml"
    assert yaml.safe_load(config.read_text())["bed"]["np"] == 2
    cmd = ["snakemake", "-s", str(ROOT / "vibrated" / "Snakefile"), "--configfile",
           str(config), "--directory", str(tmp_path), "--cores", "2", "-n", "-p"]
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert res.returncode == 0, res.stderr[-3000:]
    runs = [ln for ln in (res.stdout + res.stderr).splitlines() if "granflow run-vibrated" in ln]
    assert runs and all("--np 2" in ln for ln in runs)
