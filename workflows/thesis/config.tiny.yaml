# The campaign's pipeline on two tiny soft chutes (seconds each): the numbers are not physics,
# the files and their layout are those of config.yaml.

outdir: results
rawdir: raw

chute:
  engine: lammps
  theta: 26.0
  phi: 0.5
  length: 6.0
  width: 4.0
  height: 4.0
  tc: 0.05
  t_end: 12.0
  dump_every: 0.5
  restart_every: 6.0
  np: 1

runs:
  ref_s1.4_r1:
    purpose: reference
    size_ratio: 1.4
    density_ratio: 1.0
    seed: 1
    steady: [6, 12]
    snapshots: [6, 9]
    minutes: null
  tc0.1_s1.4_r1:
    purpose: a softer run
    size_ratio: 1.4
    density_ratio: 1.0
    tc: 0.1
    seed: 1
    steady: [6, 12]
    minutes: null

coarse_grain:
  stattype: Z
  w: 0.5
  n: 40
  z: "-2 8"

fit_segregation:
  z_base: 0.0
  vf_fraction: 0.5

blocks:
  length: 2.0

snapshot_profiles:
  stattype: Z
  w: 0.2
  n: 40
  z: "-2 8"
  fields: density,volume_fraction
