"""SI output: the reduced units of a run (d, m, t) converted with the grain's real size,
density and gravity.

granflow's fields are in the run's reduced units: lengths in mean diameters d, masses in
the mass m of a particle of mean diameter and mean density, times in t = sqrt(d/g) (g = 1
in the decks). Given the mean diameter D (m), the mean intrinsic density RHO (kg m-3) and
gravity G (m s-2): d = D, m = RHO (pi/6) D^3, t = sqrt(D/G). A variable with reduced units
``m^a d^b t^c`` is multiplied by m^a d^b t^c in SI and gets the UDUNITS string
``kg^a m^b s^c``; its reduced unit stays in ``reduced_units``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from granular_cg.errors import InputError

SI_NOTE = ("values are in SI units (each variable's 'units'); 'reduced_units' gives the unit in "
           "the run's reduced scales d (mean diameter), m (particle mass), t = sqrt(d/g); the "
           "scales used are the attributes si_diameter, si_particle_density, si_gravity")
_SI = {"m": "kg", "d": "m", "t": "s"}


@dataclass(frozen=True)
class SIScales:
    """The grain's mean diameter (m), mean intrinsic density (kg m-3) and gravity (m s-2)."""

    diameter: float
    density: float
    gravity: float = 9.81

    def __post_init__(self) -> None:
        for name, value in (("--diameter", self.diameter),
                            ("--particle-density", self.density),
                            ("--g-si", self.gravity)):
            if not (math.isfinite(value) and value > 0):
                raise InputError(f"{name} must be a positive number, got {value}")

    @property
    def scales(self) -> dict[str, float]:
        """Value of each reduced unit in SI."""
        return {"d": self.diameter, "m": self.density * math.pi / 6.0 * self.diameter ** 3,
                "t": math.sqrt(self.diameter / self.gravity)}

    def convert(self, units: str) -> tuple[float, str]:
        """(factor, SI units) of a reduced-units string such as 'm d^-1 t^-2'."""
        if units in ("", "1"):
            return 1.0, "1"
        factor, parts = 1.0, []
        for tok in units.split():
            base, _, power = tok.partition("^")
            if base not in _SI:
                raise ValueError(f"not a reduced unit: {tok!r} in {units!r}")
            p = int(power) if power else 1
            factor *= self.scales[base] ** p
            parts.append(_SI[base] + ("" if p == 1 else str(p)))
        return factor, " ".join(parts)

    def attrs(self) -> dict[str, Any]:
        return {"units_system": "SI", "reduced_units": SI_NOTE,
                "si_diameter": self.diameter, "si_particle_density": self.density,
                "si_gravity": self.gravity}


NATIVE_SI_NOTE = ("values are in SI units as the run wrote them ('units si' in its log): each "
                  "variable's 'units' is its SI unit; 'reduced_units' names the dimension in "
                  "d (length), m (mass), t (time)")


@dataclass(frozen=True)
class NativeSI(SIScales):
    """A run that is in SI units itself (LAMMPS ``units si``): every scale is 1, the units
    strings are SI."""

    diameter: float = 1.0
    density: float = 6.0 / math.pi
    gravity: float = 1.0
    source: str = "units si"

    def attrs(self) -> dict[str, Any]:
        return {"units_system": "SI", "reduced_units": NATIVE_SI_NOTE,
                "units_source": self.source}


def frame_to_si(frame: Any, si: SIScales) -> Any:
    """A :class:`~granular_cg.cg.frame.Frame` with every variable in SI."""
    from granular_cg.cg.frame import Var

    def one(v: Var) -> Var:
        units = v.attrs.get("reduced_units", v.attrs.get("units"))
        if units is None or np.asarray(v.values).dtype.kind not in "fc":
            return v
        factor, si_units = si.convert(str(units))
        return Var(v.dims, np.asarray(v.values) * factor,
                   {**v.attrs, "units": si_units, "reduced_units": str(units)})

    return replace(frame, data_vars={n: one(v) for n, v in frame.data_vars.items()},
                   coords={n: one(v) for n, v in frame.coords.items()},
                   attrs={**frame.attrs, **si.attrs()})
