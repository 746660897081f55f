# A tiny vibrated-bed sweep that runs in about a minute (soft, short, small): the pipeline of
# config.yaml, not its physics.
outdir: results

grid:
  frequency: [0.5]
  density_ratio: [1.0, 3.0]

bed:
  gamma: 2.0
  size_ratio: 1.0
  length: 5.0
  width: 5.0
  height: 3.0
  tc: 0.05
  t_end: 4.0
  dump_every: 0.5
  np: 1

analysis:
  tmin: 0.0

coarse_grain:
  stattype: Z
  n: 40
  phase_bins: 4
