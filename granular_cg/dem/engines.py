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
    wall_fixes: Callable  # (params, layout) -> list[str]: wall fixes whose contacts are dumped
    command: Callable  # (deck, *, np, omp, log) -> list[str]
    environment: Callable  # (omp) -> dict[str, str]
    version: Callable  # () -> str
    executable: Callable  # () -> str

    def describe(self) -> dict:
        return {"name": self.name, "version": self.version(), "executable": self.executable()}


def _from_modules(name: str, log_name: str) -> Engine:
    """An engine from its runner module ``granular_cg.dem.<name>`` and deck module
    ``granular_cg.dem.<name>_deck``."""
    import importlib

    run = importlib.import_module(f"granular_cg.dem.{name}")
    deck = importlib.import_module(f"granular_cg.dem.{name}_deck")
    return Engine(name=name, pair_style=run.PAIR_STYLE, contact_columns=run.CONTACT_COLUMNS,
                  contact_other_columns=run.CONTACT_OTHER_COLUMNS, log_name=log_name,
                  chute_deck=deck.chute_deck, resume_deck=deck.resume_deck,
                  wall_fixes=deck.wall_fixes,
                  command=run.command, environment=run.environment, version=run.version,
                  executable=run.executable)


def _lammps() -> Engine:
    return _from_modules("lammps", "log.lammps")


def _liggghts() -> Engine:
    return _from_modules("liggghts", "log.liggghts")


ENGINES: dict[str, Callable[[], Engine]] = {"lammps": _lammps, "liggghts": _liggghts}


def get_engine(name: str) -> Engine:
    """The engine called ``name``; GranflowError for an unknown name."""
    try:
        factory = ENGINES[name]
    except KeyError:
        raise GranflowError(f"unknown engine {name!r}; expected one of "
                            f"{', '.join(sorted(ENGINES))}", where="--engine") from None
    return factory()
