"""``granflow fit-closure``: closure laws from coarse-grained fields (thesis Ch. 2, 4, 5)."""

from __future__ import annotations

from pathlib import Path

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Group
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.io.output import check_outputs, write_json, write_netcdf
from granular_cg.io.source import expand_paths


def _parse_fixed(values: tuple[str, ...]) -> dict[str, float]:
    out = {}
    for item in values:
        name, sep, value = item.partition("=")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            sep = ""
        if not sep:
            raise click.BadParameter(f"expected NAME=VALUE, got '{item}'", param_hint="--fix")
    return out


@click.group("fit-closure", cls=Group, short_help="Closure laws fitted to the fields.",
             context_settings={"help_option_names": ["-h", "--help"]})
def fit_closure() -> None:
    """Fit closure laws to the fields that 'granflow coarse-grain' writes.

    \b
    friction          Pouliquen/Weinhart law mu(h, F) from runs at several angles and heights
    segregation       stress fractions, B^nu and D_com of one bidisperse run
    segregation-map   D_com over (s, r) from many runs and the exponent a of s^a = r
    rheology          local rheology mu(I), phi(I), checked on flows held out of the fit
    diffusion         self-diffusivity D(z) per species from the particle trajectories
    segregation-velocity  segregation velocity laws from transients, diffusive flux removed
    """


@fit_closure.command("friction", short_help="Friction law mu(h, F) from steady runs.")
@click.argument("fields", nargs=-1, required=True, type=click.Path(exists=True, dir_okay=False))
@opts.output("Friction-law JSON to write (read by 'granflow solve shallow').")
@opts.plot("Figure of F against h/h_stop and of h_stop(theta) (.png, .pdf, .svg).")
@opts.time_window
@opts.z_base("Height of the top of the rough base (the basal friction is read there).")
@click.option("--surface-fraction", type=opts.FRACTION, default=0.5, show_default=True,
              help="The free surface is where the volume fraction drops below this fraction "
                   "of its maximum (second flow-height estimate).")
@click.option("--arrest-froude", type=opts.Number("a Froude number", low=0), default=0.02,
              show_default=True,
              help="Runs with F below this are arrested: the thickest one at each angle "
                   "gives h_stop there.")
@click.option("--hstop-estimate", type=click.Choice(["arrested", "bracket", "none"]),
              default="arrested", show_default=True,
              help="h_stop at an angle: the thickest arrested run (a lower bound), the "
                   "geometric mean of it and the thinnest flowing run at that angle, or none "
                   "(arrested runs give no h_stop point: take them from --hstop scans).")
@click.option("--hstop", "hstop_csv", type=click.Path(exists=True, dir_okay=False),
              multiple=True,
              help="h_stop points: a CSV table (columns theta in degrees, h_stop) or the JSON "
                   "of 'granflow analyze arrest' (its bracket's midpoint). Repeatable.")
@click.option("--fix", multiple=True, metavar="NAME=VALUE",
              help="Hold a parameter (delta1, delta2, A, beta, gamma) fixed. Repeatable.")
@click.option("--steady-tolerance", type=float, default=None, metavar="TOL",
              help="Leave out flowing runs whose depth-averaged friction differs from "
                   "tan(theta) by more than TOL (relative; 0.01: within 1 %): they are not "
                   "steady (thesis Eq. 2.3); they are listed in the JSON [default: keep all].")
@opts.ke_drift_limit("friction")
@click.option("--min-volume-fraction", type=opts.FRACTION, default=None, metavar="PHI",
              help="Leave out flowing runs whose depth-averaged volume fraction is below PHI "
                   "(0.3: dilute, collisional flows; the law is one of dense flows); they are "
                   "listed in the JSON [default: keep all, and warn below 0.3].")
@click.option("--weighting", type=click.Choice(["groups", "uniform"]), default="groups",
              show_default=True,
              help="groups: the F residuals and the ln h_stop residuals each on their own "
                   "scale, estimated from their own scatter (iterated); uniform: one scale "
                   "for both.")
@click.option("--profile", "profiled", multiple=True,
              type=click.Choice(["delta1", "delta2", "A", "beta", "gamma"]),
              help="Also give this parameter's profile-likelihood interval (chi^2 within 1 "
                   "of its minimum, the others refitted): it need not be symmetric. "
                   "Repeatable.")
@click.option("--d", "grain_d", type=opts.POSITIVE_LENGTH, default=None,
              help="Grain diameter the law is scaled by [default: the bulk 'diameter' "
                   "coordinate of the first file, else 1].")
