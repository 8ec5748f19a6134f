# Snakemake profile for `make ... EXECUTOR=slurm`: every run is one SLURM
# job (snakemake-executor-plugin-slurm). A run's MPI ranks are its np
# (the rules' `tasks` resource); the runner starts them with the engine's
# own mpirun inside the job's allocation. Partition, time and memory per
# rule below; override on the command line of snakemake or here.
executor: slurm
jobs: 50
latency-wait: 30
rerun-incomplete: true
default-resources:
  slurm_partition: main
  runtime: 60          # minutes
  mem_mb_per_cpu: 1500
set-resources:
  silo:                # the 2e4-disk Beverloo silos: tens of minutes each
    runtime: 240
    mem_mb_per_cpu: 3000
  fluid:
    runtime: 30
# figures are made where snakemake runs, from the runs the jobs wrote
# (a shared file system); accounting may be off on small clusters
slurm-no-account: true
slurm-status-command: squeue
slurm-init-seconds-before-status-checks: 5
