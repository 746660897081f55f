"""Self-diffusivity from trajectories: random walks of a known diffusivity, drifting and
not, are measured back; a ballistic motion is told from a diffusive one."""

from __future__ import annotations

import numpy as np
import pytest

from granular_cg.closures import diffusion as df


def walks(n: int = 4000, steps: int = 60, D=0.05, dt: float = 0.5, drift: float = 0.0,
          seed: int = 1) -> df.Trajectories:
    rng = np.random.default_rng(seed)
    z0 = rng.uniform(0.0, 10.0, n)
    kick = rng.normal(0.0, 1.0, (n, steps - 1))
    Dz = D(z0) if callable(D) else np.full(n, D)
    z = np.concatenate([z0[:, None], z0[:, None] + np.cumsum(
        np.sqrt(2 * Dz[:, None] * dt) * kick + drift * dt, axis=1)], axis=1)
    return df.Trajectories(np.arange(steps) * dt, np.arange(1, n + 1), z)


@pytest.mark.parametrize("drift", [0.0, 0.3])
def test_a_known_diffusivity_is_measured_back_with_the_drift_removed(drift):
    res = df.diffusivity(walks(drift=drift), np.linspace(0, 10, 6), lags=[1, 2, 4])
    np.testing.assert_allclose(res["D"], 0.05, rtol=0.05)
    assert np.all(np.abs(res["lag_ratio"] - 1) < df.LINEAR_TOLERANCE)


def test_a_diffusivity_that_varies_with_height():
    traj = walks(n=20000, D=lambda z: 0.02 + 0.01 * z, steps=30)
    res = df.diffusivity(traj, np.linspace(1, 9, 5), lags=[1, 2])
    np.testing.assert_allclose(res["D"], 0.02 + 0.01 * res["z"], rtol=0.08)


def test_ballistic_motion_is_not_called_diffusive():
    rng = np.random.default_rng(2)
    v = rng.normal(0, 0.1, 3000)
    t = np.arange(40) * 0.5
    z = rng.uniform(0, 10, 3000)[:, None] + v[:, None] * t[None, :]
    res = df.diffusivity(df.Trajectories(t, np.arange(3000), z), np.linspace(0, 10, 3),
                         lags=[1, 8])
    assert np.all(np.abs(res["lag_ratio"] - 1) > df.LINEAR_TOLERANCE)  # var ~ tau^2
    assert df.summary(res)["linear_bins"] == 0


def test_scaled_by_the_shear_rate():
    res = df.diffusivity(walks(), np.linspace(0, 10, 6), lags=[1, 2])
    z = np.linspace(0, 10, 50)
    ratio = df.scaled(res, z, np.full_like(z, 0.5), 1.0)
    np.testing.assert_allclose(ratio, 0.1, rtol=0.05)
    s = df.summary(res, ratio)
    assert s["D_over_shear_d2_mean"] == pytest.approx(0.1, rel=0.05)


def test_fit_closure_diffusion_on_a_tiny_chute(tmp_path):
    """The command end to end on a tiny run-chute (granflow's own dumps: ids, types, a
    manifest): a D per species and height bin, finite where particles are."""
    import json

    from test_cli_manners import invoke

    run = tmp_path / "run"
    res = invoke("run-chute", "--out", str(run), "--length", "6", "--width", "4", "--height",
                 "4", "--tc", "0.05", "--t-end", "4", "--dump-every", "0.2", "-q")
    assert res.exit_code == 0, res.output
    out = tmp_path / "d.json"
    res = invoke("fit-closure", "diffusion", str(run / "dump.*"), "--tmin", "1", "--lags",
                 "1,2", "-o", str(out))
    assert res.exit_code == 0, res.output
    rep = json.loads(out.read_text())
    assert set(rep["species"]) == {"1", "2"}
    for s in rep["species"].values():
        D = np.array([np.nan if v is None else v for v in s["D"]], dtype=float)
        assert np.isfinite(D).any() and np.nanmin(D) >= 0 and s["n_particles"] > 10
    res = invoke("fit-closure", "diffusion", str(run / "dump.*"), "--lags", "0", "-o",
                 str(tmp_path / "e.json"))
    assert res.exit_code == 2 and "--lags" in res.output
