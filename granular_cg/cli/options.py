"""Click options shared by several commands (one definition each), and :class:`Number`,
the one type of every numeric option: finite, in its range, its unit named when refused."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import click

Decorator = Callable[[Any], Any]


class Number(click.ParamType):
    """A finite number (``integer``: a whole number) within ``low`` and ``high`` (each
    excluded with ``low_open``/``high_open``); ``several``: one or more, comma-separated
    (a tuple). A refused value is named with what was expected and ``unit``:
    ``--t-end: expected a finite number > 0 (time, in t = sqrt(d/g)), got inf`` (exit 2)."""

    def __init__(self, unit: str = "", *, low: float | None = None, high: float | None = None,
                 low_open: bool = False, high_open: bool = False, integer: bool = False,
                 several: bool = False) -> None:
        self.unit, self.low, self.high = unit, low, high
        self.low_open, self.high_open = low_open, high_open
        self.integer, self.several = integer, several
        self.name = "integer" if integer else "number"

    def expected(self) -> str:
        """What a valid value is, in words: 'a finite number > 0 (time, ...)'."""
        text = "a whole number" if self.integer else "a finite number"
        bounds = []
        if self.low is not None:
            bounds.append(f"{'>' if self.low_open else '>='} {self.low:g}")
        if self.high is not None:
            bounds.append(f"{'<' if self.high_open else '<='} {self.high:g}")
        text += (" " + " and ".join(bounds)) if bounds else ""
        return text + (f" ({self.unit})" if self.unit else "")

    def _one(self, text: Any, param: click.Parameter | None, ctx: click.Context | None
             ) -> float | int:
        try:
            value = float(text)
        except (TypeError, ValueError):
            self.fail(f"expected {self.expected()}, got {str(text)!r}", param, ctx)
        if not math.isfinite(value) or (self.integer and value != int(value)):
            self.fail(f"expected {self.expected()}, got {text}", param, ctx)
        below = self.low is not None and (value <= self.low if self.low_open
                                          else value < self.low)
        above = self.high is not None and (value >= self.high if self.high_open
                                           else value > self.high)
        if below or above:
            self.fail(f"expected {self.expected()}, got {text}", param, ctx)
        return int(value) if self.integer else value

    def convert(self, value: Any, param: click.Parameter | None,
                ctx: click.Context | None) -> Any:
        if not self.several:
            return self._one(value, param, ctx)
        if isinstance(value, tuple | list):
            return tuple(self._one(v, param, ctx) for v in value)
        parts = [v.strip() for v in str(value).split(",") if v.strip()]
        if not parts:
            self.fail(f"expected {self.expected()}, or several separated by commas, got "
                      f"{value!r}", param, ctx)
        return tuple(self._one(v, param, ctx) for v in parts)


#: the numbers of the reduced units (docs/science.md): d the mean diameter, t = sqrt(d/g)
LENGTH_UNIT = "mean diameters d"
TIME_UNIT = "time, in t = sqrt(d/g)"
POSITIVE_LENGTH = Number(LENGTH_UNIT, low=0, low_open=True)
POSITIVE_TIME = Number(TIME_UNIT, low=0, low_open=True)
TIME = Number(TIME_UNIT)
RATIO = Number("a ratio", low=0, low_open=True)
COUNT = Number("a count", low=1, integer=True)
INCLINATION = Number("degrees", low=0, high=90, high_open=True)
FRACTION = Number("a fraction", low=0, high=1)
#: kernel widths and time half-widths: one, or several for a scan (``0.1,0.2,0.4``)
WIDTHS = Number(LENGTH_UNIT, low=0, low_open=True, several=True)
TIME_WIDTHS = Number(TIME_UNIT, low=0, low_open=True, several=True)


def ordered(_ctx: click.Context, param: click.Parameter, value: Any) -> Any:
    """A callback: a (low, high) pair whose low is below its high (``--window 9 1`` is
    refused)."""
    if value is not None and not value[0] < value[1]:
        raise click.BadParameter(f"expected the first value below the second, got "
                                 f"{value[0]:g} {value[1]:g}", param=param)
    return value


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


quiet = click.option("-q", "--quiet", is_flag=True,
                     help="No progress bar and no summary line (warnings and errors still go "
                          "to stderr).")

time_window = _apply([
    click.option("--tmin", type=TIME, default=None,
                 help="Average only snapshots at or after this time (steady part)."),
    click.option("--tmax", type=TIME, default=None,
                 help="Average only snapshots at or before this time."),
])


def z_base(what: str) -> Decorator:
    """``--z-base Z``: the height of the top of the base."""
    return click.option("--z-base", type=Number(LENGTH_UNIT), default=0.0, show_default=True,
                        help=what)


def ke_drift_limit(fit: str) -> Decorator:
    """``--ke-drift-limit``: the kinetic-energy half of the fits' steadiness rule."""
    from granular_cg.closures.verdict import KE_DRIFT_LIMIT

    return click.option(
        "--ke-drift-limit", type=Number("a fraction of the mean", low=0, low_open=True),
        default=KE_DRIFT_LIMIT, show_default=True, metavar="FRAC",
        help=f"With --steady-tolerance, also leave out of the {fit} fit flows whose kinetic "
             "energy drifts by more than FRAC of its mean over the averaging window (and by "
             "more than two standard errors of the drift): the drift coarse-grain records "
             "from the run's logs (attribute ke_drift). A flow whose file records none is "
             "judged by its friction only, with a warning.")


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
    click.option("--theta", type=Number("degrees", low=-90, high=90), default=None,
                 metavar="DEG",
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
    click.option("--tc", type=POSITIVE_TIME, default=0.005, help="Collision time (sqrt(d/g))."),
    click.option("--restitution", type=Number("a coefficient", low=0, high=1, low_open=True),
                 default=0.88, help="Normal restitution e."),
    click.option("--friction", type=Number("a coefficient", low=0), default=0.5,
                 help="Sliding friction mu_c."),
])
