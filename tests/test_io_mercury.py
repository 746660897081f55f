"""MercuryDPM .data/.fstat/.restart fixtures written by hand from the format description,
checked against the equivalent LAMMPS dumps: same snapshots, same contacts, same fields."""

from __future__ import annotations

import math

import numpy as np
import pytest
from test_io_fixtures import contact_text, write

from granular_cg.errors import InputError
from granular_cg.io.stream import open_source

LO, HI = np.array([0.0, 0.0, -1.0]), np.array([4.0, 3.0, 5.0])
RHO = [2.0, 3.0]  # species 0, 1


def _system(seed: int):
    """6 particles: indices 0-4 flowing (species 0/1), index 5 fixed (base, species 0).

    Contacts: 0-1 (both free), 2-5 (free on fixed), 3-4 across the periodic x face.
    """
    rng = np.random.default_rng(seed)
    radius = np.array([0.5, 0.5, 0.6, 0.5, 0.6, 0.5])
    species = np.array([0, 0, 1, 0, 1, 0])
    x = np.array([[1.0, 1.0, 1.0], [1.95, 1.0, 1.0], [2.5, 2.0, 1.0],
                  [0.3, 1.5, 2.0], [3.35, 1.5, 2.1], [2.5, 2.0, -0.05]])
    x[:5] += rng.normal(0, 0.01, (5, 3))
    v = rng.normal(size=(6, 3))
    v[5] = 0.0
    pairs = [(0, 1), (2, 5), (3, 4)]
    forces = {}
    for i, j in pairs:
        rij = x[i] - x[j]
        rij[0] -= (HI[0] - LO[0]) * round(rij[0] / (HI[0] - LO[0]))
        n = rij / np.linalg.norm(rij)
        t = np.cross(n, [0.0, 0.0, 1.0]) if abs(n[2]) < 0.9 else np.cross(n, [1.0, 0, 0])
        t /= np.linalg.norm(t)
        forces[(i, j)] = (rng.uniform(1, 2), rng.uniform(0, 0.5), n, t, rij)
    return radius, species, x, v, forces


def _num(v) -> str:
    return repr(float(v))


def _data_block(time, radius, species, x, v) -> str:
    head = f"{len(x)} {_num(time)} " + " ".join(_num(a) for a in [*LO, *HI]) + "\n"
    rows = [" ".join([*(_num(a) for a in x[k]), *(_num(a) for a in v[k]), _num(radius[k]),
                      "0", "0", "0", "0.1", "0.2", "0.3", str(species[k])])
            for k in range(len(x))]
    return head + "\n".join(rows) + "\n"


def _fstat_block(time, radius, x, forces, ghost_index=None) -> str:
    """Lines for each non-fixed side; 3-4 crosses the x face: its partner is a ghost."""
    out = [f"# {_num(time)} 0", "# 0 0 -1 4 3 5", "# "]
    for (i, j), (fn, ft, n, t, rij) in forces.items():
        dist = float(np.linalg.norm(rij))
        delta = radius[i] + radius[j] - dist
        for a, b, sign in ((i, j, 1.0), (j, i, -1.0)):
            if a == 5:  # fixed particles write no line
                continue
            c = x[a] - (radius[a] - delta / 2) * sign * n
            partner = b if not (ghost_index and (i, j) == (3, 4)) else ghost_index[a]
            out.append(" ".join([_num(time), str(a), str(partner), *(_num(q) for q in c),
                                 _num(delta), "0", _num(fn), _num(ft),
                                 *(_num(q) for q in sign * n), *(_num(q) for q in sign * t)]))
    out.append(f"{_num(time)} 1 -1 1.9 1 0.5 0.01 0 0.3 0 0 0 1 1 0 0")  # a wall contact
    return "\n".join(out) + "\n"


