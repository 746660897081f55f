"""Contact dumps (LAMMPS/LIGGGHTS ``dump local``) and their column layouts.

Each row is one contact; the reader returns :class:`~granular_cg.io.snapshot.Contacts` with
the *total* force on ``id1`` due to ``id2``. Layouts (docs/formats.md):

- ``id1 id2 fx fy fz``: the canonical layout, total force on ``id1``;
- ``id1 id2 fnx fny fnz ftx fty ftz``: what ``run-chute`` writes; total = fn + ft;
- a column map ``id1=NAME,id2=NAME,f=NAME:NAME:NAME`` or
  ``id1=NAME,id2=NAME,fn=NAME:NAME:NAME,ft=NAME:NAME:NAME`` (names as in the
  ``ITEM: ENTRIES`` header, e.g. ``c_cprop[1]``), as a string or as the equivalent dict
  (``{"id1": "c_cprop[1]", "id2": "c_cprop[2]", "f": ["c_f[1]", "c_f[2]", "c_f[3]"]}``);
- ``lammps-pair-local``: LAMMPS ``compute property/local patom1 patom2`` followed by
  ``compute pair/local fx fy fz p1 p2 p3`` of a granular pair style, i.e. columns (after an
  optional ``index``) id1 id2, the normal force on id1, the tangential force on id1;
- ``liggghts:KEY,KEY,...``: LIGGGHTS ``compute pair/gran/local KEY ...`` (e.g.
  ``liggghts:pos,id,force,delta``); the compute writes its values in a fixed order
  (pos, vel, id, force, force_normal, force_tangential, torque, ...), from which the id
  and force columns follow. ``force`` is the total force on the first particle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from granular_cg.errors import InputError
from granular_cg.io.lammps_dump import Header, parse_header, parse_table
from granular_cg.io.snapshot import Contacts

#: values per keyword of LIGGGHTS ``compute pair/gran/local``, in output order
LIGGGHTS_KEYWORDS: tuple[tuple[str, int], ...] = (
    ("pos", 6), ("vel", 6), ("id", 3), ("force", 3), ("force_normal", 3),
    ("force_tangential", 3), ("torque", 3), ("torque_normal", 3), ("torque_tangential", 3),
    ("contactArea", 1), ("delta", 1), ("contactPoint", 3), ("heatFlux", 1),
)  # LIGGGHTS 3.8 compute_pair_gran_local.cpp, add_pair: this order whatever the keywords'


@dataclass(frozen=True)
class ContactLayout:
    """Which header columns hold the ids and the force (total, or normal + tangential).

    Names are header names; ``positional`` layouts hold 0-based column positions instead
    (counted after a leading ``index`` column, if any).
    """

    id1: str | int
    id2: str | int
    force: tuple[str | int, ...]  # 3 (total) or 6 (normal then tangential)
    positional: bool = False
    description: str = ""

    def columns(self, header: Header, *, path: str, where: str) -> list[str]:
        """The header names of [id1, id2, force...], checking that they exist."""
        names = header.columns
        wanted = [self.id1, self.id2, *self.force]
        if self.positional:
            skip = 1 if names and names[0] == "index" else 0
            need = max(int(k) for k in wanted) + 1 + skip
            if len(names) < need:
                raise InputError(f"the {self.description} layout needs at least {need} "
                                 f"columns, the header has {len(names)}: {' '.join(names)}",
                                 path=path, where=where)
            return [names[int(k) + skip] for k in wanted]
        missing = [str(n) for n in wanted if n not in names]
        if missing:
            raise InputError(f"contact column(s) {', '.join(missing)} not in the header "
                             f"'ITEM: ENTRIES {' '.join(names)}' ({self.description})",
                             path=path, where=where)
        return [str(n) for n in wanted]


CANONICAL = ContactLayout("id1", "id2", ("fx", "fy", "fz"),
                          description="canonical id1 id2 fx fy fz")
NORMAL_TANGENTIAL = ContactLayout("id1", "id2", ("fnx", "fny", "fnz", "ftx", "fty", "ftz"),
                                  description="id1 id2 fnx fny fnz ftx fty ftz")
LAMMPS_PAIR_LOCAL = ContactLayout(0, 1, (2, 3, 4, 5, 6, 7), positional=True,
                                  description="lammps-pair-local (property/local patom1 patom2 "
                                  "+ pair/local fx fy fz p1 p2 p3)")

_HELP = ("name the columns with --contact-columns 'id1=NAME,id2=NAME,f=NAME:NAME:NAME' (total "
         "force on id1) or '...,fn=...,ft=...' (normal and tangential parts), or a preset: "
         "'lammps-pair-local', 'liggghts:pos,id,force'")


def liggghts_layout(keywords: str) -> ContactLayout:
    """Layout of ``compute pair/gran/local KEYWORDS`` (comma or space separated)."""
    keys = [k for k in keywords.replace(",", " ").split() if k]
    order = {k: i for i, (k, _) in enumerate(LIGGGHTS_KEYWORDS)}
    unknown = [k for k in keys if k not in order]
    if "history" in keys:
        raise InputError("--contact-columns liggghts: 'history' has as many values as the "
                         "pair style keeps, so the columns after it cannot be placed; name "
                         "the columns with a map 'id1=...,id2=...,f=...'")
    if unknown:
        raise InputError(f"--contact-columns liggghts: unknown or unsupported keyword(s) "
                         f"{unknown}; supported, in output order: "
                         f"{' '.join(k for k, _ in LIGGGHTS_KEYWORDS)}")
    if "id" not in keys:
        raise InputError("--contact-columns liggghts: the compute must include 'id'")
    if "heatFlux" in keys and "contactPoint" in keys:
        raise InputError("--contact-columns liggghts: heatFlux and contactPoint together: "
                         "their order in the compute's output is not known; name the "
                         "columns with a map 'id1=...,id2=...,f=...'")
    start: dict[str, int] = {}
    pos = 0
    for k, size in LIGGGHTS_KEYWORDS:
        if k in keys:
            start[k] = pos
            pos += size
    if "force" in start:
        f = tuple(start["force"] + c for c in range(3))
    elif "force_normal" in start and "force_tangential" in start:
        f = tuple(start["force_normal"] + c for c in range(3)) + tuple(
            start["force_tangential"] + c for c in range(3))
    else:
        raise InputError("--contact-columns liggghts: the compute must include 'force' or "
                         "both 'force_normal' and 'force_tangential'")
    return ContactLayout(start["id"], start["id"] + 1, f, positional=True,
                         description=f"liggghts pair/gran/local {' '.join(keys)}")


def _names(value: str | list | tuple, key: str) -> tuple[str, ...]:
    parts = value.split(":") if isinstance(value, str) else [str(v) for v in value]
    if len(parts) != 3 or not all(parts):
        raise InputError(f"contact column map: '{key}' needs three names (x:y:z), found "
                         f"{value!r}")
    return tuple(parts)


def parse_contact_columns(spec: str | dict | ContactLayout | None) -> ContactLayout | None:
    """A :class:`ContactLayout` from a map string, a dict, a preset name, or None."""
    if spec is None or isinstance(spec, ContactLayout):
        return spec
    if isinstance(spec, str):
        text = spec.strip()
        if text == "lammps-pair-local":
            return LAMMPS_PAIR_LOCAL
        if text in ("canonical", "id1 id2 fx fy fz"):
            return CANONICAL
        if text.startswith("liggghts:"):
            return liggghts_layout(text.split(":", 1)[1])
        mapping: dict[str, str] = {}
        for item in (s.strip() for s in text.split(",")):
            if not item:
                continue
            key, sep, value = item.partition("=")
            if not sep:
                raise InputError(f"contact column map: expected KEY=NAME items, found "
                                 f"{item!r}; {_HELP}")
            mapping[key.strip()] = value.strip()
        spec = mapping
    if not isinstance(spec, dict):
        raise InputError(f"contact column map must be a string or an object, found {spec!r}")
    unknown = set(spec) - {"id1", "id2", "f", "fn", "ft"}
    if unknown or "id1" not in spec or "id2" not in spec:
        raise InputError(f"contact column map needs id1, id2 and f (or fn and ft), found keys "
                         f"{sorted(spec)}; {_HELP}")
    if "f" in spec and not ({"fn", "ft"} & set(spec)):
        force = _names(spec["f"], "f")
    elif "fn" in spec and "ft" in spec and "f" not in spec:
        force = _names(spec["fn"], "fn") + _names(spec["ft"], "ft")
    else:
        raise InputError(f"contact column map needs either f or both fn and ft; {_HELP}")
    return ContactLayout(str(spec["id1"]), str(spec["id2"]), force,
                         description="column map")


def detect_layout(columns: list[str]) -> ContactLayout | None:
    """Recognise a layout from the header names alone (None when not recognised)."""
    names = set(columns)
    if {"id1", "id2", "fnx", "fny", "fnz", "ftx", "fty", "ftz"} <= names:
        return NORMAL_TANGENTIAL
    if {"id1", "id2", "fx", "fy", "fz"} <= names:
        return CANONICAL
    return None


def read_contacts(block: bytes, *, path: str, index: int,
                  layout: ContactLayout | None = None) -> tuple[Header, Contacts]:
    """Parse one contact snapshot (the bytes from its ``ITEM: TIMESTEP``)."""
    header = parse_header(block, path=path, index=index, count_item="NUMBER OF ENTRIES",
                          rows_item="ENTRIES")
    where = f"snapshot {index} (timestep {header.timestep})"
    if layout is None:
        layout = detect_layout(header.columns)
    if layout is None:
        raise InputError(f"contact columns not recognised: 'ITEM: ENTRIES "
                         f"{' '.join(header.columns)}'; {_HELP}", path=path, where=where)
    names = layout.columns(header, path=path, where=where)
    if len(set(names)) != len(names):
        raise InputError(f"contact column map names a column twice: {names}",
                         path=path, where=where)
    table = parse_table(block, header, {n: k for k, n in enumerate(names)}, path=path,
                        index=index, what="contact")
    id1 = _integer_ids(table[:, 0], path, where, names[0])
    id2 = _integer_ids(table[:, 1], path, where, names[1])
    force = table[:, 2:5].copy()
    if table.shape[1] == 8:
        force += table[:, 5:8]
    return header, Contacts(id1=id1, id2=id2, force=force, source=path)


def _integer_ids(values: np.ndarray, path: str, where: str, name: str) -> np.ndarray:
    ids = values.astype(np.int64)
    bad = np.flatnonzero(ids != values)
    if bad.size:
        raise InputError(f"column '{name}' must hold integer particle ids; row {bad[0] + 1} "
                         f"holds {values[bad[0]]!r} (write ids with an integer format)",
                         path=path, where=where)
    return ids


def check_contacts(contacts: Contacts, present: np.ndarray, *, path: str, where: str) -> None:
    """Every contact names two distinct particles of the snapshot, each pair once.

    ``present`` is a boolean lookup table indexed by particle id.
    """
    if len(contacts) == 0:
        return
    for ids, name in ((contacts.id1, "id1"), (contacts.id2, "id2")):
        inside = (ids >= 0) & (ids < present.shape[0])
        ok = inside.copy()
        ok[inside] = present[ids[inside]]
        if not ok.all():
            k = int(np.flatnonzero(~ok)[0])
            raise InputError(f"contact row {k + 1} names particle {name} = {ids[k]}, which is "
                             f"not in the particle snapshot of this timestep",
                             path=path, where=where)
    same = np.flatnonzero(contacts.id1 == contacts.id2)
    if same.size:
        k = int(same[0])
        raise InputError(f"contact row {k + 1} pairs particle {contacts.id1[k]} with itself",
                         path=path, where=where)
    lo = np.minimum(contacts.id1, contacts.id2)
    hi = np.maximum(contacts.id1, contacts.id2)
    key = lo * np.int64(present.shape[0]) + hi
    ordered = np.sort(key)
    if np.any(ordered[1:] == ordered[:-1]):  # rare: find the rows for the message
        order = np.argsort(key, kind="stable")
        dup = np.flatnonzero(key[order][1:] == key[order][:-1])
        a, b = int(order[dup[0]]), int(order[dup[0] + 1])
        raise InputError(f"duplicate contact pair ({lo[a]}, {hi[a]}) in rows {a + 1} and "
                         f"{b + 1}: each contact must be listed once (with newton off and "
                         f"several processes LAMMPS may write pairs twice)",
                         path=path, where=where)
