"""granflow: dense granular chute flows from DEM to continuum.

The data path, top to bottom:

- :mod:`granular_cg.dem`: chute parameters, deck rendering, engine runners, manifest;
- :mod:`granular_cg.io`: streaming readers yielding one :class:`~granular_cg.io.snapshot.Snapshot`
  at a time, NetCDF writing;
- :mod:`granular_cg.cg`: kernels, grids, accumulators of additive sums, derived fields;
- :mod:`granular_cg.closures` and :mod:`granular_cg.continuum`: fits and solvers on xarray Datasets;
- :mod:`granular_cg.cli`: the ``granflow`` command line.
"""

from importlib.metadata import PackageNotFoundError, version

from granular_cg import jitcache

jitcache.configure()  # compiled-kernel caches go to a user cache, never into the package

try:
    __version__ = version("granflow")
except PackageNotFoundError:  # running from a source tree that is not installed
    __version__ = "0.1.0+unknown"

__all__ = ["__version__", "coarse_grain_files"]


def __getattr__(name: str):
    """Lazy access to the main entry points (keeps ``import granular_cg`` light)."""
    if name == "coarse_grain_files":
        from granular_cg.cg.api import coarse_grain_files

        return coarse_grain_files
    raise AttributeError(f"module 'granular_cg' has no attribute {name!r}")