@json_flag
@quiet_flag
def friction(fields: tuple[str, ...], output: str, plot: str | None, tmin: float | None,
             tmax: float | None, z_base: float, surface_fraction: float, arrest_froude: float,
             hstop_estimate: str, hstop_csv: tuple[str, ...], fix: tuple[str, ...],
             steady_tolerance: float | None, ke_drift_limit: float,
             min_volume_fraction: float | None, weighting: str, profiled: tuple[str, ...],
             grain_d: float | None, as_json: bool, quiet: bool) -> None:
    """Fit mu(h, F) (Eq. 2.5-2.7) to steady runs at several angles and heights.

    Each FIELDS file is one steady run (stattype Z). From each the flow height h (mass
    hold-up over the mass-weighted mean density), the depth-averaged velocity, F, K, alpha,
    the basal friction and the Bagnold exponent are measured; then (delta1, delta2, A, beta,
    gamma) are fitted jointly by nonlinear least squares, with standard errors.

    \b
    Example:
        granflow fit-closure friction runs/theta*/steady.nc -o friction.json --plot f.png
    """
    from granular_cg.closures.pipelines import fit_friction_from_files
    from granular_cg.continuum.friction import save_friction_law

    check_outputs([output, plot], [*fields, *hstop_csv])
    fixed = _parse_fixed(fix)
    res = fit_friction_from_files(
        fields, tmin=tmin, tmax=tmax, z_base=z_base, surface_fraction=surface_fraction,
        arrest_froude=arrest_froude, hstop_estimate=hstop_estimate, hstop_csv=hstop_csv,
        fixed=fixed, d=grain_d, steady_tolerance=steady_tolerance,
        min_volume_fraction=min_volume_fraction, weighting=weighting,
        ke_drift_limit=ke_drift_limit)
    law, fit, flow, hstop = res.law, res.fit, res.flow, res.hstop
    if profiled:
        from granular_cg.closures.friction_fit import profile_interval

        law.extra["profile"] = {name: profile_interval(flow, hstop, fit, name, d=law.d,
                                                       fixed=fixed)
                                for name in dict.fromkeys(profiled) if name not in fixed}
    save_friction_law(law, output)
    if plot:
        from granular_cg.closures.plots import plot_friction

        plot_friction(law, flow, hstop, plot)
    u = law.uncertainty
    names = ("delta1", "delta2", "A", "beta", "gamma")
    summary = {"output": output, **{k: getattr(law, k) for k in names},
               "uncertainty": {k: u.get(k) for k in names}, "rms": fit.rms,
               "n_flowing": len(flow), "n_hstop": len(hstop), "weighting": fit.weighting,
               "residual_scales": fit.scales}
    if fit.note:
        click.echo(f"granflow: warning: {fit.note}", err=True)
    scales = "".join(f" s_{k}={v['scale']:.3g}" for k, v in fit.scales.items())
    for name, pi in law.extra.get("profile", {}).items():
        summary.setdefault("profile", {})[name] = [pi["low"], pi["high"]]
        ends = ("open" if v is None else f"{v:.4g}" for v in (pi["low"], pi["high"]))
        scales += f" {name} in [{', '.join(ends)}]"
    emit(summary, " ".join(f"{k}={getattr(law, k):.6g}+-{_fmt(u.get(k))}" for k in names)
         + f" rms={fit.rms:.3g}{scales} ({len(flow)} flowing, {len(hstop)} h_stop points)",
         as_json=as_json, quiet=quiet)


def _fmt(v: float | None) -> str:
    return "nan" if v is None else f"{v:.2g}"


@fit_closure.command("segregation", short_help="B^nu and D_com of one run.")
@click.argument("fields", type=click.Path(exists=True, dir_okay=False))
@opts.output("Segregation JSON to write.")
@opts.plot("Figure of the stress fractions and the centre-of-mass series.")
@opts.time_window
@opts.z_base("Height of the top of the base: fractions are taken above it and centres "
              "of mass are measured from it.")
@click.option("--vf-fraction", type=opts.FRACTION, default=0.5, show_default=True,
              help="Use depths where the bulk volume fraction is at least this fraction of "
                   "its maximum (the dense layer; the dilute surface is noisy).")
@click.option("--dumps", default=None, metavar="PATTERN",
              help="Particle dumps (glob, quote it) for D_com and the centre-of-mass series.")
@click.option("--manifest", default="auto", show_default=True,
              help="manifest.json of the dumps ('auto': beside them; 'none': use the "
                   "manifest stored in FIELDS).")
@click.option("--com-output", type=click.Path(dir_okay=False), default=None,
              help="NetCDF file for the centre-of-mass time series (from --dumps).")
@click.option("--theta", type=opts.INCLINATION, default=None,
              help="Inclination (degrees) [default: from FIELDS: its theta_deg, its "
                   "manifest, or the angle of its gravity vector].")
