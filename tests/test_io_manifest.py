"""manifest.json and the --species-types / --boundary-types strings."""

from __future__ import annotations

import json

import pytest

from granular_cg.errors import InputError
from granular_cg.io import manifest as mf


def test_species_and_boundary_strings():
    assert mf.parse_species_types("1:1,2:2") == {"1": (1,), "2": (2,)}
    assert mf.parse_species_types("small:1+3, large:2") == {"small": (1, 3), "large": (2,)}
    assert mf.parse_species_types("1,2") == {"1": (1,), "2": (2,)}
    assert mf.parse_boundary_types("3") == (3,)
    assert mf.parse_boundary_types("3,4") == (3, 4) == mf.parse_boundary_types("3+4")
    assert mf.parse_boundary_types("none") == () == mf.parse_boundary_types("None")


@pytest.mark.parametrize("text, match", [
    ("1:1,1:2", "given twice"), ("a:1,b:1", "type 1 in both"), ("a:x", "atom type numbers"),
    (":1", "empty species label"), (",", "no species"),
])
def test_bad_species_strings(text, match):
    with pytest.raises(InputError, match=match):
        mf.parse_species_types(text)


def test_type_map_precedence():
    man = {"species": [{"label": "1", "types": [1], "density": 2.0},
                       {"label": "2", "types": [2], "density": 3.0}],
           "boundary": {"types": [3]}}
    tm = mf.resolve_type_map(man)
    assert tm.species == {"1": (1,), "2": (2,)} and tm.boundary == (3,)
    assert tm.intrinsic_density == {"1": 2.0, "2": 3.0}
    tm = mf.resolve_type_map(man, species_types="all:1+2", boundary_types="none")
    assert tm.species == {"all": (1, 2)} and tm.boundary == ()
    assert mf.resolve_type_map(None) is None  # boundary unknown: the caller must refuse
    tm = mf.resolve_type_map(None, boundary_types="4", present_types=[1, 4, 2, 2])
    assert tm.species == {"1": (1,), "2": (2,)} and tm.boundary == (4,)
    with pytest.raises(InputError, match="both species and boundary"):
        mf.resolve_type_map(man, boundary_types="2")


def test_load_manifest_auto_and_errors(tmp_path):
    assert mf.load_manifest("auto", beside=tmp_path) == (None, None)
    (tmp_path / "manifest.json").write_text(json.dumps({"dt": 0.5, "gravity": [1, 0, -2]}))
    man, path = mf.load_manifest("auto", beside=tmp_path)
    assert mf.manifest_dt(man) == 0.5 and mf.manifest_gravity(man) == (1.0, 0.0, -2.0)
    assert path.endswith("manifest.json")
    assert mf.manifest_dt({"derived": {"dt": 0.25}}) == 0.25
    (tmp_path / "bad.json").write_text("{not json")
    with pytest.raises(InputError, match="bad.json: not valid JSON"):
        mf.load_manifest(tmp_path / "bad.json")
    with pytest.raises(InputError, match="cannot read the manifest"):
        mf.load_manifest(tmp_path / "absent.json")


MANIFEST = {"species": [{"label": "1", "types": [1]}, {"label": "2", "types": [2]}],
            "boundary": {"types": []}, "dt": 0.001, "gravity": [0.5, 0.0, -0.866]}


@pytest.mark.parametrize("key, value, word", [
    ("dt", float("nan"), "'dt' (the time step) must be a finite positive number, got NaN"),
    ("dt", -0.001, "'dt' (the time step) must be a finite positive number, got -0.001"),
    ("dt", 0, "'dt' (the time step) must be a finite positive number, got 0"),
    ("derived", {"dt": float("inf")}, "'derived.dt' (the time step)"),
    ("gravity", [float("nan"), 0, -1], "'gravity' must be a vector of three finite numbers"),
    ("gravity", [0, -1], "'gravity' must be a vector of three finite numbers"),
    ("theta_deg", float("inf"), "'theta_deg' must be finite"),
])
def test_a_manifest_with_non_physical_values_exits_2_naming_file_and_key(tmp_path, key, value,
                                                                          word):
    from test_cli_manners import invoke, write_run

    run = write_run(tmp_path / "run", 3)[0].parent
    (run / "manifest.json").write_text(json.dumps({**MANIFEST, key: value}))
    for command in (["coarse-grain", str(run / "dump.*"), "-q", "-o", str(tmp_path / "f.nc")],
                    ["info", str(run / "dump.*")]):
        res = invoke(*command)
        assert res.exit_code == 2, res.output
        assert f"{run / 'manifest.json'}: {word}" in res.output
    assert not (tmp_path / "f.nc").exists()


def test_a_zero_gravity_vector_is_a_valid_manifest(tmp_path):
    (tmp_path / "manifest.json").write_text(json.dumps({**MANIFEST, "gravity": [0, 0, 0]}))
    man, _ = mf.load_manifest("auto", beside=tmp_path)
    assert mf.manifest_gravity(man) == (0.0, 0.0, 0.0)


def test_a_manifest_nested_too_deeply_exits_2_naming_it(tmp_path):
    from test_cli_manners import invoke, write_run

    run = write_run(tmp_path / "run", 2)[0].parent
    deep = run / "manifest.json"
    deep.write_text('{"a":' * 100_000 + "1" + "}" * 100_000)
    for args in (["coarse-grain", str(run / "dump.*"), "-q", "-o", str(tmp_path / "f.nc")],
                 ["info", str(deep)], ["run-chute", "--out", str(run), "--resume", "-q"]):
        res = invoke(*args)
        assert res.exit_code == 2, res.output
        assert f"{deep}: " in res.output and "nested too deeply" in res.output


@pytest.mark.parametrize("key, value, kind", [
    ("theta", "26", "a finite number"), ("seed", "1", "a whole number"),
    ("np", 1.5, "a whole number"), ("engine", 3, "a text"),
    ("species", [["a", 1, 0.5]], "a list of [diameter, density, volume fraction]"),
])
def test_a_resume_with_parameters_of_the_wrong_kind_exits_2_naming_them(tmp_path, key, value,
                                                                          kind):
    from test_cli_manners import invoke

    out = tmp_path / "run"
    assert invoke("run-chute", "--out", str(out), "--length", "8", "--width", "5", "--height",
                  "4", "--tc", "0.05", "--t-end", "1", "--dry-run", "-q").exit_code == 0
    man = json.loads((out / "manifest.json").read_text())
    man["parameters"][key] = value
    (out / "manifest.json").write_text(json.dumps(man))
    res = invoke("run-chute", "--out", str(out), "--resume", "--t-end", "2", "-q")
    assert res.exit_code == 2, res.output
    assert f"'parameters.{key}' is" in res.output and f"expected {kind}" in res.output
