"""granflow run-vibrated: a vibrated bed whose base follows the drive (thesis Sec. 6.3.1)."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from dem_helpers import cli_run
from test_cli_manners import invoke

from granular_cg.cli.run_vibrated import drive_from
from granular_cg.errors import GranflowError

pytestmark = pytest.mark.lammps
WORKFLOW = Path(__file__).parent.parent / "workflows" / "vibrated"


@pytest.fixture(scope="module")
def tiny_bed(tmp_path_factory):
    """A 5 x 5 bed of height 3 shaken at Gamma = 2, f = 0.5 for two periods (read only)."""
    return cli_run(tmp_path_factory, "vibrated", "run-vibrated", "--gamma", "2",
                   "--frequency", "0.5", "--length", "5", "--width", "5", "--height", "3",
                   "--tc", "0.05", "--t-end", "4", "--dump-every", "0.5")


def test_any_two_of_gamma_frequency_amplitude_fix_the_third():
    A, f = drive_from(3.0, 0.5, None)
    assert A * (2 * math.pi * f) ** 2 == pytest.approx(3.0)
    assert drive_from(3.0, None, A) == pytest.approx((A, 0.5))
    assert drive_from(None, 0.5, A) == pytest.approx((A, 0.5))
    S = (A * 2 * math.pi * 0.5) ** 2  # the shaking strength of Fig. 6.4
    for two in ((None, 0.5, None, S), (None, None, A, S), (3.0, None, None, S)):
        assert drive_from(*two) == pytest.approx((A, 0.5))
    with pytest.raises(GranflowError, match="exactly two"):
        drive_from(3.0, 0.5, A)


@pytest.mark.parametrize("figure", ["6_3", "6_4", "6_5", "6_6"])
def test_the_thesis_setups_are_valid_run_vibrated_options(figure, tmp_path):
    """Every run of workflows/vibrated/config.fig<N>.yaml is accepted by run-vibrated (a dry
    run: the deck and manifest only)."""
    import itertools

    import yaml

    config = yaml.safe_load((WORKFLOW / f"config.fig{figure}.yaml").read_text())
    grid = config.get("grid") or {}
    points = [dict(zip(sorted(grid), v, strict=True)) for v in
              itertools.product(*(grid[k] for k in sorted(grid)))] if grid else []
    points += config.get("runs") or []
    assert points
    for k, point in enumerate(points):
        values = {**config["bed"], **point}
        args = [f"--{key.replace('_', '-')}={value}" for key, value in values.items()
                if key not in ("label", "np")]
        res = invoke("run-vibrated", "-o", str(tmp_path / str(k)), *args, "--dry-run", "-q")
        assert res.exit_code == 0, res.output
        drive = json.loads((tmp_path / str(k) / "manifest.json").read_text())["drive"]
        if "gamma" in values:
            assert drive["gamma"] == pytest.approx(values["gamma"])


def test_the_base_follows_the_drive_and_phase_frames_use_its_period(tiny_bed, tmp_path):
    out = tiny_bed
    manifest = json.loads((out / "manifest.json").read_text())
    drive = manifest["drive"]
    assert drive["period"] == pytest.approx(2.0) and drive["gamma"] == pytest.approx(2.0)
    base = manifest["boundary"]["types"][0]

    def base_z(step):
        d = np.loadtxt(out / f"dump.{step}", skiprows=9)
        return d[d[:, 1] == base, 6].mean()

    steps = sorted(int(p.suffix[1:]) for p in out.glob("dump.*"))
    dt = manifest["dt"]
    z = {round(s * dt, 6): base_z(s) for s in steps}
    # z(t) - z(0) = A (1 - cos(2 pi f t)): A at t = 0.5 and 1.5, 2 A at t = 1
    assert z[0.5] - z[0.0] == pytest.approx(drive["amplitude"], rel=1e-6)
    assert z[1.0] - z[0.0] == pytest.approx(2 * drive["amplitude"], rel=1e-6)
    fields = tmp_path / "phase.nc"
    res = invoke("coarse-grain", str(out / "dump.*"), "--phase-bins", "4", "--stattype", "Z",
                 "--n", "40", "-q", "-o", str(fields))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(fields) as ds:
        assert ds.attrs["phase_period"] == pytest.approx(2.0) and ds.sizes["time"] == 4


def test_the_rough_base_starts_at_rest_and_follows_one_minus_cosine(tiny_bed):
    """Every base particle is at z0 + A (1 - cos w t) with velocity A w sin w t, to 1e-10, at
    every snapshot (w = 2 pi f), and still in x and y: no jump of A w in the base's velocity
    when the drive starts (A sin(w t) started with one and threw the bed)."""
    manifest = json.loads((tiny_bed / "manifest.json").read_text())
    d = manifest["drive"]
    w, amp = 2 * math.pi * d["frequency"], d["amplitude"]
    base_type = manifest["boundary"]["types"][0]
    snaps = _snapshots(tiny_bed)
    first = snaps[0][1]
    rest = first[first[:, 1] == base_type]
    assert len(rest) > 10 and np.abs(rest[:, 7:10]).max() == 0.0
    for t, table in snaps:
        base = table[table[:, 1] == base_type]
        np.testing.assert_array_equal(base[:, 0], rest[:, 0])
        np.testing.assert_allclose(base[:, 6] - rest[:, 6], amp * (1 - math.cos(w * t)),
                                   rtol=0, atol=1e-10)
        np.testing.assert_allclose(base[:, 9], amp * w * math.sin(w * t), rtol=0, atol=1e-10)
        np.testing.assert_allclose(base[:, 4:6], rest[:, 4:6], rtol=0, atol=1e-10)
        np.testing.assert_allclose(base[:, 7:9], 0.0, rtol=0, atol=1e-10)
    assert {round(t, 6) for t, _ in snaps} >= {0.5, 1.0, 1.5, 2.0}


def test_a_resumed_rough_base_keeps_the_drive(tiny_bed, tmp_path):
    """The drive is a function of the step since its start: a run resumed from its last
    restart file (fix move's original positions kept there) goes on along A (1 - cos w t)."""
    import shutil

    run = tmp_path / "copy"
    shutil.copytree(tiny_bed, run)
    res = invoke("run-chute", "-o", str(run), "--resume", "--t-end", "5", "-q")
    assert res.exit_code == 0, res.output
    manifest = json.loads((run / "manifest.json").read_text())
    d, base_type = manifest["drive"], manifest["boundary"]["types"][0]
    w = 2 * math.pi * d["frequency"]
    snaps = _snapshots(run)
    rest = snaps[0][1][snaps[0][1][:, 1] == base_type]
    later = [(t, p) for t, p in snaps if t > 4.0 + 1e-9]
    assert len(later) == 2
    for t, table in later:
        base = table[table[:, 1] == base_type]
        np.testing.assert_allclose(base[:, 6] - rest[:, 6], d["amplitude"] * (1 - math.cos(w * t)),
                                   rtol=0, atol=1e-10)


@pytest.fixture(scope="module")
def flat_bed(tmp_path_factory):
    """The tiny bed on a flat base at Gamma = 0.5 (it never leaves the base), f = 0.5."""
    return cli_run(tmp_path_factory, "vibrated_flat", "run-vibrated", "--base", "flat",
                   "--gamma", "0.5", "--frequency", "0.5", "--length", "5", "--width", "5",
                   "--height", "3", "--tc", "0.05", "--t-end", "4", "--dump-every", "0.25")


def _snapshots(run):
    """(time, particle table) of every dump of ``run``, in time order."""
    dt = json.loads((run / "manifest.json").read_text())["dt"]
    steps = sorted(int(p.suffix[1:]) for p in run.glob("dump.*"))
    return [(s * dt, np.loadtxt(run / f"dump.{s}", skiprows=9)) for s in steps]


def test_the_bed_settles_at_rest_before_the_drive(tiny_bed, flat_bed):
    for run in (tiny_bed, flat_bed):
        manifest = json.loads((run / "manifest.json").read_text())
        settle = manifest["bed_settle"]
        assert 0 < settle["steps"] <= settle["max_steps"]
        first = np.loadtxt(run / "dump.0", skiprows=9)
        flow = first[:, 1] != manifest["boundary"]["types"][0]
        assert np.abs(first[flow, 7:10]).max() < 0.01  # at rest when the drive starts


def test_a_flat_base_moves_the_bed_with_the_drive(flat_bed):
    """Below Gamma = 1 the bed rides on the wall: its centre of mass follows
    z(t) = A (1 - cos(2 pi f t)) (period 2, amplitude A = 0.0507) to 10 % of A (4.4 %
    measured: the bed's own springs); the wall's
    contact points (f_floor[5..7]) are at that height."""
    manifest = json.loads((flat_bed / "manifest.json").read_text())
    d = manifest["drive"]
    assert manifest["dumps"]["wall_fixes"] == ["floor"] and manifest["boundary"]["count"] == 0
    assert d["base"] == "flat" and d["period"] == pytest.approx(2.0)
    com0 = None
    for t, p in _snapshots(flat_bed):
        wall = d["amplitude"] * (1 - math.cos(2 * math.pi * t / d["period"]))
        com = float((p[:, 3] * p[:, 6]).sum() / p[:, 3].sum())
        com0 = com if com0 is None else com0
        assert com - com0 == pytest.approx(wall, abs=0.1 * d["amplitude"])
        touching = p[:, 16] > 0.5
        assert touching.sum() > 5 and np.allclose(p[touching, 22], wall, atol=1e-9)


def test_the_flat_base_carries_the_weight_over_a_period(flat_bed, tmp_path):
    """The boundary traction of the wall contacts, averaged over two whole periods, is the
    bed's weight (its centre of mass returns): within 5 % (2.3 % measured)."""
    out = tmp_path / "o.nc"
    res = invoke("coarse-grain", str(flat_bed / "dump.*"), "--stattype", "O", "--tmin", "0",
                 "--tmax", "3.9", "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    with xr.open_dataset(out) as ds:
        f = ds.isel(time=0)
        V = np.prod(np.array(ds.attrs["range_hi"]) - np.array(ds.attrs["range_lo"]))
        weight = float(f.density.sel(species="bulk")) * V
        traction = float(f.boundary_traction.sel(species="bulk", i="z")) * V
    assert traction == pytest.approx(weight, rel=0.05)


def test_liggghts_refuses_a_flat_base(tmp_path):
    res = invoke("run-vibrated", "-o", str(tmp_path / "v"), "--engine", "liggghts", "--base",
                 "flat", "--gamma", "2", "--frequency", "0.5", "--dry-run", "-q")
    assert res.exit_code == 2 and "--base flat needs --engine lammps" in res.output


def test_a_flat_base_is_not_resumed(flat_bed, tmp_path):
    import shutil

    run = tmp_path / "copy"
    shutil.copytree(flat_bed, run)
    res = invoke("run-chute", "-o", str(run), "--resume", "--t-end", "6", "-q")
    assert res.exit_code == 2 and "cannot be resumed" in res.output


def _profile(phi1, phi2):
    z = np.arange(len(phi1)) + 0.5
    vf = np.stack([np.add(phi1, phi2), phi1, phi2])
    return xr.Dataset({"volume_fraction": (("species", "z"), vf)},
                      coords={"species": ["bulk", "1", "2"], "z": z})


def test_segregation_intensity_is_zero_mixed_and_half_separated():
    from granular_cg.closures.vibrated import segregation_intensity

    assert segregation_intensity(_profile([0.3] * 6, [0.3] * 6)) == pytest.approx(0.0)
    assert segregation_intensity(_profile([0.6] * 3 + [0] * 3, [0] * 3 + [0.6] * 3)) == \
        pytest.approx(0.5)
    # a 1:3 bed fully separated: sqrt(c (1 - c)) with c = 1/4
    assert segregation_intensity(_profile([0.6] + [0] * 3, [0] + [0.6] * 3)) == \
        pytest.approx(math.sqrt(0.25 * 0.75))


def test_analyze_vibrated_on_a_tiny_bed(tiny_bed, tmp_path):
    out = tiny_bed
    fields = tmp_path / "phase.nc"
    assert invoke("coarse-grain", str(out / "dump.*"), "--phase-bins", "4", "--stattype", "Z",
                  "--n", "40", "-q", "-o", str(fields)).exit_code == 0
    report = tmp_path / "r.json"
    res = invoke("analyze", "vibrated", str(fields), "--dumps", str(out / "dump.*"), "-o",
                 str(report), "--plot", str(tmp_path / "r.png"), "--shuffles", "3")
    assert res.exit_code == 0, res.output
    data = json.loads(report.read_text())
    assert len(data["segregation_intensity"]) == 4
    assert all(0 <= v <= 0.5 for v in data["segregation_intensity"])
    assert data["phase_resolved"] and set(data["com_above_first"]) == {"bulk", "1", "2"}
    base = data["segregation_intensity_random_mix"]
    assert base["permutations"] == 3 and len(base["mean"]) == len(base["std"]) == 4
    assert 0 < base["mean_over_frames"] < 0.5 and base["std_over_frames"] >= 0
    assert "a random mix of the same grains gives" in res.output


def test_the_bed_rises_when_gamma_exceeds_one(tmp_path):
    """Below Gamma = 1 the base never pulls away from the bed; above it the bed is thrown
    up every period: its mean centre of mass over the second half lies higher."""
    from granular_cg.closures.pipelines import com_from_dumps

    com = {}
    for gamma in ("0.5", "3"):
        out = tmp_path / f"g{gamma}"
        res = invoke("run-vibrated", "-o", str(out), "--gamma", gamma, "--frequency", "0.4",
                     "--length", "5", "--width", "5", "--height", "3", "--tc", "0.05",
                     "--t-end", "10", "--dump-every", "0.25", "-q")
        assert res.exit_code == 0, res.output
        series = com_from_dumps(str(out / "dump.*"))
        bulk = series.com.sel(species="bulk")
        com[gamma] = float(bulk.isel(time=slice(bulk.sizes["time"] // 2, None)).mean())
    assert com["3"] > com["0.5"] + 0.05
