"""What a LAMMPS or LIGGGHTS run directory says about its run, read from the log beside the
dumps (or, without a log, from the input deck).

The log echoes every input command as it runs it, once as written and again after each
variable substitution, so the last echo of a command is the command that ran. Replaying the
commands in order gives, for every ``run``, the state the dumps of that run were written in:
the units and dimension, the time step (several ``run`` commands may have their own), the
gravity fixes (``chute``, ``spherical`` and ``vector`` styles, directed as LAMMPS's
``FixGravity::set_acceleration`` does), the wall fixes and whether their per-atom contacts are
dumped, the groups that are frozen (``fix freeze``, ``fix setforce 0 0 0``, or never
integrated), the computes behind each ``dump local`` column, the pair style's cohesion and
the file pattern of each dump command (``*`` the step, ``%`` the processor).

Every value is a :class:`Fact` naming the file and line it came from, so that what is
inferred can be printed and overridden (``granflow coarse-grain`` prints them once; its
options win over them).
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from granular_cg.errors import InputError

LOGS = ("log.lammps", "log.liggghts", "log.*", "*.log")
DECKS = ("in.*", "*.in", "*.lmp")
#: LAMMPS's default time step of each units style (the ``timestep`` command's doc page)
DEFAULT_DT = {"lj": 0.005, "real": 1.0, "metal": 0.001, "si": 1.0e-8, "cgs": 1.0e-8,
              "electron": 0.001, "micro": 2.0, "nano": 0.00045}
INTEGRATORS = re.compile(r"^(nve|nvt|npt|nph|rigid|nve/sphere|nve/gran|nve/limit|"
                         r"nve/asphere|nve/sphere/omp|move)")
COHESIVE = ("jkr", "dmt", "sjkr", "sjkr2", "cohesion")
_UNRESOLVED = re.compile(r"\$\{|\$\(|\$[A-Za-z]")
_WORDS = {"units", "dimension", "timestep", "fix", "unfix", "run", "group", "pair_style",
          "pair_coeff", "compute", "uncompute", "dump", "undump", "dump_modify", "create_box",
          "read_data", "read_restart", "reset_timestep", "boundary", "atom_style", "set",
          "region"}


@dataclass(frozen=True)
class Fact:
    """One inferred value, the line it comes from and what it means."""

    what: str
    value: Any
    source: str  # "path:line" or a sentence ("LAMMPS's default for units lj")

    def __str__(self) -> str:
        return f"{self.what}: {self.value} ({self.source})"


@dataclass(frozen=True)
class Command:
    word: str
    args: tuple[str, ...]
    where: str  # "path:line"

    @property
    def text(self) -> str:
        return " ".join((self.word, *self.args))


@dataclass
class Segment:
    """One ``run``: its steps, time step and the fixes, groups, computes and dumps in force."""

    start: int
    end: int
    dt: float
    dt_source: str
    fixes: dict[str, Command]
    groups: dict[str, tuple[set[int] | None, str]]
    computes: dict[str, Command]
    dumps: dict[str, Command]
    command: Command | None = None


@dataclass
class RunDirectory:
    """The replayed commands of one log (or deck) and what follows from them."""

    path: str
    engine: str = "LAMMPS"
    units: str = "lj"
    units_source: str = "LAMMPS's default (no 'units' command)"
    dimension: int = 3
    dimension_source: str = "LAMMPS's default (no 'dimension' command)"
    ntypes: int | None = None
    ntypes_source: str = ""
    pair: Command | None = None
    pair_coeffs: list[Command] = field(default_factory=list)
    segments: list[Segment] = field(default_factory=list)
    dumps_ever: dict[str, Command] = field(default_factory=dict)
    pours: list[Command] = field(default_factory=list)
    regions: dict[str, Command] = field(default_factory=dict)
    #: the box of create_box's block region (lo, hi), and the boundary command's styles
    box: tuple[tuple[float, ...], tuple[float, ...]] | None = None
    boundary: tuple[str, str, str] = ("p", "p", "p")
    sets: list[Command] = field(default_factory=list)
    #: the state after the last command (a deck that never ran: what it would run)
    final: Segment | None = None

    # ------------------------------------------------------------------ time
    def segment_at(self, step: int, dump: str | None = None) -> Segment:
        """The run that wrote a dump at ``step``: of the runs whose steps include it (and in
        which dump command ``dump`` is defined), the last, since a run's setup writes its
        first step again with the state it runs in; the first run for steps before any."""
        segs = self.segments or ([self.final] if self.final else [])
        if not segs:
            raise InputError("the log runs nothing", path=self.path)
        hits = [seg for seg in segs if seg.start <= step <= seg.end
                and (dump is None or dump in seg.dumps)]
        if hits:
            return hits[-1]
        return segs[-1] if step > segs[-1].end else segs[0]

    def time_of(self, step: int) -> float:
        """Simulated time at ``step``: the sum of each run's steps times its time step."""
        segs = self.segments or ([self.final] if self.final else [])
        t, at = 0.0, 0
        for seg in segs:
            if step <= seg.start:
                break
            if seg.start > at:  # a gap (read_restart, reset_timestep): this run's dt
                t += (seg.start - at) * seg.dt
            t += (min(step, seg.end) - seg.start) * seg.dt
            at = seg.end
            if step <= seg.end:
                return t
        last = segs[-1] if segs else None
        dt = last.dt if last else DEFAULT_DT.get(self.units, 1.0)
        return t + (step - at) * dt

    def dt_facts(self) -> list[Fact]:
        segs = self.segments or ([self.final] if self.final else [])
        seen: dict[float, Fact] = {}
        for seg in segs:
            seen.setdefault(seg.dt, Fact("time step", f"{seg.dt:g}", seg.dt_source))
        return list(seen.values())

    # --------------------------------------------------------------- gravity
    def gravity(self, seg: Segment) -> tuple[tuple[float, float, float] | None, list[Fact]]:
        """The gravity acceleration of a run (None: no gravity fix) and its fact."""
        fixes = [c for c in seg.fixes.values() if _style(c) == "gravity"]
        if not fixes:
            return None, [Fact("gravity", "none", f"no 'fix gravity' in force ({self.path})")]
        vectors = {_gravity_vector(c, self.dimension) for c in fixes}
        if len(vectors) > 1:
            raise InputError("several 'fix gravity' of different directions are in force at "
                             "once (" + "; ".join(f"{c.where}: {c.text}" for c in fixes)
                             + "): pass --gravity GX GY GZ", path=self.path)
        g = vectors.pop()
        return g, [Fact("gravity", "[" + ", ".join(f"{v:.6g}" for v in g) + "]",
                        f"{fixes[0].where}: {fixes[0].text}")]

    # -------------------------------------------------------------- boundary
    def frozen(self, seg: Segment) -> tuple[set[int] | None, list[str], list[Fact]]:
        """(frozen atom types, groups frozen by atom rather than by type, facts)."""
        types: set[int] = set()
        by_atom: list[str] = []
        facts: list[Fact] = []
        for c in seg.fixes.values():
            style = _style(c)
            frozen = style == "freeze" or (style == "setforce" and _zero_force(c.args[3:6]))
            if not frozen:
                continue
            members, how = seg.groups.get(c.args[1], (None, "undefined"))
            if members is None:
                by_atom.append(c.args[1])
                facts.append(Fact("boundary", f"group {c.args[1]} (defined {how}: its atoms "
                                  "are those that never move)", f"{c.where}: {c.text}"))
            else:
                types |= members
                facts.append(Fact("boundary", f"types {sorted(members)}",
                                  f"{c.where}: {c.text}"))
        idle = self._never_integrated(seg)
        if idle:
            types |= idle
            facts.append(Fact("boundary", f"types {sorted(idle)} (no integrator fix moves "
                              "them)", self.path))
        return types, by_atom, facts

    def _never_integrated(self, seg: Segment) -> set[int]:
        if self.ntypes is None:
            return set()
        moved: set[int] = set()
        for c in seg.fixes.values():
            if INTEGRATORS.match(_style(c)):
                members, _ = seg.groups.get(c.args[1], (None, ""))
                if members is None:
                    return set()  # a group by atom moves some atoms of unknown types
                moved |= members
        if not moved:
            return set()
        return set(range(1, self.ntypes + 1)) - moved

    # ----------------------------------------------------------------- walls
    def walls(self, seg: Segment) -> list[Command]:
        return [c for c in seg.fixes.values() if _style(c).startswith("wall/gran")]

    def cohesive(self) -> Command | None:
        """The pair_coeff (or pair_style) line of a cohesive contact model, if any."""
        for c in [*self.pair_coeffs, *([self.pair] if self.pair else [])]:
            if any(w.lower() in COHESIVE for w in c.args):
                return c
        return None

    # ----------------------------------------------------------------- dumps
    def dump_of(self, path: str) -> tuple[Command, bool] | None:
        """The dump command that wrote file ``path`` and whether it is per processor."""
        folder = Path(self.path).resolve().parent
        try:
            rel = os.path.relpath(Path(path).resolve(), folder)
        except ValueError:
            return None
        for cmd in self.dumps_ever.values():
            if len(cmd.args) < 5:
                continue
            pattern = cmd.args[4]
            if _pattern(pattern).fullmatch(rel) or _pattern(Path(pattern).name).fullmatch(
                    Path(path).name):
                return cmd, "%" in pattern
        return None


