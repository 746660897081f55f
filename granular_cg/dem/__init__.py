"""The benchmark inclined-chute DEM (docs/science.md sec. 1) on LAMMPS or LIGGGHTS.

- :mod:`~granular_cg.dem.params`: inputs, species (Eq. D.5-D.7), contact constants, seeds;
- :mod:`~granular_cg.dem.layout`: base settle-slice-freeze geometry and insertion regions;
- :mod:`~granular_cg.dem.context`, :mod:`~granular_cg.dem.deck`,
  :mod:`~granular_cg.dem.lammps_deck`, :mod:`~granular_cg.dem.liggghts_deck`: deck rendering
  from the templates in ``inputs/<engine>/``;
- :mod:`~granular_cg.dem.lammps`, :mod:`~granular_cg.dem.liggghts`: finding and launching
  the engines; :mod:`~granular_cg.dem.engines`: the common interface;
- :mod:`~granular_cg.dem.runner`: subprocess, progress bar, engine errors;
- :mod:`~granular_cg.dem.manifest`: ``manifest.json``;
- :mod:`~granular_cg.dem.chute`: prepare / run / resume (what ``granflow run-chute`` calls);
- :mod:`~granular_cg.dem.verify`, :mod:`~granular_cg.dem.compare`: checks of engine output
  (per-atom contact force balance) and ensemble comparison of steady profiles.
"""
