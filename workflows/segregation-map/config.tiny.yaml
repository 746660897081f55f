# A tiny segregation map that runs end to end on a laptop in about a minute: 4 soft chutes
# of ~110 particles over 10 time units. The numbers are not physics (far from steady), the
# pipeline is the same as config.yaml's.

outdir: results

grid:
  size_ratio: [1.0, 1.5]
  density_ratio: [1.0, 3.0]

chute:
  theta: 26.0
  length: 6.0
  width: 4.0
  height: 4.0
  tc: 0.05
  t_end: 10.0
  dump_every: 0.5
  np: 1

steady:
  tmin: 5.0
  tmax: 10.0

coarse_grain:
  stattype: Z
  w: 0.5
  n: 40
  jobs: 1

segregation_map:
  method: tanh
