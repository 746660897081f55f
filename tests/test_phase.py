"""Phase-resolved coarse-graining of a periodic drive (vibrated beds, thesis Sec. 6.3.1)."""

from __future__ import annotations

import numpy as np
import pytest
from cg_helpers import ListSource, make_snapshot
from click.testing import CliRunner

from granular_cg.cg.api import config
from granular_cg.cg.engine import coarse_grain
from granular_cg.cg.timeavg import TimeSpec, frame_times, weight_matrix


def _oscillating(period=0.8, amplitude=0.5, n=64):
    """One particle at z = 2 + A sin(2 pi t/T), sampled every T/16 over four periods (a
    sixtieth of T/16 after its multiples, off the edges of 4 or 8 bins)."""
    snaps = []
    for k in range(n):
        t = (k + 1 / 60) * period / 16
        z = 2.0 + amplitude * np.sin(2 * np.pi * t / period)
        snaps.append(make_snapshot([[1.0, 1.0, z]], radius=0.5, mass=1.0, types=1,
                                   timestep=k, time=t))
    return snaps


def test_snapshots_are_binned_by_phase_with_equal_weights():
    times = np.arange(64) * 0.05
    spec = TimeSpec.phase(0.8, 8)
    frames = frame_times(spec, times)
    np.testing.assert_allclose(frames, np.arange(8) / 8 * 0.8)
    W = weight_matrix(spec, times, frames).toarray()
    np.testing.assert_allclose(W.sum(axis=1), 1.0)
    assert np.all((W > 0).sum(axis=0) == 1)  # every snapshot in exactly one bin
    # snapshot s is at the phase (s mod 16)/16: bin k holds 2k - 1 (an edge goes to the later
    # bin) and 2k, bin 0 the phases 15/16 and 0
    for k in range(8):
        expect = {s for s in range(64) if (s % 16 + 1) // 2 % 8 == k}
        assert set(np.flatnonzero(W[k])) == expect


def _bin(time, period, bins):
    """The bin centred nearest a snapshot's phase (bin k centred on the phase k/bins), for
    phases that are not on an edge."""
    return round(np.mod(time / period, 1.0) * bins) % bins


def test_phase_frames_follow_the_drive():
    """The first moment of each phase frame's density is the mean height of the snapshots
    in that bin (a symmetric kernel keeps it): the sine of the drive."""
    period, amp = 0.8, 0.5
    snaps = _oscillating(period, amp)
    ds = coarse_grain(ListSource(snaps), config(stattype="Z", n=200, ranges=(None, None,
                                                                            (-1.0, 5.0)),
                                                values="cell", phase_period=period,
                                                phase_bins=4))
    assert ds.sizes["time"] == 4 and ds.attrs["phase_bins"] == 4
    z = ds.z.values
    for k in range(4):
        rho = ds.density.isel(time=k).sel(species="bulk").values
        com = float((rho * z).sum() / rho.sum())
        ts = [s.time for s in snaps if _bin(s.time, period, 4) == k]
        expect = np.mean([2.0 + amp * np.sin(2 * np.pi * t / period) for t in ts])
        assert com == pytest.approx(expect, abs=1e-9)


def test_phase_options_from_the_command_line(tmp_path):
    from test_cli_manners import write_run

    from granular_cg.cli.main import cli

    run = write_run(tmp_path / "run", 4)
    out = tmp_path / "p.nc"
    args = ["coarse-grain", str(run[0].parent / "dump.*"), "--dt", "0.001", "--boundary-types",
            "none", "--phase-period", "0.02", "--phase-bins", "2", "-q", "-o", str(out)]
    res = CliRunner().invoke(cli, args)
    assert res.exit_code == 0, res.output
    res = CliRunner().invoke(cli, [*args[:-2], "--wt", "0.01", "-o", str(tmp_path / "q.nc")])
    assert res.exit_code == 2 and "exclude each other" in res.output


@pytest.mark.parametrize("origin", [0.0, 0.3])
def test_a_phase_frame_shows_the_drive_at_its_labelled_phase(origin):
    """Ten snapshots a period (run-vibrated's default) in ten bins: the frame labelled with
    the phase p = t_frame/T holds the base at A (1 - cos 2 pi p), to rounding (the bins' start
    was half a bin, 18 degrees, earlier)."""
    period, amp, bins = 2.0, 0.25, 10
    snaps = []
    for k in range(40):
        t = origin + k * period / bins
        z = 1.0 + amp * (1 - np.cos(2 * np.pi * (t - origin) / period))
        snaps.append(make_snapshot([[1.0, 1.0, z]], radius=0.5, mass=1.0, types=1,
                                   timestep=k, time=t))
    ds = coarse_grain(ListSource(snaps), config(stattype="Z", n=300, ranges=(
        None, None, (-1.0, 5.0)), values="cell", phase_period=period, phase_bins=bins,
        phase_origin=origin))
    assert ds.sizes["time"] == bins
    z = ds.z.values
    for k, t in enumerate(ds.time.values):
        rho = ds.density.isel(time=k).sel(species="bulk").values
        com = float((rho * z).sum() / rho.sum())
        p = t / period
        assert com == pytest.approx(1.0 + amp * (1 - np.cos(2 * np.pi * p)), abs=1e-10)
        assert p == pytest.approx(k / bins)
