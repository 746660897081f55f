"""``granflow fit-closure rheology``: mu(I) and phi(I) from steady runs, checked on flows
held out of the fit (granular_cg/closures/rheology.py)."""

from __future__ import annotations

import math

import click

from granular_cg.cli import options as opts
from granular_cg.io.output import check_outputs, write_json


@click.command("rheology", short_help="Local rheology mu(I), phi(I) from steady runs.")
@click.argument("fields", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@opts.output("Rheology JSON to write.")
@opts.time_window
@click.option("--arrest-froude", type=float, default=0.02, show_default=True,
              help="Runs with F below this are arrested and left out.")
@click.option("--d", "grain_d", type=float, default=1.0, show_default=True,
              help="Mean grain diameter (the I of GDR MiDi uses it).")
@click.option("--rho-p", type=float, default=6.0 / math.pi, show_default=True,
              help="Intrinsic density of the grains (reduced units: 6/pi).")
@click.option("--min-volume-fraction", type=opts.FRACTION, default=None, metavar="PHI",
              help="Leave out flows whose depth-averaged volume fraction is below PHI (0.3: "
                   "a granular gas, not a dense flow); they are listed in the JSON.")
@click.option("--steady-tolerance", type=opts.Number("a tolerance", low=0), default=0.01,
              show_default=True, metavar="TOL",
              help="Leave out flows whose depth-averaged friction differs from tan(theta) by "
                   "more than TOL (relative; 0.01: within 1 %): they are not steady (Eq. 2.3) "
                   "and their local friction is not the rheology's; they are listed in the "
                   "JSON. A large TOL keeps every flow.")
@opts.ke_drift_limit("rheology")
@click.option("-q", "--quiet", is_flag=True, help="No summary line.")
def rheology(fields: tuple[str, ...], output: str, tmin: float | None, tmax: float | None,
             arrest_froude: float, grain_d: float, rho_p: float,
             min_volume_fraction: float | None, steady_tolerance: float | None,
             ke_drift_limit: float, quiet: bool) -> None:
    """Fit mu(I) = mu_s + (mu_2 - mu_s)/(I0/I + 1) and phi(I) = phi_max - b I.

    Each FIELDS file is one steady run (stattype Z). Points are per height: the inertial
    number I = (du/dz) d/sqrt(sigma_zz/rho_p), mu = -sigma_xz/sigma_zz and the volume
    fraction, in cells at least 2 d above the base and below the surface. Arrested runs
    are left out, with --min-volume-fraction dilute ones and with --steady-tolerance those not
    yet steady. Each flow's mean velocity is
    then predicted from a fit without it (the Bagnold profile of mu(I) = tan theta) and
    compared with the DEM's.

    \b
    Example:
        granflow fit-closure rheology validation/data/steady/mono_*.nc -o rheology.json
    """
    from granular_cg.closures.rheology import rheology_report

    check_outputs([output], list(fields))
    report = rheology_report(list(fields), tmin=tmin, tmax=tmax, arrest_froude=arrest_froude,
                             d=grain_d, rho_p=rho_p, min_volume_fraction=min_volume_fraction,
                             steady_tolerance=steady_tolerance,
                             ke_drift_limit=ke_drift_limit)
    write_json(report, output)
    if quiet:
        return
    r = report["rheology"]
    u = r["uncertainty"]
    held = report["held_out_rms_error"]

    def num(v: float | None, spec: str) -> str:  # JSON's null: unknown
        return "nan" if v is None else format(v, spec)

    click.echo(f"mu_s={num(r['mu_s'], '.4g')}+-{num(u['mu_s'], '.2g')} "
               f"mu_2={num(r['mu_2'], '.4g')}+-{num(u['mu_2'], '.2g')} "
               f"I0={num(r['I0'], '.4g')}+-{num(u['I0'], '.2g')} "
               f"phi_max={num(r['phi_max'], '.4g')} b={num(r['b'], '.4g')} "
               f"({r['n_points']} points, {r['n_flows']} flows); held-out mean velocity rms "
               + ("error " + format(held, ".1%") if held is not None else
                  "error unknown (no flow to hold out: one flow only)"))
