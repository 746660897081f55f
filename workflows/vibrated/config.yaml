# Vibrated beds at thesis stiffness (Sec. 6.3.1): f and r as Fig. 6.6's axes. Lengths in
# mean diameters, times in sqrt(d/g).
outdir: results

grid:
  frequency: [0.3, 0.5]
  density_ratio: [1.0, 2.0, 3.0, 5.0]

bed:
  gamma: 3.0
  size_ratio: 1.0
  length: 10.0
  width: 10.0
  height: 10.0
  tc: 0.005
  t_end: 400.0
  np: 2

analysis:
  tmin: 200.0

coarse_grain:
  stattype: Z
  n: 120
  z: "-2 20"
  phase_bins: 8