# ---------------------------------------------------------------------------------- parsing


def find_log(folder: str | os.PathLike) -> Path | None:
    """The LAMMPS/LIGGGHTS log in ``folder`` (a file whose first line names the engine), else
    an input deck (a file of input commands), else None."""
    folder = Path(folder)
    for patterns, test in ((LOGS, is_log), (DECKS, _is_deck)):
        for pat in patterns:
            for cand in sorted(folder.glob(pat)):
                if cand.is_file() and test(cand):
                    return cand
    return None


def is_log(path: Path) -> bool:
    head = _head(path)
    return head.startswith(("LAMMPS (", "LIGGGHTS (")) or "\nLAMMPS (" in head[:200]


def _is_deck(path: Path) -> bool:
    return any(line.split()[:1] and line.split()[0] in ("units", "atom_style", "create_box",
                                                      "read_data", "dimension")
               for line in _head(path).splitlines())


def _head(path: Path) -> str:
    try:
        with open(path, "rb") as fh:
            return fh.read(4096).decode("utf-8", "replace")
    except OSError:
        return ""


def commands(path: str | os.PathLike) -> list[Command]:
    """The commands of a log or deck, each at its last echo (variables resolved)."""
    try:
        text = Path(path).read_text(errors="replace")
    except OSError as exc:
        raise InputError(f"cannot read the log ({exc.strerror})", path=os.fspath(path)) from None
    out: list[Command] = []
    lines = text.splitlines()
    k = 0
    while k < len(lines):
        number, line = k + 1, lines[k]
        while line.rstrip().endswith("&") and k + 1 < len(lines):  # a deck's continuation
            k += 1
            line = line.rstrip()[:-1] + " " + lines[k]
        k += 1
        words = line.split("#", 1)[0].split()
        if not words or words[0] not in _WORDS or _UNRESOLVED.search(line):
            continue
        out.append(Command(words[0], tuple(words[1:]), f"{path}:{number}"))
    return out


