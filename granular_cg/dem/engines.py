"""The DEM engines granflow can drive, behind one small interface."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from granular_cg.errors import GranflowError


@dataclass(frozen=True)
class Engine:
    """What the chute runner needs from an engine."""

    name: str
    pair_style: str
    contact_columns: dict
    contact_other_columns: dict
    log_name: str
    chute_deck: Callable  # (params, layout, species) -> str
    resume_deck: Callable  # (params, layout, species, restart_file, restart_step) -> str
    command: Callable  # (deck, *, np, omp, log) -> list[str]
    environment: Callable  # (omp) -> dict[str, str]
    version: Callable  # () -> str
    executable: Callable  # () -> str

    def describe(self) -> dict:
        return {"name": self.name, "version": self.version(), "executable": self.executable()}


def _lammps() -> Engine:
    from granular_cg.dem import lammps, lammps_deck

    return Engine(name="lammps", pair_style=lammps.PAIR_STYLE,
                  contact_columns=lammps.CONTACT_COLUMNS,
                  contact_other_columns=lammps.CONTACT_OTHER_COLUMNS, log_name="log.lammps",
                  chute_deck=lammps_deck.chute_deck, resume_deck=lammps_deck.resume_deck,
                  command=lammps.command, environment=lammps.environment,
                  version=lammps.version, executable=lammps.executable)


def _liggghts() -> Engine:
    from granular_cg.dem import liggghts, liggghts_deck

    return Engine(name="liggghts", pair_style=liggghts.PAIR_STYLE,
                  contact_columns=liggghts.CONTACT_COLUMNS,
                  contact_other_columns=liggghts.CONTACT_OTHER_COLUMNS, log_name="log.liggghts",
                  chute_deck=liggghts_deck.chute_deck, resume_deck=liggghts_deck.resume_deck,
                  command=liggghts.command, environment=liggghts.environment,
                  version=liggghts.version, executable=liggghts.executable)


ENGINES: dict[str, Callable[[], Engine]] = {"lammps": _lammps, "liggghts": _liggghts}


def get_engine(name: str) -> Engine:
    """The engine called ``name``; GranflowError for an unknown name."""
    try:
        factory = ENGINES[name]
    except KeyError:
        raise GranflowError(f"unknown engine {name!r}; expected one of "
                            f"{', '.join(sorted(ENGINES))}", where="--engine") from None
    return factory()
