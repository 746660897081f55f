"""``granflow steadiness``: kinetic energy and centres of mass of a run against time."""

from __future__ import annotations

import os

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Command
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.errors import InputError
from granular_cg.io.output import check_outputs, provenance, write_netcdf


@click.command("steadiness", cls=Command, short_help="Is the run steady? A verdict and series.")
@click.argument("run", type=click.Path(exists=True, file_okay=False))
@click.option("-o", "--output", type=click.Path(dir_okay=False), default=None,
              help="Also write the series (ke, com, d_com against time) as NetCDF.")
@opts.plot("Figure of the series (.png, .pdf or .svg).")
@click.option("--log", "log_name", default="log.lammps", show_default=True,
              help="The engine's log inside RUN (thermo with time and ke).")
@click.option("--dumps", default="dump.*", show_default=True,
              help="Particle dumps inside RUN for the centres of mass ('none': skip).")
@click.option("--window", type=(opts.TIME, opts.TIME), default=None, metavar="TMIN TMAX",
              callback=opts.ordered,
              help="Also judge a candidate steady window (and shade it in --plot).")
@opts.dump_types
@json_flag
@quiet_flag
def steadiness(run, output, plot, log_name, dumps, window, species_types, boundary_types, dt,
               as_json, quiet):
    """Is the run steady? Prints a verdict, 'steady from t = X' by the criterion it states
    (no significant drift of the kinetic energy, the bulk centre of mass and D_com to the
    end of the run), from the kinetic energy (the log) and the centres of mass of every
    species and D_com (the dumps) against time; --plot draws them, -o writes them.

    \b
    Example:
      granflow steadiness runs/s1.4
      granflow steadiness runs/s1.4 --plot runs/s1.4/steadiness.png --window 800 1500
    """
    from granular_cg.closures.pipelines import com_from_dumps
    from granular_cg.closures.steadiness import plot_steadiness, run_names, thermo_series
    from granular_cg.closures.verdict import judge

    log = os.path.join(run, log_name)
    check_outputs([output, plot], [log],
                  runs=[run, *([] if dumps == "none" else [os.path.join(run, dumps)])])
    thermo = thermo_series(log) if os.path.isfile(log) else None
    com = None if dumps == "none" else com_from_dumps(
        os.path.join(run, dumps), species_types=species_types, boundary_types=boundary_types,
        dt=dt)
    if thermo is None and com is None:
        raise InputError(f"no log '{log_name}' and no dumps to read", path=run)
    verdict = judge(thermo, com)
    if plot:
        names, facts = run_names(run)
        plot_steadiness(thermo, com, plot, window, names=names, run=facts,
                        verdict=("steady from t = " f"{verdict.steady_from:g}"
                                 if verdict.steady_from is not None else
                                 "not steady (see the verdict printed)"))
    if output:
        import xarray as xr

        parts = [p for p in (thermo, None if com is None else com.drop_vars("timestep"))
                 if p is not None]
        ds = xr.merge([p.rename({"time": f"time_{k}"}) for k, p in
                       zip(("log", "dumps"), parts, strict=False)])
        ds.attrs.update({"title": "approach to steady state", **provenance()})
        write_netcdf(ds, output)
    _report(verdict, thermo, com, window, as_json, quiet)


def _report(verdict, thermo, com, window, as_json: bool, quiet: bool) -> None:
    """The verdict on stdout (JSON with --json), and that of --window when given."""
    from granular_cg.closures.verdict import window_drifts

    out = verdict.as_dict()
    if window is not None:
        drifts = window_drifts(thermo, com, *window, verdict.criterion)
        bad = [d.describe() for d in drifts if d.significant]
        out["window"] = {"tmin": window[0], "tmax": window[1], "steady": not bad,
                         "verdict": (f"window t = {window[0]:g} .. {window[1]:g}: " + (
                             f"not steady ({'; '.join(bad)})" if bad else
                             "no significant drift"))}
    line = out["verdict"] + (f"\n{out['window']['verdict']}" if window is not None else "")
    emit(out, line, as_json=as_json, quiet=quiet)
