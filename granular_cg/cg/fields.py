"""Continuum fields from (time-averaged) additive sums, as a labelled frame (cg.frame).

Additive fields (density, momentum density and flux, stresses, force densities) are the sums
divided by the extent of the averaged axes; derived fields follow from the averaged additive
fields (MercuryCG's convention for time-averaged output):

- velocity u = p / rho (Eq. 3.21);
- kinetic stress sigma^k = sum m v v psi - p (x) p / rho (Eq. 3.40, v' taken relative to the
  field velocity at the field point);
- stress = kinetic + contact (Eq. 3.41), compression-positive;
- body force density b = rho g (Eq. 3.34, uniform gravity);
- granular temperature T = tr(sigma^k) / (3 rho); pressure = tr(sigma) / 3;
- coordination number = sum z_i psi_i / sum psi_i.

Bulk fields are sums over the species (the boundary is excluded); the bulk drag vanishes.
"""

from __future__ import annotations

import numpy as np

from granular_cg.cg.frame import Frame, Var
from granular_cg.cg.grid import Grid
from granular_cg.cg.layout import LAYOUT, SumsLayout

TENSOR = ("i", "j")

ATTRS: dict[str, dict[str, str]] = {
    "density": {"long_name": "mass density", "units": "m d^-3", "equation": "3.13"},
    "volume_fraction": {"long_name": "solid volume fraction", "units": "1",
                        "definition": "sum of particle volumes times kernel"},
    "number_density": {"long_name": "number density", "units": "d^-3"},
    "momentum_density": {"long_name": "momentum density", "units": "m d^-2 t^-1",
                         "equation": "3.19"},
    "momentum_flux": {"long_name": "momentum flux sum m v v psi", "units": "m d^-1 t^-2"},
    "velocity": {"long_name": "velocity p / rho", "units": "d t^-1", "equation": "3.21"},
    "kinetic_stress": {"long_name": "kinetic stress", "units": "m d^-1 t^-2",
                       "equation": "3.40", "convention": "compression-positive"},
    "contact_stress": {"long_name": "contact stress", "units": "m d^-1 t^-2",
                       "equation": "3.37", "convention": "compression-positive; each "
                       "particle carries the stress along its own branch vector"},
    "stress": {"long_name": "total stress (kinetic + contact)", "units": "m d^-1 t^-2",
               "equation": "3.41", "convention": "compression-positive"},
    "body_force_density": {"long_name": "body force density rho g", "units": "m d^-2 t^-2",
                           "equation": "3.34"},
    "drag": {"long_name": "interspecies drag on each species", "units": "m d^-2 t^-2",
             "equation": "3.33", "definition": "sum over contacts with other species of "
             "f_ij psi(r - c_ij); zero for the bulk"},
    "boundary_traction": {"long_name": "interaction force density of bulk-boundary contacts",
                          "units": "m d^-2 t^-2",
                          "definition": "sum over bulk-boundary contacts of f_ij psi(r - c_ij), "
                          "force on the bulk particle"},
    "granular_temperature": {"long_name": "granular temperature tr(kinetic_stress)/(3 rho)",
                             "units": "d^2 t^-2"},
    "pressure": {"long_name": "pressure tr(stress)/3", "units": "m d^-1 t^-2",
                 "convention": "compression-positive"},
    "coordination_number": {"long_name": "contacts per particle (kernel weighted)",
                            "units": "1"},
}


DERIVED = ("velocity", "kinetic_stress", "stress", "granular_temperature", "pressure",
           "coordination_number")


def field_names(layout: SumsLayout = LAYOUT, *, gravity: bool = True) -> list[str]:
    """Names of the fields :func:`derive` gives with this layout."""
    additive = [s.field for s in layout.sums if s.field is not None]
    return [*additive, *DERIVED, *(["body_force_density"] if gravity else [])]


def _layout_attrs(layout: SumsLayout, name: str) -> dict[str, str]:
    """Attributes of an additive field declared only in the layout."""
    sm = next(s for s in layout.sums if s.field == name)
    return {"long_name": name.replace("_", " "), "definition": sm.definition,
            **({"equation": sm.equation} if sm.equation else {})}


#: fields that are not densities per unit volume: the same in 2D
_INTENSIVE = {"velocity", "granular_temperature", "coordination_number"}


