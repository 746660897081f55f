"""Runs granflow did not write: small decks in tests/decks written the way LAMMPS and LIGGGHTS
users write them (2D and 3D, gravity along y, z or x, a frozen base by type or by id, a
floor wall), read without any manifest and checked against balance laws: the fields' mass
integral is the mass of the flow, and the boundary (base or wall) traction carries the
weight normal to the base."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from dem_helpers import run_deck
from test_cli_manners import invoke

from granular_cg.cg.plot import panels
from granular_cg.dem import liggghts

pytestmark = pytest.mark.lammps


def _tilted(theta_deg: float, normal: int, down: int) -> tuple[float, float, float]:
    """Unit gravity tilted by theta from -normal towards +down."""
    g = [0.0, 0.0, 0.0]
    g[normal] = -math.cos(math.radians(theta_deg))
    g[down] = math.sin(math.radians(theta_deg))
    return g[0], g[1], g[2]


@dataclass(frozen=True)
class Deck:
    """A deck and the options a user passes to read its output."""

    name: str
    gravity: tuple[float, float, float]
    options: tuple[str, ...]
    base_type: int | None = None  # None: the base is the particles at rest
    engine: str = "lammps"
    frame: tuple[str, ...] = ()  # instead of --gravity, e.g. --theta 24 --normal-axis z

    @property
    def normal(self) -> int:
        return int(np.argmax(np.abs(self.gravity)))

    def args(self) -> list[str]:
        frame = self.frame or ("--gravity", *(f"{c:.7f}" for c in self.gravity))
        return ["--species-types", "1:1,2:2", *frame, *self.options, "-q"]


CHUTE_2D = Deck("chute2d.in", _tilted(20, 1, 0),
                ("--boundary-types", "3", "--contact-columns", "lammps-pair-local",
                 "--dt", "0.0005"), base_type=3)
DECKS_3D = {
    "wall": Deck("wall_chute.in", _tilted(24, 2, 0),
                 ("--boundary-types", "none", "--wall-fix", "floor",
                  "--contact-columns", "lammps-pair-local", "--dt", "0.001"),
                 frame=("--theta", "24")),  # fix gravity ... chute 24 means the same
    "x_normal": Deck("x_chute.in", _tilted(24, 0, 1),
                     ("--boundary-types", "none", "--boundary-ids", "static",
                      "--contact-columns", "lammps-pair-local", "--dt", "0.001")),
    "liggghts": Deck("liggghts_chute.in", _tilted(24, 2, 0),
                     ("--boundary-types", "3", "--contact-columns", "liggghts:pos,id,force",
                      "--dt", "0.001"), base_type=3, engine="liggghts"),
}


def _flow_mass(run: Path, deck: Deck) -> float:
    """The mass of the flowing particles in the last dump (the base: its type, or at rest)."""
    last = max(run.glob("dump.*"), key=lambda p: int(p.suffix[1:]))
    a = np.loadtxt(last, skiprows=9)
    base = (a[:, 1] == deck.base_type) if deck.base_type else ~np.any(a[:, 7:10], axis=1)
    return float(a[~base, 3].sum())


def _coarse_grain(run: Path, deck: Deck, out: Path, *extra: str) -> xr.Dataset:
    res = invoke("coarse-grain", str(run / "dump.*"), *deck.args(), *extra, "-o", str(out))
    assert res.exit_code == 0, res.output
    return xr.load_dataset(out)


def _weight_balance(fields: xr.Dataset, mass: float, g: np.ndarray, axis: int) -> float:
    """(boundary traction along ``axis``, integrated over the domain) / (weight along it);
    the grid spans the domain in equal cells, so the integral is the mean times its size."""
    lo, hi = np.array(fields.attrs["range_lo"]), np.array(fields.attrs["range_hi"])
    dims = 2 if fields.attrs["dimension"] == 2 else 3
    size = float(np.prod((hi - lo)[:dims]))
    bt = fields.boundary_traction.sel(species="bulk")
    mean = bt.mean([d for d in bt.dims if d != "i"]).values
    return -float(mean[axis]) * size / (mass * g[axis])


# ---------------------------------------------------------------------------------------
# the 2D bidisperse chute (discs 0.4 and 0.6, gravity in -y tilted by 20 degrees)
# ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def chute2d(tmp_path_factory):
    return run_deck(tmp_path_factory, CHUTE_2D.name)


@pytest.fixture(scope="module")
def profile2d(chute2d):
    """The steady profile along y (t = 10..20), with its figure."""
    out = chute2d / "profile.nc"
    fields = _coarse_grain(chute2d, CHUTE_2D, out, "--stattype", "Y", "--n", "60",
                           "--w", "0.25", "--tmin", "10", "--plot", str(chute2d / "p.png"))
    return out, fields


def _bulk(fields: xr.Dataset) -> xr.Dataset:
    return fields.isel(time=0).sel(species="bulk")


def test_2d_run_is_detected_and_its_mass_conserved(chute2d, profile2d):
    fields = profile2d[1]
    bulk = _bulk(fields)
    assert fields.attrs["dimension"] == 2
    assert "dimension 2" in fields.attrs["dimension_source"]
    dy = float(bulk.y[1] - bulk.y[0])
    mass = float(bulk.density.sum()) * dy * 20.0  # per unit area, times the length 20
    assert mass == pytest.approx(_flow_mass(chute2d, CHUTE_2D), rel=1e-3)


def test_2d_bulk_area_fraction_is_near_0_8(profile2d):
    bulk = _bulk(profile2d[1])
    dense = bulk.volume_fraction.sel(y=slice(1.0, 4.0))
    assert 0.75 < float(dense.mean()) < 0.85


def test_2d_sigma_yy_is_lithostatic_and_the_base_carries_the_weight(chute2d, profile2d):
    fields = profile2d[1]
    bulk = _bulk(fields)
    g = np.array(fields.attrs["gravity"])
    dy = float(bulk.y[1] - bulk.y[0])
    weight_above = np.cumsum((bulk.density.values * -g[1])[::-1])[::-1] * dy
    syy = bulk.stress.sel(i="y", j="y").values
    mass = _flow_mass(chute2d, CHUTE_2D)
    base = mass * -g[1] / 20.0  # weight per unit length
    dense = (bulk.y.values > 0.8) & (bulk.y.values < 4.5)
    assert np.max(np.abs(syy - weight_above)[dense]) < 0.06 * base
    assert float(syy[bulk.y.values > 0.5][0]) == pytest.approx(base, rel=0.1)
    assert _weight_balance(fields, mass, g, 1) == pytest.approx(1, abs=0.04)
    # the shear stress carries the downslope weight (compression-positive: sigma_xy < 0)
    sxy = bulk.stress.sel(i="x", j="y").values
    shear_above = np.cumsum((bulk.density.values * g[0])[::-1])[::-1] * dy
    assert np.max(np.abs(sxy + shear_above)[dense]) < 0.06 * base


def test_2d_plot_draws_sigma_yy_and_sigma_xy(chute2d, profile2d):
    assert (chute2d / "p.png").stat().st_size > 10_000
    labels = [p[2] for p in panels(profile2d[1])]
    assert r"$\sigma_{yy}$ (compression $+$)" in labels and r"$\sigma_{xy}$" in labels
    assert labels[0].startswith("area fraction")


def test_2d_segregation_from_the_dumps(chute2d, profile2d, tmp_path):
    out = tmp_path / "seg.json"
    res = invoke("fit-closure", "segregation", str(profile2d[0]), "--dumps",
                 str(chute2d / "dump.*"), "--species-types", "1:1,2:2", "--boundary-types",
                 "3", "--dt", "0.0005", "--tmin", "10", "-q", "-o", str(out))
    assert res.exit_code == 0, res.output
    report = json.loads(out.read_text())
    assert report["theta_deg"] == pytest.approx(20.0, abs=1e-4)
    assert report["D_com_species"]["2"]["n"] == 81  # every dump of t = 10..20
    assert abs(report["D_com"]) < 0.2  # large discs 0.6 barely above the small after t = 20
    assert report["D_com"] == pytest.approx(report["D_com_fields"], abs=0.02)
    # no manifest: the size ratio comes from the discs themselves (0.6 / 0.4)
    assert report["size_ratio"] == pytest.approx(1.5, rel=1e-9)


# ---------------------------------------------------------------------------------------
# 3D chutes: a floor wall (gravity along -z), a base normal to x, a LIGGGHTS deck
# ---------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def runs3d(tmp_path_factory):
    """key -> (deck, run folder), each deck run once, when a test first asks for it."""
    done: dict[str, Path] = {}

    def get(key: str) -> tuple[Deck, Path]:
        deck = DECKS_3D[key]
        if deck.engine == "liggghts" and not Path(liggghts.DEFAULT_BINARY).is_file():
            pytest.skip("LIGGGHTS is not installed (apt-get install -y liggghts)")
        if key not in done:
            done[key] = run_deck(tmp_path_factory, deck.name, deck.engine)
        return deck, done[key]

    return get


@pytest.mark.parametrize("key", sorted(DECKS_3D))
def test_3d_mass_and_weight_balance(runs3d, key, tmp_path):
    deck, run = runs3d(key)
    fields = _coarse_grain(run, deck, tmp_path / "o.nc", "--stattype", "O", "--tmin", "8")
    bulk = fields.isel(time=0).sel(species="bulk")
    volume = float(np.prod(np.array(fields.attrs["range_hi"]) - fields.attrs["range_lo"]))
    mass = _flow_mass(run, deck)
    assert float(bulk.density) * volume == pytest.approx(mass, rel=1e-6)
    assert fields.attrs["dimension"] == 3
    g = np.array(deck.gravity)
    assert _weight_balance(fields, mass, g, deck.normal) == pytest.approx(1, abs=0.03)


def test_x_normal_chute_is_steady_and_its_frame_follows_gravity(runs3d, tmp_path):
    """A base normal to x: the traction carries the downslope weight too (steady flow), and
    the plot draws sigma_xx and sigma_yx."""
    deck, run = runs3d("x_normal")
    fields = _coarse_grain(run, deck, tmp_path / "x.nc", "--stattype", "X", "--n", "40",
                           "--tmin", "8")
    labels = [p[2] for p in panels(fields)]
    assert r"$\sigma_{xx}$ (compression $+$)" in labels and r"$\sigma_{yx}$" in labels
    mass = _flow_mass(run, deck)
    assert _weight_balance(fields, mass, np.array(deck.gravity), 1) == pytest.approx(1, abs=0.03)
