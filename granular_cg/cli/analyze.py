"""``granflow analyze``: measures of other systems of the thesis (Ch. 6)."""

from __future__ import annotations

import click

from granular_cg.cli import options as opts
from granular_cg.cli.main import Command, Group
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.io.output import check_outputs, provenance, write_json


@click.group("analyze", cls=Group,
             short_help="Vibrated beds (Ch. 6) and arrest scans (h_stop, Eq. 2.6).",
             context_settings={"help_option_names": ["-h", "--help"]})
def analyze() -> None:
    """Measures of the thesis's other systems (Ch. 6) and of arrest scans (Eq. 2.6)."""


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


@analyze.command("arrest", cls=Command,
                 short_help="h_stop(theta) from a --theta-schedule run or fixed-angle runs.")
@click.argument("runs", nargs=-1, required=True, type=click.Path(exists=True, file_okay=False))
@opts.output("Report JSON: each stage's h and F, the arrest bracket (read by fit-closure "
             "friction --hstop).")
@click.option("--average", type=opts.Number("a share of each stage", low=0, high=1),
              default=0.25, show_default=True,
              help="Each stage's state is averaged over this last share of it.")
@click.option("--arrest-froude", type=opts.Number("a Froude number", low=0), default=0.02,
              show_default=True, help="A stage is arrested when F is below this (the "
                                      "friction fit's criterion).")
@click.option("--w", type=opts.POSITIVE_LENGTH, default=0.5, show_default=True,
              help="Kernel width of the depth profiles.")
@click.option("--z", "z_range", type=(float, float), default=None, metavar="MIN MAX",
              help="Height range of the profiles [default: the particles' reach].")
@json_flag
@quiet_flag
def arrest(runs, output, average, arrest_froude, w, z_range, as_json, quiet):
    """The arrest angle of one layer: a run of 'granflow run-chute --theta-schedule'
    lowers theta stage by stage at fixed mass hold-up; each stage's h and F are read at its
    end (as fit-closure friction reads them) and the first arrested stage after a flowing
    one brackets theta_stop(h), i.e. one point of h_stop(theta) (Eq. 2.6).

    Several runs of one layer (the same height, box and base), each at its own fixed angle,
    are read the same way, steepest first, each over the last --average of it: Weinhart et
    al.'s (2012) protocol, a layer started at each angle.

    \b
    Examples:
      granflow run-chute --out scan --length 10 --width 5 --height 4 --size-ratio 1 \\
          --tc 0.005 --theta 30 --t-end 200 --theta-schedule '29.5..26/0.5:80'
      granflow analyze arrest scan -o scan.json
      granflow fit-closure friction steady/*.nc --hstop scan.json -o law.json
      granflow analyze arrest H2_t27 H2_t27.5 H2_t28 -o H2.json
    """
    from granular_cg.closures.arrest import arrest_report, fixed_angle_states, scan

    check_outputs([output], [], runs=[f for r in runs for f in _run_files(r)])
    z = tuple(z_range) if z_range else None
    if len(runs) == 1:
        states = scan(runs[0], average=average, arrest_froude=arrest_froude, w=w, z=z)
        where = runs[0]
    else:
        states = fixed_angle_states(runs, average=average, arrest_froude=arrest_froude, w=w,
                                    z=z)
        where = list(runs)
    report = arrest_report(where, states, average=average, arrest_froude=arrest_froude, w=w)
    write_json(report, output)
    b = report["bracket"]
    name = runs[0] if len(runs) == 1 else f"{len(runs)} runs"
    line = (f"{name}: theta_stop between {b['theta_arrested']:g} and {b['theta_flowing']:g} "
            f"deg at h_stop = {b['h_stop']:.4g}" if b["found"] else f"{name}: no bracket: "
            f"{b['reason']}")
    emit({"output": output, "bracket": b}, line, as_json=as_json, quiet=quiet)


@analyze.command("walls", cls=Command, short_help="Boundary forces of a side-walled chute.")
@click.argument("run", type=click.Path(exists=True, file_okay=False))
@opts.output("Report JSON: the base's and the walls' forces and shares of the weight, the "
             "effective basal friction, the walls' friction.")
@click.option("--tmin", type=opts.Number("a time"), default=None,
              help="Start of the averaging window [default: the first snapshot].")
@click.option("--tmax", type=opts.Number("a time"), default=None,
              help="End of the averaging window [default: the last snapshot].")
@click.option("--blocks", type=click.IntRange(min=1), default=20, show_default=True,
              help="Standard errors from this many consecutive blocks of the window (many: "
                   "a snapshot's net force on the flow fluctuates by about its weight, and "
                   "a few blocks' scatter underestimates that).")