@opts.dump_types
@json_flag
@quiet_flag
def segregation(fields: str, output: str, plot: str | None, tmin: float | None,
                tmax: float | None, z_base: float, vf_fraction: float, dumps: str | None,
                manifest: str, com_output: str | None, theta: float | None,
                species_types: str | None, boundary_types: str | None, dt: float | None,
                as_json: bool, quiet: bool) -> None:
    """Stress fractions, B^nu (Eq. 5.13-5.16) and D_com (Sec. 4.3.2) of one run.

    FIELDS is a steady profile (stattype Z) with contact_stress and kinetic_stress. B is
    fitted for the contact, kinetic and total stress of every species. With --dumps the
    particle snapshots give D_com = (COM2 - COMB)/COMB and its time series (to judge
    steadiness: its drift over [tmin, tmax] is reported); without, D_com_fields comes from
    the partial density profiles.

    \b
    Example:
        granflow fit-closure segregation runs/s1.4/steady.nc -o seg.json --plot fr.png \\
            --dumps 'runs/s1.4/dump.*' --tmin 500
    """
    from granular_cg.closures.pipelines import segregation_from_files
    from granular_cg.closures.segregation_fit import STRESS_PARTS, stress_fractions
    from granular_cg.progress import progress_bar

    if com_output and not dumps:
        raise click.UsageError("--com-output needs --dumps")
    dump_files = expand_paths([dumps]) if dumps else []
    check_outputs([output, plot, com_output],
                  [fields, None if manifest in ("auto", "none") else manifest],
                  runs=dump_files)
    with progress_bar(None, quiet=quiet or not dumps, desc="snapshots", unit="snap") as bar:
        res = segregation_from_files(fields, tmin=tmin, tmax=tmax, z_base=z_base,
                                     vf_fraction=vf_fraction, dumps=dumps,
                                     manifest=None if manifest == "none" else manifest,
                                     progress=bar.update, theta=theta,
                                     species_types=species_types,
                                     boundary_types=boundary_types, dt=dt)
    result, prof, series = res.report, res.profile, res.series
    labels = result["species"]
    if series is not None and "d_com" in series:
        from granular_cg.closures.verdict import unsteady_warning

        note = unsteady_warning(None, series, tmin, tmax, "the dumps' centres of mass")
        if note is not None:
            click.echo(f"granflow: warning: {note}", err=True)
    if com_output:
        write_netcdf(series, com_output)
    write_json(result, output)
    if plot:
        from granular_cg.closures.plots import plot_segregation

        fr = {part: stress_fractions(prof, part, z_base=z_base, vf_fraction=vf_fraction)
              for part in STRESS_PARTS}
        plot_segregation(fr, {p: result[f"B_{p}"] for p in STRESS_PARTS}, series, plot,
                         fields=prof, window=(tmin, tmax))
    line = " ".join(f"B_{p}[{labels[0]}]={result[f'B_{p}'][labels[0]]:.4g}"
                    for p in STRESS_PARTS)
    if "D_com" in result:
        line += f" D_com={result['D_com']:.4g}"
    emit({"output": output, **result}, line + f" D_com_fields={result['D_com_fields']:.4g}",
         as_json=as_json, quiet=quiet)


@fit_closure.command("segregation-map",
                     short_help="D_com(s, r) map and the exponent a of s^a = r.")
@click.argument("runs", nargs=-1, required=True, type=click.Path(exists=True))
@opts.output("The map: NetCDF (.nc) or JSON (.json).")
@click.option("--report", "json_out", type=click.Path(dir_okay=False), default=None,
              help="Also write the fit (a, its uncertainty, the points) as a JSON file.")
@json_flag
@quiet_flag
@opts.plot("Figure of D_com over (s, r) with the line s^a = r.")
@click.option("--method", type=click.Choice(["tanh", "linear"]), default="tanh",
              show_default=True, help="Model of D_com(s, r) whose zero set is s^a = r.")
@opts.time_window
@opts.z_base("Height of the top of the base (origin of the centres of mass).")
def segregation_map(runs: tuple[str, ...], output: str, json_out: str | None,
                    as_json: bool, quiet: bool, plot: str | None, method: str,
                    tmin: float | None, tmax: float | None, z_base: float) -> None:
    """D_com over (s, r) from many runs and the exponent a of the line s^a = r (Fig. 4.4).

    Each RUNS item is a segregation JSON, a fields NetCDF or a run directory holding one
    of these (its segregation JSON preferred: D_com from particles).

    \b
    Example:
        granflow fit-closure segregation-map runs/*/ -o phase.nc --plot phase.png
    """
    from granular_cg.closures.pipelines import segregation_map_from_files

    folders = [r for r in runs if Path(r).is_dir()]
    check_outputs([output, json_out, plot],
                  [*runs, *(str(Path(d) / p) for d in folders for p in ("*.json", "*.nc"))],
                  runs=[*folders, *(str(Path(d) / "dump.*") for d in folders)])
    ds, report = segregation_map_from_files(runs, tmin=tmin, tmax=tmax, z_base=z_base,
                                            method=method)
    if Path(output).suffix == ".json":
        write_json(report, output)
    else:
        write_netcdf(ds, output)
    if json_out:
        write_json(report, json_out)
    if plot:
        from granular_cg.closures.plots import plot_map

        plot_map(ds, plot)
    emit(report, f"a={report['a']:.4g}+-{_fmt(report['uncertainty']['a'])} "
         f"({report['method']}, {len(report['points'])} runs)", as_json=as_json, quiet=quiet)


def _register() -> None:
    """Subcommands that live in modules of their own."""
    from granular_cg.cli.fit_diffusion import diffusion
    from granular_cg.cli.fit_rheology import rheology
    from granular_cg.cli.fit_segregation_velocity import segregation_velocity

    fit_closure.add_command(rheology)
    fit_closure.add_command(diffusion)
    fit_closure.add_command(segregation_velocity)


_register()
