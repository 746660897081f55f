# A tiny friction-law workflow that runs end to end on a laptop in a few minutes: four soft
# monodisperse chutes of ~100 particles over 12 time units. Too small and too short for a
# meaningful law and no run arrests: delta1, delta2 and A are held at literature-like
# values (Weinhart et al. 2012) so that beta and gamma are determined; the pipeline is the
# same as config.yaml's.

outdir: results

grid:
  theta: [22.0, 28.0]
  height: [3.0, 5.0]

chute:
  size_ratio: 1.0
  density_ratio: 1.0
  length: 6.0
  width: 4.0
  tc: 0.05
  t_end: 12.0
  dump_every: 0.5
  np: 1

steady:
  tmin: 6.0
  tmax: 12.0

coarse_grain:
  stattype: Z
  w: 0.5
  n: 40

fit_friction:
  fix: ["delta1=17.5", "delta2=32.5", "A=3.8"]

solve_regimes:
  theta: 26.0
  froude_min: 0.5          # the normal depth h_stop (F + gamma)/beta must stay positive
  froude_max: 3.0
  n_froude: 12
  n_bc: 40
  steps: 200