def read_run_directory(path: str | os.PathLike) -> RunDirectory:
    """Replay the commands of the log or deck ``path`` (see the module docstring)."""
    rd = RunDirectory(os.fspath(path))
    if _head(Path(path)).startswith("LIGGGHTS"):
        rd.engine = "LIGGGHTS"
    state = _State()
    for cmd in commands(path):
        _apply(rd, state, cmd)
    rd.final = state.segment(rd, state.step, state.step)
    return rd


@dataclass
class _State:
    step: int = 0
    dt: float | None = None
    dt_source: str = ""
    fixes: dict[str, Command] = field(default_factory=dict)
    computes: dict[str, Command] = field(default_factory=dict)
    dumps: dict[str, Command] = field(default_factory=dict)
    groups: dict[str, tuple[set[int] | None, str]] = field(default_factory=dict)

    def segment(self, rd: RunDirectory, start: int, end: int,
                command: Command | None = None) -> Segment:
        dt = self.dt if self.dt is not None else DEFAULT_DT.get(rd.units, 1.0)
        source = self.dt_source or f"LAMMPS's default for units {rd.units} (no 'timestep')"
        return Segment(start, end, dt, source, dict(self.fixes),
                       {k: (None if v[0] is None else set(v[0]), v[1])
                        for k, v in self.groups.items()},
                       dict(self.computes), dict(self.dumps), command)


