"""granflow: dense granular chute flows from DEM to continuum.

The data path, top to bottom:

- :mod:`granular_cg.dem`: chute parameters, deck rendering, engine runners, manifest;
- :mod:`granular_cg.io`: streaming readers yielding one :class:`~granular_cg.io.snapshot.Snapshot`
  at a time, NetCDF writing;
- :mod:`granular_cg.cg`: kernels, grids, accumulators of additive sums, derived fields;
- :mod:`granular_cg.closures` and :mod:`granular_cg.continuum`: fits and solvers on xarray Datasets;
- :mod:`granular_cg.cli`: the ``granflow`` command line.
"""

from granular_cg import jitcache
from granular_cg._version import __version__

jitcache.configure()  # compiled-kernel caches go to a user cache, never into the package

#: the library's entry points, imported on first use (keeps ``import granular_cg`` light)
_ENTRY_POINTS = {
    "coarse_grain_files": "granular_cg.cg.api",
    "open_source": "granular_cg.io.stream",
    "run_chute": "granular_cg.dem.chute",
    "resume_chute": "granular_cg.dem.chute",
    "ChuteParams": "granular_cg.dem.params",
    "fit_friction_from_files": "granular_cg.closures.pipelines",
    "segregation_from_files": "granular_cg.closures.pipelines",
    "segregation_map_from_files": "granular_cg.closures.pipelines",
    "FrictionLaw": "granular_cg.continuum.friction",
    "load_friction_law": "granular_cg.continuum.friction",
    "ShallowProblem": "granular_cg.continuum.shallow_solve",
    "solve_shallow_steady": "granular_cg.continuum.shallow_solve",
    "solve_shallow_transient": "granular_cg.continuum.shallow_solve",
    "regime_dataset": "granular_cg.continuum.regimes",
    "SegregationProblem": "granular_cg.continuum.segregation_solve",
    "solve_segregation_steady": "granular_cg.continuum.segregation_solve",
    "solve_segregation_unsteady": "granular_cg.continuum.segregation_solve",
    "plot_fields": "granular_cg.cg.plot",
    "export_fields": "granular_cg.io.vtk_export",
    "export_particles": "granular_cg.io.vtk_export",
}

__all__ = ["__version__", *_ENTRY_POINTS]


def __getattr__(name: str):
    """Lazy access to the main entry points."""
    if name in _ENTRY_POINTS:
        import importlib

        return getattr(importlib.import_module(_ENTRY_POINTS[name]), name)
    raise AttributeError(f"module 'granular_cg' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
