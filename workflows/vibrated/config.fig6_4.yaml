# Thesis Fig. 6.4 (Sec. 6.3.1): the rise of a monodisperse bed's centre of mass above rest,
# h* = (h - h0)/h0, against the drive frequency f at a fixed shaking strength S, for beds of
# N_L = 3 and 6 layers (the thesis's PEPT experiments against MercuryDEM). From the text:
# monodisperse, S fixed while f (and so A/d) varies, N_L = 3 and 6. granflow's choices: the
# value of S and the frequencies (the text gives neither), mu = 0.1 (the value Fig. 6.3's
# simulations use), the restitution, the periodic 10 x 10 box, the flat base. Both species
# are the same particles (density and size ratio 1), so I_s carries no information here;
# read com_above_first in the summary.
outdir: results

grid:
  frequency: [0.5, 0.75, 1.0, 1.5]
  density_ratio: [1.0]
  height: [3.46, 6.93]   # N_L = 3, 6 (N_L = 0.866 H)

bed:
  shaking_strength: 4.0
  base: flat
  size_ratio: 1.0
  length: 10.0
  width: 10.0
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
  z: "-1 40"
  phase_bins: 8