def _apply(rd: RunDirectory, st: _State, c: Command) -> None:
    a = c.args
    if c.word == "units" and a:
        rd.units, rd.units_source = a[0], f"{c.where}: {c.text}"
    elif c.word == "dimension" and a:
        rd.dimension, rd.dimension_source = int(_number(a[0], c)), f"{c.where}: {c.text}"
    elif c.word == "timestep" and a:
        st.dt, st.dt_source = _number(a[0], c), f"{c.where}: {c.text}"
    elif c.word == "create_box" and a:
        rd.ntypes, rd.ntypes_source = int(_number(a[0], c)), f"{c.where}: {c.text}"
        region = rd.regions.get(a[1]) if len(a) > 1 else None
        if region is not None and region.args[1:2] == ("block",) and len(region.args) >= 8:
            v = [_number(x, region) for x in region.args[2:8]]
            rd.box = ((v[0], v[2], v[4]), (v[1], v[3], v[5]))
        _set_all(rd, st)
    elif c.word == "region" and len(a) >= 2:
        rd.regions[a[0]] = c
    elif c.word == "boundary" and len(a) >= 3:
        rd.boundary = (a[0], a[1], a[2])
    elif c.word == "read_data" and a:
        n = _data_types(Path(rd.path).parent / a[0])
        if n is not None:
            rd.ntypes, rd.ntypes_source = n, f"{a[0]} (read_data at {c.where})"
        _set_all(rd, st)
    elif c.word == "read_restart":
        _set_all(rd, st)
    elif c.word == "reset_timestep" and a:
        st.step = int(_number(a[0], c))
    elif c.word == "fix" and len(a) >= 3:
        st.fixes[a[0]] = c
        if a[2] == "pour" and len(a) >= 5:
            rd.pours.append(c)
    elif c.word == "unfix" and a:
        st.fixes.pop(a[0], None)
    elif c.word == "compute" and len(a) >= 3:
        st.computes[a[0]] = c
    elif c.word == "uncompute" and a:
        st.computes.pop(a[0], None)
    elif c.word == "dump" and len(a) >= 5:
        st.dumps[a[0]] = rd.dumps_ever[a[0]] = c
    elif c.word == "undump" and a:
        st.dumps.pop(a[0], None)
    elif c.word == "group" and len(a) >= 2:
        st.groups[a[0]] = _group(a, st.groups, rd.ntypes)
    elif c.word == "pair_style" and a:
        rd.pair, rd.pair_coeffs = c, []
    elif c.word == "pair_coeff":
        rd.pair_coeffs.append(c)
    elif c.word == "set":
        rd.sets.append(c)
    elif c.word == "run" and a:
        steps = int(_number(a[0], c))
        end = steps if "upto" in a else st.step + steps
        rd.segments.append(st.segment(rd, st.step, end, c))
        st.step = end


def _set_all(rd: RunDirectory, st: _State) -> None:
    types = set(range(1, rd.ntypes + 1)) if rd.ntypes else None
    st.groups["all"] = (types, "all atoms")


def _group(a: tuple[str, ...], groups: dict, ntypes: int | None
           ) -> tuple[set[int] | None, str]:
    """The atom types of a group (None: defined by atom, not by type) and how it is defined."""
    name, style, rest = a[0], a[1], a[2:]
    how = f"by '{style}'"
    if style == "type":
        return _type_list(rest, ntypes), "by type"
    if style in ("subtract", "union", "intersect") and rest:
        sets = [groups.get(g, (None, ""))[0] for g in rest]
        if any(s is None for s in sets):
            return None, how
        out = set(sets[0])
        for s in sets[1:]:
            out = out - s if style == "subtract" else out | s if style == "union" else out & s
        return out, f"by '{style}' of groups defined by type"
    if style in ("delete", "clear"):
        return set(), how
    return (groups.get(name, (None, ""))[0] if style == "dynamic" else None), how


def _type_list(rest: tuple[str, ...], ntypes: int | None) -> set[int] | None:
    ops = {"<": lambda t, v: t < v, ">": lambda t, v: t > v, "<=": lambda t, v: t <= v,
           ">=": lambda t, v: t >= v, "==": lambda t, v: t == v, "!=": lambda t, v: t != v}
    try:
        if rest and rest[0] in ops and ntypes:
            return {t for t in range(1, ntypes + 1) if ops[rest[0]](t, int(rest[1]))}
        if rest and rest[0] == "<>" and len(rest) >= 3:
            return set(range(int(rest[1]), int(rest[2]) + 1))
        out: set[int] = set()
        for item in rest:
            lo, _, hi = item.partition(":")
            out |= set(range(int(lo), int(hi or lo) + 1))
        return out
    except ValueError:
        return None


