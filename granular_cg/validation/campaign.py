"""The runs of a validation campaign whose reduced data are present (docs/validation.md).

A run is done when ``data/manifests/<run>.json`` exists (the workflow copies the manifest
once every reduced file of the run is made). Its files::

    data/steady/<run>.nc        steady depth profile (stattype Z, all fields)
    data/blocks/<run>.nc        block averages of the steady window (one frame per block)
    data/com/<run>.nc           centre-of-mass series of every snapshot
    data/segregation/<run>.json stress fractions, B^nu, D_com
    data/snapshots/<run>.nc     per-snapshot profiles (some runs only)
    data/logs/run_chute/<run>.tsv  the wall time of its DEM (Snakemake benchmark)

``data/campaign.json`` names the layout version and the campaign's settings::

    {"format": 1, "tc": 0.005, "reference_box": [20, 10], "small_box": [10, 5]}
"""

from __future__ import annotations

import csv
import json
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

import xarray as xr

from granular_cg.errors import InputError

#: version of the layout above; readers refuse other versions
DATA_FORMAT = 1


@dataclass(frozen=True)
class Run:
    """One done run of the campaign."""

    name: str
    data: Path

    def path(self, kind: str, suffix: str = ".nc") -> Path:
        return self.data / kind / f"{self.name}{suffix}"

    @cached_property
    def manifest(self) -> dict[str, Any]:
        return json.loads(self.path("manifests", ".json").read_text())

    @property
    def parameters(self) -> dict[str, Any]:
        return self.manifest["parameters"]

    @property
    def tc(self) -> float:
        return float(self.parameters["tc"])

    @property
    def size_ratio(self) -> float:
        return float(self.parameters["size_ratio"])

    @property
    def density_ratio(self) -> float:
        return float(self.parameters["density_ratio"])

    @property
    def box(self) -> tuple[float, float]:
        return float(self.parameters["length"]), float(self.parameters["width"])

    @property
    def seed(self) -> int:
        return int(self.parameters["seed"])

    @property
    def theta_deg(self) -> float:
        return float(self.manifest["theta_deg"])

    def has(self, kind: str, suffix: str = ".nc") -> bool:
        return self.path(kind, suffix).is_file()

    @cached_property
    def _loaded(self) -> dict[str, xr.Dataset]:
        return {}

    @cached_property
    def memo(self) -> dict[Any, Any]:
        """Measures computed once per run and shared by the experiments that need them."""
        return {}

    def open(self, kind: str) -> xr.Dataset:
        """The run's reduced file of ``kind``, read once (the experiments and figures ask
        for the same files many times); each caller gets its own shallow copy."""
        if kind not in self._loaded:
            path = self.path(kind)
            try:
                with xr.open_dataset(path) as ds:
                    self._loaded[kind] = ds.load()
            except (OSError, ValueError) as exc:
                raise InputError(f"cannot read reduced data ({exc})", path=str(path)) from exc
        return self._loaded[kind].copy(deep=False)

    def segregation(self) -> dict[str, Any]:
        return json.loads(self.path("segregation", ".json").read_text())

    @property
    def walled(self) -> bool:
        """A side-walled chute (Sec. 6.3.2): not a periodic run of the other experiments."""
        return bool(self.manifest.get("side_walls"))

    @property
    def minutes(self) -> float | None:
        """Wall time of the run's DEM here (Snakemake's benchmark), in minutes."""
        tsv = self.data / "logs" / "run_chute" / f"{self.name}.tsv"
        if not tsv.is_file():
            return None
        with open(tsv, newline="") as fh:
            row = next(csv.DictReader(fh, delimiter="\t"))
        return float(row["s"]) / 60.0


#: runs kept for the self-diffusivity and segregation-velocity measurements (docs/validation.md)
TRAJECTORY_PREFIX = "traj_"


class Campaign:
    """The done runs under ``root/data`` (``root`` is the validation directory)."""

    def __init__(self, root: str | Path) -> None:
        self.root = Path(root)
        self.data = self.root / "data"
        meta = self.data / "campaign.json"
        if not meta.is_file():
            raise InputError("no reduced data here: expected data/campaign.json (the layout "
                             "version and the campaign's settings)", path=str(self.root))
        try:
            info = json.loads(meta.read_text())
            found = int(info["format"])
            self.tc = float(info["tc"])
            self.reference_box = tuple(float(v) for v in info["reference_box"])
            self.small_box = tuple(float(v) for v in info["small_box"])
        except (KeyError, TypeError, ValueError, json.JSONDecodeError) as exc:
            raise InputError(f"expected format, tc, reference_box and small_box ({exc})",
                             path=str(meta)) from None
        if found != DATA_FORMAT:
            raise InputError(f"reduced data of format {found}; this granflow reads format "
                             f"{DATA_FORMAT}", path=str(meta))
        manifests = sorted((self.data / "manifests").glob("*.json"))
        self.runs = {p.stem: Run(p.stem, self.data) for p in manifests}

    def select(self, **want: Any) -> list[Run]:
        """Done runs whose settings equal ``want`` (tc, size_ratio, density_ratio, box); the
        trajectory runs (``traj_*``) are the fitting data of the segregation model with
        diffusion, so the experiments that model predicts (Table 5.1, the map, D_com) leave
        them out; the side-walled chutes are their own experiment (validation/side_walls.py)."""
        out = []
        for run in self.runs.values():
            if run.name.startswith(TRAJECTORY_PREFIX) or run.walled:
                continue
            if all(_close(getattr(run, k), v) for k, v in want.items()):
                out.append(run)
        return sorted(out, key=lambda r: r.name)


def _close(a: Any, b: Any) -> bool:
    if isinstance(a, tuple):
        return all(_close(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float | int):
        return abs(float(a) - float(b)) <= 1e-9 * max(1.0, abs(float(b)))
    return a == b
