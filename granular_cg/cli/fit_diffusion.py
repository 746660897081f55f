"""``granflow fit-closure diffusion``: the self-diffusivity normal to the base per species and
height, from the particle trajectories (granular_cg/closures/diffusion.py)."""

from __future__ import annotations

import click

from granular_cg.cli import options as opts
from granular_cg.io.output import check_outputs, write_json


@click.command("diffusion", short_help="Self-diffusivity D(z) per species from the dumps.")
@click.argument("dumps")
@opts.output("Diffusivity JSON to write.")
@click.option("--fields", type=click.Path(exists=True, dir_okay=False), default=None,
              help="Steady fields (stattype Z) whose shear rate scales D as D/(du/dz d^2).")
@opts.time_window
@click.option("--bin", "bin_width", type=float, default=1.0, show_default=True,
              help="Height bin of the starting positions (in the run's length unit).")
@click.option("--lags", default="1,2,5,10", show_default=True,
              help="Lags in snapshots over which the variance is fitted (comma-separated).")
@click.option("--dt", type=float, default=None, help="Time step, where the dumps lack times.")
@click.option("--species-types", default=None, help="As coarse-grain's.")
@click.option("--boundary-types", default=None, help="As coarse-grain's.")
@click.option("-q", "--quiet", is_flag=True, help="No summary line.")
def diffusion(dumps: str, output: str, fields: str | None, tmin: float | None,
              tmax: float | None, bin_width: float, lags: str, dt: float | None,
              species_types: str | None, boundary_types: str | None, quiet: bool) -> None:
    """D(z) normal to the base of every species, from mean squared displacements.

    The displacement dz over a lag, minus the mean drift of the particles of the same
    species starting at the same height, has variance 2 D tau in the diffusive regime;
    D is fitted over the lags and the regime checked (shortest against longest lag). With
    --fields, D/(du/dz d^2) (Utter & Behringer 2004; Fan et al. 2014).

    \b
    Example:
        granflow fit-closure diffusion 'runs/s1.4/dump.*' --fields steady.nc \\
            --tmin 600 --tmax 700 -o diffusion.json
    """
    from granular_cg.closures.diffusion import diffusion_report
    from granular_cg.errors import InputError

    try:
        lag_list = sorted({int(v) for v in lags.split(",") if v.strip()})
    except ValueError:
        raise InputError(f"--lags: expected whole numbers of snapshots, got {lags!r}") from None
    if not lag_list or lag_list[0] < 1:
        raise InputError(f"--lags: expected positive whole numbers, got {lags!r}")
    check_outputs([output], [fields])
    report = diffusion_report(dumps, fields, bin_width=bin_width, lags=lag_list, tmin=tmin,
                              tmax=tmax, dt=dt, species_types=species_types,
                              boundary_types=boundary_types)
    write_json(report, output)
    if quiet:
        return
    for label, s in report["species"].items():
        extra = (f", D/(du/dz d^2) = {s['D_over_shear_d2_mean']:.3g} +- "
                 f"{s['D_over_shear_d2_std']:.2g}" if "D_over_shear_d2_mean" in s else "")
        click.echo(f"species {label}: {s['n_particles']} particles, {s['linear_bins']} of "
                   f"{s['bins']} height bins diffusive{extra}")
