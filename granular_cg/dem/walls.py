"""LAMMPS deck blocks for the walls: the floor wall, and flat or rough side walls of a
laboratory chute (thesis Sec. 6.3.2).

Every ``fix wall/gran`` acting on the flowing particles is defined with ``contacts``, and
its per-atom columns ``f_ID[1..7]`` (contact flag, force, contact point) are dumped, so that
coarse-grain takes the wall forces into the boundary traction (docs/formats.md, "Wall
contacts"); the manifest names the fixes in ``dumps.wall_fixes``.

- The floor wall lies below the rough base (a safety net: the flow rests on the frozen
  particles), or is the base itself at z = 0 for a vibrated bed on a flat base.
- Flat side walls are frictional planes at y = 0 and y = W (``--wall-friction``).
- Rough side walls are the frozen base turned upright (:mod:`granular_cg.dem.layout`):
  copies of it, rotated about the x axis, stacked at y in [-1.7, 0] and [W, W + 1.7] from
  z = 0 to the top of the box, with a flat wall behind each as the floor wall is behind the
  base. They are boundary particles of the base's type, so their contacts are in the
  contact dumps and in the boundary traction like the base's.
"""

from __future__ import annotations

import math

from granular_cg.dem.layout import Layout
from granular_cg.dem.params import ChuteParams, ContactConstants
from granular_cg.io.walls import wall_columns

FLOOR, SIDE = "floor", "side"
#: the rough walls start at the base's top
ROUGH_WALL_BOTTOM = 0.0


def wall_fixes(p: ChuteParams, layout: Layout | None = None) -> list[str]:
    """IDs of the wall/gran fixes whose contacts are dumped (floor first); the layout is
    not needed (the LAMMPS fixes dump their own contact points)."""
    return [FLOOR] + ([SIDE] if p.side_walls != "none" else [])


def dump_columns(p: ChuteParams) -> str:
    """The per-atom wall-contact columns of the particle dump."""
    return " ".join(c for fix in wall_fixes(p) for c in wall_columns(fix))


def wall_gran(fix_id: str, group: str, c: ContactConstants, mu: float, plane: str,
              gamma_n: float | None = None, gamma_t: float | None = None) -> str:
    """One ``fix wall/gran hooke/history`` line with the particles' spring constants."""
    gn = c.gamma_n_per_mass if gamma_n is None else gamma_n
    gt = c.gamma_t_per_mass if gamma_t is None else gamma_t
    return (f"fix             {fix_id} {group} wall/gran hooke/history {c.k_n!r} {c.k_t!r} "
            f"{gn!r} {gt!r} {float(mu)!r} 1 {plane}")


def floor_z(p: ChuteParams, layout: Layout) -> float:
    """The floor wall's height: the flat base at z = 0, else below the rough base."""
    return 0.0 if p.base == "flat" else layout.floor_z


def floor_wall(p: ChuteParams, layout: Layout, motion: str = "") -> str:
    """The floor wall on the flowing particles (``motion``: a wiggle keyword, or none)."""
    plane = f"zplane {floor_z(p, layout)!r} NULL{motion} contacts"
    return wall_gran(FLOOR, "flow", p.contacts(), p.friction, plane)


def side_friction(p: ChuteParams) -> float:
    """Friction of the flat side walls (``--wall-friction``, default the particles')."""
    return p.friction if p.wall_friction is None else float(p.wall_friction)


def side_planes(p: ChuteParams, layout: Layout) -> tuple[float, float]:
    """y of the flat side walls: the channel's faces, or behind the rough walls."""
    if p.side_walls == "rough":
        return layout.box_ylo + 0.5, layout.box_yhi - 0.5
    return 0.0, float(p.width)


def side_wall(p: ChuteParams, layout: Layout) -> str:
    """The flat side walls on the flowing particles (a comment when periodic in y)."""
    if p.side_walls == "none":
        return "# periodic in y: no side walls"
    lo, hi = side_planes(p, layout)
    return wall_gran(SIDE, "flow", p.contacts(), side_friction(p),
                     f"yplane {lo!r} {hi!r} contacts")


def settle_side(p: ChuteParams, layout: Layout, gamma_n: float) -> tuple[str, str]:
    """The flat walls the base settles between, and their removal (flat side walls only:
    the base under rough walls settles periodic in y)."""
    if p.side_walls != "flat":
        return "# periodic in y while the base settles", "# (no settling walls)"
    plane = f"yplane 0.0 {float(p.width)!r}"
    return (wall_gran("settle_side", "base", p.contacts(), 0.0, plane, gamma_n, 0.0),
            "unfix           settle_side")


def rough_walls(p: ChuteParams, layout: Layout, base_type: int) -> str:
    """Copies of the frozen base turned upright into walls at y = 0 and y = W (the base
    settled periodic in y across the box, so stacked copies join without a seam)."""
    if p.side_walls != "rough":
        return "# no rough side walls"
    span = layout.box_yhi - layout.box_ylo
    copies = max(1, math.ceil((layout.box_zhi - ROUGH_WALL_BOTTOM) / span))
    depth, w = layout.slice_lo_depth - layout.slice_hi_depth, float(p.width)
    lines = [
        "# rough side walls (thesis Sec. 6.3.2): copies of the frozen base, turned upright",
        f"# about the x axis and stacked {copies} high from z = {ROUGH_WALL_BOTTOM:g}, centres "
        f"in y in [{-depth:g}, 0] and [{w:g}, {w + depth:g}]",
        "variable        nbase0 equal $(count(base))",
        "set             group base image NULL 0 NULL",
        "change_box      all boundary p f fm",
        "write_data      base.data nocoeff",
    ]
    for k in range(copies):
        bottom = ROUGH_WALL_BOTTOM + k * span
        lines += _copy(f"wall_lo{k}", _lo_rotation(layout, bottom))
        lines += _copy(f"wall_hi{k}", _hi_rotation(p, layout, bottom))
    lines += [f"group           base type {base_type}", 'shell           rm -f base.data',
              "variable        nwall equal count(base)-v_nbase0",
              'print           "granflow: wall particles ${nwall}"']
    return "\n".join(lines)


def _copy(group: str, rotation: str) -> list[str]:
    return [f"read_data       base.data add append group {group}",
            f"displace_atoms  {group} rotate {rotation} units box",
            f"group           {group} delete"]


def _lo_rotation(layout: Layout, bottom: float) -> str:
    """-90 degrees about x through y = z = c: y' = z (the base's depth), z' = 2c - y."""
    c = 0.5 * (bottom + layout.box_yhi)
    return f"0.0 {c!r} {c!r} 1 0 0 -90"


def _hi_rotation(p: ChuteParams, layout: Layout, bottom: float) -> str:
    """+90 degrees about x through (py, pz): y' = W - z, z' = y - ylo + bottom."""
    w = float(p.width)
    pz = 0.5 * (w + bottom - layout.box_ylo)
    py = 0.5 * (w - bottom + layout.box_ylo)
    return f"0.0 {py!r} {pz!r} 1 0 0 90"


def wall_context(p: ChuteParams, layout: Layout, base_type: int,
                 settle_gamma_n: float) -> dict[str, object]:
    """The walls' placeholders of the LAMMPS templates."""
    settle, unsettle = settle_side(p, layout, settle_gamma_n)
    return {
        "y_boundary": "f" if p.side_walls == "flat" else "p",
        "floor_wall": floor_wall(p, layout), "side_walls": side_wall(p, layout),
        "settle_side": settle, "unsettle_side": unsettle,
        "rough_walls": rough_walls(p, layout, base_type),
        "wall_columns": dump_columns(p),
    }
