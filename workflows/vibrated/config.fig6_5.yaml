# Thesis Fig. 6.5 (Sec. 6.3.1; the thesis's ref. [189]): the centre of mass h = Z_cm/d of
# binary beds of equal-size spheres against the density ratio rho_H/rho_L, N_L = 5.4,
# Gamma = 3.5. From the text: N_L, Gamma, equal sizes, and the density-only simulations'
# restitutions eps_H = eps_L = 0.83 and 0.41 (the grid's two restitutions); the pairs
# steel-brass, nylon-glass, glass-steel, glass-brass, nylon-steel, nylon-brass. granflow's
# choices: the material densities (handbook: nylon 1.14, glass 2.5, steel 7.8, brass
# 8.5 g/cm^3, giving the ratios below), the frequency, mu = 0.1 (Fig. 6.3's value), equal
# volumes of the species, the periodic 10 x 10 box, the flat base.
outdir: results

grid:
  frequency: [1.0]
  # SB 1.09, NG 2.19, GS 3.12, GB 3.4, NS 6.84, NB 7.46
  density_ratio: [1.09, 2.19, 3.12, 3.4, 6.84, 7.46]
  restitution: [0.83, 0.41]

bed:
  gamma: 3.5
  base: flat
  size_ratio: 1.0
  phi: 0.5
  length: 10.0
  width: 10.0
  height: 6.24      # N_L = 5.4 (N_L = 0.866 H)
  friction: 0.1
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