RESTART = """restart_version 1.0 name chute
dataFile name chute.data fileType ONE_FILE saveCount 1 counter 2 nextSavedTimeStep 0
xMin 0 xMax 4 yMin 0 yMax 3 zMin -1 zMax 5
timeStep 0.001 time 0.2 ntimeSteps 200 timeMax 0.2
systemDimensions 3 particleDimensions 3 gravity 0.438 0 -0.899
Species 2
LinearViscoelasticSlidingFrictionSpecies id 0 density 2 stiffness 1000 dissipation 1
LinearViscoelasticSlidingFrictionSpecies id 1 density 3 stiffness 1000 dissipation 1
Walls 1
InfiniteWall id 0 normal 0 0 -1 position 0 0 0
Boundaries 1
PeriodicBoundary id 0 normal 1 0 0 scaleFactor 1 distanceLeft 0 distanceRight 4 shift 4 0 0
Particles 6
BaseParticle id 0 indSpecies 0 position 1 1 1 radius 0.5 invMass 1
BaseParticle id 1 indSpecies 0 position 2 1 1 radius 0.5 invMass 1
BaseParticle id 2 indSpecies 1 position 2.5 2 1 radius 0.6 invMass 1
BaseParticle id 3 indSpecies 0 position 0.3 1.5 2 radius 0.5 invMass 1
BaseParticle id 4 indSpecies 1 position 3.35 1.5 2.1 radius 0.6 invMass 1
BaseParticle id 5 indSpecies 0 position 2.5 2 -0.05 radius 0.5 invMass 0
Interactions 0
"""


@pytest.fixture
def mercury_run(tmp_path):
    systems = [_system(1), _system(2)]
    times = [0.1, 0.2]
    data = "".join(_data_block(t, *s[:4]) for t, s in zip(times, systems, strict=True))
    ghosts = {3: 6, 4: 7}  # ghost partner indices (beyond the 6 real particles)
    fstat = "".join(_fstat_block(t, s[0], s[2], s[4], ghosts)
                    for t, s in zip(times, systems, strict=True))
    write(tmp_path / "chute.data", data)
    write(tmp_path / "chute.fstat", fstat)
    write(tmp_path / "chute.restart", RESTART)
    return tmp_path, systems, times


def _lammps_equivalent(tmp_path, systems, times):
    """The same snapshots as LAMMPS dumps: ids 1.., types species+1, base type 3."""
    d = tmp_path / "lammps"
    d.mkdir()
    for step, ((radius, species, x, v, forces), t) in enumerate(zip(systems, times,
                                                                     strict=True)):
        types = species + 1
        types[5] = 3
        mass = np.array(RHO)[species] * 4 / 3 * math.pi * radius**3
        head = (f"ITEM: TIMESTEP\n{step}\nITEM: TIME\n{t!r}\nITEM: NUMBER OF ATOMS\n6\n"
                "ITEM: BOX BOUNDS pp pp ff\n" + "".join(f"{LO[k]} {HI[k]}\n" for k in range(3))
                + "ITEM: ATOMS id type radius mass x y z vx vy vz\n")
        rows = [" ".join([str(k + 1), str(types[k]), _num(radius[k]), _num(mass[k]),
                          *(_num(a) for a in x[k]), *(_num(a) for a in v[k])])
                for k in range(6)]
        write(d / f"dump.{step}", head + "\n".join(rows) + "\n")
        crow = [[i + 1, j + 1, *(fn * n + ft * tt)] for (i, j), (fn, ft, n, tt, _) in
                forces.items()]
        write(d / f"contacts.{step}", contact_text(step, ["id1", "id2", "fx", "fy", "fz"],
                                                   np.array(crow, dtype=float)))
    return open_source([str(d / "dump.*")], manifest=None, species_types="1:1,2:2",
                       boundary_types="3")


