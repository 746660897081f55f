"""One registry per extension point: input formats, kernels, additive sums."""

from __future__ import annotations

import numpy as np
import pytest
from cg_helpers import ListSource, make_snapshot

from granular_cg.cg import kernels
from granular_cg.cg.engine import CoarseGrain, coarse_grain
from granular_cg.cg.kernels import FAMILIES, Kernel
from granular_cg.cg.layout import LAYOUT, PARTICLE, SUMS, Sum, SumsLayout
from granular_cg.cli.coarse_grain import coarse_grain as cg_command
from granular_cg.errors import InputError
from granular_cg.io import formats
from granular_cg.io.formats.lammps import LammpsDumpSource
from granular_cg.io.recognize import kind_of
from granular_cg.io.snapshot import TypeMap
from granular_cg.io.stream import open_source

# ------------------------------------------------------------------ input formats


def test_registry_holds_the_builtin_formats_in_detection_order():
    assert formats.names()[:3] == ["lammps", "mercury", "mdanalysis"]
    for fmt in formats.registry().values():
        assert fmt.summary and callable(fmt.can_open) and callable(fmt.open)


def test_cli_offers_exactly_the_registered_formats_and_their_options():
    params = {p.name: p for p in cg_command.params}
    assert list(params["fmt"].type.choices) == ["auto", *formats.names()]
    for opt in formats.reader_options():
        assert opt.name in params, opt.flag


def test_an_option_of_another_format_is_refused_by_name():
    lammps = formats.get("lammps")
    with pytest.raises(InputError, match="--topology applies to mdanalysis input"):
        formats.select_options(lammps, {"topology": "conf.gro"})
    assert formats.select_options(formats.get("mercury"), {"restart": "auto"}) == {}


def test_unknown_format_names_the_known_ones():
    with pytest.raises(InputError, match="expected one of auto, lammps, mercury"):
        formats.get("gsd")


def _toy_format() -> formats.DumpFormat:
    """A plug-in format: 'GRAN' text files of 'id type x y z vx vy vz r m' rows."""

    class ToySource(LammpsDumpSource):
        format = "toy"

    def can_open(path: str) -> bool:
        with open(path, "rb") as f:
            return f.read(4) == b"GRAN"

    def open_toy(request: formats.OpenRequest) -> ToySource:
        # the toy files are LAMMPS dumps behind a 4-byte tag: reuse that reader's index
        lammps = formats.get("lammps").open(request)
        return ToySource(lammps.refs, layout=None, manifest=None, inputs=request.files,
                         type_map=TypeMap({"1": (1,)}, boundary=()))

    return formats.DumpFormat("toy", "tagged test dumps", can_open, open_toy, priority=5)


def test_a_new_format_is_one_registration(tmp_path, monkeypatch):
    registry = {"toy": _toy_format(), **formats.registry()}
    monkeypatch.setattr(formats, "_registry", registry)
    path = tmp_path / "run.gran"
    path.write_text("GRAN\nITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                    "ITEM: BOX BOUNDS pp pp ff\n0 4\n0 4\n0 4\n"
                    "ITEM: ATOMS id type x y z vx vy vz radius mass\n1 1 1 1 1 0 0 0 0.5 1\n")
    assert kind_of(str(path)) == "toy"
    src = open_source([str(path)], dt=1.0, format="auto")
    assert src.format == "toy" and len(src) == 1
    assert src.first().mass[0] == 1.0 and src.type_map.species == {"1": (1,)}


# ------------------------------------------------------------------ kernels


def test_kernel_table_ids_are_unique_and_the_cli_reads_it():
    ids = [k for f in FAMILIES.values() for k in (f.kid, f.kid_1d)]
    assert len(ids) == len(set(ids))
    params = {p.name: p for p in cg_command.params}
    assert list(params["kernel"].type.choices) == list(FAMILIES)
    for name, fam in FAMILIES.items():
        k = Kernel.make(name, w=0.5)
        assert k.cutoff == pytest.approx(fam.cutoff_per_w * 0.5)
        assert k.kid_for("exact") == fam.kid and k.kid_for("kernel1d") == fam.kid_1d


@pytest.mark.parametrize("fn", ["psi3", "psi2", "psi1", "cdf1", "icdf1"])
def test_an_unknown_kernel_id_raises_instead_of_falling_through(fn):
    unknown = 1 + max(k for f in FAMILIES.values() for k in (f.kid, f.kid_1d))
    with pytest.raises(ValueError, match="unknown kernel id"):
        getattr(kernels, fn)(0.1, unknown, 1.0)


def test_unknown_kernel_and_averaging_raise():
    with pytest.raises(ValueError, match="unknown kernel"):
        Kernel.make("epanechnikov", w=1.0)
    with pytest.raises(ValueError, match="unknown averaging"):
        Kernel.make("lucy", w=1.0).kid_for("kernel2d")


