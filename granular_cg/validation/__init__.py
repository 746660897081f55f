"""The validation campaign: thesis results reproduced from granflow's own reduced data.

The campaign's runs are made by the Snakemake workflow ``workflows/thesis`` (``run-chute``
-> ``coarse-grain`` -> ``fit-closure``), whose reduced data live in ``validation/data``.
This package turns those data into ``validation/results.json`` and the report's figures
(``granflow validate``), with no DEM:

- :mod:`~granular_cg.validation.campaign`: which runs are done, and their settings;
- :mod:`~granular_cg.validation.measures`: the quantities measured on a run's profiles and
  series, each with its uncertainty from block averages or seeds;
- :mod:`~granular_cg.validation.experiments`: one function per experiment of the report;
- :mod:`~granular_cg.validation.results`: entries, the verdict rule, results.json;
- :mod:`~granular_cg.validation.figures`: the report's figures.
"""
