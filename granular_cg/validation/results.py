"""Entries of ``validation/results.json``, the verdict rule, and the comparison CI makes.

``{"format": 1, "experiments": {ID: {"quantity", "thesis", "reference", "value",
"uncertainty", "units", "tc", "verdict", "note", "command"}}}``. The verdict: "agrees" when
the thesis value lies within two uncertainties of the value (the edge included), or the
thesis range overlaps value +- two uncertainties (a setting without uncertainty agrees when
equal); "differs" otherwise; "no thesis value" when the thesis gives none. Where the
thesis states a trend and no number (its thesis field a phrase, e.g. "not 0"), the entry judges it
(:class:`granular_cg.validation.vibrated.Claim`).
"""

from __future__ import annotations

import json
import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

FORMAT = 1
#: a value exactly two uncertainties from the thesis agrees: the comparison allows this
#: relative slack, so that the rounding of a grid step (0.05 as 0.04999999999999999) does
#: not decide a verdict
EDGE = 1e-9
#: the command that regenerates results.json and the figures from the committed data
COMMAND = "granflow validate validation"


@dataclass(frozen=True)
class Entry:
    """One experiment of the report."""

    quantity: str
    thesis: float | list[float] | str | None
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
    u = 2.0 * (uncertainty or 0.0) * (1.0 + EDGE)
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


def run_table(campaign: Any) -> str:
    """The campaign's done runs: settings, particles and the wall time of each DEM here."""
    rows = ["| run | (s, r) | box | tc | t_end | particles | DEM minutes (2 ranks) |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for name in sorted(campaign.runs):
        run = campaign.runs[name]
        m, p = run.manifest, run.parameters
        n = sum(sp["count"] for sp in m["species"]) + int(m["boundary"].get("count") or 0)
        minutes = run.minutes
        rows.append(f"| `{name}` | ({run.size_ratio:g}, {run.density_ratio:g}) | "
                    f"{run.box[0]:g} x {run.box[1]:g} | {run.tc:g} | {p['t_end']:g} | {n} | "
                    f"{'-' if minutes is None else f'{minutes:.1f}'} |")
    return "\n".join(rows)


def markdown(entries: dict[str, Entry], campaign: Any = None) -> str:
    """The results as a Markdown table (validation/results.md, regenerated with the JSON)."""
    def num(v: Any) -> str:
        if v is None:
            return "-"
        if isinstance(v, str):  # a trend the thesis states (validation/vibrated.py Claim)
            return v
        if isinstance(v, list | tuple):
            return f"{num(v[0])} - {num(v[1])}"
        return f"{v:.4g}"

    rows = ["| ID | quantity | thesis | granflow (+- 1 s.e.) | units | tc | verdict |",
            "| --- | --- | --- | --- | --- | --- | --- |"]
    for key in sorted(entries):
        e = entries[key]
        value = num(e.value) + (f" +- {num(e.uncertainty)}" if e.uncertainty is not None
                                else "")
        quantity = e.quantity.replace("|", "\\|")  # a |x| inside a table cell
        rows.append(f"| `{key}` | {quantity} | {num(e.thesis)} | {value} | {e.units} | "
                    f"{num(e.tc)} | {e.verdict} |")
    notes = [f"- `{key}`: {entries[key].note}" for key in sorted(entries)]
    runs = ("\n\n## Runs\n\n" + run_table(campaign)) if campaign is not None else ""
    return ("# Validation results\n\nRegenerated by `" + COMMAND + "` from validation/data; "
            "see docs/validation.md for how each number is made.\n\n" + "\n".join(rows)
            + "\n\n## Notes\n\n" + "\n".join(notes) + runs + "\n")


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
