# Segregation map (thesis Fig. 4.4) at the thesis's chute: L x W x H = 20 x 10 x 10,
# theta = 26 deg, phi = 0.5, tc = 0.005 (dt = tc/50). Each run is ~10^7 steps at this
# stiffness: run it on a cluster (workflows/profiles/slurm) or soften tc (e.g. 0.02) and say so.

outdir: results

grid:                      # every (size_ratio, density_ratio) pair is one run
  size_ratio: [0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0]
  density_ratio: [0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0, 8.0]

chute:                     # run-chute options shared by every run (see granflow run-chute -h)
  engine: lammps
  theta: 26.0
  phi: 0.5
  length: 20.0
  width: 10.0
  height: 10.0
  tc: 0.005
  t_end: 2000.0
  dump_every: 1.0
  np: 8                    # MPI ranks per DEM job (Snakemake resource 'tasks')
  omp: 1                   # OpenMP threads per rank

steady:                    # averaging window of the steady state (default: second half)
  tmin: 1000.0
  tmax: 2000.0

coarse_grain:              # granflow coarse-grain options (stattype Z profile)
  stattype: Z
  w: 0.5
  n: 200
  jobs: 4                  # processes per coarse-graining job (its threads)

fit_segregation:           # granflow fit-closure segregation options
  z_base: 0.0
  vf_fraction: 0.5

segregation_map:           # granflow fit-closure segregation-map options
  method: tanh

runtime_minutes:           # wall-time requests on a cluster, per rule
  run_chute: 2880
  coarse_grain: 60
  fit_segregation: 30