def attrs_2d(name: str, attrs: dict[str, str]) -> dict[str, str]:
    """Attributes of a field of a 2D run: densities per unit area (the exponent of d in the
    units one higher), the volume fraction an area fraction, traces over the plane."""
    out = dict(attrs)
    if name == "volume_fraction":
        out.update(long_name="solid area fraction (2D)",
                   definition="sum of disc areas times kernel")
        return out
    if name == "granular_temperature":
        out["long_name"] = "granular temperature tr(kinetic_stress)/(2 rho) (2D)"
    if name == "pressure":
        out["long_name"] = "pressure tr(stress)/2 (2D)"
    if name in _INTENSIVE or "units" not in out:
        return out
    out["units"] = _per_area(out["units"])
    return out


def _per_area(units: str) -> str:
    """'m d^-3' -> 'm d^-2', 'm d^-1 t^-2' -> 'm t^-2', 'd^-3' -> 'd^-2' (per area, not per
    volume)."""
    parts, seen = [], False
    for tok in units.split():
        if tok == "d" or tok.startswith("d^"):
            seen = True
            power = 1 + (int(tok[2:]) if tok.startswith("d^") else 1)
            if power != 0:
                parts.append("d" if power == 1 else f"d^{power}")
        else:
            parts.append(tok)
    if not seen:
        parts.append("d")
    return " ".join(parts) or "1"


def _shape(size: int) -> tuple[int, ...]:
    return {1: (), 3: (3,), 9: (3, 3)}[size]


def derive(sums: np.ndarray, grid: Grid, labels: list[str],
           gravity: np.ndarray | None = None, layout: SumsLayout = LAYOUT) -> Frame:
    """Fields of one frame from its (averaged) sums of shape (n_species, nx, ny, nz, ncomp):
    the additive fields of the layout, then the derived ones."""
    s = sums / grid.averaged_extent
    s = np.concatenate([s.sum(axis=0, keepdims=True), s], axis=0)  # bulk first
    keep = tuple(slice(None) if r else 0 for r in grid.resolved)
    s = s[(slice(None), *keep)]  # drop averaged axes: (species, *resolved, NCOMP)
    additive = {sm.field: s[..., layout[sm.name]].reshape(*s.shape[:-1], *_shape(sm.size))
                for sm in layout.sums if sm.field is not None}
    rho, p, flux = additive["density"], additive["momentum_density"], additive["momentum_flux"]
    with np.errstate(invalid="ignore", divide="ignore"):
        has = rho > 0
        u = np.where(has[..., None], p / np.where(has, rho, 1.0)[..., None], np.nan)
        kin = flux - np.where(has[..., None, None],
                              p[..., :, None] * p[..., None, :]
                              / np.where(has, rho, 1.0)[..., None, None], 0.0)
        dim = float(grid.dimension)  # 2D: the trace over the plane (z components vanish)
        temp = np.where(has, np.trace(kin, axis1=-2, axis2=-1) / (dim * np.where(has, rho, 1)),
                        np.nan)
        num = s[..., layout.index("number")]
        coord = np.where(num > 0, s[..., layout.index("contacts")] / np.where(num > 0, num, 1.0),
                         np.nan)
    stress = kin + additive["contact_stress"]
    data = {
        **additive, "velocity": u, "kinetic_stress": kin, "stress": stress,
        "granular_temperature": temp,
        "pressure": np.trace(stress, axis1=-2, axis2=-1) / float(grid.dimension),
        "coordination_number": coord,
    }
    if gravity is not None:
        data["body_force_density"] = rho[..., None] * np.asarray(gravity, float)
    space = ["species", *grid.resolved_names]
    variables = {}
    for name, arr in data.items():
        extra = arr.ndim - len(space)
        dims = (*space, *(("i",) if extra == 1 else TENSOR[:extra]))
        attrs = dict(ATTRS.get(name) or _layout_attrs(layout, name))
        variables[name] = Var(dims, arr, attrs_2d(name, attrs) if grid.dimension == 2 else attrs)
    coords = {"species": Var(("species",), np.array(["bulk", *labels]),
                             {"long_name": "species label (bulk: all species together)"}),
              "i": Var(("i",), np.array(list("xyz")),
                       {"long_name": "vector component; tensor row"}),
              "j": Var(("j",), np.array(list("xyz")), {"long_name": "tensor column"})}
    for name, mid in grid.coords().items():
        coords[name] = Var((name,), np.asarray(mid, dtype=float),
                           {"long_name": f"{name} (chute frame, cell midpoint)", "units": "d"})
    return Frame(variables, coords)
