# Thesis Fig. 6.6 (Sec. 6.3.1; the thesis's ref. [190]; I_s as its ref. [188] defines it):
# the segregation intensity I_s of binary beds of equal-size spheres against the density
# ratio rho_H/rho_L, beds of N_L = 2.5 and 10 layers driven at Gamma = 17. From the text:
# Gamma, N_L, equal sizes, the density-only simulations' eps_H = eps_L = 0.91; the pairs
# steel-brass, glass-aluminium, aluminium-steel, glass-steel, glass-brass. granflow's
# choices: the material densities (handbook: glass 2.5, aluminium 2.7, steel 7.8, brass
# 8.5 g/cm^3, giving the ratios below), the frequency, mu = 0.1 (Fig. 6.3's value), equal
# volumes of the species, the periodic 10 x 10 box, the flat base.
outdir: results

grid:
  frequency: [1.0]
  # GA 1.08, SB 1.09, AS 2.89, GS 3.12, GB 3.4
  density_ratio: [1.08, 1.09, 2.89, 3.12, 3.4]
  height: [2.89, 11.55]   # N_L = 2.5, 10 (N_L = 0.866 H)

bed:
  gamma: 17.0
  base: flat
  size_ratio: 1.0
  phi: 0.5
  length: 10.0
  width: 10.0
  friction: 0.1
  restitution: 0.91
  tc: 0.005
  t_end: 400.0
  np: 2

analysis:
  tmin: 200.0

coarse_grain:
  stattype: Z
  n: 120
  z: "-1 60"
  phase_bins: 8