def _data_types(path: Path) -> int | None:
    try:
        with open(path, errors="replace") as fh:
            for _ in range(60):
                m = re.match(r"^\s*(\d+)\s+atom\s+types", fh.readline())
                if m:
                    return int(m.group(1))
    except OSError:
        return None
    return None


def _number(text: str, c: Command) -> float:
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"expected a number in '{c.text}', got {text!r}", path=c.where
                         ) from None
    if not math.isfinite(value):
        raise InputError(f"expected a finite number in '{c.text}'", path=c.where)
    return value


def _style(c: Command) -> str:
    return c.args[2] if c.word == "fix" and len(c.args) >= 3 else ""


def _zero_force(values: tuple[str, ...]) -> bool:
    try:
        return len(values) == 3 and all(float(v) == 0.0 for v in values)
    except ValueError:
        return False


def _pattern(name: str) -> re.Pattern[str]:
    return re.compile(re.escape(name).replace(r"\*", r"\d+").replace("%", r"\d+"))


def _gravity_vector(c: Command, dimension: int) -> tuple[float, float, float]:
    """Acceleration of ``fix ID group gravity MAG STYLE ARGS`` (LAMMPS's FixGravity)."""
    a = c.args[3:]
    if len(a) < 2 or any(w.startswith("v_") for w in a):
        raise InputError(f"'{c.text}': a gravity of variables cannot be read from the log; "
                         "pass --gravity GX GY GZ", path=c.where)
    mag, style = _number(a[0], c), a[1]
    rad = math.pi / 180.0
    if style in ("chute", "spherical"):
        if style == "chute":
            phi, theta = 0.0, 180.0 - _number(a[2], c)
        else:
            phi, theta = _number(a[2], c), _number(a[3], c)
        if dimension == 3:
            d = (math.sin(theta * rad) * math.cos(phi * rad),
                 math.sin(theta * rad) * math.sin(phi * rad), math.cos(theta * rad))
        else:
            d = (math.sin(theta * rad), math.cos(theta * rad), 0.0)
    elif style == "vector":
        v = [_number(x, c) for x in a[2:5]]
        if dimension == 2:
            v[2] = 0.0
        n = math.sqrt(sum(x * x for x in v))
        if n == 0:
            raise InputError(f"'{c.text}': a zero gravity direction", path=c.where)
        d = (v[0] / n, v[1] / n, v[2] / n)
    else:
        raise InputError(f"'{c.text}': gravity style {style!r} is not read (chute, spherical "
                         "and vector are); pass --gravity GX GY GZ", path=c.where)
    return tuple(0.0 if abs(x) < 1e-15 else mag * x for x in d)  # type: ignore[return-value]


# ------------------------------------------------------------------------- per-type sizes


def type_sizes(rd: RunDirectory) -> tuple[dict[int, float], dict[int, float], list[Fact]]:
    """Per-type diameters and densities where the log fixes them for every atom of a type
    (for dumps without radius or mass columns, such as ``dump atom``): ``fix pour`` with
    ``diam one D`` (its default: 1) and one density (default 1), ``set type T diameter D``,
    ``set type T density RHO``. A type whose atoms may differ is left out."""
    diam: dict[int, float] = {}
    dens: dict[int, float] = {}
    facts: list[Fact] = []
    for c in rd.pours:
        t, a = int(_number(c.args[4], c)), list(c.args)
        d, rho = 1.0, 1.0
        if "diam" in a:
            k = a.index("diam")
            if a[k + 1] != "one":
                continue  # a range or distribution: sizes differ within the type
            d = _number(a[k + 2], c)
        if "dens" in a:
            k = a.index("dens")
            lo, hi = _number(a[k + 1], c), _number(a[k + 2], c)
            if lo != hi:
                continue
            rho = lo
        diam[t], dens[t] = d, rho
        facts.append(Fact(f"type {t}", f"diameter {d:g}, density {rho:g}",
                          f"{c.where}: {c.text}"))
    for c in rd.sets:
        a = c.args
        if len(a) >= 4 and a[0] == "type" and a[2] in ("diameter", "density"):
            table = diam if a[2] == "diameter" else dens
            for t in _type_list((a[1],), rd.ntypes) or ():
                table[t] = _number(a[3], c)
            facts.append(Fact(f"types {a[1]}", f"{a[2]} {a[3]}", f"{c.where}: {c.text}"))
    return diam, dens, facts


# ------------------------------------------------------------------------------ contacts

_COLUMN = re.compile(r"^c_([^\[\]]+)(?:\[(\d+)\])?$")


