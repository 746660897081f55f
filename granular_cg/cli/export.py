"""``granflow export``: fields and particle snapshots to VTK for ParaView."""

from __future__ import annotations

from pathlib import Path

import click

from granular_cg.cli import options as opts
from granular_cg.cli.inputs import expand_cli_paths
from granular_cg.cli.main import Command
from granular_cg.cli.summary import emit, json_flag, quiet_flag
from granular_cg.errors import InputError
from granular_cg.io.atomic import discarding
from granular_cg.io.output import check_outputs


@click.command("export", cls=Command, short_help="VTK files that ParaView opens.",
               context_settings={"show_default": True})
@click.argument("paths", nargs=-1, required=True)
@click.option("-o", "--output", required=True, type=click.Path(),
              help="Fields: a .vti or .vtr file (one frame) or a .pvd collection (several). "
                   "Particle dumps: a new directory. /dev/null: discard.")
@click.option("--w", "w", type=opts.POSITIVE_LENGTH, default=None,
              help="The kernel width to export from a width scan.")
@click.option("--wt", "wt", type=opts.POSITIVE_TIME, default=None,
              help="The time half-width to export from a w_t scan.")
@click.option("--fields", "field_list", default=None, metavar="NAME[,NAME...]",
              help="Export only these fields (default all).")
@opts.dump_sources
@opts.dump_types
@json_flag
@quiet_flag
def export(paths, output, w, wt, field_list, contacts, contact_columns, manifest, dt,
           species_types, boundary_types, as_json, quiet):
    """Write VTK files that ParaView opens.

    \b
    A fields file (from coarse-grain) becomes a grid of cell midpoints:
      granflow export fields.nc -o fields.vti      (one frame; .vtr: rectilinear grid)
      granflow export series.nc -o series.pvd      (frames series_000000.vti ... and the
                                                    collection with their times)
    Particle dumps become points (id, type, species, radius, mass, velocity) and their
    contacts lines (force, normal_force), one .vtp per snapshot with particles.pvd and
    contacts.pvd, in a new directory:
      granflow export 'runs/s1.4/dump.*' -o runs/s1.4/vtk

    Arrays are named <field>_<species>[_<component>] (density_bulk, stress_1_xz); vectors
    and tensors are also written whole (velocity_1, stress_2). Open the .pvd (or a single
    file) in ParaView; use 'Glyph' with scale array 'radius' for the particles.
    """
    from granular_cg.io import vtk_export
    from granular_cg.io.recognize import kind_of
    from granular_cg.io.source import expand_paths
    from granular_cg.progress import progress_bar

    files = expand_cli_paths(paths)
    found = expand_paths(files, what="input")
    if len(found) == 1 and kind_of(found[0]) == "netcdf":
        files = found
        check_outputs([output], files)
        fields = [f.strip() for f in field_list.split(",")] if field_list else None
        with (progress_bar(None, quiet=quiet, unit="frame", desc="export") as bar,
              discarding(output, "fields.pvd") as target):
            summary = vtk_export.export_fields(files[0], target, scans={"w": w, "wt": wt},
                                               fields=fields, progress=bar.update)
    else:
        if field_list or w is not None or wt is not None:
            raise InputError("--fields, --w and --wt apply to a fields file, not to dumps",
                             path=files[0])
        from granular_cg.io.stream import open_source

        source = open_source(files, contacts=None if contacts == "none" else contacts,
                             contact_columns=contact_columns,
                             manifest=None if manifest == "none" else manifest, dt=dt,
                             species_types=species_types, boundary_types=boundary_types)
        with discarding(output, "vtk") as target:
            out = Path(target)
            if out.exists() and (not out.is_dir() or any(out.iterdir())):
                raise InputError("exists and is not an empty directory: particle dumps "
                                 "export into a new directory", path=output)
            check_outputs([out / "particles.pvd"], [source.manifest_path],
                          runs=[*source.inputs, *source.contact_inputs])
            with progress_bar(len(source), quiet=quiet, unit="snap", desc="export") as bar:
                summary = vtk_export.export_particles(source, target,
                                                      contacts=contacts != "none",
                                                      progress=bar.update)
    emit(summary, f"{output}: " + ", ".join(f"{k} {v}" for k, v in summary.items()
                                             if isinstance(v, int | float | str)),
         as_json=as_json, quiet=quiet)
