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
@click.option("--log", "log_names", multiple=True, metavar="NAME",
              help="An engine log inside RUN (thermo with time and ke); repeat it for a run "
                   "kept in several logs (default: every LAMMPS/LIGGGHTS log in RUN, the "
                   "run's own and its resumptions', joined in time; 'none': no log).")
@click.option("--dumps", default="dump.*", show_default=True,
              help="Particle dumps inside RUN for the centres of mass ('none': skip).")
@click.option("--window", type=(opts.TIME, opts.TIME), default=None, metavar="TMIN TMAX",
              callback=opts.ordered,
              help="Also judge a candidate steady window (and shade it in --plot).")
@opts.dump_types
@json_flag
@quiet_flag
def steadiness(run, output, plot, log_names, dumps, window, species_types, boundary_types, dt,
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
    from granular_cg.closures.steadiness import plot_steadiness, run_names, run_thermo
    from granular_cg.closures.verdict import check_window, judge

    logs = _logs(run, log_names)
    check_outputs([output, plot], logs,
                  runs=[run, *([] if dumps == "none" else [os.path.join(run, dumps)])])
    thermo = run_thermo(logs) if logs else None
    com = None if dumps == "none" else com_from_dumps(
        os.path.join(run, dumps), species_types=species_types, boundary_types=boundary_types,
        dt=dt)
    if thermo is None and com is None:
        raise InputError("no engine log and no dumps to read", path=run)
    if window is not None:
        check_window(thermo, com, *window)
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


def _logs(run: str, names: tuple[str, ...]) -> list[str]:
    """The logs read: those named (each must exist), none for 'none', else every engine log
    in the run directory."""
    from granular_cg.closures.steadiness import engine_logs

    if names == ("none",):
        return []
    if not names:
        return [str(p) for p in engine_logs(run)]
    paths = [os.path.join(run, n) for n in names]
    for p in paths:
        if not os.path.isfile(p):
            raise InputError(f"no log '{os.path.basename(p)}' in the run directory "
                             "(--log names a file inside RUN)", path=p)
    return paths


def _report(verdict, thermo, com, window, as_json: bool, quiet: bool) -> None:
    """The verdict on stdout (JSON with --json), and that of --window when given."""
    from granular_cg.closures.verdict import window_drifts

    out = verdict.as_dict()
    if thermo is not None:
        out["logs"] = thermo.attrs.get("logs", "")
        out["log_time_source"] = thermo.attrs.get("time_source", "")
    if window is not None:
        drifts = window_drifts(thermo, com, *window, verdict.criterion)
        bad = [d.describe() for d in drifts if d.significant]
        out["window"] = {"tmin": window[0], "tmax": window[1], "steady": not bad,
                         "verdict": (f"window t = {window[0]:g} .. {window[1]:g}: " + (
                             f"not steady ({'; '.join(bad)})" if bad else
                             "no significant drift"))}
    line = out["verdict"] + (f"\n{out['window']['verdict']}" if window is not None else "")
    emit(out, line, as_json=as_json, quiet=quiet)
