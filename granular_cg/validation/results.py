"""Entries of ``validation/results.json``, the verdict rule, and the comparison CI makes.

``{"format": 1, "experiments": {ID: {"quantity", "thesis", "reference", "value",
"uncertainty", "units", "tc", "verdict", "note", "command"}}}``. The verdict: "agrees" when
the thesis value lies within two uncertainties of the value, or the thesis range overlaps
value +- two uncertainties (a setting without uncertainty agrees when equal); "differs"
otherwise; "no thesis value" when the thesis gives none.
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

FORMAT = 1
#: the command that regenerates results.json and the figures from the committed data
COMMAND = "granflow validate validation"


@dataclass(frozen=True)
class Entry:
    """One experiment of the report."""

    quantity: str
    thesis: float | list[float] | None
    value: float
    uncertainty: float | None
    units: str
    tc: float | None
    note: str
    reference: str | None = None
    command: str = COMMAND

    @property
    def verdict(self) -> str:
        return verdict(self.thesis, self.value, self.uncertainty)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["verdict"] = self.verdict
        return {k: _round(v) for k, v in d.items()}


def verdict(thesis: float | list[float] | None, value: float,
            uncertainty: float | None) -> str:
    if thesis is None:
        return "no thesis value"
    if not math.isfinite(value):
        return "differs"
    u = 2.0 * (uncertainty or 0.0)
    if isinstance(thesis, list | tuple):
        lo, hi = thesis
        return "agrees" if value - u <= hi and value + u >= lo else "differs"
    if uncertainty is None:
        return "agrees" if math.isclose(value, thesis, rel_tol=1e-9) else "differs"
    return "agrees" if abs(value - thesis) <= u else "differs"


def _round(v: Any, digits: int = 6) -> Any:
    """Values rounded to ``digits`` significant digits (what 'beyond rounding' means)."""
    if isinstance(v, float):
        if not math.isfinite(v):
            return None
        return float(f"{v:.{digits}g}")
    if isinstance(v, list):
        return [_round(x, digits) for x in v]
    return v


def document(entries: dict[str, Entry]) -> dict[str, Any]:
    return {"format": FORMAT,
            "experiments": {k: entries[k].to_dict() for k in sorted(entries)}}


def write(entries: dict[str, Entry], path: str | Path) -> None:
    from granular_cg.io.output import write_json

    write_json(document(entries), path)


def differences(new: dict[str, Any], old: dict[str, Any], rel: float = 1e-4) -> list[str]:
    """What differs between two results documents beyond rounding (empty: the same)."""
    out = []
    if new.get("format") != old.get("format"):
        out.append(f"format {old.get('format')} -> {new.get('format')}")
    a, b = new.get("experiments", {}), old.get("experiments", {})
    for key in sorted(set(a) | set(b)):
        if key not in a or key not in b:
            out.append(f"{key}: {'added' if key in a else 'missing'}")
            continue
        for field in sorted(set(a[key]) | set(b[key])):
            x, y = a[key].get(field), b[key].get(field)
            if isinstance(x, float) and isinstance(y, float):
                if not math.isclose(x, y, rel_tol=rel, abs_tol=1e-12):
                    out.append(f"{key}.{field}: {y} -> {x}")
            elif x != y:
                out.append(f"{key}.{field}: {y!r} -> {x!r}")
    return out


def load(path: str | Path) -> dict[str, Any]:
    return json.loads(Path(path).read_text())
