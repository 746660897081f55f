"""``granflow analyze``: measures of other systems of the thesis (Ch. 6)."""

from __future__ import annotations

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Command, Group
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.io.output import check_outputs, provenance, write_json


@click.group("analyze", cls=Group, short_help="Measures of the vibrated bed (Ch. 6).",
             context_settings={"help_option_names": ["-h", "--help"]})
def analyze() -> None:
    """Measures of the thesis's other systems (Ch. 6)."""


@analyze.command("vibrated", cls=Command, short_help="Packing, rise and mixing of a vibrated bed.")
@click.argument("fields", type=click.Path(exists=True, dir_okay=False))
@opts.output("Report JSON: segregation intensity per frame, centre-of-mass rise.")
@opts.plot("Figure: packing density per species, I_s, centres of mass (Figs. 6.3-6.6).")
@click.option("--dumps", default=None, metavar="PATTERN",
              help="Particle dumps for the centres of mass against time (quote the glob).")
@click.option("--shuffles", type=click.IntRange(min=0), default=10, show_default=True,
              help="With --dumps: the random-mix baseline of I_s from this many permutations "
              "of the grains' species labels (0: none).")
@opts.dump_types
@json_flag
@quiet_flag
def vibrated(fields, output, plot, dumps, shuffles, species_types, boundary_types, dt,
             as_json, quiet):
    """A vibrated bed from its depth profile (coarse-grain --stattype Z, time-averaged or
    phase-resolved with --phase-bins) and, with --dumps, its particles: the centres of mass
    and, beside I_s, what a random mix of the same grains gives (their species labels
    permuted, the profile coarse-grained as the fields were: docs/science.md).

    \b
    Example:
      granflow coarse-grain 'runs/vib/dump.*' --stattype Z --phase-bins 10 -o vib.nc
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
    baseline = None
    if dumps and shuffles:
        from granular_cg.closures.vibrated import shuffled_baseline
        from granular_cg.io.stream import open_source

        source = open_source(dumps, contacts=None, species_types=species_types,
                             boundary_types=boundary_types, dt=dt)
        baseline = shuffled_baseline(ds, source, permutations=shuffles)
    report = {**vibrated_report(ds, series, baseline), **provenance(), "inputs": [fields, dumps]}
    write_json(report, output)
    if plot:
        plot_vibrated(ds, report, series, plot)
    from granular_cg.closures.vibrated import describe_intensity

    emit(report, describe_intensity(report), as_json=as_json, quiet=quiet)
