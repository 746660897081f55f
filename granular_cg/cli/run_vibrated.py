"""``granflow run-vibrated``: a vertically vibrated bed of a mixture (thesis Sec. 6.3.1)."""

from __future__ import annotations

import math
import sys

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Command
from granular_cg.cli.run_chute import parse_species, run_summary, side_walls
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.dem.params import ChuteParams
from granular_cg.errors import GranflowError


def drive_from(gamma: float | None, frequency: float | None, amplitude: float | None,
               shaking_strength: float | None = None) -> tuple[float, float]:
    """(amplitude, frequency) from any two of Gamma = A w^2 / g, f, A and the shaking
    strength S = (A w)^2 / (g d), w = 2 pi f (thesis Sec. 6.3.1; g = d = 1)."""
    given = {"--gamma": gamma, "--frequency": frequency, "--amplitude": amplitude,
             "--shaking-strength": shaking_strength}
    named = {k: v for k, v in given.items() if v is not None}
    if len(named) != 2:
        raise GranflowError("give exactly two of --gamma, --frequency, --amplitude and "
                            "--shaking-strength")
    for name, v in named.items():
        if not (math.isfinite(v) and v > 0):
            raise GranflowError(f"{name} must be a positive number, got {v}")
    A, w = _amplitude_and_omega(gamma, frequency, amplitude, shaking_strength)
    return float(A), float(w / (2 * math.pi))


def _amplitude_and_omega(gamma: float | None, frequency: float | None,
                         amplitude: float | None, s: float | None) -> tuple[float, float]:
    """A and w = 2 pi f from the two of (Gamma, f, A, S) that are given."""
    w = None if frequency is None else 2 * math.pi * frequency
    if w is None and amplitude is not None:
        w = math.sqrt(gamma / amplitude) if gamma is not None else math.sqrt(s) / amplitude
    if w is None:  # Gamma and S: A w = sqrt(S), A w^2 = Gamma
        w = gamma / math.sqrt(s)
    if amplitude is None:
        amplitude = gamma / w**2 if gamma is not None else math.sqrt(s) / w
    return amplitude, w


@click.command("run-vibrated", cls=Command, short_help="Run a vibrated bed DEM (Ch. 6).",
               context_settings={"show_default": True})
@click.option("-o", "--output", "--out", "out", required=True,
              type=click.Path(file_okay=False),
              help="Run directory (deck, manifest, dumps, restarts, log); --out is the same "
                   "option, as in run-chute.")
@click.option("--engine", type=click.Choice(["lammps", "liggghts"]), default="lammps",
              help="DEM engine (LIGGGHTS: a rough base only).")
@click.option("--base", type=click.Choice(["rough", "flat"]), default="rough",
              help="rough: frozen particles moved by fix move variable; flat: a frictional "
              "plane at z = 0 moved by fix wall/gran wiggle (LAMMPS), its forces dumped.")
@click.option("--gamma", type=float, default=None,
              help="Dimensionless acceleration Gamma = A (2 pi f)^2 / g.")
@click.option("--frequency", type=float, default=None, help="Drive frequency f (1/t).")
@click.option("--amplitude", type=float, default=None, help="Drive amplitude A (d).")
@click.option("--shaking-strength", type=float, default=None,
              help="Shaking strength S = (A 2 pi f)^2 / (g d) (Fig. 6.4 holds it fixed).")
@click.option("--size-ratio", type=opts.RATIO, default=1.4, help="s = d2/d1.")
@click.option("--density-ratio", type=opts.RATIO, default=1.0, help="r = rho2/rho1.")
@click.option("--phi", type=opts.FRACTION, default=0.5, help="Volume fraction of species 1.")
@click.option("--species", multiple=True, metavar="D:RHO:PHI",
              help="A species as diameter:density:volume fraction (repeat; overrides the "
              "ratios; commas are taken too).")
@click.option("--length", type=opts.POSITIVE_LENGTH, default=10.0,
              help="Box length in x (periodic).")
@click.option("--width", type=opts.POSITIVE_LENGTH, default=10.0,
              help="Box width in y (periodic unless --side-walls).")
@click.option("--height", type=opts.POSITIVE_LENGTH, default=10.0,
              help="Bed height H (particle volume).")
@side_walls
@opts.contact_model
@click.option("--t-end", type=opts.POSITIVE_TIME, default=200.0, help="End time of the shaking.")
@click.option("--dump-every", type=opts.POSITIVE_TIME, default=None,
              help="Snapshot interval [default: a tenth of the drive period].")
@click.option("--seed", type=int, default=1, help="Random seed (insertion).")
@click.option("--np", "nprocs", type=opts.COUNT, default=1, help="MPI ranks.")
@click.option("--dry-run", is_flag=True, help="Write deck and manifest only.")
@json_flag
@quiet_flag
def run_vibrated(out: str, gamma: float | None, frequency: float | None,
                 amplitude: float | None, shaking_strength: float | None,
                 species: tuple[str, ...], nprocs: int, dry_run: bool, as_json: bool,
                 quiet: bool, dump_every: float | None, **options) -> None:
    """A bed of a (bi)disperse mixture on a base that oscillates vertically (thesis Sec.
    6.3.1), in a box periodic in x and y (or with --side-walls).

    \b
    The deck is run-chute's with the inclination 0. The bed first settles at rest on the
    still base (the first snapshot is the bed at rest); then the drive starts at time 0:
      --base rough: frozen particles, z_base(t) = z0 + A (1 - cos(2 pi f t))
                    (fix move variable);
      --base flat:  a frictional plane at z = 0, z_base(t) = A (1 - cos(2 pi f t))
                    (fix wall/gran wiggle; its contacts are dumped as f_floor[1..7]).
    Both start at their lowest point with zero velocity; phase zero is the drive's start.
    The manifest records the drive (amplitude, frequency, period, Gamma, S), which
    `coarse-grain --phase-bins N` uses for phase-resolved fields, and the settling.

    \b
    Example:
      granflow run-vibrated -o runs/vib --gamma 3 --frequency 0.3 --t-end 100
    """
    from granular_cg.dem.chute import run_chute

    A, f = drive_from(gamma, frequency, amplitude, shaking_strength)
    period = 1.0 / f
    params = ChuteParams(theta=0.0, species=parse_species(species), np=nprocs,
                         drive_amplitude=A, drive_frequency=f,
                         dump_every=dump_every if dump_every is not None else period / 10,
                         **options)
    command_line = ["granflow", *sys.argv[1:]] if sys.argv else []
    manifest = run_chute(params, out, dry_run=dry_run, quiet=quiet, command_line=command_line)
    summary, line = run_summary(out, manifest)
    d = manifest["drive"]
    summary["drive"] = d
    emit(summary, f"{line}; A = {d['amplitude']:.4g}, f = {d['frequency']:.4g}, "
         f"Gamma = {d['gamma']:.4g}, S = {d['shaking_strength']:.4g}", as_json=as_json,
         quiet=quiet)