def test_unit_integral_of_every_kernel_marginal():
    for name in FAMILIES:
        k = Kernel.make(name, w=0.4)
        for kid in (k.kid_for("exact"), k.kid_for("kernel1d")):
            assert kernels.cdf1(k.cutoff, kid, k.cutoff) == pytest.approx(1.0, abs=1e-12)
            z = np.linspace(-k.cutoff, k.cutoff, 20001)
            vals = np.array([kernels.psi1(v, kid, k.cutoff) for v in z])
            assert np.trapezoid(vals, z) == pytest.approx(1.0, abs=1e-4)


# ------------------------------------------------------------------ additive sums


def test_layout_offsets_are_contiguous_and_particle_sums_come_first():
    start = 0
    for s in SUMS:
        assert LAYOUT[s.name] == slice(start, start + s.size)
        start += s.size
    assert LAYOUT.ncomp == start
    assert LAYOUT.n_particle == sum(s.size for s in SUMS if s.kind == PARTICLE)
    with pytest.raises(ValueError, match="particle sums first"):
        SumsLayout((SUMS[-1], *SUMS[:-1]))


def kinetic_energy(snap, _):
    return 0.5 * snap.mass * (snap.v ** 2).sum(axis=1)


def test_a_new_particle_field_is_one_table_entry():
    """An extra particle sum flows through the engine to a field of its own, and its
    domain integral is the total kinetic energy (exact for stattype Z with cell values)."""
    extra = Sum("kinetic_energy", 1, PARTICLE, "sum_i m_i |v_i|^2/2 psi_i", "",
                "kinetic_energy_density", kinetic_energy)
    particle = [s for s in SUMS if s.kind == PARTICLE]
    layout = SumsLayout((*particle, extra, *[s for s in SUMS if s.kind != PARTICLE]))
    rng = np.random.default_rng(4)
    x = rng.uniform((0, 0, 1), (4, 3, 4), (30, 3))
    v = rng.normal(size=(30, 3))
    snap = make_snapshot(x, v=v, types=1)
    cg = CoarseGrain(Kernel.make("lucy", w=0.3), "Z", n=50, ranges=(None, None, (0, 5)),
                     values="cell", layout=layout)
    ds = coarse_grain(ListSource([snap]), cg)
    field = ds["kinetic_energy_density"].sel(species="bulk").isel(time=0)
    total = float(field.sum()) * 0.1 * 4 * 3
    assert total == pytest.approx(float(kinetic_energy(snap, None).sum()), rel=1e-12)
    assert ds["kinetic_energy_density"].attrs["definition"].startswith("sum_i m_i")
    # the stock fields are unchanged by the extra slot
    ref = coarse_grain(ListSource([snap]), CoarseGrain(cg.kernel, "Z", n=50,
                                                       ranges=(None, None, (0, 5)),
                                                       values="cell"))
    assert np.array_equal(ds["density"].values, ref["density"].values)


def test_fields_selects_the_written_fields():
    from granular_cg.cg.api import config

    snap = make_snapshot([[1.0, 1.0, 2.0], [2.0, 2.0, 3.0]], types=1)
    cg = config(stattype="Z", n=10, fields=["density", "stress"])
    ds = coarse_grain(ListSource([snap]), cg)
    assert sorted(ds.data_vars) == ["density", "stress"]
    with pytest.raises(ValueError, match=r"unknown field\(s\) \['densty'\]"):
        config(fields=["densty"])


def test_a_plugin_format_is_found_by_its_entry_point(tmp_path, monkeypatch):
    """A distribution outside granflow registers a format under granflow.formats; the
    registry finds it from the dist-info folders on sys.path, as importlib.metadata does."""
    import importlib.metadata
    import sys

    (tmp_path / "myformat.py").write_text(
        "from granular_cg.io.formats import DumpFormat\n"
        "FMT = DumpFormat('my-format', 'a test format', lambda path: path.endswith('.my'),\n"
        "                 lambda request, **options: None, priority=90)\n")
    info = tmp_path / "my_format-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: my-format\nVersion: 1.0\n")
    (info / "entry_points.txt").write_text("[console_scripts]\nmy = myformat:main\n\n"
                                           "[granflow.formats]\nmy-format = myformat:FMT\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setattr(formats, "_registry", None)
    want = sorted((e.name, e.value) for e in
                  importlib.metadata.entry_points(group=formats.ENTRY_POINT_GROUP))
    assert sorted(formats.entry_points(formats.ENTRY_POINT_GROUP)) == want
    assert want == [("my-format", "myformat:FMT")]
    assert formats.get("my-format").summary == "a test format"
    assert formats.detect(str(tmp_path / "x.my")).name == "my-format"
    assert "importlib.metadata" in sys.modules  # (this test imported it, not the scan)
