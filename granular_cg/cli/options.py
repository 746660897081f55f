"""Click options shared by several commands (one definition each)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

Decorator = Callable[[Any], Any]


def _apply(options: list[Decorator]) -> Decorator:
    def decorate(f: Any) -> Any:
        for opt in reversed(options):
            f = opt(f)
        return f

    return decorate


def output(what: str) -> Decorator:
    """``-o/--output FILE`` (required)."""
    return click.option("-o", "--output", required=True, type=click.Path(dir_okay=False),
                        help=what)


def figure_path(_ctx: click.Context, _param: click.Parameter, value: str | None) -> str | None:
    """A --plot path whose ending names a figure format (.png, .pdf, .svg)."""
    from granular_cg.errors import InputError
    from granular_cg.io.output import figure_format

    if value is not None:
        try:
            figure_format(value)
        except InputError as exc:
            raise click.BadParameter(str(exc)) from None
    return value


def plot(what: str = "Figure (.png, .pdf or .svg).") -> Decorator:
    """``--plot FILE``: the format from the ending (.png, .pdf, .svg)."""
    return click.option("--plot", type=click.Path(dir_okay=False), default=None, help=what,
                        callback=figure_path)


quiet = click.option("-q", "--quiet", is_flag=True, help="No progress bar.")

time_window = _apply([
    click.option("--tmin", type=float, default=None,
                 help="Average only snapshots at or after this time (steady part)."),
    click.option("--tmax", type=float, default=None,
                 help="Average only snapshots at or before this time."),
])


def z_base(what: str) -> Decorator:
    """``--z-base Z``: the height of the top of the base."""
    return click.option("--z-base", type=float, default=0.0, show_default=True, help=what)


def outputs(what: str, figure: str = "Figure (.png, .pdf or .svg).") -> Decorator:
    """``-o/--output``, ``--plot`` and ``-q/--quiet`` together."""
    return _apply([output(what), plot(figure), quiet])


#: how atom types map to species and the boundary, and the time step: every command that
#: reads particle dumps takes these, spelled and meant the same (a manifest is a convenience)
dump_types = _apply([
    click.option("--species-types", default=None, metavar="MAP",
                 help="Atom types of each species as LABEL:TYPES, e.g. '1:1,2:2' or "
                 "'small:1+3,large:2' (default: from the manifest)."),
    click.option("--boundary-types", default=None, metavar="TYPES|none",
                 help="Atom types of the boundary (frozen base), or 'none'."),
    click.option("--dt", type=float, default=None,
                 help="Time step, where dumps lack ITEM: TIME (default: the manifest's)."),
])

#: the gravity vector of a run without a manifest: given, or an inclination and a normal axis
gravity_frame = _apply([
    click.option("--gravity", type=(float, float, float), default=None, metavar="GX GY GZ",
                 help="Gravity vector for the body force and the flow's frame (default: from "
                 "the manifest)."),
    click.option("--theta", type=float, default=None, metavar="DEG",
                 help="Instead of --gravity: unit gravity tilted by DEG degrees from "
                 "-NORMAL towards the downslope axis (x; y when the normal is x)."),
    click.option("--normal-axis", type=click.Choice(["x", "y", "z"]), default="z",
                 show_default=True, help="With --theta: the axis normal to the base."),
])


def gravity_vector(gravity: tuple[float, float, float] | None, theta: float | None,
                   normal_axis: str = "z") -> tuple[float, float, float] | None:
    """The gravity of ``--gravity``, or of ``--theta`` with ``--normal-axis``, or None."""
    import math

    from granular_cg.errors import InputError

    if theta is None:
        return gravity
    if gravity is not None:
        raise InputError("give --gravity or --theta (with --normal-axis), not both")
    normal = "xyz".index(normal_axis)
    down = 1 if normal == 0 else 0
    g = [0.0, 0.0, 0.0]
    g[normal] = -math.cos(math.radians(theta))
    g[down] = math.sin(math.radians(theta))
    return g[0], g[1], g[2]


#: contact dumps and the run manifest, for the commands that read whole runs
dump_sources = _apply([
    click.option("--contacts", default="auto", metavar="PATTERN|auto|none",
                 help="Contact dumps: 'auto' finds contacts.<step> beside dump.<step>."),
    click.option("--contact-columns", default=None, metavar="MAP",
                 help="Contact column map or preset, e.g. 'lammps-pair-local' or "
                 "'id1=c_p[1],id2=c_p[2],f=c_f[1]:c_f[2]:c_f[3]'."),
    click.option("--manifest", default="auto", metavar="PATH|auto|none",
                 help="Run manifest (species, boundary types, dt, gravity)."),
])

#: the linear spring-dashpot contact of the thesis (Sec. 2.3), shared by the deck writers
contact_model = _apply([
    click.option("--tc", type=float, default=0.005, help="Collision time (sqrt(d/g))."),
    click.option("--restitution", type=float, default=0.88, help="Normal restitution e."),
    click.option("--friction", type=float, default=0.5, help="Sliding friction mu_c."),
])