def test_snapshots_match_the_lammps_equivalent(mercury_run):
    tmp_path, systems, times = mercury_run
    with pytest.warns(UserWarning, match="particle-wall contacts"):
        src = open_source([str(tmp_path / "chute.data")])
        snaps = list(src)
    assert src.format == "mercury" and len(src) == 2
    assert src.type_map.boundary == (0,) and src.type_map.species == {"1": (1,), "2": (2,)}
    assert src.type_map.intrinsic_density == {"1": 2.0, "2": 3.0}
    assert src.gravity == (0.438, 0.0, -0.899)
    lmp = list(_lammps_equivalent(tmp_path, systems, times))
    for m, ref, (*_, forces) in zip(snaps, lmp, systems, strict=True):
        assert m.periodic == (True, False, False)
        assert np.array_equal(m.box_lo, LO) and np.array_equal(m.box_hi, HI)
        assert np.array_equal(m.x, ref.x) and np.array_equal(m.v, ref.v)
        assert np.array_equal(m.radius, ref.radius)
        assert np.allclose(m.mass, ref.mass, rtol=1e-15)
        assert m.types.tolist() == [1, 1, 2, 1, 2, 0]
        got = {tuple(sorted((int(a), int(b)))): (int(a), f) for a, b, f in
               zip(m.contacts.id1, m.contacts.id2, m.contacts.force, strict=True)}
        assert set(got) == {(0, 1), (2, 5), (3, 4)}  # once each, ghost 6/7 mapped to 4/3
        for (i, j), (fn, ft, n, t, _) in forces.items():
            first, f = got[(i, j)]
            expect = fn * n + ft * t
            assert np.allclose(f, expect if first == i else -expect, rtol=1e-12, atol=1e-14)


def test_density_field_equals_the_lammps_one(mercury_run):
    """The same field from both readers (the engine consumes either source alike)."""
    engine = pytest.importorskip("granular_cg.cg.engine")
    from granular_cg.cg.kernels import Kernel

    tmp_path, systems, times = mercury_run
    with pytest.warns(UserWarning):
        src = open_source([str(tmp_path / "chute.data")], species_types="1:1,2:2",
                          boundary_types="0")
    lmp = _lammps_equivalent(tmp_path, systems, times)
    cg = engine.CoarseGrain(Kernel.make("lucy", w=0.5), stattype="Z", n=20)
    a = engine.coarse_grain(src, cg)  # the wall-contact warning was given once, above
    b = engine.coarse_grain(lmp, cg)
    for name in ("density", "momentum_density", "contact_stress"):
        assert np.allclose(a[name].values, b[name].values, rtol=1e-12, atol=1e-14), name
    assert float(abs(b["contact_stress"]).max()) > 0


def test_bad_mercury_input(tmp_path, mercury_run):
    run, systems, times = mercury_run
    text = (run / "chute.data").read_text().split("\n")
    write(tmp_path / "short.data", "\n".join(text[:5]) + "\n")
    with pytest.raises(InputError, match="announces 6 particles, the file ends after 4"):
        open_source([str(tmp_path / "short.data")], boundary_types="none")
    write(tmp_path / "twod.data", "2 0.1 0 0 1 1\n0 0 0 0 0 0 0.5 0\n0 0 0 0 0 0 0.5 0\n")
    with pytest.raises(InputError, match="expected 8"):
        open_source([str(tmp_path / "twod.data")], boundary_types="none")
    (run / "chute.fstat").write_text((run / "chute.fstat").read_text().replace(
        "# 0.2 0", "# 0.3 0"))
    with pytest.raises(InputError, match="fstat block at time 0.3 has no .data snapshot"):
        open_source([str(run / "chute.data")])
    (run / "chute.restart").unlink()
    (run / "chute.fstat").unlink()
    with pytest.raises(InputError, match="no density for species"):
        open_source([str(run / "chute.data")], boundary_types="none").first()
    src = open_source([str(run / "chute.data")], boundary_types="none", density=2.5)
    assert np.allclose(src.first().mass, 2.5 * 4 / 3 * math.pi * systems[0][0] ** 3)
    with pytest.raises(InputError, match="no boundary types known"):
        _ = open_source([str(run / "chute.data")], density=2.5).type_map
