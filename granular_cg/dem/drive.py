"""LAMMPS deck blocks for the base of a vibrated bed (thesis Sec. 6.3.1): the kind of base,
the settling of the bed at rest and the start of the drive.

The drive is z_base(t) = A sin(2 pi f t) for a rough base of frozen particles (``fix move
wiggle``) and z_base(t) = A (1 - cos(2 pi f t)) for a flat base (``fix wall/gran ...
wiggle``, which starts at its lowest point at rest); both start at time 0 of the dumps,
after the bed has settled on the still base, so the first snapshot is the bed at rest.
"""

from __future__ import annotations

from granular_cg.dem.deck import render
from granular_cg.dem.layout import Layout
from granular_cg.dem.params import ChuteParams
from granular_cg.dem.walls import floor_wall

ENGINE = "lammps"
FREEZE = "fix             frozen base freeze"


def wiggle_particles(p: ChuteParams) -> str:
    """The rough base moved as A sin(2 pi f t) along z (also LIGGGHTS's syntax)."""
    d = p.drive
    assert d is not None
    return (f"fix             drive base move wiggle 0.0 0.0 {d['amplitude']!r} "
            f"{d['period']!r} units box")


def wiggle_wall(p: ChuteParams, layout: Layout) -> str:
    """The flat base (the floor wall at z = 0) moved as A (1 - cos(2 pi f t)) along z."""
    d = p.drive
    assert d is not None
    return floor_wall(p, layout, f" wiggle z {d['amplitude']!r} {d['period']!r}")


def drive_start(p: ChuteParams, layout: Layout) -> str:
    """The still base gives way to the moving one (after ``reset_timestep 0``: both motions
    are time-dependent fixes, measured from their definition)."""
    if p.base == "flat":
        return "unfix           floor\n" + wiggle_wall(p, layout)
    return "unfix           frozen\n" + wiggle_particles(p)


def resume_base(p: ChuteParams, layout: Layout) -> str:
    """The base and floor wall of a resumed run (fix move keeps its time origin in the
    restart file; a resumed flat base is refused, see :func:`granular_cg.dem.chute`)."""
    if p.drive is None:
        return FREEZE + "\n" + floor_wall(p, layout)
    if p.base == "flat":
        return FREEZE + "\n" + wiggle_wall(p, layout)
    return wiggle_particles(p) + "\n" + floor_wall(p, layout)


def drive_context(p: ChuteParams, layout: Layout, ctx: dict) -> dict[str, object]:
    """The base's placeholders of the LAMMPS templates (``ctx``: the other values)."""
    base = render(ENGINE, f"base.{p.base}.tmpl", ctx)
    if p.drive is None:
        settle = "# a chute: the flow starts at once"
    else:
        settle = render(ENGINE, "bed_settle.tmpl", {**ctx, "drive_start": drive_start(p, layout)})
    return {"base_section": base, "bed_settle": settle, "resume_base": resume_base(p, layout)}
