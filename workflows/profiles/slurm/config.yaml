# Snakemake profile for SLURM clusters (Snakemake >= 8 with the SLURM executor plugin):
#
#   pip install snakemake-executor-plugin-slurm
#   snakemake -s workflows/segregation-map/Snakefile --configfile my-segmap.yaml \
#       --directory /scratch/$USER/segmap --profile workflows/profiles/slurm
#
# Run it from the login node (inside tmux/screen): Snakemake submits one SLURM job per rule
# instance and waits for them. Edit account and partition below (or override them with
# --default-resources slurm_account=... slurm_partition=...).
#
# How the granflow rules map to SLURM:
#   run_chute      --ntasks = chute.np (resource 'tasks'), --cpus-per-task = chute.omp;
#                  run-chute starts its ranks with the mpich wheel's mpiexec, which runs
#                  them inside the job's allocation. Change ranks per run with
#                  --set-resources run_chute:tasks=16 (the deck gets --np 16).
#   coarse_grain   one task, --cpus-per-task = coarse_grain.jobs (processes over snapshots)
#   fit_*, solve_regimes, segregation_map: one core each, minutes.
#   --time         from config runtime_minutes.<rule> (resource 'runtime', minutes).

executor: slurm
jobs: 200                       # jobs queued or running at once
latency-wait: 120               # seconds to wait for outputs on a shared file system
retries: 1                      # resubmit a failed job once (node failures)
rerun-incomplete: true
keep-going: true                # one failed run does not stop the other runs of the grid
printshellcmds: true

default-resources:
  slurm_account: "CHANGE-ME"
  slurm_partition: "CHANGE-ME"
  runtime: 60                   # minutes
  mem_mb_per_cpu: 2000

set-resources:
  run_chute:
    cpus_per_task: 1            # OpenMP threads per rank: keep equal to chute.omp
    mem_mb_per_cpu: 1000
  coarse_grain:
    mem_mb_per_cpu: 4000        # one snapshot per process in memory, plus the grid sums