def contact_layout(rd: RunDirectory, dump: Command, columns: list[str]
                   ) -> tuple[dict[str, Any] | str, list[Fact]]:
    """The contact column map of a ``dump local`` from the computes behind its columns:
    LAMMPS ``property/local patom1 patom2`` with ``pair/local fx fy fz p1 p2 p3`` (the
    normal force on the first atom and the tangential part), or LIGGGHTS ``pair/gran/local``
    (``id`` and ``force``, or ``force_normal`` and ``force_tangential``)."""
    seg = rd.segments[-1] if rd.segments else rd.final
    computes = seg.computes if seg else {}
    meaning: dict[str, tuple[str, str]] = {}  # column -> (compute style, keyword)
    used: dict[str, Command] = {}
    for col in columns:
        m = _COLUMN.match(col)
        if not m or m.group(1) not in computes:
            continue
        comp = computes[m.group(1)]
        used[comp.args[0]] = comp
        style, keys = comp.args[2], _keywords(comp)
        k = int(m.group(2) or 1) - 1
        if style == "pair/gran/local" or style == "wall/gran/local":
            meaning[col] = (style, _liggghts_key(keys, k))
        elif k < len(keys):
            meaning[col] = (style, keys[k])
    facts = [Fact("contact columns", c.args[2] + " " + " ".join(_keywords(c)),
                  f"{c.where}: {c.text}") for c in used.values()]
    _check_cutoff(rd, used.values())
    by = {v: col for col, v in meaning.items()}
    if ("property/local", "patom1") in by and ("property/local", "patom2") in by:
        ids = by[("property/local", "patom1")], by[("property/local", "patom2")]
        fn = [by.get(("pair/local", k)) for k in ("fx", "fy", "fz")]
        ft = [by.get(("pair/local", k)) for k in ("p1", "p2", "p3")]
        if all(fn) and all(ft) and _granular_pair(rd):
            return {"id1": ids[0], "id2": ids[1], "fn": fn, "ft": ft}, facts
        raise InputError(
            f"the contact dump '{dump.text}' ({dump.where}) has the atom ids but not the whole "
            "contact force: a granular pair style needs pair/local 'fx fy fz' (the normal "
            "part) and 'p1 p2 p3' (the tangential part) dumped; pass --contact-columns to say "
            "which columns hold the force", path=dump.where)
    lig = {v[1]: col for col, v in meaning.items() if v[0] == "pair/gran/local"}
    if {"id1", "id2"} <= set(lig):
        if {"fx", "fy", "fz"} <= set(lig):
            return {"id1": lig["id1"], "id2": lig["id2"],
                    "f": [lig["fx"], lig["fy"], lig["fz"]]}, facts
        fn = [lig.get(k) for k in ("fnx", "fny", "fnz")]
        ft = [lig.get(k) for k in ("ftx", "fty", "ftz")]
        if all(fn) and all(ft):
            return {"id1": lig["id1"], "id2": lig["id2"], "fn": fn, "ft": ft}, facts
    raise InputError(f"cannot tell the atom ids and forces of the contact dump '{dump.text}' "
                     f"({dump.where}) from its computes; pass --contact-columns",
                     path=dump.where)


def _keywords(comp: Command) -> list[str]:
    """The per-pair keywords of a local compute, without its options (``cutoff ...``)."""
    out: list[str] = []
    for w in comp.args[3:]:
        if w == "cutoff":
            break
        out.append(w)
    return out


_LIGGGHTS_PARTS = {"pos": ["x1", "y1", "z1", "x2", "y2", "z2"],
                   "vel": ["vx1", "vy1", "vz1", "vx2", "vy2", "vz2"],
                   "id": ["id1", "id2", "periodic"], "force": ["fx", "fy", "fz"],
                   "force_normal": ["fnx", "fny", "fnz"],
                   "force_tangential": ["ftx", "fty", "ftz"], "torque": ["tx", "ty", "tz"],
                   "torque_normal": ["tnx", "tny", "tnz"],
                   "torque_tangential": ["ttx", "tty", "ttz"], "contactArea": ["area"],
                   "delta": ["delta"], "contactPoint": ["cx", "cy", "cz"],
                   "heatFlux": ["heat"]}


