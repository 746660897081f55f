"""The Pouliquen / Weinhart friction law and its JSON file (thesis Eq. 2.5-2.7).

``granflow fit-closure friction`` writes the JSON, ``granflow solve shallow`` and
``solve regimes`` read it. The file is a JSON object with at least::

    {
      "law": "pouliquen-weinhart",
      "delta1": 20.8,      # degrees: lower friction angle (h_stop -> infinity)
      "delta2": 32.8,      # degrees: upper friction angle (h_stop -> 0)
      "A": 3.07,           # h_stop length scale, in grain diameters d
      "beta": 0.63,        # F = beta h / h_stop - gamma   (Eq. 2.5)
      "gamma": 0.0,
      "d": 1.0,            # the grain diameter the law is scaled by
      "uncertainty": {"delta1": ..., "delta2": ..., "A": ..., "beta": ..., "gamma": ...},
      "points": [...]      # the data the fit used (free form, optional)
    }

Further keys (inputs, method, residuals, K, alpha) are kept and ignored here.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from granular_cg.errors import InputError

REQUIRED = ("delta1", "delta2", "A", "beta", "gamma", "d")


@dataclass
class FrictionLaw:
    """mu(h, F) of Eq. 2.7 with h_stop(theta) of Eq. 2.6; angles in degrees."""

    delta1: float
    delta2: float
    A: float
    beta: float
    gamma: float
    d: float = 1.0
    uncertainty: dict[str, float] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not 0.0 < self.delta1 < self.delta2 < 90.0:
            raise InputError(f"friction law needs 0 < delta1 < delta2 < 90 degrees, "
                             f"got delta1={self.delta1}, delta2={self.delta2}")
        if self.A <= 0 or self.beta <= 0 or self.d <= 0:
            raise InputError(f"friction law needs A, beta, d > 0, got A={self.A}, "
                             f"beta={self.beta}, d={self.d}")

    @property
    def mu1(self) -> float:
        return math.tan(math.radians(self.delta1))

    @property
    def mu2(self) -> float:
        return math.tan(math.radians(self.delta2))

    def h_stop(self, theta_deg: float | np.ndarray) -> np.ndarray:
        """h_stop(theta) = A d (tan delta2 - tan theta)/(tan theta - tan delta1) (Eq. 2.6)."""
        t = np.tan(np.radians(theta_deg))
        return self.A * self.d * (self.mu2 - t) / (t - self.mu1)

    def froude(self, h: float | np.ndarray, theta_deg: float | np.ndarray) -> np.ndarray:
        """Steady uniform Froude number F = beta h/h_stop(theta) - gamma (Eq. 2.5)."""
        return self.beta * np.asarray(h) / self.h_stop(theta_deg) - self.gamma

    def mu(self, h: float | np.ndarray, F: float | np.ndarray) -> np.ndarray:
        """Basal friction mu(h, F) = tan d1 + (tan d2 - tan d1)/(beta h/(A d (F+gamma)) + 1)
        (Eq. 2.7)."""
        h = np.asarray(h, dtype=float)
        F = np.asarray(F, dtype=float)
        return self.mu1 + (self.mu2 - self.mu1) / (
            self.beta * h / (self.A * self.d * (F + self.gamma)) + 1.0)

    def to_dict(self) -> dict[str, Any]:
        out = {"law": "pouliquen-weinhart", **asdict(self)}
        extra = out.pop("extra")
        return {**extra, **out}

    @classmethod
    def from_dict(cls, data: dict[str, Any], *, source: str = "friction law") -> FrictionLaw:
        missing = [k for k in REQUIRED if k not in data]
        if missing:
            raise InputError(f"missing keys {missing}; expected {list(REQUIRED)}", path=source)
        try:
            values = {k: float(data[k]) for k in REQUIRED}
        except (TypeError, ValueError) as exc:
            raise InputError(f"friction parameters must be numbers ({exc})", path=source) from exc
        extra = {k: v for k, v in data.items() if k not in (*REQUIRED, "uncertainty", "law")}
        try:
            unc = {k: float(v) for k, v in dict(data.get("uncertainty") or {}).items()
                   if v is not None}
        except (TypeError, ValueError) as exc:
            raise InputError(f"uncertainties must be numbers ({exc})", path=source) from None
        try:
            return cls(**values, uncertainty=unc, extra=extra)
        except InputError as exc:
            if exc.path is not None:
                raise
            raise InputError(exc.message, path=source) from None


def load_friction_law(path: str | os.PathLike) -> FrictionLaw:
    """Read a friction-law JSON file (see module docstring)."""
    try:
        with open(path) as fh:
            data = json.load(fh)
    except (OSError, json.JSONDecodeError) as exc:
        raise InputError(f"cannot read friction-law JSON ({exc})", path=str(path)) from exc
    except UnicodeDecodeError:
        raise InputError("not a text file: expected friction-law JSON (as 'fit-closure "
                         "friction' writes)", path=str(path)) from None
    except RecursionError:
        raise InputError("JSON nested too deeply to be a friction law", path=str(path)) from None
    if not isinstance(data, dict):
        raise InputError("expected a JSON object", path=str(path))
    return FrictionLaw.from_dict(data, source=str(path))


def save_friction_law(law: FrictionLaw, path: str | os.PathLike) -> None:
    """Write ``law`` as JSON atomically."""
    from granular_cg.io.output import write_json

    write_json(law.to_dict(), path)