@click.option("--profile", type=click.Path(exists=True, dir_okay=False), default=None,
              help="The run's steady depth profile (coarse-grain --stattype Z over the "
                   "channel, --y 0 W): its flow height and density give the walls' "
                   "earth-pressure ratio and Jop et al.'s tan(theta) = mu_b (1 + h/W).")
@json_flag
@quiet_flag
def walls(run, output, tmin, tmax, blocks, profile, as_json, quiet):
    """A chute of 'granflow run-chute --side-walls flat|rough' (thesis Sec. 6.3.2): the mean
    over [tmin, tmax] of the force of the base and of the walls on the flowing grains, from
    the contact dumps (rough walls: their particles, told by id; flat walls: their wall
    fix's dumped contacts), against the weight; the effective basal friction mu_b =
    -F_base,x/F_base,z (tan(theta) in a periodic chute), the walls' friction mu_w and the
    share of the downslope weight the walls hold.

    \b
    Example:
      granflow run-chute --out walled --side-walls rough --theta 32 --height 5 --t-end 400
      granflow coarse-grain 'walled/dump.*' --stattype Z --y 0 10 --tmin 200 -o walled.nc
      granflow analyze walls walled --tmin 200 --profile walled.nc -o walls.json
    """
    from granular_cg.closures.side_walls import block_errors, boundary_forces, wall_report

    check_outputs([output], [profile], runs=_run_files(run))
    source, man = _walled_source(run)
    sw = man["side_walls"]
    forces = boundary_forces(source, int(sw.get("count") or 0) if sw["kind"] == "rough" else 0,
                             tmin, tmax, width=float(sw["y"][1]), blocks=blocks)
    h = density = None
    flow: dict = {}
    if profile:
        flow = _depth_averages(profile)
        h, density = flow["h"], flow["density"]
    box = man["box"]
    geometry = {"theta_deg": float(man["theta_deg"]),
                "width": float(sw["y"][1]) - float(sw["y"][0]),
                "length": float(box["hi"][0]) - float(box["lo"][0]), "h": h,
                "density": density}
    report = {"run": str(run), "kind": sw["kind"], "window": [tmin, tmax],
              **wall_report(forces, **geometry),
              "uncertainty": block_errors(forces, **geometry), "blocks": blocks,
              "read_from": {"theta_deg": f"{run}/manifest.json theta_deg",
                            "width": f"{run}/manifest.json side_walls.y",
                            "length": f"{run}/manifest.json box",
                            "wall_particles": f"{run}/manifest.json side_walls.count",
                            "h, density": f"{profile} (flow height M/rho_h)" if profile
                            else None},
              "flow": flow, "forces": forces, **provenance(), "inputs": [run, profile]}
    write_json(report, output)
    line = (f"{run}: {sw['kind']} walls hold {report['walls_share_downslope']:.1%} of the "
            f"downslope weight; mu_b = {report['mu_base']:.4f} against tan(theta) = "
            f"{report['tan_theta']:.4f}; momentum balance {report['balance_downslope']:+.2%}")
    emit({"output": output, **{k: report[k] for k in ("mu_base", "mu_walls",
                                                     "walls_share_downslope")}},
         line, as_json=as_json, quiet=quiet)


def _run_files(run: str) -> list[str]:
    """A run directory and the dumps and contact files in it, for the output guard."""
    import os

    return [run, os.path.join(run, "dump.*"), os.path.join(run, "contacts.*")]


def _walled_source(run: str):
    """The run's manifest (read and checked as every reader checks it) and its dumps with
    their contacts; a run without side walls is refused before its dumps are indexed."""
    from pathlib import Path

    from granular_cg.errors import InputError
    from granular_cg.io.manifest import load_manifest
    from granular_cg.io.stream import open_source

    path = Path(run) / "manifest.json"
    if not path.is_file():
        raise InputError("no manifest.json: analyze walls reads a run of 'granflow run-chute "
                         "--side-walls'", path=run)
    man, _ = load_manifest(path)
    if not (man or {}).get("side_walls"):
        raise InputError("the run has no side walls (its manifest has no 'side_walls': "
                         "run-chute --side-walls flat|rough)", path=str(path))
    return open_source(str(Path(run) / "dump.*"), manifest=str(path),
                       require_contacts=True), man


def _depth_averages(profile: str) -> dict:
    """The depth-averaged quantities of a steady depth profile (read and checked as
    fit-closure friction reads its fields)."""
    from granular_cg.closures.fields import open_fields, steady_profile
    from granular_cg.closures.profiles import depth_averages

    prof = steady_profile(open_fields(profile), None, None)
    prof.attrs["source"] = profile
    return depth_averages(prof).to_dict()