def _liggghts_key(keys: list[str], k: int) -> str:
    """What value k (0-based) of LIGGGHTS ``compute pair/gran/local KEYS`` is: the compute
    writes its values in a fixed order whatever the order of its keywords."""
    from granular_cg.io.contacts import LIGGGHTS_KEYWORDS

    flat = [v for name, _ in LIGGGHTS_KEYWORDS if name in keys for v in _LIGGGHTS_PARTS[name]]
    return flat[k] if k < len(flat) else f"value {k + 1}"


def _granular_pair(rd: RunDirectory) -> bool:
    return rd.pair is not None and rd.pair.args[0].startswith(("gran", "granular"))


def _check_cutoff(rd: RunDirectory, computes: Any) -> None:
    """A cohesive model keeps pairs in tension beyond touching, which ``cutoff radius``
    drops: refuse rather than give a contact stress without them."""
    cohesive = rd.cohesive()
    if cohesive is None:
        return
    for c in computes:
        a = list(c.args)
        if "cutoff" in a and a[a.index("cutoff") + 1:a.index("cutoff") + 2] == ["radius"]:
            raise InputError(
                f"'{c.text}' keeps only pairs that overlap ('cutoff radius'), but the contact "
                f"model is cohesive ({cohesive.where}: {cohesive.text}): its pairs in tension "
                "beyond touching are missing from the dump, so the contact stress would be "
                "wrong; dump with the default 'cutoff type', or pass --contact-columns to "
                "read the dump as it is", path=c.where)


# ----------------------------------------------------------------------------- inference


@dataclass
class Inference:
    """What coarse-graining a run's dumps takes from its log, with the facts to print."""

    log: str
    facts: list[Fact] = field(default_factory=list)
    manifest: dict[str, Any] = field(default_factory=dict)
    boundary_by_atom: bool = False
    per_processor: bool = False
    type_diameter: dict[int, float] = field(default_factory=dict)
    type_density: dict[int, float] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)
    rd: RunDirectory | None = None

    def report(self) -> list[str]:
        return [f"{f}" for f in self.facts]


def select_dump_files(rd: RunDirectory, files: list[str]
                      ) -> tuple[list[str], Command | None, bool, list[str]]:
    """The files of one particle dump command among ``files`` (the one with most files;
    ``dump local`` files never), whether it writes one file per processor, and notes naming
    the files of other dump commands that were left out."""
    groups: dict[str, list[str]] = {}
    owner: dict[str, tuple[Command, bool]] = {}
    loose: list[str] = []
    for f in files:
        hit = rd.dump_of(f)
        if hit is None:
            loose.append(f)
            continue
        groups.setdefault(hit[0].args[0], []).append(f)
        owner[hit[0].args[0]] = hit
    particle = {k: v for k, v in groups.items() if owner[k][0].args[2] != "local"}
    if not particle:
        return files, None, False, []
    best = max(particle, key=lambda k: len(particle[k]))
    notes = [f"left out {len(v)} file(s) of dump {k} ({owner[k][0].where}: "
             f"{owner[k][0].text}), e.g. {v[0]}" for k, v in groups.items() if k != best]
    if loose:
        notes.append(f"left out {len(loose)} file(s) that no dump command of {rd.path} "
                     f"writes, e.g. {loose[0]}")
    cmd, per_proc = owner[best]
    return particle[best], cmd, per_proc, notes


def infer(rd: RunDirectory, dump: Command | None, columns: list[str], steps: list[int],
          contact_dump: Command | None = None, contact_columns: list[str] | None = None
          ) -> Inference:
    """What the log says about the snapshots at ``steps`` of a dump with header ``columns``
    (see the module docstring); InputError where the runs of those snapshots differ in
    something the fields depend on (gravity, the frozen groups)."""
    inf = Inference(rd.path, rd=rd)
    inf.facts += [Fact("units", rd.units, rd.units_source),
                  Fact("dimension", rd.dimension, rd.dimension_source)]
    if dump is not None:
        inf.facts.append(Fact("particle dump", dump.args[4], f"{dump.where}: {dump.text}"))
    segs = _segments(rd, steps, dump.args[0] if dump is not None else None)
    inf.facts += rd.dt_facts() if len({s.dt for s in rd.segments}) > 1 else [
        Fact("time step", f"{segs[0].dt:g}", segs[0].dt_source)]
    inf.manifest["dt"] = segs[0].dt
    inf.manifest["dimension"] = rd.dimension
    _gravity(inf, rd, segs)
    _boundary(inf, rd, segs)
    _walls(inf, rd, segs[-1], columns)
    if not {"radius", "diameter"} & set(columns) or not {"mass", "density"} & set(columns):
        inf.type_diameter, inf.type_density, facts = type_sizes(rd)
        inf.facts += facts
    if contact_dump is not None and contact_columns is not None:
        layout, facts = contact_layout(rd, contact_dump, contact_columns)
        inf.manifest.setdefault("dumps", {})["contact_columns"] = layout
        inf.facts += facts
    return inf


