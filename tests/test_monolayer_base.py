"""run-chute --base monolayer: a disordered monolayer of frozen spheres
(MercuryDPM's MONOLAYER_DISORDERED), on LAMMPS and LIGGGHTS."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
from dem_helpers import cli_run, weight_and_traction
from test_cli_manners import invoke

from granular_cg.dem import liggghts, monolayer


def _min_distance(x: np.ndarray, y: np.ndarray, lx: float, ly: float | None) -> float:
    """Smallest centre distance, minimum image in x (and in y when ``ly``)."""
    dx = x[:, None] - x[None, :]
    dx -= lx * np.round(dx / lx)
    dy = y[:, None] - y[None, :]
    if ly is not None:
        dy -= ly * np.round(dy / ly)
    r = np.hypot(dx, dy)
    np.fill_diagonal(r, np.inf)
    return float(r.min())


def test_the_spheres_do_not_overlap_across_the_periodic_faces():
    layer = monolayer.place(12.0, 0.0, 7.0, seed=3)
    assert _min_distance(layer.x, layer.y, 12.0, 7.0) >= 1.0 - 1e-12
    assert np.all((layer.x >= 0) & (layer.x < 12.0) & (layer.y >= 0) & (layer.y < 7.0))
    assert layer.z == -0.5


def test_the_layer_is_full_as_random_sequential_adsorption_jams():
    """500 failed tries in a row stop the placement a little short of the jamming coverage
    of random sequential adsorption of discs, 0.547 (Feder 1980); a placement stopped after
    a few tries would be far thinner."""
    cov = [monolayer.place(20.0, 0.0, 10.0, seed=s).coverage(200.0) for s in range(1, 6)]
    assert 0.44 < np.mean(cov) < 0.547
    thin = monolayer.place(20.0, 0.0, 10.0, seed=1, max_failed=5).coverage(200.0)
    assert thin < min(cov) - 0.03


def test_the_same_seed_gives_the_same_layer_and_another_seed_another():
    a, b = monolayer.place(10.0, 0.0, 5.0, seed=7), monolayer.place(10.0, 0.0, 5.0, seed=7)
    c = monolayer.place(10.0, 0.0, 5.0, seed=8)
    assert np.array_equal(a.x, b.x) and np.array_equal(a.y, b.y)
    assert a.count != c.count or not np.allclose(a.x, c.x)


def test_between_walls_the_centres_stay_inside_the_band():
    layer = monolayer.place(10.0, 0.51, 4.49, periodic_y=False, seed=2)
    assert layer.y.min() >= 0.51 and layer.y.max() <= 4.49
    assert _min_distance(layer.x, layer.y, 10.0, None) >= 1.0 - 1e-12


def test_a_monolayer_with_rough_side_walls_is_refused(tmp_path):
    out = tmp_path / "r"
    res = invoke("run-chute", "-o", str(out), "--base", "monolayer", "--side-walls", "rough",
                 "--dry-run", "-q")
    assert res.exit_code == 2
    assert "--base" in res.output and "rough" in res.output
    assert not out.exists()


@pytest.fixture(scope="module", params=["lammps", "liggghts"])
def run(request, tmp_path_factory) -> Path:
    if request.param == "liggghts" and not Path(liggghts.DEFAULT_BINARY).is_file():
        pytest.skip("LIGGGHTS is not installed (CI installs it)")
    return cli_run(tmp_path_factory, f"monolayer_{request.param}", "run-chute", "--base",
                   "monolayer", "--engine", request.param, "--length", "6", "--width", "5",
                   "--height", "3", "--size-ratio", "1", "--theta", "24", "--tc", "0.05",
                   "--t-end", "40", "--dump-every", "2")


def _last_dump(run: Path) -> tuple[np.ndarray, list[str]]:
    last = sorted(run.glob("dump.*"), key=lambda p: int(p.suffix[1:]))[-1]
    with open(last) as f:
        header = [next(f) for _ in range(9)]
    return np.loadtxt(last, skiprows=9), header[-1].split()[2:]


@pytest.mark.lammps
def test_the_base_is_the_layer_the_manifest_describes(run):
    """The dumps hold the manifest's base particles, still on their plane of centres
    z = -1/2 at the end; no flowing particle has passed the floor wall at z = -3/4."""
    manifest = json.loads((run / "manifest.json").read_text())
    d, cols = _last_dump(run)
    btype = manifest["boundary"]["types"][0]
    base = d[d[:, cols.index("type")] == btype]
    flow = d[d[:, cols.index("type")] != btype]
    ml = manifest["boundary"]["monolayer"]
    assert len(base) == manifest["boundary"]["count"] == ml["count"] > 0
    assert np.allclose(base[:, cols.index("z")], -0.5)
    assert ml["coverage"] == pytest.approx(ml["count"] * math.pi / 4 / (6.0 * 5.0))
    floor = manifest["boundary"]["floor_wall_z"]
    assert floor == -0.75
    assert flow[:, cols.index("z")].min() > floor + 0.5 - 0.02


@pytest.mark.lammps
def test_the_base_and_the_floor_under_its_holes_carry_the_weight(run, tmp_path):
    """The flow's weight is held by the base's spheres and, through the holes, by the floor
    wall (its dumped contacts): the boundary traction balances gravity within 15 % in a
    nearly steady stretch; without the floor's contacts it does not."""
    def traction(*extra: str) -> tuple[np.ndarray, np.ndarray]:
        return weight_and_traction(run, tmp_path / f"o{len(extra)}.nc", 20, 40, *extra)

    weight, held = traction()
    assert held[2] == pytest.approx(-weight[2], rel=0.15)
    _, spheres_only = traction("--wall-fix", "none")
    assert abs(spheres_only[2] + weight[2]) > abs(held[2] + weight[2])
