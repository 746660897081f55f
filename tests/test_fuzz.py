"""Property-based fuzzing of the readers and the CLI (hypothesis).

Damage a tiny real-format run (dumps, contact dumps, .gz, manifest, fields NetCDF, friction
JSON) at random: truncation, byte flips, non-finite values, dropped columns, reordered
columns, shuffled files. The property, for every command that reads them: exit 0 or exit 2
with a message naming the file, never a traceback, never a changed input, never a partial
or temporary output left behind; and where the damage is recoverable (reordered columns,
files given out of order) the fields equal those of the unbroken run.

CI runs a fixed budget (derandomized examples, a few minutes at most); set
``GRANFLOW_FUZZ_EXAMPLES`` for a longer hunt by hand.
"""

from __future__ import annotations

import gzip
import os
import shutil
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from click.testing import CliRunner
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from granular_cg.cli.main import cli

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from synthetic import write_synthetic_run  # noqa: E402

EXAMPLES = int(os.environ.get("GRANFLOW_FUZZ_EXAMPLES", "0"))
FUZZ = settings(max_examples=EXAMPLES or 25, derandomize=not EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow])
CG = ["--stattype", "Z", "--n", "10", "--z", "-2", "12", "--tmin", "0", "--tmax", "1e9",
      "-q"]


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    root = tmp_path_factory.mktemp("fuzz")
    write_synthetic_run(root / "run", 60, 3)
    out = root / "good.nc"
    res = _cli("coarse-grain", root / "run" / "dump.*", "-o", out, *CG)
    assert res.exit_code == 0, res.output
    res = _cli("fit-closure", "segregation", out, "-o", root / "good.json", "-q")
    assert res.exit_code == 0, res.output
    return root


def _cli(*args):
    return CliRunner().invoke(cli, [str(a) for a in args])


def _copy(pristine: Path) -> Path:
    work = Path(tempfile.mkdtemp(dir=pristine))
    shutil.copytree(pristine / "run", work / "run")
    return work


def _snapshot(directory: Path) -> dict[Path, bytes]:
    return {p: p.read_bytes() for p in sorted(directory.rglob("*")) if p.is_file()}


def _check(res, work: Path, inputs: dict[Path, bytes], output: Path) -> None:
    """The contract: exit 0 or 2, no traceback, inputs unchanged, all-or-nothing output."""
    assert res.exit_code in (0, 2), (res.exit_code, res.output)
    assert res.exception is None or isinstance(res.exception, SystemExit), res.output
    assert "Traceback" not in res.output
    assert _snapshot(work / "run") == inputs, "an input was changed"
    assert not list(output.parent.glob(f".{output.name}*")), "a temporary output was left"
    if res.exit_code == 2:
        last = res.output.strip().splitlines()[-1]  # warnings on the data may come first
        assert last.startswith("Error: ") and not output.exists(), res.output
        assert any(part in res.output for part in (str(work), "run/", "dump", "contacts",
                                                   "manifest", output.name)), res.output
    else:
        assert output.exists()


def _damage(data: bytes, kind: str, at: float, value: int) -> bytes:
    pos = int(at * max(len(data) - 1, 1))
    if kind == "truncate":
        return data[:pos]
    if kind == "flip":
        return data[:pos] + bytes([value]) + data[pos + 1:]
    if kind == "nonfinite":  # replace the number at pos by nan or inf
        lines = data.split(b"\n")
        row = next((k for k in range(len(lines) - 1, -1, -1)
                    if sum(len(x) + 1 for x in lines[:k]) <= pos), 0)
        tokens = lines[row].split()
        if len(tokens) > 2 and not lines[row].startswith(b"ITEM"):
            tokens[value % len(tokens)] = b"nan" if value % 2 else b"-inf"
            lines[row] = b" ".join(tokens)
        return b"\n".join(lines)
    if kind == "drop_column":
        lines = data.split(b"\n")
        out, cols, k = [], None, None
        for line in lines:
            if line.startswith(b"ITEM: ATOMS") or line.startswith(b"ITEM: ENTRIES"):
                words = line.split()
                cols = len(words) - 2
                k = value % cols
                out.append(b" ".join(words[:2 + k] + words[3 + k:]))
            elif line.startswith(b"ITEM") or cols is None or len(line.split()) != cols:
                out.append(line)
                if line.startswith(b"ITEM"):
                    pass
            else:
                words = line.split()
                out.append(b" ".join(words[:k] + words[k + 1:]))
        return b"\n".join(out)
    raise AssertionError(kind)