def _segments(rd: RunDirectory, steps: list[int], dump: str | None) -> list[Segment]:
    if not steps:
        return [rd.segment_at(0)]
    out: list[Segment] = []
    for s in sorted(set(steps)):
        seg = rd.segment_at(s, dump)
        if not out or out[-1] is not seg:
            out.append(seg)
    return out


def _gravity(inf: Inference, rd: RunDirectory, segs: list[Segment]) -> None:
    found = [(seg, *rd.gravity(seg)) for seg in segs]
    vectors = {g for _, g, _ in found}
    if len(vectors) > 1:
        lines = "; ".join(f"steps {s.start}-{s.end}: {facts[0].value} ({facts[0].source})"
                          for s, _, facts in found)
        raise InputError("the snapshots span runs of different gravity (" + lines + "): "
                         "coarse-grain the snapshots of one run (--tmin/--tmax, or a glob "
                         "of its files), or pass --gravity GX GY GZ", path=rd.path)
    g, facts = found[0][1], found[0][2]
    inf.facts += facts
    if g is not None:
        inf.manifest["gravity"] = list(g)


def _boundary(inf: Inference, rd: RunDirectory, segs: list[Segment]) -> None:
    states = [rd.frozen(seg) for seg in segs]
    kinds = {(frozenset(t or ()), tuple(b)) for t, b, _ in states}
    if len(kinds) > 1:
        raise InputError("the snapshots span runs with different frozen groups (steps "
                         + ", ".join(f"{s.start}-{s.end}" for s in segs) + "): coarse-grain "
                         "the snapshots of one run, or pass --boundary-types", path=rd.path)
    types, by_atom, facts = states[-1]
    if not facts:
        facts = [Fact("boundary", "none: every particle is bulk", f"no 'fix freeze' or "
                      f"'fix setforce 0 0 0' in force, every type integrated ({rd.path})")]
    inf.facts += facts
    inf.manifest["boundary"] = {"types": sorted(types or ())}
    inf.boundary_by_atom = bool(by_atom)


def _walls(inf: Inference, rd: RunDirectory, seg: Segment, columns: list[str]) -> None:
    from granular_cg.io.walls import WallFix

    have = set(columns)
    fixes: list[str] = []
    for c in rd.walls(seg):
        spec = _wall_spec(c)
        wall = WallFix.parse(spec) if spec else None
        if wall is not None and set(wall.columns()) <= have:
            fixes.append(spec)
            cols = wall.columns()
            inf.facts.append(Fact("wall contacts", f"fix {c.args[0]} ({cols[0]} .. {cols[-1]})",
                                  f"{c.where}: {c.text}"))
        else:
            fix = c.args[0]
            hint = (f"add 'store_force yes' to the fix and f_force_{fix}[1] .. "
                    f"f_force_{fix}[3] to the dump" if rd.engine == "LIGGGHTS" else
                    f"add 'contacts' to the fix and f_{fix}[1] .. f_{fix}[7] to the dump")
            inf.warnings.append(
                f"{c.where}: '{c.text}': the forces of this wall on the particles are not in "
                "the dumps, so the boundary traction and the stress next to the wall miss "
                f"them ({rd.engine}: {hint})")
    if fixes:
        inf.manifest.setdefault("dumps", {})["wall_fixes"] = fixes


def _wall_spec(c: Command) -> str | None:
    """The :class:`~granular_cg.io.walls.WallFix` spelling of a wall fix whose contacts can
    be dumped: LAMMPS ``... contacts``, LIGGGHTS ``primitive ... Xplane POS store_force yes``."""
    a = list(c.args)
    if "contacts" in a:
        return c.args[0]
    if "store_force" in a and a[a.index("store_force") + 1:][:1] == ["yes"]:
        for plane in ("xplane", "yplane", "zplane"):
            if plane in a and a.index(plane) + 1 < len(a):
                return f"{c.args[0]}:{plane}={a[a.index(plane) + 1]}"
    return None
