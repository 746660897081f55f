# Thesis Fig. 6.3 (Sec. 6.3.1): packing density against height of vibrated beds of equal-size
# spheres of two materials, after Feitosa and Menon (thesis ref. [179]) in 3D; the thesis's
# own PEPT experiments against MercuryDEM. From the text: the pairs glass-steel and
# nylon-steel at Gamma = 6.5 and aluminium-steel at Gamma = 8, a bed of N_L = 4 layers at
# rest, mu = mu_w = 0.1. granflow's choices (not in the text): the drive frequency, the
# material densities (handbook: glass 2.5, nylon 1.14, aluminium 2.7, steel 7.8 g/cm^3),
# equal volumes of the two species, one restitution for every contact (the thesis uses
# measured, per-material values it does not list), the periodic 10 x 10 box, the flat base.
# See docs/tutorial.md ("The thesis's vibrated beds").
outdir: results

runs:
  - {label: GS, gamma: 6.5, frequency: 1.0, density_ratio: 3.12}
  - {label: NS, gamma: 6.5, frequency: 1.0, density_ratio: 6.84}
  - {label: AS, gamma: 8.0, frequency: 1.0, density_ratio: 2.89}

bed:
  base: flat
  size_ratio: 1.0
  phi: 0.5
  length: 10.0
  width: 10.0
  height: 4.62      # N_L = 4 layers at rest: N_L = 0.866 H (see the docs)
  friction: 0.1
  restitution: 0.9
  tc: 0.005
  t_end: 400.0
  np: 2

analysis:
  tmin: 200.0

coarse_grain:
  stattype: Z
  n: 120
  z: "-1 30"
  phase_bins: 8