DAMAGE = st.sampled_from(["truncate", "flip", "nonfinite", "drop_column"])
TARGET = st.sampled_from(["dump", "contacts", "manifest", "dump.gz"])


@FUZZ
@given(target=TARGET, kind=DAMAGE, at=st.floats(0, 1), value=st.integers(0, 255),
       snap=st.integers(0, 2))
def test_damaged_runs_give_exit_2_or_correct_fields(pristine, target, kind, at, value, snap):
    work = _copy(pristine)
    run = work / "run"
    steps = sorted(int(p.suffix[1:]) for p in run.glob("dump.*"))
    if target == "manifest":
        path = run / "manifest.json"
    else:
        path = run / f"{target.split('.')[0]}.{steps[snap]}"
    data = path.read_bytes()
    if target == "dump.gz":
        gz = path.with_name(path.name + ".gz")
        gz.write_bytes(_damage(gzip.compress(data), kind if kind != "drop_column" else
                               "flip", at, value))
        path.unlink()
    else:
        path.write_bytes(_damage(data, kind, at, value))
    inputs = _snapshot(run)
    out = work / "out" / "fields.nc"
    res = _cli("coarse-grain", run / "dump.*", "-o", out, *CG)
    _check(res, work, inputs, out)
    damaged = gz if target == "dump.gz" else path
    res = _cli("info", damaged)  # describes or refuses, never a traceback
    assert res.exit_code in (0, 2) and (res.exception is None
                                        or isinstance(res.exception, SystemExit)), res.output
    assert _snapshot(run) == inputs
    shutil.rmtree(work)


@FUZZ
@given(order=st.permutations(range(10)), files=st.permutations(range(3)))
def test_reordered_columns_and_files_give_the_same_fields(pristine, order, files):
    work = _copy(pristine)
    run = work / "run"
    for path in run.glob("dump.*"):
        lines = path.read_text().splitlines()
        out = []
        for line in lines:
            words = line.split()
            if line.startswith("ITEM: ATOMS"):
                out.append(" ".join(words[:2] + [words[2 + k] for k in order]))
            elif len(words) == 10 and not line.startswith("ITEM"):
                out.append(" ".join(words[k] for k in order))
            else:
                out.append(line)
        path.write_text("\n".join(out) + "\n")
    paths = sorted(run.glob("dump.*"), key=lambda p: int(p.suffix[1:]))
    listing = work / "list.txt"
    listing.write_text("\n".join(str(paths[k]) for k in files) + "\n")
    inputs = _snapshot(run)
    target = work / "fields.nc"
    res = _cli("coarse-grain", f"@{listing}", "-o", target, *CG)
    _check(res, work, inputs, target)
    assert res.exit_code == 0, res.output
    with xr.open_dataset(pristine / "good.nc") as a, xr.open_dataset(target) as b:
        for name in ("density", "stress", "velocity"):
            np.testing.assert_allclose(b[name].values, a[name].values, rtol=1e-12, atol=1e-12,
                                       equal_nan=True)
    shutil.rmtree(work)


@FUZZ
@given(kind=st.sampled_from(["truncate", "flip"]), at=st.floats(0, 1),
       value=st.integers(0, 255), which=st.sampled_from(["fields", "friction"]))
def test_damaged_fields_and_json_inputs(pristine, kind, at, value, which):
    work = _copy(pristine)
    out = work / "out" / "result.json"
    if which == "fields":
        path = work / "run" / "fields.nc"
        path.write_bytes(_damage((pristine / "good.nc").read_bytes(), kind, at, value))
        args = ["fit-closure", "segregation", path, "-o", out, "-q"]
    else:
        path = work / "run" / "law.json"
        law = (b'{"delta1": 17.56, "delta2": 32.26, "A": 3.84, "beta": 0.19, '
               b'"gamma": 0.045, "d": 1.0}')
        path.write_bytes(_damage(law, kind, at, value))
        out = out.with_suffix(".nc")
        args = ["solve", "shallow", "--froude", "2", "--bc", "0.7", "--friction", path,
                "-o", out, "-q"]
    inputs = _snapshot(work / "run")
    res = _cli(*args)
    _check(res, work, inputs, out)
    shutil.rmtree(work)
