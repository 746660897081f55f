"""``granflow analyze``: measures of other systems of the thesis (Ch. 6)."""

from __future__ import annotations

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Command, Group
from granular_cg.io.output import check_outputs, provenance, write_json


@click.group("analyze", cls=Group, context_settings={"help_option_names": ["-h", "--help"]})
def analyze() -> None:
    """Measures of the thesis's other systems (Ch. 6)."""


@analyze.command("vibrated", cls=Command)
@click.argument("fields", type=click.Path(exists=True, dir_okay=False))
@opts.output("Report JSON: segregation intensity per frame, centre-of-mass rise.")
@opts.plot("Figure: packing density per species, I_s, centres of mass (Figs. 6.3-6.6).")
@click.option("--dumps", default=None, metavar="PATTERN",
              help="Particle dumps for the centres of mass against time (quote the glob).")
@opts.dump_types
@opts.quiet
def vibrated(fields, output, plot, dumps, species_types, boundary_types, dt, quiet):
    """A vibrated bed from its depth profile (coarse-grain --stattype Z, time-averaged or
    phase-resolved with --phase-bins) and, with --dumps, its particles.

    \b
    Example:
      granflow coarse-grain 'runs/vib/dump.*' --stattype Z --phase-bins 8 -o vib.nc
      granflow analyze vibrated vib.nc --dumps 'runs/vib/dump.*' -o vib.json --plot vib.png
    """
    from granular_cg.closures.pipelines import com_from_dumps
    from granular_cg.closures.vibrated import plot_vibrated, vibrated_report
    from granular_cg.errors import InputError
    from granular_cg.io.recognize import NETCDF_ERRORS, netcdf_problem

    check_outputs([output, plot], [fields], runs=[dumps])
    import xarray as xr

    try:
        with xr.open_dataset(fields) as ds:
            ds = ds.load()
    except NETCDF_ERRORS as exc:
        raise InputError(f"cannot read the fields ({netcdf_problem(exc)})", path=fields) from None
    ds.attrs["source"] = fields
    series = (com_from_dumps(dumps, species_types=species_types, boundary_types=boundary_types,
                             dt=dt) if dumps else None)
    report = {**vibrated_report(ds, series), **provenance(), "inputs": [fields, dumps]}
    write_json(report, output)
    if plot:
        plot_vibrated(ds, report, series, plot)
    if not quiet:
        i_s = report["segregation_intensity"]
        click.echo(f"I_s = {min(i_s):.3g} .. {max(i_s):.3g} over {len(i_s)} frame(s)")
