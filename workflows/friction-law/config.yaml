# Friction law (Eq. 2.5-2.7) from monodisperse chutes at the thesis's stiffness, L x W =
# 20 x 10, tc = 0.005 (dt = tc/50), at several angles and flow heights. Thick, slow runs
# near delta1 arrest: their heights are the h_stop points of the fit.

outdir: results

grid:                      # every (theta, height) pair is one run
  theta: [20.0, 22.0, 24.0, 26.0, 28.0, 30.0]
  height: [2.0, 4.0, 6.0, 10.0, 20.0]

chute:                     # run-chute options shared by every run (see granflow run-chute -h)
  engine: lammps
  size_ratio: 1.0          # monodisperse
  density_ratio: 1.0
  length: 20.0
  width: 10.0
  tc: 0.005
  t_end: 1000.0
  dump_every: 1.0
  np: 8                    # MPI ranks per DEM job (Snakemake resource 'tasks')
  omp: 1

steady:                    # averaging window of the steady state (default: second half)
  tmin: 500.0
  tmax: 1000.0

coarse_grain:
  stattype: Z
  w: 0.5
  n: 200
  jobs: 4

fit_friction:              # granflow fit-closure friction options
  z_base: 0.0
  arrest_froude: 0.02
  # fix: ["gamma=0"]       # hold parameters fixed (repeatable option)

solve_regimes:             # granflow solve regimes options
  theta: 26.0
  n_froude: 80

runtime_minutes:
  run_chute: 1440
  coarse_grain: 60
  solve_regimes: 60
